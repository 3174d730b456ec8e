#include "motion/foot_lock.hpp"

#include <algorithm>
#include <cmath>

#include "core/raised_cosine.hpp"
#include "motion/forward_kinematics.hpp"
#include "warp/footfalls.hpp"

namespace warp {

namespace {

constexpr double kPi = 3.14159265358979323846;

double percentile(std::vector<double> v, double p) {
    if (v.empty()) return 0.0;
    const auto k = static_cast<std::size_t>(std::clamp(p, 0.0, 1.0) * static_cast<double>(v.size() - 1));
    std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
    return v[k];
}

Vec3 horizontal(Vec3 v, int up) {
    v[up] = 0.0;
    return v;
}

// World positions of every leg's ankle at every frame, and the travel joint's ground position
// and world orientation at the frames `root_frames` names.
struct LegPaths {
    std::vector<std::vector<Vec3>> ankle;  // [leg][frame]
    std::vector<Vec3> hinge;               // [leg]: sum of the bent knee's unit hinge, hip joint's frame
    std::vector<JointPose> root;           // one per entry of root_frames
};

// The joints on the chains from the root down to the legs' ankles (and the travel joint), and
// their channels: a 60-joint skeleton needs 10 or so of its joints to pose the feet.
struct ChainColumns {
    std::vector<char> needed;  // per joint
    std::vector<long> columns;
};

ChainColumns chain_columns(const SkeletonChannels& skeleton, const std::vector<LegChain>& legs,
                           int travel_joint) {
    ChainColumns out;
    out.needed.assign(skeleton.joints.size(), 0);
    auto need = [&](long j) {
        for (; j >= 0 && !out.needed[static_cast<std::size_t>(j)];
             j = skeleton.joints[static_cast<std::size_t>(j)].parent) {
            out.needed[static_cast<std::size_t>(j)] = 1;
            for (const auto* cols : {&skeleton.joints[static_cast<std::size_t>(j)].position_columns,
                                     &skeleton.joints[static_cast<std::size_t>(j)].rotation_columns})
                for (long c : *cols)
                    if (c >= 0) out.columns.push_back(c);
        }
    };
    for (const LegChain& leg : legs) need(static_cast<long>(leg.ankle));
    need(travel_joint);
    return out;
}

LegPaths leg_paths(const SkeletonChannels& skeleton, const Track& raw, const std::vector<LegChain>& legs,
                   int travel_joint, const std::vector<std::size_t>& root_frames) {
    const std::size_t n = raw.frames();
    LegPaths out;
    out.ankle.assign(legs.size(), std::vector<Vec3>(n));
    out.hinge.assign(legs.size(), Vec3::Zero());
    out.root.resize(root_frames.size());
    // Only the chains down to the ankles (and the travel joint) are posed, and only their
    // channels read.
    const ChainColumns chains = chain_columns(skeleton, legs, travel_joint);
    const std::vector<char>& needed = chains.needed;
    const std::vector<long>& columns = chains.columns;
    std::vector<JointPose> poses;
    std::vector<double> row(skeleton.column_count, 0.0);
    for (std::size_t f = 0; f < n; ++f) {
        for (long c : columns)
            row[static_cast<std::size_t>(c)] = raw.channels[static_cast<std::size_t>(c)][f];
        forward_kinematics(poses, skeleton, row.data(), needed);
        for (std::size_t k = 0; k < legs.size(); ++k) {
            const JointPose &hip = poses[legs[k].hip], &knee = poses[legs[k].knee],
                            &ankle = poses[legs[k].ankle];
            out.ankle[k][f] = ankle.position;
            const Vec3 up = hip.position - knee.position, down = ankle.position - knee.position;
            const Vec3 bend = up.cross(down);
            // Knees bent by more than 10 degrees only: a straight one's plane is noise.
            if (bend.norm() > std::sin(10.0 * kPi / 180.0) * up.norm() * down.norm())
                out.hinge[k] += hip.orientation.conjugate() * bend.normalized();
        }
        for (std::size_t r = 0; r < root_frames.size(); ++r)
            if (root_frames[r] == f && travel_joint >= 0)
                out.root[r] = poses[static_cast<std::size_t>(travel_joint)];
    }
    return out;
}

struct Contact {
    std::size_t begin = 0, end = 0;  // frames [begin, end) of a path
    double slide = 0.0;              // mean horizontal speed relative to the ground over them
};

// Runs of at least two frames where the ankle is below `low_limit` and its horizontal step
// against the ground (ground_step per frame) is shorter than `fast`, or where `planted` says the
// frame shows a planted input frame (a fold that drags a planted foot drags it fast). Frame t's
// step is t -> t + 1 (the last frame takes the one before), as bench/motion.py measures slide.
std::vector<Contact> find_contacts(const std::vector<Vec3>& p, int up, double low_limit, double fast,
                                   const Vec3& ground_step, const std::vector<char>& planted = {}) {
    const std::size_t n = p.size();
    std::vector<Contact> out;
    if (n < 2) return out;
    auto step = [&](std::size_t t) {
        const std::size_t a = t + 1 < n ? t : t - 1;
        return horizontal(p[a + 1] - p[a] - ground_step, up).norm();
    };
    auto in_contact = [&](std::size_t t) {
        return p[t][up] < low_limit && (step(t) < fast || (t < planted.size() && planted[t]));
    };
    std::size_t t = 0;
    while (t < n) {
        if (!in_contact(t)) {
            ++t;
            continue;
        }
        Contact c;
        c.begin = t;
        double sum = 0.0;
        while (t < n && in_contact(t)) sum += step(t++);
        c.end = t;
        c.slide = sum / static_cast<double>(c.end - c.begin);
        if (c.end - c.begin >= 2) out.push_back(c);
    }
    return out;
}

// Heading of an orientation about the up axis (radians): the angle that takes axis
// (up + 1) % 3 to where the orientation turns it, projected on the ground.
double heading_of(const Quat& q, int up) {
    const int b = (up + 1) % 3, c = (up + 2) % 3;
    const Vec3 f = q * Vec3::Unit(b);
    return std::atan2(f[c], f[b]);
}

double wrapped(double a) { return std::remainder(a, 2.0 * kPi); }

// A turn about the up axis and a ground shift: where the world of one frame lies in another's.
struct GroundMove {
    Quat turn = Quat::Identity();
    Vec3 from = Vec3::Zero(), to = Vec3::Zero();  // x -> to + turn * (x - from)
    Vec3 apply(const Vec3& x) const { return to + turn * (x - from); }
    Vec3 undo(const Vec3& x) const { return from + turn.conjugate() * (x - to); }
};

// move convolved with a raised-cosine kernel `width` frames wide (sums to 1; beyond the ends
// the moves are taken as zero); w is widened to every frame the smoothed move reaches.
std::vector<Vec3> smoothed(const std::vector<Vec3>& move, std::vector<double>& w, std::size_t width) {
    const std::size_t n = move.size();
    const std::vector<double> kernel = raised_cosine_kernel(width);
    const long half = static_cast<long>(width / 2);
    std::vector<Vec3> out(n, Vec3::Zero());
    std::vector<double> reach(n, 0.0);
    for (std::size_t t = 0; t < n; ++t) {
        if (!(w[t] > 0.0)) continue;
        for (std::size_t i = 0; i < width; ++i) {
            const long u = static_cast<long>(t) + static_cast<long>(i) - half;
            if (u < 0 || u >= static_cast<long>(n)) continue;
            out[static_cast<std::size_t>(u)] += kernel[i] * move[t];
            reach[static_cast<std::size_t>(u)] = 1.0;
        }
    }
    for (std::size_t t = 0; t < n; ++t) w[t] = std::max(w[t], reach[t]);
    return out;
}

// The target, pulled towards the hip where reaching it would straighten the knee: beyond half
// the way from the ankle's own distance to the leg's full length the distance approaches full
// length smoothly (slope 1 where it starts), so a held foot that the stretched leg cannot quite
// reach stops short instead of snapping the knee straight.
Vec3 within_reach(const Vec3& target, const Vec3& hip, const Vec3& knee, const Vec3& ankle) {
    const double full = ((knee - hip).norm() + (ankle - knee).norm()) * (1.0 - 1e-6);
    const double now = (ankle - hip).norm();
    const Vec3 to = target - hip;
    const double wanted = to.norm();
    const double room = full - now;
    if (!(room > 0.0) || !(wanted > now + 0.5 * room)) return target;
    const double knee_point = now + 0.5 * room, rest = full - knee_point;
    const double d = knee_point + rest * (1.0 - std::exp(-(wanted - knee_point) / rest));
    return hip + to * (d / wanted);
}

}  // namespace

FootContactLegs find_contact_legs(const SkeletonChannels& skeleton, const Track& input, int up_axis) {
    FootContactLegs out;
    const std::size_t n = input.frames();
    out.channels.assign(input.channel_count(), false);
    if (skeleton.joints.empty() || n < 4 || input.channel_count() != skeleton.column_count) return out;
    // The feet are the lowest leaves on average: every k-th frame of a long clip finds them as
    // well as all of its frames (and costs a fraction of posing every joint of every frame).
    const std::size_t stride = std::max<std::size_t>(1, n / 2000);
    Track sparse;
    const Track* looked = &input;
    if (stride > 1) {
        sparse.rate = input.rate / static_cast<double>(stride);
        sparse.channels.resize(input.channel_count());
        for (std::size_t c = 0; c < input.channel_count(); ++c)
            for (std::size_t f = 0; f < n; f += stride) sparse.channels[c].push_back(input.channels[c][f]);
        looked = &sparse;
    }
    const Footfalls footfalls = detect_footfalls(skeleton, *looked, up_axis);
    if (footfalls.feet.empty()) return out;
    out.first_row.resize(skeleton.column_count);
    for (std::size_t c = 0; c < out.first_row.size(); ++c) out.first_row[c] = input.channels[c][0];
    out.legs = find_leg_chains(skeleton, footfalls.feet, out.first_row.data());
    if (out.legs.empty()) return out;
    out.channels[0] = true;  // the track's length
    for (long c : chain_columns(skeleton, out.legs, -1).columns)
        out.channels[static_cast<std::size_t>(c)] = true;
    return out;
}

FootContactReference measure_foot_contacts(const SkeletonChannels& skeleton, const Track& input, int up_axis,
                                           const FootLockParams& params) {
    return measure_foot_contacts(skeleton, input, find_contact_legs(skeleton, input, up_axis), up_axis,
                                 params);
}

FootContactReference measure_foot_contacts(const SkeletonChannels& skeleton, const Track& input,
                                           const FootContactLegs& found, int up_axis,
                                           const FootLockParams& params) {
    FootContactReference ref;
    ref.up_axis = up_axis;
    const std::size_t n = input.frames();
    if (found.legs.empty()) return ref;
    const std::vector<LegChain>& legs = found.legs;
    std::vector<JointPose> rest;
    forward_kinematics(rest, skeleton, found.first_row.data());
    const LegPaths paths = leg_paths(skeleton, input, legs, -1, {});
    double slide = 0.0;
    std::size_t frames = 0;
    for (std::size_t k = 0; k < legs.size(); ++k) {
        const std::vector<Vec3>& p = paths.ankle[k];
        std::vector<double> h(n);
        for (std::size_t f = 0; f < n; ++f) h[f] = p[f][up_axis];
        const double lo = percentile(h, 0.05), hi = percentile(h, 0.95);
        if (!(hi - lo > 1e-6 * (1.0 + std::abs(hi)))) continue;
        const double limit = lo + params.low * (hi - lo);
        std::vector<double> swing;
        for (std::size_t f = 0; f + 1 < n; ++f)
            if (!(h[f] < limit)) swing.push_back(horizontal(p[f + 1] - p[f], up_axis).norm());
        const double swing_speed = percentile(swing, 0.5);
        if (!(swing_speed > 0.0)) continue;
        ref.legs.push_back(legs[k]);
        ref.low.push_back(lo);
        ref.high.push_back(hi);
        ref.swing.push_back(swing_speed);
        const LegChain& leg = legs[k];
        ref.hinge.push_back(paths.hinge[k].norm() > 0.0 ? Vec3(paths.hinge[k].normalized()) : Vec3::UnitX());
        ref.length.push_back((rest[leg.knee].position - rest[leg.hip].position).norm() +
                             (rest[leg.ankle].position - rest[leg.knee].position).norm());
        std::vector<float> at(n, -1.0f);
        for (const Contact& c : find_contacts(p, up_axis, limit, params.slow * swing_speed, Vec3::Zero())) {
            for (std::size_t f = c.begin; f < c.end; ++f) {
                const std::size_t t = f + 1 < n ? f : f - 1;
                at[f] = static_cast<float>(horizontal(p[t + 1] - p[t], up_axis).norm());
            }
            slide += c.slide * static_cast<double>(c.end - c.begin);
            frames += c.end - c.begin;
            ++ref.contacts;
        }
        ref.slide_at.push_back(std::move(at));
        std::array<JointRatePeak, 3> peak;
        const std::size_t joints[3] = {leg.hip, leg.knee, leg.ankle};
        for (int i = 0; i < 3; ++i)
            peak[i] = peak_rates(joint_rates(input, skeleton.joints[joints[i]], false), input.rate);
        ref.peak.push_back(peak);
    }
    ref.slide = frames > 0 ? slide / static_cast<double>(frames) : 0.0;
    if (frames == 0) ref.legs.clear();
    return ref;
}

std::vector<std::size_t> loop_sources(std::size_t begin, std::size_t distinct, std::size_t cycles,
                                      std::size_t frames, std::size_t input_frames) {
    std::vector<std::size_t> source(frames, 0);
    if (input_frames == 0) return source;
    // One cycle repeated: the loop's frames run through it `cycles` times.
    const std::size_t period =
        distinct < cycles && cycles > 0 ? std::max<std::size_t>(1, frames / cycles) : frames;
    for (std::size_t u = 0; u < frames; ++u) source[u] = std::min(begin + u % period, input_frames - 1);
    return source;
}

namespace {

// In place, the ground under the feet moves back at the walking speed: the median step of the
// low feet, per axis. Zero when the root travels.
Vec3 ground_step_of(const LegPaths& paths, const std::vector<double>& limit, std::size_t n, int up,
                    RootMode root) {
    Vec3 ground_step = Vec3::Zero();
    if (root != RootMode::InPlace) return ground_step;
    std::array<std::vector<double>, 3> steps;
    for (std::size_t k = 0; k < limit.size(); ++k)
        for (std::size_t f = 0; f + 1 < n; ++f)
            if (paths.ankle[k][f][up] < limit[k]) {
                const Vec3 d = horizontal(paths.ankle[k][f + 1] - paths.ankle[k][f], up);
                for (int a = 0; a < 3; ++a) steps[a].push_back(d[a]);
            }
    for (int a = 0; a < 3; ++a) ground_step[a] = a == up ? 0.0 : percentile(steps[a], 0.5);
    return ground_step;
}

// A loop's frame 0 follows its last frame in a world moved by the root's travel over the loop:
// the root's ground pose one frame step past the last frame, against frame 0's.
GroundMove loop_wrap(const LegPaths& paths, int up) {
    GroundMove wrap;
    const JointPose &first = paths.root[0], &before = paths.root[1], &last = paths.root[2];
    const double turn_step = wrapped(heading_of(last.orientation, up) - heading_of(before.orientation, up));
    const Quat step_turn(Eigen::AngleAxisd(turn_step, Vec3::Unit(up)));
    const Vec3 next = horizontal(last.position + step_turn * (last.position - before.position), up);
    const double turn =
        wrapped(heading_of(last.orientation, up) + turn_step - heading_of(first.orientation, up));
    wrap.turn = Quat(Eigen::AngleAxisd(turn, Vec3::Unit(up)));
    wrap.from = horizontal(first.position, up);
    wrap.to = next;
    return wrap;
}

// A loop is read from a frame in the middle of the foot's longest swing, so that no contact (nor
// its ease) crosses the ends of what is read.
std::size_t middle_of_longest_swing(const std::vector<Vec3>& a, int up, double limit) {
    const std::size_t n = a.size();
    std::size_t start = 0, best = 0, run = 0;
    for (std::size_t i = 0; i < 2 * n; ++i) {
        const std::size_t f = i % n;
        run = a[f][up] < limit ? 0 : run + 1;
        if (run > best && run <= n) {
            best = run;
            start = (f + n - run / 2) % n;
        }
    }
    return start;
}

// One leg's ankle path as lock_feet reads it: from `start` on, frames past the wrap carried
// into the next repeat's world; its horizontal correction and that correction's weight.
struct LegPass {
    std::size_t start = 0;
    std::vector<Vec3> p;
    std::vector<double> w;
    std::vector<Vec3> move;
};

// What one held contact needs besides the leg's pass.
struct HoldSettings {
    double natural = 0.0;  // the input's slide over the frames the contact shows
    Vec3 ground_step;
    std::size_t ease = 0;
};

// The contact's path against the ground, shrunk about its mean point until it slides as the
// input does (a still foot, where the input's stood still). Whole inside the contact and for
// half the smoothing's span beyond it (so the smoothing leaves the contact's own frames nearly
// whole); further out, the edge's correction fades out along a raised cosine, so the swing
// keeps its own path.
void hold_contact(LegPass& leg, const Contact& c, const HoldSettings& h, int up) {
    const std::size_t n = leg.p.size(), ease = h.ease;
    const double keep = std::clamp(h.natural / c.slide, 0.0, 1.0);
    Vec3 mean = Vec3::Zero();
    auto on_ground = [&](std::size_t i) -> Vec3 {
        return horizontal(leg.p[i], up) -
               (static_cast<double>(i) - static_cast<double>(c.begin)) * h.ground_step;
    };
    for (std::size_t i = c.begin; i < c.end; ++i) mean += on_ground(i);
    mean /= static_cast<double>(c.end - c.begin);
    auto correction = [&](std::size_t i) -> Vec3 { return (1.0 - keep) * (mean - on_ground(i)); };
    const std::size_t held_lo = c.begin >= ease / 2 ? c.begin - ease / 2 : 0,
                      held_hi = std::min(n, c.end + ease / 2);
    const std::size_t lo = held_lo >= ease ? held_lo - ease : 0, hi = std::min(n, held_hi + ease);
    for (std::size_t i = lo; i < hi; ++i) {
        const double off = i < held_lo    ? static_cast<double>(held_lo - i)
                           : i >= held_hi ? static_cast<double>(i + 1 - held_hi)
                                          : 0.0;
        const double wi = 0.5 + 0.5 * std::cos(kPi * off / static_cast<double>(ease + 1));
        if (!(wi > leg.w[i])) continue;
        leg.w[i] = wi;
        leg.move[i] = wi * correction(std::clamp(i, c.begin, c.end - 1));
    }
}

// Per leg and frame: the weight of the ankle's correction (0: none) and its target.
struct LegTargets {
    std::vector<std::vector<double>> weight;
    std::vector<std::vector<Vec3>> target;
};

// What every leg's pass reads.
struct LockSetting {
    const FootContactReference& reference;
    const std::vector<std::size_t>& source;
    const FootLockParams& params;
    const LegPaths& paths;
    std::vector<double> limit;  // per leg: the ankle's height below which it is low
    Vec3 ground_step;
    GroundMove wrap;
    std::size_t ease = 0;
    bool cyclic = false;
    int up = 1;

