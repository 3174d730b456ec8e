// Phase-matched motion windows: bounds follow the true (sub-frame, drifting) cycle, the first
// bound is free so a clip of two cycles keeps an interior cycle, a start-up is left to the edge.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "motion/motion_partition.hpp"
#include "warp/motion_warp.hpp"

using namespace warp;

namespace {

constexpr double kPi = 3.14159265358979323846;

// Three "joint" curves of a gait whose cycle is `cycle(t)` frames at frame t, with jitter.
Track gait(std::size_t n, double (*cycle)(double), double still_frames = 0) {
    Track t = make_track(3, n, 30.0);
    std::mt19937 rng(7);
    std::normal_distribution<double> jitter(0.0, 0.01);
    double phase = 0.0;
    for (std::size_t f = 0; f < n; ++f) {
        const double walking = f < still_frames ? 0.0 : 1.0;
        t.channels[0][f] = static_cast<float>(walking * std::sin(phase) + jitter(rng));
        t.channels[1][f] = static_cast<float>(walking * 0.5 * std::sin(2 * phase + 0.3) + jitter(rng));
        t.channels[2][f] = static_cast<float>(walking * 0.8 * std::cos(phase - 1.0) + jitter(rng));
        if (f >= still_frames) phase += 2 * kPi / cycle(static_cast<double>(f));
    }
    return t;
}

PoseDistance distance_of(const Track& t) { return PoseDistance(t, {0, 1, 2}, {1.0, 1.0, 1.0}); }

}  // namespace

// A repeat of window [a, a + L) joins frame a + L to frame a: its seam depends on L against the
// cycle there, not on where a falls in the phase. So a steady 33.2-frame cycle gets 33-frame
// windows (0.2 frame off) throughout; bounds at multiples of 33.2 (33, 33, 33, 33, 34, ...)
// would make every fifth window 0.8 frame off.
TEST_CASE("phase-matched windows of a steady 33.2-frame cycle are all 33 frames", "[motion_partition]") {
    const Track t = gait(400, [](double) { return 33.2; });
    PhaseMatchParams params;
    params.radius = 16;
    const PhaseMatchedPartition pm = phase_matched_partition(distance_of(t), 33.2, params);
    const Partition& p = pm.partition;
    REQUIRE(check_partition(p, 400).empty());
    REQUIRE(p.window_count() >= 10);
    for (std::size_t j = 1; j + 1 < p.window_count(); ++j) {
        INFO("window " << j);
        CHECK(p.length(j) == 33);
        CHECK(pm.seam_mismatch[j] < 0.1);
    }
}

TEST_CASE("phase-matched windows follow a cadence that drifts from 31 to 35 frames", "[motion_partition]") {
    const Track t = gait(600, [](double f) { return 31.0 + 4.0 * f / 600.0; });
    const PhaseMatchedPartition pm = phase_matched_partition(distance_of(t), 33.0);
    const Partition& p = pm.partition;
    REQUIRE(check_partition(p, 600).empty());
    const std::size_t J = p.window_count();
    REQUIRE(J >= 12);
    CHECK(p.length(1) <= 32);
    CHECK(p.length(J - 2) >= 34);
    for (std::size_t j = 1; j + 1 < J; ++j) CHECK(pm.seam_mismatch[j] < 0.15);
}

TEST_CASE("a clip of about two cycles keeps one whole interior cycle between its edge windows",
          "[motion_partition]") {
    const Track t = gait(69, [](double) { return 34.3; });
    PhaseMatchParams params;
    params.radius = 17;
    const PhaseMatchedPartition pm = phase_matched_partition(distance_of(t), 34.3, params);
    const Partition& p = pm.partition;
    REQUIRE(check_partition(p, 69).empty());
    REQUIRE(p.window_count() == 3);
    CHECK(std::abs(static_cast<double>(p.length(1)) - 34.3) <= 1.0);
    CHECK(p.begin(1) >= 17);
    CHECK(p.radii[1] == 17);  // the edge window carries the whole fold
    CHECK(p.radii[2] == 17);
    CHECK(pm.seam_mismatch[1] < 0.1);
}

