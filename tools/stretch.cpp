// tfwarp stretch IN OUT: change a stream's duration to an exact length.
#include <cstdio>
#include <memory>

#include <nlohmann/json.hpp>

#include "av/atomic_file.hpp"
#include "av/audio_file.hpp"
#include "av/error.hpp"
#include "av/text_file.hpp"
#include "commands.hpp"
#include "motion_commands.hpp"
#include "stopwatch.hpp"
#include "stream_kind.hpp"
#include "stretch_target.hpp"
#include "warp/audio_analysis.hpp"
#include "warp/planner.hpp"
#include "warp/warp.hpp"

namespace tfwarp {
namespace {

// Audio keeps its quality within these ratios of output to input duration.
constexpr double kAudioMinRatio = 0.25, kAudioMaxRatio = 4.0;

int run_stretch_audio(const StretchRequest& r) {
    check_stretch_options(r);
    av::check_output_path(r.input, r.output);
    if (!r.report.empty()) {
        if (r.report == r.output) throw av::Error(r.report + ": the report would overwrite the output");
        av::check_output_path(r.input, r.report);
    }

    Stopwatch clock;
    const av::AudioFile in = av::read_audio_file(r.input);
    const double t_read = clock.lap_ms();
    av::audio_format_for_path(r.output, in.format);  // an unwritable format fails before the work
    const warp::Track& track = in.track;
    const StretchTarget target = resolve_stretch_target(r, track.frames(), track.rate,
                                                        kAudioMinRatio, kAudioMaxRatio, "audio");
    if (r.window > 0 && (r.window < 2 || static_cast<std::size_t>(r.window) > track.frames()))
        throw av::Error("--window " + std::to_string(r.window) +
                        " must be between 2 and the input's length (" +
                        std::to_string(track.frames()) + " frames)");

    warp::AudioAnalysisParams analysis_params;
    analysis_params.fixed_window = static_cast<std::size_t>(r.window);
    const warp::Analysis analysis = warp::analyse_audio(track, analysis_params);
    const double t_analyse = clock.lap_ms();
    const warp::Plan plan = warp::plan_warp(analysis.partition, analysis.cost, target.map,
                                            track.rate, target.output_frames);
    const double t_plan = clock.lap_ms();
    const warp::Track out = warp::apply_plan(track, plan);
    const double t_warp = clock.lap_ms();
    if (out.frames() != target.output_frames || out.channel_count() != track.channel_count())
        throw av::Error("internal error: the warp produced " + std::to_string(out.frames()) +
                        " frames in " + std::to_string(out.channel_count()) + " channels, not " +
                        std::to_string(target.output_frames) + " in " +
                        std::to_string(track.channel_count()));
    const av::AudioWriteResult written = av::write_audio_file(r.output, out, in.format);
    const double t_write = clock.lap_ms();
    const double t_total = clock.total_ms();

    const std::size_t jumps = plan.jump_count();
    if (!r.report.empty()) {
        nlohmann::json report;
        report["input"] = r.input;
        report["output"] = r.output;
        report["input_frames"] = track.frames();
        report["input_seconds"] = track.seconds();
        report["output_frames"] = out.frames();
        report["output_seconds"] = out.seconds();
        report["ratio"] = out.seconds() / track.seconds();
        report["rate"] = track.rate;
        report["channels"] = track.channel_count();
        report["input_format"] = av::audio_format_name(in.format);
        report["output_format"] = av::audio_format_name(written.format);
        report["window_mode"] = r.window > 0 ? "fixed" : "adaptive";
        report["input_windows"] = analysis.partition.window_count();
        report["output_windows"] = plan.windows.size();
        report["jumps"] = jumps;
        report["clipped_samples"] = written.clipped_samples;
        report["timing_ms"] = {{"read", t_read},   {"analyse", t_analyse}, {"plan", t_plan},
                               {"warp", t_warp},   {"write", t_write},     {"total", t_total}};
        av::write_text_file(r.report, report.dump(2) + "\n");
    }

    const std::string clipped_note =
        written.clipped_samples
            ? ", " + std::to_string(written.clipped_samples) + " samples clipped"
            : std::string();
    std::printf(
        "%s -> %s: %.3f s -> %.3f s (x%s), %zu -> %zu frames at %s Hz, %zu channel%s, %s; "
        "%zu windows in, %zu out, %zu jumps%s; %.0f ms\n",
        r.input.c_str(), r.output.c_str(), track.seconds(), out.seconds(),
        format_number(out.seconds() / track.seconds()).c_str(), track.frames(), out.frames(),
        format_number(track.rate).c_str(), track.channel_count(),
        track.channel_count() == 1 ? "" : "s", av::audio_format_name(written.format).c_str(),
        analysis.partition.window_count(), plan.windows.size(), jumps,
        clipped_note.c_str(), t_total);
    return 0;
}

}  // namespace

RunCommand add_stretch_command(CLI::App& app) {
    auto req = std::make_shared<StretchRequest>();
    auto opt = std::make_shared<StretchRequest>();  // holds plain values; optionals set in run
    auto* cmd = app.add_subcommand(
        "stretch", "Change the duration of IN to an exact length, keeping its pitch and texture");
    cmd->add_option("IN", req->input, "input (audio: WAV, FLAC, OGG, AIFF)")->required();
    cmd->add_option("OUT", req->output, "output; the container follows its extension")->required();
    auto* factor = cmd->add_option("--factor", opt->factor.emplace(),
                                   "output duration = R x input duration (audio: 0.25 .. 4)")
                       ->type_name("R");
    auto* duration = cmd->add_option("--duration", opt->duration.emplace(),
                                     "output duration in seconds (with --timemap: where the "
                                     "map's end is placed)")
                         ->type_name("S");
    auto* length = cmd->add_option("--length", opt->length.emplace(), "output length in samples")
                       ->type_name("N");
    auto* timemap = cmd->add_option("--timemap", opt->timemap.emplace(),
                                    "time map file: CSV lines input_s,output_s or JSON "
                                    "{\"points\": [[in, out], ...]}")
                        ->type_name("FILE");
    cmd->add_option("--window", req->window,
                    "fixed window length in samples (the paper's WS); default: adaptive")
        ->type_name("N");
    cmd->add_option("--report", req->report, "write what was done as JSON")->type_name("FILE.json");
    cmd->add_option("--root", req->root, "motion: root travel (travel) or none (inplace)")
        ->check(CLI::IsMember({"travel", "inplace"}));
    cmd->add_option("--groups", req->groups, "motion: joint groups {\"name\": [joints]}")->type_name("FILE.json");
    cmd->add_option("--method", req->method, "motion: lct (whole cycles) or resample (plain time resampling)")
        ->check(CLI::IsMember({"lct", "resample"}));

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
