#pragma once
// World positions of a skeleton's joints and end sites over a motion's frames, in plain numbers
// (for drawing): forward kinematics with BVH semantics (a joint's translation from its parent
// is its offset, each axis with a position channel taking that channel's value; its rotation
// the product of its rotation channels in channel order; world = parent world * (translate,
// then rotate)).
#include <array>
#include <cstddef>
#include <vector>

#include "warp/skeleton_channels.hpp"

namespace warp {

struct Point3 {
    double x = 0.0, y = 0.0, z = 0.0;
};

// A point fixed in a joint's frame (a BVH End Site).
struct EndSite {
    std::size_t joint = 0;
    std::array<double, 3> offset{};
};

// values: frames rows of skeleton.column_count raw channel values. Returns frames x (joints +
// end_sites.size()) points, frame by frame: every joint in skeleton order, then the end sites
// in the order given.
std::vector<Point3> skeleton_points(const SkeletonChannels& skeleton, const double* values,
                                    std::size_t frames, const std::vector<EndSite>& end_sites);

}  // namespace warp
