#pragma once
// Streaming audio stretch: push input blocks of any size, pull output as it becomes ready.
// Memory stays about a section (a few seconds) of input whatever the stream's length. With the
// input's length given, the samples are those tfwarp::stretch gives for the whole buffer at once,
// however the input is cut into blocks.
#include <cstddef>
#include <memory>
#include <vector>

#include "tfwarp/audio.hpp"
#include "tfwarp/export.hpp"

namespace tfwarp {

class TFWARP_API StreamStretcher {
public:
    // A stream of unknown length: the factor alone sets the output (0.25 .. 4).
    StreamStretcher(std::size_t channels, double rate, double factor, const StretchOptions& options = {});
    // A stream of `input_frames` frames, known in advance: any target, and exactly
    // output_length() frames come out.
    StreamStretcher(std::size_t channels, double rate, std::size_t input_frames, const StretchTarget& target,
                    const StretchOptions& options = {});
    ~StreamStretcher();
    StreamStretcher(const StreamStretcher&) = delete;
    StreamStretcher& operator=(const StreamStretcher&) = delete;

    // Appends `frames` frames: planar[c] points at channel c's samples.
    void push(const float* const* planar, std::size_t frames);
    // No more input: the rest is warped.
    void finish();
    // Appends every output frame ready so far to out[c] (out is resized to the channel count);
    // returns how many frames were appended.
    std::size_t pull(std::vector<std::vector<float>>& out);

    std::size_t channels() const;
    double rate() const;
    std::size_t output_length() const;  // 0 for a stream of unknown length
    long long input_frames() const;     // pushed so far
    long long output_frames() const;    // produced so far

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace tfwarp
