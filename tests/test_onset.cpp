// The onset detector: clicks in noise and over a tone are found to the sample region where they
// start, for power-of-two, other even and odd frame lengths (KissFFT's real transform takes even
// sizes only; odd ones go through its complex transform), whatever the number of frames.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

#include "audio/onset.hpp"

using namespace warp;

namespace {

constexpr double kRate = 44100.0;
constexpr double kPi = 3.14159265358979323846;

std::vector<double> clicks_over_tone(std::size_t n, const std::vector<std::size_t>& at, unsigned seed) {
    std::vector<double> x(n);
    std::mt19937 rng(seed);
    std::normal_distribution<double> g(0.0, 0.01);
    for (std::size_t i = 0; i < n; ++i) x[i] = 0.2 * std::sin(2 * kPi * 330.0 * i / kRate) + g(rng);
    for (std::size_t c : at)
        for (std::size_t i = 0; i < 300 && c + i < n; ++i)
            x[c + i] += 0.8 * std::exp(-double(i) / 40.0) * g(rng) * 60.0;
    return x;
}

}  // namespace

TEST_CASE("onsets are found within a few ms with power-of-two, other even and odd frame lengths", "[onset]") {
    const std::vector<std::size_t> truth{5000, 17000, 30011, 44100, 61234};
    for (std::size_t extra : {0u, 1u, 255u, 256u, 1023u}) {  // different frame counts
        const std::vector<double> x = clicks_over_tone(70000 + extra, truth, 1);
        for (std::size_t frame : {256u, 512u, 1024u, 480u, 481u}) {
            OnsetParams p;
            p.frame = frame;
            p.hop = frame / 2;
            const auto found = detect_onsets(x.data(), x.size(), kRate, p);
            INFO("frame " << frame << ", " << x.size() << " samples");
            REQUIRE(found.size() == truth.size());
            for (std::size_t k = 0; k < truth.size(); ++k)
                REQUIRE(std::abs(double(found[k]) - double(truth[k])) <= 0.003 * kRate);
        }
    }
}

TEST_CASE("a steady tone and silence have no onsets", "[onset]") {
    const std::vector<double> tone = clicks_over_tone(50000, {}, 2);
    REQUIRE(detect_onsets(tone.data(), tone.size(), kRate).empty());
    const std::vector<double> silence(50000, 0.0);
    REQUIRE(detect_onsets(silence.data(), silence.size(), kRate).empty());
}
