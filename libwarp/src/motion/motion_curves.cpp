#include "warp/motion_curves.hpp"

#include <algorithm>
#include <cmath>

#include "core/parallel_for.hpp"
#include "motion/rotation.hpp"
#include "warp/error.hpp"

namespace warp {

namespace {

constexpr double kPi = 3.14159265358979323846;

bool has_three_rotations(const JointChannels& j) {
    return j.rotation_order.size() == 3 && is_euler_order(j.rotation_order) && j.rotation_columns[0] >= 0 &&
           j.rotation_columns[1] >= 0 && j.rotation_columns[2] >= 0;
}

bool has_three_positions(const JointChannels& j) {
    return j.position_columns[0] >= 0 && j.position_columns[1] >= 0 && j.position_columns[2] >= 0;
}

std::array<double, 3> euler_of_row(const JointChannels& j, const std::vector<double>& row) {
    std::array<double, 3> e{};
    for (int k = 0; k < 3; ++k) e[k] = row[j.rotation_columns[j.rotation_order[k] - 'X']];
    return e;
}

Quat up_rotation(int up_axis, double radians) {
    return Quat(Eigen::AngleAxisd(radians, Vec3::Unit(up_axis)));
}

// The angle of q's twist about the up axis (swing-twist decomposition).
double heading_of(const Quat& q, int up_axis) { return 2.0 * std::atan2(q.vec()[up_axis], q.w()); }

double unwrap_near(double angle, double previous) {
    return angle + 2.0 * kPi * std::round((previous - angle) / (2.0 * kPi));
}

// Frames per block of the per-joint conversions: the block's quaternions stay in cache.
constexpr std::size_t kBlock = 256;

int forward_axis(int up) { return (up + 1) % 3; }
int sideways_axis(int up) { return (up + 2) % 3; }

QuaternionCoeffs coeffs_of(const Quat& q) { return {q.w(), q.x(), q.y(), q.z()}; }
Quat quat_of(const QuaternionCoeffs& c) { return Quat(c.w, c.x, c.y, c.z); }

// The first joint whose ground position moves; -1: none.
int find_travel_joint(const SkeletonChannels& skeleton, const Track& raw, int up) {
    int travel_joint = -1;
    for (std::size_t j = 0; j < skeleton.joints.size() && travel_joint < 0; ++j) {
        const JointChannels& jc = skeleton.joints[j];
        if (!has_three_positions(jc)) continue;
        for (int a = 0; a < 3; ++a) {
            if (a == up) continue;
            const auto& ch = raw.channels[jc.position_columns[a]];
            const auto [lo, hi] = std::minmax_element(ch.begin(), ch.end());
            if (*hi - *lo > 1e-6 * (1.0 + std::abs(*hi))) travel_joint = static_cast<int>(j);
        }
    }
    return travel_joint;
}

// One joint's rotation curves (three rotation-vector components) and, for the travel joint,
// its heading per frame.
struct JointRotation {
    std::array<std::vector<float>, 3> rv;
    std::vector<double> heading;  // travel joint only
};

// The rotation curves of every joint with three rotations, joints in parallel; sets the
// layout's references, uses_heading and start_heading.
std::vector<JointRotation> joint_rotation_curves(MotionCurveLayout& L, const SkeletonChannels& skeleton,
                                                 const Track& raw) {
    const std::size_t n = raw.frames(), J = skeleton.joints.size();
    const int up = L.params.up_axis;
    std::vector<JointRotation> rotations(J);
    // One orientation buffer per thread, reused joint after joint: a fresh 3 MB one per joint
    // costs its page faults again on every joint.
    std::vector<std::vector<Quat>> orientations(std::max(1u, L.params.threads));
    parallel_for(J, L.params.threads, [&](std::size_t j, std::size_t w) {
        const JointChannels& jc = skeleton.joints[j];
        const bool travel = static_cast<int>(j) == L.travel_joint;
        if (!has_three_rotations(jc)) return;
        std::vector<Quat>& q = orientations[w];
        q.resize(n);
        std::array<const float*, 3> angles;
        for (int k = 0; k < 3; ++k)
            angles[k] = raw.channels[jc.rotation_columns[jc.rotation_order[k] - 'X']].data();
        std::vector<double> heading;
        Quat reference = Quat::Identity();
        if (!travel) {
            euler_degrees_to_continuous_quats(q.data(), &reference, angles, n, jc.rotation_order);
        } else {
            euler_degrees_to_quats(q.data(), angles, n, jc.rotation_order);
            make_quat_signs_continuous(q);
            // Root: tilt relative to the heading; the heading itself becomes a turning rate.
            heading.resize(n);
            for (std::size_t t = 0; t < n; ++t) {
                heading[t] = heading_of(q[t], up);
                if (t > 0) heading[t] = unwrap_near(heading[t], heading[t - 1]);
                q[t] = up_rotation(up, -heading[t]) * q[t];
            }
            make_quat_signs_continuous(q);
            L.uses_heading[j] = 1;
            L.start_heading = heading[0];
            reference = mean_quat(q);
        }
        L.reference[j] = coeffs_of(reference);
        const Quat inverse_reference = reference.conjugate();
        std::array<std::vector<float>, 3>& rv = rotations[j].rv;
        for (auto& c : rv) c.resize(n);
        quats_to_rotation_vectors_continuous({rv[0].data(), rv[1].data(), rv[2].data()}, q.data(), n,
                                             inverse_reference, Vec3::Zero());
        rotations[j].heading = std::move(heading);
    });
    return rotations;
}

// The curves as they are laid out, one joint after another.
struct CurveBuilder {
    MotionCurveLayout& L;
    const Track& raw;
    std::vector<std::vector<float>> channels;
    std::vector<char> column_used;

