#include <catch2/catch.hpp>

#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "av/error.hpp"
#include "av/text_file.hpp"
#include "av/time_map_file.hpp"
#include "temp_dir.hpp"

using tfwarp_test::TempDir;

namespace {

std::string write(const TempDir& dir, const std::string& name, const std::string& text) {
    const std::string path = dir.file(name);
    std::ofstream(path, std::ios::binary) << text;
    return path;
}

}  // namespace

TEST_CASE("time map CSV accepts a header, comments, blank lines and any line ending", "[time_map_file]") {
    TempDir dir;
    for (const std::string eol : {"\n", "\r\n", "\r"}) {
        const std::string text = "# made by hand" + eol + "input_s,output_s" + eol + eol + "0,0" + eol +
                                 "  1.5 , 2.25  # the middle" + eol + eol + "3;4.5" + eol + "3.5\t5e0";
        const auto points = av::read_time_points_csv(write(dir, "map.csv", "\xEF\xBB\xBF" + text));
        REQUIRE(points.size() == 4);
        CHECK(points[1].input_seconds == 1.5);
        CHECK(points[1].output_seconds == 2.25);
        CHECK(points[2].input_seconds == 3.0);
        CHECK(points[2].output_seconds == 4.5);
        CHECK(points[3].output_seconds == 5.0);
    }
}

TEST_CASE("time map CSV without a header starts at the first pair", "[time_map_file]") {
    TempDir dir;
    const auto points = av::read_time_points_csv(write(dir, "m.csv", "0.5,1\n1 2\n"));
    REQUIRE(points.size() == 2);
    CHECK(points[0].input_seconds == 0.5);
    CHECK(points[1].output_seconds == 2.0);
}

TEST_CASE("time map CSV names file and line of a value that is not a number", "[time_map_file]") {
    TempDir dir;
    const std::string path = write(dir, "bad.csv", "input_s,output_s\n0,0\n\n1,abc\n");
    CHECK_THROWS_AS(av::read_time_points_csv(path), av::Error);
    CHECK_THROWS_WITH(av::read_time_points_csv(path), Catch::StartsWith(path + ":4: "));

    // Only the first line may be a header.
    const std::string two_headers = write(dir, "h.csv", "a,b\nc,d\n");
    CHECK_THROWS_WITH(av::read_time_points_csv(two_headers), Catch::StartsWith(two_headers + ":2: "));
    const std::string extra = write(dir, "x.csv", "0,0\n1,2,3\n");
    CHECK_THROWS_WITH(av::read_time_points_csv(extra), Catch::StartsWith(extra + ":2: "));
    const std::string nan = write(dir, "n.csv", "0,0\n1,nan\n");
    CHECK_THROWS_WITH(av::read_time_points_csv(nan), Catch::StartsWith(nan + ":2: "));
    const std::string inf = write(dir, "i.csv", "0,0\ninf,1\n");
    CHECK_THROWS_WITH(av::read_time_points_csv(inf), Catch::StartsWith(inf + ":2: "));
    const std::string half = write(dir, "half.csv", "0,0\n1,\n");
    CHECK_THROWS_WITH(av::read_time_points_csv(half), Catch::StartsWith(half + ":2: "));
}

TEST_CASE("time map files without pairs, or missing, are errors naming the file", "[time_map_file]") {
    TempDir dir;
    const std::string empty = write(dir, "empty.csv", "");
    CHECK_THROWS_WITH(av::read_time_points_csv(empty), Catch::StartsWith(empty + ": "));
    const std::string only_header = write(dir, "hdr.csv", "input_s,output_s\n# nothing\n");
    CHECK_THROWS_WITH(av::read_time_points_csv(only_header), Catch::StartsWith(only_header + ": "));
    const std::string missing = dir.file("missing.csv");
    CHECK_THROWS_WITH(av::read_time_points(missing), Catch::StartsWith(missing + ": no such file"));
}

