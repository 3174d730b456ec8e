// The media plugin: tfwarp runs without FFmpeg and cairo linked, loads libtfwarp_media.so
// when a command needs them, and the plugin's av::Error exceptions arrive as av::Error.
#include <catch2/catch.hpp>

#include <cstdio>
#include <fstream>
#include <string>

#include "av/error.hpp"
#include "av/media_plugin.hpp"
#include "cli_run.hpp"
#include "temp_dir.hpp"

using tfwarp_test::quote;
using tfwarp_test::TempDir;

namespace {

// An MP4 whose header promises boxes that are not there: FFmpeg finds no moov atom.
std::string write_corrupt_mp4(const TempDir& dir) {
    const std::string path = dir.file("corrupt.mp4");
    std::ofstream f(path, std::ios::binary);
    const char ftyp[] = {0, 0, 0, 0x18, 'f', 't', 'y', 'p', 'i', 's', 'o', 'm',
                         0, 0, 2, 0,    'i', 's', 'o', 'm', 'i', 's', 'o', '2'};
    f.write(ftyp, sizeof ftyp);
    const char mdat[] = {0, 0, 0x10, 0, 'm', 'd', 'a', 't'};
    f.write(mdat, sizeof mdat);
    for (int i = 0; i < 3000; ++i) f.put(static_cast<char>((i * 37) & 0xff));
    return path;
}

std::string command_output(const std::string& cmd) {
    std::string out;
    if (FILE* p = popen(cmd.c_str(), "r")) {
        char buf[4096];
        std::size_t n;
        while ((n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
        pclose(p);
    }
    return out;
}

}  // namespace

TEST_CASE("the tfwarp executable links neither FFmpeg nor cairo", "[media_plugin]") {
    const std::string libs = command_output("ldd " + quote(TFWARP_BINARY) + " 2>&1");
    INFO(libs);
    REQUIRE(libs.find("libc.so") != std::string::npos);  // ldd did list the libraries
    CHECK(libs.find("libavformat") == std::string::npos);
    CHECK(libs.find("libavcodec") == std::string::npos);
    CHECK(libs.find("libswscale") == std::string::npos);
    CHECK(libs.find("libcairo") == std::string::npos);
}

TEST_CASE("the media plugin loads with a complete table of this version", "[media_plugin]") {
    const av::MediaPlugin& m = av::media_plugin();
    CHECK(m.version == av::kMediaPluginVersion);
    CHECK(m.size >= sizeof(av::MediaPlugin));
    CHECK(m.decode_audio != nullptr);
    CHECK(m.probe_media != nullptr);
    CHECK(m.rational_frame_rate != nullptr);
    CHECK(m.render_preview != nullptr);
    CHECK(m.save_plot_png != nullptr);
    CHECK(&av::media_plugin() == &m);  // loaded once
    const av::Rational ntsc = m.rational_frame_rate(29.97);
    CHECK(ntsc.num == 30000);
    CHECK(ntsc.den == 1001);
}

TEST_CASE("a corrupt MP4 read through the plugin throws av::Error naming the file", "[media_plugin]") {
    TempDir dir;
    const std::string path = write_corrupt_mp4(dir);
    try {
        av::media_plugin().decode_audio(path, -1);
        FAIL("a corrupt MP4 decoded");
    } catch (const av::Error& e) {
        CHECK(std::string(e.what()).rfind(path, 0) == 0);
    }
    CHECK_THROWS_AS(av::media_plugin().probe_media(path), av::Error);
}

TEST_CASE("tfwarp reports a corrupt MP4 as one error line from the plugin", "[media_plugin]") {
    TempDir dir;
    const std::string path = write_corrupt_mp4(dir);
    for (const char* cmd : {"info", "stretch"}) {
        const tfwarp_test::Run r =
            std::string(cmd) == "info"
                ? tfwarp_test::run_tfwarp({"info", path})
                : tfwarp_test::run_tfwarp({"stretch", path, dir.file("out.wav"), "--factor", "2"});
        INFO(cmd << " stderr: " << r.err);
        CHECK(r.status == 2);
        CHECK(r.err.rfind("tfwarp: error: " + path, 0) == 0);
        CHECK(r.err.find('\n') == r.err.size() - 1);
        CHECK(r.out.empty());
    }
}
