#include "warp/varispeed.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "warp/error.hpp"

namespace warp {

void varispeed(AudioSource& in, std::size_t channels, std::size_t input_frames, double rate,
               const TimeMap& map, std::size_t output_frames, AudioSink& out, std::size_t block_frames) {
    if (channels == 0 || !(rate > 0)) throw Error("varispeed needs channels and a positive rate");
    block_frames = std::max<std::size_t>(block_frames, 1);
    // The input frames [held_begin, held_begin + held[c].size()) are in memory; n is the
    // input's length (input_frames, or less where the source ended first).
    std::vector<std::vector<float>> held(channels);
    std::size_t held_begin = 0, n = input_frames;
    bool ended = false;
    const std::size_t chunk = 1 << 14;
    std::vector<float*> planar(channels);
    auto read_until = [&](std::size_t last) {  // input frame `last` in memory, or the end
        while (!ended && held_begin + held[0].size() <= last) {
            const std::size_t have = held[0].size();
            for (std::size_t c = 0; c < channels; ++c) {
                held[c].resize(have + chunk);
                planar[c] = held[c].data() + have;
            }
            const std::size_t got = in.read(planar.data(), chunk);
            for (auto& h : held) h.resize(have + got);
            if (got == 0) ended = true;
        }
        if (ended) n = std::min(n, held_begin + held[0].size());
    };
    std::vector<double> xs(block_frames);
    std::vector<std::vector<float>> block(channels, std::vector<float>(block_frames));
    for (std::size_t k0 = 0; k0 < output_frames; k0 += block_frames) {
        const std::size_t count = std::min(block_frames, output_frames - k0);
        double lo_x = INFINITY, hi_x = -INFINITY;
        for (std::size_t k = 0; k < count; ++k) {
            xs[k] = map.input_of_output(static_cast<double>(k0 + k) / rate) * rate;
            lo_x = std::min(lo_x, xs[k]);
            hi_x = std::max(hi_x, xs[k]);
        }
        // The four input frames around each x, clamped to the input: from floor(lo) - 1 to
        // floor(hi) + 2.
        const long hi = static_cast<long>(std::floor(hi_x)) + 2;
        read_until(n == 0 ? 0 : static_cast<std::size_t>(std::clamp<long>(hi, 0, static_cast<long>(n) - 1)));
        if (n == 0) throw Error("varispeed: the input is empty");
        const long last = static_cast<long>(n) - 1;
        // Nothing before floor(lo) - 1 is needed again (the map is increasing): drop it.
        const long first = std::clamp<long>(static_cast<long>(std::floor(lo_x)) - 1, 0, last);
        if (static_cast<std::size_t>(first) > held_begin) {
            const std::size_t drop = std::min(held[0].size(), static_cast<std::size_t>(first) - held_begin);
            for (auto& h : held) h.erase(h.begin(), h.begin() + static_cast<long>(drop));
            held_begin += drop;
        }
        for (std::size_t c = 0; c < channels; ++c) {
            const std::vector<float>& v = held[c];
            auto at = [&](long k) {
                return static_cast<double>(v[static_cast<std::size_t>(std::clamp(k, 0L, last)) - held_begin]);
            };
            float* o = block[c].data();
            for (std::size_t k = 0; k < count; ++k) {
                const double x = xs[k];
                const long i = static_cast<long>(std::floor(x));
                const double t = x - static_cast<double>(i);
                const double p0 = at(i - 1), p1 = at(i), p2 = at(i + 1), p3 = at(i + 2);
                o[k] = static_cast<float>(
                    p1 + 0.5 * t *
                             (p2 - p0 + t * (2 * p0 - 5 * p1 + 4 * p2 - p3 + t * (3 * (p1 - p2) + p3 - p0))));
            }
        }
        out.write(block, count);
        for (auto& b : block) b.resize(block_frames);  // a sink may have taken the block
    }
}

namespace {

struct TrackSink final : AudioSink {
    Track& track;
    std::size_t at = 0;
    explicit TrackSink(Track& t) : track(t) {}
    void write(std::vector<std::vector<float>>& block, std::size_t frames) override {
        for (std::size_t c = 0; c < track.channel_count(); ++c)
            std::copy_n(block[c].data(), frames, track.channels[c].data() + at);
        at += frames;
    }
};

}  // namespace

Track varispeed_track(const Track& in, const TimeMap& map, std::size_t output_frames) {
    Track out = make_track(in.channel_count(), output_frames, in.rate);
    TrackSource source(in);
    TrackSink sink(out);
    varispeed(source, in.channel_count(), in.frames(), in.rate, map, output_frames, sink);
    return out;
}

}  // namespace warp
