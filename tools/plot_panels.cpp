#include "plot_panels.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "stretch_target.hpp"
#include "warp/beat_map.hpp"
#include "warp/beats.hpp"
#include "warp/channel_mix.hpp"
#include "warp/cycle.hpp"
#include "warp/footfalls.hpp"
#include "warp/lct.hpp"
#include "warp/time_map.hpp"

namespace tfwarp {

const av::Rgba kInputColour{0.15, 0.4, 0.75, 1}, kWarpedColour{0.1, 0.55, 0.3, 1};

namespace {

const av::Rgba kPalette[] = {
    {0.15, 0.4, 0.75, 1}, {0.85, 0.45, 0.1, 1}, {0.2, 0.6, 0.3, 1}, {0.6, 0.3, 0.7, 1}};

std::vector<double> bound_seconds(const warp::Partition& p, double rate) {
    std::vector<double> s;
    for (std::size_t k = 1; k + 1 < p.bounds.size(); ++k)
        s.push_back(static_cast<double>(p.bounds[k]) / rate);
    return s;
}

av::LinePlot curves_plot(const PlotStream& l, const std::vector<std::size_t>& chosen,
                         const std::string& title) {
    av::LinePlot p;
    p.title = title;
    if (!l.motion) {
        av::PlotSeries s;
        s.low = l.reduced.low, s.high = l.reduced.high, s.filled = l.reduced.filled;
        s.dx = 1.0 / l.rate;
        s.colour = kInputColour;
        p.series.push_back(std::move(s));
        p.envelope = true;
        p.y_label = "amplitude (full scale = 1)";
        return p;
    }
    bool all_rotation = true;
    for (std::size_t i = 0; i < chosen.size(); ++i) {
        const std::size_t c = chosen[i];
        const bool rot = l.curves.layout.curves[c].kind == warp::CurveKind::RotationVector;
        all_rotation = all_rotation && rot;
        av::PlotSeries s;
        s.values = l.curves.track.channels[c];
        if (rot)
            for (float& v : s.values) v = static_cast<float>(v * kDegrees);
        s.dx = 1.0 / l.rate;
        s.name = curve_name(l, c);
        s.colour = kPalette[i % 4];
        p.series.push_back(std::move(s));
    }
    p.y_label = all_rotation ? "rotation (degrees, vs mean pose)" : "value (file units)";
    return p;
}

// Marks are drawn only where they can be told apart: at least 4 pixels apart on average.
// `what` names the windows counted ("input", "output"), as every count printed does; of a long
// file, they are those of the excerpt analysed.
void add_marks(av::LinePlot& p, std::vector<double> marks, std::vector<double> jumps, double pixels,
               std::size_t windows, const std::string& what, const PlotStream& s) {
    std::string count = std::to_string(windows) + " " + what + " windows";
    if (s.excerpted()) count += " in the first " + format_number(std::round(s.seconds() * 10) / 10) + " s";
    if (pixels / std::max<std::size_t>(1, marks.size()) < 4.0) {
        p.note += (p.note.empty() ? "" : "; ") + count + ", too dense to mark here: zoom with --from/--to";
        marks.clear();
    } else {
        p.note += (p.note.empty() ? "" : "; ") + count;
    }
    p.marks = std::move(marks);
    p.strong_marks = std::move(jumps);
}

void clip_marks(std::vector<double>& marks, double from, double to) {
    marks.erase(std::remove_if(marks.begin(), marks.end(), [&](double m) { return m < from || m > to; }),
                marks.end());
}

// The plan `stretch` makes for a uniform stretch of IN to `n_out` frames.
warp::Plan uniform_plan(const PlotStream& in, const PlotWindows& win, std::size_t n_out, long long window) {
    const warp::TimeMap map = warp::TimeMap::from_durations(in.frames() / in.rate, n_out / in.rate);
    if (in.motion)
        return warp::warp_motion(in.curves.track, win.motion, map, n_out,
                                 plot_motion_params(window, in.curves.layout))
            .plans.at(0);
    return warp::plan_warp(win.partition, win.cost, map, in.rate, n_out, win.planner);
}

}  // namespace

av::LinePlot input_curves_panel(const PlotStream& in, const PlotWindows& win,
                                const std::vector<std::size_t>& chosen, const CurvesView& view,
                                const std::string& title) {
    av::LinePlot p = curves_plot(in, chosen, title);
    const double seconds = in.total_seconds();
    p.x_from = std::max(0.0, view.from);
    p.x_to = view.to > view.from ? std::min(view.to, seconds) : seconds;
    std::vector<double> marks = bound_seconds(win.partition, in.rate);
    clip_marks(marks, p.x_from, p.x_to);
    add_marks(p, marks, {}, view.plot_pixels, win.partition.window_count(), "input", in);
    if (in.motion)
        p.note += "; window " + std::to_string(win.motion.window) + " frames (" +
                  format_number(win.motion.window / in.rate) + " s)";
    return p;
}

av::LinePlot warped_curves_panel(const PlotStream& in, const PlotWindows& win, const PlotStream& out,
                                 const std::vector<std::size_t>& chosen, const CurvesView& view,
                                 long long window, const std::string& title) {
    const std::size_t n_out = out.frames();
    const warp::Plan plan = uniform_plan(in, win, n_out, window);
    std::vector<double> bounds, jumps;
    std::size_t at = 0;
    for (std::size_t k = 0; k < plan.windows.size(); ++k) {
        if (k > 0) (plan.is_jump(k) ? jumps : bounds).push_back(at / in.rate);
        at += plan.windows[k].length;
    }
    av::LinePlot q = curves_plot(out, chosen, title);
    for (auto& s : q.series) s.colour = in.motion ? s.colour : kWarpedColour;
    const double out_seconds = out.total_seconds();
    const double scale = out_seconds / in.total_seconds();
    q.x_from = view.to > view.from ? std::max(0.0, view.from) * scale : 0.0;
    q.x_to = view.to > view.from ? std::min(view.to * scale, out_seconds) : out_seconds;
    clip_marks(bounds, q.x_from, q.x_to);
    clip_marks(jumps, q.x_from, q.x_to);
    add_marks(q, bounds, jumps, view.plot_pixels, plan.windows.size(), "output", out);
    q.note += "; plan of a uniform stretch x" + format_number(std::round(scale * 1000) / 1000) + ", " +
              std::to_string(plan.jump_count()) + " jumps";
    q.strong_label = "jumps (window repeated or dropped)";
    return q;
}

av::LinePlot cycle_panel(const PlotStream& l, const PlotWindows& w, const std::string& name,
                         av::Rgba colour) {
    av::LinePlot p;
    p.title = name + ": autocorrelation";
    p.x_label = "lag (s)";
    p.y_label = "normalised autocorrelation";
    av::PlotSeries s;
    warp::Cycle cycle;
    double lo, hi;
    if (l.motion) {
        const warp::MotionPlanParams mp = plot_motion_params(0, l.curves.layout);
        lo = mp.cycle.min_seconds, hi = mp.cycle.max_seconds;
        const std::vector<double> mean = warp::mean_autocorrelation(l.curves.track, driving_channels(l, w));
        s.values.assign(mean.begin(), mean.end());
        cycle.found = w.motion.cycle_found;
        cycle.seconds = w.motion.cycle_frames / l.rate;
        s.name = "mean over " + driving_group_name(l, w) + " curves";
    } else {
        lo = 0.002, hi = 0.05;
        const auto rho = warp::autocorrelation(l.mono.data(), l.mono.size());
        s.values.assign(rho.begin(), rho.end());
        warp::CycleParams cp;
        cp.min_seconds = lo, cp.max_seconds = hi;
        cycle = warp::detect_cycle(l.mono.data(), l.mono.size(), l.rate, cp);
        s.name = "mono mix";
    }
    s.dx = 1.0 / l.rate;
    s.colour = colour;
    p.series.push_back(std::move(s));
    p.x_from = 0;
    p.x_to = std::min(1.2 * hi, l.seconds() / 2);
    p.shade_from = lo;
    p.shade_to = hi;
    if (cycle.found) {
        const std::string seconds = format_number(std::round(cycle.seconds * 1e4) / 1e4);
        p.strong_marks.push_back(cycle.seconds);
        p.strong_label = "cycle " + seconds + " s";
        p.note = "cycle " + seconds + " s (" + format_number(std::round(cycle.seconds * l.rate * 10) / 10) +
                 " frames); shaded: search range";
        // The curve is the plain autocorrelation; the confidence is the Hann-windowed one's.
        if (!l.motion)
            p.note += "; confidence " + format_number(std::round(cycle.confidence * 100) / 100) +
                      " (windowed autocorrelation at the cycle)";
    } else {
        p.note = "no clear cycle in the shaded search range";
    }
    return p;
}

av::TfPlot tf_panel(const PlotStream& l, const PlotWindows& w, const std::string& name) {
    av::TfPlot p;
    p.rate = l.rate;
    p.max_frequency = l.motion ? std::min(l.rate / 2, 10.0) : std::min(l.rate / 2, 8000.0);
    p.dynamic_range_db = l.motion ? 60 : 80;
    if (!l.motion) {  // reduced as it was read, over every frame
        p.title = name + ": LCT of mono mix, " + std::to_string(l.reduced.tf_windows) + " input windows";
        p.image = l.reduced.tf_image;
        p.seconds = l.total_seconds();
        return p;
    }
    const std::size_t c = chosen_curves(l, w).at(0);
    const std::vector<double> signal(l.curves.track.channels[c].begin(), l.curves.track.channels[c].end());
    const warp::LctImage image = warp::lct_forward(signal.data(), w.partition);
    p.title = name + ": LCT of " + curve_name(l, c) + ", " + std::to_string(w.partition.window_count()) +
              " input windows";
    for (std::size_t j = 0; j < image.partition.window_count(); ++j)
        p.columns.push_back(av::TfColumn{image.partition.begin(j) / l.rate, image.partition.end(j) / l.rate,
                                         image.coefficients[j]});
    return p;
}

PlotBeats soundtrack_beats(const PlotStream& music) {
    warp::Track audio = warp::make_track(1, music.mono.size(), music.rate);
    audio.channels[0] = music.mono;
    const warp::BeatParams params;
    const warp::FeatureFrames frames =
        warp::compute_features(audio, warp::onset_feature_params(params.hop_seconds));
    const warp::Beats found = warp::track_beats(frames, params);
    PlotBeats b{{}, frames.hop_seconds, found.bpm, found.times};
    for (double v : warp::onset_strength(frames)) b.onsets.push_back(static_cast<float>(v));
    return b;
}

av::LinePlot beats_panel(const PlotStream& motion, const PlotBeats& beats, const std::string& title) {
    av::LinePlot p;
    p.title = title;
    p.y_label = "onset strength (soundtrack)";
    av::PlotSeries s;
    s.values = beats.onsets;
    s.dx = beats.hop_seconds;
    s.name = "soundtrack onsets; dashed: beats";
    s.colour = {0.55, 0.55, 0.6, 1};
    p.series.push_back(std::move(s));
    const warp::Footfalls falls = warp::detect_footfalls(motion.stream.skeleton, motion.stream.raw);
    p.marks = beats.times;
    p.strong_marks = falls.times;
    p.strong_label = "footfalls";
    char note[160];
    std::snprintf(note, sizeof note,
                  "%zu footfalls, %zu beats (%.1f BPM), mean footfall-to-beat offset %.0f ms",
                  falls.times.size(), beats.times.size(), beats.bpm,
                  1000 * warp::mean_offset_to_beats(falls.times, beats.times));
    p.note = note;
    p.x_to = std::max(motion.seconds(), beats.hop_seconds * static_cast<double>(beats.onsets.size()));
    return p;
}

}  // namespace tfwarp
