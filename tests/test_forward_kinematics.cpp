// warp::forward_kinematics against positions worked out by hand and against the plain
// matrix product of the BVH definition.
#include <catch2/catch.hpp>

#include <cmath>

#include "av/bvh.hpp"
#include "av/motion_clip.hpp"
#include "motion/forward_kinematics.hpp"
#include "preview_fixtures.hpp"

TEST_CASE("forward kinematics: offsets, root position channels and a 90 degree arm turn", "[fk]") {
    const av::Bvh b = av::parse_bvh(preview_fixtures::event_bvh(3, 30, 1, 5.0), "event.bvh");
    const warp::SkeletonChannels s = av::skeleton_channels(b);
    std::vector<warp::JointPose> pose;
    warp::forward_kinematics(pose, s, &b.values[0]);
    REQUIRE(pose.size() == 3);
    CHECK(pose[0].position.isApprox(warp::Vec3(0, 100, 0)));
    CHECK(pose[1].position.isApprox(warp::Vec3(10, 10, 0)));
    CHECK(pose[2].position.isApprox(warp::Vec3(0, 150, 0)));
    CHECK(warp::point_in_joint_frame(pose[2], warp::Vec3(0, 40, 0)).isApprox(warp::Vec3(0, 190, 0)));
    // Frame 1: root moved 5 along X, arm turned +90 about Z: its end (0, 40, 0) goes to (-40, 0, 0).
    warp::forward_kinematics(pose, s, &b.values[b.channel_count]);
    CHECK(pose[0].position.isApprox(warp::Vec3(5, 100, 0)));
    const warp::Vec3 hand = warp::point_in_joint_frame(pose[2], warp::Vec3(0, 40, 0));
    CHECK(hand.isApprox(warp::Vec3(5 - 40, 150, 0), 1e-9));
}

TEST_CASE("forward kinematics: a chain matches the product of per-joint matrices in channel order", "[fk]") {
    const std::string text =
        "HIERARCHY\nROOT R\n{\n OFFSET 1 2 3\n CHANNELS 6 Xposition Yposition Zposition Yrotation Xrotation "
        "Zrotation\n"
        " JOINT A\n {\n  OFFSET 0 3 1\n  CHANNELS 3 Xrotation Zrotation Yrotation\n"
        "  JOINT B\n  {\n   OFFSET 2 0 0\n   CHANNELS 2 Zrotation Xrotation\n   End Site\n   {\n    OFFSET 0 "
        "1 0\n   }\n  }\n }\n}\n"
        "MOTION\nFrames: 1\nFrame Time: 0.01\n0.5 1.5 -2 30 -20 10 15 25 -35 40 -50\n";
    const av::Bvh b = av::parse_bvh(text, "chain.bvh");
    std::vector<warp::JointPose> pose;
    warp::forward_kinematics(pose, av::skeleton_channels(b), b.values.data());
    auto R = [](char axis, double deg) {
        const int a = axis - 'X';
        return Eigen::Matrix3d(Eigen::AngleAxisd(deg * M_PI / 180, warp::Vec3::Unit(a)));
    };
    const Eigen::Matrix3d R0 = R('Y', 30) * R('X', -20) * R('Z', 10);
    const Eigen::Matrix3d R1 = R0 * R('X', 15) * R('Z', 25) * R('Y', -35);
    const Eigen::Matrix3d R2 = R1 * R('Z', 40) * R('X', -50);
    const warp::Vec3 p0(0.5, 1.5, -2), p1 = p0 + R0 * warp::Vec3(0, 3, 1), p2 = p1 + R1 * warp::Vec3(2, 0, 0);
    CHECK(pose[0].position.isApprox(p0, 1e-12));
    CHECK(pose[1].position.isApprox(p1, 1e-12));
    CHECK(pose[2].position.isApprox(p2, 1e-12));
    CHECK(pose[2].orientation.toRotationMatrix().isApprox(R2, 1e-12));
}
