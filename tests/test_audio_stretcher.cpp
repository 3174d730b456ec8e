// The sectioned audio stretch: streaming in blocks of any size gives exactly the whole-file
// result, lengths are exact, and memory stays bounded by a section and a half.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>

#include "warp/audio_stretcher.hpp"

using namespace warp;

namespace {

constexpr double kPi = 3.14159265358979323846;

// A few seconds of something music-like: a gliding tone, noise bursts and clicks, in stereo.
Track test_signal(double seconds, double rate, unsigned seed) {
    const std::size_t n = static_cast<std::size_t>(seconds * rate);
    Track t = make_track(2, n, rate);
    std::mt19937 rng(seed);
    std::normal_distribution<float> g(0.0f, 0.05f);
    double phase = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const double f = 220.0 * std::pow(2.0, std::sin(i / rate * 0.7));
        phase += 2 * kPi * f / rate;
        const float click = (i % static_cast<std::size_t>(rate * 0.37)) < 3 ? 0.8f : 0.0f;
        t.channels[0][i] = static_cast<float>(0.3 * std::sin(phase)) + g(rng) + click;
        t.channels[1][i] = static_cast<float>(0.3 * std::sin(phase + 0.5)) + g(rng);
    }
    return t;
}

Track stream_in_blocks(const Track& in, const OutputClock& clock, const AudioAnalysisParams& params,
                       std::mt19937& rng, StretchStats* stats = nullptr, unsigned threads = 1) {
    SectionParams sections;
    sections.threads = threads;
    AudioStretcher s(in.channel_count(), in.rate, clock, params, sections);
    Track out;
    out.rate = in.rate;
    out.channels.assign(in.channel_count(), {});
    std::uniform_int_distribution<std::size_t> block(1, 30000);
    for (std::size_t pos = 0; pos < in.frames();) {
        const std::size_t n = std::min(block(rng), in.frames() - pos);
        std::vector<const float*> planar;
        for (const auto& ch : in.channels) planar.push_back(ch.data() + pos);
        s.push(planar.data(), n);
        pos += n;
        s.pull(out.channels);
    }
    s.finish();
    s.pull(out.channels);
    if (stats) *stats = s.stats();
    return out;
}

}  // namespace

TEST_CASE("streaming in random blocks gives exactly the whole-file result", "[stretcher]") {
    const Track in = test_signal(20.0, 16000, 1);
    std::mt19937 rng(2);
    for (double r : {0.5, 1.25, 2.0}) {
        for (std::size_t window : {0u, 640u}) {
            AudioAnalysisParams params;
            params.fixed_window = window;
            const auto clock = OutputClock::from_factor(r);
            StretchStats whole_stats;
            const Track whole = stretch_audio(in, clock, params, {}, &whole_stats);
            const Track streamed = stream_in_blocks(in, clock, params, rng);
            INFO("r = " << r << " window = " << window);
            REQUIRE(whole.frames() == static_cast<std::size_t>(std::llround(r * in.frames())));
            REQUIRE(streamed.channels == whole.channels);
            REQUIRE(whole_stats.sections == 3);
        }
    }
}

TEST_CASE("a time map is followed section by section with an exact total length", "[stretcher]") {
    const Track in = test_signal(20.0, 16000, 3);
    const TimeMap map = TimeMap::from_points({{5.0, 4.0}, {12.0, 18.0}, {20.0, 26.0}}, in.seconds());
    const std::size_t m = 26 * 16000;
    const auto clock = OutputClock::from_map(map, in.rate, in.frames(), m);
    const Track whole = stretch_audio(in, clock);
    REQUIRE(whole.frames() == m);
    std::mt19937 rng(4);
    REQUIRE(stream_in_blocks(in, clock, {}, rng).channels == whole.channels);
    // Section ends sit where the map sends them, to the sample.
    REQUIRE(clock.output_frame(6 * 16000) == std::llround(map.output_of_input(6.0) * 16000));
}

