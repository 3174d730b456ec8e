// av::decode_audio and av::probe_media on containers made by `ffmpeg -f lavfi`: rate, channel
// count, duration to the millisecond (priming and end padding removed), content (a sine's
// frequency per channel, a click's time), stream choice, and clear errors for broken files.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <random>

#include "av/error.hpp"
#include "av/media_audio.hpp"
#include "media_fixtures.hpp"

using media_fixtures::quote;
using media_fixtures::run;
using media_fixtures::TempDir;

namespace {

// Frequency of a clean sine from its zero crossings, away from the first and last 50 ms
// where codecs ramp.
double zero_crossing_hz(const std::vector<float>& x, double rate) {
    auto a = static_cast<std::size_t>(0.05 * rate);
    std::size_t b = x.size() - a;
    std::size_t first = 0, last = 0, crossings = 0;
    for (std::size_t i = a + 1; i < b; ++i) {
        if ((x[i - 1] < 0.0f) != (x[i] < 0.0f)) {
            if (crossings == 0) first = i;
            last = i;
            ++crossings;
        }
    }
    if (crossings < 2) return 0.0;
    return static_cast<double>(crossings - 1) / 2.0 / (static_cast<double>(last - first) / rate);
}

std::size_t peak_index(const std::vector<float>& x) {
    std::size_t best = 0;
    for (std::size_t i = 1; i < x.size(); ++i)
        if (std::fabs(x[i]) > std::fabs(x[best])) best = i;
    return best;
}

// aevalsrc with one sine per channel: 440 Hz, 660 Hz, ...
std::string sines(int channels, int rate, double seconds) {
    std::string expr;
    for (int c = 0; c < channels; ++c)
        expr += (c ? "|" : "") + std::string("0.5*sin(2*PI*") + std::to_string(440 + 220 * c) + "*t)";
    return "-f lavfi -i " +
           quote("aevalsrc=" + expr + ":s=" + std::to_string(rate) + ":d=" + std::to_string(seconds));
}

void make(const std::string& inputs, const std::string& codec_args, const std::string& out) {
    av::quiet_ffmpeg_log();
    std::string cmd = "ffmpeg -nostdin -v error -y " + inputs + " " + codec_args + " " + quote(out);
    REQUIRE(run(cmd) == 0);
}

struct ContainerCase {
    const char* file;
    const char* codec_args;
    int rate;
    int channels;
    double seconds;
    // Matroska cannot say where a Vorbis stream ends inside its last block (it has no
    // granule position and FFmpeg writes no DiscardPadding for Vorbis), so up to one short
    // Vorbis block (256 samples) of end padding stays; every other pairing is exact.
    double tolerance = 0.001;
    // MP3 and Ogg/Opus state a duration that includes the encoder's delay and padding.
    bool duration_stated_exactly = true;
};

}  // namespace

