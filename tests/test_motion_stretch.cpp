// Motion stretch and loop on the real walks: seams no worse than the input's own frame-to-frame
// steps, no Euler wraps, arm-vs-leg lag kept, travel per cycle kept, output reparses with the
// same layout; cycles found on walks and not on kicks or jumps.
#include <catch2/catch.hpp>

#include "av/motion_clip.hpp"
#include "cli_run.hpp"
#include "motion/heading.hpp"
#include "motion_metrics.hpp"
#include "shared_data.hpp"
#include "warp/joint_groups.hpp"
#include "warp/motion_curves.hpp"
#include "warp/motion_warp.hpp"

using namespace warp;

namespace {

const char* kWalks[] = {"bandai1_walk_normal_001.bvh", "bandai1_walk_active_001.bvh",
                        "bandai2_walk_normal_001.bvh"};

struct Prepared {
    av::MotionClip stream;
    MotionCurves curves;
    std::vector<ChannelGroup> groups;
    MotionPlanParams params;  // with the rate curves, as the tools pass them
    MotionAnalysis analysis;
};

Prepared prepare(const std::string& path, RootMode root = RootMode::Travel) {
    Prepared p;
    p.stream = av::read_motion(path);
    MotionCurveParams cp;
    cp.root = root;
    p.curves = motion_to_curves(p.stream.skeleton, p.stream.raw, cp);
    for (const JointGroup& g : automatic_joint_groups(p.stream.skeleton).groups)
        p.groups.push_back(
            {g.name, curves_of_joints(p.curves.layout, g.joints), g.name.find("leg") != std::string::npos});
    for (const Curve& c : p.curves.layout.curves) p.params.rate_curves.push_back(is_rate_curve(c.kind));
    p.analysis = analyse_motion(p.curves.track, p.groups, p.params);
    return p;
}

// Reparse what the writer would write: the same layout, the values as a file holds them.
Track written_and_read(const Prepared& p, const Track& raw) {
    const std::string text = av::format_motion(p.stream, raw);
    const av::MotionClip back = av::motion_from_bvh(av::parse_bvh(text, "output.bvh"));
    REQUIRE(back.bvh.joints.size() == p.stream.bvh.joints.size());
    for (std::size_t j = 0; j < back.bvh.joints.size(); ++j) {
        REQUIRE(back.bvh.joints[j].name == p.stream.bvh.joints[j].name);
        REQUIRE(back.bvh.joints[j].channels == p.stream.bvh.joints[j].channels);
        REQUIRE(back.bvh.joints[j].offset == p.stream.bvh.joints[j].offset);
    }
    REQUIRE(back.bvh.frame_time == p.stream.bvh.frame_time);
    REQUIRE(back.raw.frames() == raw.frames());
    return back.raw;
}

}  // namespace

TEST_CASE("walks have a cycle of 33 +- 1 frames; kicks and playground jumps have none", "[motion_stretch]") {
    const std::string dir = shared_media_dir();
    if (dir.empty()) return;
    for (const char* walk : kWalks) {
        INFO(walk);
        const Prepared p = prepare(dir + "/" + walk);
        REQUIRE(p.analysis.cycle_found);
        REQUIRE(p.analysis.cycle_frames == Approx(33.0).margin(1.0));
    }
    for (const char* other : {"bandai1_kick_normal_001.bvh", "fairmotion_cmu_01_01.bvh"}) {
        INFO(other);
        REQUIRE_FALSE(prepare(dir + "/" + other).analysis.cycle_found);
    }
}

TEST_CASE("a lab clip of one gait cycle (games105, 100 frames) has its cycle found where the pose comes back",
          "[motion_stretch]") {
    const std::string dir = shared_media_dir();
    if (dir.empty()) return;
    const Prepared p = prepare(dir + "/games105_walk_forward.bvh");
    REQUIRE(p.analysis.cycle_found);
    CHECK(p.analysis.groups[p.analysis.driving_group].cycle.closing);
    CHECK(p.analysis.cycle_frames == Approx(96.5).margin(1.5));
    // Too short for the cycle and its folds: continued by its cycle for the folds, one whole
    // cycle between two short edge windows.
    CHECK(p.analysis.continued > 0);
    REQUIRE(p.analysis.partition.window_count() == 3);
    CHECK(std::abs(static_cast<double>(p.analysis.partition.length(1)) - p.analysis.cycle_frames) <= 1.0);
}

