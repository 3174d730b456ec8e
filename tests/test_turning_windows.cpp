// A walk that goes out, turns and comes back repeats its straight cycles, not its turn
// (warp::MotionPlanParams::turn_curve, analyse_motion).
#include <catch2/catch.hpp>

#include <cmath>

#include "motion/heading.hpp"
#include "warp/motion_warp.hpp"

using namespace warp;

namespace {

constexpr double kPi = 3.14159265358979323846;

// Ten 32-frame cycles of three swinging curves and a turning rate (the fourth curve): straight
// but for 180 degrees turned smoothly over frames 140 .. 180 (nearly all in one cycle).
struct OutAndBack {
    Track curves;
    MotionCurveLayout layout;
    OutAndBack() {
        const std::size_t n = 320;
        curves = make_track(4, n, 30.0);
        for (std::size_t f = 0; f < n; ++f) {
            const double ph = 2 * kPi * static_cast<double>(f) / 32.0;
            curves.channels[0][f] = static_cast<float>(std::sin(ph));
            curves.channels[1][f] = static_cast<float>(0.5 * std::sin(ph + 1.3));
            curves.channels[2][f] = static_cast<float>(0.8 * std::cos(ph - 1.0));
            const double u = (static_cast<double>(f) - 140.0) / 40.0;
            curves.channels[3][f] =
                u >= 0.0 && u < 1.0 ? static_cast<float>(kPi / 40.0 * (1.0 - std::cos(2 * kPi * u))) : 0.0f;
        }
        layout.curves = {{CurveKind::Plain, 0, 0, 0},
                         {CurveKind::Plain, 0, 0, 1},
                         {CurveKind::Plain, 0, 0, 2},
                         {CurveKind::RootTurn, 0, 0, -1}};
    }
};

// How many output windows show frames of the turn's middle (144 .. 176) a second time.
std::size_t repeated_turn_windows(const Plan& plan) {
    std::vector<int> shown(320, 0);
    std::size_t repeats = 0;
    for (const OutputWindow& w : plan.windows) {
        bool again = false;
        for (std::size_t f = w.in_begin; f < w.in_begin + w.length && f < shown.size(); ++f)
            again = again || (++shown[f] > 1 && f >= 144 && f < 176);
        repeats += again ? 1 : 0;
    }
    return repeats;
}

}  // namespace

TEST_CASE("a walk that goes out, turns and comes back repeats its straight cycles, not the turn",
          "[turning_windows]") {
    const OutAndBack walk;
    REQUIRE(total_turn_degrees(walk.layout, walk.curves) == Approx(180.0).margin(0.5));
    const std::vector<ChannelGroup> groups{{"legs", {0, 1, 2}, true}};
    MotionPlanParams params;
    params.rate_curves = rate_curve_flags(walk.layout);
    for (double factor : {2.0, 3.5}) {
        INFO("x" << factor);
        const std::size_t frames = static_cast<std::size_t>(std::lround(factor * walk.curves.frames()));
        const TimeMap map = TimeMap::from_factor(factor, walk.curves.seconds());
        // Without the turning curve the plan repeats windows of the turn, as it repeats any.
        params.turn_curve = -1;
        const MotionAnalysis blind = analyse_motion(walk.curves, groups, params);
        REQUIRE(blind.cycle_found);
        const MotionWarp before = warp_motion(walk.curves, blind, map, frames, params);
        CHECK(repeated_turn_windows(before.plans.front()) > 0);
        CHECK(total_turn_degrees(walk.layout, before.curves) > 225.0);
        // With it, the turn's middle is shown once; the windows either side of it, repeated, hold
        // its first and last few degrees (and a jump may land a few frames into it).
        params.turn_curve = 3;
        const MotionAnalysis a = analyse_motion(walk.curves, groups, params);
        const MotionWarp w = warp_motion(walk.curves, a, map, frames, params);
        CHECK(w.curves.frames() == frames);
        CHECK(repeated_turn_windows(w.plans.front()) == 0);
        CHECK(total_turn_degrees(walk.layout, w.curves) == Approx(180.0).margin(30.0));
    }
}

TEST_CASE("a walk whose every window turns keeps its windows free to repeat", "[turning_windows]") {
    OutAndBack walk;
    for (std::size_t f = 0; f < walk.curves.frames(); ++f)
        walk.curves.channels[3][f] = static_cast<float>(kPi / 96.0);
    const std::vector<ChannelGroup> groups{{"legs", {0, 1, 2}, true}};
    MotionPlanParams params;
    params.rate_curves = rate_curve_flags(walk.layout);
    params.turn_curve = 3;
    const MotionAnalysis a = analyse_motion(walk.curves, groups, params);
    params.turn_curve = -1;
    const MotionAnalysis b = analyse_motion(walk.curves, groups, params);
    CHECK(a.cost == b.cost);
}
