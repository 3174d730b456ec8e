// av::Mp4Writer, checked from outside with ffprobe and ffmpeg: codecs, every frame decodable,
// audio and video ending together, moov ahead of mdat, the mpeg4 fallback, odd sizes, no
// file left behind on failure, and an event in frame k heard at k / fps.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <vector>

#include "av/error.hpp"
#include "av/media_audio.hpp"
#include "av/mp4_writer.hpp"
#include "media_fixtures.hpp"

using media_fixtures::capture;
using media_fixtures::quote;
using media_fixtures::TempDir;

namespace {

nlohmann::json ffprobe(const std::string& path) {
    return nlohmann::json::parse(
        capture("ffprobe -v error -count_frames -show_streams -show_format -of json " + quote(path)));
}

const nlohmann::json* stream_of(const nlohmann::json& probe, const std::string& type) {
    for (const auto& s : probe["streams"])
        if (s["codec_type"] == type) return &s;
    return nullptr;
}

double number(const nlohmann::json& s, const char* key) { return std::stod(s[key].get<std::string>()); }

// Top-level MP4 boxes in file order.
std::vector<std::string> top_level_boxes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::vector<std::string> types;
    uint64_t at = 0;
    const uint64_t end = std::filesystem::file_size(path);
    while (at + 8 <= end) {
        unsigned char h[16];
        in.seekg(static_cast<std::streamoff>(at));
        in.read(reinterpret_cast<char*>(h), 8);
        uint64_t size = (uint64_t{h[0]} << 24) | (uint64_t{h[1]} << 16) | (uint64_t{h[2]} << 8) | h[3];
        types.emplace_back(reinterpret_cast<char*>(h + 4), 4);
        if (size == 1) {
            in.read(reinterpret_cast<char*>(h + 8), 8);
            size = 0;
            for (int i = 8; i < 16; ++i) size = (size << 8) | h[i];
        } else if (size == 0) {
            size = end - at;
        }
        if (size < 8) break;
        at += size;
    }
    return types;
}

std::ptrdiff_t position(const std::vector<std::string>& v, const std::string& s) {
    auto it = std::find(v.begin(), v.end(), s);
    return it == v.end() ? -1 : it - v.begin();
}

// A moving gradient so the encoder has something to code.
std::vector<uint8_t> picture(int w, int h, int64_t frame) {
    std::vector<uint8_t> px(static_cast<std::size_t>(w) * h * 4);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            uint8_t* p = &px[(static_cast<std::size_t>(y) * w + x) * 4];
            p[0] = static_cast<uint8_t>(x + frame * 3);
            p[1] = static_cast<uint8_t>(y * 2);
            p[2] = static_cast<uint8_t>(128 + frame);
            p[3] = 255;
        }
    return px;
}

// Writes `frames` video frames and `audio_seconds` of a 440 Hz tone, interleaved the way a
// renderer would (one frame's worth of audio per picture, the rest after).
void write_clip(const av::Mp4WriterParams& params, int frames, double audio_seconds) {
    av::Mp4Writer w(params);
    const auto total = static_cast<int64_t>(std::llround(audio_seconds * params.audio_rate));
    std::vector<std::vector<float>> tone(static_cast<std::size_t>(params.audio_channels));
    for (auto& ch : tone) {
        ch.resize(static_cast<std::size_t>(total));
        for (int64_t i = 0; i < total; ++i)
            ch[i] = 0.3f * static_cast<float>(std::sin(2 * M_PI * 440.0 * i / params.audio_rate));
    }
    std::vector<const float*> planes(tone.size());
    int64_t sent = 0;
    auto send = [&](int64_t upto) {
        upto = std::min(upto, total);
        if (upto <= sent || tone.empty()) return;
        for (std::size_t c = 0; c < tone.size(); ++c) planes[c] = tone[c].data() + sent;
        w.write_audio(planes.data(), static_cast<int>(upto - sent));
        sent = upto;
    };
    for (int f = 0; f < frames; ++f) {
        std::vector<uint8_t> px = picture(params.width, params.height, f);
        w.write_video_frame(px.data(), 4 * params.width);
        send(static_cast<int64_t>((f + 1) * params.audio_rate * double(params.fps.den) / params.fps.num));
    }
    send(total);
    w.finish();
}

}  // namespace

