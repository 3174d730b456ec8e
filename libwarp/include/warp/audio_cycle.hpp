#pragma once
// The fundamental cycle of an audio track as every caller searches it (the command and the
// library): a pitch period by default, one period for the mix of all channels, as one partition
// serves them all, and a repetition beyond the range named when it is clearly the real cycle.
#include <cstddef>
#include <optional>
#include <vector>

#include "warp/cycle.hpp"
#include "warp/track.hpp"

namespace warp {

// The mix analysed is at most this many frames from the start (95 s at 44.1 kHz): a pitch
// period shows in seconds, and the search beyond the range correlates the whole excerpt with
// itself, whose memory would otherwise grow with the input (gigabytes for hours).
constexpr std::size_t kMaxCycleFrames = std::size_t{1} << 22;

struct AudioCycleSearch {
    double min_seconds = 0.002;  // 500 Hz
    double max_seconds = 0.05;   // 20 Hz
};

struct AudioCycle {
    // Found only when no repetition beyond the range beats it: a harmonic's period inside the
    // range matches only partly, so reporting it would name the wrong cycle.
    Cycle cycle;
    std::optional<Cycle> beyond;  // the stronger repetition beyond max_seconds, if any
};

// Throws warp::Error when the range is not increasing (call it before reading the input, so
// argument errors come first).
void check_audio_cycle_search(const AudioCycleSearch& search);

// The cycle of `mono`, the mix of a stream's first kMaxCycleFrames frames at most (longer: only
// those are used). Checks the search as check_audio_cycle_search does.
AudioCycle find_mix_cycle(const std::vector<float>& mono, double rate, const AudioCycleSearch& search = {});

// The same for a whole track, mixed as warp::mono_mix does.
AudioCycle find_audio_cycle(const Track& track, const AudioCycleSearch& search = {});

}  // namespace warp