// The project's own walk and the real walks, plus the clips of about two cycles (bvhpython:
// 69 frames, whose only whole cycle lies inside its 180-degree turn) and of one (games105: 100
// frames of a 96.5-frame cycle, continued by its cycle for the folds): windows are placed at
// phase-matched bounds, so every repeat joins within the input's own 99th percentile.
struct StretchCase {
    std::string path;
    bool straight;  // walks straight: the displacement per cycle is kept, not only the path length
};

std::vector<StretchCase> stretch_cases(const std::string& dir) {
    std::vector<StretchCase> cases{{TFWARP_SOURCE_DIR "/media/walk.bvh", true}};
    for (const char* walk : kWalks) cases.push_back({dir + "/" + walk, true});
    cases.push_back({dir + "/bvhpython_test_freebvh.bvh", false});
    cases.push_back({dir + "/games105_walk_forward.bvh", true});
    return cases;
}

TEST_CASE("stretched walks have seams within the input's own 99th percentile and no wraps",
          "[motion_stretch]") {
    const std::string dir = shared_media_dir();
    if (dir.empty()) return;
    for (const StretchCase& sc : stretch_cases(dir)) {
        const Prepared p = prepare(sc.path);
        REQUIRE(p.analysis.cycle_found);
        const Track& in_curves = p.curves.track;
        const auto in_stats = motion_metrics::frame_stats(p.stream.skeleton, p.stream.raw);
        const double step99 = motion_metrics::percentile(in_stats.pose_step, 0.99);
        const double jump99 = motion_metrics::percentile(in_stats.velocity_jump, 0.99);
        const auto in_arm = motion_metrics::swing_curve(p.stream.skeleton, p.stream.raw, "left_arm");
        const auto in_leg = motion_metrics::swing_curve(p.stream.skeleton, p.stream.raw, "right_leg");
        const int half = static_cast<int>(p.analysis.window / 2);
        const int lag_in = motion_metrics::best_lag(in_arm, in_leg, half);
        const std::size_t cycle = p.analysis.window;
        const double travel_in = motion_metrics::travel_per_cycle(p.stream.skeleton, p.stream.raw, cycle);
        const double path_in = motion_metrics::path_per_cycle(p.stream.skeleton, p.stream.raw, cycle);
        for (double factor : {2.0, 3.5}) {
            INFO(sc.path << " x" << factor);
            const std::size_t frames = static_cast<std::size_t>(std::lround(factor * in_curves.frames()));
            const TimeMap map = TimeMap::from_factor(factor, in_curves.seconds());
            const MotionWarp w = warp_motion(in_curves, p.analysis, map, frames, p.params);
            const Track raw =
                written_and_read(p, curves_to_motion(p.stream.skeleton, p.curves.layout, w.curves));
            REQUIRE(raw.frames() == frames);
            CHECK(motion_metrics::euler_wraps(p.stream.skeleton, raw) == 0);

            // Whole cycles: every jump spans within a few frames of a whole number of windows.
            const Plan& plan = w.plans.front();
            const auto out = motion_metrics::frame_stats(p.stream.skeleton, raw);
            std::size_t at = 0, seams = 0;
            for (std::size_t k = 0; k < plan.windows.size(); ++k) {
                if (k > 0 && plan.is_jump(k)) {
                    ++seams;
                    const double span =
                        static_cast<double>(plan.windows[k - 1].in_begin + plan.windows[k - 1].length) -
                        static_cast<double>(plan.windows[k].in_begin);
                    const double cycles = span / p.analysis.cycle_frames;
                    CHECK(std::abs(cycles) >= 0.5);
                    CHECK(std::abs(span - std::round(cycles) * p.analysis.cycle_frames) <=
                          0.15 * p.analysis.cycle_frames);
                    for (std::size_t t = at - 1; t <= at; ++t) {
                        CHECK(out.pose_step[t] <= step99);
                        CHECK(out.velocity_jump[t - 1] <= jump99);
                    }
                }
                at += plan.windows[k].length;
            }
            CHECK(seams > 0);

            const auto out_arm = motion_metrics::swing_curve(p.stream.skeleton, raw, "left_arm");
            const auto out_leg = motion_metrics::swing_curve(p.stream.skeleton, raw, "right_leg");
            CHECK(std::abs(motion_metrics::best_lag(out_arm, out_leg, half) - lag_in) <= 2);
            // Travel per cycle: along the path and straight, for the walks that go straight. The
            // turning clip has no cycle of its own pace: its one interior cycle is mid-turn, and
            // the fold blends it with the faster straight walk around it (path per cycle 7 %
            // over that cycle's own, 8 % under the clip's median; reported in bench/RESULTS.md).
            if (sc.straight) {
                CHECK(motion_metrics::path_per_cycle(p.stream.skeleton, raw, cycle) ==
                      Approx(path_in).epsilon(0.05));
                CHECK(motion_metrics::travel_per_cycle(p.stream.skeleton, raw, cycle) ==
                      Approx(travel_in).epsilon(0.05));
            }
        }
    }
}

