#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <random>
#include <string>

#include <sndfile.h>
#include <sys/stat.h>
#include <unistd.h>

#include "av/audio_file.hpp"
#include "av/audio_stream.hpp"
#include "av/error.hpp"
#include "core/warp.hpp"
#include "sndfile_fixture.hpp"
#include "temp_dir.hpp"
#include "warp/partition.hpp"
#include "warp/plan.hpp"

using tfwarp_test::TempDir;

namespace {

bool exists(const std::string& path) {
    struct stat st {};
    return stat(path.c_str(), &st) == 0;
}

// 24-bit random values in the top bits of int32.
std::vector<int> random_pcm24(std::size_t frames, int channels, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> dist(-8388608, 8388607);
    std::vector<int> v(frames * channels);
    for (auto& s : v) s = dist(rng) * 256;
    v[0] = -8388608 * 256;
    v[1] = 8388607 * 256;
    return v;
}

}  // namespace

TEST_CASE("16-bit PCM reads exactly as s / 32768 and writes back bit for bit", "[audio_file]") {
    TempDir dir;
    const auto samples = tfwarp_test::random_pcm16(5000, 2, 7);
    const std::string in = dir.file("in.wav");
    tfwarp_test::write_raw(in, SF_FORMAT_WAV | SF_FORMAT_PCM_16, 22050, 2, samples);

    const av::AudioFile a = av::read_audio_file(in);
    REQUIRE(a.track.channel_count() == 2);
    REQUIRE(a.track.frames() == 5000);
    CHECK(a.track.rate == 22050.0);
    CHECK(a.format.sndfile_format == (SF_FORMAT_WAV | SF_FORMAT_PCM_16));
    for (std::size_t f = 0; f < 5000; ++f)
        for (int c = 0; c < 2; ++c)
            REQUIRE(a.track.channels[c][f] == static_cast<float>(samples[f * 2 + c] / 65536) / 32768.0f);

    const std::string out = dir.file("out.wav");
    const av::AudioWriteResult w = av::write_audio_file(out, a.track, a.format);
    CHECK(w.clipped_samples == 0);
    const auto back = tfwarp_test::read_raw(out);
    CHECK(back.format == (SF_FORMAT_WAV | SF_FORMAT_PCM_16));
    CHECK(back.samples == samples);
    CHECK(dir.temp_leftovers().empty());
}

TEST_CASE("the identity warp returns a 16-bit WAV bit-exact", "[audio_file]") {
    TempDir dir;
    const auto samples = tfwarp_test::harmonic_pcm16(20000, 2, 22050, 180.0);
    const std::string in = dir.file("in.wav");
    tfwarp_test::write_raw(in, SF_FORMAT_WAV | SF_FORMAT_PCM_16, 22050, 2, samples);
    const av::AudioFile a = av::read_audio_file(in);
    const warp::Partition p = warp::make_uniform_partition(a.track.frames(), 441, 128);
    const warp::Track same = warp::apply_plan(a.track, warp::make_identity_plan(p));
    const std::string out = dir.file("out.wav");
    av::write_audio_file(out, same, a.format);
    CHECK(tfwarp_test::read_raw(out).samples == samples);
}

TEST_CASE("24-bit PCM in WAV, AIFF and FLAC round-trips bit for bit", "[audio_file]") {
    TempDir dir;
    const auto samples = random_pcm24(3000, 1, 11);
    for (const auto& [name, format] :
         std::vector<std::pair<std::string, int>>{{"a.wav", SF_FORMAT_WAV | SF_FORMAT_PCM_24},
                                                  {"a.aiff", SF_FORMAT_AIFF | SF_FORMAT_PCM_24},
                                                  {"a.flac", SF_FORMAT_FLAC | SF_FORMAT_PCM_24}}) {
        INFO(name);
        const std::string in = dir.file("in-" + name);
        tfwarp_test::write_raw(in, format, 48000, 1, samples);
        const av::AudioFile a = av::read_audio_file(in);
        CHECK(a.format.sndfile_format == format);
        const std::string out = dir.file("out-" + name);
        av::write_audio_file(out, a.track, a.format);
        const auto back = tfwarp_test::read_raw(out);
        CHECK(back.format == format);
        CHECK(back.rate == 48000);
        CHECK(back.samples == samples);
    }
}

