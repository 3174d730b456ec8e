#include "audio_ratio_range.hpp"

#include <cstdio>

namespace tfwarp {
namespace {

void print_warning(const std::string& warning) {
    if (!warning.empty()) std::fprintf(stderr, "tfwarp: warning: %s\n", warning.c_str());
}

}  // namespace

void warn_audio_quality(const std::string& what, double lowest, double highest) {
    print_warning(warp::audio_quality_warning(what, lowest, highest));
}

void warn_when_audio_stretch_degrades(const StretchRequest& request,
                                      const std::optional<StretchTarget>& target, std::size_t input_frames) {
    if (target) {
        print_warning(warp::audio_quality_warning(stretch_spec(request), *target, input_frames));
        return;
    }
    if (request.factor)
        warn_audio_quality("--factor " + format_number(*request.factor), *request.factor, *request.factor);
}

}  // namespace tfwarp
