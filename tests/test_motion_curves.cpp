// Motion curves: a BVH through rotation vectors and root velocities and back is the same
// motion; joint groups come from names, or from the hierarchy's shape when names say nothing.
#include <catch2/catch.hpp>

#include "av/motion_clip.hpp"
#include "motion_metrics.hpp"
#include "shared_data.hpp"
#include "warp/joint_groups.hpp"
#include "warp/motion_curves.hpp"

using namespace warp;

namespace {
const char* kFiles[] = {"bandai1_walk_normal_001.bvh", "bandai1_kick_normal_001.bvh",
                        "bvhpython_test_freebvh.bvh",  "fairmotion_cmu_01_01.bvh",
                        "games105_walk_forward.bvh",   "fairmotion_sinusoidal.bvh"};
}

TEST_CASE("curves and back give every real file's rotations and root path again", "[motion_curves]") {
    const std::string dir = shared_media_dir();
    if (dir.empty()) return;
    for (const char* name : kFiles) {
        INFO(name);
        const av::MotionClip m = av::read_motion(dir + "/" + name);
        const MotionCurves c = motion_to_curves(m.skeleton, m.raw);
        const Track back = curves_to_motion(m.skeleton, c.layout, c.track);
        REQUIRE(back.frames() == m.raw.frames());
        const auto qa = motion_metrics::joint_quats(m.skeleton, m.raw);
        const auto qb = motion_metrics::joint_quats(m.skeleton, back);
        double worst = 0;
        for (std::size_t j = 0; j < qa.size(); ++j)
            for (std::size_t t = 0; t < qa[j].size(); ++t)
                worst = std::max(worst, quat_angle_between(qa[j][t], qb[j][t]));
        CHECK(worst < 1e-3);  // float curves: well under a tenth of a degree
        double path = 0;
        for (const auto& j : m.skeleton.joints)
            for (long col : j.position_columns)
                if (col >= 0)
                    for (std::size_t t = 0; t < back.frames(); ++t)
                        path = std::max(path, static_cast<double>(
                                                  std::abs(back.channels[col][t] - m.raw.channels[col][t])));
        CHECK(path < 1e-2 * (1.0 + motion_metrics::travel_per_frame(m.skeleton, m.raw) * 10));
        CHECK(motion_metrics::euler_wraps(m.skeleton, back) <=
              motion_metrics::euler_wraps(m.skeleton, m.raw));
    }
}

TEST_CASE("curves and motion converted on several threads are those of one thread", "[motion_curves]") {
    const std::string dir = shared_media_dir();
    if (dir.empty()) return;
    for (const char* name : kFiles) {
        INFO(name);
        const av::MotionClip m = av::read_motion(dir + "/" + name);
        MotionCurveParams one, three;
        three.threads = 3;
        const MotionCurves a = motion_to_curves(m.skeleton, m.raw, one);
        const MotionCurves b = motion_to_curves(m.skeleton, m.raw, three);
        REQUIRE(a.track.channels == b.track.channels);
        CHECK(a.layout.start_heading == b.layout.start_heading);
        for (std::size_t j = 0; j < a.layout.reference.size(); ++j) {
            const QuaternionCoeffs &qa = a.layout.reference[j], &qb = b.layout.reference[j];
            CHECK((qa.w == qb.w && qa.x == qb.x && qa.y == qb.y && qa.z == qb.z));
        }
        CHECK(curves_to_motion(m.skeleton, a.layout, a.track).channels ==
              curves_to_motion(m.skeleton, b.layout, a.track).channels);
    }
}

TEST_CASE("in place removes the root's travel but keeps the joint rotations", "[motion_curves]") {
    const std::string dir = shared_media_dir();
    if (dir.empty()) return;
    const av::MotionClip m = av::read_motion(dir + "/bandai1_walk_normal_001.bvh");
    MotionCurveParams p;
    p.root = RootMode::InPlace;
    const MotionCurves c = motion_to_curves(m.skeleton, m.raw, p);
    const Track back = curves_to_motion(m.skeleton, c.layout, c.track);
    REQUIRE(motion_metrics::travel_per_frame(m.skeleton, m.raw) > 1.0);
    // What is left is the sway of the hips, not a walk across the room.
    const auto& hips = m.skeleton.joints[c.layout.travel_joint];
    const auto& z = back.channels[hips.position_columns[2]];
    const auto [lo, hi] = std::minmax_element(z.begin(), z.end());
    const auto& zin = m.raw.channels[hips.position_columns[2]];
    const auto [lo_in, hi_in] = std::minmax_element(zin.begin(), zin.end());
    REQUIRE(*hi - *lo < 0.1 * (*hi_in - *lo_in));
}

