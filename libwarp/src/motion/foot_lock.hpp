#pragma once
// Feet that were planted stay planted. The warp joins windows whose feet stand at
// different places (a fold between two phases of a turning walk, the wrap of a loop): for a few
// frames at each join a foot that should stand still slides, and moving the root
// (plant_stance_feet, motion/stance_feet.hpp) can hold only one foot. This pass holds each foot
// itself. It finds the contacts in the output: the ankle low (below a share of the input's own
// ankle height range) and either slow (against the input's swing speed) or showing an input
// frame where that foot was planted (a fold drags a planted foot fast). Each contact's slide is
// compared with the input's over the input frames it shows; where it slides more than twice as
// much (and drifts further than a small share of the leg), its ground path is shrunk about its
// mean point until it slides as the input's did (a foot that stood still in the input stands
// still), its height kept as it was, so the heel-toe roll stays. Two-bone IK of that leg
// (motion/leg_ik.hpp) puts the ankle there: hip and knee turn, and the ankle joint takes back
// their turn so the foot keeps its world orientation. The correction eases in and out over a
// quarter of a second around the contact and is smoothed over the same span, so neither the
// pose nor the leg's angular velocity steps. Other contacts are left as they are, so outputs
// whose feet already stand keep their bytes.
//
// The IK never turns a joint faster than the input does: where the corrected hip, knee or ankle
// turns faster or accelerates harder than the input's own peak for that joint (and than the
// warped frame did before the correction), the correction is scaled down around that frame,
// smoothly, until it does not; at worst the frame is left as warped. Near full extension the
// knee's angle moves fast for a small move of the ankle (the law of cosines is steep there), and
// a leg solved to a target its knee can only just reach snaps straight and back.
//
// Why twice: a captured ankle rolls from heel to toe, so a planted one still moves (the Bandai
// walks' by 0.6-1.1 cm a frame), and a correction at a landing, where the leg decelerates
// hardest, adds to the frame's angular-velocity jump: holding also the folds that slide a little
// more than the input's roughly doubled their share of frames over the input's 99th percentile
// jump (bench/motion.py, bench/RESULTS.md). Held from 2x, the folds that slide several times the
// input's are mended and the seams stay within the input's range.
//
// In-place motion (RootMode::InPlace) walks on a treadmill: a planted foot moves back at the
// walking speed, so the path is measured against the ground's velocity (the median step of the
// low feet; a turning in-place clip's treadmill turns with it, which one median step only
// approximates). A loop is treated cyclically: each foot's contacts are read from the middle of its
// longest swing, and a contact across the wrap is held through it in the world the next repeat
// continues in (the root's ground position and heading carried on one frame step past the last
// frame).
#include <array>
#include <cstddef>
#include <vector>

#include "motion/joint_rates.hpp"
#include "motion/leg_ik.hpp"
#include "warp/motion_curves.hpp"
#include "warp/track.hpp"

namespace warp {

struct FootLockParams {
    // A foot is low up to this share of its ankle's height range in the input (5th to 95th
    // percentile) above the range's bottom.
    double low = 0.2;
    // ... and slow below this share of the input's median swing speed (the ankle's speed while
    // not low): a low foot moving that fast is shuffling or landing, not standing.
    double slow = 0.5;
    // A contact is held when its mean slide exceeds this many times the input's over the input
    // frames it shows (see above for why 2); held, its slide comes down to the input's.
    double tolerance = 2.0;
    // ... and when the distance it drifts beyond the input's over the contact is more than this
    // share of the leg's length (hip to ankle): sub-millimetre drifts are left as they are.
    double drift = 0.02;
    double ease_seconds = 0.25;  // the correction's ramp before and after a contact, and its smoothing
};

// What the input's feet do: the legs and, per leg, the ankle's height range, swing speed and
// its slide at every frame where it is in contact; the input's mean slide during contact.
struct FootContactReference {
    int up_axis = 1;
    std::vector<LegChain> legs;
    std::vector<double> low, high, swing;      // per leg
    std::vector<double> length;                // per leg: thigh + shin, file units
    std::vector<Vec3> hinge;                   // per leg: the knee's flexing axis in the hip joint's frame
    std::vector<std::vector<float>> slide_at;  // per leg and input frame; < 0: not in contact
    // per leg: the input's peak angular speed and acceleration of its hip, knee and ankle
    std::vector<std::array<JointRatePeak, 3>> peak;
    double slide = 0.0;  // file units per frame
    std::size_t contacts = 0;
};

// input: the raw input motion (skeleton.column_count channels). No legs (no skeleton, CSV,
// feet that never lift, legs without rotation channels) gives a reference that locks nothing.
FootContactReference measure_foot_contacts(const SkeletonChannels& skeleton, const Track& input, int up_axis,
                                           const FootLockParams& params = {});

// The same in two steps, for a caller that frees memory in between: first the legs whose feet
// touch the ground (found on a sparse sample of the frames) and the input's first frame; the
// measurement then reads only the channels marked in `channels` (the chains from the root to
// the ankles, and channel 0, which gives the track its length), so the others may be released.
struct FootContactLegs {
    std::vector<LegChain> legs;     // empty: no legs, nothing to measure
    std::vector<double> first_row;  // frame 0 of every channel
    std::vector<bool> channels;     // per input channel: read by the measurement
};
FootContactLegs find_contact_legs(const SkeletonChannels& skeleton, const Track& input, int up_axis);
FootContactReference measure_foot_contacts(const SkeletonChannels& skeleton, const Track& input,
                                           const FootContactLegs& legs, int up_axis,
                                           const FootLockParams& params = {});

struct FootLockReport {
    std::size_t contacts = 0;        // contacts found in the output (over both legs)
    std::size_t held = 0;            // of them, held (they slid more than the input's)
    std::size_t frames_changed = 0;  // frames where some joint's channels changed
    std::size_t unreached = 0;       // frames where a held ankle was out of the leg's reach
    double largest_move = 0.0;       // largest ankle correction, file units
};

// raw: the output motion, changed in place (the rotation channels of hips, knees and ankles
// of held contacts only). cyclic: raw is a loop whose last frame flows into its first.
// travel_joint: the joint whose position carries the root's travel (-1: none). source: the
// input frame each output frame shows (plan_sources, loop_sources), against whose slide a
// contact is measured; empty: against the input's mean slide.
FootLockReport lock_feet(Track& raw, const SkeletonChannels& skeleton, const FootContactReference& reference,
                         RootMode root, int travel_joint, bool cyclic, const std::vector<std::size_t>& source,
                         const FootLockParams& params = {});

// The input frame each of a loop's `frames` frames shows: `cycles` cycles from input frame
// `begin`, or (distinct = 1) the one cycle there repeated.
std::vector<std::size_t> loop_sources(std::size_t begin, std::size_t distinct, std::size_t cycles,
                                      std::size_t frames, std::size_t input_frames);

}  // namespace warp