TEST_CASE("decode_audio reads every container type at its rate, channels and exact duration",
          "[media_audio]") {
    const ContainerCase cases[] = {
        {"aac.mp4", "-c:a aac -b:a 128k", 44100, 2, 1.5},
        {"aac.m4a", "-c:a aac", 48000, 1, 1.0},
        {"aac.mov", "-c:a aac", 32000, 2, 1.25},
        {"vorbis.mkv", "-c:a libvorbis", 44100, 2, 1.0, 256.0 / 44100},
        {"vorbis.ogg", "-c:a libvorbis", 44100, 1, 1.0},
        {"vorbis.webm", "-c:a libvorbis", 48000, 2, 1.0, 256.0 / 48000},
        {"opus.mkv", "-c:a libopus", 48000, 2, 1.0, 0.001, false},
        {"opus.webm", "-c:a libopus", 48000, 1, 1.3, 0.001, false},
        {"opus.ogg", "-c:a libopus", 48000, 1, 0.8, 0.001, false},
        {"lame.mp3", "-c:a libmp3lame", 44100, 1, 1.0, 0.001, false},
        {"pcm.wav", "-c:a pcm_s16le", 16000, 1, 0.75},
        {"flac.flac", "-c:a flac", 22050, 2, 1.1},
        {"pcm.mov", "-c:a pcm_s24le", 96000, 2, 0.5},
    };
    TempDir dir;
    for (const ContainerCase& c : cases) {
        DYNAMIC_SECTION(c.file) {
            std::string path = dir.file(c.file);
            make(sines(c.channels, c.rate, c.seconds), c.codec_args, path);
            av::DecodedAudio a = av::decode_audio(path);
            CHECK(a.track.rate == c.rate);
            REQUIRE(a.track.channel_count() == static_cast<std::size_t>(c.channels));
            CHECK(std::fabs(a.track.seconds() - c.seconds) <= c.tolerance);
            if (c.duration_stated_exactly)
                CHECK(std::fabs(a.stream_duration - c.seconds) <= c.tolerance);
            else
                CHECK(a.stream_duration >= c.seconds - 0.001);
            for (int ch = 0; ch < c.channels; ++ch) {
                INFO("channel " << ch);
                double want = 440.0 + 220.0 * ch;
                CHECK(zero_crossing_hz(a.track.channels[ch], a.track.rate) == Approx(want).epsilon(0.005));
            }
            CHECK_FALSE(a.codec.empty());
            CHECK_FALSE(a.container.empty());
        }
    }
}

TEST_CASE("decode_audio drops encoder priming so a click keeps its time", "[media_audio]") {
    const ContainerCase cases[] = {
        {"click.mp4", "-c:a aac", 44100, 1, 1.0},
        {"click.mp3", "-c:a libmp3lame", 44100, 1, 1.0},
        {"click.mkv", "-c:a libopus", 48000, 1, 1.0},
        {"click.ogg", "-c:a libvorbis", 44100, 1, 1.0},
    };
    TempDir dir;
    for (const ContainerCase& c : cases) {
        DYNAMIC_SECTION(c.file) {
            std::string path = dir.file(c.file);
            std::string src = "aevalsrc=" + quote("if(between(t\\,0.3\\,0.3005)\\,0.9\\,0)") +
                              ":s=" + std::to_string(c.rate) + ":d=1";
            make("-f lavfi -i " + src, c.codec_args, path);
            av::DecodedAudio a = av::decode_audio(path);
            double t = static_cast<double>(peak_index(a.track.channels[0])) / a.track.rate;
            CHECK(std::fabs(t - 0.30025) <= 0.001);
            CHECK(std::fabs(a.track.seconds() - 1.0) <= 0.001);
        }
    }
}

TEST_CASE("decode_audio picks the default audio stream or the one asked for", "[media_audio]") {
    TempDir dir;
    std::string path = dir.file("two_audio.mp4");
    make("-f lavfi -i testsrc=size=64x48:rate=25:duration=2 " + sines(1, 44100, 1.5) + " -f lavfi -i " +
             quote("sine=frequency=880:sample_rate=22050:duration=1"),
         "-map 0:v -map 1:a -map 2:a -c:v libx264 -pix_fmt yuv420p -c:a aac", path);

    av::DecodedAudio first = av::decode_audio(path);
    CHECK(first.track.rate == 44100);
    CHECK(std::fabs(first.track.seconds() - 1.5) <= 0.001);

    av::DecodedAudio second = av::decode_audio(path, 2);
    CHECK(second.track.rate == 22050);
    CHECK(std::fabs(second.track.seconds() - 1.0) <= 0.001);
    CHECK(zero_crossing_hz(second.track.channels[0], 22050) == Approx(880).epsilon(0.005));

    CHECK_THROWS_MATCHES(av::decode_audio(path, 0), av::Error,
                         Catch::Message(path + ": stream 0 is video, not audio"));
    CHECK_THROWS_MATCHES(av::decode_audio(path, 7), av::Error,
                         Catch::Message(path + ": no stream 7 (the file has 3)"));

    std::string video_only = dir.file("video_only.mp4");
    make("-f lavfi -i testsrc=size=64x48:rate=25:duration=1", "-c:v libx264 -pix_fmt yuv420p", video_only);
    CHECK_THROWS_MATCHES(av::decode_audio(video_only), av::Error,
                         Catch::Message(video_only + ": no audio stream"));
}

