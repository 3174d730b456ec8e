// warp::MotionStretcher, the motion front end: the frames it makes are the ones the CLI writes
// (stretch, resample and loop of media/walk.bvh), a loop's last frame flows into its first, and
// the cycle search finds the walk's cycle.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "av/motion_clip.hpp"
#include "cli_run.hpp"
#include "warp/motion_stretcher.hpp"

using namespace warp;
using tfwarp_test::run_tfwarp;
using tfwarp_test::slurp;
using tfwarp_test::TempDir;

namespace {

const std::string kWalk = std::string(TFWARP_SOURCE_DIR) + "/media/walk.bvh";

// The CLI's output file beside the same motion formatted from the front end's frames.
void check_same_as_cli(const std::vector<std::string>& args, const av::MotionClip& like, const Track& raw) {
    TempDir dir;
    std::vector<std::string> full = args;
    full.insert(full.begin() + 1, {kWalk, dir.file("out.bvh")});
    const tfwarp_test::Run run = run_tfwarp(full);
    REQUIRE(run.status == 0);
    CHECK(slurp(dir.file("out.bvh")) == av::format_motion(like, raw));
}

// Sum over the rotation channels of the angle between frames a and b (degrees, the shorter way).
double rotation_step(const av::MotionClip& s, const Track& raw, std::size_t a, std::size_t b) {
    double sum = 0;
    for (const JointChannels& j : s.skeleton.joints)
        for (long c : j.rotation_columns) {
            if (c < 0) continue;
            const double d = std::fmod(std::abs(raw.channels[c][b] - raw.channels[c][a]), 360.0);
            sum += std::min(d, 360.0 - d);
        }
    return sum;
}

}  // namespace

TEST_CASE("MotionStretcher stretches to the frames the stretch command writes", "[motion_stretcher]") {
    av::MotionClip s = av::read_motion(kWalk);
    MotionStretcher stretcher(s.skeleton, s.raw);
    const std::size_t frames = stretcher.input_frames();
    REQUIRE(frames == s.raw.frames());
    const auto out_frames = static_cast<std::size_t>(std::round(1.5 * static_cast<double>(frames)));
    const MotionStretchResult r =
        stretcher.stretch(TimeMap::from_factor(1.5, stretcher.input_seconds()), out_frames);
    REQUIRE(r.raw.frames() == out_frames);
    REQUIRE(r.raw.channel_count() == s.raw.channel_count());
    CHECK(r.cycle.cycle_found);
    CHECK(r.output_windows > r.cycle.input_windows);
    check_same_as_cli({"stretch", "--factor", "1.5"}, s, r.raw);
}

TEST_CASE("MotionStretcher resamples to the frames stretch --method resample writes", "[motion_stretcher]") {
    av::MotionClip s = av::read_motion(kWalk);
    MotionStretchParams p;
    p.root = RootMode::InPlace;
    MotionStretcher stretcher(s.skeleton, s.raw, p);
    const auto out_frames =
        static_cast<std::size_t>(std::round(0.8 * static_cast<double>(stretcher.input_frames())));
    const MotionStretchResult r =
        stretcher.resample(TimeMap::from_factor(0.8, stretcher.input_seconds()), out_frames);
    CHECK(r.jumps == 0);
    CHECK(r.output_windows == 0);
    check_same_as_cli({"stretch", "--factor", "0.8", "--method", "resample", "--root", "inplace"}, s, r.raw);
}

TEST_CASE("MotionStretcher loops whole cycles whose end flows into their start", "[motion_stretcher]") {
    av::MotionClip s = av::read_motion(kWalk);
    MotionStretcher stretcher(s.skeleton, s.raw);
    const MotionLoopResult loop = stretcher.loop(3);
    REQUIRE(loop.cycles == 3);
    const std::size_t n = loop.raw.frames();
    REQUIRE(n > 10);
    CHECK(std::abs(static_cast<double>(n) - 3 * loop.cycle.cycle_frames) <= 3.0);
    // The wrap (last frame to first) turns the joints no more than an ordinary frame step does.
    std::vector<double> steps;
    for (std::size_t f = 0; f + 1 < n; ++f) steps.push_back(rotation_step(s, loop.raw, f, f + 1));
    const double largest = *std::max_element(steps.begin(), steps.end());
    CHECK(rotation_step(s, loop.raw, n - 1, 0) <= largest);
    check_same_as_cli({"loop", "--cycles", "3"}, s, loop.raw);
}

TEST_CASE("MotionStretcher finds the walk's cycle in every leg group", "[motion_stretcher]") {
    av::MotionClip s = av::read_motion(kWalk);
    const MotionStretcher stretcher(s.skeleton, s.raw);
    const MotionCycles c = stretcher.find_cycles({});
    CHECK(c.cycle.cycle_found);
    CHECK(c.groups_from != "curves");
    for (const GroupCycleSummary& g : c.groups)
        if (g.name.find("leg") != std::string::npos) CHECK(g.found);
}

TEST_CASE("MotionStretcher refuses joint groups that name no joint of the skeleton", "[motion_stretcher]") {
    av::MotionClip s = av::read_motion(kWalk);
    MotionStretchParams p;
    p.groups = {{"legs", {"NoSuchJoint"}}};
    CHECK_THROWS_AS(MotionStretcher(s.skeleton, s.raw, p), JointGroupsError);
}
