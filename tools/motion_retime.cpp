#include "motion_retime.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "av/bvh.hpp"
#include "av/error.hpp"
#include "av/motion_csv.hpp"
#include "warp/motion_curves.hpp"

namespace tfwarp {

namespace {

bool is_bvh(const std::string& path) {
    const auto dot = path.find_last_of('.');
    if (dot == std::string::npos) return false;
    std::string ext = path.substr(dot + 1);
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return ext == "bvh";
}

// Linear interpolation of one curve at fractional frame x, clamped to its ends.
template <class Vec>
double sample_at(const Vec& v, double x) {
    if (x <= 0) return v.front();
    const double last = static_cast<double>(v.size() - 1);
    if (x >= last) return v.back();
    const auto i = static_cast<std::size_t>(x);
    const double t = x - static_cast<double>(i);
    return v[i] + t * (v[i + 1] - v[i]);
}

std::size_t output_frames_for(const warp::TimeMap& new_to_old, double rate) {
    const auto n = static_cast<std::size_t>(std::lround(new_to_old.input_seconds() * rate));
    return std::max<std::size_t>(n, 1);
}

// Fractional input frame shown at output frame k, and the local rate d(old)/d(new) there.
void source_of(const warp::TimeMap& map, double rate, std::size_t k, double& frame, double& local_rate) {
    const double t = static_cast<double>(k) / rate;
    frame = map.output_of_input(t) * rate;
    const double h = 0.5 / rate;
    const double a = std::max(0.0, t - h), b = std::min(map.input_seconds(), t + h);
    local_rate = b > a ? (map.output_of_input(b) - map.output_of_input(a)) / (b - a) : 1.0;
}

warp::SkeletonChannels skeleton_of(const av::Bvh& b) {
    warp::SkeletonChannels s;
    s.column_count = b.channel_count;
    for (std::size_t j = 0; j < b.joints.size(); ++j) {
        warp::JointChannels jc;
        jc.name = b.joints[j].name;
        jc.parent = b.joints[j].parent;
        jc.offset = b.joints[j].offset;
        jc.rotation_order = b.rotation_order(j);
        jc.rotation_columns = b.rotation_channels(j);
        jc.position_columns = b.position_channels(j);
        s.joints.push_back(jc);
    }
    return s;
}

}  // namespace

RetimeResult probe_motion_file(const std::string& path) {
    RetimeResult r;
    if (is_bvh(path)) {
        const av::Bvh b = av::read_bvh(path);
        r.input_frames = b.frames();
        r.rate = 1.0 / b.frame_time;
    } else {
        const av::CurveTable t = av::read_motion_csv(path);
        r.input_frames = t.frames();
        r.rate = t.rate;
    }
    if (r.input_frames == 0) throw av::Error(path + ": the motion has no frames");
    r.input_seconds = static_cast<double>(r.input_frames) / r.rate;
    return r;
}

RetimeResult retime_motion_file(const std::string& input, const std::string& output,
                                const warp::TimeMap& new_to_old) {
    if (is_bvh(input) != is_bvh(output))
        throw av::Error(output + ": the retimed motion must be written in the input's format (" +
                        (is_bvh(input) ? std::string(".bvh") : std::string(".csv")) + ")");
    RetimeResult r;
    if (!is_bvh(input)) {
        av::CurveTable t = av::read_motion_csv(input);
        if (t.frames() == 0) throw av::Error(input + ": the motion has no frames");
        r.input_frames = t.frames();
        r.rate = t.rate;
        r.output_frames = output_frames_for(new_to_old, t.rate);
        av::CurveTable out = t;
        for (std::size_t c = 0; c < t.columns.size(); ++c) {
            out.columns[c].resize(r.output_frames);
            for (std::size_t k = 0; k < r.output_frames; ++k) {
                double x = 0, local = 1;
                source_of(new_to_old, t.rate, k, x, local);
                out.columns[c][k] = sample_at(t.columns[c], x);
            }
        }
        av::write_motion_csv(output, out);
    } else {
        av::Bvh b = av::read_bvh(input);
        if (b.frames() == 0) throw av::Error(input + ": the motion has no frames");
        r.input_frames = b.frames();
        r.rate = 1.0 / b.frame_time;
        const warp::SkeletonChannels skeleton = skeleton_of(b);
        warp::Track raw = warp::make_track(b.channel_count, b.frames(), r.rate);
        for (std::size_t f = 0; f < b.frames(); ++f)
            for (std::size_t c = 0; c < b.channel_count; ++c)
                raw.channels[c][f] = static_cast<float>(b.value(f, c));
        const warp::MotionCurves curves = warp::motion_to_curves(skeleton, raw);
        r.output_frames = output_frames_for(new_to_old, r.rate);
        warp::Track sampled = warp::make_track(curves.track.channel_count(), r.output_frames, r.rate);
        for (std::size_t k = 0; k < r.output_frames; ++k) {
            double x = 0, local = 1;
            source_of(new_to_old, r.rate, k, x, local);
            for (std::size_t c = 0; c < curves.track.channel_count(); ++c) {
                double v = sample_at(curves.track.channels[c], x);
                // Per-frame travel and turning: one output frame covers `local` input frames.
                if (warp::is_rate_curve(curves.layout.curves[c].kind)) v *= local;
                sampled.channels[c][k] = static_cast<float>(v);
            }
        }
        const warp::Track back = warp::curves_to_motion(skeleton, curves.layout, sampled);
        b.values.assign(r.output_frames * b.channel_count, 0.0);
        for (std::size_t f = 0; f < r.output_frames; ++f)
            for (std::size_t c = 0; c < b.channel_count; ++c) b.value(f, c) = back.channels[c][f];
        av::write_bvh(output, b);
    }
    r.input_seconds = static_cast<double>(r.input_frames) / r.rate;
    r.output_seconds = static_cast<double>(r.output_frames) / r.rate;
    return r;
}

}  // namespace tfwarp
