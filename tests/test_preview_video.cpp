// tfwarp preview --video: the film's picture in the preview, checked from outside with ffmpeg.
// A colour change at a known film time shows in the preview frame at that time (also when the
// film's frame rate varies, so frames are found by timestamp, not by index); a rotated film is
// drawn as ffmpeg itself turns it upright; a CSV mouth track opens the face's mouth; bad films
// fail with one line and leave nothing behind.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "av/audio_file.hpp"
#include "av/film.hpp"
#include "media_fixtures.hpp"
#include "preview_fixtures.hpp"

using media_fixtures::capture;
using media_fixtures::quote;
using media_fixtures::TempDir;
using preview_fixtures::tfwarp;

namespace {

constexpr int kWidth = 480, kHeight = 270;

// A film of `seconds_red` red seconds then blue ones, through `filter` (after the concat).
void make_colour_film(const std::string& path, const std::string& red, const std::string& blue,
                      const std::string& filter = "", const std::string& options = "") {
    const std::string graph = "color=c=red:s=160x120:" + red + "[a];color=c=blue:s=160x120:" + blue +
                              "[b];[a][b]concat=n=2:v=1:a=0" + filter + "[v]";
    REQUIRE(media_fixtures::run("ffmpeg -v error -filter_complex \"" + graph + "\" -map \"[v]\" " + options +
                                " -c:v libx264 -pix_fmt yuv420p " + quote(path)) == 0);
}

// The decoded frames of `mp4` as RGB24, kWidth x kHeight each.
std::string rgb_frames(const std::string& mp4) {
    return capture("ffmpeg -v error -i " + quote(mp4) + " -f rawvideo -pix_fmt rgb24 -");
}

struct Rgb {
    int r, g, b;
};

Rgb pixel(const std::string& frames, std::size_t frame, int x, int y, int width = kWidth,
          int height = kHeight) {
    const std::size_t at = ((frame * height + y) * width + x) * 3;
    return Rgb{static_cast<unsigned char>(frames[at]), static_cast<unsigned char>(frames[at + 1]),
               static_cast<unsigned char>(frames[at + 2])};
}

bool is_red(Rgb c) { return c.r > 180 && c.g < 70 && c.b < 70; }
bool is_blue(Rgb c) { return c.b > 180 && c.r < 70 && c.g < 70; }

// Pixels of one frame that `test` accepts, with the mean of their coordinates.
struct Blob {
    int count = 0;
    double x = 0, y = 0;
    int x0 = kWidth, x1 = -1, y0 = kHeight, y1 = -1;
};

// Columns [from_x, kWidth) only.
template <class Test>
Blob find(const std::string& frames, std::size_t frame, Test test, int from_x = 0) {
    Blob b;
    for (int y = 0; y < kHeight; ++y)
        for (int x = from_x; x < kWidth; ++x)
            if (test(pixel(frames, frame, x, y))) {
                ++b.count;
                b.x += x;
                b.y += y;
                b.x0 = std::min(b.x0, x);
                b.x1 = std::max(b.x1, x);
                b.y0 = std::min(b.y0, y);
                b.y1 = std::max(b.y1, y);
            }
    if (b.count) b.x /= b.count, b.y /= b.count;
    return b;
}

std::string size_arg() {
    return " --size " + std::to_string(kWidth) + "x" + std::to_string(kHeight) + " --quiet";
}

}  // namespace