TEST_CASE("Mp4Writer writes H.264 and AAC that end together with every frame decodable", "[mp4_writer]") {
    av::quiet_ffmpeg_log();
    struct Case {
        const char* name;
        av::Rational fps;
        int frames;
        double audio_seconds;
        int channels;
    };
    const Case cases[] = {
        {"24 fps, short audio padded", {24, 1}, 48, 1.7, 2},
        {"29.97 fps, long audio cut", {30000, 1001}, 61, 3.0, 1},
        {"60 fps, exact audio", {60, 1}, 90, 1.5, 2},
    };
    TempDir dir;
    for (const Case& c : cases) {
        DYNAMIC_SECTION(c.name) {
            av::Mp4WriterParams p;
            p.path = dir.file("clip.mp4");
            p.width = 160;
            p.height = 90;
            p.fps = c.fps;
            p.audio_rate = 44100;
            p.audio_channels = c.channels;
            write_clip(p, c.frames, c.audio_seconds);

            nlohmann::json probe = ffprobe(p.path);
            const nlohmann::json* v = stream_of(probe, "video");
            const nlohmann::json* a = stream_of(probe, "audio");
            REQUIRE(v);
            REQUIRE(a);
            CHECK((*v)["codec_name"] == "h264");
            CHECK((*v)["pix_fmt"] == "yuv420p");
            CHECK((*v)["width"] == 160);
            CHECK((*v)["height"] == 90);
            CHECK(std::stoi((*v)["nb_read_frames"].get<std::string>()) == c.frames);
            CHECK((*a)["codec_name"] == "aac");
            CHECK((*a)["channels"] == c.channels);
            CHECK(std::stoi((*a)["sample_rate"].get<std::string>()) == 44100);
            const double want = c.frames * double(c.fps.den) / c.fps.num;
            CHECK(number(*v, "duration") == Approx(want).margin(0.001));
            CHECK(std::fabs(number(*a, "duration") - number(*v, "duration")) <= 0.025);
            CHECK(number(*v, "start_time") == Approx(0.0).margin(0.001));
            CHECK(number(*a, "start_time") == Approx(0.0).margin(0.001));

            // Our own decoder sees the audio end with the video too.
            av::DecodedAudio back = av::decode_audio(p.path);
            CHECK(back.track.seconds() == Approx(want).margin(0.001));

            std::vector<std::string> boxes = top_level_boxes(p.path);
            INFO("boxes: " << nlohmann::json(boxes).dump());
            REQUIRE(position(boxes, "moov") >= 0);
            REQUIRE(position(boxes, "mdat") >= 0);
            CHECK(position(boxes, "moov") < position(boxes, "mdat"));
        }
    }
}

TEST_CASE("Mp4Writer falls back to the mpeg4 encoder and rounds odd sizes down to even", "[mp4_writer]") {
    av::quiet_ffmpeg_log();
    TempDir dir;
    for (const char* codec : {"mpeg4", "libx264"}) {
        DYNAMIC_SECTION(codec) {
            av::Mp4WriterParams p;
            p.path = dir.file("odd.mp4");
            p.width = 101;
            p.height = 75;
            p.fps = {25, 1};
            p.audio_rate = 48000;
            p.audio_channels = 1;
            p.video_codec = codec;
            {
                av::Mp4Writer w(p);
                CHECK(w.width() == 100);
                CHECK(w.height() == 74);
            }
            write_clip(p, 30, 1.2);
            nlohmann::json probe = ffprobe(p.path);
            const nlohmann::json* v = stream_of(probe, "video");
            REQUIRE(v);
            CHECK((*v)["codec_name"] == (std::string(codec) == "mpeg4" ? "mpeg4" : "h264"));
            CHECK((*v)["width"] == 100);
            CHECK((*v)["height"] == 74);
            CHECK(std::stoi((*v)["nb_read_frames"].get<std::string>()) == 30);
            const nlohmann::json* a = stream_of(probe, "audio");
            REQUIRE(a);
            CHECK(std::fabs(number(*a, "duration") - number(*v, "duration")) <= 0.025);
            std::vector<std::string> boxes = top_level_boxes(p.path);
            CHECK(position(boxes, "moov") < position(boxes, "mdat"));
        }
    }
}

TEST_CASE("Mp4Writer without audio writes a single video stream", "[mp4_writer]") {
    av::quiet_ffmpeg_log();
    TempDir dir;
    av::Mp4WriterParams p;
    p.path = dir.file("silent.mp4");
    p.width = 64;
    p.height = 64;
    p.fps = {30, 1};
    p.audio_channels = 0;
    write_clip(p, 10, 0.0);
    nlohmann::json probe = ffprobe(p.path);
    REQUIRE(probe["streams"].size() == 1);
    CHECK(std::stoi(probe["streams"][0]["nb_read_frames"].get<std::string>()) == 10);
}

