// The motion side of stretch, cycle, info and loop: BVH and CSV files read and written here,
// the work done by warp::MotionStretcher (warp/motion_stretcher.hpp).
#include "motion_commands.hpp"

#include <cmath>
#include <cstdio>
#include <utility>

#include "av/error.hpp"
#include "av/file_set.hpp"
#include "av/motion_clip.hpp"
#include "av/text_file.hpp"
#include "motion_input.hpp"
#include "motion_report.hpp"
#include "stage_progress.hpp"
#include "stretch_target.hpp"
#include "warp/motion_stretcher.hpp"
#include "warp/stopwatch.hpp"

namespace tfwarp {
namespace {

std::string window_note(const warp::MotionCycleSummary& a, bool fixed) {
    std::string s;
    if (a.cycle_found)
        s = "cycle " + format_number(std::round(a.cycle_frames * 10) / 10) + " frames (" + a.driving_group +
            ")";
    else
        s = "no clear cycle found";
    s += fixed ? ", window " + std::to_string(a.window_frames) + " frames (--window)"
               : ", window " + std::to_string(a.window_frames) + " frames";
    return s;
}

MotionStretchReport stretch_report(const StretchRequest& request, const LoadedMotion& m,
                                   const warp::MotionStretchResult& s) {
    MotionStretchReport j;
    j.input = request.input;
    j.output = request.output;
    j.input_frames = m.stretcher->input_frames();
    j.output_frames = s.raw.frames();
    j.rate = m.stretcher->rate();
    j.method = request.method;
    j.root = request.root;
    j.cycle_found = s.cycle.cycle_found;
    j.cycle_frames = s.cycle.cycle_frames;
    j.window_frames = s.cycle.window_frames;
    j.input_windows = s.cycle.input_windows;
    j.output_windows = s.output_windows;
    j.jumps = s.jumps;
    j.window_bounds = s.cycle.bounds;
    j.window_cost = s.cycle.window_cost;
    j.threads = m.threads;
    j.input_turn_degrees = s.input_turn_degrees;
    j.output_turn_degrees = s.output_turn_degrees;
    j.planned_turn_degrees = s.planned_turn_degrees;
    j.turn_kept = s.turn_kept;
    j.turn_scale = s.turn_scale;
    j.planted_root_shift = s.planted_root_shift;
    j.feet = request.feet;
    j.foot_contacts = s.foot_contacts;
    j.foot_contacts_held = s.foot_contacts_held;
    j.foot_frames_changed = s.foot_frames_changed;
    j.timing_ms = {
        m.read_ms, s.timing.curves, s.timing.analyse, s.timing.warp, s.timing.euler, s.timing.feet, 0.0, 0.0};
    return j;
}

// Said when the copies could not carry the difference (or the turn was kept out of them).
void print_turn_note(const warp::MotionStretchResult& s) {
    if (s.turn_kept)
        std::fprintf(stderr,
                     "tfwarp: note: the repeated cycles turn too (%.0f degrees where the input turns %.0f); "
                     "their turn was taken out, so the output turns %.0f degrees\n",
                     s.planned_turn_degrees, s.input_turn_degrees, s.output_turn_degrees);
    else if (std::abs(s.output_turn_degrees - s.input_turn_degrees) > 45.0)
        std::fprintf(stderr, "tfwarp: note: the output turns %.0f degrees where the input turns %.0f\n",
                     s.output_turn_degrees, s.input_turn_degrees);
}

void print_stretch_summary(const StretchRequest& request, const LoadedMotion& m,
                           const warp::MotionStretchResult& s) {
    const bool resample = request.method == "resample";
    const std::string windows = resample ? ""
                                         : std::to_string(s.cycle.input_windows) + " windows in, " +
                                               std::to_string(s.output_windows) + " out, " +
                                               std::to_string(s.jumps) + " jumps";
    std::printf("%s -> %s: %zu -> %zu frames at %s fps (%.3f s -> %.3f s), %s; %s%s\n", request.input.c_str(),
                request.output.c_str(), m.stretcher->input_frames(), s.raw.frames(),
                format_number(m.stretcher->rate()).c_str(), m.stretcher->input_seconds(), s.raw.seconds(),
                window_note(s.cycle, request.window > 0).c_str(), resample ? "resampled" : "",
                windows.c_str());
}

}  // namespace

int run_stretch_motion(const StretchRequest& request, std::size_t* output_frames) {
    check_stretch_options(request);
    check_motion_output(request.input, request.output);
    av::declare_files({request.input, request.timemap.value_or(""), request.groups},
                      {request.output, request.report});
    if (request.method != "lct" && request.method != "resample")
        throw av::Error("--method " + request.method + ": expected lct or resample");
    warp::Stopwatch clock;
    StageProgress bar("tfwarp " + request.output, 3, !request.quiet && !quiet());
    LoadedMotion m = load_motion(
        request.input, {request.root, request.groups, request.feet, request.threads, request.window});
    bar.stage_done();
    clock.lap_ms();
    const StretchTarget target =
        resolve_stretch_target(request, m.stretcher->input_frames(), m.stretcher->rate(),
                               warp::kMotionMinRatio, warp::kMotionMaxRatio, "motion");
    check_window(request.window, m.stretcher->input_frames());
    const warp::MotionStretchResult s = request.method == "resample"
                                            ? m.stretcher->resample(target.map, target.output_frames)
                                            : m.stretcher->stretch(target.map, target.output_frames);
    bar.stage_done();
    clock.lap_ms();
    av::write_motion(request.output, m.stream, s.raw, m.threads);
    bar.finish();  // the bar's line ends before the notes and the summary
    const double t_write = clock.lap_ms();
    if (!request.quiet) print_turn_note(s);
    if (!request.report.empty()) {
        MotionStretchReport report = stretch_report(request, m, s);
        report.timing_ms.write = t_write;
        report.timing_ms.total = clock.total_ms();
        av::write_text_file(request.report, nlohmann::json(report).dump(2) + "\n");
    }
    if (output_frames) *output_frames = s.raw.frames();
    if (!request.quiet && !quiet()) print_stretch_summary(request, m, s);
    return 0;
}

int run_cycle_motion(const CycleRequest& request) {
    const LoadedMotion m = load_motion(request.input, {"travel", "", "lock", request.threads, 0});
    warp::MotionCycleSearch search;
    if (request.min_seconds) search.min_seconds = *request.min_seconds;
    if (request.max_seconds) search.max_seconds = *request.max_seconds;
    warp::check_motion_cycle_search(search);
    const warp::MotionCycles a = m.stretcher->find_cycles(search);
    const double rate = m.stretcher->rate();
    if (request.json) {
        MotionCycleReport out;
        out.input = request.input;
        out.rate = rate;
        out.frames = m.stretcher->input_frames();
        out.groups_from = a.groups_from;
        out.found = a.cycle.cycle_found;
        out.cycle_frames = a.cycle.cycle_found ? a.cycle.cycle_frames : 0.0;
        out.cycle_seconds = a.cycle.cycle_found ? a.cycle.cycle_frames / rate : 0.0;
        out.driving_group = a.cycle.driving_group;
        out.driving_reason = a.cycle.driving_reason;
        for (const warp::GroupCycleSummary& g : a.groups)
            out.groups.push_back(
                {g.name, g.curves, g.found, g.frames, g.seconds, g.confidence, g.from_gait, g.own_frames});
        std::printf("%s\n", nlohmann::json(out).dump(2).c_str());
        return 0;
    }
    for (const warp::GroupCycleSummary& g : a.groups) {
        if (g.found && !g.from_gait.empty())
            std::printf(
                "%-10s cycle %6.2f frames (%.3f s), confidence %.2f: the %s cycle, which its curves "
                "support (their own strongest lag, %.2f frames, is a harmonic)\n",
                g.name.c_str(), g.frames, g.seconds, g.confidence, g.from_gait.c_str(), g.own_frames);
        else if (g.found)
            std::printf("%-10s cycle %6.2f frames (%.3f s), confidence %.2f\n", g.name.c_str(), g.frames,
                        g.seconds, g.confidence);
        else
            std::printf("%-10s no clear cycle (best confidence %.2f)\n", g.name.c_str(), g.confidence);
    }
    if (a.cycle.cycle_found)
        std::printf("%s: cycle %.2f frames (%.3f s at %s fps), from the %s group (%s)\n",
                    request.input.c_str(), a.cycle.cycle_frames, a.cycle.cycle_frames / rate,
                    format_number(rate).c_str(), a.cycle.driving_group.c_str(),
                    a.cycle.driving_reason.c_str());
    else
        std::printf("%s: no clear cycle between %s and %s s\n", request.input.c_str(),
                    format_number(search.min_seconds).c_str(), format_number(search.max_seconds).c_str());
    return 0;
}

int run_info_motion(const InfoRequest& request) {
    std::vector<std::string> warnings;
    const av::MotionClip s = av::read_motion(request.input, 0, &warnings);
    for (const std::string& w : warnings) std::fprintf(stderr, "tfwarp: warning: %s\n", w.c_str());
    const bool bvh = s.format == av::MotionFormat::Bvh;
    if (request.json) {
        const MotionInfoReport report{request.input,         "motion",           bvh ? "bvh" : "csv",
                                      s.raw.frames(),        s.raw.rate,         s.raw.seconds(),
                                      s.raw.channel_count(), s.bvh.joints.size()};
        nlohmann::json out = report;
        if (!bvh) out.erase("joints");
        std::printf("%s\n", out.dump(2).c_str());
    } else {
        std::printf("%s: motion (%s), %.3f s, %zu frames at %s fps, %zu channels%s\n", request.input.c_str(),
                    bvh ? "BVH" : "CSV", s.raw.seconds(), s.raw.frames(), format_number(s.raw.rate).c_str(),
                    s.raw.channel_count(),
                    bvh ? (", " + std::to_string(s.bvh.joints.size()) + " joints").c_str() : "");
    }
    return 0;
}

namespace {

// A loop keeps the cycles' turn as it keeps their travel (it is not straightened): a player that
// carries the root's motion on continues both at the wrap. Said, since one that plays the frames
// as they are snaps the heading back there as it does the position.
void print_loop_turn_note(double turn) {
    if (std::abs(turn) > 45.0)
        std::fprintf(stderr,
                     "tfwarp: note: the loop turns %.0f degrees (its cycles turn, as the input does there): "
                     "with root motion on its heading and position continue at the wrap; played frame by "
                     "frame on repeat both snap back\n",
                     turn);
}

}  // namespace

int run_loop_motion(const LoopRequest& request) {
    check_motion_output(request.input, request.output);
    av::declare_files({request.input, request.groups}, {request.output});
    StageProgress bar("tfwarp " + request.output, 3, !quiet());
    LoadedMotion m = load_motion(
        request.input, {request.root, request.groups, request.feet, request.threads, request.window});
    bar.stage_done();
    check_window(request.window, m.stretcher->input_frames());
    warp::MotionLoopResult loop;
    try {
        loop = m.stretcher->loop(static_cast<std::size_t>(request.cycles));
    } catch (const warp::NoCycleError& e) {
        throw av::Error(request.input + ": " + e.what());
    }
    bar.stage_done();
    av::write_motion(request.output, m.stream, loop.raw, m.threads);
    bar.finish();  // the bar's line ends before the summary
    const std::string root_note = m.stream.skeleton.joints.empty() ? "" : ", root " + request.root;
    // The loop's length follows the measured cycle (126.4 frames for 4 of 31.6 round to 127),
    // so say the frames a cycle it really has, not the window's whole-frame length.
    std::printf(
        "%s -> %s: %lld cycle%s%s from frame %zu, %zu frames (%.2f a cycle) at %s fps (%.3f s), %s%s\n",
        request.input.c_str(), request.output.c_str(), request.cycles, request.cycles == 1 ? "" : "s",
        loop.distinct < loop.cycles ? " (the input's best cycle, repeated: it holds fewer)" : "", loop.begin,
        loop.raw.frames(), static_cast<double>(loop.raw.frames()) / static_cast<double>(request.cycles),
        format_number(loop.raw.rate).c_str(), loop.raw.seconds(),
        window_note(loop.cycle, request.window > 0).c_str(), root_note.c_str());
    print_loop_turn_note(loop.turn_degrees);
    return 0;
}

}  // namespace tfwarp