TEST_CASE("probe_media reports stream and container durations, the longest wins", "[media_audio]") {
    TempDir dir;
    for (const char* name : {"av.mp4", "av.mkv", "av.mov"}) {
        DYNAMIC_SECTION(name) {
            std::string path = dir.file(name);
            make("-f lavfi -i testsrc=size=64x48:rate=25:duration=2 " + sines(2, 48000, 1.5),
                 "-c:v libx264 -pix_fmt yuv420p -c:a aac", path);
            av::MediaInfo info = av::probe_media(path);
            REQUIRE(info.streams.size() == 2);
            CHECK(info.streams[0].type == "video");
            CHECK(info.streams[0].codec == "h264");
            CHECK(info.streams[0].width == 64);
            CHECK(info.streams[0].height == 48);
            CHECK(info.streams[0].fps == Approx(25.0));
            CHECK(info.streams[1].type == "audio");
            CHECK(info.streams[1].codec == "aac");
            CHECK(info.streams[1].sample_rate == 48000);
            CHECK(info.streams[1].channels == 2);
            CHECK(info.video_duration == Approx(2.0).margin(0.001));
            // Matroska has no field for AAC priming: FFmpeg keeps those 1024 samples in
            // the stream and starts the video 21 ms later instead.
            double priming = std::string(name) == "av.mkv" ? 1024.0 / 48000 : 0.0;
            CHECK(info.audio_duration == Approx(1.5 + priming).margin(0.001));
            CHECK(info.duration() == Approx(2.0).margin(0.001));
            CHECK(info.container_duration == Approx(2.0).margin(0.03));
        }
    }
}

TEST_CASE("decode_audio rejects corrupt, truncated and missing files with an av::Error", "[media_audio]") {
    TempDir dir;
    auto truncate_half = [](const std::string& from, const std::string& to) {
        std::ifstream in(from, std::ios::binary);
        std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        std::ofstream(to, std::ios::binary)
            .write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 2));
    };
    std::string mp4 = dir.file("whole.mp4");
    make(sines(2, 44100, 3.0), "-c:a aac", mp4);
    std::string fast = dir.file("whole_faststart.mp4");
    make(sines(2, 44100, 3.0), "-c:a aac -movflags +faststart", fast);
    std::string mkv = dir.file("whole.mkv");
    make(sines(2, 48000, 3.0), "-c:a libopus", mkv);
    REQUIRE_NOTHROW(av::decode_audio(mp4));
    REQUIRE_NOTHROW(av::decode_audio(fast));
    REQUIRE_NOTHROW(av::decode_audio(mkv));

    std::string half = dir.file("half.mp4");
    truncate_half(mp4, half);
    std::string half_fast = dir.file("half_faststart.mp4");
    truncate_half(fast, half_fast);
    std::string half_mkv = dir.file("half.mkv");
    truncate_half(mkv, half_mkv);

    std::string noise = dir.file("noise.mp4");
    {
        std::mt19937 rng(7);
        std::ofstream out(noise, std::ios::binary);
        for (int i = 0; i < 100000; ++i) out.put(static_cast<char>(rng() & 0xff));
    }
    std::string empty = dir.file("empty.m4a");
    std::ofstream(empty).close();
    std::string missing = dir.file("missing.mp4");

    for (const std::string& bad : {half, half_fast, half_mkv, noise, empty, missing}) {
        INFO(bad);
        CHECK_THROWS_AS(av::decode_audio(bad), av::Error);
        CHECK_THROWS_WITH(av::decode_audio(bad), Catch::Matchers::StartsWith(bad + ": "));
    }
    CHECK_THROWS_AS(av::probe_media(noise), av::Error);
    CHECK_THROWS_AS(av::probe_media(missing), av::Error);
}