TEST_CASE("a standing start is left to the first edge window, not bought with bounds off the phase",
          "[motion_partition]") {
    const Track t = gait(
        200, [](double) { return 32.0; }, 20);
    const PhaseMatchedPartition pm = phase_matched_partition(distance_of(t), 32.0);
    const Partition& p = pm.partition;
    REQUIRE(check_partition(p, 200).empty());
    // The fold around the first interior bound lies in the walk, every interior window is one cycle.
    CHECK(p.begin(1) >= 20 + 16);
    for (std::size_t j = 1; j + 1 < p.window_count(); ++j) {
        CHECK(p.length(j) == 32);
        CHECK(pm.seam_mismatch[j] < 0.1);
    }
}

TEST_CASE("a clip too short for an interior window is one window", "[motion_partition]") {
    const Track t = gait(30, [](double) { return 33.0; });
    const PhaseMatchedPartition pm = phase_matched_partition(distance_of(t), 33.0);
    REQUIRE(check_partition(pm.partition, 30).empty());
    CHECK(pm.partition.window_count() == 1);
}

// A clip of one cycle and a few frames (a lab clip of one gait cycle) cannot hold a cycle and
// full folds on both sides; continued at both ends by its own cycle (for the folds only), it
// keeps one whole-cycle window whose bounds lie in the clip and whose folds have the full radius.
TEST_CASE("a clip of one cycle continued by its cycle keeps a whole-cycle window with full folds",
          "[motion_partition]") {
    const Track clip = gait(100, [](double) { return 96.5; });
    const std::size_t e = 48;
    const Track continued = continue_by_cycle(clip, 96, e);
    REQUIRE(continued.frames() == 100 + 2 * e);
    // The continuation starts where the clip ends: its first step is an ordinary step.
    CHECK(std::abs(continued.channels[0][e + 100] - continued.channels[0][e + 99]) < 0.15);
    CHECK(std::abs(continued.channels[0][e] - continued.channels[0][e - 1]) < 0.15);
    PhaseMatchParams params;
    params.radius = e;
    params.continued = e;
    const PhaseMatchedPartition pm = phase_matched_partition(distance_of(continued), 96.5, params);
    const Partition& p = pm.partition;
    REQUIRE(check_partition(p, continued.frames()).empty());
    REQUIRE(p.window_count() == 3);
    CHECK(p.begin(1) > e);
    CHECK(p.end(1) < e + 100);
    CHECK(std::abs(static_cast<double>(p.length(1)) - 96.5) <= 1.0);
    CHECK(p.radii[1] == e);
    CHECK(p.radii[2] == e);
    // Without the continuation the same clip only gets folds of a few frames.
    const PhaseMatchedPartition bare =
        phase_matched_partition(distance_of(clip), 96.5, PhaseMatchParams{e, 0.06, 0});
    CHECK(bare.partition.radii[1] < 8);
}

// A cycle that closes in value but not in slope (a lab clip whose arms end a swing slower than
// they began it): a copy of the cycle continued from the clip's end would turn at once from the
// clip's slope to the copy's, a kink a fold over two such copies keeps. The continuation eases
// from the one to the other instead, at both ends.
TEST_CASE("a clip continued by its cycle starts each continuation with the clip's own slope",
          "[motion_partition]") {
    const std::size_t n = 100, period = 96, e = 48;
    Track clip = make_track(1, n, 100.0);
    for (std::size_t t = 0; t < n; ++t) {
        const double u = static_cast<double>(t);
        clip.channels[0][t] = static_cast<float>(std::sin(2.0 * M_PI * u / 96.0) + 0.002 * u * u / 10.0);
    }
    const Track c = continue_by_cycle(clip, period, e);
    const std::vector<float>& x = clip.channels[0];
    const std::vector<float>& y = c.channels[0];
    const double end_step = x[n - 1] - x[n - 2], copy_end_step = x[n - period] - x[n - 1 - period];
    const double start_step = x[1] - x[0], copy_start_step = x[period] - x[period - 1];
    REQUIRE(std::abs(end_step - copy_end_step) > 0.01);  // the copy alone would kink
    CHECK(std::abs((y[e + n] - y[e + n - 1]) - end_step) < 0.25 * std::abs(end_step - copy_end_step));
    CHECK(std::abs((y[e] - y[e - 1]) - start_step) < 0.25 * std::abs(start_step - copy_start_step));
    // Further out the continuation steps as the cycle does.
    const std::size_t far = e - 1;
    CHECK(std::abs((y[e + n + far] - y[e + n + far - 1]) - (x[n + far - period] - x[n + far - 1 - period])) <
          0.05 * std::abs(end_step - copy_end_step));
}