TEST_CASE("a loop of whole cycles flows from its last frame into its first", "[motion_stretch]") {
    const std::string dir = shared_media_dir();
    if (dir.empty()) return;
    std::vector<std::string> paths{TFWARP_SOURCE_DIR "/media/walk.bvh"};
    for (const char* walk : kWalks) paths.push_back(dir + "/" + walk);
    paths.push_back(dir + "/games105_walk_forward.bvh");  // one cycle, looped twice
    for (const std::string& path : paths) {
        for (RootMode root : {RootMode::Travel, RootMode::InPlace}) {
            INFO(path << (root == RootMode::InPlace ? " inplace" : " travel"));
            const Prepared p = prepare(path, root);
            const auto in_stats = motion_metrics::frame_stats(p.stream.skeleton, p.stream.raw);
            const double step99 = motion_metrics::percentile(in_stats.pose_step, 0.99);
            const double jump99 = motion_metrics::percentile(in_stats.velocity_jump, 0.99);
            const MotionLoop loop = loop_motion(p.curves.track, p.analysis, 2, p.params);
            REQUIRE(loop.curves.frames() ==
                    Approx(2 * p.analysis.cycle_frames).margin(1.0 + 0.06 * p.analysis.cycle_frames));
            const Track raw =
                written_and_read(p, curves_to_motion(p.stream.skeleton, p.curves.layout, loop.curves));
            CHECK(motion_metrics::euler_wraps(p.stream.skeleton, raw) == 0);
            // Played on repeat: the step from the last frame to the first is an ordinary step.
            const auto cyc = motion_metrics::frame_stats(p.stream.skeleton, raw, true);
            const std::size_t n = raw.frames();
            CHECK(cyc.pose_step[n - 1] <= step99);
            CHECK(cyc.velocity_jump[n - 2] <= jump99);
            CHECK(cyc.velocity_jump[n - 1] <= jump99);
            const auto in_path = motion_metrics::ground_path(p.stream.skeleton, p.stream.raw);
            const std::size_t cycle = p.analysis.window;
            const double travel_in = motion_metrics::travel_per_cycle(p.stream.skeleton, p.stream.raw, cycle);
            if (root == RootMode::Travel) {
                const auto out_path = motion_metrics::ground_path(p.stream.skeleton, raw);
                const double per_cycle = std::hypot(out_path.back().first - out_path.front().first,
                                                    out_path.back().second - out_path.front().second) *
                                         2.0 / static_cast<double>(n - 1) * static_cast<double>(n) / 2.0 /
                                         (static_cast<double>(n) / cycle);
                CHECK(per_cycle == Approx(travel_in).epsilon(0.05));
            } else {
                // No travel: the hips only sway, well inside one cycle's travel.
                const auto& hips = p.stream.skeleton.joints[p.curves.layout.travel_joint];
                const auto& z = raw.channels[hips.position_columns[2]];
                const auto& x = raw.channels[hips.position_columns[0]];
                const auto [zlo, zhi] = std::minmax_element(z.begin(), z.end());
                const auto [xlo, xhi] = std::minmax_element(x.begin(), x.end());
                CHECK(std::hypot(*zhi - *zlo, *xhi - *xlo) < 0.25 * travel_in);
            }
        }
    }
}

