// Planted feet stay planted: the two-bone leg IK (motion/leg_ik.hpp) and the
// foot-locking pass after the warp (motion/foot_lock.hpp).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "av/motion_clip.hpp"
#include "cli_run.hpp"
#include "motion/foot_lock.hpp"
#include "motion/forward_kinematics.hpp"
#include "motion/joint_rates.hpp"
#include "motion/leg_ik.hpp"
#include "motion_metrics.hpp"
#include "shared_data.hpp"
#include "temp_dir.hpp"

using namespace warp;

namespace {

// Where the solved rotations put the knee and the ankle (the header's formula).
struct SolvedLeg {
    Vec3 knee, ankle;
};
SolvedLeg apply(const TwoBoneRotations& r, const Vec3& hip, const Vec3& knee, const Vec3& ankle) {
    return {hip + r.hip * (knee - hip), hip + r.hip * (knee - hip + r.knee * (ankle - knee))};
}

// Pelvis with a spine and two legs of hip (a zero-length hip joint first, as CMU files have),
// thigh, shin, ball and toe; every joint three rotation channels, the root three more of
// position. Rows are all zeros but the root's height.
SkeletonChannels test_skeleton() {
    SkeletonChannels s;
    long column = 0;
    auto add = [&](const char* name, int parent, std::array<double, 3> offset, bool position) {
        JointChannels j;
        j.name = name;
        j.parent = parent;
        j.offset = offset;
        if (position)
            for (int a = 0; a < 3; ++a) j.position_columns[a] = column++;
        j.rotation_order = "ZXY";
        j.rotation_columns = {column + 1, column + 2, column};  // channels listed Z, X, Y
        column += 3;
        s.joints.push_back(j);
        return static_cast<int>(s.joints.size() - 1);
    };
    const int pelvis = add("Pelvis", -1, {0, 0, 0}, true);
    add("Spine", pelvis, {0, 10, 0}, false);
    for (double side : {1.0, -1.0}) {
        const int hip_joint = add(side > 0 ? "LHipJoint" : "RHipJoint", pelvis, {0, 0, 0}, false);
        const int thigh = add(side > 0 ? "LeftUpLeg" : "RightUpLeg", hip_joint, {side * 9, -3, 0}, false);
        const int knee = add(side > 0 ? "LeftLeg" : "RightLeg", thigh, {0, -42, 1}, false);
        const int ankle = add(side > 0 ? "LeftFoot" : "RightFoot", knee, {0, -40, -2}, false);
        const int ball = add(side > 0 ? "LeftToeBase" : "RightToeBase", ankle, {0, -6, 12}, false);
        add(side > 0 ? "LeftToe" : "RightToe", ball, {0, 0, 5}, false);
    }
    s.column_count = static_cast<std::size_t>(column);
    return s;
}

}  // namespace

TEST_CASE("two-bone IK puts the ankle exactly on a reachable target and keeps both bone lengths",
          "[foot_lock]") {
    const Vec3 hip(1.0, 90.0, 2.0), knee(3.0, 48.0, 9.0), ankle(2.0, 9.0, 1.0);
    const double thigh = (knee - hip).norm(), shin = (ankle - knee).norm();
    const Vec3 bend = (hip - knee).cross(ankle - knee).normalized();
    // Reachable: between folded (|thigh - shin|, 2.8) and straight (thigh + shin, 82.4) from the hip.
    for (const Vec3& target :
         {Vec3(10.0, 15.0, -6.0), Vec3(-4.0, 30.0, 15.0), Vec3(2.5, 9.5, 1.5), Vec3(30.0, 70.0, 0.0)}) {
        INFO("target " << target.transpose());
        const TwoBoneRotations r = solve_two_bone_ik(hip, knee, ankle, target, bend);
        CHECK(r.reached);
        const SolvedLeg s = apply(r, hip, knee, ankle);
        CHECK((s.ankle - target).norm() < 1e-9);
        CHECK((s.knee - hip).norm() == Approx(thigh).epsilon(1e-12));
        CHECK((s.ankle - s.knee).norm() == Approx(shin).epsilon(1e-12));
        // The knee bends the way it did: the hinge turns with the leg, it does not flip.
        const Vec3 new_bend = (hip - s.knee).cross(s.ankle - s.knee).normalized();
        CHECK(new_bend.dot(r.hip * bend) > 0.999);
    }
}