TEST_CASE("WAV, FLAC, OGG and AIFF keep rate, channels and sample format", "[audio_file]") {
    TempDir dir;
    struct Case {
        std::string name;
        int format;
        int rate, channels;
    };
    const std::vector<Case> cases = {
        {"s16.wav", SF_FORMAT_WAV | SF_FORMAT_PCM_16, 44100, 2},
        {"u8.wav", SF_FORMAT_WAV | SF_FORMAT_PCM_U8, 8000, 1},
        {"f32.wav", SF_FORMAT_WAV | SF_FORMAT_FLOAT, 96000, 3},
        {"s16.flac", SF_FORMAT_FLAC | SF_FORMAT_PCM_16, 32000, 2},
        {"s16.aif", SF_FORMAT_AIFF | SF_FORMAT_PCM_16, 11025, 1},
        {"v.ogg", SF_FORMAT_OGG | SF_FORMAT_VORBIS, 44100, 2},
    };
    for (const auto& c : cases) {
        INFO(c.name);
        const std::string in = dir.file("in-" + c.name);
        std::vector<float> x(4000 * c.channels);
        for (std::size_t i = 0; i < x.size(); ++i) x[i] = 0.5f * static_cast<float>(std::sin(0.01 * i));
        tfwarp_test::write_raw_float(in, c.format, c.rate, c.channels, x);

        const av::AudioFile a = av::read_audio_file(in);
        CHECK(a.format.sndfile_format == c.format);
        CHECK(a.track.rate == c.rate);
        CHECK(a.track.channel_count() == static_cast<std::size_t>(c.channels));
        CHECK(a.track.frames() >= 3000);

        const std::string out = dir.file("out-" + c.name);
        av::write_audio_file(out, a.track, a.format);
        const auto back = tfwarp_test::read_raw(out);
        CHECK(back.format == c.format);
        CHECK(back.rate == c.rate);
        CHECK(back.channels == c.channels);
        const av::AudioFile b = av::read_audio_file(out);
        if ((c.format & SF_FORMAT_SUBMASK) != SF_FORMAT_VORBIS) {
            CHECK(b.track.channels == a.track.channels);
        } else {
            // Lossy: the same length, the same signal within codec error.
            REQUIRE(b.track.frames() == a.track.frames());
            double err = 0, energy = 0;
            for (std::size_t i = 0; i < a.track.frames(); ++i) {
                err += std::pow(b.track.channels[0][i] - a.track.channels[0][i], 2);
                energy += std::pow(a.track.channels[0][i], 2);
            }
            CHECK(err < 0.01 * energy);
        }

        const av::AudioInfo info = av::probe_audio_file(in);
        CHECK(info.rate == c.rate);
        CHECK(info.channels == static_cast<std::size_t>(c.channels));
        CHECK(info.frames == a.track.frames());
        CHECK(info.seconds == Approx(static_cast<double>(info.frames) / c.rate));
        CHECK_FALSE(info.format_name.empty());
    }
}

TEST_CASE("the output container follows the extension, keeping what the sample type can", "[audio_file]") {
    const av::AudioFormat s16{SF_FORMAT_WAV | SF_FORMAT_PCM_16};
    const av::AudioFormat s24{SF_FORMAT_WAV | SF_FORMAT_PCM_24};
    const av::AudioFormat f32{SF_FORMAT_WAV | SF_FORMAT_FLOAT};
    const av::AudioFormat vorbis{SF_FORMAT_OGG | SF_FORMAT_VORBIS};
    CHECK(av::audio_format_for_path("x.flac", s16).sndfile_format == (SF_FORMAT_FLAC | SF_FORMAT_PCM_16));
    CHECK(av::audio_format_for_path("x.FLAC", s24).sndfile_format == (SF_FORMAT_FLAC | SF_FORMAT_PCM_24));
    CHECK(av::audio_format_for_path("x.flac", f32).sndfile_format == (SF_FORMAT_FLAC | SF_FORMAT_PCM_24));
    CHECK(av::audio_format_for_path("x.ogg", s16).sndfile_format == (SF_FORMAT_OGG | SF_FORMAT_VORBIS));
    CHECK(av::audio_format_for_path("x.wav", vorbis).sndfile_format == (SF_FORMAT_WAV | SF_FORMAT_PCM_16));
    CHECK(av::audio_format_for_path("x.aiff", f32).sndfile_format == (SF_FORMAT_AIFF | SF_FORMAT_FLOAT));
    CHECK(av::audio_format_for_path("x.wav", {SF_FORMAT_WAVEX | SF_FORMAT_PCM_24}).sndfile_format ==
          (SF_FORMAT_WAVEX | SF_FORMAT_PCM_24));
    CHECK(av::audio_format_for_path("x.wav").sndfile_format == (SF_FORMAT_WAV | SF_FORMAT_PCM_16));
    // Any other extension is an error, whatever the input was.
    CHECK_THROWS_AS(av::audio_format_for_path("x.raw", s24), av::Error);
    CHECK_THROWS_AS(av::audio_format_for_path("x.mp3", s16), av::Error);
    CHECK_THROWS_AS(av::audio_format_for_path("wav"), av::Error);
    CHECK(av::audio_format_name(s16) == "WAV, 16-bit PCM");
}

