// tfwarp align GUIDE DUB OUT: DUB warped so that its timing follows GUIDE (design §7).
#include <cstdio>
#include <limits>
#include <memory>

#include "align_segments.hpp"
#include "audio_file_warp.hpp"
#include "av/audio_file.hpp"
#include "av/error.hpp"
#include "av/file_set.hpp"
#include "av/film.hpp"
#include "av/time_map_file.hpp"
#include "film_commands.hpp"
#include "motion_input.hpp"
#include "motion_retime.hpp"
#include "option_checks.hpp"
#include "report_json.hpp"
#include "reports.hpp"
#include "stretch_target.hpp"
#include "sync_audio_input.hpp"
#include "sync_commands.hpp"
#include "warp/audio_stretcher.hpp"
#include "warp/dtw.hpp"
#include "warp/features.hpp"
#include "warp/stopwatch.hpp"
#include "warp/stretch_limits.hpp"
#include "worker_threads.hpp"

namespace tfwarp {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

void check_request(const AlignRequest& request) {
    check_film_only_options(request.output, request.film);
    if (!request.retime_motion.empty() && request.retime_motion.size() != 2)
        throw av::Error("--retime-motion takes two files: IN.bvh|IN.csv OUT.bvh|OUT.csv");
    const std::string motion_in = request.retime_motion.empty() ? "" : request.retime_motion[0];
    const std::string motion_out = request.retime_motion.empty() ? "" : request.retime_motion[1];
    av::declare_files({request.guide, request.dub, request.map_in, motion_in},
                      {request.output, request.report, request.map_out, motion_out});
    if (!request.retime_motion.empty()) {
        check_motion_output(motion_in, motion_out);
        // Read the motion now: a bad one must fail before any output is written.
        probe_motion_file(request.retime_motion[0]);
    }
}

double seconds_of(const av::AudioInfo& info) { return static_cast<double>(info.frames) / info.rate; }

// A map saved by an earlier run (--map-in), checked against the rates audio is warped at.
warp::TimeMap read_map_in(const AlignRequest& request, double dub_seconds) {
    const warp::TimeMap map = av::read_time_map(request.map_in, dub_seconds);
    if (map.min_rate() < warp::kAudioMinRatio || map.max_rate() > warp::kAudioMaxRatio)
        throw av::Error(request.map_in + ": local rates " + format_number(map.min_rate()) + " .. " +
                        format_number(map.max_rate()) + " are out of range " +
                        format_number(warp::kAudioMinRatio) + " .. " + format_number(warp::kAudioMaxRatio) +
                        " for audio");
    return map;
}

// DUB aligned to GUIDE by their features (warp::align_features); the alignment's members of the
// report filled in and the times of its phases added to `timing`.
warp::TimeMap align_dub(const AlignRequest& request, AudioFileInput& guide, AudioFileInput& dub,
                        warp::Stopwatch& clock, AlignReport& report, AlignTiming& timing) {
    // The features' pass over both files is the long part of an alignment; the warp that
    // follows has its own bar.
    ProgressBarParams bar_params;
    bar_params.enabled = !quiet();
    ProgressBar bar("tfwarp align: reading guide and dub", bar_params);
    const double total = report.guide_seconds + report.dub_seconds;
    const auto guide_stream = push_features(guide, "guide", {}, {&bar, 0, total});
    const auto dub_stream = push_features(dub, "dub", {}, {&bar, report.guide_seconds, total});
    const warp::TakeFeatures takes = warp::finish_at_shared_floor(*guide_stream, *dub_stream);
    const warp::FeatureFrames &fg = takes.guide, &fd = takes.dub;
    bar.finish();
    timing.features = clock.lap_ms();
    warp::DtwParams dp;
    dp.max_shift_seconds = request.max_shift;
    dp.max_rate = request.max_rate;
    for (const SecondsRange& p : request.protect) dp.protect.push_back({p.begin, p.end});
    const warp::Alignment al = warp::align_features(fg, fd, report.guide_seconds, report.dub_seconds, dp);
    timing.dtw = clock.lap_ms();
    report.confidence = al.confidence;
    report_segments(al.segments, report);
    // The offset the map applies (guide - dub), every 0.1 s of the dub.
    report.offset_curve_ms.emplace();
    for (double t = 0; t <= report.dub_seconds + 1e-9; t += 0.1)
        report.offset_curve_ms->push_back({t, 1000.0 * (al.map.output_of_input(t) - t)});
    report.max_shift_seconds = request.max_shift;
    report.max_rate = request.max_rate;
    report.protect.emplace();
    for (const auto& p : dp.protect) report.protect->push_back({p.begin_seconds, p.end_seconds});
    return al.map;
}

// Below --min-confidence the dub is taken as unrelated: refused (the report says so) unless
// --force, which writes it with a warning.
void check_match(const AlignRequest& request, double confidence, AlignReport& report) {
    if (confidence >= request.min_confidence) return;
    char buf[256];
    if (!request.force) {
        report.written = false;
        if (!request.report.empty()) write_report(request.report, report);
        av::commit_staged_outputs();  // the report says why nothing else was written
        std::snprintf(buf, sizeof buf,
                      "%s does not match %s: confidence %.2f (below %.2f); nothing written "
                      "(--force writes it anyway)",
                      request.dub.c_str(), request.guide.c_str(), confidence, request.min_confidence);
        throw av::Error(buf);
    }
    std::snprintf(buf, sizeof buf,
                  "the dub does not match the guide (confidence %.2f); written because of --force",
                  confidence);
    report.warnings.push_back(buf);
}

// The dub read again block by block and warped as `stretch` does: a map is applied the same
// streaming way whichever command computed it.
AudioFileWarpResult warp_dub(const AlignRequest& request, AudioFileInput& dub, const warp::TimeMap& map) {
    const double rate = dub.info().rate;
    const auto output_frames = static_cast<std::size_t>(std::llround(map.output_seconds() * rate));
    AudioFileWarpParams params;
    params.threads = threads_or_default(request.threads);
    if (!request.map_in.empty())
        params.before_commit = [&](float peak) { refuse_silence(request.dub, "dub", peak); };
    return warp_audio_file(dub, request.output,
                           warp::OutputClock::from_map(map, rate, dub.info().frames, output_frames),
                           output_frames, params);
}

void report_output(const AudioFileWarpResult& done, double rate, AlignReport& report) {
    report.written = true;
    report.output_frames = done.output_frames;
    report.output_seconds = static_cast<double>(done.output_frames) / rate;
    report.duration_error_samples = static_cast<double>(done.output_frames) - report.guide_seconds * rate;
    report.clipped_samples = done.written.clipped_samples;
    report.jumps = done.stats.jumps;
    report.sections = done.stats.sections;
}

void print_summary(const AlignRequest& request, const AlignReport& report, const warp::TimeMap& map,
                   bool matched, double total_ms) {
    for (const std::string& w : report.warnings) std::fprintf(stderr, "tfwarp: warning: %s\n", w.c_str());
    const std::size_t poor = report.warnings.size() - (matched ? 0 : 1);
    std::fprintf(summary_file(),
                 "%s -> %s: follows %s; %.3f s -> %.3f s (guide %.3f s), local rate %.2f .. %.2f, "
                 "confidence %.2f, %zu poor segment%s; %.0f ms\n",
                 request.dub.c_str(), request.output.c_str(), request.guide.c_str(), report.dub_seconds,
                 *report.output_seconds, report.guide_seconds, map.min_rate(), map.max_rate(),
                 report.confidence.value_or(1.0), poor, poor == 1 ? "" : "s", total_ms);
    if (report.retime_motion)
        std::fprintf(summary_file(), "%s -> %s: retimed to follow the dub, %zu -> %zu frames at %s fps\n",
                     report.retime_motion->input.c_str(), report.retime_motion->output.c_str(),
                     report.retime_motion->input_frames, report.retime_motion->output_frames,
                     format_number(report.retime_motion->rate).c_str());
}

int run_align(const AlignRequest& request) {
    check_request(request);
    warp::Stopwatch clock;
    AudioFileInput guide = open_sync_input(request.guide, "guide", request.film.stream);
    AudioFileInput dub = open_sync_input(request.dub, "dub");
    AlignTiming timing;
    timing.read = clock.lap_ms();
    AlignReport report;
    report.guide = request.guide;
    report.dub = request.dub;
    report.output = request.output;
    report.guide_seconds = seconds_of(guide.info());
    report.dub_seconds = seconds_of(dub.info());
    report.guide_rate = guide.info().rate;
    report.dub_rate = dub.info().rate;
    if (!request.map_in.empty()) report.map_in = request.map_in;

    const warp::TimeMap map = request.map_in.empty() ? align_dub(request, guide, dub, clock, report, timing)
                                                     : read_map_in(request, report.dub_seconds);
    report.map_points = map_points_of(map);
    const double confidence = report.confidence.value_or(1.0);
    check_match(request, confidence, report);

    const AudioFileWarpResult done =
        av::is_film_path(request.output) ? lay_aligned_dub(request, dub, map) : warp_dub(request, dub, map);
    timing.warp = clock.lap_ms() - done.write_ms;
    if (!request.map_out.empty()) av::write_time_map(request.map_out, map);
    if (!request.retime_motion.empty()) {
        // The motion was made for the guide; it must now follow the dub: dub time -> guide time
        // is exactly "new time -> old time".
        const RetimeResult retimed =
            retime_motion_file(request.retime_motion[0], request.retime_motion[1], map);
        report.retime_motion =
            RetimeMotionReport{{retimed}, request.retime_motion[0], request.retime_motion[1]};
    }
    timing.write = clock.lap_ms() + done.write_ms;
    report_output(done, dub.info().rate, report);
    timing.total = clock.total_ms();
    report.timing_ms = timing;
    if (!request.report.empty()) write_report(request.report, report);
    print_summary(request, report, map, confidence >= request.min_confidence, clock.total_ms());
    return 0;
}

}  // namespace