TEST_CASE("pose distances shared out over threads are the values of one thread", "[motion_partition]") {
    // Long enough for several runs of frames and of pairs per thread.
    const Track t = gait(40000, [](double f) { return 33.0 + 2.0 * std::sin(f / 3000.0); });
    const std::vector<double> scale{0.7, 1.3, 0.9};
    const PoseDistance one(t, {0, 1, 2}, scale, 1);
    std::mt19937 rng(3);
    std::uniform_int_distribution<std::size_t> frame(0, t.frames() - 1);
    std::vector<std::size_t> a(5000), b(5000);
    for (std::size_t k = 0; k < a.size(); ++k) {
        a[k] = frame(rng);
        b[k] = frame(rng);
    }
    for (unsigned threads : {2u, 3u, 8u}) {
        INFO("threads = " << threads);
        const PoseDistance many(t, {0, 1, 2}, scale, threads);
        CHECK(many.mismatches(a, b, 12) == one.mismatches(a, b, 12));
        CHECK(many.squared_mismatch_at_lags(30, 7, 12) == one.squared_mismatch_at_lags(30, 7, 12));
    }
    // And the threaded values are those of the one-pair form.
    const std::vector<double> m = one.mismatches(a, b, 12);
    for (std::size_t k = 0; k < a.size(); k += 97) CHECK(m[k] == one.mismatch(a[k], b[k], 12));
}

TEST_CASE(
    "a pose join cost's run of landings is its one-by-one costs, edges and a continued clip's limits too",
    "[motion_partition]") {
    const Track t = gait(3000, [](double) { return 33.0; });
    const PoseJoinCost join(distance_of(t), 12, 40, 2900);
    for (std::size_t from : {std::size_t{5}, std::size_t{700}, std::size_t{2950}}) {
        for (std::size_t first : {std::size_t{0}, std::size_t{30}, std::size_t{1200}, std::size_t{2980}}) {
            double run[19];
            join.costs(from, first, 19, 0, run);
            for (std::size_t k = 0; k < 19; ++k) {
                INFO("from " << from << " to " << first + k);
                const double one = join.cost(from, first + k, 0);
                CHECK(((run[k] == one) || (std::isnan(run[k]) && std::isnan(one))));
            }
        }
    }
}

TEST_CASE("a plan whose landing costs are asked on threads is the plan of one thread",
          "[motion_partition][planner]") {
    const Track t = gait(20000, [](double f) { return 33.0 + 1.5 * std::sin(f / 900.0); });
    const PhaseMatchedPartition pm = phase_matched_partition(distance_of(t), 33.0);
    const std::vector<double> cost(pm.partition.window_count(), 0.0);
    PlannerParams params;
    params.join_cost = std::make_shared<PoseJoinCost>(distance_of(t), 16);
    params.recovery_frames = 33;
    params.free_shift_cost = params.protect_cost;
    params.shift_frames = 3;
    for (double r : {0.7, 2.0, 3.3}) {
        INFO("r = " << r);
        const std::size_t m = static_cast<std::size_t>(std::llround(r * t.frames())) + 5;
        params.threads = 1;
        const Plan one =
            plan_warp(pm.partition, cost, TimeMap::from_factor(r, t.seconds()), t.rate, m, params);
        params.threads = 2;
        const Plan two =
            plan_warp(pm.partition, cost, TimeMap::from_factor(r, t.seconds()), t.rate, m, params);
        REQUIRE(one.windows.size() == two.windows.size());
        CHECK(one.output_frames() == m);
        for (std::size_t k = 0; k < one.windows.size(); ++k) {
            CHECK(one.windows[k].in_begin == two.windows[k].in_begin);
            CHECK(one.windows[k].length == two.windows[k].length);
        }
        CHECK(one.radii == two.radii);
        // The join costs did choose: without them some jump lands elsewhere.
        PlannerParams blind = params;
        blind.join_cost = nullptr;
        const Plan unjoined =
            plan_warp(pm.partition, cost, TimeMap::from_factor(r, t.seconds()), t.rate, m, blind);
        bool differs = unjoined.windows.size() != one.windows.size();
        for (std::size_t k = 0; !differs && k < one.windows.size(); ++k)
            differs = unjoined.windows[k].in_begin != one.windows[k].in_begin;
        CHECK(differs);
    }
}
