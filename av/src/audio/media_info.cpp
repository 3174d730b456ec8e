// The plain-data part of media_audio.hpp, in the av core: tools use a probe's result without
// loading FFmpeg's code for it (the probe itself is the media plugin's).
#include "av/media_audio.hpp"

#include <algorithm>

namespace av {

double MediaInfo::duration() const {
    double d = 0.0;
    for (const MediaStream& s : streams) d = std::max(d, s.duration);
    return d > 0.0 ? d : container_duration;
}

}  // namespace av
