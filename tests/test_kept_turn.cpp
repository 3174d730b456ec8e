// The turn happens once (motion/kept_turn.hpp): a walk whose every window turns,
// stretched, turns as much as the input, with seams as clean as the input's own frames; a
// walk that already turns as the input does is left byte for byte.
#include <catch2/catch.hpp>

#include <cmath>

#include "av/motion_clip.hpp"
#include "cli_run.hpp"
#include "motion/heading.hpp"
#include "motion/kept_turn.hpp"
#include "motion/stance_feet.hpp"
#include "motion_metrics.hpp"
#include "shared_data.hpp"
#include "temp_dir.hpp"
#include "warp/motion_warp.hpp"

#include <nlohmann/json.hpp>

#include <fstream>

using namespace warp;

namespace {

constexpr double kPi = 3.14159265358979323846;

// Four curves of a walk with a 32-frame cycle, the fourth a turning rate: `turn_radians` over
// the whole clip (every window turns), swaying with each step, a little faster at the start.
struct TurningWalk {
    Track curves;
    MotionCurveLayout layout;
    TurningWalk(std::size_t cycles, double turn_radians) {
        const std::size_t n = cycles * 32;
        curves = make_track(4, n, 30.0);
        double mean = 0.0;
        std::vector<double> rate(n);
        for (std::size_t f = 0; f < n; ++f) {
            const double ph = 2 * kPi * static_cast<double>(f) / 32.0;
            const double x = static_cast<double>(f) / static_cast<double>(n);
            curves.channels[0][f] = static_cast<float>(std::sin(ph));
            curves.channels[1][f] = static_cast<float>(0.5 * std::sin(ph + 1.3));
            curves.channels[2][f] = static_cast<float>(0.8 * std::cos(ph - 1.0));
            rate[f] = (1.3 - 0.6 * x) * (1.0 + 0.5 * std::sin(2 * ph));
            if (f + 1 < n) mean += rate[f];
        }
        for (std::size_t f = 0; f < n; ++f)
            curves.channels[3][f] = static_cast<float>(rate[f] * turn_radians / mean);
        layout.curves = {{CurveKind::Plain, 0, 0, 0},
                         {CurveKind::Plain, 0, 0, 1},
                         {CurveKind::Plain, 0, 0, 2},
                         {CurveKind::RootTurn, 0, 0, -1}};
    }
};

// Per frame: RMS over the curves of the change of their frame-to-frame step (the curves'
// velocity jump; a seam shows as a spike).
std::vector<double> velocity_jumps(const Track& t) {
    std::vector<double> out;
    for (std::size_t f = 1; f + 1 < t.frames(); ++f) {
        double s = 0.0;
        for (const auto& c : t.channels) {
            const double d = c[f + 1] - 2.0 * c[f] + c[f - 1];
            s += d * d;
        }
        out.push_back(std::sqrt(s / static_cast<double>(t.channel_count())));
    }
    return out;
}

double total_turn(const MotionCurveLayout& layout, const Track& t) { return total_turn_degrees(layout, t); }

}  // namespace

TEST_CASE("a walk whose every window turns, stretched, turns as much as the input with clean seams",
          "[turn_budget]") {
    const TurningWalk walk(4, kPi);  // 180 degrees over 4 cycles: every window turns 45
    const std::vector<ChannelGroup> groups{{"legs", {0, 1, 2}, true}};
    MotionPlanParams params;
    params.rate_curves = rate_curve_flags(walk.layout);
    const MotionAnalysis a = analyse_motion(walk.curves, groups, params);
    REQUIRE(a.cycle_found);
    REQUIRE(total_turn(walk.layout, walk.curves) == Approx(180.0).margin(1e-3));
    const std::vector<double> in_jumps = velocity_jumps(walk.curves);
    const double in_max = *std::max_element(in_jumps.begin(), in_jumps.end());
    for (double factor : {2.0, 3.5, 0.6}) {
        INFO("x" << factor);
        const std::size_t frames = static_cast<std::size_t>(std::lround(factor * walk.curves.frames()));
        MotionWarp w =
            warp_motion(walk.curves, a, TimeMap::from_factor(factor, walk.curves.seconds()), frames, params);
        const double planned = total_turn(walk.layout, w.curves);
        const std::vector<double> planned_jumps = velocity_jumps(w.curves);
        // The plan repeats (or drops) turning windows: without the budget the turn changes.
        CHECK(std::abs(planned - 180.0) > 45.0);
        const TurnBudget b = keep_input_turn(w.curves, walk.layout, walk.curves, w.plans.front(), a.window);
        CHECK(b.applied);
        CHECK(b.planned_degrees == Approx(planned));
        CHECK(b.output_degrees == Approx(180.0).margin(3.0));
        CHECK(total_turn(walk.layout, w.curves) == Approx(180.0).margin(3.0));
        // The correction ramps in and out: stretched, no frame's velocity jump beyond the
        // input's largest (its 99th percentile is within 0.01 % of it: a smooth synthetic
        // walk); squeezed, the plan's own seam at a drop (2.7x the input's) is not made worse.
        const std::vector<double> out_jumps = velocity_jumps(w.curves);
        const double out_max = *std::max_element(out_jumps.begin(), out_jumps.end());
        const double planned_max = *std::max_element(planned_jumps.begin(), planned_jumps.end());
        if (factor > 1.0) CHECK(out_max <= in_max * 1.01);
        CHECK(out_max <= std::max(in_max, planned_max) * 1.01);
    }
}