TEST_CASE("writing counts and clamps samples beyond full scale", "[audio_file]") {
    TempDir dir;
    warp::Track t = warp::make_track(1, 6, 8000);
    t.channels[0] = {0.0f, 1.0f, -1.0f, 1.5f, -2.0f, 0.5f};
    const std::string out = dir.file("clip.wav");
    const av::AudioWriteResult w = av::write_audio_file(out, t, {SF_FORMAT_WAV | SF_FORMAT_PCM_16});
    CHECK(w.clipped_samples == 3);  // +1.0 rounds to 32768, which clamps too
    const auto back = tfwarp_test::read_raw(out);
    REQUIRE(back.samples.size() == 6);
    CHECK(back.samples[1] / 65536 == 32767);
    CHECK(back.samples[2] / 65536 == -32768);
    CHECK(back.samples[3] / 65536 == 32767);
    CHECK(back.samples[4] / 65536 == -32768);

    // Float files hold anything.
    const av::AudioWriteResult wf =
        av::write_audio_file(dir.file("f.wav"), t, {SF_FORMAT_WAV | SF_FORMAT_FLOAT});
    CHECK(wf.clipped_samples == 0);
    CHECK(av::read_audio_file(dir.file("f.wav")).track.channels[0][4] == -2.0f);
}

TEST_CASE("every channel layout and depth rounds and clamps each sample as nearbyint and a clamp would",
          "[audio_file]") {
    // Mono, stereo (quantised frame by frame) and three channels (channel by channel); blocks
    // that stay under 0.99 of full scale and blocks with NaN, infinities and overloads.
    TempDir dir;
    std::mt19937 rng(7);
    std::normal_distribution<float> quiet(0.0f, 0.2f);
    for (const int channels : {1, 2, 3}) {
        for (const bool loud : {false, true}) {
            warp::Track t = warp::make_track(static_cast<std::size_t>(channels), 20000, 8000);
            for (auto& c : t.channels)
                for (float& v : c) v = std::clamp(quiet(rng), -0.9f, 0.9f) * (loud ? 6.0f : 1.0f);
            if (loud) {
                t.channels.back()[3] = std::nanf("");
                t.channels.back()[4] = INFINITY;
                t.channels.front()[5] = -INFINITY;
                t.channels.front()[6] = 1.0f;
                t.channels.front()[7] = -1.0f;
            }
            for (const int bits : {16, 24, 32}) {
                const int type = bits == 16   ? SF_FORMAT_PCM_16
                                 : bits == 24 ? SF_FORMAT_PCM_24
                                              : SF_FORMAT_PCM_32;
                const std::string out =
                    dir.file("q" + std::to_string(channels) + std::to_string(bits) + ".wav");
                const av::AudioWriteResult w = av::write_audio_file(out, t, {SF_FORMAT_WAV | type});
                const double scale = std::ldexp(1.0, bits - 1);
                std::size_t clipped = 0, wrong = 0;
                const auto back = tfwarp_test::read_raw(out);
                REQUIRE(back.samples.size() == t.frames() * static_cast<std::size_t>(channels));
                for (std::size_t f = 0; f < t.frames(); ++f)
                    for (int c = 0; c < channels; ++c) {
                        double r = std::nearbyint(
                            static_cast<double>(t.channels[static_cast<std::size_t>(c)][f]) * scale);
                        if (!(r >= -scale && r <= scale - 1.0)) {
                            ++clipped;
                            r = std::isnan(r) ? 0.0 : std::clamp(r, -scale, scale - 1.0);
                        }
                        const long long expect = static_cast<long long>(r) * (1LL << (32 - bits));
                        wrong += back.samples[f * static_cast<std::size_t>(channels) +
                                              static_cast<std::size_t>(c)] != expect;
                    }
                CAPTURE(channels, loud, bits);
                CHECK(wrong == 0);
                CHECK(w.clipped_samples == clipped);
                CHECK((clipped > 0) == loud);
            }
        }
    }
}

TEST_CASE("a writer told to expect more frames than it gets writes the same file and keeps no extra space",
          "[audio_file]") {
    TempDir dir;
    warp::Track t = warp::make_track(2, 300000, 44100);  // 2.4 MB of 32-bit samples
    for (std::size_t i = 0; i < t.frames(); ++i)
        t.channels[i % 2][i] = 0.5f * std::sin(0.01f * static_cast<float>(i));
    const av::AudioFormat f32{SF_FORMAT_WAV | SF_FORMAT_PCM_32};
    const std::string plain = dir.file("plain.wav"), hinted = dir.file("hinted.wav");
    av::write_audio_file(plain, t, f32);
    {
        av::AudioWriter w(hinted, f32, 2, 44100);
        w.reserve(3 * t.frames());
        w.write(t.channels, 0, t.frames());
        w.finish();
    }
    const auto bytes = [](const std::string& p) {
        std::ifstream in(p, std::ios::binary);
        return std::string(std::istreambuf_iterator<char>(in), {});
    };
    CHECK(bytes(hinted) == bytes(plain));
    struct stat st {};
    REQUIRE(stat(hinted.c_str(), &st) == 0);
    CHECK(st.st_blocks * 512 <= st.st_size + 65536);
}

