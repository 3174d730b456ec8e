#pragma once
// How a motion is cut into windows and warped (design §4-§6), on the one planner every stream
// uses.
//
// Window = the fundamental cycle. Each joint group's cycle is the largest of its members'
// (paper; members much less sure than the surest one, or locked onto a multiple of another
// member's cycle, do not count); the window of the whole body is the largest leg cycle found.
// A skeleton with legs whose legs show no cycle has no clear cycle; without legs (CSV tracks,
// one whole-body group) the largest group cycle found. All groups then share ONE partition and ONE plan:
// groups copied from the same input frames stay in phase by construction, so the lag between
// an arm curve and a leg curve is the input's at every output frame away from a seam. (The
// alternative, one plan per group on its own cycle, is kept for measurement only: its groups
// repeat different windows at different output times and drift apart.)
//
// Window costs for one-off events: a cycle window is cheap to repeat or drop when it looks like
// its neighbours one cycle away; a turn, a start or stop, or a jump does not, so its cost is
// high and the planner takes the stretch elsewhere (>= 1: never repeated or dropped).
#include <cstddef>
#include <string>
#include <vector>

#include "warp/cycle.hpp"
#include "warp/partition.hpp"
#include "warp/plan.hpp"
#include "warp/planner.hpp"
#include "warp/time_map.hpp"
#include "warp/track.hpp"

