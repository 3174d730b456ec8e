#pragma once
// A join keeps within the range the input shows there. Where a plan jumps (a repeat or a drop),
// the fold mixes the end of one input stretch A with the start of another B, and its aliasing,
// which cancels only between true neighbours, stays: frame s + k after the join is
//   r(u)^2 B[b + k] + r(-u)^2 A[e + k] + r(u) r(-u) (B[b - 1 - k] - A[e - 1 - k]),
// frame s - 1 - k before it the mirror image (design §3, u = (k + 1/2) / radius, e the end of
// A's window, b the start of B's). The first two terms are a crossfade, within the values A and B
// hold; the third is as large as the stretches' mismatch on the other side of the join and can
// carry a curve past both (a knee a short cycle joins swings further than the input ever does).
// Per join and channel, the aliasing is scaled by the largest factor <= 1 that keeps every frame
// of the fold within the values the input shows at the two frames that output frame blends (and
// at their neighbours). One factor over the whole fold, and the aliasing vanishes at the fold's
// ends, so the change is as smooth as the aliasing itself.
//
// The corrections are computed from the input and the plan alone, before the output is made, so
// a caller that frees the input while it makes the output (warp/warp.hpp, KeptChannels) can still
// apply them; they are few (only the folds that overshoot).
#include <cstddef>
#include <vector>

#include "warp/bell.hpp"
#include "warp/plan.hpp"
#include "warp/track.hpp"

namespace warp {

struct JoinCorrection {
    std::size_t channel = 0;
    std::size_t first = 0;     // output frame of delta[0]
    std::vector<float> delta;  // added to output frames [first, first + delta.size())
};

// input: what apply_plan(input, plan, shape) reads. Jumps with a sub-frame offset are left alone.
std::vector<JoinCorrection> join_overshoot_corrections(const Track& input, const Plan& plan, BellShape shape,
                                                       unsigned threads = 1);

// output: apply_plan's output of the same plan (at least as long as the plan's output).
void apply_join_corrections(Track& output, const std::vector<JoinCorrection>& corrections);

}  // namespace warp