TEST_CASE("the stretcher holds at most a section and a half plus one block of input", "[stretcher]") {
    const Track in = test_signal(60.0, 8000, 5);
    std::mt19937 rng(6);
    StretchStats stats;
    stream_in_blocks(in, OutputClock::from_factor(1.1), {}, rng, &stats);
    const std::size_t section = 6 * 8000;
    REQUIRE(stats.sections == 10);
    REQUIRE(stats.peak_buffered_frames <= section + section / 2 + 30000);
}

TEST_CASE("short inputs make one section and still hit the length", "[stretcher]") {
    for (std::size_t n : {50u, 1000u, 8000u * 8}) {
        Track in = test_signal(static_cast<double>(n) / 8000.0, 8000, 7);
        for (double r : {0.25, 1.0, 4.0}) {
            const Track out = stretch_audio(in, OutputClock::from_factor(r));
            REQUIRE(out.frames() == static_cast<std::size_t>(std::llround(r * n)));
        }
    }
}

TEST_CASE("sections warped on worker threads give exactly the samples of one thread",
          "[stretcher][threads]") {
    // 45 s at 8 kHz: 8 sections, so several are in flight at once on every thread count.
    const Track in = test_signal(45.0, 8000, 11);
    const TimeMap map = TimeMap::from_points({{7.0, 5.0}, {19.0, 30.0}, {33.0, 37.0}}, in.seconds(), 52.0);
    std::vector<OutputClock> clocks;
    for (double r : {0.5, 0.8, 1.25, 2.0}) clocks.push_back(OutputClock::from_factor(r));
    clocks.push_back(OutputClock::from_map(map, in.rate, in.frames(), 52 * 8000));
    for (std::size_t k = 0; k < clocks.size(); ++k) {
        StretchStats one_stats;
        const Track one = stretch_audio(in, clocks[k], {}, {}, &one_stats);
        REQUIRE(one_stats.sections == 8);
        for (unsigned threads : {2u, 3u, 8u}) {
            INFO("clock " << k << ", " << threads << " threads");
            SectionParams sections;
            sections.threads = threads;
            StretchStats stats;
            const Track whole = stretch_audio(in, clocks[k], {}, sections, &stats);
            REQUIRE(whole.channels == one.channels);
            REQUIRE(stats.sections == one_stats.sections);
            REQUIRE(stats.input_windows == one_stats.input_windows);
            REQUIRE(stats.output_windows == one_stats.output_windows);
            REQUIRE(stats.jumps == one_stats.jumps);
            // Streamed in random blocks and pulled as it comes: the same samples, in order.
            std::mt19937 rng(threads);
            REQUIRE(stream_in_blocks(in, clocks[k], {}, rng, nullptr, threads).channels == one.channels);
        }
    }
}

TEST_CASE("pull_section hands over one section's output at a time, in order, on any thread count",
          "[stretcher][threads]") {
    // 45 s at 8 kHz, 6 s sections, x1.25: 7.5 s of output a section, the last one shorter.
    const Track in = test_signal(45.0, 8000, 13);
    const auto clock = OutputClock::from_factor(1.25);
    const Track whole = stretch_audio(in, clock, {}, {});
    const std::size_t section_out = static_cast<std::size_t>(std::llround(1.25 * 6.0 * 8000));
    for (unsigned threads : {1u, 2u, 3u}) {
        INFO(threads << " threads");
        SectionParams sections;
        sections.threads = threads;
        AudioStretcher s(in.channel_count(), in.rate, clock, {}, sections);
        std::vector<std::vector<float>> joined(in.channel_count());
        std::vector<std::size_t> sizes;
        const auto take_all = [&] {
            for (;;) {
                std::vector<std::vector<float>> block;
                const std::size_t n = s.pull_section(block);
                if (n == 0) break;
                REQUIRE(block.size() == in.channel_count());
                for (std::size_t c = 0; c < block.size(); ++c) {
                    REQUIRE(block[c].size() == n);
                    joined[c].insert(joined[c].end(), block[c].begin(), block[c].end());
                }
                sizes.push_back(n);
            }
        };
        std::vector<const float*> planar;
        for (std::size_t pos = 0; pos < in.frames(); pos += 4000) {
            planar.clear();
            for (const auto& ch : in.channels) planar.push_back(ch.data() + pos);
            s.push(planar.data(), std::min<std::size_t>(4000, in.frames() - pos));
            take_all();
        }
        s.finish();
        take_all();
        CHECK(joined == whole.channels);
        // One section per call: every block but the last is one whole section's output.
        REQUIRE(sizes.size() == s.stats().sections);
        REQUIRE(sizes.size() == 8);
        for (std::size_t k = 0; k + 1 < sizes.size(); ++k) CHECK(sizes[k] == section_out);
        CHECK(sizes.back() < section_out);
    }
}