    LockSetting(const FootContactReference& r, const std::vector<std::size_t>& s, const FootLockParams& p,
                const LegPaths& l)
        : reference(r), source(s), params(p), paths(l) {}

    // The input's slide at the input frame output frame f shows (< 0: not in contact there).
    float input_slide(std::size_t k, std::size_t f) const {
        const std::vector<float>& slide = reference.slide_at[k];
        return f < source.size() && source[f] < slide.size() ? slide[source[f]] : -1.0f;
    }
    LegPass read_leg(std::size_t k) const;
    void correct_leg(LegTargets& out, FootLockReport& report, std::size_t k) const;
};

LegPass LockSetting::read_leg(std::size_t k) const {
    const std::vector<Vec3>& a = paths.ankle[k];
    const std::size_t n = a.size();
    LegPass leg;
    if (cyclic) leg.start = middle_of_longest_swing(a, up, limit[k]);
    leg.p.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        const std::size_t f = (leg.start + i) % n;
        leg.p[i] = f < leg.start ? wrap.apply(a[f]) : a[f];
    }
    leg.w.assign(n, 0.0);
    leg.move.assign(n, Vec3::Zero());  // horizontal correction of the ankle
    return leg;
}

void LockSetting::correct_leg(LegTargets& out, FootLockReport& report, std::size_t k) const {
    const std::vector<Vec3>& a = paths.ankle[k];
    const std::size_t n = a.size();
    LegPass leg = read_leg(k);
    std::vector<char> planted(n, 0);
    for (std::size_t i = 0; i < n; ++i) planted[i] = input_slide(k, (leg.start + i) % n) >= 0.0f;
    const double fast = params.slow * reference.swing[k];
    for (const Contact& c : find_contacts(leg.p, up, limit[k], fast, ground_step, planted)) {
        ++report.contacts;
        // The input's slide over the frames this contact shows (its mean where they are not in
        // contact there).
        double natural = 0.0;
        for (std::size_t i = c.begin; i < c.end; ++i) {
            const float s = input_slide(k, (leg.start + i) % n);
            natural += s >= 0.0f ? s : reference.slide;
        }
        natural /= static_cast<double>(c.end - c.begin);
        const double frames = static_cast<double>(c.end - c.begin);
        if (!(c.slide > params.tolerance * natural) ||
            !((c.slide - natural) * frames > params.drift * reference.length[k]))
            continue;
        ++report.held;
        hold_contact(leg, c, {natural, ground_step, ease}, up);
    }
    // The corrections, smoothed over the ease's span, so that the correction's velocity, not
    // only the correction, runs on without a step at a contact's edges (a step there shows as a
    // jump of the leg's angular velocity).
    const std::vector<Vec3> smooth = smoothed(leg.move, leg.w, ease);
    for (std::size_t i = 0; i < n; ++i) {
        if (!(leg.w[i] > 0.0)) continue;
        const std::size_t f = (leg.start + i) % n;
        Vec3 t = leg.p[i] + smooth[i];
        if (f < leg.start) t = wrap.undo(t);
        out.weight[k][f] = leg.w[i];
        out.target[k][f] = t;
        report.largest_move = std::max(report.largest_move, (t - a[f]).norm());
    }
}

// The leg's hip, knee and ankle rotations after the IK, written as Euler angles in each joint's
// channel order, continuous with the angles the frame had (row).
void write_leg_rotations(Track& raw, std::size_t f, const SkeletonChannels& skeleton,
                         const std::pair<std::size_t, Quat> (&local)[3], const std::vector<double>& row) {
    for (const auto& [j, q] : local) {
        const JointChannels& joint = skeleton.joints[j];
        std::array<long, 3> column{};
        std::array<double, 3> before{};
        for (int i = 0; i < 3; ++i) {
            column[i] = joint.rotation_columns[joint.rotation_order[i] - 'X'];
            before[i] = row[column[i]];
        }
        const std::array<double, 3> e =
            quat_to_euler_degrees_continuous(q.normalized(), joint.rotation_order, before);
        for (int i = 0; i < 3; ++i)
            raw.channels[static_cast<std::size_t>(column[i])][f] = static_cast<float>(e[i]);
    }
}

// Each changed frame: the legs' IK on the frame's own pose.
void apply_leg_ik(Track& raw, FootLockReport& report, const SkeletonChannels& skeleton,
                  const FootContactReference& reference, const LegTargets& legs_at) {
    const std::vector<LegChain>& legs = reference.legs;
    std::vector<JointPose> poses;
    std::vector<double> row(skeleton.column_count);
    for (std::size_t f = 0; f < raw.frames(); ++f) {
        bool any = false;
        for (std::size_t k = 0; k < legs.size(); ++k) any = any || legs_at.weight[k][f] > 0.0;
        if (!any) continue;
        for (std::size_t c = 0; c < row.size(); ++c) row[c] = raw.channels[c][f];
        forward_kinematics(poses, skeleton, row.data());
        for (std::size_t k = 0; k < legs.size(); ++k) {
            if (!(legs_at.weight[k][f] > 0.0)) continue;
            const LegChain& leg = legs[k];
            const JointPose &hip = poses[leg.hip], &knee = poses[leg.knee], &ankle = poses[leg.ankle];
            const Vec3 hinge = hip.orientation * reference.hinge[k];
            const TwoBoneRotations r = solve_two_bone_ik(
                hip.position, knee.position, ankle.position,
                within_reach(legs_at.target[k][f], hip.position, knee.position, ankle.position), hinge);
            if (!r.reached) ++report.unreached;
            const int parent = skeleton.joints[leg.hip].parent;
            const Quat parent_world =
                parent >= 0 ? poses[static_cast<std::size_t>(parent)].orientation : Quat::Identity();
            const Quat hip_world = r.hip * hip.orientation, knee_world = r.hip * r.knee * knee.orientation;
            const std::pair<std::size_t, Quat> local[3] = {
                {leg.hip, parent_world.conjugate() * hip_world},
                {leg.knee, hip_world.conjugate() * knee_world},
                {leg.ankle, knee_world.conjugate() * ankle.orientation},
            };
            write_leg_rotations(raw, f, skeleton, local, row);
        }
        ++report.frames_changed;
    }
}

// The legs' targets with each correction scaled by scale[leg][frame] (0: the frame is left as
// warped).
LegTargets scaled_targets(const LegTargets& at, const std::vector<std::vector<double>>& scale,
                          const LegPaths& paths) {
    LegTargets out = at;
    for (std::size_t k = 0; k < at.weight.size(); ++k)
        for (std::size_t f = 0; f < at.weight[k].size(); ++f) {
            if (!(at.weight[k][f] > 0.0)) continue;
            const double s = scale[k][f];
            if (!(s > 0.0)) out.weight[k][f] = 0.0;
            out.target[k][f] = paths.ankle[k][f] + s * (at.target[k][f] - paths.ankle[k][f]);
        }
    return out;
}

// Per leg and frame: 1 where one of the leg's joints, at a frame the IK changed, turns faster or
// accelerates harder than both the input's peak for that joint and the warped frames did before
// the IK (warped: their rates, per leg and joint).
std::vector<std::vector<char>> rate_overshoots(const Track& raw, const SkeletonChannels& skeleton,
                                               const FootContactReference& reference,
                                               const std::vector<std::array<JointRates, 3>>& warped,
                                               const LegTargets& tried, bool cyclic) {
    const std::size_t n = raw.frames();
    std::vector<std::vector<char>> over(reference.legs.size(), std::vector<char>(n, 0));
    const double rate = raw.rate, slack = 1.0 + 1e-3;
    for (std::size_t k = 0; k < reference.legs.size(); ++k) {
        const LegChain& leg = reference.legs[k];
        const std::size_t joints[3] = {leg.hip, leg.knee, leg.ankle};
        auto changed = [&](std::size_t f) { return tried.weight[k][f % n] > 0.0; };
        for (int i = 0; i < 3; ++i) {
            const JointRates now = joint_rates(raw, skeleton.joints[joints[i]], cyclic);
            const JointRatePeak& peak = reference.peak[k][i];
            for (std::size_t t = 0; t < now.speed.size(); ++t)
                if ((changed(t) || changed(t + 1)) &&
                    now.speed[t] > slack * std::max(peak.speed / rate, warped[k][i].speed[t]) + 1e-9)
                    over[k][t] = over[k][(t + 1) % n] = 1;
            for (std::size_t t = 0; t < now.accel.size(); ++t)
                if ((changed(t) || changed(t + 1) || changed(t + 2)) &&
                    now.accel[t] > slack * std::max(peak.accel / (rate * rate), warped[k][i].accel[t]) + 1e-9)
                    over[k][t] = over[k][(t + 1) % n] = over[k][(t + 2) % n] = 1;
        }
    }
    return over;
}

// The correction scaled down around every frame in `over`: halved there, less further out,
// untouched from `ease` frames away (a raised cosine), so the scale itself has no step.
void dip_scale(std::vector<double>& scale, const std::vector<char>& over, std::size_t ease, bool cyclic) {
    const long n = static_cast<long>(scale.size()), reach = static_cast<long>(ease);
    const std::vector<double> before = scale;
    std::vector<double> factor(scale.size(), 1.0);
    for (long f = 0; f < n; ++f) {
        if (!over[static_cast<std::size_t>(f)]) continue;
        for (long d = -reach; d <= reach; ++d) {
            long u = f + d;
            if (cyclic) u = (u % n + n) % n;
            if (u < 0 || u >= n) continue;
            const double bump =
                0.5 + 0.5 * std::cos(kPi * static_cast<double>(d) / static_cast<double>(reach + 1));
            factor[static_cast<std::size_t>(u)] =
                std::min(factor[static_cast<std::size_t>(u)], 1.0 - 0.5 * bump);
        }
    }
    for (std::size_t u = 0; u < scale.size(); ++u) scale[u] = before[u] * factor[u];
}

// apply_leg_ik, with every correction that makes a leg's joint turn faster than the input's
// peak (see rate_overshoots) scaled down around that frame until none does; after a number of
// halvings what is left of such a correction is dropped (the frame stays as warped).
void apply_leg_ik_within_input_rates(Track& raw, FootLockReport& report, const SkeletonChannels& skeleton,
                                     const FootContactReference& reference, const LegTargets& at,
                                     const LegPaths& paths, bool cyclic, std::size_t ease) {
    const std::size_t n = raw.frames(), legs = reference.legs.size();
    std::vector<long> columns;
    std::vector<std::array<JointRates, 3>> warped(legs);
    for (std::size_t k = 0; k < legs; ++k) {
        const LegChain& leg = reference.legs[k];
        const std::size_t joints[3] = {leg.hip, leg.knee, leg.ankle};
        for (int i = 0; i < 3; ++i) {
            warped[k][i] = joint_rates(raw, skeleton.joints[joints[i]], cyclic);
            for (long c : skeleton.joints[joints[i]].rotation_columns) columns.push_back(c);
        }
    }
    std::vector<std::vector<float>> saved;
    for (long c : columns) saved.push_back(raw.channels[static_cast<std::size_t>(c)]);
    std::vector<std::vector<double>> scale(legs, std::vector<double>(n, 1.0));
    constexpr int kHalvings = 10;
    for (int attempt = 0;; ++attempt) {
        const LegTargets tried = scaled_targets(at, scale, paths);
        for (std::size_t i = 0; i < columns.size(); ++i)
            raw.channels[static_cast<std::size_t>(columns[i])] = saved[i];
        const FootLockReport before = report;
        apply_leg_ik(raw, report, skeleton, reference, tried);
        if (attempt > kHalvings) return;
        const std::vector<std::vector<char>> over =
            rate_overshoots(raw, skeleton, reference, warped, tried, cyclic);
        bool any = false;
        for (std::size_t k = 0; k < legs; ++k) {
            if (std::find(over[k].begin(), over[k].end(), 1) == over[k].end()) continue;
            any = true;
            if (attempt < kHalvings) {
                dip_scale(scale[k], over[k], ease, cyclic);
                continue;
            }
            for (std::size_t f = 0; f < n; ++f)
                if (scale[k][f] < 0.01) scale[k][f] = 0.0;
        }
        if (!any) return;
        report = before;
    }
}

}  // namespace

