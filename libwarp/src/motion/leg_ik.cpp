#include "motion/leg_ik.hpp"

#include <algorithm>
#include <cmath>

#include "motion/forward_kinematics.hpp"

namespace warp {

namespace {

bool full_rotation(const JointChannels& j) {
    if (!is_euler_order(j.rotation_order)) return false;
    for (long c : j.rotation_columns)
        if (c < 0) return false;
    return true;
}

}  // namespace

std::vector<LegChain> find_leg_chains(const SkeletonChannels& skeleton, const std::vector<int>& feet,
                                      const double* row) {
    std::vector<LegChain> legs;
    const std::size_t n = skeleton.joints.size();
    std::vector<int> children(n, 0);
    for (const JointChannels& j : skeleton.joints)
        if (j.parent >= 0) ++children[static_cast<std::size_t>(j.parent)];
    std::vector<JointPose> poses;
    forward_kinematics(poses, skeleton, row);
    for (int foot : feet) {
        if (foot < 0 || static_cast<std::size_t>(foot) >= n) continue;
        // Leaf first, up to (not including) the joint whose children branch.
        std::vector<std::size_t> chain{static_cast<std::size_t>(foot)};
        for (;;) {
            const int p = skeleton.joints[chain.back()].parent;
            if (p < 0 || children[static_cast<std::size_t>(p)] > 1 ||
                skeleton.joints[static_cast<std::size_t>(p)].parent < 0)
                break;
            chain.push_back(static_cast<std::size_t>(p));
        }
        std::reverse(chain.begin(), chain.end());  // hip side first
        if (chain.size() < 3) continue;
        // bone[i]: length from chain[i]'s parent to chain[i]; the thigh and the shin are the
        // consecutive pair ending at chain[k] and chain[k + 1] with the largest sum.
        auto bone = [&](std::size_t i) {
            return (poses[chain[i]].position - poses[chain[i - 1]].position).norm();
        };
        std::size_t best = 0;
        double longest = -1.0;
        for (std::size_t k = 1; k + 1 < chain.size(); ++k) {
            const double sum = bone(k) + bone(k + 1);
            if (sum > longest) {
                longest = sum;
                best = k;
            }
        }
        const LegChain leg{chain[best - 1], chain[best], chain[best + 1]};
        if (!(bone(best) > 0.0 && bone(best + 1) > 0.0)) continue;
        if (!full_rotation(skeleton.joints[leg.hip]) || !full_rotation(skeleton.joints[leg.knee]) ||
            !full_rotation(skeleton.joints[leg.ankle]))
            continue;
        legs.push_back(leg);
    }
    return legs;
}

TwoBoneRotations solve_two_bone_ik(const Vec3& hip, const Vec3& knee, const Vec3& ankle, const Vec3& target,
                                   const Vec3& bend_axis) {
    TwoBoneRotations r;
    const Vec3 thigh = knee - hip, shin = ankle - knee;
    const double l1 = thigh.norm(), l2 = shin.norm();
    const Vec3 to_target = target - hip;
    const double wanted = to_target.norm();
    if (!(l1 > 0.0 && l2 > 0.0) || !(wanted > 0.0)) {
        r.reached = false;
        return r;
    }
    // The hip-ankle distance the knee can make: from folded (|l1 - l2|) to straight (l1 + l2),
    // a hair inside so the knee's angle stays defined.
    const double shortest = std::abs(l1 - l2) * (1.0 + 1e-9) + 1e-12, longest = (l1 + l2) * (1.0 - 1e-9);
    const double d = std::clamp(wanted, shortest, longest);
    r.reached = d == wanted;

    // Interior angle at the knee, now and wanted; the shin turns about the hinge by the difference
    // (rotating the shin about up x down = thigh-side x shin-side opens the knee).
    const Vec3 up = -thigh, down = shin;
    Vec3 axis = up.cross(down);
    if (axis.norm() < 1e-9 * l1 * l2)
        axis = bend_axis;
    else if (axis.dot(bend_axis) < 0.0)
        axis = -axis;  // hyperextended: the hinge keeps its side
    axis.normalize();
    const double now = std::atan2(up.cross(down).dot(axis), up.dot(down));
    const double cos_wanted = std::clamp((l1 * l1 + l2 * l2 - d * d) / (2.0 * l1 * l2), -1.0, 1.0);
    r.knee = Quat(Eigen::AngleAxisd(std::acos(cos_wanted) - now, axis));
    const Vec3 reached_ankle = thigh + r.knee * shin;  // relative to the hip, |.| = d
    r.hip = Quat::FromTwoVectors(reached_ankle, to_target);
    return r;
}

}  // namespace warp
