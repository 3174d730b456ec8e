// Carrying out plans: both paths agree, identity is exact, periodic windows join seamlessly.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "core/warp.hpp"
#include "warp/audio_analysis.hpp"
#include "warp/cycle.hpp"
#include "warp/planner.hpp"

using namespace warp;

namespace {

constexpr double kPi = 3.14159265358979323846;

Track sine_track(std::size_t n, double period, double rate = 1000.0) {
    Track t = make_track(1, n, rate);
    for (std::size_t i = 0; i < n; ++i) t.channels[0][i] = static_cast<float>(std::sin(2 * kPi * i / period));
    return t;
}

// The paper's Fig. 14 signal: two sines with periods 115 and 23 samples.
Track fig14_track(std::size_t n) {
    Track t = make_track(1, n, 1000.0);
    for (std::size_t i = 0; i < n; ++i)
        t.channels[0][i] =
            static_cast<float>(std::sin(2 * kPi * i / 115.0) + 0.5 * std::sin(2 * kPi * i / 23.0));
    return t;
}

// Two channels of white noise, the same for the same seed.
Track noise_track(std::size_t frames, double rate, unsigned seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<float> g;
    Track t = make_track(2, frames, rate);
    for (auto& ch : t.channels)
        for (float& v : ch) v = g(rng);
    return t;
}

double largest_step(const std::vector<float>& x) {
    double m = 0;
    for (std::size_t i = 1; i < x.size(); ++i) m = std::max(m, std::abs(double(x[i]) - double(x[i - 1])));
    return m;
}

Track stretch_fixed(const Track& in, std::size_t window, double factor) {
    AudioAnalysisParams params;
    params.fixed_window = window;
    const AudioAnalysis a = analyse_audio(in, params);
    const std::size_t m = static_cast<std::size_t>(std::llround(factor * in.frames()));
    const Plan plan = plan_warp(a.partition, a.cost, TimeMap::from_factor(factor, in.seconds()), in.rate, m);
    return apply_plan(in, plan);
}

}  // namespace

TEST_CASE("the identity plan returns the input bit for bit", "[warp]") {
    const Track in = noise_track(5000, 44100, 1);
    const Partition p = make_uniform_partition(5000, 300, 75);
    const Track out = apply_plan(in, make_identity_plan(p));
    REQUIRE(out.channels == in.channels);
}

TEST_CASE("a plan carried out releasing the input gives the same output and empties only unkept channels",
          "[warp]") {
    Track in = noise_track(20000, 8000, 3);
    in.channels.push_back(in.channels[0]);
    in.channels.push_back(in.channels[1]);
    const Partition p = make_uniform_partition(20000, 397, 120);
    const std::vector<double> cost(p.window_count(), 0.0);
    const Plan plan = plan_warp(p, cost, TimeMap::from_factor(1.7, 2.5), 8000, 34000);
    const Track expected = apply_plan(in, plan, BellShape::Smooth, 2);
    for (unsigned threads : {1u, 2u}) {
        Track consumed = in;
        const Track out = apply_plan(consumed, plan, BellShape::Smooth, threads, KeptChannels{{false, true}});
        REQUIRE(out.channels == expected.channels);
        REQUIRE(consumed.channel_count() == 4);
        CHECK(consumed.channels[0].empty());
        CHECK(consumed.channels[1] == in.channels[1]);  // kept
        CHECK(consumed.channels[2].empty());            // beyond `keep`: released
        CHECK(consumed.channels[3].empty());
    }
}

TEST_CASE("the fast path and the coefficient path agree on random plans", "[warp]") {
    const Track in = noise_track(20000, 8000, 2);
    const Partition p = make_uniform_partition(20000, 397, 120);
    std::mt19937 rng(2);
    std::vector<double> cost(p.window_count());
    for (double& c : cost) c = std::uniform_real_distribution<double>(0, 1.2)(rng);
    for (double r : {0.3, 0.77, 1.0, 1.6, 3.9}) {
        const std::size_t m = static_cast<std::size_t>(std::llround(r * 20000));
        const Plan plan = plan_warp(p, cost, TimeMap::from_factor(r, 2.5), 8000, m);
        const Track fast = apply_plan(in, plan);
        const Track slow = apply_plan_via_coefficients(in, plan);
        REQUIRE(fast.frames() == m);
        REQUIRE(slow.frames() == m);
        double err = 0;
        for (std::size_t c = 0; c < 2; ++c)
            for (std::size_t i = 0; i < m; ++i)
                err = std::max(err, double(std::abs(fast.channels[c][i] - slow.channels[c][i])));
        INFO("r = " << r);
        REQUIRE(err <= 1e-5);
    }
}

TEST_CASE("a sine whose period equals the window stretched x2 has no seam (paper Fig. 15)", "[warp]") {
    const Track in = sine_track(40 * 50, 50.0);
    const Track out = stretch_fixed(in, 50, 2.0);
    REQUIRE(out.frames() == 4000);
    REQUIRE(largest_step(out.channels[0]) <= 1.05 * largest_step(in.channels[0]));
}

