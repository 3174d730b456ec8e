#pragma once
// Markers (design §7): pairs "IN's event at in_s lands at ref_s" give a piecewise-linear
// TimeMap from IN's time to REF's, pinned at (0, 0) and (IN's duration, REF's duration).
#include <cstddef>
#include <vector>

#include "warp/time_map.hpp"

namespace warp {

struct Marker {
    double in_seconds = 0.0;
    double ref_seconds = 0.0;
    std::size_t line = 0;  // where it came from, for messages (0: use its 1-based index)
};

struct MarkerLimits {
    double min_rate = 0.25;  // smallest allowed d(ref)/d(in) between neighbouring markers
    double max_rate = 4.0;   // largest
};

// Throws warp::Error naming the offending marker ("line 3: ...", or "marker 3" without a line):
// a time that is not finite or negative, outside its stream, out of order with the previous
// marker, or so close to its neighbour (or to a stream's start or end) that the rate between
// them leaves [min_rate, max_rate]. A marker at (0, 0) or at (both ends) is accepted.
TimeMap time_map_from_markers(const std::vector<Marker>& markers, double in_seconds, double ref_seconds,
                              const MarkerLimits& limits = {});

}  // namespace warp
