// A join keeps within the range the input shows there (motion/join_overshoot.hpp).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

#include "av/motion_clip.hpp"
#include "cli_run.hpp"
#include "core/warp.hpp"
#include "motion/join_overshoot.hpp"
#include "motion_metrics.hpp"
#include "shared_data.hpp"
#include "temp_dir.hpp"

using namespace warp;

namespace {

// A curve whose two stretches the plan joins mismatch on the far side of the join: the
// repeated window [40, 80) ends rising steeply where it starts falling, so the fold's aliasing
// carries the join past the values either side holds.
Track bumpy_curve() {
    Track t = make_track(1, 160, 30.0);
    for (std::size_t f = 0; f < 160; ++f) {
        const double x = static_cast<double>(f);
        t.channels[0][f] = static_cast<float>(std::sin(2.0 * 3.14159265358979 * x / 37.0) + 0.02 * x);
    }
    return t;
}

Plan repeat_plan() {
    Plan p;
    p.input_frames = 160;
    p.windows = {{0, 80}, {40, 40}, {80, 80}};  // [40, 80) twice
    p.radii = {0, 12, 12, 0};
    return p;
}

// The input's lowest and highest value over the frames each output frame of a fold blends
// (the two stretches, and their neighbours), as the header states the range.
struct Band {
    double lo = INFINITY, hi = -INFINITY;
};
Band band_at(const Track& in, std::size_t fa, std::size_t fb) {
    Band b;
    for (std::size_t f : {fa, fb})
        for (std::size_t g = f - 1; g <= f + 1; ++g) {
            b.lo = std::min(b.lo, static_cast<double>(in.channels[0][g]));
            b.hi = std::max(b.hi, static_cast<double>(in.channels[0][g]));
        }
    return b;
}

}  // namespace

TEST_CASE("a join's fold is kept within the input's range at the frames it blends, the rest untouched",
          "[join_overshoot]") {
    const Track in = bumpy_curve();
    const Plan plan = repeat_plan();
    REQUIRE(check_plan(plan).empty());
    const Track plain = apply_plan(in, plan);
    Track kept = plain;
    apply_join_corrections(kept, join_overshoot_corrections(in, plan, BellShape::Smooth));
    const auto [lo, hi] = std::minmax_element(in.channels[0].begin(), in.channels[0].end());
    const double slack = 0.011 * (*hi - *lo);
    // Joins at output frames 80 (window [0, 80) then [40, 80)) and 120 ([40, 80) then [80, 160)).
    double plain_over = 0.0, kept_over = 0.0;
    for (const auto& [s, e, b] :
         {std::array<std::size_t, 3>{80, 80, 40}, std::array<std::size_t, 3>{120, 80, 80}})
        for (std::size_t i = 0; i < 24; ++i) {
            const std::size_t t = s - 12 + i;
            const std::size_t fa = e - 12 + i, fb = b - 12 + i;  // what output frame t blends
            const Band band = band_at(in, fa, fb);
            auto over = [&](double y) { return std::max({0.0, y - band.hi - slack, band.lo - slack - y}); };
            plain_over = std::max(plain_over, over(plain.channels[0][t]));
            kept_over = std::max(kept_over, over(kept.channels[0][t]));
        }
    INFO("overshoot plain " << plain_over << ", kept " << kept_over);
    CHECK(plain_over > 0.05);  // the case shows what it is for
    CHECK(kept_over < 1e-5);
    // Away from the folds the output is the plain one, bit for bit.
    for (std::size_t t = 0; t < 160; ++t)
        if (t < 68 || (t >= 92 && t < 108) || t >= 132) CHECK(kept.channels[0][t] == plain.channels[0][t]);
}

TEST_CASE("a plan with no jump needs no correction", "[join_overshoot]") {
    Plan p;
    p.input_frames = 160;
    p.windows = {{0, 80}, {80, 80}};
    p.radii = {0, 12, 0};
    CHECK(join_overshoot_corrections(bumpy_curve(), p, BellShape::Smooth).empty());
}

