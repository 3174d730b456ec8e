#include "mono_excerpt.hpp"

#include <algorithm>

#include "audio_file_warp.hpp"
#include "av/error.hpp"

namespace tfwarp {

MonoExcerpt read_mono_excerpt(const std::string& path, int stream, std::size_t max_frames) {
    AudioFileInput in(path, stream);
    MonoExcerpt e;
    e.rate = in.info().rate;
    const float scale = 1.0f / static_cast<float>(std::max<std::size_t>(1, in.info().channels));
    in.for_each_block([&](const float* const* planar, std::size_t frames) {
        const std::size_t keep = std::min(frames, max_frames - std::min(max_frames, e.total_frames));
        e.total_frames += frames;
        if (keep == 0) return;
        const std::size_t at = e.mono.size();
        e.mono.resize(at + keep, 0.0f);
        for (std::size_t c = 0; c < in.info().channels; ++c)
            for (std::size_t i = 0; i < keep; ++i) e.mono[at + i] += planar[c][i] * scale;
    });
    if (e.total_frames == 0) throw av::Error(path + ": contains no audio samples");
    return e;
}

}  // namespace tfwarp
