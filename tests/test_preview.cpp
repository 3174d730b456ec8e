// tfwarp preview, end to end through the CLI and checked from outside with ffprobe/ffmpeg:
// codecs, one video frame per motion frame, audio and video ending together, an event in the
// motion and a click in the audio landing in the same video frame, the side by side, the
// mpeg4 fallback, and clear errors for bad inputs.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "av/audio_file.hpp"
#include "av/media_audio.hpp"
#include "av/preview.hpp"
#include "media_fixtures.hpp"
#include "preview_fixtures.hpp"

using media_fixtures::capture;
using media_fixtures::quote;
using media_fixtures::TempDir;
using preview_fixtures::tfwarp;

namespace {

nlohmann::json probe(const std::string& path) {
    return nlohmann::json::parse(
        capture("ffprobe -v error -count_frames -show_streams -show_format -of json " + quote(path)));
}

const nlohmann::json& stream(const nlohmann::json& p, const std::string& type) {
    for (const auto& s : p["streams"])
        if (s["codec_type"] == type) return s;
    FAIL("no " << type << " stream");
    throw 0;
}

double num(const nlohmann::json& s, const char* key) { return std::stod(s[key].get<std::string>()); }

// Pixels of rows [y0, y1) that differ by more than 40 grey levels between frames a and b.
int changed_pixels(const std::string& frames, std::size_t w, std::size_t h, std::size_t a, std::size_t b,
                   std::size_t y0, std::size_t y1) {
    int n = 0;
    for (std::size_t y = y0; y < y1; ++y)
        for (std::size_t x = 0; x < w; ++x)
            n += std::abs(static_cast<int>(static_cast<unsigned char>(frames[a * w * h + y * w + x])) -
                          static_cast<int>(static_cast<unsigned char>(frames[b * w * h + y * w + x]))) > 40;
    return n;
}

}  // namespace

TEST_CASE("preview: H.264 + AAC MP4, one video frame per motion frame, A/V ends within 25 ms", "[preview]") {
    TempDir dir;
    const std::string bvh = dir.file("event.bvh"), wav = dir.file("click.wav"), mp4 = dir.file("out.mp4");
    preview_fixtures::write_text(bvh, preview_fixtures::event_bvh(75, 30, 40, 0.8));
    av::write_audio_file(wav, preview_fixtures::click_track(2.5, 40.0 / 30));
    std::string err;
    REQUIRE(tfwarp("preview " + quote(mp4) + " --motion " + quote(bvh) + " --audio " + quote(wav) +
                       " --size 480x270 --quiet",
                   &err) == 0);
    CHECK(err.empty());  // --quiet, and stderr is not a terminal anyway
    const auto p = probe(mp4);
    const auto& v = stream(p, "video");
    const auto& a = stream(p, "audio");
    CHECK(v["codec_name"] == "h264");
    CHECK(v["pix_fmt"] == "yuv420p");
    CHECK(v["width"] == 480);
    CHECK(v["height"] == 270);
    CHECK(v["r_frame_rate"] == "30/1");
    CHECK(v["nb_read_frames"] == "75");
    CHECK(a["codec_name"] == "aac");
    CHECK(num(v, "start_time") == Approx(0.0).margin(1e-9));
    CHECK(num(a, "start_time") == Approx(0.0).margin(1e-9));
    CHECK(num(v, "duration") == Approx(2.5).margin(1e-6));
    CHECK(std::abs(num(a, "duration") - num(v, "duration")) <= 0.025);
}