TEST_CASE("two-bone IK points a stretched leg at a target out of reach and says so", "[foot_lock]") {
    const Vec3 hip(0.0, 90.0, 0.0), knee(0.0, 50.0, 5.0), ankle(0.0, 10.0, 0.0);
    const Vec3 target(60.0, 0.0, 0.0);
    const TwoBoneRotations r = solve_two_bone_ik(hip, knee, ankle, target, Vec3::UnitX());
    CHECK_FALSE(r.reached);
    const SolvedLeg s = apply(r, hip, knee, ankle);
    CHECK((s.ankle - hip).normalized().dot((target - hip).normalized()) > 1.0 - 1e-12);
    CHECK((s.ankle - hip).norm() == Approx((knee - hip).norm() + (ankle - knee).norm()).epsilon(1e-6));
}

TEST_CASE("the legs are hip, knee and ankle around the two longest bones of each foot's chain",
          "[foot_lock]") {
    const SkeletonChannels s = test_skeleton();
    std::vector<double> row(s.column_count, 0.0);
    // Feet as detect_footfalls names them: the toe leaves.
    std::vector<int> feet;
    for (std::size_t j = 0; j < s.joints.size(); ++j)
        if (s.joints[j].name == "LeftToe" || s.joints[j].name == "RightToe")
            feet.push_back(static_cast<int>(j));
    const std::vector<LegChain> legs = find_leg_chains(s, feet, row.data());
    REQUIRE(legs.size() == 2);
    for (std::size_t k = 0; k < 2; ++k) {
        const std::string side = k == 0 ? "Left" : "Right";
        CHECK(s.joints[legs[k].hip].name == side + "UpLeg");
        CHECK(s.joints[legs[k].knee].name == side + "Leg");
        CHECK(s.joints[legs[k].ankle].name == side + "Foot");
    }
}

TEST_CASE("a walk with no contact sliding more than the input's is left byte for byte", "[foot_lock]") {
    const std::string dir = shared_media_dir();
    if (dir.empty()) return;
    const av::MotionClip input = av::read_motion(dir + "/games105_walk_forward.bvh");
    const FootContactReference ref = measure_foot_contacts(input.skeleton, input.raw, 1);
    REQUIRE(ref.legs.size() == 2);
    Track out = input.raw;  // the input itself: every contact shows itself
    std::vector<std::size_t> source(out.frames());
    for (std::size_t f = 0; f < source.size(); ++f) source[f] = f;
    const FootLockReport report = lock_feet(out, input.skeleton, ref, RootMode::Travel, 0, false, source);
    CHECK(report.contacts > 0);
    CHECK(report.held == 0);
    CHECK(report.frames_changed == 0);
    CHECK(out.channels == input.raw.channels);
}

TEST_CASE("foot contacts measured with only the legs' channels left are those of the whole input",
          "[foot_lock]") {
    const std::string dir = shared_media_dir();
    if (dir.empty()) return;
    const av::MotionClip input = av::read_motion(dir + "/bandai1_walk_normal_001.bvh");
    const FootContactReference whole = measure_foot_contacts(input.skeleton, input.raw, 1);
    const FootContactLegs legs = find_contact_legs(input.skeleton, input.raw, 1);
    REQUIRE(legs.legs.size() == 2);
    Track kept = input.raw;
    std::size_t released = 0;
    for (std::size_t c = 0; c < kept.channel_count(); ++c)
        if (!legs.channels[c]) {
            kept.channels[c].clear();
            ++released;
        }
    CHECK(released > kept.channel_count() / 2);  // the arms, spine and head are not read
    const FootContactReference part = measure_foot_contacts(input.skeleton, kept, legs, 1);
    REQUIRE(part.legs.size() == whole.legs.size());
    CHECK(part.contacts == whole.contacts);
    CHECK(part.slide == whole.slide);
    CHECK(part.low == whole.low);
    CHECK(part.swing == whole.swing);
    CHECK(part.slide_at == whole.slide_at);
}

