// CSV parameter tracks: header of names, one row per frame, a time column or a caller's rate;
// round trips exactly; every malformed input names its line.
#include "av/error.hpp"
#include "av/motion_csv.hpp"
#include "media_fixtures.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

namespace {

std::string csv_error_of(const std::string& text, double rate = 0) {
    try {
        av::parse_motion_csv(text, "mouth.csv", rate);
    } catch (const av::Error& e) {
        return e.what();
    }
    return "";
}

const char* const kTrack =
    "time,mouth_open,viseme AA\n"  // 1
    "0,0.1,0\n"                    // 2
    "0.04,0.25,0.5\n"              // 3
    "0.08,0.5,1\n"                 // 4
    "0.12,0.2,0.75\n";             // 5

}  // namespace

TEST_CASE("CSV track with a time column: names, rate and columns", "[motion_csv]") {
    const av::CurveTable t = av::parse_motion_csv(kTrack, "mouth.csv");
    CHECK(t.had_time_column);
    REQUIRE(t.names == std::vector<std::string>{"mouth_open", "viseme AA"});
    CHECK(t.rate == Approx(25.0).epsilon(1e-12));
    CHECK(t.start_time == 0.0);
    REQUIRE(t.frames() == 4);
    CHECK(t.columns[0] == std::vector<double>{0.1, 0.25, 0.5, 0.2});
    CHECK(t.columns[1] == std::vector<double>{0, 0.5, 1, 0.75});
}

TEST_CASE("CSV track without a time column takes the caller's rate, or says it needs one", "[motion_csv]") {
    const std::string text = "jaw,lips\n1,2\n3,4\n";
    const av::CurveTable t = av::parse_motion_csv(text, "a.csv", 30);
    CHECK_FALSE(t.had_time_column);
    CHECK(t.rate == 30);
    CHECK(t.columns[1] == std::vector<double>{2, 4});
    CHECK_THAT(csv_error_of(text), Catch::Contains("mouth.csv:1:") && Catch::Contains("rate"));
    CHECK_THROWS_AS(av::parse_motion_csv(text, "a.csv", -1), av::Error);
    CHECK_THROWS_AS(av::parse_motion_csv(text, "a.csv", std::nan("")), av::Error);
}

TEST_CASE("CSV text as tools write it: semicolons, tabs, quotes, BOM, CRLF, comments, blank lines",
          "[motion_csv]") {
    const av::CurveTable ref = av::parse_motion_csv(kTrack, "mouth.csv");
    const auto same = [&](const std::string& text) {
        const av::CurveTable t = av::parse_motion_csv(text, "x.csv");
        CHECK(t.names == ref.names);
        CHECK(t.columns == ref.columns);
        CHECK(t.rate == ref.rate);
    };
    same("\xEF\xBB\xBFtime;mouth_open;viseme AA\r\n0;0.1;0\r\n0.04;0.25;0.5\r\n0.08;0.5;1\r\n0.12;0.2;0.75");
    same(
        "# exported by a face tracker\n\nTime\tmouth_open\tviseme "
        "AA\n0\t0.1\t0\n\n0.04\t0.25\t.5\r0.08\t0.5\t1\n0.12\t0.2\t0.75\n");
    same(
        "\"time\", \"mouth_open\" ,\"viseme AA\"\n0, 0.1 ,0\n0.04,\"0.25\",0.5\n0.08,0.5,1\n0.12,0.2,0.75\n");
    // times printed with few decimals jitter around the true step
    const av::CurveTable j = av::parse_motion_csv("time,a\n0,1\n0.033,2\n0.067,3\n0.1,4\n", "j.csv");
    CHECK(j.rate == Approx(30.0));
}

TEST_CASE("CSV track round trip keeps names, rate, start time and values", "[motion_csv]") {
    av::CurveTable t;
    t.names = {"mouth_open", "a,b", "quote\"d", "#first?", " padded "};
    t.rate = 29.97;
    t.start_time = 1.25;
    t.had_time_column = true;
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1, 1);
    t.columns.assign(t.names.size(), std::vector<double>(200));
    for (auto& c : t.columns)
        for (double& v : c) v = u(rng);
    media_fixtures::TempDir tmp;
    av::write_motion_csv(tmp.file("t.csv"), t);
    const av::CurveTable r = av::read_motion_csv(tmp.file("t.csv"));
    CHECK(r.names == t.names);
    CHECK(r.columns == t.columns);
    CHECK(r.had_time_column);
    CHECK(r.rate == Approx(t.rate).epsilon(1e-9));
    CHECK(r.start_time == t.start_time);

    SECTION("without a time column the rate comes from the caller again") {
        t.had_time_column = false;
        t.names = {"x"};
        t.columns = {{1, 2, 3}};
        const av::CurveTable s = av::parse_motion_csv(av::format_motion_csv(t), "s.csv", 29.97);
        CHECK(s.columns == t.columns);
        CHECK_FALSE(s.had_time_column);
    }
    SECTION("inconsistent tables are refused") {
        av::CurveTable bad = t;
        bad.columns[1].pop_back();
        CHECK_THROWS_AS(av::format_motion_csv(bad), av::Error);
        bad = t;
        bad.columns[0][3] = INFINITY;
        CHECK_THROWS_AS(av::format_motion_csv(bad), av::Error);
        bad = t;
        bad.names[0] = "time";
        CHECK_THROWS_AS(av::format_motion_csv(bad), av::Error);
        bad = t;
        bad.rate = 0;
        CHECK_THROWS_AS(av::write_motion_csv(tmp.file("t.csv"), bad), av::Error);
        CHECK(av::read_motion_csv(tmp.file("t.csv")).columns == t.columns);  // previous file intact
    }
}

