// The motion side of stretch, cycle, info and loop: BVH and CSV files through rotation-safe
// curves (warp/motion_curves.hpp), joint groups and the shared cycle plan (warp/motion_plan.hpp).
#include "motion_commands.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <future>
#include <utility>

#include <nlohmann/json.hpp>

#include "av/atomic_file.hpp"
#include "av/error.hpp"
#include "av/motion_stream.hpp"
#include "av/text_file.hpp"
#include "heap_reserve.hpp"
#include "stopwatch.hpp"
#include "stretch_target.hpp"
#include "warp/error.hpp"
#include "warp/foot_lock.hpp"
#include "warp/heading.hpp"
#include "warp/joint_groups.hpp"
#include "warp/motion_plan.hpp"
#include "warp/turn_budget.hpp"
#include "worker_threads.hpp"

namespace tfwarp {
namespace {

// Motion keeps its cadence for any ratio; the limits only catch typing errors.
constexpr double kMotionMinRatio = 0.1, kMotionMaxRatio = 20.0;

struct LoadedMotion {
    av::MotionStream stream;
    warp::MotionCurves curves;
    warp::JointGrouping grouping;
    std::vector<warp::ChannelGroup> groups;
    double read_ms = 0, curves_ms = 0;  // for the report's timing
};

warp::RootMode root_mode(const std::string& root) {
    if (root == "travel") return warp::RootMode::Travel;
    if (root == "inplace") return warp::RootMode::InPlace;
    throw av::Error("--root " + root + ": expected travel or inplace");
}

// threads: for the per-joint conversions and the BVH text both ways.
LoadedMotion load_motion(const std::string& path, const std::string& root, const std::string& groups_file,
                         unsigned threads) {
    LoadedMotion m;
    Stopwatch clock;
    std::error_code size_error;
    const std::uintmax_t file_bytes = std::filesystem::file_size(path, size_error);
    prepare_heap_for_motion(size_error ? 0 : file_bytes);  // before the first big buffer
    std::vector<std::string> warnings;
    m.stream = av::read_motion(path, 0, &warnings, threads);
    for (const std::string& w : warnings) std::fprintf(stderr, "tfwarp: warning: %s\n", w.c_str());
    warp::MotionCurveParams params;
    params.root = root_mode(root);
    params.threads = threads;
    if (m.stream.raw.frames() == 0) throw av::Error(path + ": the motion has no frames");
    m.read_ms = clock.lap_ms();
    m.curves = warp::motion_to_curves(m.stream.skeleton, m.stream.raw, params);
    m.curves_ms = clock.lap_ms();
    if (m.stream.skeleton.joints.empty()) {
        warp::ChannelGroup all{"curves", {}, false};
        for (std::size_t c = 0; c < m.curves.track.channel_count(); ++c) all.channels.push_back(c);
        m.groups.push_back(all);
        return m;
    }
    if (!groups_file.empty()) {
        try {
            m.grouping =
                warp::explicit_joint_groups(m.stream.skeleton, av::read_joint_groups_json(groups_file));
        } catch (const warp::Error& e) {
            throw av::Error(groups_file + ": " + e.what());
        }
    } else {
        m.grouping = warp::automatic_joint_groups(m.stream.skeleton);
    }
    for (const warp::JointGroup& g : m.grouping.groups) {
        warp::ChannelGroup cg{g.name, warp::curves_of_joints(m.curves.layout, g.joints),
                              g.name.find("leg") != std::string::npos};
        if (!cg.channels.empty()) m.groups.push_back(std::move(cg));
    }
    return m;
}

// The plan settings of `curves` (the rate flags come with the layout, so every command gets them).
warp::MotionPlanParams plan_params(long long window, const warp::MotionCurves& curves) {
    const std::size_t frames = curves.track.frames();
    warp::MotionPlanParams p;
    p.rate_curves = warp::rate_curve_flags(curves.layout);
    p.threads = curves.layout.params.threads;
    if (window < 0) throw av::Error("--window " + std::to_string(window) + " must be >= 0");
    if (window > 0 && (window < 4 || static_cast<std::size_t>(window) > frames))
        throw av::Error("--window " + std::to_string(window) + " must be between 4 and the input's length (" +
                        std::to_string(frames) + " frames)");
    p.fixed_window = static_cast<std::size_t>(window);
    return p;
}

void check_feet_option(const std::string& feet) {
    if (feet != "lock" && feet != "free") throw av::Error("--feet " + feet + ": expected lock or free");
}

// The legs whose planted feet the foot-locking pass after the warp holds (warp/foot_lock.hpp);
// none (--feet free, CSV, resample) locks nothing.
warp::FootContactLegs contact_legs(const std::string& feet, bool warped, const LoadedMotion& m) {
    check_feet_option(feet);
    if (feet == "free" || !warped) return {};
    return warp::find_contact_legs(m.stream.skeleton, m.stream.raw, m.curves.layout.params.up_axis);
}

// What the input's planted feet do: the reference the foot-locking pass holds them to.
warp::FootContactReference foot_reference(const warp::FootContactLegs& legs, const LoadedMotion& m) {
    return warp::measure_foot_contacts(m.stream.skeleton, m.stream.raw, legs, m.curves.layout.params.up_axis);
}

std::string window_note(const warp::MotionAnalysis& a, const std::string& fixed_option_name, bool fixed) {
    std::string s;
    if (a.cycle_found)
        s = "cycle " + format_number(std::round(a.cycle_frames * 10) / 10) + " frames (" +
            a.groups[a.driving_group].group.name + ")";
    else
        s = "no clear cycle found";
    s += fixed ? ", window " + std::to_string(a.window) + " frames (" + fixed_option_name + ")"
               : ", window " + std::to_string(a.window) + " frames";
    return s;
}

}  // namespace

int run_stretch_motion(const StretchRequest& r) {
    check_stretch_options(r);
    av::check_output_path(r.input, r.output);
    if (r.method != "lct" && r.method != "resample")
        throw av::Error("--method " + r.method + ": expected lct or resample");
    Stopwatch clock;
    LoadedMotion m = load_motion(r.input, r.root, r.groups, threads_or_default(r.threads));
    clock.lap_ms();
    check_feet_option(r.feet);
    const warp::Track& curves = m.curves.track;  // after the warp: only its turning rate
    const std::size_t input_frames = curves.frames();
    const double input_seconds = curves.seconds();
    const StretchTarget target =
        resolve_stretch_target(r, input_frames, curves.rate, kMotionMinRatio, kMotionMaxRatio, "motion");
    const warp::MotionPlanParams params = plan_params(r.window, m.curves);
    // The input's foot contacts (from its channels) and the analysis (from its curves) read only
    // the input: on a second thread the contacts take no time of their own (100k frames: 90 ms
    // beside the analysis' 155). Same results for any thread count. The contacts read only the
    // channels of the legs' chains once the legs are found: the others are released first, and
    // the analysis' copy of the poses takes their memory instead of fresh pages (the curves hold
    // the motion now; writing needs only the layout).
    const warp::FootContactLegs legs = contact_legs(r.feet, r.method == "lct", m);
    for (std::size_t c = 0; c < m.stream.raw.channels.size(); ++c)
        if (!(c < legs.channels.size() && legs.channels[c]))
            std::vector<float>().swap(m.stream.raw.channels[c]);
    std::future<warp::FootContactReference> feet_job =
        std::async(params.threads > 1 ? std::launch::async : std::launch::deferred,
                   [&] { return foot_reference(legs, m); });
    const warp::MotionAnalysis analysis = warp::analyse_motion(curves, m.groups, params);
    const warp::FootContactReference feet = feet_job.get();
    m.stream.raw.channels = {};
    const double t_analyse = clock.lap_ms();

    warp::Track out_curves;
    std::size_t jumps = 0, output_windows = 0;
    warp::TurnBudget turn;
    std::vector<std::size_t> source;  // the input frame each output frame shows, for the feet
    if (r.method == "resample") {
        out_curves = warp::resample_motion(curves, target.map, target.output_frames, params.rate_curves);
    } else {
        // The input's curves are released as the output is made, which reuses their memory; only
        // its turning rate is read again (the turn kept, the report).
        std::vector<bool> keep(m.curves.layout.curves.size());
        for (std::size_t c = 0; c < keep.size(); ++c)
            keep[c] = m.curves.layout.curves[c].kind == warp::CurveKind::RootTurn;
        warp::MotionWarp w = warp::warp_motion_releasing_input(m.curves.track, keep, analysis, target.map,
                                                               target.output_frames, params);
        out_curves = std::move(w.curves);  // not a copy: 150 MB for a long clip
        jumps = w.plans.front().jump_count();
        output_windows = w.plans.front().windows.size();
        // The turn happens once: what the repeated (or dropped) windows add to it is taken back
        // out of them (warp/turn_budget.hpp); a clip that already turns as the input does is
        // left as it is.
        turn = warp::keep_input_turn(out_curves, m.curves.layout, curves, w.plans.front(), analysis.window);
        std::vector<char> repeated;
        warp::plan_sources(source, repeated, w.plans.front(), target.output_frames);
    }
    const double turn_out = warp::total_turn_degrees(m.curves.layout, out_curves);
    const double t_warp = clock.lap_ms();
    // In the curves' own buffers: no second 150 MB for a long clip.
    warp::Track raw = warp::curves_to_motion(m.stream.skeleton, m.curves.layout, std::move(out_curves));
    const double t_euler = clock.lap_ms();
    const double root_shift = warp::plant_stance_feet(raw, m.stream.skeleton, m.curves.layout, turn);
    const warp::FootLockReport held =
        warp::lock_feet(raw, m.stream.skeleton, feet, m.curves.layout.params.root,
                        m.curves.layout.travel_joint, false, source);
    const double t_feet = clock.lap_ms();
    av::write_motion(r.output, m.stream, raw, m.curves.layout.params.threads);
    const double t_write = clock.lap_ms();

    const std::string note = window_note(analysis, "--window", r.window > 0);
    const double turn_in = warp::total_turn_degrees(m.curves.layout, curves);
    // Said when the copies could not carry the difference (or the turn was kept out of them).
    if (!r.quiet && turn.applied)
        std::fprintf(
            stderr,
            "tfwarp: note: the repeated cycles turn too (%.0f degrees where the input turns %.0f); their "
            "turn was taken out, so the output turns %.0f degrees\n",
            turn.planned_degrees, turn_in, turn_out);
    else if (!r.quiet && std::abs(turn_out - turn_in) > 45.0)
        std::fprintf(stderr, "tfwarp: note: the output turns %.0f degrees where the input turns %.0f\n",
                     turn_out, turn_in);
    if (!r.report.empty()) {
        nlohmann::json report;
        report["input"] = r.input;
        report["output"] = r.output;
        report["input_frames"] = input_frames;
        report["output_frames"] = raw.frames();
        report["rate"] = curves.rate;
        report["method"] = r.method;
        report["root"] = r.root;
        report["cycle_found"] = analysis.cycle_found;
        report["cycle_frames"] = analysis.cycle_frames;
        report["window_frames"] = analysis.window;
        report["input_windows"] = analysis.partition.window_count();
        report["output_windows"] = output_windows;
        report["jumps"] = jumps;
        report["window_bounds"] = analysis.partition.bounds;
        report["window_cost"] = analysis.cost;
        report["threads"] = m.curves.layout.params.threads;
        report["input_turn_degrees"] = turn_in;
        report["output_turn_degrees"] = turn_out;
        report["planned_turn_degrees"] = r.method == "resample" ? turn_out : turn.planned_degrees;
        report["turn_kept"] = turn.applied;
        report["turn_scale"] = turn.scale;
        report["planted_root_shift"] = root_shift;
        report["feet"] = r.feet;
        report["foot_contacts"] = held.contacts;
        report["foot_contacts_held"] = held.held;
        report["foot_frames_changed"] = held.frames_changed;
        // Stages in order; "total" also holds the checks before the read.
        report["timing_ms"] = {{"read", m.read_ms}, {"curves", m.curves_ms},    {"analyse", t_analyse},
                               {"warp", t_warp},    {"euler", t_euler},         {"feet", t_feet},
                               {"write", t_write},  {"total", clock.total_ms()}};
        av::write_text_file(r.report, report.dump(2) + "\n");
    }
    if (!r.quiet) {
        std::printf("%s -> %s: %zu -> %zu frames at %s fps (%.3f s -> %.3f s), %s; %s%s\n", r.input.c_str(),
                    r.output.c_str(), input_frames, raw.frames(), format_number(curves.rate).c_str(),
                    input_seconds, raw.seconds(), note.c_str(), r.method == "resample" ? "resampled" : "",
                    r.method == "resample"
                        ? ""
                        : (std::to_string(analysis.partition.window_count()) + " windows in, " +
                           std::to_string(output_windows) + " out, " + std::to_string(jumps) + " jumps")
                              .c_str());
    }
    return 0;
}

int run_cycle_motion(const CycleRequest& r) {
    const LoadedMotion m = load_motion(r.input, "travel", "", threads_or_default(r.threads));
    warp::MotionPlanParams params;
    if (r.min_seconds) params.cycle.min_seconds = *r.min_seconds;
    if (r.max_seconds) params.cycle.max_seconds = *r.max_seconds;
    if (!(params.cycle.min_seconds > 0 && params.cycle.min_seconds < params.cycle.max_seconds))
        throw av::Error("the search range must be positive and increasing");
    const warp::MotionAnalysis a = warp::analyse_motion(m.curves.track, m.groups, params);
    const double rate = m.curves.track.rate;
    if (r.json) {
        nlohmann::json out;
        out["input"] = r.input;
        out["rate"] = rate;
        out["frames"] = m.curves.track.frames();
        out["groups_from"] =
            m.stream.skeleton.joints.empty() ? "curves" : warp::group_source_name(m.grouping.source);
        out["found"] = a.cycle_found;
        out["cycle_frames"] = a.cycle_found ? a.cycle_frames : 0.0;
        out["cycle_seconds"] = a.cycle_found ? a.cycle_frames / rate : 0.0;
        out["driving_group"] = a.cycle_found ? a.groups[a.driving_group].group.name : "";
        nlohmann::json groups = nlohmann::json::array();
        for (const warp::GroupCycle& g : a.groups)
            groups.push_back({{"name", g.group.name},
                              {"curves", g.group.channels.size()},
                              {"found", g.cycle.found},
                              {"cycle_frames", g.cycle.frames},
                              {"cycle_seconds", g.cycle.seconds},
                              {"confidence", g.cycle.confidence}});
        out["groups"] = groups;
        std::printf("%s\n", out.dump(2).c_str());
        return 0;
    }
    for (const warp::GroupCycle& g : a.groups) {
        if (g.cycle.found)
            std::printf("%-10s cycle %6.2f frames (%.3f s), confidence %.2f\n", g.group.name.c_str(),
                        g.cycle.frames, g.cycle.seconds, g.cycle.confidence);
        else
            std::printf("%-10s no clear cycle (best confidence %.2f)\n", g.group.name.c_str(),
                        g.cycle.confidence);
    }
    if (a.cycle_found)
        std::printf("%s: cycle %.2f frames (%.3f s at %s fps), from the %s group\n", r.input.c_str(),
                    a.cycle_frames, a.cycle_frames / rate, format_number(rate).c_str(),
                    a.groups[a.driving_group].group.name.c_str());
    else
        std::printf("%s: no clear cycle between %s and %s s\n", r.input.c_str(),
                    format_number(params.cycle.min_seconds).c_str(),
                    format_number(params.cycle.max_seconds).c_str());
    return 0;
}

int run_info_motion(const InfoRequest& r) {
    std::vector<std::string> warnings;
    const av::MotionStream s = av::read_motion(r.input, 0, &warnings);
    for (const std::string& w : warnings) std::fprintf(stderr, "tfwarp: warning: %s\n", w.c_str());
    const bool bvh = s.format == av::MotionFormat::Bvh;
    if (r.json) {
        nlohmann::json out;
        out["input"] = r.input;
        out["kind"] = "motion";
        out["format"] = bvh ? "bvh" : "csv";
        out["frames"] = s.raw.frames();
        out["rate"] = s.raw.rate;
        out["duration_seconds"] = s.raw.seconds();
        out["channels"] = s.raw.channel_count();
        if (bvh) out["joints"] = s.bvh.joints.size();
        std::printf("%s\n", out.dump(2).c_str());
    } else {
        std::printf("%s: motion (%s), %.3f s, %zu frames at %s fps, %zu channels%s\n", r.input.c_str(),
                    bvh ? "BVH" : "CSV", s.raw.seconds(), s.raw.frames(), format_number(s.raw.rate).c_str(),
                    s.raw.channel_count(),
                    bvh ? (", " + std::to_string(s.bvh.joints.size()) + " joints").c_str() : "");
    }
    return 0;
}

int run_loop_motion(const LoopRequest& r) {
    if (r.cycles < 1 || r.cycles > 1000)
        throw av::Error("--cycles " + std::to_string(r.cycles) + " must be 1 .. 1000");
    av::check_output_path(r.input, r.output);
    const LoadedMotion m = load_motion(r.input, r.root, r.groups, threads_or_default(r.threads));
    const warp::Track& curves = m.curves.track;
    const warp::MotionPlanParams params = plan_params(r.window, m.curves);
    const warp::MotionAnalysis analysis = warp::analyse_motion(curves, m.groups, params);
    if (!analysis.cycle_found && r.window == 0)
        throw av::Error(r.input +
                        ": no clear cycle found, so there is nothing to loop; give --window N (frames) to "
                        "loop windows of N frames anyway");
    const warp::MotionLoop loop =
        warp::loop_motion(curves, analysis, static_cast<std::size_t>(r.cycles), params);
    warp::Track raw = warp::curves_to_motion(m.stream.skeleton, m.curves.layout, loop.curves);
    warp::lock_feet(
        raw, m.stream.skeleton, foot_reference(contact_legs(r.feet, true, m), m), m.curves.layout.params.root,
        m.curves.layout.travel_joint, true,
        warp::loop_sources(loop.begin, loop.distinct, loop.cycles, raw.frames(), curves.frames()));
    av::write_motion(r.output, m.stream, raw, m.curves.layout.params.threads);
    const std::string root_note = m.stream.skeleton.joints.empty() ? "" : ", root " + r.root;
    // The loop's length follows the measured cycle (126.4 frames for 4 of 31.6 round to 127),
    // so say the frames a cycle it really has, not the window's whole-frame length.
    std::printf(
        "%s -> %s: %lld cycle%s%s from frame %zu, %zu frames (%.2f a cycle) at %s fps (%.3f s), %s%s\n",
        r.input.c_str(), r.output.c_str(), r.cycles, r.cycles == 1 ? "" : "s",
        loop.distinct < loop.cycles ? " (the input's best cycle, repeated: it holds fewer)" : "", loop.begin,
        raw.frames(), static_cast<double>(raw.frames()) / static_cast<double>(r.cycles),
        format_number(raw.rate).c_str(), raw.seconds(),
        window_note(analysis, "--window", r.window > 0).c_str(), root_note.c_str());
    // Travel keeps the cycles' turn as it keeps their travel: a loop of a walk round a corner,
    // played on repeat frame by frame, snaps its heading back at the wrap as it does its
    // position. Said, since only its position is expected to.
    const double turn = warp::total_turn_degrees(m.curves.layout, loop.curves);
    if (std::abs(turn) > 45.0)
        std::fprintf(
            stderr,
            "tfwarp: note: the loop turns %.0f degrees (its cycles turn, as the input does there): "
            "played on repeat its heading snaps back at the wrap unless the player carries the root's "
            "motion on; --root inplace makes a loop that does not turn\n",
            turn);
    return 0;
}

}  // namespace tfwarp
