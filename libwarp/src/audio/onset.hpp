#pragma once
// Onsets of an audio signal by spectral flux (design §4): the average rise, in dB, of every
// frequency bin from one short-time spectrum to the next. A click or a note attack raises
// most bins by tens of dB at once; a steady tone, a vibrato or a chirp barely moves them, and
// stationary noise moves them by a few dB at random, which the local-median threshold absorbs.
#include <cstddef>
#include <vector>

#include "warp/onset_params.hpp"

namespace warp {

// Sample positions of onsets in x[0 .. n), increasing. Each is refined from its STFT frame to
// the sample where the short-time energy rises most.
std::vector<std::size_t> detect_onsets(const double* x, std::size_t n, double rate,
                                       const OnsetParams& params = {});

}  // namespace warp
