#include "warp/audio_cycle.hpp"

#include <algorithm>
#include <vector>

#include "warp/channel_mix.hpp"
#include "warp/error.hpp"
#include "warp/stretch_target.hpp"

namespace warp {
namespace {

// A repetition beyond the range this much more alike than the best within it is the real cycle.
constexpr double kBeyondMargin = 0.1;

// The strongest repetition beyond `params`' range, up to the longest lag the autocorrelation
// can measure (two cycles in the input), when it beats `inside` clearly; none otherwise.
std::optional<Cycle> stronger_beyond(const float* mono, std::size_t n, double rate, const CycleParams& params,
                                     const Cycle& inside) {
    CycleParams wide = params;
    wide.min_seconds = params.max_seconds;
    wide.max_seconds = 0.5 * static_cast<double>(n) / rate;
    if (!(wide.max_seconds > wide.min_seconds)) return std::nullopt;
    const Cycle beyond = detect_cycle(mono, n, rate, wide);
    if (!beyond.found || beyond.confidence < inside.confidence + kBeyondMargin) return std::nullopt;
    return beyond;
}

}  // namespace

void check_audio_cycle_search(const AudioCycleSearch& search) {
    if (!(search.min_seconds < search.max_seconds))
        throw Error("the search range --min-seconds " + format_number(search.min_seconds) +
                    " .. --max-seconds " + format_number(search.max_seconds) + " must be increasing");
}

AudioCycle find_mix_cycle(const std::vector<float>& mix, double rate, const AudioCycleSearch& search) {
    check_audio_cycle_search(search);
    CycleParams params;
    params.min_seconds = search.min_seconds;
    params.max_seconds = search.max_seconds;
    const std::size_t n = std::min(mix.size(), kMaxCycleFrames);
    AudioCycle out;
    out.cycle = detect_cycle(mix.data(), n, rate, params);
    out.beyond = stronger_beyond(mix.data(), n, rate, params, out.cycle);
    if (out.beyond) out.cycle.found = false;
    return out;
}

AudioCycle find_audio_cycle(const Track& track, const AudioCycleSearch& search) {
    check_audio_cycle_search(search);
    return find_mix_cycle(mono_mix(track), track.rate, search);
}

}  // namespace warp