namespace {

// Per contact of one foot (frames in the lowest 15 % of its height range, as bench/motion.py
// counts them): the farthest the foot gets, on the ground, from where it landed.
std::vector<double> contact_drifts(const av::MotionClip& m, const std::string& joint) {
    std::size_t j = 0;
    while (j < m.skeleton.joints.size() && m.skeleton.joints[j].name != joint) ++j;
    REQUIRE(j < m.skeleton.joints.size());
    std::vector<JointPose> poses;
    std::vector<double> row(m.skeleton.column_count);
    std::vector<Vec3> p(m.raw.frames());
    for (std::size_t t = 0; t < p.size(); ++t) {
        for (std::size_t c = 0; c < row.size(); ++c) row[c] = m.raw.channels[c][t];
        forward_kinematics(poses, m.skeleton, row.data());
        p[t] = poses[j].position;
    }
    double lo = INFINITY, hi = -INFINITY;
    for (const Vec3& v : p) lo = std::min(lo, v.y()), hi = std::max(hi, v.y());
    std::vector<double> drifts;
    std::size_t t = 0;
    while (t < p.size()) {
        if (!(p[t].y() < lo + 0.15 * (hi - lo))) {
            ++t;
            continue;
        }
        const Vec3 landed = p[t];
        double far = 0.0;
        for (; t < p.size() && p[t].y() < lo + 0.15 * (hi - lo); ++t)
            far = std::max(far, std::hypot(p[t].x() - landed.x(), p[t].z() - landed.z()));
        drifts.push_back(far);
    }
    return drifts;
}

}  // namespace

// bvhpython x2: its folds join feet planted at different places (bench/RESULTS.md, motion: foot
// slide 1.18x the input's with --feet free, both feet low and moving apart for a few frames at
// each join). Held, the feet slide about as the input's, no contact drifts much further than the
// input's furthest for that foot, and the seams stay as they were. "About" and "much": since
// the joins are kept within the input's range (motion/join_overshoot.hpp), which also takes the
// free output's worst drift from 15.8 cm to 13.4 (the input's right foot drifts 12.5 at most),
// one left-foot contact the lock does not hold (it slides less than twice the input's) drifts
// 3.8 cm where the input's drift 3.5 at most, and all frames slide 1.02x the input's.
TEST_CASE("tfwarp stretch x2 of the walk-and-turn clip keeps its planted feet planted", "[foot_lock]") {
    const std::string dir = shared_media_dir();
    if (dir.empty()) return;
    const std::string in = dir + "/bvhpython_test_freebvh.bvh";
    tfwarp_test::TempDir tmp;
    const std::string locked = tmp.file("lock.bvh"), free = tmp.file("free.bvh");
    const tfwarp_test::Run a = tfwarp_test::run_tfwarp({"stretch", in, locked, "--factor", "2"});
    const tfwarp_test::Run b =
        tfwarp_test::run_tfwarp({"stretch", in, free, "--factor", "2", "--feet", "free"});
    INFO(a.err << b.err);
    REQUIRE(a.status == 0);
    REQUIRE(b.status == 0);
    const av::MotionClip input = av::read_motion(in), out = av::read_motion(locked),
                         loose = av::read_motion(free);
    REQUIRE(out.raw.frames() == 138);
    const double slide_in = motion_metrics::foot_slide(input.skeleton, input.raw);
    const double slide_free = motion_metrics::foot_slide(loose.skeleton, loose.raw);
    const double slide_out = motion_metrics::foot_slide(out.skeleton, out.raw);
    INFO("foot slide in " << slide_in << ", free " << slide_free << ", locked " << slide_out);
    CHECK(slide_free > 1.1 * slide_in);
    CHECK(slide_out < 1.05 * slide_in);

    for (const char* foot : {"mixamorig:LeftFoot", "mixamorig:RightFoot"}) {
        const std::vector<double> d_in = contact_drifts(input, foot), d_out = contact_drifts(out, foot),
                                  d_free = contact_drifts(loose, foot);
        REQUIRE(!d_in.empty());
        const double limit = *std::max_element(d_in.begin(), d_in.end());
        INFO(foot << ": the input's contacts drift up to " << limit);
        CHECK(*std::max_element(d_free.begin(), d_free.end()) > limit);  // what the pass repairs
        for (double d : d_out) CHECK(d <= 1.1 * limit);
    }
    // The seams: no frame steps or jumps more than the input's own largest.
    const auto s_in = motion_metrics::frame_stats(input.skeleton, input.raw);
    const auto s_out = motion_metrics::frame_stats(out.skeleton, out.raw);
    CHECK(*std::max_element(s_out.pose_step.begin(), s_out.pose_step.end()) <=
          1.01 * *std::max_element(s_in.pose_step.begin(), s_in.pose_step.end()));
    CHECK(*std::max_element(s_out.velocity_jump.begin(), s_out.velocity_jump.end()) <=
          1.01 * *std::max_element(s_in.velocity_jump.begin(), s_in.velocity_jump.end()));
}

