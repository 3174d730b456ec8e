#include "warp/motion_stretcher.hpp"

#include <algorithm>
#include <future>
#include <string>
#include <utility>

#include "motion/foot_lock.hpp"
#include "motion/heading.hpp"
#include "motion/kept_turn.hpp"
#include "motion/stance_feet.hpp"
#include "warp/joint_groups.hpp"
#include "warp/motion_curves.hpp"
#include "warp/motion_warp.hpp"
#include "warp/stopwatch.hpp"
#include "warp/thread_pool.hpp"

namespace warp {
namespace {

MotionCycleSummary summarise(const MotionAnalysis& a) {
    MotionCycleSummary s;
    s.cycle_found = a.cycle_found;
    s.cycle_frames = a.cycle_frames;
    if (a.cycle_found) s.driving_group = a.groups[a.driving_group].group.name;
    s.driving_reason = a.driving_reason;
    s.window_frames = a.window;
    s.input_windows = a.partition.window_count();
    s.bounds = a.partition.bounds;
    s.window_cost = a.cost;
    return s;
}

// The groups whose curves share one cycle: the user's, or found from the skeleton; a track
// without a skeleton is one group of all its curves.
std::vector<ChannelGroup> channel_groups(JointGrouping& grouping, const SkeletonChannels& skeleton,
                                         const MotionCurves& curves, const NamedJointGroups& named) {
    std::vector<ChannelGroup> groups;
    if (skeleton.joints.empty()) {
        ChannelGroup all{"curves", {}, false};
        for (std::size_t c = 0; c < curves.track.channel_count(); ++c) all.channels.push_back(c);
        groups.push_back(all);
        return groups;
    }
    if (!named.empty()) {
        try {
            grouping = explicit_joint_groups(skeleton, named);
        } catch (const Error& e) {
            throw JointGroupsError(e.what());
        }
    } else {
        grouping = automatic_joint_groups(skeleton);
    }
    for (const JointGroup& g : grouping.groups) {
        ChannelGroup cg{g.name, curves_of_joints(curves.layout, g.joints),
                        g.name.find("leg") != std::string::npos};
        if (!cg.channels.empty()) groups.push_back(std::move(cg));
    }
    return groups;
}

// What a stretch made of the curves before they become motion again.
struct WarpedCurves {
    Track curves;
    std::size_t jumps = 0, output_windows = 0;
    TurnBudget turn;
    std::vector<std::size_t> source;  // the input frame each output frame shows, for the feet
};

}  // namespace

struct MotionStretcher::Impl {
    SkeletonChannels skeleton;
    Track raw;  // the input's channels (released as a stretch goes)
    MotionStretchParams params;
    MotionCurves curves;
    JointGrouping grouping;
    std::vector<ChannelGroup> groups;
    std::size_t input_frames = 0;
    double curves_ms = 0;

    // The plan settings (the rate flags come with the layout).
    MotionPlanParams plan_params() const {
        MotionPlanParams p;
        p.rate_curves = rate_curve_flags(curves.layout);
        for (std::size_t c = 0; c < curves.layout.curves.size(); ++c)
            if (curves.layout.curves[c].kind == CurveKind::RootTurn) p.turn_curve = static_cast<long>(c);
        p.threads = curves.layout.params.threads;
        p.fixed_window = params.window;
        return p;
    }

    // The legs whose planted feet the foot-locking pass holds; none when the feet are free or
    // the curves are only resampled.
    FootContactLegs contact_legs(bool warped) const {
        if (params.feet == FeetMode::Free || !warped) return {};
        return find_contact_legs(skeleton, raw, curves.layout.params.up_axis);
    }

    FootContactReference foot_reference(const FootContactLegs& legs) const {
        return measure_foot_contacts(skeleton, raw, legs, curves.layout.params.up_axis);
    }

