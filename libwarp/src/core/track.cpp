#include "warp/track.hpp"

namespace warp {

Track make_track(std::size_t channels, std::size_t frames, double rate) {
    Track t;
    t.rate = rate;
    t.channels.assign(channels, std::vector<float>(frames, 0.0f));
    return t;
}

}  // namespace warp
