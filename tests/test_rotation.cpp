// Rotations: Euler <-> quaternion in all six orders, gimbal lock, continuity across +-180,
// log/exp map.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "motion/rotation.hpp"

using namespace warp;

namespace {
const char* kOrders[] = {"XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"};

Eigen::Matrix3d matrix_of(const std::array<double, 3>& e, const std::string& order) {
    Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
    for (int k = 0; k < 3; ++k)
        m = m * Eigen::AngleAxisd(e[k] * 3.14159265358979323846 / 180.0, Vec3::Unit(order[k] - 'X'))
                    .toRotationMatrix();
    return m;
}
}  // namespace

TEST_CASE("Euler angles survive a quaternion round trip in all six orders", "[rotation]") {
    std::mt19937 rng(4);
    std::uniform_real_distribution<double> u(-179.0, 179.0), mid(-89.0, 89.0);
    for (const char* order : kOrders) {
        for (int i = 0; i < 200; ++i) {
            const std::array<double, 3> e{u(rng), mid(rng), u(rng)};
            const Quat q = euler_degrees_to_quat(e, order);
            REQUIRE(q.toRotationMatrix().isApprox(matrix_of(e, order), 1e-12));
            const std::array<double, 3> back = quat_to_euler_degrees_continuous(q, order, e);
            INFO(order << " " << e[0] << " " << e[1] << " " << e[2]);
            for (int k = 0; k < 3; ++k) REQUIRE(back[k] == Approx(e[k]).margin(1e-7));
        }
    }
}

TEST_CASE("gimbal lock gives the same rotation and keeps the first angle", "[rotation]") {
    for (const char* order : kOrders) {
        for (double middle : {90.0, -90.0}) {
            const std::array<double, 3> e{30.0, middle, -50.0};
            const Quat q = euler_degrees_to_quat(e, order);
            const std::array<double, 3> back =
                quat_to_euler_degrees_continuous(q, order, {30.0, middle, 0.0});
            INFO(order << " middle " << middle);
            REQUIRE(matrix_of(back, order).isApprox(q.toRotationMatrix(), 1e-6));
            REQUIRE(back[0] == Approx(30.0).margin(1e-6));
            REQUIRE(std::isfinite(back[2]));
        }
    }
}

TEST_CASE("a curve crossing 180 degrees comes back continuous, without a wrap", "[rotation]") {
    for (const char* order : kOrders) {
        std::array<double, 3> previous{170.0, 10.0, -20.0};
        for (int t = 0; t <= 40; ++t) {
            const std::array<double, 3> e{170.0 + t, 10.0 + 0.5 * t, -20.0 - t};
            // The quaternion sees the angle wrapped to (-180, 180].
            std::array<double, 3> wrapped = e;
            for (double& a : wrapped) a = std::remainder(a, 360.0);
            const std::array<double, 3> back =
                quat_to_euler_degrees_continuous(euler_degrees_to_quat(wrapped, order), order, previous);
            INFO(order << " t " << t);
            for (int k = 0; k < 3; ++k) REQUIRE(back[k] == Approx(e[k]).margin(1e-6));
            previous = back;
        }
    }
}

TEST_CASE("quaternion signs are made continuous and the log map inverts the exp map", "[rotation]") {
    std::vector<Quat> q;
    for (int t = 0; t < 50; ++t) {
        Quat a(Eigen::AngleAxisd(0.1 * t, Vec3(1, 2, 3).normalized()));
        if (t % 3 == 0) a.coeffs() = -a.coeffs();
        q.push_back(a);
    }
    make_quat_signs_continuous(q);
    for (std::size_t t = 1; t < q.size(); ++t) REQUIRE(q[t].dot(q[t - 1]) > 0.0);
    for (const Vec3& v : {Vec3(0.3, -0.2, 0.1), Vec3(1e-14, 0, 0), Vec3(0, 3.0, 0)}) {
        const Vec3 back = quat_to_rotation_vector(rotation_vector_to_quat(v));
        REQUIRE((back - v).norm() < 1e-9);
    }
    REQUIRE(quat_angle_between(Quat::Identity(), rotation_vector_to_quat(Vec3(0, 0, 1.0))) == Approx(1.0));
}