namespace warp {

struct ChannelGroup {
    std::string name;
    std::vector<std::size_t> channels;  // curve channels of the group
    bool is_leg = false;                // legs set the whole body's window when they have a cycle
};

enum class GroupPhase {
    Shared,       // one partition and one plan for all groups (the default)
    Independent,  // one per group, each on its own cycle (for comparison)
};

struct MotionPlanParams {
    CycleParams cycle{0.25, 2.5, 0.5};
    std::size_t fixed_window = 0;   // > 0: this window (frames) instead of the cycle
    double radius_fraction = 0.5;   // fold radius = this x window
    double search_fraction = 0.06;  // window lengths within this share of the cycle (>= 1 frame) of it
    double protect_ratio = 3.0;     // a window this many times less alike than the median is never repeated
    GroupPhase phase = GroupPhase::Shared;
    PlannerParams planner{};
    // Per curve: true for per-frame rates (warp::is_rate_curve: root speeds, turning). Only a
    // continued clip reads it: a rate is continued as it is (its integral, the travel or the
    // heading, continues from where the clip ends), so repeats keep the travel and turning per
    // cycle. Empty: no rates.
    std::vector<bool> rate_curves;
    // The curve of the root's turning rate (CurveKind::RootTurn, radians per frame), -1: none.
    // With it, a window that turns while others of the clip walk straight is never repeated or
    // dropped: a walk that goes out, turns and comes back repeats its straight cycles.
    long turn_curve = -1;
    // Threads for the curves warped at once (warp_motion, loop_motion), the curves' cycles, the
    // pose distances and window costs (analyse_motion) and the planner's join costs; the same
    // output for any count.
    unsigned threads = 1;
};

// How a group's reported cycle was found: its own strongest lag, or the gait cycle (or half of
// it) that its autocorrelation supports where its own lag is not a period the body moves at
// (motion/gait_cycles.hpp).
enum class GaitRelation { Own, Gait, HalfGait };

struct GroupCycle {
    ChannelGroup group;
    Cycle cycle;
    GaitRelation relation = GaitRelation::Own;
    double own_frames = 0.0;  // the group's own lag when relation is not Own
};

struct MotionAnalysis {
    std::vector<GroupCycle> groups;
    int driving_group = -1;      // whose cycle set the window; -1 when none was found
    std::string driving_reason;  // why that group: a short phrase for the report
    bool cycle_found = false;
    std::size_t window = 0;             // frames per window
    double cycle_frames = 0.0;          // the driving cycle to sub-frame precision (window when none)
    Partition partition;                // phase-matched bounds (warp/motion_partition.hpp)
    std::vector<double> seam_mismatch;  // per window: pose mismatch between its bounds (inf: edge)
    std::vector<double> cost;           // per window
    // A clip too short to hold one cycle and its folds on both sides (a lab clip of one gait
    // cycle: 100 frames of a 96.5-frame cycle) is continued at each end by `continued` frames of
    // its own cycle (continue_by_cycle, period continued_period), which only the folds read: the
    // fold of a repeat then blends the small residue by which the cycle fails to close over the
    // full fold radius instead of the few frames the clip holds past the cycle. `partition` is
    // the clip's (its radii clipped to the clip); continued_partition is the same windows on the
    // continued clip with the full radii, and the costs are measured there. 0: not continued.
    std::size_t continued = 0;
    std::size_t continued_period = 0;
    Partition continued_partition;
    // Per curve: its spread (standard deviation) over the measured clip (the continued one when
    // continued), by which poses are compared; warp_motion and loop_motion, given the analysed
    // curves, reuse it instead of measuring it again. Empty (or another curve count): measured.
    std::vector<double> spread;
};

// The clip continued by its own cycle: frames + n + frames frames, the clip in the middle; frame
// n + t is frame n + t - period moved by the offset of the clip's last frame from the frame one
// period before it, so the continuation starts where the clip ends (and likewise before frame 0,
// by the offset of frame `period` from frame 0). Where the cycle does not close in slope, each
// continuation starts with the clip's own slope at that end and eases into the copy's over a
// quarter of `frames`. A rate curve (is_rate[c]) is not moved: its integral is the one that
// continues from the clip's end. Needs frames <= period < n.
Track continue_by_cycle(const Track& curves, std::size_t period, std::size_t frames,
                        const std::vector<bool>& is_rate = {});

std::vector<GroupCycle> detect_group_cycles(const Track& curves, const std::vector<ChannelGroup>& groups,
                                            const CycleParams& params);

// How unlike its neighbours one window is, on `channels` (each scaled by its spread): the RMS
// difference between the window and the same frames one window earlier or later (whichever
// matches better), as a cost relative to the median interior window.
std::vector<double> motion_window_costs(const Track& curves, const Partition& p,
                                        const std::vector<std::size_t>& channels, double protect_ratio);

// Cycles of every group, the shared window, its partition and costs. Without any cycle and
// without fixed_window the window is the most confident candidate lag, else one second.
MotionAnalysis analyse_motion(const Track& curves, const std::vector<ChannelGroup>& groups,
                              const MotionPlanParams& params = {});

struct MotionWarp {
    Track curves;
    std::vector<Plan> plans;  // one (Shared) or one per group (Independent; a continued clip: one)
    std::vector<Partition> partitions;
};

// The curves warped to exactly output_frames following `map`.
MotionWarp warp_motion(const Track& curves, const MotionAnalysis& analysis, const TimeMap& map,
                       std::size_t output_frames, const MotionPlanParams& params = {});
// The same, consuming `curves`: the channels that `kept` does not keep are emptied as their output
// is made, and the output reuses their memory. curves keeps its channel count; frames() then
// reads channel 0, so the caller notes the input's length first. A continued clip or groups
// planned apart (which read the curves again) release nothing.
MotionWarp warp_motion(Track& curves, const KeptChannels& kept, const MotionAnalysis& analysis,
                       const TimeMap& map, std::size_t output_frames, const MotionPlanParams& params = {});

// Plain time resampling (the reparametrisation the paper compares against): output frame u
// samples the input at map.input_of_output, linearly interpolated; channels flagged as rates
// (per-frame speeds) are scaled by the local d(in)/d(out) so that the distance travelled is kept.
Track resample_motion(const Track& curves, const TimeMap& map, std::size_t output_frames,
                      const std::vector<bool>& is_rate);

struct MotionLoop {
    Track curves;           // cycles x window frames; its last frame flows into its first
    std::size_t begin = 0;  // input frame where the looped cycles start
    std::size_t distinct =
        0;                   // input cycles in the loop: `cycles`, or 1 (repeated) when the clip holds fewer
    std::size_t window = 0;  // frames per cycle
    std::size_t cycles = 0;
    double seam_mismatch = 0;  // RMS (spread-scaled) difference across the wrap before folding
    Plan plan;                 // the plan that was unfolded (cycles + 2 windows)
};

// K whole cycles taken where the wrap (end of the last cycle joined to the start of the first)
// matches best, joined by the same fold as any repeat, so that played on repeat there is no
// seam. Total lengths within search_fraction of a cycle (at least one frame) of cycles x the
// cycle are tried. A clip that cannot hold K cycles and a fold radius on both sides gives its
// best single cycle K times (distinct = 1); a continued clip (MotionAnalysis::continued) lets
// the folds read its continuation. Throws warp::Error when not even one cycle fits.
MotionLoop loop_motion(const Track& curves, const MotionAnalysis& analysis, std::size_t cycles,
                       const MotionPlanParams& params = {});

}  // namespace warp
