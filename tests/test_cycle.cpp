// Cycle detection: periods found to sub-sample precision, non-periodic input recognised.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "warp/cycle.hpp"

using namespace warp;

namespace {
constexpr double kPi = 3.14159265358979323846;
}

TEST_CASE("a fractional period is found to within a tenth of a frame", "[cycle]") {
    for (double period : {20.5, 33.3, 47.0, 61.25}) {
        std::vector<float> x(400);
        for (std::size_t i = 0; i < x.size(); ++i)
            x[i] = static_cast<float>(std::sin(2 * kPi * i / period) +
                                      0.3 * std::sin(4 * kPi * i / period + 1.0));
        const Cycle c = detect_cycle(x.data(), x.size(), 30.0);
        INFO("period " << period);
        REQUIRE(c.found);
        REQUIRE(c.frames == Approx(period).margin(0.1 * period / 10 + 0.1));
        REQUIRE(c.seconds == Approx(c.frames / 30.0));
        REQUIRE(c.confidence > 0.8);
    }
}

TEST_CASE("the first period wins over its multiples", "[cycle]") {
    std::vector<float> x(600);
    for (std::size_t i = 0; i < x.size(); ++i) x[i] = static_cast<float>(std::sin(2 * kPi * i / 25.0));
    const Cycle c = detect_cycle(x.data(), x.size(), 100.0, CycleParams{0.1, 2.5, 0.4});
    REQUIRE(c.frames == Approx(25.0).margin(0.2));
}

TEST_CASE("noise and constants have no clear cycle", "[cycle]") {
    std::mt19937 rng(9);
    std::normal_distribution<float> g;
    std::vector<float> noise(500);
    for (float& v : noise) v = g(rng);
    REQUIRE_FALSE(detect_cycle(noise.data(), noise.size(), 30.0).found);
    std::vector<float> flat(500, 3.0f);
    REQUIRE_FALSE(detect_cycle(flat.data(), flat.size(), 30.0).found);
    REQUIRE_FALSE(detect_cycle(flat.data(), 2, 30.0).found);
}

TEST_CASE("a group takes the largest cycle of its members", "[cycle]") {
    Track t = make_track(2, 600, 30.0);
    for (std::size_t i = 0; i < 600; ++i) {
        t.channels[0][i] = static_cast<float>(std::sin(2 * kPi * i / 33.0));
        t.channels[1][i] = static_cast<float>(std::sin(2 * kPi * i / 16.5));
    }
    const Cycle g = detect_group_cycle(t, {0, 1}, CycleParams{0.25, 2.5, 0.4});
    REQUIRE(g.found);
    REQUIRE(g.frames == Approx(33.0).margin(0.3));
}

TEST_CASE("a long clip's cycle from excerpts: the period, the confidence, and a cadence that changes",
          "[cycle]") {
    // 60,000 frames at 30 fps (over half an hour) are analysed from four excerpts; 7,000 frames
    // are analysed whole. A walk-like curve: fundamental, a harmonic, jitter.
    std::mt19937 rng(9);
    std::normal_distribution<double> jitter(0.0, 0.05);
    const auto walk = [&](double period) {
        std::vector<float> x(60000);
        for (std::size_t i = 0; i < x.size(); ++i)
            x[i] = static_cast<float>(std::sin(2 * kPi * i / period) +
                                      0.3 * std::sin(4 * kPi * i / period + 1.0) + jitter(rng));
        return x;
    };
    const std::vector<float> x = walk(32.4);
    const Cycle c = detect_cycle(x.data(), x.size(), 30.0);
    REQUIRE(c.found);
    CHECK(c.frames == Approx(32.4).margin(0.1));
    CHECK(c.confidence > 0.9);
    CHECK(c.seconds == Approx(c.frames / 30.0));
    // Against the whole-clip analysis of a shorter piece (an integer period, so that neither
    // prefers a multiple for landing closer to a whole lag).
    const std::vector<float> y = walk(32.0);
    const Cycle from_excerpts = detect_cycle(y.data(), y.size(), 30.0);
    const Cycle whole = detect_cycle(y.data(), 7000, 30.0);
    REQUIRE(from_excerpts.found);
    REQUIRE(whole.found);
    CHECK(from_excerpts.frames == Approx(whole.frames).margin(0.05));
    CHECK(from_excerpts.confidence == Approx(whole.confidence).margin(0.02));

    // A cadence that changes along the clip, 30 frames for the first half and 36 after: the
    // excerpts come from both halves, so the clip's cycle lies between the two, as the
    // whole-clip estimate does, and each half alone gives its own.
    std::vector<float> z(60000);
    double phase = 0.0;
    for (std::size_t i = 0; i < z.size(); ++i) {
        phase += 2 * kPi / (i < z.size() / 2 ? 30.0 : 36.0);
        z[i] = static_cast<float>(std::sin(phase) + jitter(rng));
    }
    const Cycle changing = detect_cycle(z.data(), z.size(), 30.0);
    CHECK(changing.frames > 29.5);
    CHECK(changing.frames < 36.5);
    CHECK(detect_cycle(z.data(), z.size() / 2, 30.0).frames == Approx(30.0).margin(0.2));
    CHECK(detect_cycle(z.data() + z.size() / 2, z.size() / 2, 30.0).frames == Approx(36.0).margin(0.2));

    // Noise stays noise and a constant stays constant however long.
    std::vector<float> noise(60000);
    for (float& v : noise) v = static_cast<float>(jitter(rng));
    CHECK_FALSE(detect_cycle(noise.data(), noise.size(), 30.0).found);
    const std::vector<float> flat(60000, 2.5f);
    CHECK_FALSE(detect_cycle(flat.data(), flat.size(), 30.0).found);
}

