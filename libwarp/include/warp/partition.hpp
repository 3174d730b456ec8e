#pragma once
// A partition of [0, N) into windows [a_j, a_{j+1}) with an overlap radius at every boundary
// (design §2, §3). All channels of one stream, or of one joint group, share one partition.
//
// Edge rule: the radius at a_0 = 0 and a_J = N is always 0. The signal is not folded across
// its ends, so reconstruction needs no samples outside [0, N) and is exact; the price is that
// the first and last windows have a hard edge, so the planner never repeats or drops them.
#include <cstddef>
#include <string>
#include <vector>

namespace warp {

struct Partition {
    std::vector<std::size_t> bounds;  // a_0 = 0 < a_1 < ... < a_J = N; size J + 1
    std::vector<std::size_t> radii;   // radius at each bound; size J + 1; front and back are 0

    std::size_t window_count() const { return bounds.empty() ? 0 : bounds.size() - 1; }
    std::size_t begin(std::size_t j) const { return bounds[j]; }
    std::size_t end(std::size_t j) const { return bounds[j + 1]; }
    std::size_t length(std::size_t j) const { return bounds[j + 1] - bounds[j]; }
    std::size_t frames() const { return bounds.empty() ? 0 : bounds.back(); }
};

// Empty string when `p` is a valid partition of [0, n): increasing bounds from 0 to n, radii
// zero at the ends, and radius(j) + radius(j+1) <= length(j) for every window. Otherwise a
// sentence saying what is wrong.
std::string check_partition(const Partition& p, std::size_t n);

// Windows of `window` frames from 0 (the last one takes the remainder, merged into its
// neighbour when shorter than half a window), every interior radius = min(radius, what fits).
Partition make_uniform_partition(std::size_t n, std::size_t window, std::size_t radius);

// The same from explicit bounds (0 and n included): radii = min(radius, half of each
// neighbouring window), 0 at the ends.
Partition make_partition_from_bounds(std::vector<std::size_t> bounds, std::size_t radius);

}  // namespace warp
