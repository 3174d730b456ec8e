#include "motion/rotation.hpp"

#include <algorithm>
#include <cmath>

#include "warp/avx2_multiversion.hpp"

#include "motion/trig_kernels.hpp"

namespace warp {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegrees = 180.0 / kPi;
// Frames per block of the curve forms: their scratch stays in the first-level cache.
constexpr std::size_t kBlock = 256;

// The curve forms (TFWARP_CURVE_FORM) also as AVX2 code, chosen at load time where the
// processor has it: four doubles a vector instead of SSE2's two. The same operations in the
// same order (no FMA), so the same results either way.
#define TFWARP_CURVE_FORM WARP_AVX2_MULTIVERSION

int axis_of(char c) { return c - 'X'; }

Quat axis_rotation(int axis, double radians) { return Quat(Eigen::AngleAxisd(radians, Vec3::Unit(axis))); }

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

// The axes i, j, k of an order and s = +1 when it is cyclic (XYZ, YZX, ZXY), -1 otherwise:
// in the frame with the axes renamed 0, 1, 2 in that order, cross products take the sign s.
struct Axes {
    int i, j, k;
    double s;
};

Axes axes_of(const std::string& order) {
    const int i = axis_of(order[0]), j = axis_of(order[1]), k = axis_of(order[2]);
    return {i, j, k, ((j - i + 3) % 3 == 1) ? 1.0 : -1.0};
}

// The quaternion R_i(a0) R_j(a1) R_k(a2) (degrees), normalised, as w and its i, j, k
// components: with the axes renamed, q_i q_j = (c0 c1, s0 c1, c0 s1, s s0 s1), then times
// (c2, 0, 0, s2). Half angles above the kernel's bound need euler_to_quat_checked.
TFWARP_KERNEL void euler_to_quat_renamed(double& w, double& qi, double& qj, double& qk, double a0, double a1,
                                         double a2, double s) {
    double s0, c0, s1, c1, s2, c2;
    kernel::sin_cos_kernel(0.5 * (a0 / kDegrees), s0, c0);
    kernel::sin_cos_kernel(0.5 * (a1 / kDegrees), s1, c1);
    kernel::sin_cos_kernel(0.5 * (a2 / kDegrees), s2, c2);
    const double w1 = c0 * c1, x1 = s0 * c1, y1 = c0 * s1, z1 = s * (s0 * s1);
    const double w2 = w1 * c2 - z1 * s2;
    const double x2 = x1 * c2 + s * (y1 * s2);
    const double y2 = y1 * c2 - s * (x1 * s2);
    const double z2 = z1 * c2 + w1 * s2;
    const double inverse_norm = 1.0 / std::sqrt(x2 * x2 + y2 * y2 + z2 * z2 + w2 * w2);
    w = w2 * inverse_norm;
    qi = x2 * inverse_norm;
    qj = y2 * inverse_norm;
    qk = z2 * inverse_norm;
}

bool beyond_kernel(double degrees) {
    return !(std::fabs(0.5 * (degrees / kDegrees)) <= kernel::kSinCosKernelBound);
}

// euler_to_quat_renamed, with libm's sin and cos where the kernel's reduction is not exact.
Quat euler_to_quat_checked(double a0, double a1, double a2, const Axes& o) {
    double q[4];
    if (beyond_kernel(a0) || beyond_kernel(a1) || beyond_kernel(a2)) {
        Quat r = Quat::Identity();
        const double a[3] = {a0, a1, a2};
        const int axis[3] = {o.i, o.j, o.k};
        for (int k = 0; k < 3; ++k) r = r * axis_rotation(axis[k], a[k] / kDegrees);
        return r.normalized();
    }
    euler_to_quat_renamed(q[0], q[1 + o.i], q[1 + o.j], q[1 + o.k], a0, a1, a2, o.s);
    return Quat(q[0], q[1], q[2], q[3]);
}

// The principal Euler angles (radians) of a quaternion, w and its i, j, k components (any
// norm): R(i,k) = s sin b, R(j,k) = -s sin a cos b, R(k,k) = cos a cos b, R(i,j) = -s cos b
// sin c, R(i,i) = cos b cos c, with R the normalised quaternion's matrix. `locked` when cos b
// is too small for a and c to be told apart (gimbal lock).
struct EulerPrincipal {
    double a, b, c;
    double cos_b;  // locked when !(cos_b > 1e-7)
};

TFWARP_KERNEL EulerPrincipal euler_principal(double w, double qi, double qj, double qk, double s) {
    const double n2 = qi * qi + qj * qj + qk * qk + w * w;
    const double t = 2.0 / n2;  // the matrix of q / |q|: 2 q q^T / |q|^2
    const double r_ik = t * (qi * qk + s * (w * qj));
    const double r_jk = t * (qj * qk - s * (w * qi));
    const double r_kk = 1.0 - t * (qi * qi + qj * qj);
    const double r_ij = t * (qi * qj - s * (w * qk));
    const double r_ii = 1.0 - t * (qj * qj + qk * qk);
    const double sin_b = std::min(1.0, std::max(-1.0, s * r_ik));
    const double abs_sin_b = std::fabs(sin_b);
    // (1 - x)(1 + x): exact factors near |x| = 1, where 1 - x^2 loses its digits.
    const double cos_b = std::sqrt((1.0 - abs_sin_b) * (1.0 + abs_sin_b));
    EulerPrincipal e;
    e.b = kernel::atan2_kernel(sin_b, cos_b);  // asin(sin_b)
    e.a = kernel::atan2_kernel(-s * r_jk, r_kk);
    e.c = kernel::atan2_kernel(-s * r_ij, r_ii);
    e.cos_b = cos_b;
    return e;
}

// Among the Euler triples of the rotation, the one closest to `previous` (degrees).
std::array<double, 3> euler_continuous(const EulerPrincipal& p, const Quat& q, const std::string& order,
                                       const std::array<double, 3>& previous) {
    std::array<std::array<double, 3>, 2> candidates;
    std::size_t count = 0;
    if (p.cos_b > 1e-7) {
        candidates[count++] = {p.a * kDegrees, p.b * kDegrees, p.c * kDegrees};
        // The other branch: (a + 180, 180 - b, c + 180) is the same rotation.
        candidates[count++] = {p.a * kDegrees + 180.0, 180.0 - p.b * kDegrees, p.c * kDegrees + 180.0};
    } else {
        // Gimbal lock: only a +- c is determined. Keep a where it was and solve for c from
        // the rotation that remains about axis k: M = (Ri(a) Rj(b))^T R.
        const int i = axis_of(order[0]), j = axis_of(order[1]), k = axis_of(order[2]);
        const Eigen::Matrix3d R = q.normalized().toRotationMatrix();
        const double a = previous[0] / kDegrees;
        const Eigen::Matrix3d M =
            (axis_rotation(i, a) * axis_rotation(j, p.b)).toRotationMatrix().transpose() * R;
        const int k1 = (k + 1) % 3, k2 = (k + 2) % 3;
        const double c = std::atan2(M(k2, k1), M(k1, k1));
        candidates[count++] = {a * kDegrees, p.b * kDegrees, c * kDegrees};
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

// The log map of q (any norm), the shorter of q and -q: axis x angle.
TFWARP_KERNEL void log_map(double* v, double w, double x, double y, double z) {
    const double inverse_norm = 1.0 / std::sqrt(x * x + y * y + z * z + w * w);
    const double sign = w < 0.0 ? -inverse_norm : inverse_norm;
    w *= sign;
    x *= sign;
    y *= sign;
    z *= sign;
    const double s = std::sqrt(x * x + y * y + z * z);
    // Small angle: angle ~ 2 s, axis v / s.
    const double angle = 2.0 * kernel::atan2_kernel(s, w);
    const double f = s < 1e-12 ? 2.0 : angle / (s < 1e-12 ? 1.0 : s);
    v[0] = x * f;
    v[1] = y * f;
    v[2] = z * f;
}

// The exp map of the rotation vector (x, y, z) as (w, x, y, z), for |v| up to twice the
// kernel's bound (exp_map_checked beyond).
TFWARP_KERNEL void exp_map(double& qw, double& qx, double& qy, double& qz, double x, double y, double z) {
    const double angle = std::sqrt(x * x + y * y + z * z);
    double s, c;
    kernel::sin_cos_kernel(0.5 * angle, s, c);
    // Below 1e-12: (1, v / 2) normalised.
    const bool tiny = angle < 1e-12;
    const double tiny_w = 1.0 / std::sqrt(0.25 * (x * x + y * y + z * z) + 1.0);
    const double scaled_sin = s / (tiny ? 1.0 : angle);
    const double f = tiny ? 0.5 * tiny_w : scaled_sin;
    qw = tiny ? tiny_w : c;
    qx = x * f;
    qy = y * f;
    qz = z * f;
}

// exp_map for |v| >= 1e-12, the same arithmetic.
TFWARP_KERNEL void exp_map_not_tiny(double& qw, double& qx, double& qy, double& qz, double x, double y,
                                    double z) {
    const double angle = std::sqrt(x * x + y * y + z * z);
    double s, c;
    kernel::sin_cos_kernel(0.5 * angle, s, c);
    const double f = s / angle;
    qw = c;
    qx = x * f;
    qy = y * f;
    qz = z * f;
}

Quat exp_map_checked(double x, double y, double z) {
    const double angle = std::sqrt(x * x + y * y + z * z);
    if (!(0.5 * angle <= kernel::kSinCosKernelBound)) {
        const double s = std::sin(0.5 * angle) / angle;
        return Quat(std::cos(0.5 * angle), x * s, y * s, z * s);
    }
    double w, qx, qy, qz;
    exp_map(w, qx, qy, qz, x, y, z);
    return Quat(w, qx, qy, qz);
}

// The choice among equivalent Euler triples along a curve, fast where it cannot differ from
// euler_continuous. The triple chosen at frame t is almost always the same branch with the same
// whole turns added as at frame t - 1: e = candidate + 360 n. When that e is within 60 degrees
// of the previous frame on every angle, euler_continuous gives exactly it: its turn rounding
// then finds the same n (the rest is under a sixth of a turn), and the other branch differs by
// 180 degrees on the first and third angles, so it is at least 120 degrees away on both and
// can never be closer. Otherwise (a wrap, a branch change, gimbal lock, a jump) the frame goes
// through euler_continuous itself and the branch and turns are found again from its result.
struct EulerContinuity {
    const std::string& order;
    std::array<double, 3> e;            // the previous frame's triple
    int branch = -1;                    // 0: (a, b, c), 1: (a + 180, 180 - b, c + 180); -1: none known
    double turns[3] = {0.0, 0.0, 0.0};  // 360 x the whole turns added to each angle

    EulerContinuity(const std::string& o, const std::array<double, 3>& previous) : order(o), e(previous) {}

    // After euler_continuous: the branch and turns that give e from candidates c[branch][k].
    void find_turns(const double (*c)[3]) {
        branch = -1;
        for (int b = 0; b < 2 && branch < 0; ++b) {
            bool match = true;
            for (int k = 0; k < 3 && match; ++k) {
                const double n = round_half_away((e[k] - c[b][k]) * (1.0 / 360.0));
                // Beyond 2^20 turns the rounding argument above needs more care; not worth it.
                match = std::fabs(n) < 1048576.0 && c[b][k] + 360.0 * n == e[k];
                turns[k] = 360.0 * n;
            }
            if (match) branch = b;
        }
    }
};

// A block of quaternions as arrays (w, x, y, z), so loops over frames vectorise.
struct QuatBlock {
    double w[kBlock], x[kBlock], y[kBlock], z[kBlock];
};

// Euler angles of the block's m quaternions into angles[k][0 .. m), continuous from
// continuity.e on: exactly euler_continuous(euler_principal(...)) frame after frame.
TFWARP_KERNEL void euler_block(EulerContinuity& continuity, const std::array<float*, 3>& angles,
                               const QuatBlock& q, std::size_t m, const Axes& o) {
    const double* xyz[3] = {q.x, q.y, q.z};
    const double *qi = xyz[o.i], *qj = xyz[o.j], *qk = xyz[o.k];
    // Both branches' candidates (degrees) and cos b of every frame first: no dependence between
    // frames, so this loop vectorises.
    double c[2][3][kBlock], cos_b[kBlock], radians[3][kBlock];
    for (std::size_t t = 0; t < m; ++t) {
        const EulerPrincipal p = euler_principal(q.w[t], qi[t], qj[t], qk[t], o.s);
        radians[0][t] = p.a;
        radians[1][t] = p.b;
        radians[2][t] = p.c;
        cos_b[t] = p.cos_b;
        c[0][0][t] = p.a * kDegrees;
        c[0][1][t] = p.b * kDegrees;
        c[0][2][t] = p.c * kDegrees;
        c[1][0][t] = p.a * kDegrees + 180.0;
        c[1][1][t] = 180.0 - p.b * kDegrees;
        c[1][2][t] = p.c * kDegrees + 180.0;
    }
    std::array<double, 3> e = continuity.e;
    for (std::size_t t = 0; t < m; ++t) {
        bool fast = false;
        if (continuity.branch >= 0 && cos_b[t] > 1e-7) {
            const int b = continuity.branch;
            const double e0 = c[b][0][t] + continuity.turns[0];
            const double e1 = c[b][1][t] + continuity.turns[1];
            const double e2 = c[b][2][t] + continuity.turns[2];
            fast = std::fabs(e0 - e[0]) < 60.0 && std::fabs(e1 - e[1]) < 60.0 && std::fabs(e2 - e[2]) < 60.0;
            if (fast) e = {e0, e1, e2};
        }
        if (!fast) {
            e = euler_continuous({radians[0][t], radians[1][t], radians[2][t], cos_b[t]},
                                 Quat(q.w[t], q.x[t], q.y[t], q.z[t]), continuity.order, e);
            continuity.e = e;
            const double candidates[2][3] = {{c[0][0][t], c[0][1][t], c[0][2][t]},
                                             {c[1][0][t], c[1][1][t], c[1][2][t]}};
            continuity.find_turns(candidates);
        }
        for (int k = 0; k < 3; ++k) angles[k][t] = static_cast<float>(e[k]);
    }
    continuity.e = e;
}

// The end of mean_quat: the normalised sum, or the first quaternion where the sum vanishes.
Quat mean_of_sum(Eigen::Vector4d sum, const Quat& front) {
    if (sum.norm() < 1e-12) return front.normalized();
    sum.normalize();
    return Quat(sum[0], sum[1], sum[2], sum[3]);
}

}  // namespace

bool is_euler_order(const std::string& order) {
    if (order.size() != 3) return false;
    std::string sorted = order;
    std::sort(sorted.begin(), sorted.end());
    return sorted == "XYZ";
}

Quat euler_degrees_to_quat(const std::array<double, 3>& angles_degrees, const std::string& order) {
    return euler_to_quat_checked(angles_degrees[0], angles_degrees[1], angles_degrees[2], axes_of(order));
}

std::array<double, 3> quat_to_euler_degrees_continuous(const Quat& q, const std::string& order,
                                                       const std::array<double, 3>& previous) {
    const Axes o = axes_of(order);
    const double* c = q.coeffs().data();  // x, y, z, w
    return euler_continuous(euler_principal(c[3], c[o.i], c[o.j], c[o.k], o.s), q, order, previous);
}

std::array<double, 3> quat_to_euler_degrees(const Quat& q, const std::string& order) {
    return quat_to_euler_degrees_continuous(q, order, {0.0, 0.0, 0.0});
}

Quat quat_continuous_with(const Quat& q, const Quat& previous) {
    return q.dot(previous) < 0.0 ? Quat(-q.w(), -q.x(), -q.y(), -q.z()) : q;
}

void make_quat_signs_continuous(std::vector<Quat>& quats) {
    // Frame t is flipped when its dot product with frame t - 1 as already signed is negative.
    // That product is exactly the sign of t - 1 times the product of the two frames as given
    // (negation is exact), so the products of neighbours as given do not wait for the flips:
    // only a sign runs from frame to frame.
    if (quats.empty()) return;
    Quat previous = quats[0];
    double sign = 1.0;
    for (std::size_t t = 1; t < quats.size(); ++t) {
        const Quat q = quats[t];
        sign = sign * q.dot(previous) < 0.0 ? -1.0 : 1.0;
        if (sign < 0.0) quats[t] = Quat(-q.w(), -q.x(), -q.y(), -q.z());
        previous = q;
    }
}

Vec3 quat_to_rotation_vector(const Quat& q) {
    Vec3 v;
    log_map(v.data(), q.w(), q.x(), q.y(), q.z());
    return v;
}

Quat rotation_vector_to_quat(const Vec3& v) { return exp_map_checked(v.x(), v.y(), v.z()); }

Vec3 rotation_vector_continuous(const Vec3& v, const Vec3& previous) {
    const double n = v.norm();
    if (n < 1e-9) return v;
    const Vec3 other = v - (2.0 * kPi / n) * v;
    return (other - previous).squaredNorm() < (v - previous).squaredNorm() ? other : v;
}

Quat mean_quat(const std::vector<Quat>& quats) {
    if (quats.empty()) return Quat::Identity();
    Eigen::Vector4d sum = Eigen::Vector4d::Zero();
    for (const Quat& q : quats) {
        const Quat a = quat_continuous_with(q, quats.front());
        sum += Eigen::Vector4d(a.w(), a.x(), a.y(), a.z());
    }
    return mean_of_sum(sum, quats.front());
}

double quat_angle_between(const Quat& a, const Quat& b) {
    const double d = std::min(1.0, std::abs(a.normalized().dot(b.normalized())));
    return 2.0 * std::acos(d);
}

namespace {

// The Euler angles of a block as quaternions, in w and v[0..2] (x, y, z): exactly what
// euler_degrees_to_quat gives frame by frame.
TFWARP_KERNEL void euler_block_to_quats(QuatBlock& q, const float* a0, const float* a1, const float* a2,
                                        std::size_t m, const Axes& o) {
    double* v[3] = {q.x, q.y, q.z};
    double *qi = v[o.i], *qj = v[o.j], *qk = v[o.k];
    int beyond = 0;
    for (std::size_t t = 0; t < m; ++t) {
        euler_to_quat_renamed(q.w[t], qi[t], qj[t], qk[t], a0[t], a1[t], a2[t], o.s);
        beyond |= int(beyond_kernel(a0[t])) | int(beyond_kernel(a1[t])) | int(beyond_kernel(a2[t]));
    }
    if (beyond)
        for (std::size_t t = 0; t < m; ++t)
            if (beyond_kernel(a0[t]) || beyond_kernel(a1[t]) || beyond_kernel(a2[t])) {
                const Quat r = euler_to_quat_checked(a0[t], a1[t], a2[t], o);
                q.w[t] = r.w();
                q.x[t] = r.x();
                q.y[t] = r.y();
                q.z[t] = r.z();
            }
}

}  // namespace

TFWARP_CURVE_FORM void euler_degrees_to_quats(Quat* quats, const std::array<const float*, 3>& angles,
                                              std::size_t n, const std::string& order) {
    const Axes o = axes_of(order);
    QuatBlock q;
    for (std::size_t first = 0; first < n; first += kBlock) {
        const std::size_t m = std::min(kBlock, n - first);
        euler_block_to_quats(q, angles[0] + first, angles[1] + first, angles[2] + first, m, o);
        for (std::size_t t = 0; t < m; ++t) quats[first + t] = Quat(q.w[t], q.x[t], q.y[t], q.z[t]);
    }
}

TFWARP_CURVE_FORM void euler_degrees_to_continuous_quats(Quat* quats, Quat* mean,
                                                         const std::array<const float*, 3>& angles,
                                                         std::size_t n, const std::string& order) {
    if (n == 0) {
        if (mean) *mean = Quat::Identity();
        return;
    }
    const Axes o = axes_of(order);
    QuatBlock q;
    // make_quat_signs_continuous's rule (the sign follows from the neighbours as given) and
    // mean_quat's sum, frame after frame in the same order, while the block is in cache. Plain
    // doubles, not Eigen objects: those went through the stack, and a dot product's decision
    // is taken from our own sum of products only where it cannot differ from Eigen's (beyond
    // 1e-9 from zero; rounding is below 1e-15 for unit quaternions), Eigen's own elsewhere.
    double fw = 0.0, fx = 0.0, fy = 0.0, fz = 0.0;  // the first frame
    double pw = 0.0, px = 0.0, py = 0.0, pz = 0.0;  // the frame before, as given
    double sign = 1.0;
    double sw = 0.0, sx = 0.0, sy = 0.0, sz = 0.0;  // mean_quat's sum, (w, x, y, z)
    for (std::size_t first = 0; first < n; first += kBlock) {
        const std::size_t m = std::min(kBlock, n - first);
        euler_block_to_quats(q, angles[0] + first, angles[1] + first, angles[2] + first, m, o);
        for (std::size_t t = 0; t < m; ++t) {
            const double gw = q.w[t], gx = q.x[t], gy = q.y[t], gz = q.z[t];
            if (first + t == 0) {
                fw = gw;
                fx = gx;
                fy = gy;
                fz = gz;
            } else {
                // sign = (sign x dot < 0) ? -1 : 1, as branches: a positive dot (nearly every
                // frame) keeps the sign, and no arithmetic runs from frame to frame.
                const double d = (gx * px + gz * pz) + (gy * py + gw * pw);
                if (__builtin_expect(!(d > 1e-9), 0)) {
                    const double exact = Quat(gw, gx, gy, gz).dot(Quat(pw, px, py, pz));
                    if (!(exact > 0.0)) sign = exact < 0.0 ? -sign : 1.0;
                }
            }
            pw = gw;
            px = gx;
            py = gy;
            pz = gz;
            const double qw = sign * gw, qx = sign * gx, qy = sign * gy, qz = sign * gz;
            quats[first + t] = Quat(qw, qx, qy, qz);
            // quat_continuous_with(signed, front): its dot with the front is sign x the given one's.
            const double df = (gx * fx + gz * fz) + (gy * fy + gw * fw);
            double a = sign * df < 0.0 ? -sign : sign;
            if (__builtin_expect(!(std::fabs(df) > 1e-9), 0))
                a = Quat(qw, qx, qy, qz).dot(Quat(fw, fx, fy, fz)) < 0.0 ? -sign : sign;
            sw += a * gw;
            sx += a * gx;
            sy += a * gy;
            sz += a * gz;
        }
    }
    if (mean) *mean = mean_of_sum(Eigen::Vector4d(sw, sx, sy, sz), Quat(fw, fx, fy, fz));
}

TFWARP_CURVE_FORM void rotation_vectors_to_quats(Quat* quats, const std::array<const float*, 3>& v,
                                                 std::size_t n) {
    const float *v0 = v[0], *v1 = v[1], *v2 = v[2];
    double w[kBlock], x[kBlock], y[kBlock], z[kBlock];
    for (std::size_t first = 0; first < n; first += kBlock) {
        const std::size_t m = std::min(kBlock, n - first);
        for (std::size_t t = 0; t < m; ++t)
            exp_map(w[t], x[t], y[t], z[t], v0[first + t], v1[first + t], v2[first + t]);
        for (std::size_t t = 0; t < m; ++t) quats[first + t] = Quat(w[t], x[t], y[t], z[t]);
        for (std::size_t t = 0; t < m; ++t)
            if (!(std::fabs(v0[first + t]) + std::fabs(v1[first + t]) + std::fabs(v2[first + t]) <=
                  kernel::kSinCosKernelBound))
                quats[first + t] = exp_map_checked(v0[first + t], v1[first + t], v2[first + t]);
    }
}

TFWARP_CURVE_FORM void quats_to_rotation_vectors(Vec3* vectors, const Quat* quats, std::size_t n) {
    double w[kBlock], x[kBlock], y[kBlock], z[kBlock], r[3][kBlock];
    for (std::size_t first = 0; first < n; first += kBlock) {
        const std::size_t m = std::min(kBlock, n - first);
        for (std::size_t t = 0; t < m; ++t) {
            const Quat& q = quats[first + t];
            w[t] = q.w();
            x[t] = q.x();
            y[t] = q.y();
            z[t] = q.z();
        }
        for (std::size_t t = 0; t < m; ++t) {
            double v[3];
            log_map(v, w[t], x[t], y[t], z[t]);
            r[0][t] = v[0];
            r[1][t] = v[1];
            r[2][t] = v[2];
        }
        for (std::size_t t = 0; t < m; ++t) vectors[first + t] = Vec3(r[0][t], r[1][t], r[2][t]);
    }
}

TFWARP_CURVE_FORM std::array<double, 3> quats_to_euler_degrees_continuous(
    const std::array<float*, 3>& angles, const Quat* quats, std::size_t n, const std::string& order,
    const std::array<double, 3>& previous) {
    const Axes o = axes_of(order);
    EulerContinuity continuity(order, previous);
    QuatBlock q;
    for (std::size_t first = 0; first < n; first += kBlock) {
        const std::size_t m = std::min(kBlock, n - first);
        for (std::size_t t = 0; t < m; ++t) {
            const double* coeffs = quats[first + t].coeffs().data();  // x, y, z, w
            q.x[t] = coeffs[0];
            q.y[t] = coeffs[1];
            q.z[t] = coeffs[2];
            q.w[t] = coeffs[3];
        }
        euler_block(continuity, {angles[0] + first, angles[1] + first, angles[2] + first}, q, m, o);
    }
    return continuity.e;
}

TFWARP_CURVE_FORM std::array<double, 3> rotation_vectors_to_euler_degrees_continuous(
    const std::array<float*, 3>& angles, const std::array<const float*, 3>& v, std::size_t n,
    const Quat& left, const Quat* turn, const std::string& order, const std::array<double, 3>& previous) {
    const Axes o = axes_of(order);
    EulerContinuity continuity(order, previous);
    QuatBlock e, q;
    // left * e as Eigen's quaternion product computes it (its SSE2 form, which every x86-64
    // build uses): the same sums in the same order, so the same bits.
    const double* l = left.coeffs().data();
    const double ax = l[0], ay = l[1], az = l[2], aw = l[3];
    for (std::size_t first = 0; first < n; first += kBlock) {
        const std::size_t m = std::min(kBlock, n - first);
        const float *v0 = v[0] + first, *v1 = v[1] + first, *v2 = v[2] + first;
        // A block without tiny vectors (|v| < 1e-12 has |v0| + |v1| + |v2| < 1e-11) skips their
        // form's square root and division: the same quaternions, one division and root fewer.
        int beyond = 0, maybe_tiny = 0;
        for (std::size_t t = 0; t < m; ++t) {
            const double l1 = std::fabs(v0[t]) + std::fabs(v1[t]) + std::fabs(v2[t]);
            beyond |= !(l1 <= kernel::kSinCosKernelBound);
            maybe_tiny |= !(l1 >= 1e-11);
        }
        if (maybe_tiny)
            for (std::size_t t = 0; t < m; ++t) exp_map(e.w[t], e.x[t], e.y[t], e.z[t], v0[t], v1[t], v2[t]);
        else
            for (std::size_t t = 0; t < m; ++t)
                exp_map_not_tiny(e.w[t], e.x[t], e.y[t], e.z[t], v0[t], v1[t], v2[t]);
        for (std::size_t t = 0; beyond && t < m; ++t)
            if (!(std::fabs(v0[t]) + std::fabs(v1[t]) + std::fabs(v2[t]) <= kernel::kSinCosKernelBound)) {
                const Quat r = exp_map_checked(v0[t], v1[t], v2[t]);
                e.w[t] = r.w();
                e.x[t] = r.x();
                e.y[t] = r.y();
                e.z[t] = r.z();
            }
        for (std::size_t t = 0; t < m; ++t) {
            const double bx = e.x[t], by = e.y[t], bz = e.z[t], bw = e.w[t];
            q.x[t] = (aw * bx + ay * bz) - (az * by - ax * bw);
            q.y[t] = (aw * by + ay * bw) + (az * bx - ax * bz);
            q.z[t] = (aw * bz - ay * bx) + (az * bw + ax * by);
            q.w[t] = (aw * bw - ay * by) - (az * bz + ax * bx);
        }
        if (turn)
            for (std::size_t t = 0; t < m; ++t) {
                const Quat r = turn[first + t] * Quat(q.w[t], q.x[t], q.y[t], q.z[t]);
                q.w[t] = r.w();
                q.x[t] = r.x();
                q.y[t] = r.y();
                q.z[t] = r.z();
            }
        // Last in the block: angles may be v's own arrays (curves_to_motion in place).
        euler_block(continuity, {angles[0] + first, angles[1] + first, angles[2] + first}, q, m, o);
    }
    return continuity.e;
}

TFWARP_CURVE_FORM Vec3 quats_to_rotation_vectors_continuous(const std::array<float*, 3>& vectors,
                                                            const Quat* quats, std::size_t n,
                                                            const Quat& left, const Vec3& previous) {
    QuatBlock q;
    double r[3][kBlock];
    const double* l = left.coeffs().data();
    const double ax = l[0], ay = l[1], az = l[2], aw = l[3];
    double p0 = previous[0], p1 = previous[1], p2 = previous[2];
    for (std::size_t first = 0; first < n; first += kBlock) {
        const std::size_t m = std::min(kBlock, n - first);
        for (std::size_t t = 0; t < m; ++t) {
            const double* b = quats[first + t].coeffs().data();  // x, y, z, w
            const double bx = b[0], by = b[1], bz = b[2], bw = b[3];
            q.x[t] = (aw * bx + ay * bz) - (az * by - ax * bw);
            q.y[t] = (aw * by + ay * bw) + (az * bx - ax * bz);
            q.z[t] = (aw * bz - ay * bx) + (az * bw + ax * by);
            q.w[t] = (aw * bw - ay * by) - (az * bz + ax * bx);
        }
        for (std::size_t t = 0; t < m; ++t) {
            double v[3];
            log_map(v, q.w[t], q.x[t], q.y[t], q.z[t]);
            r[0][t] = v[0];
            r[1][t] = v[1];
            r[2][t] = v[2];
        }
        // Within 3 of the previous vector, v is the one rotation_vector_continuous keeps: its
        // alternative lies 2 pi from v, so at least 2 pi - 3 from the previous one.
        // A branch, not a select: predicted, it leaves no chain of arithmetic from frame to frame.
        float *v0 = vectors[0] + first, *v1 = vectors[1] + first, *v2 = vectors[2] + first;
        for (std::size_t t = 0; t < m; ++t) {
            const double x = r[0][t], y = r[1][t], z = r[2][t];
            const double d0 = x - p0, d1 = y - p1, d2 = z - p2;
            if (__builtin_expect(d0 * d0 + d1 * d1 + d2 * d2 < 9.0, 1)) {
                p0 = x;
                p1 = y;
                p2 = z;
            } else {
                const Vec3 c = rotation_vector_continuous(Vec3(x, y, z), Vec3(p0, p1, p2));
                p0 = c[0];
                p1 = c[1];
                p2 = c[2];
            }
            v0[t] = static_cast<float>(p0);
            v1[t] = static_cast<float>(p1);
            v2[t] = static_cast<float>(p2);
        }
    }
    return Vec3(p0, p1, p2);
}

}  // namespace warp
