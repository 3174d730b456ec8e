// tfwarp stretch IN OUT: change a stream's duration to an exact length.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "audio_file_warp.hpp"
#include "audio_ratio_range.hpp"
#include "av/audio_file.hpp"
#include "av/audio_input.hpp"
#include "av/error.hpp"
#include "av/file_set.hpp"
#include "av/film.hpp"
#include "commands.hpp"
#include "film_commands.hpp"
#include "motion_commands.hpp"
#include "option_checks.hpp"
#include "report_json.hpp"
#include "reports.hpp"
#include "stream_kind.hpp"
#include "stretch_target.hpp"
#include "warp/stopwatch.hpp"
#include "worker_threads.hpp"

namespace tfwarp {
namespace {

void check_audio_paths(const StretchRequest& request) {
    av::declare_files({request.input, request.timemap.value_or("")}, {request.output, request.report});
    av::check_audio_output_extension(request.output == "-" ? std::string("stdout.wav") : request.output);
}

// The map and exact length for an input of known length; none for a stream of unknown length,
// which only --factor can stretch.
std::optional<StretchTarget> audio_target(const StretchRequest& request, const av::AudioInfo& info) {
    const bool length_known = info.frames > 0;
    if (!length_known && !request.factor)
        throw av::Error(request.input + ": the length of a stream is not known in advance: use --factor");
    std::optional<StretchTarget> target;
    if (length_known) {
        target = warp::resolve_audio_request(stretch_spec(request), info.frames, info.rate);
    } else {
        warp::check_audio_factor(*request.factor);
        warp::check_audio_window(request.window, 0);
    }
    warn_when_audio_stretch_degrades(request, target, info.frames);
    return target;
}

AudioStretchReport audio_stretch_report(const StretchRequest& request, const av::AudioInfo& info,
                                        const AudioFileWarpResult& done, unsigned threads, double total_ms) {
    AudioStretchReport report;
    static_cast<warp::StretchStats&>(report) = done.stats;
    report.input = request.input;
    report.output = request.output;
    report.input_frames = done.input_frames;
    report.input_seconds = static_cast<double>(done.input_frames) / info.rate;
    report.output_frames = done.output_frames;
    report.output_seconds = static_cast<double>(done.output_frames) / info.rate;
    report.ratio = report.output_seconds / report.input_seconds;
    report.rate = info.rate;
    report.channels = info.channels;
    report.input_format = info.format_name;
    report.output_format = av::audio_format_name(done.written.format);
    report.window_mode = request.window > 0 ? "fixed" : "adaptive";
    report.threads = threads;
    report.clipped_samples = done.written.clipped_samples;
    report.timing_ms = {done.read_ms,       done.stats.analyse_ms, done.stats.plan_ms,
                        done.stats.warp_ms, done.write_ms,         total_ms};
    return report;
}

// With the audio on standard output, the summary goes to standard error. (The plan's output
// windows are runs of input between jumps, so the line counts the input's windows, and says so,
// and the jumps; the report has both counts.)
void print_audio_summary(const AudioStretchReport& s) {
    const std::string clipped_note =
        s.clipped_samples ? ", " + std::to_string(s.clipped_samples) + " samples clipped" : std::string();
    std::fprintf(s.output == "-" ? stderr : stdout,
                 "%s -> %s: %.3f s -> %.3f s (x%s), %zu -> %zu frames at %s Hz, %zu channel%s, %s; "
                 "%zu input windows, %zu jumps%s; %.0f ms\n",
                 s.input.c_str(), s.output.c_str(), s.input_seconds, s.output_seconds,
                 format_number(s.ratio).c_str(), s.input_frames, s.output_frames,
                 format_number(s.rate).c_str(), s.channels, s.channels == 1 ? "" : "s",
                 s.output_format.c_str(), s.input_windows, s.jumps, clipped_note.c_str(), s.timing_ms.total);
}

// -v: where the time went, and the formats and sections behind the summary's counts.
void print_audio_details(const AudioStretchReport& s) {
    std::fprintf(stderr,
                 "tfwarp: %s -> %s; %zu section%s, %zu input windows, %zu output windows, %zu jumps, "
                 "%u thread%s; read %.0f ms, analyse %.0f ms, plan %.0f ms, warp %.0f ms, write %.0f ms\n",
                 s.input_format.c_str(), s.output_format.c_str(), s.sections, s.sections == 1 ? "" : "s",
                 s.input_windows, s.output_windows, s.jumps, s.threads, s.threads == 1 ? "" : "s",
                 s.timing_ms.read, s.timing_ms.analyse, s.timing_ms.plan, s.timing_ms.warp,
                 s.timing_ms.write);
}

int run_stretch_audio(const StretchRequest& request) {
    check_stretch_options(request);
    if (!request.groups.empty())
        throw av::Error("--groups " + request.groups + ": joint groups are for motion");
    check_audio_paths(request);
    warp::Stopwatch clock;
    AudioFileInput input(request.input, request.stream);
    const av::AudioInfo& info = input.info();
    const std::optional<StretchTarget> target = audio_target(request, info);

    AudioFileWarpParams params;
    params.analysis.fixed_window = static_cast<std::size_t>(request.window);
    params.threads = threads_or_default(request.threads);
    const warp::OutputClock output_clock =
        target ? warp::OutputClock::from_map(target->map, info.rate, info.frames, target->output_frames)
               : warp::OutputClock::from_factor(*request.factor);
    // Known in advance whenever the input's length is: a WAV into a pipe then states its size.
    const std::size_t expected_frames =
        target ? target->output_frames
        : info.frames > 0
            ? static_cast<std::size_t>(output_clock.output_frame(static_cast<long long>(info.frames)))
            : 0;
    const AudioFileWarpResult done =
        warp_audio_file(input, request.output, output_clock, expected_frames, params);
    const AudioStretchReport report =
        audio_stretch_report(request, info, done, params.threads, clock.total_ms());
    if (!request.report.empty()) write_report(request.report, report);
    if (!quiet()) print_audio_summary(report);
    if (verbose()) print_audio_details(report);
    return 0;
}

}  // namespace

RunCommand add_stretch_command(CLI::App& app) {
    auto req = std::make_shared<StretchRequest>();
    auto* cmd = app.add_subcommand(
        "stretch", "Change the duration of IN to an exact length, keeping its pitch and texture");
    cmd->add_option("IN", req->input,
                    "input (audio: WAV, FLAC, OGG, AIFF, '-' for a WAV on standard input, or the audio of "
                    "any media file FFmpeg reads; motion: BVH, CSV)")
        ->required();
    cmd->add_option("OUT", req->output, "output; the container follows its extension")->required();
    const double inf = std::numeric_limits<double>::infinity();
    cmd->add_option("--factor", req->factor,
                    "output duration = R x input duration (audio: 0.05 .. 20; best within 0.25 .. 4)")
        ->type_name("R")
        ->check(finite_number({0.0, inf, true, "a finite number > 0"}));
    cmd->add_option("--duration", req->duration,
                    "output duration in seconds (with --timemap: where the map's end is placed)")
        ->type_name("S")
        ->check(finite_number({0.0, inf, true, "a finite number of seconds > 0"}));
    cmd->add_option("--length", req->length, "output length in samples (motion and film: frames)")
        ->type_name("N")
        ->check(finite_number({0.0, inf, true, "a number of frames > 0"}));
    cmd->add_option("--timemap", req->timemap,
                    "time map file: CSV lines input_s,output_s or JSON {\"points\": [[in, out], ...]}")
        ->type_name("FILE");
    add_threads_option(cmd, req->threads);
    cmd->add_option("--window", req->window,
                    "fixed window length in samples (the paper's WS); default: adaptive")
        ->type_name("N")
        ->check(finite_number({0.0, inf, false, ">= 0"}));
    cmd->add_option("--stream", req->stream,
                    "audio: which stream of a media container to read (as ffprobe numbers them)")
        ->type_name("N");
    cmd->add_option("--report", req->report, "write what was done as JSON")->type_name("FILE.json");
    cmd->add_option("--root", req->root, "motion: root travel (travel) or none (inplace)")
        ->check(CLI::IsMember({"travel", "inplace"}));
    cmd->add_option("--groups", req->groups, "motion: joint groups {\"name\": [joints]}")
        ->type_name("FILE.json");
    cmd->add_option("--method", req->method, "motion: lct (whole cycles) or resample (plain time resampling)")
        ->check(CLI::IsMember({"lct", "resample"}));
    cmd->add_option("--feet", req->feet,
                    "motion: planted feet kept planted (lock, default: a contact sliding over twice the "
                    "input's is held by leg IK) or left as warped (free)")
        ->check(CLI::IsMember({"lock", "free"}));

    add_film_encode_options(cmd, req->film);
    return [req]() {
        if (av::is_film_path(req->output)) return run_stretch_film(*req);
        if (is_motion_path(req->input)) return run_stretch_motion(*req);
        return run_stretch_audio(*req);
    };
}

}  // namespace tfwarp
