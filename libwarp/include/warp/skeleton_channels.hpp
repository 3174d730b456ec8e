#pragma once
// The skeleton as the engine sees it: plain channel indices per joint, not a file type. av
// builds it from a BVH (or leaves it empty for CSV parameter tracks, whose columns are all
// plain curves).
#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace warp {

struct JointChannels {
    std::string name;
    int parent = -1;                                   // index into SkeletonChannels::joints
    std::array<double, 3> offset{};                    // rest offset from the parent (for topology)
    std::string rotation_order;                        // axes in channel order, e.g. "ZXY"; may be ""
    std::array<long, 3> rotation_columns{-1, -1, -1};  // column of the X, Y, Z rotation, -1: none
    std::array<long, 3> position_columns{-1, -1, -1};  // column of the X, Y, Z position, -1: none
};

struct SkeletonChannels {
    std::vector<JointChannels> joints;  // parents precede children
    std::size_t column_count = 0;       // columns of the raw table (every channel of the file)
};

enum class RootMode {
    Travel,   // integrate the warped velocities: the character keeps travelling and turning
    InPlace,  // no ground travel (its mean speed in the character's frame removed); turns kept
};

}  // namespace warp
