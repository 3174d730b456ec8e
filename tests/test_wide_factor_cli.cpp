// Audio factors from 0.05 to 20: exact lengths, one warning line outside the range where audio
// keeps its quality, and a transient that stays one event. Run through the real binary.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <sndfile.h>

#include "audio/onset.hpp"
#include "cli_helpers.hpp"
#include "cli_run.hpp"
#include "sndfile_fixture.hpp"
#include "temp_dir.hpp"

using tfwarp_test::contains;
using tfwarp_test::line_count;
using tfwarp_test::make_wav;
using tfwarp_test::quote;
using tfwarp_test::Run;
using tfwarp_test::slurp;
using tfwarp_test::TempDir;
using tfwarp_test::tfwarp;

TEST_CASE("audio factors from 0.05 to 20 give exact lengths, with one warning outside 0.25 .. 4", "[cli]") {
    TempDir dir;
    const std::size_t n = 22050;
    const std::string in = make_wav(dir, "in.wav", n);
    for (const double f : {0.05, 0.1, 8.0, 20.0}) {
        const std::string out = dir.file("out.wav");
        const Run r = tfwarp({"stretch", in, out, "--factor", std::to_string(f)});
        INFO("factor " << f << ", stderr: " << r.err);
        REQUIRE(r.status == 0);
        CHECK(line_count(r.err) == 1);
        CHECK(contains(r.err, "warning"));
        CHECK(contains(r.err, "quality"));
        CHECK(tfwarp_test::read_raw(out).frames() == static_cast<std::size_t>(std::llround(f * n)));
    }
    const Run inside = tfwarp({"stretch", in, dir.file("ok.wav"), "--factor", "1.5"});
    CHECK(inside.status == 0);
    CHECK(inside.err.empty());
    const Run length = tfwarp({"stretch", in, dir.file("long.wav"), "--length", std::to_string(10 * n)});
    CHECK(length.status == 0);
    CHECK(line_count(length.err) == 1);
    for (const std::string f : {"0.04", "21"}) {
        const Run r = tfwarp({"stretch", in, dir.file("no.wav"), "--factor", f});
        CHECK(r.status == 2);
        CHECK(contains(r.err, "0.05 .. 20"));
    }
}

TEST_CASE("a click stretched 20 times stays one event where the map puts it", "[cli]") {
    TempDir dir;
    const double rate = 22050;
    const std::size_t n = 22050, click = 11025;
    std::mt19937 rng(3);
    std::normal_distribution<double> g(0.0, 0.01);
    std::vector<float> x(n);
    for (std::size_t i = 0; i < n; ++i)
        x[i] = static_cast<float>(0.1 * std::sin(2 * M_PI * 220.0 * i / rate) + g(rng));
    for (std::size_t i = 0; i < 300; ++i)
        x[click + i] += static_cast<float>(0.8 * std::exp(-double(i) / 40.0) * g(rng) * 60.0);
    const std::string in = dir.file("click.wav"), out = dir.file("click20.wav");
    tfwarp_test::write_raw_float(in, SF_FORMAT_WAV | SF_FORMAT_FLOAT, static_cast<int>(rate), 1, x);
    const Run r = tfwarp({"stretch", in, out, "--factor", "20"});
    REQUIRE(r.status == 0);
    const tfwarp_test::RawAudio y = tfwarp_test::read_raw(out);
    REQUIRE(y.frames() == 20 * n);
    std::vector<double> yd(y.samples.size());
    for (std::size_t i = 0; i < yd.size(); ++i) yd[i] = y.samples[i] / 2147483648.0;
    const std::vector<std::size_t> onsets = warp::detect_onsets(yd.data(), yd.size(), rate);
    INFO("onsets at " << ::Catch::Detail::stringify(onsets));
    REQUIRE(onsets.size() == 1);
    CHECK(std::abs(double(onsets[0]) - 20.0 * click) <= 0.010 * rate);
}

TEST_CASE("sync and align take the same audio range as stretch", "[cli]") {
    TempDir dir;
    const std::size_t n = 22050;
    const std::string in = make_wav(dir, "in.wav", n);
    const std::string short_ref = make_wav(dir, "short.wav", n / 10);
    const Run fit = tfwarp({"sync", in, dir.file("fit.wav"), "--to", short_ref});
    INFO("stderr: " << fit.err);
    REQUIRE(fit.status == 0);
    CHECK(line_count(fit.err) == 1);
    CHECK(contains(fit.err, "lies outside 0.25 .. 4"));
    CHECK(tfwarp_test::read_raw(dir.file("fit.wav")).frames() == n / 10);
    const std::string tiny_ref = make_wav(dir, "tiny.wav", n / 40);
    const Run refused = tfwarp({"sync", in, dir.file("no.wav"), "--to", tiny_ref});
    CHECK(refused.status == 2);
    CHECK(contains(refused.err, "outside the supported 0.05 .. 20"));
    // A saved map whose rates stretch cannot follow is refused by align --map-in in the same words.
    const std::string map = dir.file("map.csv");
    std::ofstream(map) << "input_s,output_s\n0,0\n1,25\n";
    const Run map_in = tfwarp({"align", in, in, dir.file("m.wav"), "--map-in", map});
    CHECK(map_in.status == 2);
    CHECK(contains(map_in.err, "out of range 0.05 .. 20"));
}
