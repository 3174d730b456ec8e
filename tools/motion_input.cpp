#include "motion_input.hpp"

#include <cstdio>
#include <filesystem>
#include <utility>
#include <vector>

#include "av/error.hpp"
#include "av/path_extension.hpp"
#include "heap_reserve.hpp"
#include "warp/stopwatch.hpp"
#include "warp/stretch_limits.hpp"
#include "worker_threads.hpp"

namespace tfwarp {
namespace {

warp::RootMode root_mode(const std::string& root) {
    if (root == "travel") return warp::RootMode::Travel;
    if (root == "inplace") return warp::RootMode::InPlace;
    throw av::Error("--root " + root + ": expected travel or inplace");
}

warp::FeetMode feet_mode(const std::string& feet) {
    if (feet == "lock") return warp::FeetMode::Lock;
    if (feet == "free") return warp::FeetMode::Free;
    throw av::Error("--feet " + feet + ": expected lock or free");
}

}  // namespace

LoadedMotion load_motion(const std::string& path, const MotionOptions& o) {
    LoadedMotion m;
    m.threads = threads_or_default(o.threads);
    warp::Stopwatch clock;
    std::error_code size_error;
    const std::uintmax_t file_bytes = std::filesystem::file_size(path, size_error);
    prepare_heap_for_motion(size_error ? 0 : file_bytes);  // before the first big buffer
    std::vector<std::string> warnings;
    m.stream = av::read_motion(path, 0, &warnings, m.threads);
    for (const std::string& w : warnings) std::fprintf(stderr, "tfwarp: warning: %s\n", w.c_str());
    warp::MotionStretchParams params;
    params.root = root_mode(o.root);
    params.feet = feet_mode(o.feet);
    params.threads = m.threads;
    params.window = o.window > 0 ? static_cast<std::size_t>(o.window) : 0;
    if (m.stream.raw.frames() == 0) throw av::Error(path + ": the motion has no frames");
    if (!o.groups.empty() && !m.stream.skeleton.joints.empty())
        params.groups = av::read_joint_groups_json(o.groups);
    m.read_ms = clock.lap_ms();
    try {
        m.stretcher =
            std::make_unique<warp::MotionStretcher>(m.stream.skeleton, std::move(m.stream.raw), params);
    } catch (const warp::JointGroupsError& e) {
        throw av::Error(o.groups + ": " + e.what());
    }
    return m;
}

void check_motion_output(const std::string& input, const std::string& output) {
    const std::string ext = av::lowercase_extension(input);
    if (ext == "bvh" || ext == "csv")
        av::check_motion_output_extension(output,
                                          ext == "bvh" ? av::MotionFormat::Bvh : av::MotionFormat::Csv);
}

void check_window(long long window, std::size_t frames) { warp::check_motion_window(window, frames); }

}  // namespace tfwarp