#include <cmath>
#include <cstring>

#include "motion/trig_kernels.hpp"

TEST_CASE("the polynomial sin, cos and atan2 are within 5e-16 of long double libm", "[rotation]") {
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    double worst_sin = 0, worst_cos = 0, worst_atan2 = 0;
    for (int i = 0; i < 400000; ++i) {
        const double x = i % 2 ? 7.0 * u(rng) : kernel::kSinCosKernelBound * u(rng);
        double s = 0, c = 0;
        kernel::sin_cos_kernel(x, s, c);
        worst_sin = std::max(worst_sin, static_cast<double>(std::fabs(s - sinl(x))));
        worst_cos = std::max(worst_cos, static_cast<double>(std::fabs(c - cosl(x))));
        double y = u(rng), z = u(rng);
        if (i % 3 == 0) y *= 1e-9;
        if (i % 5 == 0) z *= 1e-9;
        worst_atan2 =
            std::max(worst_atan2, static_cast<double>(std::fabs(kernel::atan2_kernel(y, z) - atan2l(y, z))));
    }
    CHECK(worst_sin < 5e-16);
    CHECK(worst_cos < 5e-16);
    CHECK(worst_atan2 < 5e-16);
    // Edges: zeros (signs as std::atan2 gives them), axes, quadrant boundaries.
    for (double y : {0.0, -0.0, 1.0, -1.0, 1e-300})
        for (double x : {0.0, -0.0, 1.0, -1.0, 1e-300})
            CHECK(kernel::atan2_kernel(y, x) == Approx(std::atan2(y, x)).margin(1e-15));
    CHECK(std::signbit(kernel::atan2_kernel(-0.0, 1.0)));
    CHECK(kernel::atan2_kernel(0.0, -1.0) == Approx(3.141592653589793));
    CHECK(kernel::atan2_kernel(-0.0, -1.0) == Approx(-3.141592653589793));
    for (int k = -8; k <= 8; ++k) {
        double s = 0, c = 0;
        const double x = k * 0.7853981633974483;
        kernel::sin_cos_kernel(x, s, c);
        CHECK(s == Approx(std::sin(x)).margin(5e-16));
        CHECK(c == Approx(std::cos(x)).margin(5e-16));
    }
}

namespace {

// The log map and the exp map in curve form against the per-frame functions, on q and on
// rotation vectors made from its log map (scaled by `small`, with a few zero and huge ones).
void check_rotation_vector_curves(const std::vector<Quat>& q, std::mt19937& rng,
                                  std::uniform_real_distribution<float>& small) {
    const std::size_t n = q.size();
    std::vector<Vec3> v(n);
    quats_to_rotation_vectors(v.data(), q.data(), n);
    std::array<std::vector<float>, 3> vf;
    for (auto& c : vf) c.resize(n);
    bool same = true;
    for (std::size_t t = 0; t < n; ++t) {
        same = same && v[t] == quat_to_rotation_vector(q[t]);
        for (int k = 0; k < 3; ++k) vf[k][t] = t % 50 == 0 ? 0.0f : static_cast<float>(v[t][k] * small(rng));
    }
    CHECK(same);
    vf[1][7] = 4e5f;  // beyond the kernels' range
    std::vector<Quat> r(n);
    rotation_vectors_to_quats(r.data(), {vf[0].data(), vf[1].data(), vf[2].data()}, n);
    same = true;
    for (std::size_t t = 0; t < n; ++t)
        same = same && r[t].coeffs() == rotation_vector_to_quat(Vec3(vf[0][t], vf[1][t], vf[2][t])).coeffs();
    CHECK(same);
}

// The forward direction of the fused forms: left * q, the log map, the rotation vector
// continuity, against the step-by-step functions on the rotations of the vectors v.
void check_forward_fused_form(const std::array<std::vector<float>, 3>& v, const Quat& left) {
    const std::size_t n = v[0].size();
    std::vector<Quat> q(n);
    for (std::size_t t = 0; t < n; ++t) q[t] = rotation_vector_to_quat(Vec3(v[0][t], v[1][t], v[2][t]));
    make_quat_signs_continuous(q);
    std::array<std::vector<float>, 3> r;
    for (auto& c : r) c.resize(n);
    const Vec3 start(0.1, 0.2, -0.3);
    const Vec3 last = quats_to_rotation_vectors_continuous({r[0].data(), r[1].data(), r[2].data()}, q.data(),
                                                           n, left, start);
    Vec3 previous = start;
    bool same = true;
    int flips = 0;
    for (std::size_t t = 0; t < n; ++t) {
        const Vec3 plain = quat_to_rotation_vector(left * q[t]);
        const Vec3 c = rotation_vector_continuous(plain, previous);
        flips += c != plain;
        for (int k = 0; k < 3; ++k) same = same && r[k][t] == static_cast<float>(c[k]);
        previous = c;
    }
    CHECK(same);
    CHECK(last == previous);
    CHECK(flips > 0);  // some frames took the other vector of the same rotation
}

}  // namespace

