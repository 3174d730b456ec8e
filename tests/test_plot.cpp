// tfwarp plot: every kind of picture for audio and motion decodes as a PNG of the requested
// size and is not blank; bad requests fail with one clear line.
#include <catch2/catch.hpp>

#include <cairo.h>

#include <string>

#include "av/audio_file.hpp"
#include "media_fixtures.hpp"
#include "preview_fixtures.hpp"
#include "shared_data.hpp"

using media_fixtures::quote;
using media_fixtures::TempDir;
using preview_fixtures::tfwarp;

namespace {

struct Png {
    int width = 0, height = 0;
    int distinct_rows = 0;  // rows that are not a single colour
};

Png read_png(const std::string& path) {
    cairo_surface_t* s = cairo_image_surface_create_from_png(path.c_str());
    Png p;
    if (cairo_surface_status(s) == CAIRO_STATUS_SUCCESS) {
        p.width = cairo_image_surface_get_width(s);
        p.height = cairo_image_surface_get_height(s);
        const unsigned char* d = cairo_image_surface_get_data(s);
        const int stride = cairo_image_surface_get_stride(s);
        for (int y = 0; y < p.height; ++y) {
            const auto* row = reinterpret_cast<const uint32_t*>(d + y * stride);
            for (int x = 1; x < p.width; ++x)
                if (row[x] != row[0]) {
                    ++p.distinct_rows;
                    break;
                }
        }
    }
    cairo_surface_destroy(s);
    return p;
}

}  // namespace

TEST_CASE("plot: curves, cycle and tf pictures of audio decode with the requested size", "[plot]") {
    TempDir dir;
    const std::string in = TFWARP_SOURCE_DIR "/media/voice.wav", out = dir.file("v.wav");
    REQUIRE(tfwarp("stretch " + quote(in) + " " + quote(out) + " --factor 1.25") == 0);
    for (const std::string what : {"curves", "cycle", "tf"}) {
        const std::string png = dir.file(what + ".png");
        INFO(what);
        REQUIRE(tfwarp("plot " + quote(in) + " " + quote(out) + " --what " + what + " --size 900x600 --png " +
                       quote(png)) == 0);
        const Png p = read_png(png);
        CHECK(p.width == 900);
        CHECK(p.height == 600);
        CHECK(p.distinct_rows > 300);
    }
    const std::string zoom = dir.file("zoom.png");
    REQUIRE(tfwarp("plot " + quote(in) + " --from 1 --to 1.1 --png " + quote(zoom)) == 0);
    CHECK(read_png(zoom).width == 1200);
}

TEST_CASE("plot: curves, cycle and tf pictures of a real walk and its stretch", "[plot]") {
    const std::string dir_media = shared_media_dir();
    if (dir_media.empty()) return;
    TempDir dir;
    const std::string in = dir_media + "/bandai1_walk_normal_001.bvh", out = dir.file("w.bvh");
    REQUIRE(tfwarp("stretch " + quote(in) + " " + quote(out) + " --factor 1.5") == 0);
    for (const std::string what : {"curves", "cycle", "tf"}) {
        const std::string png = dir.file(what + ".png");
        INFO(what);
        REQUIRE(tfwarp("plot " + quote(in) + " " + quote(out) + " --what " + what + " --size 640x480 --png " +
                       quote(png)) == 0);
        const Png p = read_png(png);
        CHECK(p.width == 640);
        CHECK(p.height == 480);
        CHECK(p.distinct_rows > 250);
    }
}

TEST_CASE("plot: the beats contact sheet of a walk and its sync --beats output", "[plot]") {
    TempDir dir;
    const std::string walk = TFWARP_SOURCE_DIR "/media/walk.bvh", clicks = dir.file("c.wav"),
                      out = dir.file("w.bvh"), png = dir.file("beats.png");
    REQUIRE(media_fixtures::run("sox -n -r 44100 -c 1 " + quote(clicks) +
                                " synth 0.02 sine 2000 fade 0 0.02 0.018 pad 0.2 0.28 repeat 11") == 0);
    REQUIRE(tfwarp("sync " + quote(walk) + " " + quote(out) + " --to " + quote(clicks) + " --beats -q") == 0);
    REQUIRE(tfwarp("plot " + quote(walk) + " " + quote(out) + " --what beats --soundtrack " + quote(clicks) +
                   " --size 800x500 --png " + quote(png)) == 0);
    const Png p = read_png(png);
    CHECK(p.width == 800);
    CHECK(p.height == 500);
    CHECK(p.distinct_rows > 250);
}

TEST_CASE("plot: bad requests give one clear line", "[plot]") {
    TempDir dir;
    const std::string wav = TFWARP_SOURCE_DIR "/media/voice.wav", bvh = dir.file("m.bvh");
    preview_fixtures::write_text(bvh, preview_fixtures::event_bvh(60, 30, 10));
    struct Case {
        std::string args, expect;
    } cases[] = {
        {"plot " + quote(wav) + " --png " + quote(dir.file("a.png")) + " --size 10x10", "--size"},
        {"plot " + quote(wav) + " " + quote(bvh) + " --png " + quote(dir.file("a.png")), "same kind"},
        {"plot " + quote(dir.file("none.wav")) + " --png " + quote(dir.file("a.png")), "none.wav"},
        {"plot " + quote(bvh) + " --what beats --png " + quote(dir.file("a.png")), "--soundtrack"},
        {"plot " + quote(wav) + " --what beats --soundtrack " + quote(wav) + " --png " +
             quote(dir.file("a.png")),
         "motion"},
        {"plot " + quote(bvh) + " --soundtrack " + quote(wav) + " --png " + quote(dir.file("a.png")),
         "beats"},
    };
    for (const Case& c : cases) {
        std::string err;
        INFO(c.args);
        CHECK(tfwarp(c.args, &err) == 2);
        CHECK(err.rfind("tfwarp: error: ", 0) == 0);
        CHECK(err.find(c.expect) != std::string::npos);
    }
}
