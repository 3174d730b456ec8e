#pragma once
// A stream as the engine sees it: planar float channels sampled at one rate.
// Audio: one channel per PCM channel, samples per second. Motion: one channel per warpable
// curve (rotation-vector components, root velocities), frames per second.
#include <cstddef>
#include <vector>

namespace warp {

struct Track {
    double rate = 0.0;                         // samples (or frames) per second
    std::vector<std::vector<float>> channels;  // channels[c][frame]; all the same length

    std::size_t channel_count() const { return channels.size(); }
    std::size_t frames() const { return channels.empty() ? 0 : channels.front().size(); }
    double seconds() const { return rate > 0 ? static_cast<double>(frames()) / rate : 0.0; }
};

// A Track with `channels` channels of `frames` zeros.
Track make_track(std::size_t channels, std::size_t frames, double rate);

// The channels a call that consumes its input Track keeps: marked[c] true keeps channel c; every
// other channel (and any index beyond marked's size) is emptied as soon as the call is done with
// it, so its memory goes back to the heap for the output to take.
struct KeptChannels {
    std::vector<bool> marked;
    bool keeps(std::size_t c) const { return c < marked.size() && marked[c]; }
};

}  // namespace warp
