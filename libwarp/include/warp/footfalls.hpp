#pragma once
// Footfalls of a skeleton's motion (for `sync --beats`): the instants each foot comes
// down. The feet are the two leaf joints that are lowest on average (toes or ankles, whatever
// the skeleton names them). A foot is the leaf and the joint above it (toe and ankle): it is in
// contact while the slower of the two moves over the ground at under a fifth of the foot's swing
// speed and the lower of the two is in the lower half of its own height range (5th to 95th
// percentile), and it leaves contact again above a third of the swing speed or 60 % of the range
// (hysteresis, so capture jitter makes no extra steps). Height alone is not enough: on real
// captures the toe comes down to a quarter of its range in mid-swing, while moving fastest.
// The ground is measured under the foot (its mean velocity while at its lowest), so a walk in
// place on a treadmill has contacts too. The footfall is the contact's start (the speed's
// crossing, to sub-frame precision); where the foot's height repeats with a clear gait cycle,
// contact starts of one foot closer than half that cycle are one contact.
#include <cstddef>
#include <vector>

#include "warp/motion_curves.hpp"
#include "warp/track.hpp"

namespace warp {

struct Footfalls {
    std::vector<int> feet;      // joints used (0, 1 or 2 of them)
    std::vector<double> times;  // seconds, increasing, both feet merged
    std::vector<int> foot;      // which entry of `feet` came down at times[k]
};

// raw: one channel per column (skeleton.column_count), at raw.rate frames per second.
// A skeleton without joints (CSV) or feet that never lift gives no footfalls.
Footfalls detect_footfalls(const SkeletonChannels& skeleton, const Track& raw, int up_axis = 1);

}  // namespace warp