TEST_CASE("preview --video: the frame at a film time shows the film's picture at that time", "[preview]") {
    TempDir dir;
    const std::string film = dir.file("film.mp4"), wav = dir.file("dub.wav"), out = dir.file("out.mp4");
    make_colour_film(film, "r=25:d=1", "r=25:d=1");
    av::write_audio_file(wav, preview_fixtures::click_track(2.5, 1.0));
    REQUIRE(tfwarp("preview " + quote(out) + " --video " + quote(film) + " --audio " + quote(wav) +
                   size_arg()) == 0);
    const auto p =
        nlohmann::json::parse(capture("ffprobe -v error -select_streams v -count_frames -show_entries "
                                      "stream=r_frame_rate,nb_read_frames -of json " +
                                      quote(out)));
    CHECK(p["streams"][0]["r_frame_rate"] == "25/1");  // the film's rate
    CHECK(p["streams"][0]["nb_read_frames"] == "63");  // ceil(2.5 s of audio x 25)
    const std::string frames = rgb_frames(out);
    REQUIRE(frames.size() == 63u * kWidth * kHeight * 3);
    // Red up to the change at 1 s, blue from frame 25 on, and the last picture held after the film.
    for (std::size_t k : {0u, 12u, 24u}) {
        INFO("frame " << k);
        CHECK(find(frames, k, is_red).count > 10000);
        CHECK(find(frames, k, is_blue).count == 0);
    }
    for (std::size_t k : {25u, 40u, 62u}) {
        INFO("frame " << k);
        CHECK(find(frames, k, is_blue).count > 10000);
        CHECK(find(frames, k, is_red).count == 0);
    }
    // Scaled to fit its panel with its 4:3 aspect kept.
    const Blob red = find(frames, 0, is_red);
    CHECK(static_cast<double>(red.x1 - red.x0 + 1) / (red.y1 - red.y0 + 1) == Approx(4.0 / 3).epsilon(0.03));
}

TEST_CASE("preview --video: a variable frame rate film is shown by its timestamps", "[preview]") {
    TempDir dir;
    const std::string film = dir.file("vfr.mp4"), wav = dir.file("dub.wav"), out = dir.file("out.mp4");
    // Ten red frames 0.1 s apart, then blue frames 0.04 s apart from 1 s on: by index, frame 10
    // (0.4 s at 25 fps) would already be blue.
    make_colour_film(film, "r=25:d=0.4", "r=25:d=1",
                     ",settb=1/100,setpts='if(lt(N\\,10)\\,N*10\\,100+(N-10)*4)'",
                     "-fps_mode vfr -enc_time_base 1:1000");
    REQUIRE(av::probe_film_video(film).variable_rate);
    // The audio sets the length: this MP4 gives its last frame no duration.
    av::write_audio_file(wav, preview_fixtures::click_track(2.0, 1.0));
    REQUIRE(tfwarp("preview " + quote(out) + " --video " + quote(film) + " --audio " + quote(wav) +
                   " --fps 25" + size_arg()) == 0);
    const std::string frames = rgb_frames(out);
    REQUIRE(frames.size() == 50u * kWidth * kHeight * 3);
    for (std::size_t k = 0; k < 50; ++k) {
        INFO("frame " << k);
        if (k < 25)
            CHECK(find(frames, k, is_red).count > 10000);
        else
            CHECK(find(frames, k, is_blue).count > 10000);
    }
}

TEST_CASE("preview --video: a film with rotation metadata is drawn upright, as ffmpeg shows it",
          "[preview]") {
    TempDir dir;
    const std::string plain = dir.file("plain.mp4"), film = dir.file("rot.mp4"), out = dir.file("out.mp4");
    // Red left half, blue right half; the rotation only in the container, as phones write it.
    REQUIRE(media_fixtures::run("ffmpeg -v error -filter_complex \"color=c=red:s=80x120:r=25:d=1[l];"
                                "color=c=blue:s=80x120:r=25:d=1[r];[l][r]hstack,format=yuv420p[v]\" "
                                "-map \"[v]\" -c:v libx264 " +
                                quote(plain)) == 0);
    REQUIRE(media_fixtures::run("ffmpeg -v error -i " + quote(plain) + " -c copy -metadata:s:v rotate=90 " +
                                quote(film)) == 0);
    const auto side = nlohmann::json::parse(
        capture("ffprobe -v error -select_streams v:0 -show_entries stream_side_data=rotation -of json " +
                quote(film)));
    REQUIRE(std::abs(side["streams"][0]["side_data_list"][0]["rotation"].get<double>()) == Approx(90));

    // ffmpeg's own upright picture (it turns by the display matrix): 120 wide, 160 high.
    const std::string upright =
        capture("ffmpeg -v error -i " + quote(film) + " -frames:v 1 -f rawvideo -pix_fmt rgb24 -");
    REQUIRE(upright.size() == 120u * 160 * 3);
    const bool red_on_top = is_red(pixel(upright, 0, 60, 20, 120, 160));
    REQUIRE(red_on_top != is_red(pixel(upright, 0, 60, 140, 120, 160)));

    REQUIRE(tfwarp("preview " + quote(out) + " --video " + quote(film) + size_arg()) == 0);
    const std::string frames = rgb_frames(out);
    const Blob red = find(frames, 0, is_red), blue = find(frames, 0, is_blue);
    REQUIRE(red.count > 2000);
    REQUIRE(blue.count > 2000);
    // Portrait (3:4), the halves one above the other, on the sides ffmpeg put them.
    const double w = std::max(red.x1, blue.x1) - std::min(red.x0, blue.x0) + 1;
    const double h = std::max(red.y1, blue.y1) - std::min(red.y0, blue.y0) + 1;
    CHECK(w / h == Approx(0.75).epsilon(0.04));
    CHECK(std::abs(red.x - blue.x) < 3);
    CHECK((red.y < blue.y) == red_on_top);
}

