// `tfwarp stretch --threads N`: sections warped on N threads write the same file, byte for
// byte, as one thread, for factors, a time map and a stream on standard input.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <string>

#include "av/audio_file.hpp"
#include "cli_run.hpp"
#include "temp_dir.hpp"
#include "warp/track.hpp"

using namespace tfwarp_test;

namespace {

// 40 s of stereo 16 kHz (7 sections): a gliding tone, noise and clicks.
void write_music(const std::string& path) {
    const double rate = 16000;
    const std::size_t n = static_cast<std::size_t>(40 * rate);
    warp::Track t = warp::make_track(2, n, rate);
    std::mt19937 rng(5);
    std::normal_distribution<float> g(0.0f, 0.03f);
    double phase = 0;
    for (std::size_t i = 0; i < n; ++i) {
        phase += 2 * 3.14159265358979 * (200.0 + 80.0 * std::sin(i / rate * 0.9)) / rate;
        const float click = (i % 5800) < 4 ? 0.6f : 0.0f;
        t.channels[0][i] = static_cast<float>(0.3 * std::sin(phase)) + g(rng) + click;
        t.channels[1][i] = static_cast<float>(0.25 * std::sin(phase + 0.7)) + g(rng);
    }
    av::write_audio_file(path, t);
}

}  // namespace

TEST_CASE("stretch writes the same bytes on any number of threads", "[cli][threads]") {
    TempDir dir;
    const std::string in = dir.file("in.wav"), map = dir.file("map.csv");
    write_music(in);
    {
        std::ofstream m(map);
        m << "0,0\n9,7\n21,30\n33,38\n";
    }
    const std::vector<std::vector<std::string>> asks{
        {"--factor", "0.7"}, {"--factor", "1.6"}, {"--length", "777777"}, {"--timemap", map}};
    for (const auto& ask : asks) {
        std::string one_bytes;
        for (const char* threads : {"1", "2", "3"}) {
            const std::string out = dir.file(std::string("out") + threads + ".wav");
            std::vector<std::string> args{"stretch", in, out, "--threads", threads};
            args.insert(args.end(), ask.begin(), ask.end());
            const Run r = run_tfwarp(args);
            INFO(ask[0] << " " << ask[1] << ", " << threads << " threads: " << r.err);
            REQUIRE(r.status == 0);
            const std::string bytes = slurp(out);
            REQUIRE(bytes.size() > 100000);
            if (one_bytes.empty()) one_bytes = bytes;
            REQUIRE(bytes == one_bytes);
        }
    }
    // A stream of unknown length on standard input.
    const Run one = run_tfwarp({"stretch", "-", dir.file("p1.wav"), "--factor", "1.3", "--threads", "1"},
                               "cat " + quote(in) + " |");
    const Run two = run_tfwarp({"stretch", "-", dir.file("p2.wav"), "--factor", "1.3", "--threads", "2"},
                               "cat " + quote(in) + " |");
    REQUIRE(one.status == 0);
    REQUIRE(two.status == 0);
    REQUIRE(slurp(dir.file("p1.wav")) == slurp(dir.file("p2.wav")));
}

TEST_CASE("stretch --threads 0 is refused with one line", "[cli][threads]") {
    TempDir dir;
    const std::string in = dir.file("in.wav");
    write_music(in);
    const Run r = run_tfwarp({"stretch", in, dir.file("out.wav"), "--factor", "1.1", "--threads", "0"});
    REQUIRE(r.status == 2);
    REQUIRE(r.err.rfind("tfwarp: error: ", 0) == 0);
}