TEST_CASE("the curve forms of the conversions give exactly the per-frame results, continuity included",
          "[rotation]") {
    std::mt19937 rng(9);
    std::uniform_real_distribution<float> angle(-400.0f, 400.0f), step(-25.0f, 25.0f), small(-0.6f, 0.6f);
    for (const char* order : kOrders) {
        INFO(order);
        const std::size_t n = 700;  // more than two blocks
        std::array<std::vector<float>, 3> e;
        for (auto& c : e) c.resize(n);
        float drift[3] = {angle(rng), angle(rng), angle(rng)};
        for (std::size_t t = 0; t < n; ++t)
            for (int k = 0; k < 3; ++k) {
                drift[k] += step(rng);
                e[k][t] = drift[k];
                if (t % 97 == 5 && k == 1) e[k][t] = 90.0f;  // gimbal lock now and then
            }
        e[0][3] = 3e7f;  // beyond the kernels' range: libm's sin and cos there
        std::vector<Quat> q(n);
        euler_degrees_to_quats(q.data(), {e[0].data(), e[1].data(), e[2].data()}, n, order);
        bool same = true;
        for (std::size_t t = 0; t < n; ++t)
            same =
                same && q[t].coeffs() == euler_degrees_to_quat({e[0][t], e[1][t], e[2][t]}, order).coeffs();
        CHECK(same);

        // Signs made continuous (frame by frame against the frame before as signed) and the mean,
        // fused into the conversion.
        std::vector<Quat> signed_q = q;
        for (std::size_t t = 1; t < n; ++t) signed_q[t] = quat_continuous_with(signed_q[t], signed_q[t - 1]);
        std::vector<Quat> rule = q;
        make_quat_signs_continuous(rule);
        std::vector<Quat> fused(n);
        Quat mean;
        euler_degrees_to_continuous_quats(fused.data(), &mean, {e[0].data(), e[1].data(), e[2].data()}, n,
                                          order);
        same = true;
        int flips = 0;
        for (std::size_t t = 0; t < n; ++t) {
            same =
                same && fused[t].coeffs() == signed_q[t].coeffs() && rule[t].coeffs() == signed_q[t].coeffs();
            flips += signed_q[t].coeffs() != q[t].coeffs();
        }
        CHECK(same);
        CHECK(flips > 0);  // the signs did change somewhere
        CHECK(mean.coeffs() == mean_quat(signed_q).coeffs());

        std::array<std::vector<float>, 3> back;
        for (auto& c : back) c.resize(n);
        const std::array<double, 3> start{10.0, -20.0, 30.0};
        const std::array<double, 3> last = quats_to_euler_degrees_continuous(
            {back[0].data(), back[1].data(), back[2].data()}, q.data(), n, order, start);
        std::array<double, 3> previous = start;
        same = true;
        for (std::size_t t = 0; t < n; ++t) {
            previous = quat_to_euler_degrees_continuous(q[t], order, previous);
            for (int k = 0; k < 3; ++k) same = same && back[k][t] == static_cast<float>(previous[k]);
        }
        CHECK(same);
        CHECK(last == previous);

        check_rotation_vector_curves(q, rng, small);
    }
}

