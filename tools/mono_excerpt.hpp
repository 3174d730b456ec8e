#pragma once
// The mono mix of an audio file's first frames, read block by block: what `cycle` and `plot`
// analyse of a long file, in memory bounded by the excerpt rather than by the file.
#include <cstddef>
#include <string>
#include <vector>

namespace tfwarp {

struct MonoExcerpt {
    std::vector<float> mono;  // the first max_frames frames at most, mixed as warp::mono_mix does
    double rate = 0;
    std::size_t total_frames = 0;  // every frame of the file

    bool excerpted() const { return total_frames > mono.size(); }
};

// The rest of the file is read too, so a file cut short past the excerpt is still refused, but
// not kept. stream as AudioFileInput's. Throws av::Error "<path>: ..." for a file without samples.
MonoExcerpt read_mono_excerpt(const std::string& path, int stream, std::size_t max_frames);

}  // namespace tfwarp
