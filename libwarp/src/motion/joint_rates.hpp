#pragma once
// How fast a joint turns: the angular speed and acceleration of its own (local) rotation from
// frame to frame, measured on the rotation itself (quaternions), so an Euler wrap never counts as
// motion. The foot-locking pass (motion/foot_lock.hpp) keeps the joints its leg IK turns within
// the input's own peaks of both.
#include <cstddef>
#include <vector>

#include "warp/motion_curves.hpp"
#include "warp/track.hpp"

namespace warp {

// speed[t]: angle (radians) of the step from frame t to t + 1; accel[t]: the length of the
// change of the step's rotation vector from step t to step t + 1 (radians per frame, per frame
// squared). cyclic: the last frame steps to the first (n steps), else n - 1 steps.
struct JointRates {
    std::vector<double> speed, accel;
};

// joint: one joint with a full set of rotation channels in raw.
JointRates joint_rates(const Track& raw, const JointChannels& joint, bool cyclic);

// The largest speed and acceleration of `rates`, per second and per second squared at `rate`
// frames per second.
struct JointRatePeak {
    double speed = 0.0, accel = 0.0;
};
JointRatePeak peak_rates(const JointRates& rates, double rate);

}  // namespace warp
