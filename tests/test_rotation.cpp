// Rotations: Euler <-> quaternion in all six orders, gimbal lock, continuity across +-180,
// log/exp map.
#include <catch2/catch.hpp>

#include <random>

#include "warp/rotation.hpp"

using namespace warp;

namespace {
const char* kOrders[] = {"XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"};

Eigen::Matrix3d matrix_of(const std::array<double, 3>& e, const std::string& order) {
    Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
    for (int k = 0; k < 3; ++k)
        m = m * Eigen::AngleAxisd(e[k] * 3.14159265358979323846 / 180.0, Vec3::Unit(order[k] - 'X')).toRotationMatrix();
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
            const std::array<double, 3> back = quat_to_euler_degrees_continuous(q, order, {30.0, middle, 0.0});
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