TEST_CASE("threads keep the fixed-window grid and the exact length", "[stretcher][threads]") {
    const Track in = test_signal(30.0, 8000, 12);
    AudioAnalysisParams params;
    params.fixed_window = 500;
    SectionParams sections;
    sections.threads = 2;
    for (double r : {0.7, 1.6}) {
        const Track one = stretch_audio(in, OutputClock::from_factor(r), params);
        const Track two = stretch_audio(in, OutputClock::from_factor(r), params, sections);
        REQUIRE(two.frames() == static_cast<std::size_t>(std::llround(r * in.frames())));
        REQUIRE(two.channels == one.channels);
    }
}

TEST_CASE("a stretcher with threads can be dropped halfway without waiting for its input to end",
          "[stretcher][threads]") {
    const Track in = test_signal(40.0, 8000, 13);
    SectionParams sections;
    sections.threads = 2;
    {
        AudioStretcher s(in.channel_count(), in.rate, OutputClock::from_factor(1.3), {}, sections);
        std::vector<const float*> planar;
        for (const auto& ch : in.channels) planar.push_back(ch.data());
        s.push(planar.data(), in.frames() / 2);  // sections queued and running, never finished
        REQUIRE(s.input_frames() == static_cast<long long>(in.frames() / 2));
    }
    // Dropped while sections were in flight, it stopped its workers without finishing the
    // stream; a new stretcher on threads still warps the whole input to its exact length.
    const Track whole = stretch_audio(in, OutputClock::from_factor(1.3), {}, sections);
    REQUIRE(whole.frames() == static_cast<std::size_t>(std::llround(1.3 * static_cast<double>(in.frames()))));
}

namespace {

// A track read back in pieces of random size (what a file reader returns), or failing after
// `fail_after` frames.
struct ChoppySource final : AudioSource {
    const Track& track;
    std::mt19937 rng;
    std::size_t pos = 0, fail_after = SIZE_MAX;
    ChoppySource(const Track& t, unsigned seed) : track(t), rng(seed) {}
    std::size_t read(float* const* planar, std::size_t frames) override {
        if (pos >= fail_after) throw std::runtime_error("read failed");
        const std::size_t n = std::min(
            {frames, track.frames() - pos, std::uniform_int_distribution<std::size_t>(1, 9000)(rng)});
        for (std::size_t c = 0; c < track.channel_count(); ++c)
            std::copy_n(track.channels[c].data() + pos, n, planar[c]);
        pos += n;
        return n;
    }
};

// Called on the stretcher's threads, so it only records (Catch's assertions are for the test's
// own thread).
struct TrackSink final : AudioSink {
    std::vector<std::vector<float>> channels;
    std::size_t calls = 0, fail_at_call = SIZE_MAX, wrong_sizes = 0;
    void write(std::vector<std::vector<float>>& block, std::size_t frames) override {
        if (calls++ == fail_at_call) throw std::runtime_error("write failed");
        channels.resize(block.size());
        for (std::size_t c = 0; c < block.size(); ++c) {
            wrong_sizes += block[c].size() != frames;
            channels[c].insert(channels[c].end(), block[c].begin(), block[c].end());
        }
    }
};

}  // namespace