FootLockReport lock_feet(Track& raw, const SkeletonChannels& skeleton, const FootContactReference& reference,
                         RootMode root, int travel_joint, bool cyclic, const std::vector<std::size_t>& source,
                         const FootLockParams& params) {
    FootLockReport report;
    const std::size_t n = raw.frames();
    const int up = reference.up_axis;
    const std::vector<LegChain>& legs = reference.legs;
    if (legs.empty() || n < 4 || raw.channel_count() != skeleton.column_count) return report;
    const LegPaths paths = leg_paths(skeleton, raw, legs, travel_joint, {0, n - 2, n - 1});
    LockSetting s(reference, source, params, paths);
    s.limit.resize(legs.size());
    for (std::size_t k = 0; k < legs.size(); ++k)
        s.limit[k] = reference.low[k] + params.low * (reference.high[k] - reference.low[k]);
    s.ground_step = ground_step_of(paths, s.limit, n, up, root);
    if (cyclic && travel_joint >= 0) s.wrap = loop_wrap(paths, up);
    // Never wider than twice the clip: past that a ramp reaches nothing more, and a rate read
    // from a damaged file must not size a kernel by itself.
    s.ease = static_cast<std::size_t>(
        std::min(2.0 * static_cast<double>(n), std::max(2.0, std::round(params.ease_seconds * raw.rate))));
    s.cyclic = cyclic;
    s.up = up;
    LegTargets at;
    at.weight.assign(legs.size(), std::vector<double>(n, 0.0));
    at.target.assign(legs.size(), std::vector<Vec3>(n, Vec3::Zero()));
    for (std::size_t k = 0; k < legs.size(); ++k) s.correct_leg(at, report, k);
    apply_leg_ik_within_input_rates(raw, report, skeleton, reference, at, paths, cyclic, s.ease);
    return report;
}

}  // namespace warp