TEST_CASE("a drop's lost turn is put back evenly, never as fast as where it was dropped", "[turn_budget]") {
    // Four cycles that turn 360 degrees; the third is dropped (a stretch to 0.75). The turn
    // happens once, so the 96 frames left turn as the 128 did. Put back by scaling the turning
    // next to the drop (the frames a repeat's turn is taken from), the lost cycle's turn made
    // those frames turn faster than the input ever does; spread where the turning is least,
    // the output turns no faster than the input's own peak rate.
    const TurningWalk walk(4, 2.0 * kPi);
    Plan plan;
    plan.input_frames = 128;
    plan.windows = {{0, 64}, {96, 32}};
    plan.radii = {0, 0, 0};
    Track out = make_track(4, 96, 30.0);
    for (std::size_t c = 0; c < 4; ++c)
        for (std::size_t u = 0; u < 96; ++u)
            out.channels[c][u] = walk.curves.channels[c][u < 64 ? u : u + 32];
    const TurnBudget b = keep_input_turn(out, walk.layout, walk.curves, plan, 32);
    REQUIRE(b.applied);
    CHECK(b.output_degrees == Approx(360.0).margin(0.5));
    const auto peak = [](const std::vector<float>& v) {
        double m = 0.0;
        for (std::size_t t = 0; t + 1 < v.size(); ++t) m = std::max(m, std::abs(static_cast<double>(v[t])));
        return m;
    };
    CHECK(peak(out.channels[3]) <= 1.05 * peak(walk.curves.channels[3]));
    // Added, never taken out: every frame turns at least as it did.
    for (std::size_t u = 0; u + 1 < 96; ++u) CHECK(b.removed[u] <= 1e-12);
}

TEST_CASE("a stretch that turns as much as its input is left exactly as planned", "[turn_budget]") {
    TurningWalk walk(12, 0.0);  // straight
    for (std::size_t f = 0; f < walk.curves.frames(); ++f)
        walk.curves.channels[3][f] =
            static_cast<float>(0.01 * std::sin(2 * kPi * static_cast<double>(f) / 16.0));
    const std::vector<ChannelGroup> groups{{"legs", {0, 1, 2}, true}};
    MotionPlanParams params;
    params.rate_curves = rate_curve_flags(walk.layout);
    const MotionAnalysis a = analyse_motion(walk.curves, groups, params);
    MotionWarp w = warp_motion(walk.curves, a, TimeMap::from_factor(2.0, walk.curves.seconds()),
                               2 * walk.curves.frames(), params);
    const Track planned = w.curves;
    const TurnBudget b = keep_input_turn(w.curves, walk.layout, walk.curves, w.plans.front(), a.window);
    CHECK_FALSE(b.applied);
    CHECK(b.removed.empty());
    CHECK(w.curves.channels == planned.channels);
}

TEST_CASE("plan_sources names each output frame's input frame and whether it was shown before",
          "[turn_budget]") {
    Plan p;
    p.input_frames = 10;
    p.windows = {{0, 4, 0.0}, {4, 3, 0.0}, {4, 3, 0.0}, {7, 3, 0.0}};
    p.radii = {0, 0, 0, 0, 0};
    std::vector<std::size_t> source;
    std::vector<char> repeated;
    plan_sources(source, repeated, p, 13);
    CHECK(source == std::vector<std::size_t>{0, 1, 2, 3, 4, 5, 6, 4, 5, 6, 7, 8, 9});
    CHECK(repeated == std::vector<char>{0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 0, 0, 0});
}

