#include "audio_ratio_range.hpp"

#include <cstdio>

#include "stretch_target.hpp"

namespace tfwarp {

void warn_when_audio_quality_degrades(const std::string& what, double lowest, double highest) {
    if (lowest >= kAudioGoodMinRatio && highest <= kAudioGoodMaxRatio) return;
    std::fprintf(stderr,
                 "tfwarp: warning: %s lies outside %s .. %s, where audio keeps its quality; "
                 "expect audible repeats or gaps\n",
                 what.c_str(), format_number(kAudioGoodMinRatio).c_str(),
                 format_number(kAudioGoodMaxRatio).c_str());
}

void warn_when_audio_stretch_degrades(const StretchRequest& request,
                                      const std::optional<StretchTarget>& target, std::size_t input_frames) {
    if (request.timemap && target) {
        warn_when_audio_quality_degrades(*request.timemap + ": the local rates " +
                                             format_number(target->map.min_rate()) + " .. " +
                                             format_number(target->map.max_rate()),
                                         target->map.min_rate(), target->map.max_rate());
        return;
    }
    if (request.factor) {
        warn_when_audio_quality_degrades("--factor " + format_number(*request.factor), *request.factor,
                                         *request.factor);
        return;
    }
    if (!target || input_frames == 0) return;
    const double ratio = static_cast<double>(target->output_frames) / static_cast<double>(input_frames);
    warn_when_audio_quality_degrades("the ratio " + format_number(ratio) + " of output to input", ratio,
                                     ratio);
}

}  // namespace tfwarp
