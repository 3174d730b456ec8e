// TimeMap construction, evaluation and its error paths.
#include <catch2/catch.hpp>

#include <cmath>

#include "warp/error.hpp"
#include "warp/time_map.hpp"

using namespace warp;

TEST_CASE("a factor maps the input linearly onto factor x its duration", "[time_map]") {
    const TimeMap m = TimeMap::from_factor(1.5, 2.0);
    REQUIRE(m.output_seconds() == Approx(3.0));
    REQUIRE(m.output_of_input(1.0) == Approx(1.5));
    REQUIRE(m.input_of_output(1.5) == Approx(1.0));
    REQUIRE(m.min_rate() == Approx(1.5));
}

TEST_CASE("pairs give a piecewise-linear map, (0,0) added, the tail at rate 1", "[time_map]") {
    const TimeMap m = TimeMap::from_points({{1.0, 2.0}, {2.0, 2.5}}, 3.0);
    REQUIRE(m.points().size() == 4);
    REQUIRE(m.output_of_input(0.5) == Approx(1.0));
    REQUIRE(m.output_of_input(1.5) == Approx(2.25));
    REQUIRE(m.output_seconds() == Approx(3.5));
    REQUIRE(m.max_rate() == Approx(2.0));
    REQUIRE(m.min_rate() == Approx(0.5));
    const TimeMap with_end = TimeMap::from_points({{1.0, 2.0}}, 3.0, 6.0);
    REQUIRE(with_end.output_seconds() == Approx(6.0));
    REQUIRE(with_end.output_of_input(2.0) == Approx(4.0));
}

TEST_CASE("the inverse map exchanges input and output", "[time_map]") {
    const TimeMap m = TimeMap::from_points({{1.0, 2.0}, {2.0, 2.5}}, 3.0);
    const TimeMap inv = m.inverse();
    for (double t = 0; t <= 3.0; t += 0.25) REQUIRE(inv.output_of_input(m.output_of_input(t)) == Approx(t));
}

TEST_CASE("bad maps are errors naming the pair", "[time_map]") {
    REQUIRE_THROWS_AS(TimeMap::from_points({}, 1.0), Error);
    REQUIRE_THROWS_WITH(TimeMap::from_points({{0.5, 1.0}, {0.4, 2.0}}, 1.0), Catch::Contains("pair 2"));
    REQUIRE_THROWS_WITH(TimeMap::from_points({{0.5, 1.0}, {0.6, 0.9}}, 1.0), Catch::Contains("backwards"));
    REQUIRE_THROWS_WITH(TimeMap::from_points({{5.0, 1.0}}, 1.0), Catch::Contains("past the end"));
    REQUIRE_THROWS_AS(TimeMap::from_points({{NAN, 1.0}}, 1.0), Error);
    // A subnormal first step: finite numbers, but an infinite local rate.
    REQUIRE_THROWS_WITH(TimeMap::from_points({{4.9e-324, 0.5}}, 1.0), Catch::Contains("infinite local rate"));
    REQUIRE_THROWS_WITH(TimeMap::from_points({{0.5, 4.9e-324}}, 1.0), Catch::Contains("infinite local rate"));
    REQUIRE_THROWS_AS(TimeMap::from_factor(0.0, 1.0), Error);
    REQUIRE_THROWS_AS(TimeMap::from_factor(-1.0, 1.0), Error);
    REQUIRE_THROWS_AS(TimeMap::from_factor(NAN, 1.0), Error);
    REQUIRE_THROWS_AS(TimeMap::from_durations(1.0, 0.0), Error);
    REQUIRE_THROWS_AS(TimeMap::from_durations(0.0, 1.0), Error);
}

TEST_CASE("a lead on an axis cuts the input's start or holds its first instant", "[time_map]") {
    // (0.5, 0): the input's first half second is cut, output 0 shows input 0.5.
    const TimeMap cut = TimeMap::from_points_with_lead({{0.5, 0.0}, {1.5, 1.0}}, 3.0, 2.5);
    CHECK(cut.input_of_output(0.0) == Approx(0.5));
    CHECK(cut.input_of_output(0.5) == Approx(1.0));
    CHECK(cut.output_of_input(1.5) == Approx(1.0));
    CHECK(cut.output_seconds() == Approx(2.5));
    CHECK(cut.inverse().output_of_input(0.0) == Approx(0.5));
    // (0, 0.4): the output's first 0.4 s hold the input's first instant.
    const TimeMap hold = TimeMap::from_points_with_lead({{0.0, 0.4}, {1.0, 1.4}}, 2.0);
    CHECK(hold.input_of_output(0.2) == Approx(0.0));
    CHECK(hold.input_of_output(0.9) == Approx(0.5));
    CHECK(hold.output_seconds() == Approx(2.4));
    // A lead in neither axis is an ordinary first pair; a lead past the next pair is an error.
    CHECK(TimeMap::from_points_with_lead({{0.0, 0.0}, {1.0, 2.0}}, 2.0).points().size() == 3);
    CHECK_THROWS_AS(TimeMap::from_points_with_lead({{1.5, 0.0}, {1.0, 1.0}}, 2.0), Error);
    // from_points itself still refuses a first pair on an axis.
    CHECK_THROWS_AS(TimeMap::from_points({{0.5, 0.0}, {1.5, 1.0}}, 3.0), Error);
}
