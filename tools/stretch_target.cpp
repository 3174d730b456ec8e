#include "stretch_target.hpp"

#include "av/time_map_file.hpp"

namespace tfwarp {

warp::StretchRequestSpec stretch_spec(const StretchRequest& request) {
    warp::StretchRequestSpec s;
    s.factor = request.factor;
    s.duration = request.duration;
    s.length = request.length;
    s.time_map = request.timemap;
    s.read_time_map = [](const std::string& path, double input_seconds, double output_seconds) {
        return av::read_time_map(path, input_seconds, output_seconds);
    };
    s.window = request.window;
    return s;
}

void check_stretch_options(const StretchRequest& request) {
    warp::check_stretch_request(stretch_spec(request));
}

StretchTarget resolve_stretch_target(const StretchRequest& request, std::size_t input_frames, double rate,
                                     double min_ratio, double max_ratio, const std::string& kind) {
    return warp::resolve_stretch_request(stretch_spec(request), input_frames, rate, min_ratio, max_ratio,
                                         kind);
}

}  // namespace tfwarp