TEST_CASE("Mp4Writer leaves no file when not finished and rejects bad parameters", "[mp4_writer]") {
    av::quiet_ffmpeg_log();
    TempDir dir;
    const std::string out = dir.file("never.mp4");
    {
        av::Mp4WriterParams p;
        p.path = out;
        p.width = 64;
        p.height = 48;
        p.audio_channels = 2;
        av::Mp4Writer w(p);
        std::vector<uint8_t> px = picture(64, 48, 0);
        w.write_video_frame(px.data(), 64 * 4);
    }
    CHECK_FALSE(std::filesystem::exists(out));
    CHECK(std::filesystem::is_empty(std::filesystem::path(out).parent_path()));

    av::Mp4WriterParams p;
    p.path = out;
    p.width = 1;
    CHECK_THROWS_AS(av::Mp4Writer(p), av::Error);
    p.width = 64;
    p.video_codec = "no-such-encoder";
    CHECK_THROWS_WITH(av::Mp4Writer(p), Catch::Matchers::StartsWith(out + ": video encoder"));
    p.video_codec = "libx264";
    p.fps = {0, 1};
    CHECK_THROWS_AS(av::Mp4Writer(p), av::Error);
    p.fps = {30, 1};
    p.path = dir.file("no-such-folder/x.mp4");
    CHECK_THROWS_AS(av::Mp4Writer(p), av::Error);
    CHECK(std::filesystem::is_empty(std::filesystem::path(out).parent_path()));

    p.path = out;
    av::Mp4Writer empty(p);
    CHECK_THROWS_WITH(empty.finish(), out + ": no video frames to write");
}

TEST_CASE("Mp4Writer keeps a flash in frame k and a click at k / fps at the same time", "[mp4_writer]") {
    av::quiet_ffmpeg_log();
    TempDir dir;
    for (av::Rational fps : {av::Rational{25, 1}, av::Rational{30000, 1001}}) {
        DYNAMIC_SECTION(fps.num << "/" << fps.den) {
            const int frames = 60, flash = 37, w = 96, h = 64, rate = 48000;
            av::Mp4WriterParams p;
            p.path = dir.file("sync.mp4");
            p.width = w;
            p.height = h;
            p.fps = fps;
            p.audio_rate = rate;
            p.audio_channels = 1;
            const double t_flash = flash * double(fps.den) / fps.num;
            {
                av::Mp4Writer writer(p);
                std::vector<float> audio(
                    static_cast<std::size_t>(std::llround(frames * double(fps.den) / fps.num * rate)), 0.0f);
                const auto click = static_cast<std::size_t>(std::llround(t_flash * rate));
                for (std::size_t i = click; i < click + 24; ++i) audio[i] = 0.9f;  // 0.5 ms
                const float* plane = audio.data();
                writer.write_audio(&plane, static_cast<int>(audio.size()));
                for (int f = 0; f < frames; ++f) {
                    std::vector<uint8_t> px(static_cast<std::size_t>(w) * h * 4, f == flash ? 255 : 16);
                    writer.write_video_frame(px.data(), 4 * w);
                }
                writer.finish();
            }

            std::string gray = capture("ffmpeg -nostdin -v error -i " + quote(p.path) +
                                       " -fps_mode passthrough -f rawvideo -pix_fmt gray -");
            REQUIRE(gray.size() == static_cast<std::size_t>(frames) * w * h);
            int brightest = -1;
            double best = -1.0;
            for (int f = 0; f < frames; ++f) {
                double sum = 0;
                for (int i = 0; i < w * h; ++i)
                    sum += static_cast<unsigned char>(gray[static_cast<std::size_t>(f) * w * h + i]);
                if (sum > best) {
                    best = sum;
                    brightest = f;
                }
            }
            CHECK(brightest == flash);

            av::DecodedAudio a = av::decode_audio(p.path);
            const std::vector<float>& x = a.track.channels.at(0);
            std::size_t peak = 0;
            for (std::size_t i = 0; i < x.size(); ++i)
                if (std::fabs(x[i]) > std::fabs(x[peak])) peak = i;
            const double t_click = static_cast<double>(peak) / a.track.rate;
            CHECK(std::fabs(t_click - t_flash) <= 0.002);
            // The click falls inside the flash frame's display interval.
            CHECK(static_cast<int>(std::floor(t_click * fps.num / fps.den + 0.01)) == brightest);
        }
    }
}
