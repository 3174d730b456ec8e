#pragma once
// Legs as two-bone chains (hip, knee, ankle) and the analytic two-bone IK that puts an ankle on a
// target (the foot-locking pass, motion/foot_lock.hpp, holds planted feet with it).
//
// The IK keeps the leg's own bend: the knee opens or closes about the axis normal to the plane
// the hip, knee and ankle span (the knee's hinge as the pose has it), to the angle the law of
// cosines gives for the hip-target distance, and the leg then swings about the hip by the
// smallest rotation that points it at the target. Only rotations change, so bone lengths stay.
#include <cstddef>
#include <vector>

#include "motion/rotation.hpp"
#include "warp/motion_curves.hpp"

namespace warp {

struct LegChain {
    std::size_t hip = 0, knee = 0, ankle = 0;  // joints; knee's parent is hip, ankle's parent is knee
};

// The legs of `feet` (foot leaves, as detect_footfalls picks them): each leaf's chain up to the
// joint where the body branches (the pelvis); in it the knee is the joint between the two
// longest consecutive bones (thigh and shin, whatever else the chain holds: a hip joint of zero
// length, a ball and a toe), the hip the joint above it, the ankle the one below. Bone lengths
// are measured on the pose `row` (raw channel values of one frame), so a skeleton whose joints
// carry position channels (Bandai) is measured as it moves. A chain that is too short, or whose
// hip, knee or ankle lacks a full set of three rotation channels, gives no leg.
std::vector<LegChain> find_leg_chains(const SkeletonChannels& skeleton, const std::vector<int>& feet,
                                      const double* row);

struct TwoBoneRotations {
    Quat knee = Quat::Identity();  // world rotation of the shin about the knee, applied first
    Quat hip = Quat::Identity();   // then of the whole leg about the hip
    bool reached = true;  // false: the target was out of reach (the leg points at it, stretched or folded)
};

// World positions of hip, knee and ankle and the ankle's target. bend_axis: the knee's hinge
// (unit length, the way the knee flexes: the normal of (hip - knee) x (ankle - knee) for a bent
// knee): the bend plane's normal is taken on its side, so a knee that is straight or a little
// hyperextended flexes the way it always does (and a straight leg, which spans no plane, bends
// about it) instead of the side flipping from frame to frame. The new ankle
// is hip + hip_rotation * (knee - hip + knee_rotation * (ankle - knee)), which is the target
// when it is reachable.
TwoBoneRotations solve_two_bone_ik(const Vec3& hip, const Vec3& knee, const Vec3& ankle, const Vec3& target,
                                   const Vec3& bend_axis);

}  // namespace warp