TEST_CASE("preview: a motion event and an audio click at the same time land in the same video frame",
          "[preview]") {
    TempDir dir;
    const std::string bvh = dir.file("event.bvh"), wav = dir.file("click.wav"), mp4 = dir.file("sync.mp4");
    const int fps = 30, event = 37;
    preview_fixtures::write_text(bvh, preview_fixtures::event_bvh(60, fps, event));
    av::write_audio_file(wav, preview_fixtures::click_track(2.0, static_cast<double>(event) / fps));
    REQUIRE(tfwarp("preview " + quote(mp4) + " --motion " + quote(bvh) + " --audio " + quote(wav) +
                   " --size 480x270 --quiet") == 0);

    // Video: the frame in which the skeleton panel changes (the rows under the panel's text).
    const std::size_t w = 480, h = 270;
    const std::string gray = capture("ffmpeg -v error -i " + quote(mp4) + " -f rawvideo -pix_fmt gray -");
    REQUIRE(gray.size() == 60 * w * h);
    std::vector<int> changed;
    for (std::size_t f = 1; f < 60; ++f)
        if (changed_pixels(gray, w, h, 0, f, 32, 165) > 20) changed.push_back(static_cast<int>(f));
    REQUIRE(changed == std::vector<int>{event});

    // Audio: where the click is in the decoded MP4.
    const av::DecodedAudio d = av::decode_audio(mp4);
    std::size_t peak = 0;
    for (std::size_t i = 0; i < d.track.frames(); ++i)
        if (std::abs(d.track.channels[0][i]) > std::abs(d.track.channels[0][peak])) peak = i;
    const double t_peak = peak / d.track.rate;
    CHECK(t_peak == Approx(static_cast<double>(event) / fps + 0.0005).margin(0.001));
    CHECK(static_cast<int>(std::floor(t_peak * fps)) == event);
}

TEST_CASE(
    "preview: every frame of a 120 Hz motion is a video frame; audio longer than the motion extends the "
    "video",
    "[preview]") {
    TempDir dir;
    const std::string bvh = dir.file("m.bvh"), wav = dir.file("a.wav"), mp4 = dir.file("m.mp4");
    preview_fixtures::write_text(bvh, preview_fixtures::event_bvh(241, 120, 100));
    REQUIRE(tfwarp("preview " + quote(mp4) + " --motion " + quote(bvh) + " --size 320x180 --quiet") == 0);
    auto p = probe(mp4);
    CHECK(stream(p, "video")["nb_read_frames"] == "241");
    CHECK(stream(p, "video")["r_frame_rate"] == "120/1");
    CHECK(p["streams"].size() == 1);

    av::write_audio_file(wav, preview_fixtures::click_track(3.0, 1.0, 44100));
    REQUIRE(tfwarp("preview " + quote(mp4) + " --motion " + quote(bvh) + " --audio " + quote(wav) +
                   " --size 320x180 --quiet") == 0);
    p = probe(mp4);
    CHECK(stream(p, "video")["nb_read_frames"] == "360");
    CHECK(std::abs(num(stream(p, "audio"), "duration") - 3.0) <= 0.025);
}

TEST_CASE("preview: side by side, audio only, the mpeg4 fallback and odd sizes", "[preview]") {
    TempDir dir;
    const std::string a = dir.file("a.bvh"), b = dir.file("b.bvh"), wav = dir.file("a.wav"),
                      mp4 = dir.file("x.mp4");
    preview_fixtures::write_text(a, preview_fixtures::event_bvh(30, 30, 10, 1.0));
    preview_fixtures::write_text(b, preview_fixtures::event_bvh(45, 30, 20, 1.0));
    av::write_audio_file(wav, preview_fixtures::click_track(1.2, 0.5));

    REQUIRE(tfwarp("preview " + quote(mp4) + " --motion " + quote(b) + " --side-by-side " + quote(a) +
                   " --size 641x361 --codec mpeg4 --quiet") == 0);
    auto p = probe(mp4);
    CHECK(stream(p, "video")["codec_name"] == "mpeg4");
    CHECK(stream(p, "video")["width"] == 640);
    CHECK(stream(p, "video")["height"] == 360);
    CHECK(stream(p, "video")["nb_read_frames"] == "45");  // the longer of the two motions

    REQUIRE(tfwarp("preview " + quote(mp4) + " --audio " + quote(wav) + " --quiet") == 0);
    p = probe(mp4);
    CHECK(stream(p, "video")["r_frame_rate"] == "30/1");
    CHECK(stream(p, "video")["nb_read_frames"] == "36");
    CHECK(std::abs(num(stream(p, "audio"), "duration") - num(stream(p, "video"), "duration")) <= 0.025);
}

