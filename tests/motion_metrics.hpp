#pragma once
// Measures of a warped motion shared by the motion tests: per-frame pose steps and angular
// velocity jumps (joint rotations as quaternions, so Euler wraps do not count), Euler wraps,
// arm-vs-leg lag, root travel and foot slide.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "av/motion_clip.hpp"
#include "motion/forward_kinematics.hpp"
#include "motion/rotation.hpp"
#include "warp/joint_groups.hpp"

namespace motion_metrics {

// q[joint][frame] for joints with three rotation channels.
inline std::vector<std::vector<warp::Quat>> joint_quats(const warp::SkeletonChannels& s,
                                                        const warp::Track& raw) {
    std::vector<std::vector<warp::Quat>> out;
    for (const auto& j : s.joints) {
        if (j.rotation_order.size() != 3) continue;
        std::vector<warp::Quat> q(raw.frames());
        for (std::size_t t = 0; t < raw.frames(); ++t) {
            std::array<double, 3> e;
            for (int k = 0; k < 3; ++k) e[k] = raw.channels[j.rotation_columns[j.rotation_order[k] - 'X']][t];
            q[t] = warp::euler_degrees_to_quat(e, j.rotation_order);
        }
        out.push_back(std::move(q));
    }
    return out;
}

// Angular velocity of every joint from frame t to t+1 (t = 0 .. n-2), wrapping at the end when
// `cyclic` (then n values: the last is from frame n-1 to frame 0).
inline std::vector<std::vector<warp::Vec3>> angular_velocity(const std::vector<std::vector<warp::Quat>>& q,
                                                             bool cyclic) {
    std::vector<std::vector<warp::Vec3>> w;
    for (const auto& j : q) {
        const std::size_t n = j.size();
        std::vector<warp::Vec3> v;
        for (std::size_t t = 0; t + 1 < n + (cyclic ? 1 : 0); ++t)
            v.push_back(warp::quat_to_rotation_vector(j[t].conjugate() * j[(t + 1) % n]));
        w.push_back(std::move(v));
    }
    return w;
}

struct FrameStats {
    std::vector<double> pose_step;      // per step t -> t+1: RMS over joints of |w|
    std::vector<double> velocity_jump;  // per frame t+1: RMS over joints of |w_{t+1} - w_t|
};

inline FrameStats frame_stats(const warp::SkeletonChannels& s, const warp::Track& raw, bool cyclic = false) {
    const auto w = angular_velocity(joint_quats(s, raw), cyclic);
    FrameStats f;
    if (w.empty()) return f;
    const std::size_t m = w[0].size();
    for (std::size_t t = 0; t < m; ++t) {
        double a = 0, b = 0;
        for (const auto& j : w) {
            a += j[t].squaredNorm();
            const std::size_t next = (t + 1) % m;
            if (cyclic || t + 1 < m) b += (j[next] - j[t]).squaredNorm();
        }
        f.pose_step.push_back(std::sqrt(a / w.size()));
        if (cyclic || t + 1 < m) f.velocity_jump.push_back(std::sqrt(b / w.size()));
    }
    return f;
}

inline double percentile(std::vector<double> v, double p) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, static_cast<std::size_t>(p * (v.size() - 1) + 0.5))];
}

// Rotation channels jumping by more than 90 degrees between frames.
inline std::size_t euler_wraps(const warp::SkeletonChannels& s, const warp::Track& raw) {
    std::size_t n = 0;
    for (const auto& j : s.joints)
        for (long c : j.rotation_columns) {
            if (c < 0) continue;
            const auto& x = raw.channels[c];
            for (std::size_t t = 1; t < x.size(); ++t)
                if (std::abs(x[t] - x[t - 1]) > 90.0f) ++n;
        }
    return n;
}

// Ground distance travelled per frame by the first joint whose position moves (Y up).
inline double travel_per_frame(const warp::SkeletonChannels& s, const warp::Track& raw) {
    for (const auto& j : s.joints) {
        if (j.position_columns[0] < 0) continue;
        const auto& x = raw.channels[j.position_columns[0]];
        const auto& z = raw.channels[j.position_columns[2]];
        double d = 0;
        for (std::size_t t = 1; t < x.size(); ++t) d += std::hypot(x[t] - x[t - 1], z[t] - z[t - 1]);
        if (d > 1e-6) return d / static_cast<double>(x.size() - 1);
    }
    return 0.0;
}

// Ground path of the first joint whose position moves (Y up): x, z per frame.
inline std::vector<std::pair<double, double>> ground_path(const warp::SkeletonChannels& s,
                                                          const warp::Track& raw) {
    for (const auto& j : s.joints) {
        if (j.position_columns[0] < 0) continue;
        const auto& x = raw.channels[j.position_columns[0]];
        const auto& z = raw.channels[j.position_columns[2]];
        std::vector<std::pair<double, double>> p;
        for (std::size_t t = 0; t < x.size(); ++t) p.push_back({x[t], z[t]});
        if (std::abs(x.back() - x.front()) + std::abs(z.back() - z.front()) > 1e-6) return p;
    }
    return {};
}

// Travel per cycle: the median, over every cycle-long span, of the straight distance covered.
inline double travel_per_cycle(const warp::SkeletonChannels& s, const warp::Track& raw, std::size_t cycle) {
    const auto p = ground_path(s, raw);
    std::vector<double> d;
    for (std::size_t t = 0; t + cycle < p.size(); ++t)
        d.push_back(std::hypot(p[t + cycle].first - p[t].first, p[t + cycle].second - p[t].second));
    std::sort(d.begin(), d.end());
    return d.empty() ? 0.0 : d[d.size() / 2];
}