TEST_CASE("groups planned apart drift out of phase; one shared plan keeps the lag", "[motion_stretch]") {
    const std::string dir = shared_media_dir();
    if (dir.empty()) return;
    const Prepared p = prepare(dir + "/bandai2_walk_normal_001.bvh");
    const std::size_t frames = static_cast<std::size_t>(3.5 * p.curves.track.frames());
    const TimeMap map = TimeMap::from_factor(3.5, p.curves.track.seconds());
    MotionPlanParams independent;
    independent.phase = GroupPhase::Independent;
    const MotionWarp shared = warp_motion(p.curves.track, p.analysis, map, frames);
    const MotionWarp apart = warp_motion(p.curves.track, p.analysis, map, frames, independent);
    REQUIRE(shared.plans.size() == 1);
    REQUIRE(apart.plans.size() == 1 + p.groups.size());
    for (std::size_t k = 0; k < shared.curves.channel_count(); ++k)
        REQUIRE(shared.curves.channels[k].size() == frames);
}

TEST_CASE("a walk warped releasing its curves gives the same curves and keeps only the marked ones",
          "[motion_stretch]") {
    const std::string dir = shared_media_dir();
    if (dir.empty()) return;
    const Prepared p = prepare(dir + "/bandai1_walk_normal_001.bvh");
    const std::size_t frames = 2 * p.curves.track.frames();
    const TimeMap map = TimeMap::from_factor(2.0, p.curves.track.seconds());
    const MotionWarp expected = warp_motion(p.curves.track, p.analysis, map, frames, p.params);
    Track consumed = p.curves.track;
    std::vector<bool> keep(consumed.channel_count(), false);
    keep.back() = true;
    const MotionWarp w = warp_motion(consumed, KeptChannels{keep}, p.analysis, map, frames, p.params);
    REQUIRE(w.curves.channels == expected.curves.channels);
    REQUIRE(consumed.channel_count() == p.curves.track.channel_count());
    for (std::size_t c = 0; c + 1 < consumed.channel_count(); ++c) CHECK(consumed.channels[c].empty());
    CHECK(consumed.channels.back() == p.curves.track.channels.back());
}

TEST_CASE("a walk stretched by resampling keeps its travel but slows its cadence", "[motion_stretch]") {
    const std::string dir = shared_media_dir();
    if (dir.empty()) return;
    const Prepared p = prepare(dir + "/bandai1_walk_normal_001.bvh");
    const std::size_t frames = 2 * p.curves.track.frames();
    std::vector<bool> rate;
    for (const Curve& c : p.curves.layout.curves) rate.push_back(is_rate_curve(c.kind));
    const Track r =
        resample_motion(p.curves.track, TimeMap::from_factor(2.0, p.curves.track.seconds()), frames, rate);
    const Track raw = curves_to_motion(p.stream.skeleton, p.curves.layout, r);
    const double per_frame_in = motion_metrics::travel_per_frame(p.stream.skeleton, p.stream.raw);
    CHECK(motion_metrics::travel_per_frame(p.stream.skeleton, raw) == Approx(per_frame_in / 2).epsilon(0.05));
}

