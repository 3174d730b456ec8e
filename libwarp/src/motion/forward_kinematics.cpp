#include "motion/forward_kinematics.hpp"
#include "warp/skeleton_points.hpp"

#include <cmath>

namespace warp {

namespace {

void pose_joint(std::vector<JointPose>& out, const SkeletonChannels& skeleton, const double* row,
                std::size_t j) {
    constexpr double kRadiansPerDegree = 3.14159265358979323846 / 180.0;
    const JointChannels& joint = skeleton.joints[j];
    Vec3 local(joint.offset[0], joint.offset[1], joint.offset[2]);
    for (int axis = 0; axis < 3; ++axis)
        if (joint.position_columns[axis] >= 0) local[axis] = row[joint.position_columns[axis]];
    // rotation_order may name fewer than three axes (joints with partial rotation channels).
    Quat local_rotation = Quat::Identity();
    for (char c : joint.rotation_order) {
        const int axis = c - 'X';
        if (axis < 0 || axis > 2 || joint.rotation_columns[axis] < 0) continue;
        const double angle = row[joint.rotation_columns[axis]] * kRadiansPerDegree;
        local_rotation = local_rotation * Quat(Eigen::AngleAxisd(angle, Vec3::Unit(axis)));
    }
    if (joint.parent < 0) {
        out[j].position = local;
        out[j].orientation = local_rotation.normalized();
    } else {
        const JointPose& parent = out[static_cast<std::size_t>(joint.parent)];
        out[j].position = parent.position + parent.orientation * local;
        out[j].orientation = (parent.orientation * local_rotation).normalized();
    }
}

}  // namespace

void forward_kinematics(std::vector<JointPose>& out, const SkeletonChannels& skeleton, const double* row) {
    out.resize(skeleton.joints.size());
    for (std::size_t j = 0; j < skeleton.joints.size(); ++j) pose_joint(out, skeleton, row, j);
}

void forward_kinematics(std::vector<JointPose>& out, const SkeletonChannels& skeleton, const double* row,
                        const std::vector<char>& needed) {
    out.resize(skeleton.joints.size());
    for (std::size_t j = 0; j < skeleton.joints.size(); ++j)
        if (j < needed.size() && needed[j]) pose_joint(out, skeleton, row, j);
}

}  // namespace warp

namespace warp {

std::vector<Point3> skeleton_points(const SkeletonChannels& skeleton, const double* values,
                                    std::size_t frames, const std::vector<EndSite>& end_sites) {
    const std::size_t joints = skeleton.joints.size(), points = joints + end_sites.size();
    std::vector<Point3> out(frames * points);
    std::vector<JointPose> pose;
    auto point3 = [](const Vec3& v) { return Point3{v[0], v[1], v[2]}; };
    for (std::size_t f = 0; f < frames; ++f) {
        forward_kinematics(pose, skeleton, values + f * skeleton.column_count);
        Point3* row = &out[f * points];
        for (std::size_t j = 0; j < joints; ++j) row[j] = point3(pose[j].position);
        for (std::size_t e = 0; e < end_sites.size(); ++e) {
            const auto& o = end_sites[e].offset;
            row[joints + e] = point3(point_in_joint_frame(pose[end_sites[e].joint], Vec3(o[0], o[1], o[2])));
        }
    }
    return out;
}

}  // namespace warp
