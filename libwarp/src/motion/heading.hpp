#pragma once
// How far a motion's curves turn the character: the sum of the root's turning rate. A stretch
// that adds whole cycles to a walk keeps its turn only if the repeated cycles are straight; a
// clip whose every whole cycle turns (a short walk around a corner) repeats the turn, and the
// tools say so by reporting this before and after.
#include "warp/motion_curves.hpp"
#include "warp/track.hpp"

namespace warp {

// Total heading change in degrees (counter-clockwise about the up axis positive) of `curves`,
// laid out as `layout` says; 0 when the layout has no turning curve (CSV). In place
// keeps its turns, so it counts them too.
double total_turn_degrees(const MotionCurveLayout& layout, const Track& curves);

}  // namespace warp
