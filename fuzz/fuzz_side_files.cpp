// The side files every command may be given, on arbitrary bytes: batch jobs, sync markers and
// joint groups either throw av::Error or give what their callers rely on (jobs with a command
// and an input, finite markers in file order of lines, groups that each name a joint).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "av/error.hpp"
#include "av/jobs_csv.hpp"
#include "av/markers_csv.hpp"
#include "av/motion_clip.hpp"
#include "warp/error.hpp"
#include "warp/markers.hpp"
#include "warp/time_map.hpp"

namespace {

void require(bool ok) {
    if (!ok) __builtin_trap();
}

void check_jobs(std::string_view text) {
    std::size_t last_line = 0;
    for (const av::JobLine& job : av::parse_jobs_csv(text, "fuzz.csv")) {
        require(job.args.size() >= 2 && !job.args[0].empty());
        require(job.line > last_line);
        last_line = job.line;
    }
}

void check_markers(std::string_view text) {
    std::size_t last_line = 0;
    const auto markers = av::parse_markers_csv(text, "fuzz.csv");
    require(!markers.empty());
    for (const warp::Marker& m : markers) {
        require(std::isfinite(m.in_seconds) && std::isfinite(m.ref_seconds));
        require(m.line > last_line);
        last_line = m.line;
    }
    try {
        const warp::TimeMap map = warp::time_map_from_markers(markers, 10.0, 12.0, {0.25, 4.0});
        require(std::isfinite(map.output_seconds()) && map.min_rate() >= 0.0);
    } catch (const warp::Error&) {}
}

void check_groups(std::string_view text) {
    const auto groups = av::parse_joint_groups_json(text, "fuzz.json");
    require(!groups.empty());
    for (const auto& g : groups) require(!g.second.empty());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    try {
        check_jobs(text);
    } catch (const av::Error&) {}
    try {
        check_markers(text);
    } catch (const av::Error&) {}
    try {
        check_groups(text);
    } catch (const av::Error&) {}
    return 0;
}