TEST_CASE("malformed CSV tracks give av::Error naming the file and the right line", "[motion_csv][robust]") {
    CHECK(csv_error_of(kTrack).empty());
    CHECK_THAT(csv_error_of(""), Catch::Contains("mouth.csv:1:") && Catch::Contains("empty"));
    CHECK_THAT(csv_error_of("time,a\n"), Catch::Contains("no data rows"));
    CHECK_THAT(csv_error_of("time,a\n0,1\n"), Catch::Contains("mouth.csv:2:") && Catch::Contains("rate"));
    CHECK(csv_error_of("time,a\n0,1\n", 30).empty());
    CHECK_THAT(csv_error_of("time\n0\n0.1\n"),
               Catch::Contains("mouth.csv:1:") && Catch::Contains("no curve"));
    CHECK_THAT(csv_error_of("time,a,a\n0,1,2\n"),
               Catch::Contains("mouth.csv:1:") && Catch::Contains("duplicate"));
    CHECK_THAT(csv_error_of("time,,b\n0,1,2\n"),
               Catch::Contains("mouth.csv:1:") && Catch::Contains("no name"));
    CHECK_THAT(csv_error_of("time,T IME,time\n"), Catch::Contains("mouth.csv:1:"));
    CHECK_THAT(csv_error_of("time,a\n0,1\n0.1,2,3\n"),
               Catch::Contains("mouth.csv:3:") && Catch::Contains("3 fields"));
    CHECK_THAT(csv_error_of("time,a\n0,1\n0.1\n"), Catch::Contains("mouth.csv:3:"));
    CHECK_THAT(csv_error_of("time,a\n0,1\n0.1,\n"),
               Catch::Contains("mouth.csv:3:") && Catch::Contains("empty value"));
    CHECK_THAT(csv_error_of("time,a\n0,1\n0.1,NaN\n"),
               Catch::Contains("mouth.csv:3:") && Catch::Contains("finite"));
    CHECK_THAT(csv_error_of("time,a\n0,inf\n0.1,1\n"), Catch::Contains("mouth.csv:2:"));
    CHECK_THAT(csv_error_of("time,a\n0,1\n0.1,abc\n"),
               Catch::Contains("mouth.csv:3:") && Catch::Contains("'abc'"));
    CHECK_THAT(csv_error_of("time,a\n0,1\n0.1,2\n0.1,3\n"),
               Catch::Contains("mouth.csv:4:") && Catch::Contains("increase"));
    CHECK_THAT(csv_error_of("time,a\n0,1\n0.1,2\n0.05,3\n"), Catch::Contains("mouth.csv:4:"));
    CHECK_THAT(csv_error_of("time,a\n0,1\n0.1,2\n0.4,3\n0.5,4\n"),
               Catch::Contains("mouth.csv:4:") && Catch::Contains("uneven"));
    CHECK_THAT(csv_error_of("time,\"a\n0,1\n"), Catch::Contains("mouth.csv:1:") && Catch::Contains("quote"));
    CHECK_THAT(csv_error_of("time,\"a\"x\n0,1\n"), Catch::Contains("mouth.csv:1:"));
    CHECK_THAT(csv_error_of("# only a comment\n\n\ntime,a\n0,1\n0.1,2\nx,3\n"),
               Catch::Contains("mouth.csv:7:"));
    CHECK_THAT(csv_error_of("time,a\r\n0,1\r\n0.1,2\r\n0.2,oops\r\n"), Catch::Contains("mouth.csv:4:"));
}

TEST_CASE("the time column and the caller's rate disagreeing is a warning; the time column wins",
          "[motion_csv]") {
    std::vector<std::string> warnings;
    const av::CurveTable t = av::parse_motion_csv(kTrack, "mouth.csv", 30, &warnings);
    CHECK(t.rate == Approx(25.0));
    REQUIRE(warnings.size() == 1);
    CHECK_THAT(warnings[0], Catch::Contains("mouth.csv:1:"));
    warnings.clear();
    av::parse_motion_csv(kTrack, "mouth.csv", 25, &warnings);
    CHECK(warnings.empty());
}

TEST_CASE("CSV parser never fails other than with av::Error on mutated text", "[motion_csv][robust]") {
    const std::string base = kTrack;
    std::mt19937 rng(99);
    const char alphabet[] = ",;\t\n\r\"#0123456789.-+eEtimenaf ";
    for (int trial = 0; trial < 3000; ++trial) {
        std::string t = base;
        for (int e = 0, n = 1 + static_cast<int>(rng() % 4); e < n; ++e) {
            const std::size_t at = rng() % (t.size() + 1);
            if (rng() % 2 && at < t.size())
                t.erase(at, 1 + rng() % 5);
            else
                t.insert(at, 1, alphabet[rng() % (sizeof alphabet - 1)]);
        }
        try {
            const av::CurveTable c = av::parse_motion_csv(t, "fuzz.csv", rng() % 2 ? 30.0 : 0.0);
            for (const auto& col : c.columns) CHECK(col.size() == c.frames());
            const av::CurveTable again = av::parse_motion_csv(av::format_motion_csv(c), "again.csv", c.rate);
            CHECK(again.columns == c.columns);
            CHECK(again.names == c.names);
        } catch (const av::Error& e) {
            CHECK_THAT(e.what(), Catch::StartsWith("fuzz.csv"));
        }
    }
}
