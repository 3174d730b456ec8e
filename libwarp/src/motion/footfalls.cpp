#include "warp/footfalls.hpp"

#include <algorithm>
#include <numeric>

#include "motion/forward_kinematics.hpp"

namespace warp {

namespace {

double percentile(std::vector<double> v, double p) {
    if (v.empty()) return 0.0;
    const auto k = static_cast<std::size_t>(std::clamp(p, 0.0, 1.0) * static_cast<double>(v.size() - 1));
    std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
    return v[k];
}

}  // namespace

Footfalls detect_footfalls(const SkeletonChannels& skeleton, const Track& raw, int up_axis) {
    Footfalls out;
    const std::size_t joints = skeleton.joints.size(), frames = raw.frames();
    if (joints == 0 || frames < 4 || raw.channel_count() != skeleton.column_count || !(raw.rate > 0))
        return out;
    std::vector<char> has_child(joints, 0);
    for (const JointChannels& j : skeleton.joints)
        if (j.parent >= 0) has_child[static_cast<std::size_t>(j.parent)] = 1;

    std::vector<std::vector<double>> height(joints, std::vector<double>(frames));
    std::vector<JointPose> poses;
    std::vector<double> row(skeleton.column_count);
    for (std::size_t f = 0; f < frames; ++f) {
        for (std::size_t c = 0; c < row.size(); ++c) row[c] = raw.channels[c][f];
        forward_kinematics(poses, skeleton, row.data());
        for (std::size_t j = 0; j < joints; ++j) height[j][f] = poses[j].position[up_axis];
    }
    std::vector<std::pair<double, int>> leaves;
    for (std::size_t j = 0; j < joints; ++j)
        if (!has_child[j] && skeleton.joints[j].parent >= 0)
            leaves.push_back(
                {std::accumulate(height[j].begin(), height[j].end(), 0.0) / static_cast<double>(frames),
                 static_cast<int>(j)});
    std::sort(leaves.begin(), leaves.end());
    for (std::size_t k = 0; k < leaves.size() && k < 2; ++k) out.feet.push_back(leaves[k].second);

    std::vector<std::pair<double, int>> falls;
    for (std::size_t k = 0; k < out.feet.size(); ++k) {
        const std::vector<double>& h = height[static_cast<std::size_t>(out.feet[k])];
        const double lo = percentile(h, 0.05), hi = percentile(h, 0.95);
        if (!(hi - lo > 1e-6 * (1.0 + std::abs(hi)))) continue;
        const double down = lo + 0.25 * (hi - lo), up = lo + 0.45 * (hi - lo);
        bool lifted = h[0] > up;
        for (std::size_t f = 1; f < frames; ++f) {
            if (lifted && h[f] <= down && h[f - 1] > down) {
                const double x = static_cast<double>(f - 1) + (h[f - 1] - down) / (h[f - 1] - h[f]);
                falls.push_back({x / raw.rate, static_cast<int>(k)});
                lifted = false;
            } else if (!lifted && h[f] > up) {
                lifted = true;
            }
        }
    }
    std::sort(falls.begin(), falls.end());
    for (const auto& [t, k] : falls) {
        out.times.push_back(t);
        out.foot.push_back(k);
    }
    return out;
}

}  // namespace warp