TEST_CASE("the paper's Fig. 14 signal has a cycle of 115 and stretches seamlessly with WS = 115",
          "[warp][cycle]") {
    const Track in = fig14_track(115 * 20);
    CycleParams params;
    params.min_seconds = 0.010;
    params.max_seconds = 0.5;
    const Cycle cycle = detect_cycle(in.channels[0].data(), in.frames(), in.rate, params);
    REQUIRE(cycle.found);
    REQUIRE(cycle.frames == Approx(115).margin(1.0));
    const Track out = stretch_fixed(in, 115, 2.0);
    REQUIRE(out.frames() == 2 * in.frames());
    REQUIRE(largest_step(out.channels[0]) <= 1.05 * largest_step(in.channels[0]));
    // A window that is not a whole number of periods does leave seams: the test can fail.
    const Track bad = stretch_fixed(in, 100, 2.0);
    REQUIRE(largest_step(bad.channels[0]) > 1.05 * largest_step(in.channels[0]));
}

TEST_CASE("stereo channels share one plan and stay sample-aligned", "[warp]") {
    const std::size_t n = 44100;
    Track in = make_track(2, n, 44100);
    std::mt19937 rng(5);
    std::normal_distribution<float> g(0, 0.1f);
    for (std::size_t i = 0; i < n; ++i) {
        const double t = static_cast<double>(i);
        in.channels[0][i] = static_cast<float>(std::sin(2 * kPi * 220 * t / 44100)) + g(rng);
        in.channels[1][i] = i >= 13 ? in.channels[0][i - 13] : 0.0f;
    }
    const AudioAnalysis a = analyse_audio(in);
    const Plan plan = plan_warp(a.partition, a.cost, TimeMap::from_factor(1.5, 1.0), 44100, 66150);
    const Track out = apply_plan(in, plan);
    REQUIRE(out.channel_count() == 2);
    REQUIRE(out.frames() == 66150);
    // Cross-correlation of the two outputs peaks at the input's 13-sample delay.
    int best_lag = 0;
    double best = -1e300;
    for (int lag = -40; lag <= 40; ++lag) {
        double s = 0;
        for (std::size_t i = 100; i + 100 < out.frames(); ++i)
            s += out.channels[0][i] * out.channels[1][i + lag];
        if (s > best) {
            best = s;
            best_lag = lag;
        }
    }
    REQUIRE(best_lag == 13);
}

TEST_CASE("a window with a sub-sample offset reads the input between samples", "[warp]") {
    // A 3 kHz sine read 0.3 samples late: the band-limited read matches the analytic sine.
    const std::size_t n = 4000;
    const double f = 3000.0 / 44100.0;
    Track in = make_track(1, n, 44100);
    for (std::size_t i = 0; i < n; ++i) in.channels[0][i] = static_cast<float>(std::sin(2 * kPi * f * i));
    Plan plan;
    plan.input_frames = n;
    plan.windows = {{0, 1000}, {1000, 2000, 0.3}, {3000, 1000}};
    plan.radii = {0, 0, 0, 0};
    REQUIRE(check_plan(plan).empty());
    REQUIRE(plan.is_jump(1));
    const Track out = apply_plan(in, plan);
    double err = 0.0;
    for (std::size_t i = 1000; i < 3000; ++i)
        err = std::max(err, std::abs(out.channels[0][i] - std::sin(2 * kPi * f * (i + 0.3))));
    REQUIRE(err < 3e-4);  // -70 dB
    // Outside the shifted window the samples are copied bit for bit.
    for (std::size_t i : {0u, 999u, 3000u, 3999u}) REQUIRE(out.channels[0][i] == in.channels[0][i]);
    plan.windows[1].offset = 0.7;
    REQUIRE_FALSE(check_plan(plan).empty());
}

TEST_CASE("the fast path and the coefficient path agree on plans with sub-sample offsets", "[warp]") {
    const Track in = noise_track(20000, 8000, 8);
    const Partition p = make_uniform_partition(20000, 397, 120);
    std::mt19937 rng(8);
    std::vector<double> cost(p.window_count(), 0.2);
    PlannerParams params;
    params.jump_radius = 100;
    for (double r : {0.6, 1.7}) {
        const std::size_t m = static_cast<std::size_t>(std::llround(r * 20000));
        Plan plan = plan_warp(p, cost, TimeMap::from_factor(r, 2.5), 8000, m, params);
        std::uniform_real_distribution<double> u(-0.5, 0.5);
        for (std::size_t k = 1; k + 1 < plan.windows.size(); ++k) plan.windows[k].offset = u(rng);
        REQUIRE(check_plan(plan).empty());
        const Track fast = apply_plan(in, plan);
        const Track slow = apply_plan_via_coefficients(in, plan);
        REQUIRE(fast.frames() == m);
        double err = 0;
        for (std::size_t c = 0; c < 2; ++c)
            for (std::size_t i = 0; i < m; ++i)
                err = std::max(err, double(std::abs(fast.channels[c][i] - slow.channels[c][i])));
        INFO("r = " << r);
        REQUIRE(err <= 1e-4);
    }
}