namespace {

// Per leg joint the IK turned (hip, knee, ankle of both legs): the largest ratio, over the
// frames where the locked output differs from the free one, of the locked output's angular
// speed (acceleration) to the larger of the input's peak for that joint and the free output's
// at the same frame (a seam the warp made fast is not the IK's doing).
struct IkExcess {
    double speed = 0.0, accel = 0.0;
    bool changed = false;  // the lock changed some frame
};
IkExcess ik_excess(const av::MotionClip& input, const av::MotionClip& locked, const av::MotionClip& loose) {
    const FootContactReference ref = measure_foot_contacts(input.skeleton, input.raw, 1);
    REQUIRE(ref.legs.size() == 2);
    const std::size_t n = locked.raw.frames();
    REQUIRE(loose.raw.frames() == n);
    std::vector<char> changed(n, 0);
    for (std::size_t c = 0; c < locked.raw.channel_count(); ++c)
        for (std::size_t f = 0; f < n; ++f)
            if (locked.raw.channels[c][f] != loose.raw.channels[c][f]) changed[f] = 1;
    IkExcess e;
    e.changed = std::find(changed.begin(), changed.end(), 1) != changed.end();
    for (const LegChain& leg : ref.legs)
        for (std::size_t j : {leg.hip, leg.knee, leg.ankle}) {
            const JointChannels& joint = input.skeleton.joints[j];
            const JointRates in = joint_rates(input.raw, joint, false);
            const JointRates out = joint_rates(locked.raw, joint, false),
                             free = joint_rates(loose.raw, joint, false);
            const double peak_speed = *std::max_element(in.speed.begin(), in.speed.end());
            const double peak_accel = *std::max_element(in.accel.begin(), in.accel.end());
            for (std::size_t t = 0; t < out.speed.size(); ++t)
                if (changed[t] || changed[t + 1])
                    e.speed = std::max(e.speed, out.speed[t] / std::max(peak_speed, free.speed[t]));
            for (std::size_t t = 0; t < out.accel.size(); ++t)
                if (changed[t] || changed[t + 1] || changed[t + 2])
                    e.accel = std::max(e.accel, out.accel[t] / std::max(peak_accel, free.accel[t]));
        }
    return e;
}

}  // namespace

// The brisk Bandai walk x1.5: a contact at a fold is held by bending a knee that the warp had
// nearly straight, and the knee's angle, steep in the ankle's distance there, jumps for a frame.
TEST_CASE("the foot lock's IK never turns a leg joint faster or harder than the input does", "[foot_lock]") {
    const std::string dir = shared_media_dir();
    if (dir.empty()) return;
    const std::string in = dir + "/bandai1_walk_active_001.bvh";
    tfwarp_test::TempDir tmp;
    bool changed_any = false;
    for (const char* factor : {"1.5", "2", "3.5"}) {
        const std::string locked = tmp.file("lock.bvh"), free = tmp.file("free.bvh");
        const tfwarp_test::Run a = tfwarp_test::run_tfwarp({"stretch", in, locked, "--factor", factor});
        const tfwarp_test::Run b =
            tfwarp_test::run_tfwarp({"stretch", in, free, "--factor", factor, "--feet", "free"});
        INFO("x" << factor << ": " << a.err << b.err);
        REQUIRE(a.status == 0);
        REQUIRE(b.status == 0);
        const av::MotionClip input = av::read_motion(in), out = av::read_motion(locked),
                             loose = av::read_motion(free);
        const IkExcess e = ik_excess(input, out, loose);
        INFO("IK speed / peak " << e.speed << ", accel / peak " << e.accel);
        // The written file keeps six digits: a hair over 1 is rounding, not a spike.
        CHECK(e.speed <= 1.01);
        CHECK(e.accel <= 1.01);
        // Where the lock holds feet it still holds them (it is not switched off to pass).
        if (e.changed)
            CHECK(motion_metrics::foot_slide(out.skeleton, out.raw) <
                  motion_metrics::foot_slide(loose.skeleton, loose.raw));
        changed_any = changed_any || e.changed;
    }
    CHECK(changed_any);
}