    CurveBuilder(MotionCurveLayout& layout, const Track& r)
        : L(layout), raw(r), column_used(r.channel_count(), 0) {}

    void add(CurveKind kind, int joint, int component, long column, std::vector<float>&& channel) {
        L.curves.push_back({kind, joint, component, column});
        channels.push_back(std::move(channel));
    }
    void add_plain(long column, int joint) {
        if (column < 0 || column_used[column]) return;
        column_used[column] = 1;
        add(CurveKind::Plain, joint, 0, column, std::vector<float>(raw.channels[column]));
    }
    void add_rotation(const JointChannels& jc, int j, JointRotation& rotation, bool travel);
    void add_travel(const JointChannels& jc, int j);
};

void CurveBuilder::add_rotation(const JointChannels& jc, int j, JointRotation& rotation, bool travel) {
    const std::size_t n = raw.frames();
    const std::vector<double> heading = std::move(rotation.heading);
    for (int k = 0; k < 3; ++k) {
        column_used[jc.rotation_columns[k]] = 1;
        add(CurveKind::RotationVector, j, k, -1, std::move(rotation.rv[k]));
    }
    if (!travel) return;
    std::vector<float> turn(n, 0.0f);
    for (std::size_t t = 0; t + 1 < n; ++t) turn[t] = static_cast<float>(heading[t + 1] - heading[t]);
    if (n > 1) turn[n - 1] = turn[n - 2];
    add(CurveKind::RootTurn, j, 0, -1, std::move(turn));
}

// Ground travel per frame in the character's frame at that frame.
void CurveBuilder::add_travel(const JointChannels& jc, int j) {
    const std::size_t n = raw.frames();
    const int up = L.params.up_axis;
    std::vector<double> heading(n, L.start_heading);
    if (has_three_rotations(jc)) {
        double h = L.start_heading;
        const std::size_t turn_channel = channels.size() - 1;
        for (std::size_t t = 0; t < n; ++t) {
            heading[t] = h;
            h += channels[turn_channel][t];
        }
    }
    std::vector<float> forward(n, 0.0f), sideways(n, 0.0f);
    auto position = [&](std::size_t t) {
        Vec3 p;
        for (int a = 0; a < 3; ++a) p[a] = raw.channels[jc.position_columns[a]][t];
        return p;
    };
    for (int a = 0; a < 3; ++a) L.start_position[a] = raw.channels[jc.position_columns[a]][0];
    for (std::size_t t = 0; t + 1 < n; ++t) {
        Vec3 d = position(t + 1) - position(t);
        d[up] = 0.0;
        const Vec3 local = up_rotation(up, -heading[t]) * d;
        forward[t] = static_cast<float>(local[forward_axis(up)]);
        sideways[t] = static_cast<float>(local[sideways_axis(up)]);
    }
    if (n > 1) {
        forward[n - 1] = forward[n - 2];
        sideways[n - 1] = sideways[n - 2];
    }
    for (int a = 0; a < 3; ++a)
        if (a != up) column_used[jc.position_columns[a]] = 1;
    add(CurveKind::RootForward, j, 0, -1, std::move(forward));
    add(CurveKind::RootSideways, j, 0, -1, std::move(sideways));
    add_plain(jc.position_columns[up], j);
}

// Where each kind of curve is among the curves of a layout.
struct CurveChannels {
    std::vector<std::array<long, 3>> rv;  // per joint: its rotation-vector curves, -1: none
    long turn = -1, forward = -1, sideways = -1;
};

// Moves the plain curves into their columns of `raw` and fills the columns no curve holds with
// the first row's values; returns where the other curves are.
CurveChannels place_plain_curves(Track& raw, Track& curves, std::size_t n, const SkeletonChannels& skeleton,
                                 const MotionCurveLayout& L) {
    const std::size_t columns = L.first_row.size(), J = skeleton.joints.size();
    CurveChannels at;
    at.rv.assign(J, {-1, -1, -1});
    std::vector<char> written(columns, 0);
    for (std::size_t c = 0; c < L.curves.size(); ++c) {
        const Curve& cv = L.curves[c];
        switch (cv.kind) {
            case CurveKind::Plain:
                raw.channels[cv.column] = std::move(curves.channels[c]);
                written[cv.column] = 1;
                break;
            case CurveKind::RotationVector:
                at.rv[cv.joint][cv.component] = static_cast<long>(c);
                break;
            case CurveKind::RootTurn:
                at.turn = static_cast<long>(c);
                break;
            case CurveKind::RootForward:
                at.forward = static_cast<long>(c);
                break;
            case CurveKind::RootSideways:
                at.sideways = static_cast<long>(c);
                break;
        }
    }
    for (std::size_t j = 0; j < J; ++j)
        if (at.rv[j][0] >= 0)
            for (long c : skeleton.joints[j].rotation_columns) written[static_cast<std::size_t>(c)] = 1;
    for (std::size_t c = 0; c < columns; ++c)
        if (!written[c]) raw.channels[c].assign(n, static_cast<float>(L.first_row[c]));
    return at;
}

// Heading: integrate the turning rate, in place too (an in-place clip keeps its turns, as game
// clips do; only the ground travel is removed).
std::vector<double> integrated_heading(const Track& curves, std::size_t n, long turn,
                                       const MotionCurveLayout& L) {
    std::vector<double> heading(n, L.start_heading);
    if (turn >= 0 && n > 0) {
        double h = L.start_heading;
        for (std::size_t t = 0; t < n; ++t) {
            heading[t] = h;
            h += curves.channels[turn][t];
        }
    }
    return heading;
}

// Every joint's rotation-vector curves become its Euler angle columns, in their own buffers.
void rotations_to_euler(Track& raw, Track& curves, std::size_t n, const SkeletonChannels& skeleton,
                        const MotionCurveLayout& L, const CurveChannels& at,
                        const std::vector<double>& heading) {
    const int up = L.params.up_axis;
    parallel_for(skeleton.joints.size(), L.params.threads, [&](std::size_t j, std::size_t) {
        const JointChannels& jc = skeleton.joints[j];
        if (at.rv[j][0] < 0) return;
        std::array<double, 3> previous = euler_of_row(jc, L.first_row);
        // Angle k (the order's k-th axis) is written over rotation-vector component k.
        std::array<float*, 3> angles;
        for (int k = 0; k < 3; ++k) angles[k] = curves.channels[at.rv[j][k]].data();
        const std::array<const float*, 3> rv = {angles[0], angles[1], angles[2]};
        const Quat reference = quat_of(L.reference[j]);
        if (!L.uses_heading[j]) {
            rotation_vectors_to_euler_degrees_continuous(angles, rv, n, reference, nullptr, jc.rotation_order,
                                                         previous);
        } else {
            Quat turn[kBlock];
            for (std::size_t first = 0; first < n; first += kBlock) {
                const std::size_t m = std::min(kBlock, n - first);
                for (std::size_t t = 0; t < m; ++t) turn[t] = up_rotation(up, heading[first + t]);
                previous = rotation_vectors_to_euler_degrees_continuous(
                    {angles[0] + first, angles[1] + first, angles[2] + first},
                    {rv[0] + first, rv[1] + first, rv[2] + first}, m, reference, turn, jc.rotation_order,
                    previous);
            }
        }
        for (int k = 0; k < 3; ++k)
            raw.channels[jc.rotation_columns[jc.rotation_order[k] - 'X']] =
                std::move(curves.channels[at.rv[j][k]]);
    });
}

// The speed in place: the mean of `v` over the span centred on each frame (clipped to the clip),
// or over the whole clip when the span is 0 or longer than it.
std::vector<double> travel_speed(const std::vector<float>& v, std::size_t n, std::size_t span) {
    std::vector<double> prefix(n + 1, 0.0);
    for (std::size_t t = 0; t < n; ++t) prefix[t + 1] = prefix[t] + v[t];
    if (span == 0 || span >= n) return std::vector<double>(n, prefix[n] / static_cast<double>(n));
    std::vector<double> mean(n);
    const std::size_t half = span / 2;
    for (std::size_t t = 0; t < n; ++t) {
        const std::size_t a = t >= half ? t - half : 0, e = std::min(n, t + half + 1);
        mean[t] = (prefix[e] - prefix[a]) / static_cast<double>(e - a);
    }
    return mean;
}

// The travel joint's ground position integrated from its speeds. In place the travel speed in
// the character's own frame (forward, sideways: travel_speed) is removed before the steps are
// laid along the heading: the sway stays, the travel goes, whichever way the character faces.
void integrate_travel(Track& raw, const Track& curves, std::size_t n, const SkeletonChannels& skeleton,
                      const MotionCurveLayout& L, const CurveChannels& at,
                      const std::vector<double>& heading) {
    const int up = L.params.up_axis;
    if (!(L.travel_joint >= 0 && at.forward >= 0 && at.sideways >= 0 && n > 0)) return;
    const JointChannels& jc = skeleton.joints[L.travel_joint];
    std::vector<Vec3> p(n);
    const bool in_place = L.params.root == RootMode::InPlace;
    const std::vector<double> forward =
        in_place ? travel_speed(curves.channels[at.forward], n, L.travel_span) : std::vector<double>(n, 0.0);
    const std::vector<double> sideways =
        in_place ? travel_speed(curves.channels[at.sideways], n, L.travel_span) : std::vector<double>(n, 0.0);
    Vec3 pos(L.start_position[0], L.start_position[1], L.start_position[2]);
    for (std::size_t t = 0; t < n; ++t) {
        p[t] = pos;
        Vec3 local = Vec3::Zero();
        local[forward_axis(up)] = curves.channels[at.forward][t] - forward[t];
        local[sideways_axis(up)] = curves.channels[at.sideways][t] - sideways[t];
        pos += up_rotation(up, heading[t]) * local;
    }
    for (int a = 0; a < 3; ++a) {
        if (a == up) continue;
        for (std::size_t t = 0; t < n; ++t)
            raw.channels[jc.position_columns[a]][t] = static_cast<float>(p[t][a]);
    }
}

}  // namespace

bool is_rate_curve(CurveKind kind) {
    return kind == CurveKind::RootForward || kind == CurveKind::RootSideways || kind == CurveKind::RootTurn;
}

std::vector<bool> rate_curve_flags(const MotionCurveLayout& layout) {
    std::vector<bool> flags;
    flags.reserve(layout.curves.size());
    for (const Curve& c : layout.curves) flags.push_back(is_rate_curve(c.kind));
    return flags;
}

MotionCurves motion_to_curves(const SkeletonChannels& skeleton, const Track& raw,
                              const MotionCurveParams& params) {
    const std::size_t n = raw.frames();
    if (!skeleton.joints.empty() && raw.channel_count() != skeleton.column_count)
        throw Error("the motion has " + std::to_string(raw.channel_count()) + " channels, the skeleton " +
                    std::to_string(skeleton.column_count));
    if (n == 0) throw Error("the motion has no frames");
    if (params.up_axis < 0 || params.up_axis > 2) throw Error("the up axis must be 0, 1 or 2");
    const int up = params.up_axis;

    MotionCurves out;
    MotionCurveLayout& L = out.layout;
    L.params = params;
    L.first_row.resize(raw.channel_count());
    for (std::size_t c = 0; c < raw.channel_count(); ++c) L.first_row[c] = raw.channels[c][0];
    const std::size_t J = skeleton.joints.size();
    L.reference.assign(J, QuaternionCoeffs{});
    L.uses_heading.assign(J, 0);
    L.travel_joint = find_travel_joint(skeleton, raw, up);

    std::vector<JointRotation> rotations = joint_rotation_curves(L, skeleton, raw);
    CurveBuilder b(L, raw);
    for (std::size_t j = 0; j < J; ++j) {
        const JointChannels& jc = skeleton.joints[j];
        const int joint = static_cast<int>(j);
        const bool travel = joint == L.travel_joint;
        if (has_three_rotations(jc))
            b.add_rotation(jc, joint, rotations[j], travel);
        else
            for (long c : jc.rotation_columns) b.add_plain(c, joint);
        if (travel) b.add_travel(jc, joint);
        for (long c : jc.position_columns) b.add_plain(c, joint);
    }
    for (std::size_t c = 0; c < raw.channel_count(); ++c) b.add_plain(static_cast<long>(c), -1);

    out.track.rate = raw.rate;
    out.track.channels = std::move(b.channels);
    return out;
}

Track curves_to_motion(const SkeletonChannels& skeleton, const MotionCurveLayout& L, const Track& curves) {
    return curves_to_motion(skeleton, L, Track(curves));
}

// The columns are made in the curves' own buffers where they can be: a plain curve is its
// column, a joint's three rotation-vector curves become its three angle columns (each block
// read whole before its angles are written, see rotation.hpp), so a long output is not laid
// into fresh memory a second time (its page faults and fill are saved). Only the columns no curve holds (the
// travel joint's ground plane, columns without curves) are new.
Track curves_to_motion(const SkeletonChannels& skeleton, const MotionCurveLayout& L, Track&& curves) {
    if (curves.channel_count() != L.curves.size()) throw Error("the curves do not match their layout");
    // Read before the plain curves move out (frames() reads the first channel).
    const std::size_t n = curves.frames();
    Track raw;
    raw.rate = curves.rate;
    raw.channels.resize(L.first_row.size());
    const CurveChannels at = place_plain_curves(raw, curves, n, skeleton, L);
    const std::vector<double> heading = integrated_heading(curves, n, at.turn, L);
    rotations_to_euler(raw, curves, n, skeleton, L, at, heading);
    integrate_travel(raw, curves, n, skeleton, L, at, heading);
    return raw;
}

std::vector<std::size_t> curves_of_joints(const MotionCurveLayout& layout,
                                          const std::vector<std::size_t>& joints) {
    std::vector<std::size_t> out;
    for (std::size_t c = 0; c < layout.curves.size(); ++c) {
        const int j = layout.curves[c].joint;
        if (j >= 0 && std::find(joints.begin(), joints.end(), static_cast<std::size_t>(j)) != joints.end())
            out.push_back(c);
    }
    return out;
}

}  // namespace warp