    MotionAnalysis analyse_with_feet(FootContactReference& feet, bool warped, const MotionPlanParams& p);
    WarpedCurves warp_curves(const MotionAnalysis& analysis, const TimeMap& map, std::size_t output_frames,
                             const MotionPlanParams& p, bool warped);
    MotionStretchResult run(const TimeMap& map, std::size_t output_frames, bool warped);
};

// The input's foot contacts (from its channels) and the analysis (from its curves) read only the
// input: on a second thread the contacts take no time of their own. Same results for any thread
// count. The contacts read only the channels of the legs' chains once the legs are found: the
// others are released first, and the analysis' copy of the poses takes their memory instead of
// fresh pages (the curves hold the motion now; writing needs only the layout).
MotionAnalysis MotionStretcher::Impl::analyse_with_feet(FootContactReference& feet, bool warped,
                                                        const MotionPlanParams& p) {
    const FootContactLegs legs = contact_legs(warped);
    for (std::size_t c = 0; c < raw.channels.size(); ++c)
        if (!(c < legs.channels.size() && legs.channels[c])) std::vector<float>().swap(raw.channels[c]);
    ThreadPool helper(p.threads > 1 ? 1 : 0);  // no worker: the contacts are found here, first
    std::future<void> feet_done = helper.submit([&](unsigned) { feet = foot_reference(legs); });
    MotionAnalysis analysis = analyse_motion(curves.track, groups, p);
    feet_done.get();
    raw.channels = {};
    return analysis;
}

WarpedCurves MotionStretcher::Impl::warp_curves(const MotionAnalysis& analysis, const TimeMap& map,
                                                std::size_t output_frames, const MotionPlanParams& p,
                                                bool warped) {
    WarpedCurves w;
    if (!warped) {
        w.curves = resample_motion(curves.track, map, output_frames, p.rate_curves);
        return w;
    }
    // The input's curves are released as the output is made, which reuses their memory; only its
    // turning rate is read again (the turn kept, the report).
    KeptChannels turn{std::vector<bool>(curves.layout.curves.size())};
    for (std::size_t c = 0; c < turn.marked.size(); ++c)
        turn.marked[c] = curves.layout.curves[c].kind == CurveKind::RootTurn;
    MotionWarp mw = warp_motion(curves.track, turn, analysis, map, output_frames, p);
    w.curves = std::move(mw.curves);  // not a copy: 150 MB for a long clip
    w.jumps = mw.plans.front().jump_count();
    w.output_windows = mw.plans.front().windows.size();
    // The turn happens once: what the repeated (or dropped) windows add to it is taken back out
    // of them; a clip that already turns as the input does is left as it is.
    w.turn = keep_input_turn(w.curves, curves.layout, curves.track, mw.plans.front(), analysis.window);
    std::vector<char> repeated;
    plan_sources(w.source, repeated, mw.plans.front(), output_frames);
    return w;
}

MotionStretchResult MotionStretcher::Impl::run(const TimeMap& map, std::size_t output_frames, bool warped) {
    Stopwatch clock;
    MotionStretchResult r;
    r.timing.curves = curves_ms;
    const MotionPlanParams p = plan_params();
    FootContactReference feet;
    const MotionAnalysis analysis = analyse_with_feet(feet, warped, p);
    r.timing.analyse = clock.lap_ms();
    WarpedCurves w = warp_curves(analysis, map, output_frames, p, warped);
    r.output_turn_degrees = total_turn_degrees(curves.layout, w.curves);
    r.timing.warp = clock.lap_ms();
    // In the curves' own buffers: no second 150 MB for a long clip.
    // In place, the travel removed is the speed's mean over about a cycle.
    MotionCurveLayout layout = curves.layout;
    layout.travel_span = analysis.window;
    r.raw = curves_to_motion(skeleton, layout, std::move(w.curves));
    r.timing.euler = clock.lap_ms();
    // In place the root's ground position must not travel: the foot lock holds the feet instead.
    if (params.root == RootMode::Travel)
        r.planted_root_shift = plant_stance_feet(r.raw, skeleton, curves.layout, w.turn);
    const FootLockReport held = lock_feet(r.raw, skeleton, feet, curves.layout.params.root,
                                          curves.layout.travel_joint, false, w.source);
    r.timing.feet = clock.lap_ms();
    r.cycle = summarise(analysis);
    r.output_windows = w.output_windows;
    r.jumps = w.jumps;
    r.input_turn_degrees = total_turn_degrees(curves.layout, curves.track);
    r.planned_turn_degrees = warped ? w.turn.planned_degrees : r.output_turn_degrees;
    r.turn_kept = w.turn.applied;
    r.turn_scale = w.turn.scale;
    r.foot_contacts = held.contacts;
    r.foot_contacts_held = held.held;
    r.foot_frames_changed = held.frames_changed;
    return r;
}

MotionStretcher::MotionStretcher(const SkeletonChannels& skeleton, Track raw,
                                 const MotionStretchParams& params)
    : impl_(std::make_unique<Impl>()) {
    Impl& m = *impl_;
    m.skeleton = skeleton;
    m.raw = std::move(raw);
    m.params = params;
    m.input_frames = m.raw.frames();
    Stopwatch clock;
    MotionCurveParams cp;
    cp.root = params.root;
    cp.threads = params.threads;
    m.curves = motion_to_curves(m.skeleton, m.raw, cp);
    m.curves_ms = clock.lap_ms();
    m.groups = channel_groups(m.grouping, m.skeleton, m.curves, params.groups);
}

MotionStretcher::~MotionStretcher() = default;

std::size_t MotionStretcher::input_frames() const { return impl_->input_frames; }
double MotionStretcher::rate() const { return impl_->curves.track.rate; }
double MotionStretcher::input_seconds() const {
    return static_cast<double>(impl_->input_frames) / impl_->curves.track.rate;
}
double MotionStretcher::curves_ms() const { return impl_->curves_ms; }

namespace {

void check_output_size(std::size_t output_frames, std::size_t channels) {
    const std::size_t per_frame = std::max<std::size_t>(1, channels);
    if (output_frames > kMaxMotionOutputValues / per_frame)
        throw OutputTooLongError("the requested output (" + std::to_string(output_frames) + " frames of " +
                                 std::to_string(per_frame) + " channels) is more than the " +
                                 std::to_string(kMaxMotionOutputValues / per_frame) +
                                 " frames a motion may have");
}

}  // namespace

MotionStretchResult MotionStretcher::stretch(const TimeMap& map, std::size_t output_frames) {
    check_output_size(output_frames, impl_->curves.layout.first_row.size());
    return impl_->run(map, output_frames, true);
}

MotionStretchResult MotionStretcher::resample(const TimeMap& map, std::size_t output_frames) {
    check_output_size(output_frames, impl_->curves.layout.first_row.size());
    return impl_->run(map, output_frames, false);
}

MotionLoopResult MotionStretcher::loop(std::size_t cycles) {
    Impl& m = *impl_;
    const MotionPlanParams p = m.plan_params();
    const MotionAnalysis analysis = analyse_motion(m.curves.track, m.groups, p);
    if (!analysis.cycle_found && m.params.window == 0)
        throw NoCycleError(
            "no clear cycle found, so there is nothing to loop; give --window N (frames) to loop windows of "
            "N "
            "frames anyway");
    const MotionLoop loop = loop_motion(m.curves.track, analysis, cycles, p);
    MotionLoopResult r;
    r.raw = curves_to_motion(m.skeleton, m.curves.layout, loop.curves);
    lock_feet(r.raw, m.skeleton, m.foot_reference(m.contact_legs(true)), m.curves.layout.params.root,
              m.curves.layout.travel_joint, true,
              loop_sources(loop.begin, loop.distinct, loop.cycles, r.raw.frames(), m.curves.track.frames()));
    r.cycle = summarise(analysis);
    r.begin = loop.begin;
    r.distinct = loop.distinct;
    r.cycles = loop.cycles;
    r.turn_degrees = total_turn_degrees(m.curves.layout, loop.curves);
    return r;
}

MotionCycles MotionStretcher::find_cycles(const MotionCycleSearch& search) const {
    const Impl& m = *impl_;
    MotionPlanParams p;
    p.cycle.min_seconds = search.min_seconds;
    p.cycle.max_seconds = search.max_seconds;
    const MotionAnalysis a = analyse_motion(m.curves.track, m.groups, p);
    MotionCycles out;
    out.groups_from = m.skeleton.joints.empty() ? "curves" : group_source_name(m.grouping.source);
    for (const GroupCycle& g : a.groups)
        out.groups.push_back({g.group.name, g.group.channels.size(), g.cycle.found, g.cycle.frames,
                              g.cycle.seconds, g.cycle.confidence,
                              g.relation == GaitRelation::Gait       ? "gait"
                              : g.relation == GaitRelation::HalfGait ? "half gait"
                                                                     : "",
                              g.own_frames});
    out.cycle = summarise(a);
    return out;
}

void check_motion_cycle_search(const MotionCycleSearch& search) {
    if (!(search.min_seconds > 0 && search.min_seconds < search.max_seconds))
        throw Error("the search range must be positive and increasing");
}

}  // namespace warp