TEST_CASE("preview --motion mouth.csv: the face's mouth opens with the track", "[preview]") {
    TempDir dir;
    const std::string csv = dir.file("mouth.csv"), film = dir.file("film.mp4"), out = dir.file("out.mp4");
    {
        std::ofstream f(csv);
        f << "time,mouth_open\n";
        for (int i = 0; i <= 60; ++i) f << i / 30.0 << "," << i / 60.0 << "\n";  // closed to open in 2 s
    }
    // The dark inside of the mouth: its area grows with the opening.
    auto mouth = [](Rgb c) { return c.r > 50 && c.r < 130 && c.g < 40 && c.b < 50 && c.r > 2 * c.b; };
    REQUIRE(tfwarp("preview " + quote(out) + " --motion " + quote(csv) + " --fps 25" + size_arg()) == 0);
    std::string frames = rgb_frames(out);
    REQUIRE(frames.size() == 51u * kWidth * kHeight * 3);  // ceil(61 frames / 30 fps x 25)
    const int a = find(frames, 5, mouth).count, b = find(frames, 25, mouth).count,
              c = find(frames, 45, mouth).count;
    INFO(a << " " << b << " " << c);
    CHECK(b > 1.3 * a);
    CHECK(c > 1.3 * b);

    // Beside a film, with the dub and the guide: the same track still opens the mouth.
    make_colour_film(film, "r=25:d=1", "r=25:d=1");
    const std::string media = std::string(TFWARP_SOURCE_DIR) + "/media/";
    REQUIRE(tfwarp("preview " + quote(out) + " --video " + quote(film) + " --audio " +
                   quote(media + "dub_take.wav") + " --guide " + quote(media + "guide.wav") + " --motion " +
                   quote(csv) + size_arg()) == 0);
    frames = rgb_frames(out);
    // The face is in the right third; the edges of the film's red picture are mouth-coloured too.
    const int closed = find(frames, 5, mouth, 2 * kWidth / 3).count,
              open = find(frames, 45, mouth, 2 * kWidth / 3).count;
    INFO(closed << " " << open);
    CHECK(closed > 0);
    CHECK(open > 1.3 * closed);
    CHECK(find(frames, 5, is_red).count > 3000);
    CHECK(find(frames, 45, is_blue).count > 3000);
}

TEST_CASE("preview --video: a film without a picture or a missing one fails in one line", "[preview]") {
    TempDir dir;
    const std::string out = dir.file("out.mp4"), wav = dir.file("a.wav");
    av::write_audio_file(wav, preview_fixtures::click_track(1.0, 0.5));
    struct Case {
        std::string args, expect;
    } cases[] = {
        {"--video " + quote(wav) + " --audio " + quote(wav), "no video stream"},
        {"--video " + quote(dir.file("missing.mp4")) + " --audio " + quote(wav), "missing.mp4"},
        {"--video " + quote(wav) + " --guide " + quote(wav), "--guide requires --audio"},
    };
    for (const Case& c : cases) {
        std::string err;
        INFO(c.args);
        CHECK(tfwarp("preview " + quote(out) + " " + c.args + " --quiet", &err) == 2);
        CHECK(err.rfind("tfwarp: error: ", 0) == 0);
        CHECK(std::count(err.begin(), err.end(), '\n') == 1);
        CHECK(err.find(c.expect) != std::string::npos);
    }
    CHECK_FALSE(std::filesystem::exists(out));
}
