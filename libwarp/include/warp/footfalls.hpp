#pragma once
// Footfalls of a skeleton's motion (for `sync --beats`): the instants each foot comes
// down. The feet are the two leaf joints that are lowest on average (toes or ankles, whatever
// the skeleton names them); a foot is down while its height is within the lower 25% of its
// own range (5th to 95th percentile) and up again above 45% (hysteresis, so capture jitter at
// the threshold makes no extra steps); the footfall is the downward crossing of 25%, to
// sub-frame precision.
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