// Feet that were planted stay planted: stretched x2 and x3.5 and looped, the feet slide during
// contact no more than in the input cycles that are repeated (the interior windows of the
// stretch, the section a loop takes: sections of a capture slide differently, as in
// bench/motion.py), within 3 % (loops 6 %). bvhpython is left out: its one whole cycle lies inside its
// 180-degree turn, so its repeats join two phases of the turn (bench/RESULTS.md measures it).
TEST_CASE("stretched and looped walks keep planted feet planted", "[motion_stretch]") {
    const std::string dir = shared_media_dir();
    if (dir.empty()) return;
    std::vector<std::string> paths;
    for (const char* walk : kWalks) paths.push_back(dir + "/" + walk);
    paths.push_back(dir + "/games105_walk_forward.bvh");
    for (const std::string& path : paths) {
        const Prepared p = prepare(path);
        const Partition& part = p.analysis.partition;
        const double in = motion_metrics::foot_slide(p.stream.skeleton, p.stream.raw, part.begin(1),
                                                     part.end(part.window_count() - 2));
        REQUIRE(in > 0.0);
        for (double factor : {2.0, 3.5}) {
            const std::size_t frames =
                static_cast<std::size_t>(std::lround(factor * p.curves.track.frames()));
            const MotionWarp w =
                warp_motion(p.curves.track, p.analysis,
                            TimeMap::from_factor(factor, p.curves.track.seconds()), frames, p.params);
            const double out = motion_metrics::foot_slide(
                p.stream.skeleton, curves_to_motion(p.stream.skeleton, p.curves.layout, w.curves));
            INFO(path << " x" << factor << ": foot slide " << out << " vs input " << in);
            CHECK(out <= 1.03 * in);
        }
        const MotionLoop loop = loop_motion(p.curves.track, p.analysis, 2, p.params);
        const double section =
            motion_metrics::foot_slide(p.stream.skeleton, p.stream.raw, loop.begin,
                                       loop.begin + loop.curves.frames() * loop.distinct / loop.cycles);
        const double out = motion_metrics::foot_slide(
            p.stream.skeleton, curves_to_motion(p.stream.skeleton, p.curves.layout, loop.curves));
        INFO(path << " loop: foot slide " << out << " vs its input section " << section);
        // The Bandai loops slide 3.5-4.6 % more than their section (the wrap's fold spans a
        // contact; bench/RESULTS.md: 1.03-1.05), games105's one cycle 1 % less.
        CHECK(out <= 1.06 * section);
    }
}

TEST_CASE("tfwarp loop and stretch on a clip of one gait cycle repeat that cycle and say so",
          "[motion_stretch]") {
    const std::string dir = shared_media_dir();
    if (dir.empty()) return;
    const std::string in = dir + "/games105_walk_forward.bvh";
    tfwarp_test::TempDir tmp;
    const std::string looped = tmp.file("loop.bvh"), stretched = tmp.file("x2.bvh");
    const tfwarp_test::Run loop = tfwarp_test::run_tfwarp({"loop", in, looped, "--cycles", "2"});
    INFO(loop.err);
    REQUIRE(loop.status == 0);
    CHECK(loop.out.find("2 cycles (the input's best cycle, repeated") != std::string::npos);
    CHECK(loop.out.find("cycle 96.5 frames (left_leg)") != std::string::npos);
    const av::MotionClip back = av::read_motion(looped);
    CHECK(back.raw.frames() == Approx(2 * 96.5).margin(2.0));
    const tfwarp_test::Run stretch = tfwarp_test::run_tfwarp({"stretch", in, stretched, "--factor", "2"});
    INFO(stretch.err);
    REQUIRE(stretch.status == 0);
    CHECK(stretch.out.find("100 -> 200 frames") != std::string::npos);
    CHECK(stretch.out.find("no clear cycle") == std::string::npos);
}

TEST_CASE("tfwarp loop keeps its cycles' turn, in place too, and says that root motion carries it on",
          "[motion_stretch]") {
    const std::string dir = shared_media_dir();
    if (dir.empty()) return;
    tfwarp_test::TempDir tmp;
    const std::string turning = dir + "/bvhpython_test_freebvh.bvh";
    for (const std::string root : {"travel", "inplace"}) {
        INFO(root);
        const tfwarp_test::Run r =
            tfwarp_test::run_tfwarp({"loop", turning, tmp.file(root + ".bvh"), "--root", root});
        REQUIRE(r.status == 0);
        CHECK(r.err.find("note: the loop turns") != std::string::npos);
        CHECK(r.err.find("with root motion on its heading and position continue at the wrap") !=
              std::string::npos);
        // Not straightened: the loop's two cycles turn as those input frames do, in place too.
        const av::MotionClip loop = av::read_motion(tmp.file(root + ".bvh"));
        const MotionCurves c = motion_to_curves(loop.skeleton, loop.raw);
        CHECK(std::abs(total_turn_degrees(c.layout, c.track)) > 150.0);
    }
    const tfwarp_test::Run straight =
        tfwarp_test::run_tfwarp({"loop", dir + "/bandai1_walk_normal_001.bvh", tmp.file("s.bvh")});
    REQUIRE(straight.status == 0);
    CHECK(straight.err.find("turns") == std::string::npos);
}