RunCommand add_align_command(CLI::App& app) {
    auto req = std::make_shared<AlignRequest>();
    auto* cmd = app.add_subcommand("align", "Warp DUB so that its timing follows GUIDE (dubbing, lip-sync)");
    cmd->add_option("GUIDE", req->guide, "guide take: audio, or a video whose audio is used")->required();
    cmd->add_option("DUB", req->dub, "the take to warp: audio, or the audio of a video")->required();
    cmd->add_option("OUT", req->output, "warped dub: audio, or GUIDE's film with the dub as its audio")
        ->required();
    cmd->add_option("--stream", req->film.stream, "GUIDE's dialogue stream (as ffprobe numbers them)")
        ->type_name("N");
    add_film_audio_options(cmd, req->film);
    cmd->add_option("--max-shift", req->max_shift, "how far (s) the timing may wander from a uniform fit")
        ->capture_default_str()
        ->type_name("S")
        ->check(finite_number({0.0, kInfinity, true, "a positive number of seconds"}));
    cmd->add_option("--max-rate", req->max_rate, "largest local stretch or squeeze, > 1, <= 4")
        ->capture_default_str()
        ->type_name("R")
        ->check(finite_number({1.0, 4.0, true, "greater than 1 and at most 4"}));
    cmd->add_option("--map-out", req->map_out,
                    "write the map dub time -> guide time (CSV, or JSON by extension)")
        ->type_name("F.csv|F.json");
    auto* map_in =
        cmd->add_option("--map-in", req->map_in, "apply this saved map instead of aligning")->type_name("F");
    cmd->add_option("--protect", req->protect, "keep this region of the dub (seconds) at rate 1; repeatable")
        ->type_name("A-B")
        ->check(seconds_range("seconds of the dub"))
        ->excludes(map_in);
    cmd->add_option("--retime-motion", req->retime_motion,
                    "retime a motion/parameter track made for GUIDE so that it follows DUB")
        ->expected(2)
        ->type_name("IN OUT");
    cmd->add_option("--report", req->report, "write the alignment, its quality and timings as JSON")
        ->type_name("F.json");
    cmd->add_option("--min-confidence", req->min_confidence, "below this the dub is taken as unrelated")
        ->capture_default_str();
    cmd->add_flag("--force", req->force, "write the output even when the dub does not match the guide");
    add_threads_option(cmd, req->threads);
    return [req]() { return run_align(*req); };
}

}  // namespace tfwarp
