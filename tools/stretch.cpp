// tfwarp stretch IN OUT: change a stream's duration to an exact length.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "audio_file_warp.hpp"
#include "av/atomic_file.hpp"
#include "av/audio_file.hpp"
#include "av/audio_input.hpp"
#include "av/error.hpp"
#include "av/text_file.hpp"
#include "commands.hpp"
#include "motion_commands.hpp"
#include "stopwatch.hpp"
#include "stream_kind.hpp"
#include "stretch_target.hpp"
#include "worker_threads.hpp"

namespace tfwarp {
namespace {

// Audio keeps its quality within these ratios of output to input duration.
constexpr double kAudioMinRatio = 0.25, kAudioMaxRatio = 4.0;

int run_stretch_audio(const StretchRequest& r) {
    check_stretch_options(r);
    if (r.output != "-") av::check_output_path(r.input, r.output);
    if (!r.report.empty()) {
        if (r.report == r.output) throw av::Error(r.report + ": the report would overwrite the output");
        av::check_output_path(r.input, r.report);
    }

    av::check_audio_output_extension(r.output == "-" ? std::string("stdout.wav") : r.output);
    Stopwatch clock;
    AudioFileInput input(r.input, r.stream);
    const av::AudioInfo& info = input.info();
    const bool length_known = info.frames > 0;
    if (!length_known && !r.factor)
        throw av::Error(r.input + ": the length of a stream is not known in advance: use --factor");
    std::optional<StretchTarget> target;
    if (length_known)
        target = resolve_stretch_target(r, info.frames, info.rate, kAudioMinRatio, kAudioMaxRatio, "audio");
    else if (!(*r.factor >= kAudioMinRatio && *r.factor <= kAudioMaxRatio))
        throw av::Error("--factor " + format_number(*r.factor) + " is outside the audio range " +
                        format_number(kAudioMinRatio) + " .. " + format_number(kAudioMaxRatio));
    if (r.window > 0 && (r.window < 2 || (length_known && static_cast<std::size_t>(r.window) > info.frames)))
        throw av::Error("--window " + std::to_string(r.window) +
                        " must be between 2 and the input's length (" + std::to_string(info.frames) +
                        " frames)");

    AudioFileWarpParams params;
    params.analysis.fixed_window = static_cast<std::size_t>(r.window);
    params.threads = threads_or_default(r.threads);
    const warp::OutputClock output_clock =
        target ? warp::OutputClock::from_map(target->map, info.rate, info.frames, target->output_frames)
               : warp::OutputClock::from_factor(*r.factor);
    const AudioFileWarpResult done =
        warp_audio_file(input, r.output, output_clock, target ? target->output_frames : 0, params);
    const double t_total = clock.total_ms();
    const std::size_t in_frames = done.input_frames, written_frames = done.output_frames;
    const av::AudioWriteResult& written = done.written;
    const warp::StretchStats& stats = done.stats;
    const double in_seconds = static_cast<double>(in_frames) / info.rate;
    const double out_seconds = static_cast<double>(written_frames) / info.rate;
    const std::size_t channels = info.channels;
    const std::size_t jumps = stats.jumps;
    if (!r.report.empty()) {
        nlohmann::json report;
        report["input"] = r.input;
        report["output"] = r.output;
        report["input_frames"] = in_frames;
        report["input_seconds"] = in_seconds;
        report["output_frames"] = written_frames;
        report["output_seconds"] = out_seconds;
        report["ratio"] = out_seconds / in_seconds;
        report["rate"] = info.rate;
        report["channels"] = channels;
        report["input_format"] = info.format_name;
        report["output_format"] = av::audio_format_name(written.format);
        report["window_mode"] = r.window > 0 ? "fixed" : "adaptive";
        report["input_windows"] = stats.input_windows;
        report["sections"] = stats.sections;
        report["threads"] = params.threads;
        report["output_windows"] = stats.output_windows;
        report["jumps"] = jumps;
        report["clipped_samples"] = written.clipped_samples;
        report["timing_ms"] = {{"read", done.read_ms},   {"analyse", stats.analyse_ms},
                               {"plan", stats.plan_ms},  {"warp", stats.warp_ms},
                               {"write", done.write_ms}, {"total", t_total}};
        av::write_text_file(r.report, report.dump(2) + "\n");
    }

    const std::string clipped_note = written.clipped_samples
                                         ? ", " + std::to_string(written.clipped_samples) + " samples clipped"
                                         : std::string();
    // With the audio on standard output, the summary goes to standard error. (The plan's output
    // "windows" are runs of input between jumps, so the line counts the input's windows and the
    // jumps; the report has both counts.)
    std::fprintf(r.output == "-" ? stderr : stdout,
                 "%s -> %s: %.3f s -> %.3f s (x%s), %zu -> %zu frames at %s Hz, %zu channel%s, %s; "
                 "%zu windows, %zu jumps%s; %.0f ms\n",
                 r.input.c_str(), r.output.c_str(), in_seconds, out_seconds,
                 format_number(out_seconds / in_seconds).c_str(), in_frames, written_frames,
                 format_number(info.rate).c_str(), channels, channels == 1 ? "" : "s",
                 av::audio_format_name(written.format).c_str(), stats.input_windows, jumps,
                 clipped_note.c_str(), t_total);
    return 0;
}

}  // namespace

RunCommand add_stretch_command(CLI::App& app) {
    auto req = std::make_shared<StretchRequest>();
    auto opt = std::make_shared<StretchRequest>();  // holds plain values; optionals set in run
    auto* cmd = app.add_subcommand(
        "stretch", "Change the duration of IN to an exact length, keeping its pitch and texture");
    cmd->add_option("IN", req->input,
                    "input (audio: WAV, FLAC, OGG, AIFF, '-' for a WAV on standard input, or the audio of "
                    "any media file FFmpeg reads; motion: BVH, CSV)")
        ->required();
    cmd->add_option("OUT", req->output, "output; the container follows its extension")->required();
    auto* factor = cmd->add_option("--factor", opt->factor.emplace(),
                                   "output duration = R x input duration (audio: 0.25 .. 4)")
                       ->type_name("R");
    auto* duration = cmd->add_option("--duration", opt->duration.emplace(),
                                     "output duration in seconds (with --timemap: where the "
                                     "map's end is placed)")
                         ->type_name("S");
    auto* length =
        cmd->add_option("--length", opt->length.emplace(), "output length in samples")->type_name("N");
    auto* timemap = cmd->add_option("--timemap", opt->timemap.emplace(),
                                    "time map file: CSV lines input_s,output_s or JSON "
                                    "{\"points\": [[in, out], ...]}")
                        ->type_name("FILE");
    add_threads_option(cmd, req->threads);
    cmd->add_option("--window", req->window,
                    "fixed window length in samples (the paper's WS); default: adaptive")
        ->type_name("N");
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

    return [req, opt, factor, duration, length, timemap]() {
        StretchRequest r = *req;
        if (factor->count()) r.factor = *opt->factor;
        if (duration->count()) r.duration = *opt->duration;
        if (length->count()) r.length = *opt->length;
        if (timemap->count()) r.timemap = *opt->timemap;
        if (is_motion_path(r.input)) return run_stretch_motion(r);
        return run_stretch_audio(r);
    };
}

}  // namespace tfwarp
