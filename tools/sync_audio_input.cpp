#include "sync_audio_input.hpp"

#include <algorithm>
#include <cmath>

#include "av/audio_input.hpp"
#include "av/error.hpp"

namespace tfwarp {


float peak_level(const warp::Track& track) {
    float peak = 0.0f;
    for (const auto& ch : track.channels)
        for (float v : ch) peak = std::max(peak, std::abs(v));
    return peak;
}

SyncAudio read_sync_audio(const std::string& path, const std::string& role) {
    SyncAudio out;
    av::AudioInput in = av::read_audio_any(path);
    out.track = std::move(in.track);
    out.format = in.format;
    out.decoder = in.decoder;
    if (out.track.frames() == 0) throw av::Error(path + ": the " + role + " has no samples");
    if (peak_level(out.track) < kSilentPeak)
        throw av::Error(path + ": the " + role + " is silent (peak below -80 dBFS)");
    return out;
}

}  // namespace tfwarp
