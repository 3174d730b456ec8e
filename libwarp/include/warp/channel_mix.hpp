#pragma once
// Channels combined into one: the mono mix an audio cycle or picture is measured on, and the
// mean autocorrelation of a group of motion curves (what the group's cycle is found from).
#include <cstddef>
#include <vector>

#include "warp/track.hpp"

namespace warp {

// Frame by frame, the sum of the channels each times 1 / channel_count (frames() values; empty
// for a track without channels).
std::vector<float> mono_mix(const Track& track);

// The same mix of the first `frames` frames of a planar block of `channels` channels, appended
// to `mono`: a stream mixed block by block equals mono_mix of the whole.
void append_mono_mix(std::vector<float>& mono, const float* const* planar, std::size_t channels,
                     std::size_t frames);

// The mean over `channels` of autocorrelation() (frames() lags), leaving out constant curves
// (their autocorrelation is all zeros and would only pull the mean down); all zeros when every
// curve is constant.
std::vector<double> mean_autocorrelation(const Track& track, const std::vector<std::size_t>& channels);

}  // namespace warp
