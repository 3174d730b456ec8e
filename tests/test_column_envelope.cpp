// warp::ColumnEnvelope against the plain min/max of each column's samples, whatever the blocks
// the stream arrives in.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

#include "warp/column_envelope.hpp"

namespace {

std::vector<float> wobble(std::size_t n) {
    std::vector<float> v(n);
    for (std::size_t i = 0; i < n; ++i)
        v[i] = static_cast<float>(std::sin(0.37 * i) * (1 + 0.01 * i) + 0.2 * std::cos(1.9 * i));
    return v;
}

// Overlapping ranges (neighbours share a sample, as av's envelope columns do), an empty one,
// and the last reaching past the stream's end.
warp::ColumnRanges ranges() {
    warp::ColumnRanges r;
    for (std::size_t c = 0; c < 40; ++c) {
        r.begin.push_back(c * 25);
        r.end.push_back(c == 7 ? c * 25 : c * 25 + 26);
    }
    r.end.back() = 5000;
    return r;
}

}  // namespace

TEST_CASE("column envelope: each column's min and max, for any block size", "[column_envelope]") {
    const std::vector<float> s = wobble(1003);
    const warp::ColumnRanges r = ranges();
    for (std::size_t block : {std::size_t{1}, std::size_t{7}, std::size_t{64}, std::size_t{1003}}) {
        warp::ColumnEnvelope e(r);
        for (std::size_t at = 0; at < s.size(); at += block)
            e.add(s.data() + at, std::min(block, s.size() - at));
        REQUIRE(e.columns() == r.begin.size());
        CHECK(e.samples_seen() == s.size());
        for (std::size_t c = 0; c < e.columns(); ++c) {
            const std::size_t a = r.begin[c], b = std::min(r.end[c], s.size());
            INFO("block " << block << " column " << c);
            if (a >= b) {
                CHECK_FALSE(e.filled(c));
                continue;
            }
            REQUIRE(e.filled(c));
            CHECK(e.low()[c] == *std::min_element(s.begin() + a, s.begin() + b));
            CHECK(e.high()[c] == *std::max_element(s.begin() + a, s.begin() + b));
        }
    }
}

TEST_CASE("column envelope: include_zero keeps 0 in every column's range", "[column_envelope]") {
    const std::vector<float> up(100, 0.5f);
    warp::ColumnRanges r{{0, 50, 200}, {50, 100, 300}};
    warp::ColumnEnvelope e(r, true);
    e.add(up.data(), up.size());
    CHECK(e.low()[0] == 0.0f);
    CHECK(e.high()[0] == 0.5f);
    // A column past the stream's end is silent, not missing.
    CHECK(e.filled(2));
    CHECK(e.low()[2] == 0.0f);
    CHECK(e.high()[2] == 0.0f);
    warp::ColumnEnvelope plain(r);
    plain.add(up.data(), up.size());
    CHECK(plain.low()[0] == 0.5f);
    CHECK_FALSE(plain.filled(2));
}
