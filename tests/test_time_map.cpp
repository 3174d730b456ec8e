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
