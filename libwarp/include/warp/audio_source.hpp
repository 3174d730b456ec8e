#pragma once
// Where a streaming audio process reads its input and puts its output (AudioStretcher::run,
// varispeed): planar float blocks, so a file is never whole in memory. A process may call a
// source or a sink from several threads, but one at a time and in stream order.
#include <cstddef>
#include <vector>

#include "warp/track.hpp"

namespace warp {

struct AudioSource {
    virtual ~AudioSource() = default;
    // Up to `frames` frames into planar[c]; 0 only at the end of the stream.
    virtual std::size_t read(float* const* planar, std::size_t frames) = 0;
};

// A track in memory as a source, read from its first frame.
class TrackSource final : public AudioSource {
public:
    explicit TrackSource(const Track& track) : track_(track) {}
    std::size_t read(float* const* planar, std::size_t frames) override;

private:
    const Track& track_;
    std::size_t pos_ = 0;
};

struct AudioSink {
    virtual ~AudioSink() = default;
    // The next `frames` frames of each channel (block[c]); the block may be taken (swapped out).
    virtual void write(std::vector<std::vector<float>>& block, std::size_t frames) = 0;
};

}  // namespace warp
