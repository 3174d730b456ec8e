#pragma once
// The turn happens once: a stretch that repeats windows of a walk repeats whatever
// turning those windows hold, and one that drops windows loses theirs. On a long walk the
// window costs keep a turn out of the repeats (the extra cycles come from the straight
// walking), but a clip whose every whole cycle turns (a walk round a corner, shorter than a
// cycle of straight walking on either side) cannot avoid it: stretched x2 the character turns
// 470 degrees instead of 180 and walks off the wrong way.
//
// The heading is carried as a turning rate (CurveKind::RootTurn), so the turn the plan adds can
// be taken back out where it was added: the output frames that show an input frame a second
// time (after a backwards jump), or that stand next to frames the plan dropped (a forwards
// jump), get a weight that ramps smoothly in and out over half a cycle, and their slow turning
// (the rate averaged over one cycle, so each step's own sway of the hips stays) is scaled by
// one factor chosen so that the output turns as much as the input. The turn then happens in
// the window's first showing; its repeats walk on in the direction it reached. A drop's lost
// turn is put back over the whole output instead, where the turning is least, so that no frame
// turns faster than it must.
#include <cstddef>
#include <vector>

#include "warp/motion_curves.hpp"
#include "warp/plan.hpp"
#include "warp/track.hpp"

namespace warp {

struct TurnBudgetParams {
    // Outputs whose turn is within this of the input's are left as they are (byte for byte):
    // repeating cycles of a straight walk moves its heading by the hips' sway, up to 21 degrees
    // on the Bandai walks and CMU 01_01 at x0.6 .. x3.5 (bench/RESULTS.md, motion).
    double tolerance_degrees = 45.0;
    // The most of the copies' slow turning that may be taken out (1: all of it) or, for drops,
    // added (4: four times it; a stretch to about one cycle of a clip whose every cycle turns
    // keeps little of the turn near its one drop, and the turn still happens once); beyond that
    // the plan's copies do not carry the difference.
    double max_removed = 1.0, max_added = 4.0;
};

struct TurnBudget {
    double input_degrees = 0.0;    // total turn of the input
    double planned_degrees = 0.0;  // of the warped curves before the correction
    double output_degrees = 0.0;   // after it
    bool applied = false;          // false: within tolerance, no turning curve, or nothing to scale
    double scale = 0.0;            // the factor of the weighted slow turning taken out (< 0: added)
    // Per output frame: the turning rate taken out at that frame (radians; the input frame's
    // rate minus the output's). Empty when not applied.
    std::vector<double> removed;
};

// Output frame u shows input frame source[u] (the plan's copy, ignoring the folds' blend),
// and repeated[u] says whether an earlier output frame showed it already. Frames past the
// plan's end (none for a valid plan) show its last frame.
void plan_sources(std::vector<std::size_t>& source, std::vector<char>& repeated, const Plan& plan,
                  std::size_t output_frames);

// Takes out of `out` (the warped curves, laid out as `layout`) the turn that `plan`'s repeated
// or dropped windows add to `in` (the input's curves), as the header says; `window` is the
// cycle in frames (the averaging span and twice the ramp). Changes only the RootTurn curve,
// and nothing at all when the turns already agree within the tolerance.
TurnBudget keep_input_turn(Track& out, const MotionCurveLayout& layout, const Track& in, const Plan& plan,
                           std::size_t window, const TurnBudgetParams& params = {});

}  // namespace warp