// Path length per cycle: the median, over every cycle-long span, of the ground distance walked
// along the path (what root velocities keep, turning or not).
inline double path_per_cycle(const warp::SkeletonChannels& s, const warp::Track& raw, std::size_t cycle) {
    const auto p = ground_path(s, raw);
    if (p.size() < 2) return 0.0;
    std::vector<double> along(p.size(), 0.0);
    for (std::size_t t = 1; t < p.size(); ++t)
        along[t] = along[t - 1] + std::hypot(p[t].first - p[t - 1].first, p[t].second - p[t - 1].second);
    std::vector<double> d;
    for (std::size_t t = 0; t + cycle < p.size(); ++t) d.push_back(along[t + cycle] - along[t]);
    std::sort(d.begin(), d.end());
    return d.empty() ? 0.0 : d[d.size() / 2];
}

// One curve: the rotation-vector component of the first joint of `group` that swings most.
inline std::vector<double> swing_curve(const warp::SkeletonChannels& s, const warp::Track& raw,
                                       const std::string& group) {
    const warp::JointGrouping g = warp::automatic_joint_groups(s);
    const warp::MotionCurves mc = warp::motion_to_curves(s, raw);
    for (const auto& grp : g.groups) {
        if (grp.name != group) continue;
        const auto channels = warp::curves_of_joints(mc.layout, grp.joints);
        std::size_t best = channels.front();
        double best_spread = -1;
        for (std::size_t c : channels) {
            if (mc.layout.curves[c].kind != warp::CurveKind::RotationVector) continue;
            const auto& x = mc.track.channels[c];
            const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
            if (*hi - *lo > best_spread) {
                best_spread = *hi - *lo;
                best = c;
            }
        }
        return std::vector<double>(mc.track.channels[best].begin(), mc.track.channels[best].end());
    }
    return {};
}

// The lag (frames, |lag| <= max_lag) maximising the correlation of a(t) with b(t + lag).
inline int best_lag(const std::vector<double>& a, const std::vector<double>& b, int max_lag) {
    auto centred = [](std::vector<double> v) {
        double m = 0;
        for (double x : v) m += x;
        m /= v.size();
        for (double& x : v) x -= m;
        return v;
    };
    const auto x = centred(a), y = centred(b);
    int best = 0;
    double best_c = -INFINITY;
    for (int lag = -max_lag; lag <= max_lag; ++lag) {
        double c = 0;
        std::size_t count = 0;
        for (std::size_t t = 0; t < x.size(); ++t) {
            const long u = static_cast<long>(t) + lag;
            if (u < 0 || u >= static_cast<long>(y.size())) continue;
            c += x[t] * y[u];
            ++count;
        }
        if (count && c / count > best_c) {
            best_c = c / count;
            best = lag;
        }
    }
    return best;
}

// Foot slide: the mean horizontal speed (file units per frame, Y up) of the feet (joints named
// Foot or Ankle, not Toe, as bench/motion.py picks them) while in contact, contact being the
// lowest 15 % of the foot's height range; the mean over the feet. Only steps from frames in
// [first, last) count (a section of the input: the cycles a warp repeats). 0 without feet.
inline double foot_slide(const warp::SkeletonChannels& s, const warp::Track& raw, std::size_t first = 0,
                         std::size_t last = static_cast<std::size_t>(-1)) {
    std::vector<std::size_t> feet;
    for (std::size_t j = 0; j < s.joints.size(); ++j) {
        const std::string& n = s.joints[j].name;
        const bool foot = n.find("Foot") != std::string::npos || n.find("foot") != std::string::npos ||
                          n.find("Ankle") != std::string::npos || n.find("ankle") != std::string::npos;
        if (foot && n.find("Toe") == std::string::npos && n.find("toe") == std::string::npos)
            feet.push_back(j);
    }
    const std::size_t frames = raw.frames();
    if (feet.empty() || frames < 2) return 0.0;
    std::vector<std::vector<warp::Vec3>> p(feet.size(), std::vector<warp::Vec3>(frames));
    std::vector<warp::JointPose> poses;
    std::vector<double> row(s.column_count);
    for (std::size_t t = 0; t < frames; ++t) {
        for (std::size_t c = 0; c < row.size(); ++c) row[c] = raw.channels[c][t];
        warp::forward_kinematics(poses, s, row.data());
        for (std::size_t k = 0; k < feet.size(); ++k) p[k][t] = poses[feet[k]].position;
    }
    double total = 0.0;
    std::size_t counted = 0;
    for (const auto& foot : p) {
        double lo = INFINITY, hi = -INFINITY;
        for (const warp::Vec3& v : foot) {
            lo = std::min(lo, v.y());
            hi = std::max(hi, v.y());
        }
        double sum = 0.0;
        std::size_t n = 0;
        for (std::size_t t = first; t + 1 < frames && t < last; ++t) {
            if (!(foot[t].y() < lo + 0.15 * (hi - lo))) continue;
            sum += std::hypot(foot[t + 1].x() - foot[t].x(), foot[t + 1].z() - foot[t].z());
            ++n;
        }
        if (n) {
            total += sum / static_cast<double>(n);
            ++counted;
        }
    }
    return counted ? total / static_cast<double>(counted) : 0.0;
}

}  // namespace motion_metrics