TEST_CASE("read_time_map reports a non-monotone map with the file's name", "[time_map_file]") {
    TempDir dir;
    const std::string path = write(dir, "back.csv", "0,0\n2,2\n1,3\n");
    CHECK_THROWS_AS(av::read_time_map(path, 4.0), av::Error);
    CHECK_THROWS_WITH(av::read_time_map(path, 4.0), Catch::StartsWith(path + ": "));

    const std::string good = write(dir, "good.csv", "0,0\n1,2\n");
    const warp::TimeMap map = av::read_time_map(good, 2.0);
    CHECK(map.input_seconds() == Approx(2.0));
    CHECK(map.output_of_input(1.0) == Approx(2.0));
}

TEST_CASE("time maps written as CSV and JSON read back exactly", "[time_map_file]") {
    TempDir dir;
    const warp::TimeMap map =
        warp::TimeMap::from_points({{0.1, 0.3}, {1.0 / 3.0, 0.7}, {2.0, 2.0 + 1e-9}}, 2.5, 4.0);
    for (const std::string name : {"map.csv", "map.json"}) {
        const std::string path = dir.file(name);
        av::write_time_map(path, map);
        const auto points = av::read_time_points(path);
        REQUIRE(points.size() == map.points().size());
        for (std::size_t i = 0; i < points.size(); ++i) {
            CHECK(points[i].input_seconds == map.points()[i].input_seconds);
            CHECK(points[i].output_seconds == map.points()[i].output_seconds);
        }
    }
    const auto doc = nlohmann::json::parse(av::read_text_file(dir.file("map.json")));
    CHECK(doc["format"] == "tfwarp-timemap");
    CHECK(doc["points"].is_array());
    CHECK(doc["output_seconds"].get<double>() == Approx(4.0));
    CHECK(dir.temp_leftovers().empty());
}

TEST_CASE("time map JSON errors name the file, and the line of a syntax error", "[time_map_file]") {
    TempDir dir;
    const std::string broken = write(dir, "broken.json", "{\n\"points\": [[0, 0],\n[1, ]]}\n");
    CHECK_THROWS_WITH(av::read_time_points(broken), Catch::StartsWith(broken + ":3: "));
    const std::string no_points = write(dir, "np.json", "{\"pts\": []}");
    CHECK_THROWS_WITH(av::read_time_points(no_points), Catch::StartsWith(no_points + ": "));
    const std::string bad_pair = write(dir, "bp.json", "{\"points\": [[0, 0], [1, \"x\"]]}");
    CHECK_THROWS_WITH(av::read_time_points(bad_pair), Catch::Contains("point 2"));
    const std::string good = write(dir, "g.json", "{\"points\": [[0, 0], [1.5, 3]]}");
    const auto points = av::read_time_points(good);
    REQUIRE(points.size() == 2);
    CHECK(points[1].output_seconds == 3.0);
}

TEST_CASE("the in-memory parsers read what the file readers read and name the given name",
          "[time_map_file]") {
    const auto csv = av::parse_time_points_csv("input_s,output_s\r\n0,0\r\n1.5,2.25\r\n", "m.csv");
    REQUIRE(csv.size() == 2);
    CHECK(csv[1].input_seconds == 1.5);
    CHECK(csv[1].output_seconds == 2.25);
    const auto json = av::parse_time_points_json("{\"points\": [[0, 0], [1.5, 2.25]]}", "m.json");
    REQUIRE(json.size() == 2);
    CHECK(json[1].output_seconds == 2.25);
    CHECK_THROWS_WITH(av::parse_time_points_csv("0,0\n1,x\n", "m.csv"), Catch::StartsWith("m.csv:2:"));
    CHECK_THROWS_WITH(av::parse_time_points_json("{\"points\": [[0, 1e999]]}", "m.json"),
                      Catch::StartsWith("m.json: invalid JSON"));
    // Not NUL-terminated: a view into a larger buffer ends where it says.
    const std::string buffer = "0,0\n1,2\n3,x";
    CHECK(av::parse_time_points_csv(std::string_view(buffer).substr(0, 8), "m.csv").size() == 2);
}