TEST_CASE("+1.0 into 16 bits is counted as clipped only because 32768 does not fit", "[audio_file]") {
    TempDir dir;
    warp::Track t = warp::make_track(1, 2, 8000);
    t.channels[0] = {32767.0f / 32768.0f, -1.0f};
    CHECK(av::write_audio_file(dir.file("ok.wav"), t).clipped_samples == 0);
}

TEST_CASE("reading a missing, empty, non-audio, truncated file or a folder names the problem",
          "[audio_file]") {
    TempDir dir;
    const std::string missing = dir.file("missing.wav");
    CHECK_THROWS_WITH(av::read_audio_file(missing), missing + ": no such file");

    const std::string empty = dir.file("empty.wav");
    std::ofstream(empty).close();
    CHECK_THROWS_WITH(av::read_audio_file(empty), empty + ": file is empty");

    const std::string text = dir.file("text.wav");
    std::ofstream(text) << "this is not audio, just text renamed to .wav\n";
    CHECK_THROWS_AS(av::read_audio_file(text), av::Error);
    CHECK_THROWS_WITH(av::read_audio_file(text), Catch::StartsWith(text + ": not a readable audio file"));
    CHECK_THROWS_WITH(av::probe_audio_file(text), Catch::StartsWith(text + ": "));

    CHECK_THROWS_WITH(av::read_audio_file(dir.path()), Catch::StartsWith(dir.path() + ": is a directory"));

    // A WAV cut off in the middle of its data.
    const std::string full = dir.file("full.wav");
    tfwarp_test::write_raw(full, SF_FORMAT_WAV | SF_FORMAT_PCM_16, 8000, 1,
                           tfwarp_test::random_pcm16(4000, 1, 3));
    const std::string cut = dir.file("cut.wav");
    {
        std::ifstream src(full, std::ios::binary);
        std::string bytes((std::istreambuf_iterator<char>(src)), std::istreambuf_iterator<char>());
        std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
    }
    CHECK_THROWS_WITH(av::read_audio_file(cut), Catch::StartsWith(cut + ": truncated"));

    // A header with no samples after it.
    const std::string none = dir.file("none.wav");
    tfwarp_test::write_raw(none, SF_FORMAT_WAV | SF_FORMAT_PCM_16, 8000, 1, {});
    CHECK_THROWS_WITH(av::read_audio_file(none), none + ": contains no audio samples");
}

TEST_CASE("a failed write leaves neither the output nor a temporary file", "[audio_file]") {
    TempDir dir;
    warp::Track t = warp::make_track(2, 100, 44100);
    t.channels[1].resize(50);  // ragged channels cannot be written
    CHECK_THROWS_AS(av::write_audio_file(dir.file("bad.wav"), t), av::Error);
    warp::Track odd_rate = warp::make_track(1, 100, 44100.5);
    CHECK_THROWS_AS(av::write_audio_file(dir.file("bad.wav"), odd_rate), av::Error);
    warp::Track ok = warp::make_track(1, 100, 44100);
    CHECK_THROWS_AS(av::write_audio_file(dir.file("missing/out.wav"), ok), av::Error);
    CHECK(dir.entries().empty());
    CHECK_FALSE(exists(dir.file("bad.wav")));
}

TEST_CASE("read_audio_memory gives the same track as reading the file, and the same errors", "[audio_file]") {
    TempDir dir;
    const std::string path = dir.file("in.wav");
    tfwarp_test::write_raw(path, SF_FORMAT_WAV | SF_FORMAT_PCM_24, 22050, 2, random_pcm24(5000, 2, 7));
    std::ifstream f(path, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    const av::AudioFile from_file = av::read_audio_file(path);
    const av::AudioFile from_memory = av::read_audio_memory(bytes.data(), bytes.size(), "mem.wav");
    CHECK(from_memory.track.rate == from_file.track.rate);
    CHECK(from_memory.track.channels == from_file.track.channels);
    CHECK(from_memory.format.sndfile_format == from_file.format.sndfile_format);

    CHECK_THROWS_WITH(av::read_audio_memory(bytes.data(), 0, "mem.wav"), "mem.wav: file is empty");
    CHECK_THROWS_WITH(av::read_audio_memory("not audio", 9, "mem.wav"),
                      Catch::StartsWith("mem.wav: not a readable audio file"));
    CHECK_THROWS_WITH(av::read_audio_memory(bytes.data(), bytes.size() / 2, "mem.wav"),
                      Catch::StartsWith("mem.wav: truncated"));
}
