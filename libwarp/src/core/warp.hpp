#pragma once
// Carry out a Plan on every channel of a Track (all channels share one plan).
#include "warp/bell.hpp"
#include "warp/plan.hpp"
#include "warp/track.hpp"

namespace warp {

// The fast path (design §4): a warp that only repeats or drops whole windows never changes a
// coefficient, so the DCT-IV pair cancels: fold, select folded windows, unfold. O(N); samples
// away from jumps are copied bit for bit.
Track apply_plan(const Track& input, const Plan& plan, BellShape shape = BellShape::Smooth);
// The same with the channels shared out over up to `threads` threads (the same samples for any
// count): a long motion's 180-odd curves.
Track apply_plan(const Track& input, const Plan& plan, BellShape shape, unsigned threads);
// The same with the caller's bell tables (of bells.shape()), kept from one call to the next: a
// stream of sections needs the same few dozen fold radii again and again.
Track apply_plan(const Track& input, const Plan& plan, BellCache& bells);
// The same on `threads` threads, consuming the input: each channel that `kept` does not keep is
// emptied as soon as its output is made, and its memory goes back to the heap, where the
// output's next channels take it. A long motion's output then reuses the input's memory instead
// of fresh pages, which the kernel must zero first. The same output.
Track apply_plan(Track& input, const Plan& plan, BellShape shape, unsigned threads, const KeptChannels& kept);

// The reference path: the LCT image of the selected windows (fold, DCT-IV), then the inverse
// (DCT-IV, unfold). Agrees with apply_plan to rounding; used by tests and wherever the image
// itself is needed.
Track apply_plan_via_coefficients(const Track& input, const Plan& plan, BellShape shape = BellShape::Smooth);

}  // namespace warp