TEST_CASE("the fused curve forms give exactly the step-by-step conversions, wraps, locks and flips included",
          "[rotation]") {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    std::uniform_real_distribution<float> step(-0.15f, 0.15f);
    for (const char* order : kOrders) {
        INFO(order);
        const std::size_t n = 900;  // several blocks
        // Rotation vectors wandering far enough to wrap every Euler angle, with jumps, frames at
        // gimbal lock, tiny vectors and a few beyond the kernels' range.
        std::array<std::vector<float>, 3> v;
        for (auto& c : v) c.resize(n);
        float x[3] = {0.5f, -1.0f, 2.0f};
        for (std::size_t t = 0; t < n; ++t) {
            for (int k = 0; k < 3; ++k) {
                x[k] += step(rng);
                if (t % 131 == 17) x[k] = static_cast<float>(3.0 * unit(rng));  // a jump
                v[k][t] = x[k];
            }
            if (t % 200 == 3)
                for (int k = 0; k < 3; ++k) v[k][t] = 1e-14f;
        }
        v[2][9] = 4e5f;
        const Quat left = Quat(Eigen::AngleAxisd(0.7, Vec3(unit(rng), unit(rng), unit(rng)).normalized()));
        std::vector<Quat> turn(n);
        for (std::size_t t = 0; t < n; ++t) turn[t] = Quat(Eigen::AngleAxisd(0.02 * t, Vec3::UnitY()));
        // Frames whose composed rotation is at gimbal lock: choose their vectors so.
        for (std::size_t t : {100u, 101u, 400u}) {
            const Quat locked = euler_degrees_to_quat({12.0, 90.0, -30.0}, order);
            const Vec3 r = quat_to_rotation_vector(left.conjugate() * locked);
            for (int k = 0; k < 3; ++k) v[k][t] = static_cast<float>(r[k]);
        }
        for (const bool with_turn : {false, true}) {
            std::array<std::vector<float>, 3> fused, steps;
            for (auto& c : fused) c.resize(n);
            for (auto& c : steps) c.resize(n);
            const std::array<double, 3> start{10.0, -20.0, 730.0};
            const std::array<double, 3> last = rotation_vectors_to_euler_degrees_continuous(
                {fused[0].data(), fused[1].data(), fused[2].data()}, {v[0].data(), v[1].data(), v[2].data()},
                n, left, with_turn ? turn.data() : nullptr, order, start);
            std::vector<Quat> q(n);
            for (std::size_t t = 0; t < n; ++t) {
                q[t] = left * rotation_vector_to_quat(Vec3(v[0][t], v[1][t], v[2][t]));
                if (with_turn) q[t] = turn[t] * q[t];
            }
            const std::array<double, 3> step_last = quats_to_euler_degrees_continuous(
                {steps[0].data(), steps[1].data(), steps[2].data()}, q.data(), n, order, start);
            CHECK(last == step_last);
            std::array<double, 3> previous = start;
            bool same = true;
            int wraps = 0;
            for (std::size_t t = 0; t < n; ++t) {
                const std::array<double, 3> e = quat_to_euler_degrees_continuous(q[t], order, previous);
                for (int k = 0; k < 3; ++k) {
                    same = same && fused[k][t] == static_cast<float>(e[k]) && steps[k][t] == fused[k][t];
                    if (std::abs(e[k] - previous[k]) < 60.0 &&
                        std::floor((e[k] + 180.0) / 360.0) != std::floor((previous[k] + 180.0) / 360.0))
                        ++wraps;
                }
                previous = e;
            }
            CHECK(same);
            CHECK(last == previous);
            CHECK(wraps > 5);  // the curve did cross +-180 (the slow path was taken)
        }

        check_forward_fused_form(v, left);
    }
}