TEST_CASE("tfwarp stretch of the shared walk-and-turn clip turns once and walks back the input's way",
          "[turn_budget]") {
    const std::string dir = shared_media_dir();
    if (dir.empty()) return;
    const std::string in = dir + "/bvhpython_test_freebvh.bvh";
    tfwarp_test::TempDir tmp;
    const av::MotionClip input = av::read_motion(in);
    const MotionCurves in_curves = motion_to_curves(input.skeleton, input.raw);
    const double turn_in = total_turn_degrees(in_curves.layout, in_curves.track);
    const auto in_stats = motion_metrics::frame_stats(input.skeleton, input.raw);
    const double step_max = *std::max_element(in_stats.pose_step.begin(), in_stats.pose_step.end());
    const double jump_max = *std::max_element(in_stats.velocity_jump.begin(), in_stats.velocity_jump.end());
    for (const char* factor : {"2", "3.5"}) {
        INFO("x" << factor);
        const std::string out = tmp.file(std::string("x") + factor + ".bvh"), report = out + ".json";
        const tfwarp_test::Run r =
            tfwarp_test::run_tfwarp({"stretch", in, out, "--factor", factor, "--report", report});
        INFO(r.err);
        REQUIRE(r.status == 0);
        nlohmann::json j;
        std::ifstream(report) >> j;
        CHECK(j["turn_kept"].get<bool>());
        CHECK(j["planned_turn_degrees"].get<double>() > 400.0);  // what the repeats alone would turn
        CHECK(j["output_turn_degrees"].get<double>() == Approx(turn_in).margin(3.0));
        // The written file turns so too (read back through the parser), and no frame of it
        // steps or jumps more than the input's own largest (1.18x its 99th percentile, a frame
        // the output copies; bench/RESULTS.md, motion: 1.5 % / 0.8 % of the frames over p99,
        // the input's own 2.9 %).
        const av::MotionClip back = av::read_motion(out);
        const MotionCurves c = motion_to_curves(back.skeleton, back.raw);
        CHECK(total_turn_degrees(c.layout, c.track) == Approx(turn_in).margin(3.0));
        const auto s = motion_metrics::frame_stats(back.skeleton, back.raw);
        CHECK(*std::max_element(s.pose_step.begin(), s.pose_step.end()) <= step_max * 1.01);
        CHECK(*std::max_element(s.velocity_jump.begin(), s.velocity_jump.end()) <= jump_max * 1.01);
        CHECK(r.err.find("so the output turns 180 degrees") != std::string::npos);
    }
}

namespace {

// The input frame each output frame shows: the one whose joint rotations (the root's left out,
// its heading differs by design) are nearest.
std::vector<std::size_t> shown_frames(const av::MotionClip& in, const av::MotionClip& out) {
    const auto qa = motion_metrics::joint_quats(in.skeleton, in.raw);
    const auto qb = motion_metrics::joint_quats(out.skeleton, out.raw);
    std::vector<std::size_t> shown(out.raw.frames());
    for (std::size_t u = 0; u < shown.size(); ++u) {
        double best = INFINITY;
        for (std::size_t t = 0; t < in.raw.frames(); ++t) {
            double d = 0.0;
            for (std::size_t j = 1; j < qa.size(); ++j) d += 1.0 - std::abs(qa[j][t].dot(qb[j][u]));
            if (d < best) best = d, shown[u] = t;
        }
    }
    return shown;
}

// Ground speed of the travelling root per frame (the last frame takes the one before).
std::vector<double> ground_speeds(const av::MotionClip& m) {
    const auto p = motion_metrics::ground_path(m.skeleton, m.raw);
    std::vector<double> v(p.size(), 0.0);
    for (std::size_t t = 0; t + 1 < p.size(); ++t)
        v[t] = std::hypot(p[t + 1].first - p[t].first, p[t + 1].second - p[t].second);
    if (v.size() > 1) v.back() = v[v.size() - 2];
    return v;
}

}  // namespace

TEST_CASE("a walk whose every cycle holds part of its turn keeps its speed and turns once, in place too",
          "[turn_budget]") {
    // bvhpython: no whole cycle free of the pivot, so the 5 % travel rule gives way to two checks:
    // the mean speed within 10 % of the input's over the frames the output shows, and the turn
    // within 10 degrees of the input's.
    const std::string dir = shared_media_dir();
    if (dir.empty()) return;
    const std::string in = dir + "/bvhpython_test_freebvh.bvh";
    tfwarp_test::TempDir tmp;
    const av::MotionClip input = av::read_motion(in);
    const MotionCurves in_curves = motion_to_curves(input.skeleton, input.raw);
    const double turn_in = total_turn_degrees(in_curves.layout, in_curves.track);
    const std::vector<double> speed_in = ground_speeds(input);
    for (const std::string root : {"travel", "inplace"})
        for (const char* factor : {"0.5", "2", "3.5"}) {
            INFO(root << " x" << factor);
            const std::string out = tmp.file(root + factor + ".bvh");
            const tfwarp_test::Run r =
                tfwarp_test::run_tfwarp({"stretch", in, out, "--factor", factor, "--root", root});
            INFO(r.err);
            REQUIRE(r.status == 0);
            const av::MotionClip back = av::read_motion(out);
            const MotionCurves c = motion_to_curves(back.skeleton, back.raw);
            CHECK(total_turn_degrees(c.layout, c.track) == Approx(turn_in).margin(10.0));
            if (root == "inplace") continue;
            double shown = 0.0, made = 0.0;
            const std::vector<std::size_t> from = shown_frames(input, back);
            const std::vector<double> speed_out = ground_speeds(back);
            for (std::size_t u = 0; u < from.size(); ++u) shown += speed_in[from[u]], made += speed_out[u];
            CHECK(made == Approx(shown).epsilon(0.10));
        }
}
