// Inputs the fuzzers (fuzz/) found, kept as bytes so each stays fixed after the fix.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <string_view>

#include "av/error.hpp"
#include "av/time_map_file.hpp"
#include "warp/error.hpp"
#include "warp/time_map.hpp"

TEST_CASE("fuzz_time_map: a subnormal input time is refused by the engine as an infinite rate",
          "[fuzz_regression]") {
    // crash-b6e5d3bd: "93E-323,39\r" — 39 s of output from 9.3e-322 s of input.
    const std::string_view bytes("93E-323,39\r", 11);
    const auto points = av::parse_time_points_csv(bytes, "fuzz.csv");
    REQUIRE(points.size() == 1);
    REQUIRE_THROWS_WITH(warp::TimeMap::from_points(points, points.back().input_seconds),
                        Catch::Contains("infinite local rate"));
}
