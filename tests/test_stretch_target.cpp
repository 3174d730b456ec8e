// warp::resolve_stretch_request: each way of asking for a length becomes one map and an exact
// frame count; requests outside the stream's range are refused with a message naming them.
#include <catch2/catch.hpp>

#include <string>

#include "warp/error.hpp"
#include "warp/stretch_target.hpp"

using namespace warp;

TEST_CASE("A factor, a duration and a length give their frame counts", "[stretch_target]") {
    StretchRequestSpec f;
    f.factor = 1.5;
    CHECK(resolve_stretch_request(f, 100, 10.0, 0.1, 20.0, "motion").output_frames == 150);
    StretchRequestSpec d;
    d.duration = 4.0;
    CHECK(resolve_stretch_request(d, 100, 10.0, 0.1, 20.0, "motion").output_frames == 40);
    StretchRequestSpec l;
    l.length = 77;
    const StretchTarget t = resolve_stretch_request(l, 100, 10.0, 0.1, 20.0, "motion");
    CHECK(t.output_frames == 77);
    CHECK(t.map.output_seconds() == Approx(7.7));
}

TEST_CASE("A time map is read by the caller's reader", "[stretch_target]") {
    StretchRequestSpec m;
    m.time_map = "map.csv";
    std::string asked;
    m.read_time_map = [&](const std::string& name, double input_seconds, double output_seconds) {
        asked = name;
        CHECK(output_seconds == 0.0);
        return TimeMap::from_durations(input_seconds, 2.0 * input_seconds);
    };
    CHECK(resolve_stretch_request(m, 100, 10.0, 0.1, 20.0, "motion").output_frames == 200);
    CHECK(asked == "map.csv");
}

TEST_CASE("Stretch requests outside the range or ambiguous are refused", "[stretch_target]") {
    StretchRequestSpec none;
    CHECK_THROWS_WITH(check_stretch_request(none), Catch::Contains("give exactly one of"));
    StretchRequestSpec both;
    both.factor = 2.0;
    both.length = 10;
    CHECK_THROWS_AS(check_stretch_request(both), Error);
    StretchRequestSpec far;
    far.factor = 30.0;
    CHECK_THROWS_WITH(resolve_stretch_request(far, 100, 10.0, 0.1, 20.0, "motion"),
                      Catch::Contains("the supported range for motion is 0.1 .. 20"));
    StretchRequestSpec tiny;
    tiny.duration = 0.01;
    CHECK_THROWS_WITH(resolve_stretch_request(tiny, 100, 10.0, 0.0001, 20.0, "audio"),
                      Catch::Contains("shorter than one frame"));
}
