#pragma once
// Taking the turn out of the hips leaves the legs as they were, posed for a body that turns:
// the stance foot, which stayed planted while the hips turned above it, would swing round the
// hips by the removed turn (and the fold that joins two phases of a slowing turn already makes
// the root's travel disagree with the legs'). plant_stance_feet moves the root's ground
// position so that the foot in contact stays where it landed, which turns the removed turn
// into a rotation about the stance foot, as a body turning on a planted foot does.
#include "motion/kept_turn.hpp"
#include "warp/motion_curves.hpp"
#include "warp/track.hpp"

namespace warp {

// raw: the output motion (curves_to_motion of the corrected curves). At every frame step the
// root's ground position moves against the horizontal step of the foot in contact (the feet
// are detect_footfalls' leaves, held at the joint above; a foot is in contact within the
// lower 20-30 % of its height range, and of two in contact the stiller one counts most), and
// the shift carries on to every later frame. Only when `budget` was applied (the other outputs
// keep their bytes). Returns the largest shift in file units (0: nothing done: not applied,
// no feet, no travel joint).
double plant_stance_feet(Track& raw, const SkeletonChannels& skeleton, const MotionCurveLayout& layout,
                         const TurnBudget& budget);

}  // namespace warp
