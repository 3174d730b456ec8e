#include "warp/audio_source.hpp"

#include <algorithm>

namespace warp {

std::size_t TrackSource::read(float* const* planar, std::size_t frames) {
    const std::size_t n = std::min(frames, track_.frames() - pos_);
    for (std::size_t c = 0; c < track_.channel_count(); ++c)
        std::copy_n(track_.channels[c].data() + pos_, n, planar[c]);
    pos_ += n;
    return n;
}

}  // namespace warp
