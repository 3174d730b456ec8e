#include "motion/joint_rates.hpp"

#include <algorithm>

#include "motion/rotation.hpp"

namespace warp {

JointRates joint_rates(const Track& raw, const JointChannels& joint, bool cyclic) {
    JointRates out;
    const std::size_t n = raw.frames();
    if (n < 2) return out;
    std::array<const std::vector<float>*, 3> angle{};
    for (int i = 0; i < 3; ++i)
        angle[i] =
            &raw.channels[static_cast<std::size_t>(joint.rotation_columns[joint.rotation_order[i] - 'X'])];
    auto pose = [&](std::size_t f) {
        return euler_degrees_to_quat({(*angle[0])[f], (*angle[1])[f], (*angle[2])[f]}, joint.rotation_order);
    };
    const std::size_t steps = cyclic ? n : n - 1;
    std::vector<Vec3> w(steps);
    Quat here = pose(0);
    const Quat first = here;
    for (std::size_t t = 0; t < steps; ++t) {
        const Quat next = t + 1 < n ? pose(t + 1) : first;
        w[t] = quat_to_rotation_vector(here.conjugate() * next);
        here = next;
    }
    out.speed.resize(steps);
    for (std::size_t t = 0; t < steps; ++t) out.speed[t] = w[t].norm();
    const std::size_t changes = cyclic ? steps : steps - 1;
    out.accel.resize(changes);
    for (std::size_t t = 0; t < changes; ++t) out.accel[t] = (w[(t + 1) % steps] - w[t]).norm();
    return out;
}

JointRatePeak peak_rates(const JointRates& rates, double rate) {
    JointRatePeak p;
    for (double s : rates.speed) p.speed = std::max(p.speed, s * rate);
    for (double a : rates.accel) p.accel = std::max(p.accel, a * rate * rate);
    return p;
}

}  // namespace warp
