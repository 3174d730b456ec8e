// tfwarp plot IN [WARPED] --png FILE: what the warp sees and did, as a picture.
//   curves: the curves (motion) or the waveform (audio) of IN with its window boundaries, and of
//           WARPED with the windows of the plan for a uniform stretch to WARPED's length (jumps
//           in red): the paper's Figs. 14-18.
//   cycle:  the autocorrelation with the chosen cycle and the search range.
//   tf:     the LCT time x frequency image over the analysis partition (or --window N).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numeric>

#include "av/atomic_file.hpp"
#include "av/audio_input.hpp"
#include "av/error.hpp"
#include "av/media_plugin.hpp"
#include "av/motion_stream.hpp"
#include "commands.hpp"
#include "stream_kind.hpp"
#include "stretch_target.hpp"
#include "warp/audio_analysis.hpp"
#include "warp/cycle.hpp"
#include "warp/joint_groups.hpp"
#include "warp/lct.hpp"
#include "warp/motion_plan.hpp"
#include "warp/planner.hpp"
#include "warp/time_map.hpp"

namespace tfwarp {
namespace {

struct PlotRequest {
    std::string input, warped, png, what = "curves", size = "1200x700";
    double from = 0, to = 0;
    long long window = 0;
    int stream = -1;
};

const av::Rgba kBefore{0.15, 0.4, 0.75, 1}, kAfter{0.1, 0.55, 0.3, 1};
const av::Rgba kPalette[] = {
    {0.15, 0.4, 0.75, 1}, {0.85, 0.45, 0.1, 1}, {0.2, 0.6, 0.3, 1}, {0.6, 0.3, 0.7, 1}};
constexpr double kDegrees = 180.0 / 3.14159265358979323846;

// One stream, reduced to what is plotted.
struct Loaded {
    bool motion = false;
    double rate = 0;
    std::vector<float> mono;  // audio: the mix
    av::MotionStream stream;  // motion
    warp::MotionCurves curves;
    std::vector<warp::ChannelGroup> groups;
};

Loaded load(const std::string& path, int stream) {
    Loaded l;
    if (is_motion_path(path)) {
        l.motion = true;
        l.stream = av::read_motion(path);
        l.curves = warp::motion_to_curves(l.stream.skeleton, l.stream.raw);
        l.rate = l.curves.track.rate;
        if (l.stream.skeleton.joints.empty()) {
            warp::ChannelGroup all{"curves", {}, false};
            for (std::size_t c = 0; c < l.curves.track.channel_count(); ++c) all.channels.push_back(c);
            l.groups.push_back(all);
        } else {
            for (const warp::JointGroup& g : warp::automatic_joint_groups(l.stream.skeleton).groups) {
                warp::ChannelGroup cg{g.name, warp::curves_of_joints(l.curves.layout, g.joints),
                                      g.name.find("leg") != std::string::npos};
                if (!cg.channels.empty()) l.groups.push_back(std::move(cg));
            }
        }
        if (l.curves.track.frames() < 8) throw av::Error(path + ": too few frames to plot");
    } else {
        const av::AudioInput in = av::read_audio_any(path, stream);
        l.rate = in.track.rate;
        l.mono.assign(in.track.frames(), 0.0f);
        const float g = 1.0f / static_cast<float>(std::max<std::size_t>(1, in.track.channel_count()));
        for (const auto& ch : in.track.channels)
            for (std::size_t i = 0; i < ch.size(); ++i) l.mono[i] += ch[i] * g;
        if (l.mono.size() < 64) throw av::Error(path + ": too few samples to plot");
    }
    return l;
}

std::size_t frames_of(const Loaded& l) { return l.motion ? l.curves.track.frames() : l.mono.size(); }

std::string base_name(const std::string& path) {
    const auto slash = path.find_last_of('/');
    return slash == std::string::npos ? path : path.substr(slash + 1);
}

// As `stretch` sets them, so the plotted plan is the one it makes (a one-cycle clip is
// continued at its ends, rates as they are: that needs the rate flags).
warp::MotionPlanParams motion_params(long long window, const warp::MotionCurveLayout& layout) {
    warp::MotionPlanParams p;
    p.fixed_window = static_cast<std::size_t>(std::max(0LL, window));
    p.rate_curves = warp::rate_curve_flags(layout);
    return p;
}

// Partition, costs and planner settings as `stretch` computes them.
struct Windows {
    warp::Partition partition;
    std::vector<double> cost;
    warp::PlannerParams planner;
    warp::MotionAnalysis motion;
};

Windows analyse(const Loaded& l, long long window) {
    Windows w;
    if (l.motion) {
        w.motion = warp::analyse_motion(l.curves.track, l.groups, motion_params(window, l.curves.layout));
        w.partition = w.motion.partition;
        w.cost = w.motion.cost;
    } else {
        warp::Track t;
        t.rate = l.rate;
        t.channels.push_back(l.mono);
        warp::AudioAnalysisParams ap;
        ap.fixed_window = static_cast<std::size_t>(std::max(0LL, window));
        const warp::Analysis a = warp::analyse_audio(t, ap);
        w.partition = a.partition;
        w.cost = a.cost;
        w.planner = a.planner;
    }
    return w;
}

std::vector<double> bound_seconds(const warp::Partition& p, double rate) {
    std::vector<double> s;
    for (std::size_t k = 1; k + 1 < p.bounds.size(); ++k)
        s.push_back(static_cast<double>(p.bounds[k]) / rate);
    return s;
}

// The curves worth looking at: the most varied of the driving group (or of all), in degrees
// for rotation vectors.
std::vector<std::size_t> chosen_curves(const Loaded& l, const Windows& w) {
    std::vector<std::size_t> candidates;
    if (w.motion.driving_group >= 0)
        candidates = w.motion.groups[static_cast<std::size_t>(w.motion.driving_group)].group.channels;
    else
        for (std::size_t c = 0; c < l.curves.track.channel_count(); ++c) candidates.push_back(c);
    auto spread = [&](std::size_t c) {
        const auto& v = l.curves.track.channels[c];
        const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
        const double s = *hi - *lo;
        return l.curves.layout.curves[c].kind == warp::CurveKind::RotationVector ? s * kDegrees : 0.01 * s;
    };
    std::sort(candidates.begin(), candidates.end(),
              [&](std::size_t a, std::size_t b) { return spread(a) > spread(b); });
    if (candidates.size() > 3) candidates.resize(3);
    return candidates;
}

std::string curve_name(const Loaded& l, std::size_t c) {
    const warp::Curve& k = l.curves.layout.curves[c];
    std::string joint = k.joint >= 0 ? l.stream.skeleton.joints[static_cast<std::size_t>(k.joint)].name : "";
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
            return l.motion && !l.stream.csv.names.empty() && k.column >= 0 &&
                           static_cast<std::size_t>(k.column) < l.stream.csv.names.size()
                       ? l.stream.csv.names[static_cast<std::size_t>(k.column)]
                       : joint + " channel " + std::to_string(k.column);
    }
}

av::LinePlot curves_plot(const Loaded& l, const std::vector<std::size_t>& chosen, const std::string& title) {
    av::LinePlot p;
    p.title = title;
    if (l.motion) {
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
    } else {
        av::PlotSeries s;
        s.values = l.mono;
        s.dx = 1.0 / l.rate;
        s.colour = kBefore;
        p.series.push_back(std::move(s));
        p.envelope = true;
        p.y_label = "amplitude (full scale = 1)";
    }
    return p;
}

// Marks are drawn only where they can be told apart: at least 4 pixels apart on average.
void add_marks(av::LinePlot& p, std::vector<double> marks, std::vector<double> jumps, double pixels,
               std::size_t windows) {
    if (pixels / std::max<std::size_t>(1, marks.size()) < 4.0) {
        p.note += (p.note.empty() ? "" : "; ") + std::to_string(windows) +
                  " windows, too dense to mark here: zoom with --from/--to";
        marks.clear();
    } else {
        p.note += (p.note.empty() ? "" : "; ") + std::to_string(windows) + " windows";
    }
    p.marks = std::move(marks);
    p.strong_marks = std::move(jumps);
}

void clip_marks(std::vector<double>& marks, double from, double to) {
    marks.erase(std::remove_if(marks.begin(), marks.end(), [&](double m) { return m < from || m > to; }),
                marks.end());
}

int run_plot(const PlotRequest& r) {
    if (r.png.empty()) throw av::Error("--png FILE is required");
    int W = 0, H = 0;
    char x = 0, extra = 0;
    if (std::sscanf(r.size.c_str(), "%d%c%d%c", &W, &x, &H, &extra) != 3 || (x != 'x' && x != 'X') ||
        W < 200 || H < 150 || W > 8000 || H > 8000)
        throw av::Error("--size " + r.size + ": expected WxH between 200x150 and 8000x8000");
    // A bad output path fails before the drawing, not after it.
    av::check_output_path(r.input, r.png);
    if (!r.warped.empty()) av::check_output_path(r.warped, r.png);
    const Loaded in = load(r.input, r.stream);
    std::unique_ptr<Loaded> out;
    if (!r.warped.empty()) {
        out = std::make_unique<Loaded>(load(r.warped, r.stream));
        if (out->motion != in.motion)
            throw av::Error(r.warped + ": WARPED must be the same kind of stream as IN");
        if (in.motion && out->curves.track.channel_count() != in.curves.track.channel_count())
            throw av::Error(r.warped + ": WARPED has other channels than IN (" +
                            std::to_string(out->curves.track.channel_count()) + " curves, not " +
                            std::to_string(in.curves.track.channel_count()) + ")");
    }
    const Windows win = analyse(in, r.window);

    // Drawn by the media plugin (cairo), which only `plot` and `preview` load.
    av::PlotPicture picture;
    picture.width = W;
    picture.height = H;
    auto draw_line_plot = [&picture](const av::PanelRect& area, const av::LinePlot& plot) {
        av::PlotPanel p;
        p.area = area;
        p.line = plot;
        picture.panels.push_back(std::move(p));
    };
    auto draw_tf_plot = [&picture](const av::PanelRect& area, const av::TfPlot& plot) {
        av::PlotPanel p;
        p.area = area;
        p.tf = true;
        p.tf_plot = plot;
        picture.panels.push_back(std::move(p));
    };
    const int panels = out ? 2 : 1;
    auto panel = [&](int i) {
        return av::PanelRect{0, static_cast<double>(H) * i / panels, static_cast<double>(W),
                             static_cast<double>(H) / panels};
    };
    const double plot_px = W - 100.0;

    if (r.what == "curves") {
        const std::vector<std::size_t> chosen =
            in.motion ? chosen_curves(in, win) : std::vector<std::size_t>{};
        av::LinePlot p = curves_plot(in, chosen, "input: " + base_name(r.input));
        const double seconds = frames_of(in) / in.rate;
        p.x_from = std::max(0.0, r.from);
        p.x_to = r.to > r.from ? std::min(r.to, seconds) : seconds;
        std::vector<double> marks = bound_seconds(win.partition, in.rate);
        clip_marks(marks, p.x_from, p.x_to);
        add_marks(p, marks, {}, plot_px, win.partition.window_count());
        if (in.motion)
            p.note += "; window " + std::to_string(win.motion.window) + " frames (" +
                      format_number(win.motion.window / in.rate) + " s)";
        draw_line_plot(panel(0), p);
        if (out) {
            // The plan `stretch` makes for a uniform stretch to WARPED's length.
            const std::size_t n_out = frames_of(*out);
            const warp::TimeMap map = warp::TimeMap::from_durations(frames_of(in) / in.rate, n_out / in.rate);
            warp::Plan plan;
            if (in.motion) {
                plan = warp::warp_motion(in.curves.track, win.motion, map, n_out,
                                         motion_params(r.window, in.curves.layout))
                           .plans.at(0);
            } else {
                plan = warp::plan_warp(win.partition, win.cost, map, in.rate, n_out, win.planner);
            }
            std::vector<double> bounds, jumps;
            std::size_t at = 0;
            for (std::size_t k = 0; k < plan.windows.size(); ++k) {
                if (k > 0) (plan.is_jump(k) ? jumps : bounds).push_back(at / in.rate);
                at += plan.windows[k].length;
            }
            av::LinePlot q = curves_plot(*out, chosen, "warped: " + base_name(r.warped));
            for (auto& s : q.series) s.colour = in.motion ? s.colour : kAfter;
            const double out_seconds = n_out / out->rate;
            const double scale = out_seconds / seconds;
            q.x_from = r.to > r.from ? std::max(0.0, r.from) * scale : 0.0;
            q.x_to = r.to > r.from ? std::min(r.to * scale, out_seconds) : out_seconds;
            clip_marks(bounds, q.x_from, q.x_to);
            clip_marks(jumps, q.x_from, q.x_to);
            add_marks(q, bounds, jumps, plot_px, plan.windows.size());
            q.note += "; plan of a uniform stretch x" + format_number(std::round(scale * 1000) / 1000) +
                      ", " + std::to_string(plan.jump_count()) + " jumps";
            q.strong_label = "jumps (window repeated or dropped)";
            draw_line_plot(panel(1), q);
        }
    } else if (r.what == "cycle") {
        for (int i = 0; i < panels; ++i) {
            const Loaded& l = i == 0 ? in : *out;
            const Windows w = i == 0 ? win : analyse(l, r.window);
            av::LinePlot p;
            p.title = std::string(i == 0 ? "input: " : "warped: ") + base_name(i == 0 ? r.input : r.warped) +
                      ": autocorrelation";
            p.x_label = "lag (s)";
            p.y_label = "normalised autocorrelation";
            av::PlotSeries s;
            warp::Cycle cycle;
            double lo, hi;
            if (l.motion) {
                const warp::MotionPlanParams mp = motion_params(0, l.curves.layout);
                lo = mp.cycle.min_seconds, hi = mp.cycle.max_seconds;
                const auto& chans =
                    w.motion.driving_group >= 0
                        ? w.motion.groups[static_cast<std::size_t>(w.motion.driving_group)].group.channels
                        : l.groups.front().channels;
                // Constant curves (all-zero autocorrelation) would only pull the mean down.
                std::vector<double> sum(l.curves.track.frames(), 0.0);
                std::size_t used = 0;
                for (std::size_t c : chans) {
                    const auto rho =
                        warp::autocorrelation(l.curves.track.channels[c].data(), l.curves.track.frames());
                    if (rho.empty() || rho[0] < 0.5) continue;
                    for (std::size_t k = 0; k < sum.size(); ++k) sum[k] += rho[k];
                    ++used;
                }
                for (double& v : sum) v /= std::max<std::size_t>(1, used);
                s.values.assign(sum.begin(), sum.end());
                cycle.found = w.motion.cycle_found;
                cycle.seconds = w.motion.cycle_frames / l.rate;
                s.name = "mean over " +
                         (w.motion.driving_group >= 0
                              ? w.motion.groups[static_cast<std::size_t>(w.motion.driving_group)].group.name
                              : l.groups.front().name) +
                         " curves";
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
            s.colour = i == 0 ? kBefore : kAfter;
            p.series.push_back(std::move(s));
            p.x_from = 0;
            p.x_to = std::min(1.2 * hi, frames_of(l) / l.rate / 2);
            p.shade_from = lo;
            p.shade_to = hi;
            if (cycle.found) {
                p.strong_marks.push_back(cycle.seconds);
                p.strong_label = "cycle " + format_number(std::round(cycle.seconds * 1e4) / 1e4) + " s";
                p.note = "cycle " + format_number(std::round(cycle.seconds * 1e4) / 1e4) + " s (" +
                         format_number(std::round(cycle.seconds * l.rate * 10) / 10) +
                         " frames); shaded: search range";
            } else {
                p.note = "no clear cycle in the shaded search range";
            }
            draw_line_plot(panel(i), p);
        }
    } else if (r.what == "tf") {
        for (int i = 0; i < panels; ++i) {
            const Loaded& l = i == 0 ? in : *out;
            const Windows w = i == 0 ? win : analyse(l, r.window);
            std::vector<double> signal;
            std::string what;
            if (l.motion) {
                const std::size_t c = chosen_curves(l, w).at(0);
                const auto& v = l.curves.track.channels[c];
                signal.assign(v.begin(), v.end());
                what = curve_name(l, c);
            } else {
                signal.assign(l.mono.begin(), l.mono.end());
                what = "mono mix";
            }
            const warp::LctImage image = warp::lct_forward(signal.data(), w.partition);
            av::TfPlot p;
            p.title = std::string(i == 0 ? "input: " : "warped: ") + base_name(i == 0 ? r.input : r.warped) +
                      ": LCT of " + what + ", " + std::to_string(w.partition.window_count()) + " windows";
            p.rate = l.rate;
            p.max_frequency = l.motion ? std::min(l.rate / 2, 10.0) : std::min(l.rate / 2, 8000.0);
            for (std::size_t j = 0; j < image.partition.window_count(); ++j)
                p.columns.push_back(av::TfColumn{image.partition.begin(j) / l.rate,
                                                 image.partition.end(j) / l.rate, image.coefficients[j]});
            p.dynamic_range_db = l.motion ? 60 : 80;
            draw_tf_plot(panel(i), p);
        }
    } else {
        throw av::Error("--what " + r.what + ": expected curves, cycle or tf");
    }
    av::media_plugin().save_plot_png(r.png, picture);
    std::printf("%s: %dx%d, %s of %s%s\n", r.png.c_str(), W, H, r.what.c_str(), r.input.c_str(),
                out ? (" and " + r.warped).c_str() : "");
    return 0;
}

}  // namespace

RunCommand add_plot_command(CLI::App& app) {
    auto req = std::make_shared<PlotRequest>();
    auto* cmd = app.add_subcommand(
        "plot", "Draw IN (and WARPED) as a PNG: curves with windows, the cycle, or the LCT image");
    cmd->add_option("IN", req->input, "input: audio (any container) or motion (BVH, CSV)")->required();
    cmd->add_option("WARPED", req->warped, "the warped stream, drawn below IN");
    cmd->add_option("--png", req->png, "output picture")->type_name("FILE.png")->required();
    cmd->add_option("--what", req->what, "curves (default), cycle or tf")
        ->check(CLI::IsMember({"curves", "cycle", "tf"}));
    cmd->add_option("--size", req->size, "picture size WxH (default 1200x700)")->type_name("WxH");
    cmd->add_option("--from", req->from, "curves: first second of IN shown")->type_name("S");
    cmd->add_option("--to", req->to, "curves: last second of IN shown")->type_name("S");
    cmd->add_option("--window", req->window, "fixed window (frames) instead of the adaptive/cycle one")
        ->type_name("N");
    cmd->add_option("--stream", req->stream, "audio: stream N of the container")->type_name("N");
    return [req]() { return run_plot(*req); };
}

}  // namespace tfwarp
