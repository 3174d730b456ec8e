#include "warp/stretch_limits.hpp"

#include "warp/error.hpp"

namespace warp {

StretchTarget resolve_audio_request(const StretchRequestSpec& request, std::size_t input_frames,
                                    double rate) {
    StretchTarget target =
        resolve_stretch_request(request, input_frames, rate, kAudioMinRatio, kAudioMaxRatio, "audio");
    check_audio_window(request.window, input_frames);
    return target;
}

void check_audio_factor(double factor) {
    if (!(factor >= kAudioMinRatio && factor <= kAudioMaxRatio))
        throw Error("--factor " + format_number(factor) + " is outside the audio range " +
                    format_number(kAudioMinRatio) + " .. " + format_number(kAudioMaxRatio));
}

void check_audio_fit(double factor, const std::string& what) {
    if (!(factor >= kAudioMinRatio && factor <= kAudioMaxRatio))
        throw Error(what + " needs a factor " + format_number(factor) + ", outside the supported " +
                    format_number(kAudioMinRatio) + " .. " + format_number(kAudioMaxRatio));
}

void check_audio_window(long long window, std::size_t input_frames) {
    if (window == 1 && input_frames == 0) throw Error("--window 1 must be at least 2 frames");
    if (window > 0 && (window < 2 || (input_frames > 0 && static_cast<std::size_t>(window) > input_frames)))
        throw Error("--window " + std::to_string(window) + " must be between 2 and the input's length (" +
                    std::to_string(input_frames) + " frames)");
}

void check_motion_window(long long window, std::size_t input_frames) {
    if (window < 0) throw Error("--window " + std::to_string(window) + " must be >= 0");
    if (window > 0 && (window < 4 || static_cast<std::size_t>(window) > input_frames))
        throw Error("--window " + std::to_string(window) + " must be between 4 and the input's length (" +
                    std::to_string(input_frames) + " frames)");
}

std::string audio_quality_warning(const std::string& what, double lowest, double highest) {
    if (lowest >= kAudioGoodMinRatio && highest <= kAudioGoodMaxRatio) return "";
    return what + " lies outside " + format_number(kAudioGoodMinRatio) + " .. " +
           format_number(kAudioGoodMaxRatio) +
           ", where audio keeps its quality; expect audible repeats or gaps";
}

std::string audio_quality_warning(const StretchRequestSpec& request, const StretchTarget& target,
                                  std::size_t input_frames) {
    if (request.time_map) {
        const double lo = target.map.min_rate(), hi = target.map.max_rate();
        return audio_quality_warning(
            *request.time_map + ": the local rates " + format_number(lo) + " .. " + format_number(hi), lo,
            hi);
    }
    if (request.factor)
        return audio_quality_warning("--factor " + format_number(*request.factor), *request.factor,
                                     *request.factor);
    if (input_frames == 0) return "";
    const double ratio = static_cast<double>(target.output_frames) / static_cast<double>(input_frames);
    return audio_quality_warning("the ratio " + format_number(ratio) + " of output to input", ratio, ratio);
}

}  // namespace warp
