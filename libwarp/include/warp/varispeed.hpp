#pragma once
// Varispeed: the input played at the speed a time map gives, the pitch following the speed as a
// tape's would (`sync --method resample`, the plain reparametrisation the LCT is compared with;
// a film's 24 -> 25 fps speed-up). Output frame k is the Catmull-Rom interpolation of the input
// at x = map.input_of_output(k / rate) x rate, clamped to the input's ends. Read and written in
// blocks: memory is a block of output and the input it spans, whatever the length.
#include <cstddef>

#include "warp/audio_source.hpp"
#include "warp/time_map.hpp"
#include "warp/track.hpp"

namespace warp {

// Reads `channels` channels of about `input_frames` frames from `in` (the input's end is where
// the source ends, if that is sooner) and writes exactly `output_frames` frames to `out`, in
// blocks of `block_frames`. `map` goes from input to output seconds and must be increasing.
void varispeed(AudioSource& in, std::size_t channels, std::size_t input_frames, double rate,
               const TimeMap& map, std::size_t output_frames, AudioSink& out,
               std::size_t block_frames = 65536);

// The same for a whole track in memory.
Track varispeed_track(const Track& in, const TimeMap& map, std::size_t output_frames);

}  // namespace warp
