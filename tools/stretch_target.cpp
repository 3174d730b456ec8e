#include "stretch_target.hpp"

#include "av/time_map_csv.hpp"

namespace tfwarp {
namespace {

warp::StretchRequestSpec spec_of(const StretchRequest& r) {
    warp::StretchRequestSpec s;
    s.factor = r.factor;
    s.duration = r.duration;
    s.length = r.length;
    s.time_map = r.timemap;
    s.read_time_map = [](const std::string& path, double input_seconds, double output_seconds) {
        return av::read_time_map(path, input_seconds, output_seconds);
    };
    s.window = r.window;
    return s;
}

}  // namespace

void check_stretch_options(const StretchRequest& r) { warp::check_stretch_request(spec_of(r)); }

StretchTarget resolve_stretch_target(const StretchRequest& r, std::size_t input_frames, double rate,
                                     double min_ratio, double max_ratio, const std::string& kind) {
    return warp::resolve_stretch_request(spec_of(r), input_frames, rate, min_ratio, max_ratio, kind);
}

}  // namespace tfwarp
