// Motion has no ratio bound: shortening drops whole cycles down to one, and below one cycle keeps
// the steadiest run of frames; lengthening repeats cycles for any factor; sync fits a walk to a
// voice of any length. Only the output's size is bounded. Run through the real binary.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <string>

#include "av/motion_clip.hpp"
#include "cli_helpers.hpp"
#include "cli_run.hpp"
#include "temp_dir.hpp"

using tfwarp_test::contains;
using tfwarp_test::Run;
using tfwarp_test::TempDir;
using tfwarp_test::tfwarp;

namespace {

const std::string kWalk = TFWARP_SOURCE_DIR "/media/walk.bvh";

}  // namespace

TEST_CASE("motion stretches to any factor, exactly, with no warning", "[cli][motion]") {
    TempDir dir;
    const std::size_t n = av::read_motion(kWalk).raw.frames();
    for (const double f : {0.05, 0.1, 0.3, 10.0, 30.0}) {
        const std::string out = dir.file("out.bvh");
        const Run r = tfwarp({"stretch", kWalk, out, "--factor", std::to_string(f)});
        INFO("factor " << f << ", stderr: " << r.err);
        REQUIRE(r.status == 0);
        CHECK(r.err.empty());
        CHECK(av::read_motion(out).raw.frames() == static_cast<std::size_t>(std::llround(f * n)));
    }
}

TEST_CASE("a motion shorter than one cycle is one run of input frames, not cut cycles", "[cli][motion]") {
    TempDir dir;
    for (const std::string length : {"1", "9", "20", "31"}) {
        const Run r = tfwarp({"stretch", kWalk, dir.file("short.bvh"), "--length", length});
        INFO("--length " << length << ": " << r.out << r.err);
        REQUIRE(r.status == 0);
        CHECK(contains(r.out, " 0 jumps"));
        CHECK(av::read_motion(dir.file("short.bvh")).raw.frames() == std::stoul(length));
    }
    // From one cycle up, whole cycles are dropped: still a stretch of whole windows.
    const Run two = tfwarp({"stretch", kWalk, dir.file("two.bvh"), "--length", "64"});
    REQUIRE(two.status == 0);
    CHECK(contains(two.out, "64 frames"));
}

TEST_CASE("sync fits a walk to a voice of a sixth of its length", "[cli][motion]") {
    TempDir dir;
    const std::string voice = tfwarp_test::make_wav(dir, "short.wav", 20286);  // 0.92 s at 22050 Hz
    const std::string out = dir.file("fit.bvh");
    const Run r = tfwarp({"sync", kWalk, out, "--to", voice});
    INFO(r.err);
    REQUIRE(r.status == 0);
    CHECK(av::read_motion(out).raw.frames() == static_cast<std::size_t>(std::llround(0.92 * 30.0)));
    const Run beats = tfwarp({"sync", kWalk, dir.file("beats.bvh"), "--to", voice, "--beats"});
    INFO(beats.err);
    REQUIRE(beats.status == 0);
    CHECK(av::read_motion(dir.file("beats.bvh")).raw.frames() == av::read_motion(out).raw.frames());
    // Audio keeps its range (the one stretch takes).
    const Run audio =
        tfwarp({"sync", voice, dir.file("no.wav"), "--to", tfwarp_test::make_wav(dir, "l.wav", 22050 * 21)});
    CHECK(audio.status == 2);
    CHECK(contains(audio.err, "outside the supported 0.05 .. 20"));
}

TEST_CASE("an absurd motion length is refused by its size, leaving no file", "[cli][motion]") {
    TempDir dir;
    const std::string out = dir.file("huge.bvh");
    const Run r = tfwarp({"stretch", kWalk, out, "--factor", "1e9"});
    CHECK(r.status == 2);
    CHECK(contains(r.err, "a motion may have"));
    CHECK(!std::filesystem::exists(out));
    const Run beyond = tfwarp({"stretch", kWalk, out, "--factor", "1e300"});
    CHECK(beyond.status == 2);
    CHECK(contains(beyond.err, "too long"));
    CHECK(!std::filesystem::exists(out));
}
