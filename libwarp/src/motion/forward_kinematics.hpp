#pragma once
// Forward kinematics over the plain skeleton description motion curves use
// (warp/motion_curves.hpp): world position and orientation of every joint for one frame of raw
// channel values. BVH semantics: a joint's translation from its parent is its OFFSET, with
// each axis that has a position channel taking that channel's value instead; its local
// rotation is the product of its rotation channels in channel order (R = R_first R_second
// R_third, degrees); world = parent world * (translate, then rotate).
#include <cstddef>
#include <vector>

#include "motion/rotation.hpp"
#include "warp/motion_curves.hpp"

namespace warp {

struct JointPose {
    Vec3 position = Vec3::Zero();         // world position of the joint (file units)
    Quat orientation = Quat::Identity();  // world orientation of the joint's frame
};

// row: skeleton.column_count raw values of one frame. out: one pose per joint (resized).
void forward_kinematics(std::vector<JointPose>& out, const SkeletonChannels& skeleton, const double* row);

// The same for the joints `needed` marks only (one flag per joint; every needed joint's parent
// must be needed too, as for the chain from the root down to a foot): the others' poses are
// left as they were, and their channels are not read.
void forward_kinematics(std::vector<JointPose>& out, const SkeletonChannels& skeleton, const double* row,
                        const std::vector<char>& needed);

// Where a point fixed in joint `pose`'s frame at `offset` lies in the world (an End Site).
inline Vec3 point_in_joint_frame(const JointPose& pose, const Vec3& offset) {
    return pose.position + pose.orientation * offset;
}

}  // namespace warp