TEST_CASE("preview: takes the audio of an MP4 and picks a stream with --stream", "[preview]") {
    TempDir dir;
    const std::string src = dir.file("src.mp4"), out = dir.file("out.mp4");
    REQUIRE(
        media_fixtures::run("ffmpeg -v error -f lavfi -i testsrc=size=160x120:rate=25 -f lavfi -i "
                            "sine=f=440:sample_rate=48000 -t 1.5 -c:v libx264 -pix_fmt yuv420p -c:a aac " +
                            quote(src)) == 0);
    REQUIRE(tfwarp("preview " + quote(out) + " --audio " + quote(src) + " --stream 1 --fps 25 --quiet") == 0);
    const auto p = probe(out);
    CHECK(stream(p, "video")["nb_read_frames"] == "38");  // ceil(1.5 s x 25)
    std::string err;
    CHECK(tfwarp("preview " + quote(out) + " --audio " + quote(src) + " --stream 0 --quiet", &err) == 2);
    CHECK(err.find("stream 0 is video") != std::string::npos);
}

TEST_CASE("preview: clear one-line errors for bad inputs, and no output left behind", "[preview]") {
    TempDir dir;
    const std::string bvh = dir.file("m.bvh"), mp4 = dir.file("out.mp4"), bad = dir.file("bad.mp4"),
                      cut = dir.file("cut.m4a"), wav = dir.file("a.wav");
    preview_fixtures::write_text(bvh, preview_fixtures::event_bvh(30, 30, 10));
    preview_fixtures::write_text(bad, "this is not a video");
    REQUIRE(media_fixtures::run("ffmpeg -v error -f lavfi -i sine=f=440:sample_rate=48000 -t 2 -c:a aac " +
                                quote(dir.file("full.m4a"))) == 0);
    const std::string full = capture("cat " + quote(dir.file("full.m4a")));
    preview_fixtures::write_text(cut, full.substr(0, full.size() / 2));

    struct Case {
        std::string args, expect;
    } cases[] = {
        {"preview " + quote(mp4) + " --quiet", "give --motion"},
        {"preview " + quote(mp4) + " --audio " + quote(bad) + " --quiet", bad + ": "},
        {"preview " + quote(mp4) + " --audio " + quote(cut) + " --quiet", cut + ": "},
        {"preview " + quote(mp4) + " --motion " + quote(dir.file("missing.bvh")) + " --quiet", "missing.bvh"},
        {"preview " + quote(dir.file("out.avi")) + " --motion " + quote(bvh), "name it .mp4"},
        {"preview " + quote(mp4) + " --motion " + quote(bvh) + " --size 12x9", "outside"},
        {"preview " + quote(mp4) + " --side-by-side " + quote(bvh), "--side-by-side requires --motion"},
        {"info " + quote(bad), bad + ": "},
        {"info " + quote(cut), cut + ": "},
        {"cycle " + quote(cut), cut + ": "},
    };
    for (const Case& c : cases) {
        std::string err;
        INFO(c.args);
        CHECK(tfwarp(c.args, &err) == 2);
        CHECK(err.rfind("tfwarp: error: ", 0) == 0);
        CHECK(std::count(err.begin(), err.end(), '\n') == 1);
        CHECK(err.find(c.expect) != std::string::npos);
    }
    CHECK_FALSE(std::filesystem::exists(mp4));
}

TEST_CASE("preview: frame rates as fractions", "[preview]") {
    CHECK(av::rational_frame_rate(1 / 0.0083333).num == 120);
    CHECK(av::rational_frame_rate(1 / 0.0333333).den == 1);
    const av::Rational ntsc = av::rational_frame_rate(30000.0 / 1001);
    CHECK(ntsc.num == 30000);
    CHECK(ntsc.den == 1001);
    const av::Rational odd = av::rational_frame_rate(12.345);
    CHECK(odd.num == 12345);
    CHECK(odd.den == 1000);
}
