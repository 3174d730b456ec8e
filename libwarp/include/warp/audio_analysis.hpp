#pragma once
// How an audio stream is cut into windows and how costly each window is to repeat or drop
// (design §4). One partition for all channels of the stream, computed from all of them.
#include <cstddef>
#include <vector>

#include "warp/partition.hpp"
#include "warp/track.hpp"

namespace warp {

struct AudioAnalysisParams {
    double nominal_seconds = 0.020;  // window length searched around
    double min_seconds = 0.010;
    double max_seconds = 0.040;
    double radius_fraction = 0.5;    // overlap radius as a fraction of the shorter neighbour / 2
    std::size_t fixed_window = 0;    // > 0: the paper's fixed windows of this many samples
};

struct Analysis {
    Partition partition;
    std::vector<double> cost;  // one per window: 0 = repeat freely, >= 1 = never (onsets, edges)
};

Analysis analyse_audio(const Track& track, const AudioAnalysisParams& params = {});

}  // namespace warp