TEST_CASE("run reads and writes section by section and gives exactly the samples of push and pull",
          "[stretcher][threads]") {
    // 45 s at 8 kHz (8 sections), 47 s (the last section merged) and 3 s (one section).
    for (double seconds : {45.0, 47.0, 3.0}) {
        const Track in = test_signal(seconds, 8000, 17);
        const TimeMap map = TimeMap::from_points({{1.0, 2.0}, {seconds, seconds * 1.4}}, in.seconds());
        std::vector<OutputClock> clocks{OutputClock::from_factor(0.8), OutputClock::from_factor(1.25)};
        clocks.push_back(
            OutputClock::from_map(map, in.rate, in.frames(), static_cast<std::size_t>(seconds * 1.4 * 8000)));
        for (std::size_t k = 0; k < clocks.size(); ++k) {
            StretchStats one_stats;
            const Track one = stretch_audio(in, clocks[k], {}, {}, &one_stats);
            for (unsigned threads : {1u, 2u, 3u, 8u}) {
                INFO(seconds << " s, clock " << k << ", " << threads << " threads");
                SectionParams sections;
                sections.threads = threads;
                AudioStretcher s(in.channel_count(), in.rate, clocks[k], {}, sections);
                ChoppySource source(in, threads);
                TrackSink sink;
                s.run(source, sink);
                REQUIRE(sink.channels == one.channels);
                CHECK(sink.wrong_sizes == 0);
                CHECK(sink.calls == one_stats.sections);
                CHECK(s.stats().sections == one_stats.sections);
                CHECK(s.stats().jumps == one_stats.jumps);
                CHECK(s.input_frames() == static_cast<long long>(in.frames()));
                CHECK(s.output_frames() == static_cast<long long>(one.frames()));
                // Each thread holds at most a section and a half of input at a time.
                CHECK(s.stats().peak_buffered_frames <= 6 * 8000 + 3 * 8000);
                // The same from a whole track in memory (what FFmpeg decoded).
                AudioStretcher whole(in.channel_count(), in.rate, clocks[k], {}, sections);
                TrackSource from_track(in);
                TrackSink whole_sink;
                whole.run(from_track, whole_sink);
                CHECK(whole_sink.channels == one.channels);
            }
        }
    }
}

TEST_CASE("run stops every thread and reports a failing read or write", "[stretcher][threads]") {
    const Track in = test_signal(45.0, 8000, 19);
    for (unsigned threads : {1u, 3u}) {
        INFO(threads << " threads");
        SectionParams sections;
        sections.threads = threads;
        {
            AudioStretcher s(in.channel_count(), in.rate, OutputClock::from_factor(1.5), {}, sections);
            ChoppySource source(in, 1);
            source.fail_after = 20 * 8000;
            TrackSink sink;
            CHECK_THROWS_WITH(s.run(source, sink), "read failed");
            CHECK(sink.calls < 4);  // what came before the failing read, at most
        }
        {
            AudioStretcher s(in.channel_count(), in.rate, OutputClock::from_factor(1.5), {}, sections);
            ChoppySource source(in, 2);
            TrackSink sink;
            sink.fail_at_call = 2;
            CHECK_THROWS_WITH(s.run(source, sink), "write failed");
            CHECK(sink.calls == 3);  // no write after the failing one
        }
    }
}

TEST_CASE("run refuses a stretcher that input was pushed to", "[stretcher]") {
    const Track in = test_signal(2.0, 8000, 23);
    AudioStretcher s(in.channel_count(), in.rate, OutputClock::from_factor(1.5));
    std::vector<const float*> planar;
    for (const auto& ch : in.channels) planar.push_back(ch.data());
    s.push(planar.data(), 100);
    ChoppySource source(in, 3);
    TrackSink sink;
    CHECK_THROWS(s.run(source, sink));
}