TEST_CASE("in place keeps the heading of a walk that turns, and only its travel goes", "[motion_curves]") {
    const std::string dir = shared_media_dir();
    if (dir.empty()) return;
    const av::MotionClip m = av::read_motion(dir + "/bvhpython_test_freebvh.bvh");
    MotionCurveParams p;
    p.root = RootMode::InPlace;
    const MotionCurves travel = motion_to_curves(m.skeleton, m.raw);
    MotionCurves c = motion_to_curves(m.skeleton, m.raw, p);
    c.layout.travel_span = 34;  // its cycle, as a stretch sets it: the travel is the speed's mean over it
    const Track back = curves_to_motion(m.skeleton, c.layout, c.track);
    const Track again = curves_to_motion(m.skeleton, travel.layout, travel.track);
    // Every rotation channel, the root's included (its heading), is the travel reconstruction's.
    const auto& hips = m.skeleton.joints[c.layout.travel_joint];
    for (long col : hips.rotation_columns) {
        REQUIRE(col >= 0);
        for (std::size_t t = 0; t < back.frames(); ++t)
            REQUIRE(back.channels[col][t] == Approx(again.channels[col][t]).margin(1e-3));
    }
    // The ground path stays within a share of the input's (it walks 94 cm out and back; the
    // whole clip's mean speed taken out instead would leave 69 cm across).
    const auto extent = [&](const Track& t, int a) {
        const auto& x = t.channels[hips.position_columns[a]];
        const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
        return *hi - *lo;
    };
    const double walked = std::max(extent(m.raw, 0), extent(m.raw, 2));
    for (int a : {0, 2}) CHECK(extent(back, a) < 0.4 * walked);
}

TEST_CASE("joint groups come from real names: four limbs and a spine", "[motion_curves][groups]") {
    const std::string dir = shared_media_dir();
    if (dir.empty()) return;
    for (const char* name : {"bandai1_walk_normal_001.bvh", "bvhpython_test_freebvh.bvh",
                             "fairmotion_cmu_01_01.bvh", "games105_walk_forward.bvh"}) {
        INFO(name);
        const av::MotionClip m = av::read_motion(dir + "/" + name);
        const JointGrouping g = automatic_joint_groups(m.skeleton);
        REQUIRE(g.source == GroupSource::Names);
        REQUIRE(g.groups.size() == 5);
        for (const JointGroup& grp : g.groups) {
            for (std::size_t j : grp.joints) {
                const JointNameClass c = classify_joint_name(m.skeleton.joints[j].name);
                if (grp.name == "left_leg") CHECK(c.side != "right");
                if (grp.name == "right_arm") CHECK(c.side != "left");
            }
        }
    }
}

TEST_CASE("without telling names the hierarchy's shape finds the same limbs", "[motion_curves][groups]") {
    const std::string dir = shared_media_dir();
    if (dir.empty()) return;
    for (const char* name :
         {"bandai1_walk_normal_001.bvh", "fairmotion_cmu_01_01.bvh", "games105_walk_forward.bvh"}) {
        INFO(name);
        const av::MotionClip m = av::read_motion(dir + "/" + name);
        const JointGrouping by_name = automatic_joint_groups(m.skeleton);
        SkeletonChannels anonymous = m.skeleton;
        for (std::size_t j = 0; j < anonymous.joints.size(); ++j)
            anonymous.joints[j].name = "j" + std::to_string(j);
        const JointGrouping by_shape = automatic_joint_groups(anonymous);
        REQUIRE(by_shape.source == GroupSource::Topology);
        // Each limb found by shape is one named limb (left and right may swap names).
        for (const JointGroup& g : by_shape.groups) {
            if (g.name == "spine") continue;
            const std::string other =
                g.name.rfind("left", 0) == 0 ? "right" + g.name.substr(4) : "left" + g.name.substr(5);
            bool matched = false;
            for (const JointGroup& n : by_name.groups)
                if ((n.name == g.name || n.name == other) &&
                    std::find(g.joints.begin(), g.joints.end(), n.joints.back()) != g.joints.end())
                    matched = true;
            CHECK(matched);
        }
    }
    SkeletonChannels chain;
    for (int j = 0; j < 4; ++j)
        chain.joints.push_back({"c" + std::to_string(j), j - 1, {0, 1, 0}, "", {-1, -1, -1}, {-1, -1, -1}});
    REQUIRE(automatic_joint_groups(chain).source == GroupSource::WholeBody);
}

TEST_CASE("explicit groups name unknown joints in their error", "[motion_curves][groups]") {
    SkeletonChannels s;
    s.joints.push_back({"Hips", -1, {}, "", {-1, -1, -1}, {-1, -1, -1}});
    s.joints.push_back({"Knee", 0, {}, "", {-1, -1, -1}, {-1, -1, -1}});
    const JointGrouping g = explicit_joint_groups(s, {{"legs", {"Knee"}}});
    REQUIRE(g.groups.size() == 2);
    REQUIRE(g.groups[1].name == "rest");
    REQUIRE_THROWS_WITH(explicit_joint_groups(s, {{"legs", {"Ankle"}}}), Catch::Contains("Ankle"));
}
