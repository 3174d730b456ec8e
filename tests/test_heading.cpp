// Heading change: the turn a clip makes, read from its curves, is the turn of its root's path,
// and a stretch of a clip whose every cycle turns shows the repeated turn.
#include <catch2/catch.hpp>

#include <cmath>

#include "av/motion_clip.hpp"
#include "motion/heading.hpp"
#include "shared_data.hpp"
#include "warp/motion_curves.hpp"

using namespace warp;

namespace {
// A root joint turning about Y by `degrees_per_frame` for n frames, walking forward.
struct TurningRoot {
    SkeletonChannels skeleton;
    Track raw;
    TurningRoot(std::size_t n, double degrees_per_frame) {
        JointChannels root;
        root.name = "Hips";
        root.rotation_order = "ZXY";
        root.position_columns = {0, 1, 2};
        root.rotation_columns = {4, 5, 3};  // channels Zrotation Xrotation Yrotation
        skeleton.joints.push_back(root);
        skeleton.column_count = 6;
        raw = make_track(6, n, 30.0);
        for (std::size_t t = 0; t < n; ++t) {
            const double yaw = degrees_per_frame * static_cast<double>(t);
            raw.channels[5][t] = static_cast<float>(yaw);
            raw.channels[0][t] = static_cast<float>(std::sin(yaw * M_PI / 180.0) * t);
            raw.channels[2][t] = static_cast<float>(std::cos(yaw * M_PI / 180.0) * t);
            raw.channels[1][t] = 90.0f;
        }
    }
};
}  // namespace

TEST_CASE("the heading change read from the curves is the turn of the root's path", "[heading]") {
    const TurningRoot clip(91, 2.0);  // 90 steps of 2 degrees
    const MotionCurves c = motion_to_curves(clip.skeleton, clip.raw);
    CHECK(total_turn_degrees(c.layout, c.track) == Approx(180.0).margin(1e-3));
    MotionCurveParams in_place;
    in_place.root = RootMode::InPlace;
    // In place removes the travel only: the turn stays.
    const MotionCurves p = motion_to_curves(clip.skeleton, clip.raw, in_place);
    CHECK(total_turn_degrees(p.layout, p.track) == Approx(180.0).margin(1e-3));
    const TurningRoot straight(91, 0.0);
    const MotionCurves s = motion_to_curves(straight.skeleton, straight.raw);
    CHECK(std::abs(total_turn_degrees(s.layout, s.track)) < 1e-6);
}

TEST_CASE("the shared walk-and-turn clip turns about half a circle", "[heading]") {
    const std::string dir = shared_media_dir();
    if (dir.empty()) return;
    const av::MotionClip m = av::read_motion(dir + "/bvhpython_test_freebvh.bvh");
    const MotionCurves c = motion_to_curves(m.skeleton, m.raw);
    const double turn = std::abs(total_turn_degrees(c.layout, c.track));
    CHECK(turn > 150.0);
    CHECK(turn < 210.0);
}