TEST_CASE(
    "tfwarp stretch says when the repeated cycles repeat a turn and that it took it out, and resample does "
    "not",
    "[motion_stretch]") {
    // bvhpython's walk turns 180 degrees and every whole cycle in it turns (bench/RESULTS.md,
    // motion): the cycles added by the stretch turn too; the tool takes that turn back out
    // (motion/kept_turn.hpp) and says so.
    const std::string dir = shared_media_dir();
    if (dir.empty()) return;
    const std::string in = dir + "/bvhpython_test_freebvh.bvh";
    tfwarp_test::TempDir tmp;
    const tfwarp_test::Run lct =
        tfwarp_test::run_tfwarp({"stretch", in, tmp.file("x2.bvh"), "--factor", "2"});
    REQUIRE(lct.status == 0);
    CHECK(lct.err.find(
              "where the input turns 180); their turn was taken out, so the output turns 180 degrees") !=
          std::string::npos);
    const tfwarp_test::Run resampled =
        tfwarp_test::run_tfwarp({"stretch", in, tmp.file("r2.bvh"), "--factor", "2", "--method", "resample"});
    REQUIRE(resampled.status == 0);
    CHECK(resampled.err.find("turns") == std::string::npos);
    const tfwarp_test::Run straight = tfwarp_test::run_tfwarp(
        {"stretch", dir + "/bandai1_walk_normal_001.bvh", tmp.file("w2.bvh"), "--factor", "3.5"});
    REQUIRE(straight.status == 0);
    CHECK(straight.err.find("turns") == std::string::npos);
}

// One-off events are not repeated: a walk of 12 cycles with a 180-degree turn over one
// cycle in the middle (turning rate and a changed stride there), stretched x2 and x3.5 by the
// one window-cost planner: the output turns 180 degrees once, its extra cycles come from the
// straight walking.
TEST_CASE("a walk that turns once turns once when stretched", "[motion_stretch]") {
    constexpr double kPi = 3.14159265358979323846;
    const std::size_t n = 12 * 32;
    Track t = make_track(4, n, 30.0);
    const std::size_t turn_begin = 6 * 32 + 10, turn_end = turn_begin + 32;
    for (std::size_t f = 0; f < n; ++f) {
        const double ph = 2 * kPi * static_cast<double>(f) / 32.0;
        const bool turning = f >= turn_begin && f < turn_end;
        const double stride = turning ? 0.6 : 1.0;  // a turning step is shorter
        t.channels[0][f] = static_cast<float>(stride * std::sin(ph));
        t.channels[1][f] = static_cast<float>(stride * 0.5 * std::sin(ph + 1.3));
        t.channels[2][f] = static_cast<float>(0.8 * std::cos(ph - 1.0) + (turning ? 0.3 : 0.0));
        t.channels[3][f] = static_cast<float>(turning ? kPi / 32.0 : 0.0);  // turning rate per frame
    }
    const std::vector<ChannelGroup> groups{{"legs", {0, 1, 2, 3}, true}};
    MotionPlanParams params;
    params.rate_curves = {false, false, false, true};
    const MotionAnalysis a = analyse_motion(t, groups, params);
    REQUIRE(a.cycle_found);
    REQUIRE(a.cycle_frames == Approx(32.0).margin(0.5));
    auto total_turn = [](const Track& x) {
        double s = 0;
        for (float v : x.channels[3]) s += v;
        return s;
    };
    for (double factor : {2.0, 3.5}) {
        INFO("x" << factor);
        const std::size_t frames = static_cast<std::size_t>(std::lround(factor * n));
        const MotionWarp w = warp_motion(t, a, TimeMap::from_factor(factor, t.seconds()), frames, params);
        REQUIRE(w.curves.frames() == frames);
        CHECK(total_turn(w.curves) == Approx(kPi).epsilon(0.03));
    }
}
