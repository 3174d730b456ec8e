// warp::plan_footfall_sync: a walk whose cadence is near the tempo is placed by one map; one
// the map cannot fit keeps its cadence by whole cycles first (lct), or not (resample); the
// offsets it reports are those of mean_offset_to_beats.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "warp/footfall_sync.hpp"

using namespace warp;

namespace {

std::vector<double> every(double first, double step, int count) {
    std::vector<double> t;
    for (int k = 0; k < count; ++k) t.push_back(first + step * k);
    return t;
}

}  // namespace

TEST_CASE("footfalls near the tempo are placed by one map without whole cycles", "[footfall_sync]") {
    const std::vector<double> steps = every(0.4, 0.52, 13), beats = every(0.3, 0.5, 14);
    const FootfallSyncPlan plan = plan_footfall_sync(steps, beats, {7.0, 7.0, 30.0, 210, false});
    CHECK(plan.map.placed);
    CHECK_FALSE(plan.whole_cycles_first);
}

TEST_CASE("a pinned map that leaves the last footfalls off the beats gives way to whole cycles",
          "[footfall_sync]") {
    // 12 steps of 0.55 s against 15 beats of 0.45 s in 7 s: at the pace that puts a step on
    // every beat the walk ends more than a cycle early (holding its start for a beat is not
    // enough), so a map pinned to 7 s must leave its last steps between beats; whole cycles
    // more let every step land on one.
    const std::vector<double> steps = every(0.4, 0.55, 12), beats = every(0.3, 0.45, 15);
    const FootfallSyncPlan plan = plan_footfall_sync(steps, beats, {7.0, 7.0, 30.0, 210, false});
    REQUIRE(plan.whole_cycles_first);
    CHECK(plan.paced.placed);
    CHECK(plan.staged_frames > 210);
}

TEST_CASE("a walk twice too short takes whole cycles first, unless it is resampled", "[footfall_sync]") {
    // 10 footfalls at the beats' own spacing, fitted to a soundtrack twice as long: the map
    // that fits the duration would halve the pace.
    const std::vector<double> steps = every(0.3, 0.5, 10), beats = every(0.3, 0.5, 20);
    const FootfallSyncParams lct{5.0, 10.0, 30.0, 150, false};
    const FootfallSyncPlan cycles = plan_footfall_sync(steps, beats, lct);
    CHECK_FALSE(cycles.map.placed);
    REQUIRE(cycles.whole_cycles_first);
    CHECK(cycles.paced.placed);
    // About the soundtrack's length, in whole cycles of two steps (30 frames).
    CHECK(std::abs(static_cast<double>(cycles.staged_frames) - 300.0) <= 30.0);
    CHECK((cycles.staged_frames - 150) % 30 == 0);
    FootfallSyncParams resample = lct;
    resample.resample = true;
    CHECK_FALSE(plan_footfall_sync(steps, beats, resample).whole_cycles_first);
}

TEST_CASE("footfall offsets are the mean distances to the beats before, fitted and after",
          "[footfall_sync]") {
    const std::vector<double> beats = every(0.0, 0.5, 10);
    const FootfallOffsets o = footfall_offsets({0.1, 0.6}, {0.5, 1.0}, beats, 2.0, false);
    CHECK(o.input_as_is == Approx(0.1));
    CHECK(o.duration_fit_only == Approx(0.2));  // 0.2 and 1.2
    CHECK(o.output == Approx(0.0).margin(1e-12));
}

TEST_CASE("a motion of fewer than three footfalls is placed with a reason to give a longer one",
          "[footfall_sync]") {
    const std::vector<double> beats = every(0.3, 0.5, 14);
    const FootfallSyncPlan two = plan_footfall_sync(every(0.4, 0.5, 2), beats, {1.0, 7.0, 100.0, 100, false});
    CHECK(two.too_short.find("2 footfalls") != std::string::npos);
    const FootfallSyncPlan walk =
        plan_footfall_sync(every(0.4, 0.52, 13), beats, {7.0, 7.0, 30.0, 210, false});
    CHECK(walk.too_short.empty());
}

TEST_CASE("whole cycles are counted in the stretcher's cycle when it is given", "[footfall_sync]") {
    // A clip of 2 footfalls 0.5 s apart whose stretcher repeats a cycle of 1.1 s (33 frames),
    // not two of its steps (30 frames): the walk is lengthened in that cycle.
    const std::vector<double> steps = every(0.3, 0.5, 2), beats = every(0.3, 0.55, 18);
    FootfallSyncParams p{1.2, 10.0, 30.0, 36, false};
    p.cycle_frames = 33.0;
    const FootfallSyncPlan plan = plan_footfall_sync(steps, beats, p);
    REQUIRE(plan.whole_cycles_first);
    CHECK((plan.staged_frames - 36) % 33 == 0);
    // About the soundtrack's length: a step of 0.55 s on each beat of 0.55 s.
    CHECK(std::abs(static_cast<double>(plan.staged_frames) - 300.0) <= 33.0);
}
