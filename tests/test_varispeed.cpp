// Varispeed (sync --method resample): block by block it is exactly the whole-input Catmull-Rom
// interpolation, and it moves the pitch with the speed as a tape would.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>

#include "warp/varispeed.hpp"

using namespace warp;

namespace {

// The interpolation written straight from its definition, over the whole input.
Track reference(const Track& in, const TimeMap& map, std::size_t frames) {
    Track out = make_track(in.channel_count(), frames, in.rate);
    const long n = static_cast<long>(in.frames());
    for (std::size_t c = 0; c < in.channel_count(); ++c) {
        const std::vector<float>& v = in.channels[c];
        auto at = [&](long k) {
            return static_cast<double>(v[static_cast<std::size_t>(std::clamp(k, 0L, n - 1))]);
        };
        for (std::size_t k = 0; k < frames; ++k) {
            const double x = map.input_of_output(static_cast<double>(k) / in.rate) * in.rate;
            const long i = static_cast<long>(std::floor(x));
            const double t = x - static_cast<double>(i);
            const double p0 = at(i - 1), p1 = at(i), p2 = at(i + 1), p3 = at(i + 2);
            out.channels[c][k] = static_cast<float>(
                p1 +
                0.5 * t * (p2 - p0 + t * (2 * p0 - 5 * p1 + 4 * p2 - p3 + t * (3 * (p1 - p2) + p3 - p0))));
        }
    }
    return out;
}

// Reads in random sizes; ends after `stop` frames.
struct ChoppySource final : AudioSource {
    const Track& track;
    std::mt19937 rng;
    std::size_t pos = 0, stop;
    ChoppySource(const Track& t, unsigned seed, std::size_t stop_at) : track(t), rng(seed), stop(stop_at) {}
    std::size_t read(float* const* planar, std::size_t frames) override {
        const std::size_t n =
            std::min({frames, stop - pos, std::uniform_int_distribution<std::size_t>(1, 5000)(rng)});
        for (std::size_t c = 0; c < track.channel_count(); ++c)
            std::copy_n(track.channels[c].data() + pos, n, planar[c]);
        pos += n;
        return n;
    }
};

struct CollectSink final : AudioSink {
    std::vector<std::vector<float>> channels;
    void write(std::vector<std::vector<float>>& block, std::size_t frames) override {
        channels.resize(block.size());
        for (std::size_t c = 0; c < block.size(); ++c)
            channels[c].insert(channels[c].end(), block[c].begin(),
                               block[c].begin() + static_cast<long>(frames));
        block[0].clear();  // a sink may take the block: the next one must still be whole
    }
};

Track noise_track(std::size_t channels, std::size_t frames, unsigned seed) {
    Track t = make_track(channels, frames, 8000.0);
    std::mt19937 rng(seed);
    std::normal_distribution<float> d(0.0f, 0.3f);
    for (auto& ch : t.channels)
        for (float& v : ch) v = d(rng);
    return t;
}

}  // namespace

TEST_CASE("varispeed in blocks is exactly the whole-input interpolation, for any block and read sizes",
          "[varispeed]") {
    const Track in = noise_track(2, 40000, 3);  // 5 s at 8 kHz
    const TimeMap slower = TimeMap::from_durations(5.0, 6.5);
    const TimeMap faster = TimeMap::from_durations(5.0, 3.1);
    const TimeMap wobbly = TimeMap::from_points({{1.0, 1.6}, {3.0, 3.0}, {4.0, 4.9}}, 5.0, 6.0);
    for (const TimeMap* map : {&slower, &faster, &wobbly}) {
        const auto frames = static_cast<std::size_t>(std::llround(map->output_seconds() * in.rate));
        const Track want = reference(in, *map, frames);
        for (const std::size_t block :
             {std::size_t{1}, std::size_t{97}, std::size_t{4096}, std::size_t{1} << 20}) {
            INFO("output " << frames << " frames, blocks of " << block);
            ChoppySource source(in, static_cast<unsigned>(block), in.frames());
            CollectSink sink;
            varispeed(source, 2, in.frames(), in.rate, *map, frames, sink, block);
            REQUIRE(sink.channels == want.channels);
        }
    }
    // The whole-track call is the same.
    REQUIRE(varispeed_track(in, slower, 52000).channels == reference(in, slower, 52000).channels);
}

TEST_CASE("varispeed takes the input's end where the source ends, if that is before the stated length",
          "[varispeed]") {
    const Track in = noise_track(1, 10000, 5);
    Track shorter = make_track(1, 7000, in.rate);
    std::copy_n(in.channels[0].begin(), 7000, shorter.channels[0].begin());
    const TimeMap map = TimeMap::from_durations(10000 / in.rate, 12000 / in.rate);
    ChoppySource source(in, 9, 7000);  // stops at 7000 of the 10000 stated
    CollectSink sink;
    varispeed(source, 1, in.frames(), in.rate, map, 12000, sink, 1000);
    REQUIRE(sink.channels[0].size() == 12000);
    REQUIRE(sink.channels == reference(shorter, map, 12000).channels);
}

TEST_CASE("varispeed moves the pitch with the speed, as a tape does", "[varispeed]") {
    // 440 Hz played 1.25 times as long comes out at 352 Hz: count the zero crossings.
    Track in = make_track(1, 48000, 48000.0);
    for (std::size_t i = 0; i < in.frames(); ++i)
        in.channels[0][i] =
            static_cast<float>(0.5 * std::sin(2 * M_PI * 440.0 * static_cast<double>(i) / 48000.0));
    const Track out = varispeed_track(in, TimeMap::from_durations(1.0, 1.25), 60000);
    std::size_t crossings = 0;
    for (std::size_t i = 1; i < out.frames(); ++i)
        crossings += (out.channels[0][i - 1] < 0) != (out.channels[0][i] < 0);
    CHECK(std::abs(static_cast<double>(crossings) / 2.0 / 1.25 - 352.0) < 2.0);
}
