#include "plot_stream.hpp"

#include <algorithm>
#include <utility>

#include "av/error.hpp"
#include "mono_excerpt.hpp"
#include "stream_kind.hpp"
#include "warp/audio_analysis.hpp"
#include "warp/channel_mix.hpp"

namespace tfwarp {
namespace {

// Every curve in one group without a skeleton (CSV), else the skeleton's automatic groups.
std::vector<warp::ChannelGroup> plot_groups(const av::MotionClip& stream, const warp::MotionCurves& curves) {
    std::vector<warp::ChannelGroup> groups;
    if (stream.skeleton.joints.empty()) {
        warp::ChannelGroup all{"curves", {}, false};
        for (std::size_t c = 0; c < curves.track.channel_count(); ++c) all.channels.push_back(c);
        groups.push_back(all);
        return groups;
    }
    for (const warp::JointGroup& g : warp::automatic_joint_groups(stream.skeleton).groups) {
        warp::ChannelGroup cg{g.name, warp::curves_of_joints(curves.layout, g.joints),
                              g.name.find("leg") != std::string::npos};
        if (!cg.channels.empty()) groups.push_back(std::move(cg));
    }
    return groups;
}

}  // namespace

PlotStream load_plot_stream(const std::string& path, int stream, std::size_t max_frames,
                            const PlotReductionFor& reduce) {
    PlotStream s;
    if (is_motion_path(path)) {
        s.motion = true;
        s.stream = av::read_motion(path);
        s.curves = warp::motion_to_curves(s.stream.skeleton, s.stream.raw);
        s.rate = s.curves.track.rate;
        s.groups = plot_groups(s.stream, s.curves);
        if (s.curves.track.frames() < 8) throw av::Error(path + ": too few frames to plot");
    } else if (reduce) {
        s.reduced = read_plot_audio(path, stream, max_frames, reduce);
        s.rate = s.reduced.rate;
        s.total_frames = s.reduced.total_frames;
        s.mono = std::move(s.reduced.mono);
        if (s.mono.size() < 64) throw av::Error(path + ": too few samples to plot");
    } else {
        MonoExcerpt in = read_mono_excerpt(path, stream, max_frames);
        s.rate = in.rate;
        s.total_frames = in.total_frames;
        s.mono = std::move(in.mono);
        if (s.mono.size() < 64) throw av::Error(path + ": too few samples to plot");
    }
    return s;
}

warp::MotionPlanParams plot_motion_params(long long window, const warp::MotionCurveLayout& layout) {
    warp::MotionPlanParams p;
    p.fixed_window = static_cast<std::size_t>(std::max(0LL, window));
    p.rate_curves = warp::rate_curve_flags(layout);
    return p;
}

PlotWindows analyse_plot_stream(const PlotStream& s, long long window) {
    PlotWindows w;
    if (s.motion) {
        w.motion =
            warp::analyse_motion(s.curves.track, s.groups, plot_motion_params(window, s.curves.layout));
        w.partition = w.motion.partition;
        w.cost = w.motion.cost;
    } else {
        warp::Track t;
        t.rate = s.rate;
        t.channels.push_back(s.mono);
        warp::AudioAnalysisParams ap;
        ap.fixed_window = static_cast<std::size_t>(std::max(0LL, window));
        const warp::AudioAnalysis a = warp::analyse_audio(t, ap);
        w.partition = a.partition;
        w.cost = a.cost;
        w.planner = a.planner;
    }
    return w;
}

const std::vector<std::size_t>& driving_channels(const PlotStream& s, const PlotWindows& w) {
    return w.motion.driving_group >= 0
               ? w.motion.groups[static_cast<std::size_t>(w.motion.driving_group)].group.channels
               : s.groups.front().channels;
}

const std::string& driving_group_name(const PlotStream& s, const PlotWindows& w) {
    return w.motion.driving_group >= 0
               ? w.motion.groups[static_cast<std::size_t>(w.motion.driving_group)].group.name
               : s.groups.front().name;
}

std::vector<std::size_t> chosen_curves(const PlotStream& s, const PlotWindows& w) {
    std::vector<std::size_t> candidates;
    if (w.motion.driving_group >= 0)
        candidates = w.motion.groups[static_cast<std::size_t>(w.motion.driving_group)].group.channels;
    else
        for (std::size_t c = 0; c < s.curves.track.channel_count(); ++c) candidates.push_back(c);
    auto spread = [&](std::size_t c) {
        const auto& v = s.curves.track.channels[c];
        const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
        const double d = *hi - *lo;
        return s.curves.layout.curves[c].kind == warp::CurveKind::RotationVector ? d * kDegrees : 0.01 * d;
    };
    std::sort(candidates.begin(), candidates.end(),
              [&](std::size_t a, std::size_t b) { return spread(a) > spread(b); });
    if (candidates.size() > 3) candidates.resize(3);
    return candidates;
}

std::string curve_name(const PlotStream& s, std::size_t curve) {
    const warp::Curve& k = s.curves.layout.curves[curve];
    std::string joint = k.joint >= 0 ? s.stream.skeleton.joints[static_cast<std::size_t>(k.joint)].name : "";
    switch (k.kind) {
        case warp::CurveKind::RotationVector:
            return joint + " " + std::string(1, "xyz"[k.component]) + " (rot. vector)";
        case warp::CurveKind::RootForward:
            return joint + " forward speed";
        case warp::CurveKind::RootSideways:
            return joint + " sideways speed";
        case warp::CurveKind::RootTurn:
            return joint + " turn rate";
        default:
            return s.motion && !s.stream.csv.names.empty() && k.column >= 0 &&
                           static_cast<std::size_t>(k.column) < s.stream.csv.names.size()
                       ? s.stream.csv.names[static_cast<std::size_t>(k.column)]
                       : joint + " channel " + std::to_string(k.column);
    }
}

}  // namespace tfwarp
