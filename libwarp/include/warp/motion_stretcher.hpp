#pragma once
// The motion front end, the counterpart of warp::AudioStretcher: a motion's raw channels (BVH
// channel columns, or CSV curves) in, the stretched, looped or resampled channels out, with
// everything a report says about the run. Behind it: rotation-safe curves (motion_to_curves),
// joint groups, the shared cycle analysis and plan, the turn kept, the stance feet planted and
// the planted feet locked after the warp.
//
// A MotionStretcher is made for one input and used for one stretch, resample or loop: stretch
// and resample release the input's channels as their output is made (a long clip needs no
// second copy of its memory), so only info about the input (frames, rate, cycles) remains.
#include <cstddef>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "warp/error.hpp"
#include "warp/skeleton_channels.hpp"
#include "warp/time_map.hpp"
#include "warp/track.hpp"

namespace warp {

enum class FeetMode {
    Lock,  // planted feet held by leg IK where the output slides them more than the input
    Free,  // left as warped
};

// (group name, joint names), in the user's order.
using NamedJointGroups = std::vector<std::pair<std::string, std::vector<std::string>>>;

struct MotionStretchParams {
    RootMode root = RootMode::Travel;
    FeetMode feet = FeetMode::Lock;
    std::size_t window = 0;   // > 0: cycle length in frames instead of the detected one (4 .. frames)
    NamedJointGroups groups;  // empty: automatic joint groups
    unsigned threads = 1;     // the same output for any count
};

// Thrown for joint groups that do not fit the skeleton (an unknown joint, a joint named twice).
struct JointGroupsError : Error {
    using Error::Error;
};

// Motion has no ratio bound: shortening drops whole cycles, down to one, and below one cycle
// keeps the steadiest run of frames of the needed length; lengthening repeats cycles. Only the
// output's size is bounded (frames x channels), so that a typing error cannot ask for more
// memory than a machine has. Stretch and resample throw OutputTooLongError beyond it.
constexpr double kMotionMinRatio = 0.0, kMotionMaxRatio = std::numeric_limits<double>::infinity();
constexpr std::size_t kMaxMotionOutputValues = std::size_t{1} << 31;
struct OutputTooLongError : Error {
    using Error::Error;
};

// Thrown by loop() when no cycle was found and no window was given.
struct NoCycleError : Error {
    using Error::Error;
};

// What the cycle analysis found (all commands report it).
struct MotionCycleSummary {
    bool cycle_found = false;
    double cycle_frames = 0.0;        // the driving cycle to sub-frame precision (window when none)
    std::string driving_group;        // empty when no cycle was found
    std::string driving_reason;       // why that group set the window
    std::size_t window_frames = 0;    // frames per window
    std::size_t input_windows = 0;    // windows of the input's partition
    std::vector<std::size_t> bounds;  // the partition's window bounds, input frames
    std::vector<double> window_cost;  // per window
};

// Stage times of a stretch, milliseconds.
struct MotionStretchTiming {
    double curves = 0, analyse = 0, warp = 0, euler = 0, feet = 0;
};

struct MotionStretchResult {
    Track raw;  // the output motion: the input's channels, output_frames frames
    MotionCycleSummary cycle;
    std::size_t output_windows = 0, jumps = 0;  // 0 for a resample
    double input_turn_degrees = 0.0, output_turn_degrees = 0.0;
    double planned_turn_degrees = 0.0;  // of the warped curves before the turn was kept
    bool turn_kept = false;             // the repeats' turn was taken out of them
    double turn_scale = 0.0;
    double planted_root_shift = 0.0;  // largest root shift planting the stance feet, file units
    std::size_t foot_contacts = 0, foot_contacts_held = 0, foot_frames_changed = 0;
    MotionStretchTiming timing;
};

struct MotionLoopResult {
    Track raw;  // cycles cycles; its last frame flows into its first
    MotionCycleSummary cycle;
    std::size_t begin = 0;     // input frame where the looped cycles start
    std::size_t distinct = 0;  // input cycles in the loop: `cycles`, or 1 when the clip holds fewer
    std::size_t cycles = 0;
    double turn_degrees = 0.0;  // total turn of the loop
};

// One group's cycle as `tfwarp cycle` reports it.
struct GroupCycleSummary {
    std::string name;
    std::size_t curves = 0;
    bool found = false;
    double frames = 0.0, seconds = 0.0, confidence = 0.0;
    // "" when the cycle is the group's own strongest lag; "gait" or "half gait" when it is the
    // driving cycle (or half of it) that the group's autocorrelation supports, its own lag
    // (own_frames) being none of the periods it may move at.
    std::string from_gait;
    double own_frames = 0.0;
};

struct MotionCycleSearch {
    double min_seconds = 0.25, max_seconds = 2.5;  // the cycle search range
};

// Throws warp::Error unless the range is positive and increasing.
void check_motion_cycle_search(const MotionCycleSearch& search);

struct MotionCycles {
    std::string groups_from;  // "names", "topology", ... or "curves" for a track without a skeleton
    std::vector<GroupCycleSummary> groups;
    MotionCycleSummary cycle;
};

class MotionStretcher {
public:
    // raw: skeleton.column_count channels (any count without joints) of at least one frame.
    // Converts the motion to curves and finds the joint groups; throws JointGroupsError for
    // params.groups that do not fit.
    MotionStretcher(const SkeletonChannels& skeleton, Track raw, const MotionStretchParams& params = {});
    ~MotionStretcher();
    MotionStretcher(const MotionStretcher&) = delete;
    MotionStretcher& operator=(const MotionStretcher&) = delete;

    std::size_t input_frames() const;
    double rate() const;
    double input_seconds() const;
    double curves_ms() const;  // time taken by the conversion to curves

    // The motion warped to output_frames following `map` (output time to input time as
    // TimeMap says) by repeating and dropping whole cycles; the turn kept, the feet planted.
    MotionStretchResult stretch(const TimeMap& map, std::size_t output_frames);
    // Plain time resampling of the curves (no cycles, no foot locking).
    MotionStretchResult resample(const TimeMap& map, std::size_t output_frames);
    // `cycles` whole cycles whose last frame flows into the first. Throws NoCycleError when
    // there is no cycle and no window was given.
    MotionLoopResult loop(std::size_t cycles);
    // The cycles of every joint group within `search` (no window, no rates).
    MotionCycles find_cycles(const MotionCycleSearch& search) const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace warp
