#include "motion/stance_feet.hpp"

#include <algorithm>
#include <cmath>

#include "motion/forward_kinematics.hpp"
#include "warp/footfalls.hpp"

namespace warp {

namespace {

// Per foot and frame: contact, whole up to a fifth of the foot's height range (5th to 95th
// percentile) above its lowest, none from 30 % up.
std::vector<std::vector<double>> contact_weights(const std::vector<std::vector<Vec3>>& foot, int up) {
    const std::size_t feet = foot.size(), n = feet > 0 ? foot[0].size() : 0;
    std::vector<std::vector<double>> contact(feet, std::vector<double>(n, 0.0));
    for (std::size_t k = 0; k < feet; ++k) {
        std::vector<double> h(n);
        for (std::size_t f = 0; f < n; ++f) h[f] = foot[k][f][up];
        std::vector<double> sorted = h;
        std::sort(sorted.begin(), sorted.end());
        const double lo = sorted[n / 20], hi = sorted[n - 1 - n / 20];
        if (!(hi - lo > 1e-9)) continue;
        for (std::size_t f = 0; f < n; ++f)
            contact[k][f] = std::clamp((0.3 - (h[f] - lo) / (hi - lo)) / 0.1, 0.0, 1.0);
    }
    return contact;
}

// A foot moving this fast counts half as much as a still one (5 % of the root's median ground
// speed): of two feet near the ground, the one standing is held, not the one landing.
double still_speed(const std::vector<Vec3>& root, int up) {
    const std::size_t n = root.size();
    std::vector<double> speed(n - 1);
    for (std::size_t t = 0; t + 1 < n; ++t) {
        Vec3 d = root[t + 1] - root[t];
        d[up] = 0.0;
        speed[t] = d.norm();
    }
    std::nth_element(speed.begin(), speed.begin() + static_cast<long>(speed.size() / 2), speed.end());
    return std::max(1e-9, 0.05 * speed[speed.size() / 2]);
}

}  // namespace

double plant_stance_feet(Track& raw, const SkeletonChannels& skeleton, const MotionCurveLayout& layout,
                         const TurnBudget& budget) {
    const std::size_t n = raw.frames();
    if (!budget.applied || layout.travel_joint < 0 || n < 4 || raw.channel_count() != skeleton.column_count)
        return 0.0;
    const int up = layout.params.up_axis;
    const Footfalls footfalls = detect_footfalls(skeleton, raw, up);
    if (footfalls.feet.empty()) return 0.0;
    const auto travel = static_cast<std::size_t>(layout.travel_joint);
    const JointChannels& tj = skeleton.joints[travel];
    for (long col : tj.position_columns)
        if (col < 0) return 0.0;

    // Each foot is held at the joint above its leaf (the ankle or the ball of the foot,
    // whichever the skeleton has): the leaf itself, a toe, is planted only at push-off.
    const std::size_t feet = footfalls.feet.size();
    std::vector<std::size_t> held(feet);
    for (std::size_t k = 0; k < feet; ++k) {
        const JointChannels& leaf = skeleton.joints[static_cast<std::size_t>(footfalls.feet[k])];
        held[k] = leaf.parent >= 0 ? static_cast<std::size_t>(leaf.parent)
                                   : static_cast<std::size_t>(footfalls.feet[k]);
    }
    std::vector<std::vector<Vec3>> foot(feet, std::vector<Vec3>(n));
    std::vector<Vec3> root(n);
    std::vector<Quat> frame_of_travel(n);  // orientation of the travel joint's parent frame
    std::vector<JointPose> poses;
    std::vector<double> row(skeleton.column_count);
    for (std::size_t f = 0; f < n; ++f) {
        for (std::size_t c = 0; c < row.size(); ++c) row[c] = raw.channels[c][f];
        forward_kinematics(poses, skeleton, row.data());
        root[f] = poses[travel].position;
        frame_of_travel[f] =
            tj.parent >= 0 ? poses[static_cast<std::size_t>(tj.parent)].orientation : Quat::Identity();
        for (std::size_t k = 0; k < feet; ++k) foot[k][f] = poses[held[k]].position;
    }
    const std::vector<std::vector<double>> contact = contact_weights(foot, up);
    const double still = still_speed(root, up);

    Vec3 shift = Vec3::Zero();
    double largest = 0.0;
    for (std::size_t f = 1; f < n; ++f) {
        const std::size_t t = f - 1;
        double weights = 0.0, most = 0.0;
        Vec3 slide = Vec3::Zero();
        for (std::size_t k = 0; k < feet; ++k) {
            Vec3 d = foot[k][f] - foot[k][t];
            d[up] = 0.0;
            const double w = contact[k][t] / (d.norm() + still);
            weights += w;
            most = std::max(most, contact[k][t]);
            slide += w * d;
        }
        if (weights > 0.0) shift -= (most / weights) * slide;
        if (shift.isZero(0.0)) continue;
        const Vec3 local = frame_of_travel[f].conjugate() * shift;
        for (int a = 0; a < 3; ++a)
            raw.channels[static_cast<std::size_t>(tj.position_columns[a])][f] += static_cast<float>(local[a]);
        largest = std::max(largest, shift.norm());
    }
    return largest;
}

}  // namespace warp