namespace {

// Two curves of a gait whose cycle is `period` frames, `frames` long, with a start-to-end
// drift of `residue` (the second pass over the cycle is not quite the first).
Track one_cycle_clip(std::size_t frames, double period, double residue) {
    Track t = make_track(2, frames, 100.0);
    for (std::size_t i = 0; i < frames; ++i) {
        const double ph = 2 * kPi * static_cast<double>(i) / period;
        const double drift = residue * static_cast<double>(i) / static_cast<double>(frames);
        t.channels[0][i] = static_cast<float>(std::sin(ph) + 0.4 * std::sin(2 * ph + 0.5) + drift);
        t.channels[1][i] = static_cast<float>(0.7 * std::cos(ph - 0.3) + drift);
    }
    return t;
}

}  // namespace

TEST_CASE("a clip of about one cycle finds it where the pose and its velocity come back", "[cycle]") {
    // 100 frames of a 96.5-frame cycle (a lab clip of one gait cycle): beyond the reach of the
    // autocorrelation, which needs two cycles.
    const Track t = one_cycle_clip(100, 96.5, 0.05);
    REQUIRE_FALSE(detect_cycle(t.channels[0].data(), t.frames(), t.rate).found);
    const Cycle c = detect_closing_cycle(t, {0, 1}, {1.0, 1.0}, CycleParams{0.25, 2.5, 0.5});
    REQUIRE(c.found);
    CHECK(c.closing);
    CHECK(c.frames == Approx(96.5).margin(1.0));
    CHECK(c.seconds == Approx(c.frames / 100.0));
    CHECK(c.confidence > 0.8);
}

TEST_CASE("a clip that only starts and ends in the same still pose has no closing cycle", "[cycle]") {
    // Rest, one swing that does not recur, rest: the ends match in pose and in (zero) velocity
    // only by standing still, and a still pose never comes back "with its motion".
    Track t = make_track(2, 100, 100.0);
    for (std::size_t i = 0; i < 100; ++i) {
        const double u = std::clamp((static_cast<double>(i) - 10.0) / 80.0, 0.0, 1.0);
        t.channels[0][i] = static_cast<float>(std::sin(kPi * u));
        t.channels[1][i] = static_cast<float>(0.5 * std::sin(2 * kPi * u));
    }
    CHECK_FALSE(detect_closing_cycle(t, {0, 1}, {1.0, 1.0}, CycleParams{0.25, 2.5, 0.5}).found);
    // A clip that holds two of the longest cycles searched leaves nothing beyond the
    // autocorrelation's reach.
    const Track longer = one_cycle_clip(600, 96.5, 0.0);
    CHECK_FALSE(detect_closing_cycle(longer, {0, 1}, {1.0, 1.0}, CycleParams{0.25, 2.5, 0.5}).found);
}
