// av::Canvas: straight RGBA readback of what cairo drew, and PNG files that decode at the
// requested size.
#include <catch2/catch.hpp>

#include <fstream>
#include <nlohmann/json.hpp>

#include "av/canvas.hpp"
#include "av/error.hpp"
#include "media_fixtures.hpp"

using media_fixtures::capture;
using media_fixtures::quote;
using media_fixtures::TempDir;

TEST_CASE("Canvas reads back drawn pixels as straight RGBA, top row first", "[canvas]") {
    av::Canvas c(8, 4);
    const uint8_t* px = c.rgba();
    CHECK(px[0] == 0);
    CHECK(px[3] == 255);  // starts opaque black

    c.clear(av::Rgba{0, 0, 0, 0});
    c.fill_rect(0, 0, 8, 1, av::Rgba{1, 0, 0, 1});    // top row red
    c.fill_rect(0, 3, 8, 1, av::Rgba{0, 0, 1, 0.5});  // bottom row half-transparent blue
    px = c.rgba();
    REQUIRE(c.rgba_stride() == 32);
    CHECK(px[0] == 255);
    CHECK(px[1] == 0);
    CHECK(px[2] == 0);
    CHECK(px[3] == 255);
    const uint8_t* bottom = px + 3 * c.rgba_stride();
    CHECK(bottom[0] == 0);
    CHECK(bottom[2] == 255);  // unpremultiplied
    CHECK(static_cast<int>(bottom[3]) == Approx(128).margin(1));
    const uint8_t* middle = px + 1 * c.rgba_stride();
    CHECK(middle[3] == 0);
}

TEST_CASE("Canvas writes a PNG that decodes at its size", "[canvas]") {
    TempDir dir;
    av::Canvas c(123, 45);
    c.clear(av::Rgba{1, 1, 1, 1});
    c.fill_rect(10, 10, 20, 20, av::Rgba{0, 0.5, 0, 1});
    const std::string png = dir.file("c.png");
    c.save_png(png);

    std::ifstream in(png, std::ios::binary);
    unsigned char head[24] = {};
    in.read(reinterpret_cast<char*>(head), sizeof head);
    CHECK(std::string(reinterpret_cast<char*>(head) + 1, 3) == "PNG");
    auto be32 = [&](int at) {
        return (head[at] << 24) | (head[at + 1] << 16) | (head[at + 2] << 8) | head[at + 3];
    };
    CHECK(be32(16) == 123);
    CHECK(be32(20) == 45);

    auto probe = nlohmann::json::parse(capture("ffprobe -v error -show_streams -of json " + quote(png)));
    CHECK(probe["streams"][0]["codec_name"] == "png");
    CHECK(probe["streams"][0]["width"] == 123);
    CHECK(probe["streams"][0]["height"] == 45);

    CHECK_THROWS_AS(c.save_png(dir.file("missing-folder/c.png")), av::Error);
    CHECK_THROWS_AS(av::Canvas(0, 10), av::Error);
}
