#include "warp/footfalls.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "motion/forward_kinematics.hpp"
#include "warp/cycle.hpp"

namespace warp {

namespace {

double percentile(std::vector<double> v, double p) {
    if (v.empty()) return 0.0;
    const auto k = static_cast<std::size_t>(std::clamp(p, 0.0, 1.0) * static_cast<double>(v.size() - 1));
    std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
    return v[k];
}

// One joint of a foot over the clip: world positions per frame.
using Path = std::vector<Vec3>;

// Per interval f -> f+1 of one joint: its height within its own range (0 at the 5th
// percentile, 1 at the 95th; mean of the two frames) and its speed over the ground under it.
struct JointMotion {
    std::vector<double> height, speed;
    bool moves = false;
};

JointMotion joint_motion(const Path& p, int up) {
    JointMotion m;
    const std::size_t n = p.size();
    std::vector<double> h(n);
    for (std::size_t f = 0; f < n; ++f) h[f] = p[f][up];
    const double lo = percentile(h, 0.05), hi = percentile(h, 0.95);
    if (!(hi - lo > 1e-6 * (1.0 + std::abs(hi)))) return m;
    m.moves = true;
    m.height.resize(n - 1);
    std::vector<Vec3> v(n - 1);
    for (std::size_t f = 0; f + 1 < n; ++f) {
        m.height[f] = (0.5 * (h[f] + h[f + 1]) - lo) / (hi - lo);
        v[f] = p[f + 1] - p[f];
        v[f][up] = 0.0;
    }
    // The ground moves with the joint where it is lowest: still on a floor, backwards on a
    // treadmill (a walk in place).
    const double lowest = percentile(m.height, 0.2);
    Vec3 ground = Vec3::Zero();
    std::size_t count = 0;
    for (std::size_t f = 0; f + 1 < n; ++f)
        if (m.height[f] <= lowest) {
            ground += v[f];
            ++count;
        }
    if (count > 0) ground /= static_cast<double>(count);
    m.speed.resize(n - 1);
    for (std::size_t f = 0; f + 1 < n; ++f) m.speed[f] = (v[f] - ground).norm();
    return m;
}

// The foot as one: the slower and the lower of its joints, per interval.
JointMotion foot_motion(const std::vector<const Path*>& joints, int up) {
    JointMotion foot;
    for (const Path* p : joints) {
        JointMotion m = joint_motion(*p, up);
        if (!m.moves) continue;
        if (!foot.moves) {
            foot = std::move(m);
            continue;
        }
        for (std::size_t f = 0; f < foot.speed.size(); ++f) {
            foot.speed[f] = std::min(foot.speed[f], m.speed[f]);
            foot.height[f] = std::min(foot.height[f], m.height[f]);
        }
    }
    return foot;
}

// The instant x (intervals, fractional) between intervals f - 1 and f where v crosses level.
double crossing(const std::vector<double>& v, std::size_t f, double level) {
    const double prev = v[f - 1], now = v[f];
    return static_cast<double>(f) - 1.0 +
           (prev != now ? std::clamp((prev - level) / (prev - now), 0.0, 1.0) : 1.0);
}

// The instant (frames) a contact found at interval f began: where the foot came down through a
// quarter of its height range, the crossing nearest before f within `reach` intervals (the heel
// strikes before the foot is flat and still), or after f within the contact. Timed by the
// height, a footfall is found at the same instant whether the foot stood still or slid a little,
// before or after a foot lock planted it; the reach keeps a toe that dips low in mid-swing out.
double landing(const JointMotion& m, std::size_t f, double leave, double reach) {
    const double level = 0.25;
    std::size_t g = f;
    if (m.height[g] <= level) {
        while (g > 1 && m.height[g - 1] <= level && static_cast<double>(f - g + 1) <= reach) --g;
    } else {
        while (g + 1 < m.height.size() && m.height[g] > level && m.speed[g] <= leave) ++g;
    }
    if (g >= 1 && m.height[g - 1] > level && m.height[g] <= level) return 0.5 + crossing(m.height, g, level);
    return 0.5 + static_cast<double>(f);
}

// Contact starts of one foot, in frames (interval f is centred on f + 1/2). A foot that never
// stands still where it is lowest (it slides, as in some animation) has its contacts from its
// height alone: down at a quarter of its range, up again above 45 %.
std::vector<double> contact_starts(const JointMotion& m, double reach) {
    std::vector<double> starts;
    const double swing = percentile(m.speed, 0.9);
    if (!(swing > 0.0)) return starts;
    const double enter = 0.2 * swing, leave = swing / 3.0;
    std::vector<double> lowest;
    const double low = percentile(m.height, 0.2);
    for (std::size_t f = 0; f < m.speed.size(); ++f)
        if (m.height[f] <= low) lowest.push_back(m.speed[f]);
    const bool slides = percentile(lowest, 0.5) > enter;
    auto down = [&](std::size_t f) {
        return slides ? m.height[f] <= 0.25 : m.speed[f] < enter && m.height[f] < 0.35;
    };
    auto up = [&](std::size_t f) {
        return slides ? m.height[f] > 0.45 : m.speed[f] > leave || m.height[f] > 0.6;
    };
    bool lifted = up(0);
    for (std::size_t f = 1; f < m.speed.size(); ++f) {
        if (lifted && down(f)) {
            starts.push_back(landing(m, f, leave, reach));
            lifted = false;
        } else if (!lifted && up(f)) {
            lifted = true;
        }
    }
    return starts;
}

// The foot's gait cycle in frames (the period of its height; 0 when it has none).
double gait_cycle(const JointMotion& m, double rate) {
    std::vector<float> h(m.height.begin(), m.height.end());
    const Cycle cycle = detect_cycle(h.data(), h.size(), rate);
    return cycle.found ? cycle.frames : 0.0;
}

// Starts closer than half the gait cycle are one contact: the first is kept.
std::vector<double> one_per_cycle(const std::vector<double>& starts, double cycle) {
    if (!(cycle > 0.0) || starts.empty()) return starts;
    std::vector<double> kept{starts[0]};
    for (std::size_t k = 1; k < starts.size(); ++k)
        if (starts[k] - kept.back() >= 0.5 * cycle) kept.push_back(starts[k]);
    return kept;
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

    std::vector<Path> position(joints, Path(frames));
    std::vector<JointPose> poses;
    std::vector<double> row(skeleton.column_count);
    for (std::size_t f = 0; f < frames; ++f) {
        for (std::size_t c = 0; c < row.size(); ++c) row[c] = raw.channels[c][f];
        forward_kinematics(poses, skeleton, row.data());
        for (std::size_t j = 0; j < joints; ++j) position[j][f] = poses[j].position;
    }
    std::vector<std::pair<double, int>> leaves;
    for (std::size_t j = 0; j < joints; ++j)
        if (!has_child[j] && skeleton.joints[j].parent >= 0) {
            double sum = 0.0;
            for (const Vec3& p : position[j]) sum += p[up_axis];
            leaves.push_back({sum / static_cast<double>(frames), static_cast<int>(j)});
        }
    std::sort(leaves.begin(), leaves.end());
    for (std::size_t k = 0; k < leaves.size() && k < 2; ++k) out.feet.push_back(leaves[k].second);

    std::vector<std::pair<double, int>> falls;
    for (std::size_t k = 0; k < out.feet.size(); ++k) {
        const auto leaf = static_cast<std::size_t>(out.feet[k]);
        std::vector<const Path*> foot{&position[leaf]};
        const int above = skeleton.joints[leaf].parent;
        if (above >= 0 && skeleton.joints[static_cast<std::size_t>(above)].parent >= 0)
            foot.push_back(&position[static_cast<std::size_t>(above)]);
        const JointMotion m = foot_motion(foot, up_axis);
        if (!m.moves) continue;
        // Without a cycle the heel may strike a fifth of a second before the foot is flat.
        const double cycle = gait_cycle(m, raw.rate);
        const double reach = cycle > 0.0 ? 0.25 * cycle : 0.2 * raw.rate;
        for (double x : one_per_cycle(contact_starts(m, reach), cycle))
            falls.push_back({x / raw.rate, static_cast<int>(k)});
    }
    std::sort(falls.begin(), falls.end());
    for (const auto& [t, k] : falls) {
        out.times.push_back(t);
        out.foot.push_back(k);
    }
    return out;
}

}  // namespace warp
