// Inputs the fuzzers (fuzz/) found, kept as bytes so each stays fixed after the fix.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <string_view>

#include "av/error.hpp"
#include "av/time_map_csv.hpp"
#include "warp/error.hpp"
#include "warp/time_map.hpp"

TEST_CASE("fuzz_time_map: a subnormal input time gives an infinite rate, never NaN, and lookups "
          "stay inside the map", "[fuzz_regression]") {
    // crash-b6e5d3bd: "93E-323,39\r" — 39 s of output from 9.3e-322 s of input.
    const std::string_view bytes("93E-323,39\r", 11);
    const auto points = av::parse_time_points_csv(bytes, "fuzz.csv");
    REQUIRE(points.size() == 1);
    const warp::TimeMap map = warp::TimeMap::from_points(points, points.back().input_seconds);
    CHECK_FALSE(std::isnan(map.min_rate()));
    CHECK_FALSE(std::isnan(map.max_rate()));
    CHECK(map.max_rate() > 4.0);  // so every command's rate check refuses it
    for (int k = 0; k <= 8; ++k) {
        const double in = map.input_of_output(map.output_seconds() * k / 8.0);
        CHECK(std::isfinite(in));
        CHECK(in >= 0.0);
        CHECK(in <= map.input_seconds());
    }
}
