#pragma once
// Motion as curves the engine can warp (design §6). Never raw Euler angles: every joint with
// three rotation channels becomes the rotation vector (log map) of its orientation relative to
// a per-joint reference; the root's travel becomes velocities in the character's own frame
// (forward and sideways speed per frame, turning rate per frame), its height stays a curve,
// and its remaining tilt is a rotation vector relative to its heading. Going back integrates
// the root again, so a cyclified walk keeps walking and turning at the same speed.
#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "warp/skeleton_channels.hpp"
#include "warp/track.hpp"

namespace warp {

// A rotation as a unit quaternion w + x i + y j + z k, in plain numbers (the engine computes
// with its own quaternion type and copies the coefficients exactly).
struct QuaternionCoeffs {
    double w = 1.0, x = 0.0, y = 0.0, z = 0.0;
};

struct MotionCurveParams {
    RootMode root = RootMode::Travel;
    int up_axis = 1;  // BVH convention: Y up
    // Threads for the per-joint rotation conversions both ways (joints are independent, so the
    // curves and the motion are the same for any count). Tools set it from the cores they may
    // use; 1 inside a batch job, whose jobs already run in parallel.
    unsigned threads = 1;
};

enum class CurveKind {
    Plain,           // a raw column as it is (positions, heights, angles of partial joints, CSV)
    RotationVector,  // component `component` of the joint's rotation vector vs its reference
    RootForward,     // travel per frame along the heading (file units)
    RootSideways,    // travel per frame across the heading
    RootTurn,        // heading change per frame (radians)
};

struct Curve {
    CurveKind kind = CurveKind::Plain;
    int joint = -1;     // the joint the curve belongs to (-1: none, e.g. CSV)
    int component = 0;  // 0..2 for RotationVector
    long column = -1;   // raw column for Plain
};

// What curves_to_motion needs besides the (warped) curves: what each curve means and where
// the reconstruction starts.
struct MotionCurveLayout {
    std::vector<Curve> curves;                // one per curve channel
    std::vector<QuaternionCoeffs> reference;  // per joint: orientation rotation vectors are relative to
    std::vector<char> uses_heading;           // per joint: 1 for the travel joint (tilt relative to heading)
    int travel_joint = -1;                    // the joint whose positions travel, -1: none
    std::array<double, 3> start_position{};   // travel joint position at frame 0
    double start_heading = 0.0;               // radians about the up axis at frame 0
    std::vector<double> first_row;            // raw values of frame 0 (Euler continuity hints)
    MotionCurveParams params;
    // In place: the span (frames) of the moving mean of the speeds that is removed as the travel
    // (about one cycle, so a walk that turns or slows stays in place too); 0: the whole clip's
    // mean (a loop of whole cycles, which then closes).
    std::size_t travel_span = 0;
};

struct MotionCurves {
    Track track;  // the warpable curves, one channel per layout.curves entry
    MotionCurveLayout layout;
};

// raw: one channel per column of the file (skeleton.column_count of them, or any number when
// the skeleton has no joints). Throws warp::Error when the channel count does not match.
MotionCurves motion_to_curves(const SkeletonChannels& skeleton, const Track& raw,
                              const MotionCurveParams& params = {});

// The raw columns for `curves` (any length), laid out as `layout` says; rotations come back as
// Euler angles in each joint's order, continuous from frame to frame, starting near the
// input's first frame.
Track curves_to_motion(const SkeletonChannels& skeleton, const MotionCurveLayout& layout,
                       const Track& curves);
// The same columns, made in the buffers of `curves` (left with some channels emptied): a long
// clip's output needs no second copy of its memory.
Track curves_to_motion(const SkeletonChannels& skeleton, const MotionCurveLayout& layout, Track&& curves);

// Channels of `layout` whose curves belong to one of `joints`.
std::vector<std::size_t> curves_of_joints(const MotionCurveLayout& layout,
                                          const std::vector<std::size_t>& joints);

// True for the curves that are per-frame rates (root speeds and turning): resampling in time
// must scale them by the local rate.
bool is_rate_curve(CurveKind kind);
// is_rate_curve of every curve of `layout`, in curve order (MotionPlanParams::rate_curves).
std::vector<bool> rate_curve_flags(const MotionCurveLayout& layout);

}  // namespace warp
