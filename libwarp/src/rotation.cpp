#include "warp/rotation.hpp"

#include <algorithm>
#include <cmath>

namespace warp {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegrees = 180.0 / kPi;

int axis_of(char c) { return c - 'X'; }

Quat axis_rotation(int axis, double radians) {
    return Quat(Eigen::AngleAxisd(radians, Vec3::Unit(axis)));
}

// std::round for the turn counts below (|x| far under 2^52): a libm call per angle without
// SSE4.1, and this runs six times per joint and output frame.
double round_half_away(double x) {
    if (!(std::abs(x) < 1e15)) return std::round(x);
    return static_cast<double>(static_cast<long long>(x >= 0.0 ? x + 0.5 : x - 0.5));
}

// The multiple of 360 added to `angle` that brings it closest to `target`.
double nearest_turn(double angle, double target) {
    return angle + 360.0 * round_half_away((target - angle) * (1.0 / 360.0));
}

double squared_distance(const std::array<double, 3>& a, const std::array<double, 3>& b) {
    double d = 0.0;
    for (int k = 0; k < 3; ++k) d += (a[k] - b[k]) * (a[k] - b[k]);
    return d;
}

}  // namespace

bool is_euler_order(const std::string& order) {
    if (order.size() != 3) return false;
    std::string sorted = order;
    std::sort(sorted.begin(), sorted.end());
    return sorted == "XYZ";
}

Quat euler_degrees_to_quat(const std::array<double, 3>& angles_degrees, const std::string& order) {
    Quat q = Quat::Identity();
    for (int k = 0; k < 3; ++k) q = q * axis_rotation(axis_of(order[k]), angles_degrees[k] / kDegrees);
    return q.normalized();
}

std::array<double, 3> quat_to_euler_degrees_continuous(const Quat& q, const std::string& order,
                                                       const std::array<double, 3>& previous) {
    const int i = axis_of(order[0]), j = axis_of(order[1]), k = axis_of(order[2]);
    // Cyclic orders (XYZ, YZX, ZXY) and the others differ only in signs of R = Ri Rj Rk:
    //   R(i,k) = s sin b, R(j,k) = -s sin a cos b, R(k,k) = cos a cos b,
    //   R(i,j) = -s cos b sin c, R(i,i) = cos b cos c.
    const double s = ((j - i + 3) % 3 == 1) ? 1.0 : -1.0;
    const Eigen::Matrix3d R = q.normalized().toRotationMatrix();
    const double sin_b = std::clamp(s * R(i, k), -1.0, 1.0);
    const double b = std::asin(sin_b);
    const double cos_b = std::sqrt(std::max(0.0, 1.0 - sin_b * sin_b));

    std::array<std::array<double, 3>, 2> candidates;
    std::size_t count = 0;
    if (cos_b > 1e-7) {
        const double a = std::atan2(-s * R(j, k), R(k, k));
        const double c = std::atan2(-s * R(i, j), R(i, i));
        candidates[count++] = {a * kDegrees, b * kDegrees, c * kDegrees};
        // The other branch: (a + 180, 180 - b, c + 180) is the same rotation.
        candidates[count++] = {a * kDegrees + 180.0, 180.0 - b * kDegrees, c * kDegrees + 180.0};
    } else {
        // Gimbal lock: only a +- c is determined. Keep a where it was and solve for c from
        // the rotation that remains about axis k: M = (Ri(a) Rj(b))^T R.
        const double a = previous[0] / kDegrees;
        const Eigen::Matrix3d M =
            (axis_rotation(i, a) * axis_rotation(j, b)).toRotationMatrix().transpose() * R;
        const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
        const double c = std::atan2(M(k2, k1), M(k1, k1));
        candidates[count++] = {a * kDegrees, b * kDegrees, c * kDegrees};
    }
    std::array<double, 3> best{};
    double best_distance = INFINITY;
    for (std::size_t n = 0; n < count; ++n) {
        std::array<double, 3> e = candidates[n];
        for (int m = 0; m < 3; ++m) e[m] = nearest_turn(e[m], previous[m]);
        const double d = squared_distance(e, previous);
        if (d < best_distance) {
            best_distance = d;
            best = e;
        }
    }
    return best;
}

std::array<double, 3> quat_to_euler_degrees(const Quat& q, const std::string& order) {
    return quat_to_euler_degrees_continuous(q, order, {0.0, 0.0, 0.0});
}

Quat quat_continuous_with(const Quat& q, const Quat& previous) {
    return q.dot(previous) < 0.0 ? Quat(-q.w(), -q.x(), -q.y(), -q.z()) : q;
}

void make_quat_signs_continuous(std::vector<Quat>& quats) {
    for (std::size_t t = 1; t < quats.size(); ++t) quats[t] = quat_continuous_with(quats[t], quats[t - 1]);
}

Vec3 quat_to_rotation_vector(const Quat& q_in) {
    Quat q = q_in.normalized();
    if (q.w() < 0.0) q = Quat(-q.w(), -q.x(), -q.y(), -q.z());
    const Vec3 v(q.x(), q.y(), q.z());
    const double s = v.norm();
    if (s < 1e-12) return 2.0 * v;  // small angle: angle ~ 2 s, axis v / s
    const double angle = 2.0 * std::atan2(s, q.w());
    return v * (angle / s);
}

Quat rotation_vector_to_quat(const Vec3& v) {
    const double angle = v.norm();
    if (angle < 1e-12) return Quat(1.0, 0.5 * v.x(), 0.5 * v.y(), 0.5 * v.z()).normalized();
    const Vec3 axis = v / angle;
    const double s = std::sin(0.5 * angle);
    return Quat(std::cos(0.5 * angle), axis.x() * s, axis.y() * s, axis.z() * s);
}

Quat mean_quat(const std::vector<Quat>& quats) {
    if (quats.empty()) return Quat::Identity();
    Eigen::Vector4d sum = Eigen::Vector4d::Zero();
    for (const Quat& q : quats) {
        const Quat a = quat_continuous_with(q, quats.front());
        sum += Eigen::Vector4d(a.w(), a.x(), a.y(), a.z());
    }
    if (sum.norm() < 1e-12) return quats.front().normalized();
    sum.normalize();
    return Quat(sum[0], sum[1], sum[2], sum[3]);
}

double quat_angle_between(const Quat& a, const Quat& b) {
    const double d = std::min(1.0, std::abs(a.normalized().dot(b.normalized())));
    return 2.0 * std::acos(d);
}

}  // namespace warp
