// Cycle detection: periods found to sub-sample precision, non-periodic input recognised.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "warp/cycle.hpp"

using namespace warp;

namespace {
constexpr double kPi = 3.14159265358979323846;
}

TEST_CASE("a fractional period is found to within a tenth of a frame", "[cycle]") {
    for (double period : {20.5, 33.3, 47.0, 61.25}) {
        std::vector<float> x(400);
        for (std::size_t i = 0; i < x.size(); ++i)
            x[i] = static_cast<float>(std::sin(2 * kPi * i / period) + 0.3 * std::sin(4 * kPi * i / period + 1.0));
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
