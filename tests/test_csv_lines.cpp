// The one reader of the small CSV files: line numbers over every kind of line end, comments
// and blank lines left out, the first record marked, fields split and numbers read.
#include "text/csv_lines.hpp"

#include <catch2/catch.hpp>

#include <string>
#include <vector>

namespace {

std::vector<av::text::CsvRecord> records(std::string_view text, av::text::Comments comments) {
    std::vector<av::text::CsvRecord> out;
    av::text::CsvLines lines(text, comments);
    for (av::text::CsvRecord r; lines.next(r);) out.push_back(r);
    return out;
}

}  // namespace

TEST_CASE("CSV records keep their line numbers over LF, CRLF and CR, without comments or blanks",
          "[csv_lines]") {
    const auto r =
        records("\xEF\xBB\xBF# header comment\r\n  a,b  \r\rc # note\n\n\t\nd", av::text::Comments::anywhere);
    REQUIRE(r.size() == 3);
    CHECK(r[0].line == 2);
    CHECK(r[0].text == "a,b");
    CHECK(r[0].first);
    CHECK(r[1].line == 4);
    CHECK(r[1].text == "c");
    CHECK_FALSE(r[1].first);
    CHECK(r[2].line == 7);
    CHECK(r[2].text == "d");
    CHECK(av::text::record_where("f.csv", r[1]) == "f.csv:4: ");
}

TEST_CASE("a whole-line comment leaves a '#' inside a line alone", "[csv_lines]") {
    const auto r = records("# comment\nstretch,a.wav,b.wav,--note #1\n  # indented comment\n",
                           av::text::Comments::whole_line);
    REQUIRE(r.size() == 1);
    CHECK(r[0].line == 2);
    CHECK(r[0].text == "stretch,a.wav,b.wav,--note #1");
}

TEST_CASE("fields split at single separators, trimmed; numbers read whole", "[csv_lines]") {
    std::vector<std::string_view> f;
    av::text::split_fields(" 1 ,, 2;x ", ",;", f);
    REQUIRE(f.size() == 4);
    CHECK(f[0] == "1");
    CHECK(f[1].empty());
    CHECK(f[2] == "2");
    CHECK(f[3] == "x");
    double v = 0;
    CHECK(av::text::parse_finite(" +1.5 ", v));
    CHECK(v == 1.5);
    CHECK(av::text::parse_finite(".0083", v));
    CHECK(v == 0.0083);
    for (const char* bad : {"", "1.5x", "inf", "nan", "1e400", "--1", "1 2"})
        CHECK_FALSE(av::text::parse_finite(bad, v));
}
