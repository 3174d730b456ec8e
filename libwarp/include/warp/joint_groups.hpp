#pragma once
// Joint groups (design §5): the limbs whose curves share one cycle — left leg, right leg, left
// arm, right arm, spine/head. Found by the joints' names where real files name them (LeftUpLeg,
// lHip, UpperLeg_L, mixamorig:LeftArm, ...), else by the hierarchy's shape (the pelvis splits
// into two legs and a spine, the chest into two arms and a neck; left is +X in a character
// facing +Z; a rest pose facing elsewhere may swap the left/right names of a pair, never the
// pairs), else one group for the whole body.
#include <cstddef>
#include <string>
#include <vector>

#include "warp/motion_curves.hpp"

namespace warp {

struct JointGroup {
    std::string name;  // "left_leg", "right_leg", "left_arm", "right_arm", "spine", or a user's name
    std::vector<std::size_t> joints;  // indices into SkeletonChannels::joints
};

enum class GroupSource { Names, Topology, WholeBody, Explicit };

struct JointGrouping {
    std::vector<JointGroup> groups;  // non-empty groups only
    GroupSource source = GroupSource::WholeBody;
};

JointGrouping automatic_joint_groups(const SkeletonChannels& skeleton);

// Heuristic classification of one joint name: "left"/"right"/"" and "leg"/"arm"/"".
struct JointNameClass {
    std::string side;
    std::string limb;
};
JointNameClass classify_joint_name(const std::string& name);

// Groups named by the user, as (group name, joint names). Joints nobody names go to a group
// "rest". Throws warp::Error naming an unknown joint or a joint named twice.
JointGrouping explicit_joint_groups(
    const SkeletonChannels& skeleton,
    const std::vector<std::pair<std::string, std::vector<std::string>>>& groups);

const char* group_source_name(GroupSource s);

}  // namespace warp
