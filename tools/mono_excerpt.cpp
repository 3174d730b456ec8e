#include "mono_excerpt.hpp"

#include <algorithm>

#include "audio_file_warp.hpp"
#include "av/error.hpp"
#include "warp/channel_mix.hpp"

namespace tfwarp {

MonoExcerpt read_mono_excerpt(const std::string& path, int stream, std::size_t max_frames) {
    AudioFileInput in(path, stream);
    MonoExcerpt e;
    e.rate = in.info().rate;
    in.for_each_block([&](const float* const* planar, std::size_t frames) {
        const std::size_t keep = std::min(frames, max_frames - std::min(max_frames, e.total_frames));
        e.total_frames += frames;
        if (keep > 0) warp::append_mono_mix(e.mono, planar, in.info().channels, keep);
    });
    if (e.total_frames == 0) throw av::Error(path + ": contains no audio samples");
    return e;
}

}  // namespace tfwarp
