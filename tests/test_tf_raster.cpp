// warp::TfRaster and warp::AudioTfImage: a pixel column inside one window shows that window's
// coefficient nearest each row's frequency; a column over several windows their RMS weighted by
// overlap; a stream no longer than a section is the image of its whole partition, and a stream
// gives the same image however its blocks arrive.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstddef>
#include <vector>

#include "warp/audio_analysis.hpp"
#include "warp/audio_tf_image.hpp"
#include "warp/lct.hpp"
#include "warp/tf_raster.hpp"

namespace {

std::vector<float> chirp(std::size_t n, double rate) {
    std::vector<float> v(n);
    for (std::size_t i = 0; i < n; ++i) {
        const double t = i / rate;
        v[i] = static_cast<float>(0.5 * std::sin(2 * 3.14159265358979323846 * (200 + 300 * t) * t));
    }
    return v;
}

}  // namespace

TEST_CASE("tf raster: one window per column shows its nearest coefficient", "[tf_raster]") {
    // Two windows of 8 coefficients over 0..1 s and 1..2 s, four columns, 8 rows up to rate / 2.
    warp::TfRaster r({4, 8, 2.0, 16.0, 0});
    const std::vector<double> a{1, 2, 3, 4, 5, 6, 7, 8}, b{-8, -7, -6, -5, -4, -3, -2, -1};
    r.add_window(0, 1, a.data(), a.size());
    r.add_window(1, 2, b.data(), b.size());
    const std::vector<float> m = r.magnitudes();
    REQUIRE(m.size() == 32);
    for (int y = 0; y < 8; ++y) {
        // Row y (top first) is at frequency (8 - y - 1/2) / 8 x 8 Hz: coefficient 7 - y.
        CHECK(m[y * 4 + 0] == Approx(a[7 - y]));
        CHECK(m[y * 4 + 1] == Approx(a[7 - y]));
        CHECK(m[y * 4 + 3] == Approx(std::abs(b[7 - y])));
    }
    CHECK(r.windows() == 2);
}

TEST_CASE("tf raster: a column over several windows is their overlap-weighted RMS", "[tf_raster]") {
    warp::TfRaster r({1, 1, 1.0, 2.0, 0});
    const std::vector<double> a{3}, b{4};
    r.add_window(0, 0.25, a.data(), 1);
    r.add_window(0.25, 1, b.data(), 1);
    CHECK(r.magnitudes()[0] == Approx(std::sqrt(0.25 * 9 + 0.75 * 16)));
}

TEST_CASE("audio tf image: a short stream is the image of its whole partition", "[tf_raster]") {
    const double rate = 8000;
    const std::vector<float> s = chirp(12000, rate);
    const warp::TfRasterParams rp{300, 120, s.size() / rate, rate, 3000};
    warp::AudioTfImage streamed(rp, {}, 1 << 14);
    for (std::size_t at = 0; at < s.size(); at += 1000) streamed.push(s.data() + at, 1000);
    streamed.finish();
    warp::Track t;
    t.rate = rate;
    t.channels.push_back(s);
    const warp::AudioAnalysis a = warp::analyse_audio(t);
    const std::vector<double> signal(s.begin(), s.end());
    warp::TfRaster whole(rp);
    whole.add_image(warp::lct_forward(signal.data(), a.partition), 0);
    CHECK(streamed.windows() == a.partition.window_count());
    CHECK(streamed.raster().magnitudes() == whole.magnitudes());
}

TEST_CASE("audio tf image: a long stream, in sections, is the same for any blocks", "[tf_raster]") {
    const double rate = 8000;
    const std::vector<float> s = chirp(40000, rate);
    const warp::TfRasterParams rp{200, 80, s.size() / rate, rate, 0};
    warp::AudioTfImage one(rp, {}, 4096), many(rp, {}, 4096);
    one.push(s.data(), s.size());
    one.finish();
    for (std::size_t at = 0; at < s.size(); at += 777)
        many.push(s.data() + at, std::min<std::size_t>(777, s.size() - at));
    many.finish();
    CHECK(one.raster().magnitudes() == many.raster().magnitudes());
    // Every column is covered: sections leave no gap in time.
    const std::vector<float> m = one.raster().magnitudes();
    for (int x = 0; x < 200; ++x) {
        float column = 0;
        for (int y = 0; y < 80; ++y) column = std::max(column, m[static_cast<std::size_t>(y) * 200 + x]);
        INFO("column " << x);
        CHECK(column > 0);
    }
}
