// Markers -> TimeMap: events land where asked, ends pinned; bad markers named by line.
#include <catch2/catch.hpp>

#include <fstream>

#include "av/error.hpp"
#include "av/markers_csv.hpp"
#include "media_fixtures.hpp"
#include "warp/error.hpp"
#include "warp/markers.hpp"

using warp::Marker;

TEST_CASE("Markers map each event onto its reference time, ends pinned", "[markers]") {
    const warp::TimeMap m = warp::time_map_from_markers({{1.0, 1.5, 2}, {3.0, 3.2, 3}}, 4.0, 5.0);
    CHECK(m.output_of_input(0.0) == 0.0);
    CHECK(m.output_of_input(1.0) == Approx(1.5));
    CHECK(m.output_of_input(3.0) == Approx(3.2));
    CHECK(m.output_of_input(4.0) == Approx(5.0));
    CHECK(m.output_of_input(2.0) == Approx(2.35));
}

TEST_CASE("Markers at the pinned start and end are accepted", "[markers]") {
    const warp::TimeMap m = warp::time_map_from_markers({{0, 0, 1}, {2, 3, 2}, {4, 5, 3}}, 4.0, 5.0);
    CHECK(m.points().size() == 3);
}

TEST_CASE("Bad markers are rejected naming the line", "[markers]") {
    CHECK_THROWS_WITH(warp::time_map_from_markers({{2, 2, 4}, {1, 3, 7}}, 4, 4),
                      Catch::StartsWith("line 7:") && Catch::Contains("out of order"));
    CHECK_THROWS_WITH(warp::time_map_from_markers({{5, 2, 3}}, 4, 4),
                      Catch::StartsWith("line 3:") && Catch::Contains("past the end of the input"));
    CHECK_THROWS_WITH(warp::time_map_from_markers({{2, 4.5, 3}}, 4, 4),
                      Catch::StartsWith("line 3:") && Catch::Contains("past the end of the reference"));
    CHECK_THROWS_WITH(warp::time_map_from_markers({{1, 1, 2}, {1.01, 2, 3}}, 4, 4),
                      Catch::StartsWith("line 3:") && Catch::Contains("too close to line 2"));
    CHECK_THROWS_WITH(warp::time_map_from_markers({{0, 1, 2}}, 4, 4), Catch::Contains("start"));
    CHECK_THROWS_WITH(warp::time_map_from_markers({{-1, 1, 5}}, 4, 4), Catch::StartsWith("line 5:"));
    // Without a line number the marker's position is named.
    CHECK_THROWS_WITH(warp::time_map_from_markers({{2, 2}, {1, 3}}, 4, 4), Catch::StartsWith("marker 2:"));
}

TEST_CASE("Marker files keep line numbers in errors", "[markers]") {
    media_fixtures::TempDir dir;
    const std::string path = dir.file("markers.csv");
    std::ofstream(path) << "# made by hand\nin_s,ref_s\n1.0,1.2\n\n0.5,2.0\n";
    const auto markers = av::read_markers_csv(path);
    REQUIRE(markers.size() == 2);
    CHECK(markers[0].line == 3);
    CHECK(markers[1].line == 5);
    CHECK_THROWS_WITH(av::read_marker_time_map(path, 4, 4), Catch::StartsWith(path + ":5:"));
    std::ofstream(path) << "1,1\n2;x\n";
    CHECK_THROWS_WITH(av::read_markers_csv(path), Catch::StartsWith(path + ":2:"));
    std::ofstream(path) << "# nothing\n";
    CHECK_THROWS_WITH(av::read_markers_csv(path), Catch::Contains("no markers"));
}