// media/walk.bvh fitted to media/voice.wav (150 of its 172 frames): the joins of the dropped
// cycle bent the left knee past the furthest the input ever does.
TEST_CASE("sync of the project's walk to its voice bends no leg joint further than the input does",
          "[join_overshoot]") {
    tfwarp_test::TempDir tmp;
    const std::string in = TFWARP_SOURCE_DIR "/media/walk.bvh", out = tmp.file("out.bvh");
    const tfwarp_test::Run r =
        tfwarp_test::run_tfwarp({"sync", in, out, "--to", TFWARP_SOURCE_DIR "/media/voice.wav", "-q"});
    INFO(r.err);
    REQUIRE(r.status == 0);
    const av::MotionClip a = av::read_motion(in), b = av::read_motion(out);
    const auto qa = motion_metrics::joint_quats(a.skeleton, a.raw),
               qb = motion_metrics::joint_quats(b.skeleton, b.raw);
    REQUIRE(qa.size() == qb.size());
    std::size_t k = 0, legs = 0;
    for (const JointChannels& j : a.skeleton.joints) {
        if (j.rotation_order.size() != 3) continue;
        const std::vector<Quat>&ja = qa[k], &jb = qb[k];
        ++k;
        if (j.name.find("Leg") == std::string::npos) continue;
        ++legs;
        double most_in = 0.0, most_out = 0.0;
        for (const Quat& q : ja) most_in = std::max(most_in, Eigen::AngleAxisd(q).angle());
        for (const Quat& q : jb) most_out = std::max(most_out, Eigen::AngleAxisd(q).angle());
        INFO(j.name << ": input bends up to " << most_in * 57.2958 << " degrees, output "
                    << most_out * 57.2958);
        CHECK(most_out <= most_in * 1.005);
    }
    CHECK(legs >= 4);
}

namespace {

// Per joint that moves (its input peak at least a tenth of the fastest's): the largest of its
// angular speed and acceleration in `b` over the same peak in `a`, the largest over the joints.
double peak_rate_ratio(const av::MotionClip& a, const av::MotionClip& b) {
    const auto wa = motion_metrics::angular_velocity(motion_metrics::joint_quats(a.skeleton, a.raw), false);
    const auto wb = motion_metrics::angular_velocity(motion_metrics::joint_quats(b.skeleton, b.raw), false);
    const auto peaks = [](const std::vector<Vec3>& w) {
        double speed = 0.0, accel = 0.0;
        for (std::size_t t = 0; t < w.size(); ++t) {
            speed = std::max(speed, w[t].norm());
            if (t + 1 < w.size()) accel = std::max(accel, (w[t + 1] - w[t]).norm());
        }
        return std::pair<double, double>{speed, accel};
    };
    double fastest = 0.0;
    for (const auto& w : wa) fastest = std::max(fastest, peaks(w).first);
    double worst = 0.0;
    for (std::size_t j = 0; j < wa.size() && j < wb.size(); ++j) {
        const auto [sa, aa] = peaks(wa[j]);
        if (sa < 0.1 * fastest) continue;
        const auto [sb, ab] = peaks(wb[j]);
        worst = std::max({worst, sb / sa, ab / std::max(aa, 1e-12)});
    }
    return worst;
}

}  // namespace

// The short captures whose seams were the worst (bench/motion.py, motion_edges): a walk of four
// and a half cycles halved (the length 9 frames off whole cycles), a walk round a pivot of two
// cycles halved (the turn kept in half the frames) and a clip of one cycle repeated (its cycle
// closes in value, not in slope). No joint turns or accelerates faster than 1.3 times the
// input's own peak.
TEST_CASE("short shared captures shortened or repeated keep every joint within 1.3x its input peak",
          "[join_overshoot]") {
    const std::string dir = shared_media_dir();
    if (dir.empty()) return;
    tfwarp_test::TempDir tmp;
    const std::pair<const char*, const char*> cases[] = {{"bandai1_walk_active_001.bvh", "73"},
                                                         {"bvhpython_test_freebvh.bvh", "34"},
                                                         {"games105_walk_forward.bvh", "200"}};
    for (const auto& [file, length] : cases) {
        INFO(file << " to " << length << " frames");
        const std::string in = dir + "/" + file, out = tmp.file(std::string(file) + ".out.bvh");
        const tfwarp_test::Run r = tfwarp_test::run_tfwarp({"stretch", in, out, "--length", length, "-q"});
        INFO(r.err);
        REQUIRE(r.status == 0);
        const av::MotionClip a = av::read_motion(in), b = av::read_motion(out);
        REQUIRE(b.raw.frames() == static_cast<std::size_t>(std::stoul(length)));
        CHECK(peak_rate_ratio(a, b) <= 1.3);
    }
}
