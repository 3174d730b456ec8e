// tfwarp plot IN [WARPED] --png FILE: what the warp sees and did, as a picture.
//   curves: the curves (motion) or the waveform (audio) of IN with its window boundaries, and of
//           WARPED with the windows of the plan for a uniform stretch to WARPED's length (jumps
//           in red): the paper's Figs. 14-18.
//   cycle:  the autocorrelation with the chosen cycle and the search range.
//   tf:     the LCT time x frequency image over the analysis partition (or --window N).
//   beats:  the footfalls of IN (and WARPED, e.g. `sync --beats`'s output) and the beats of the
//           soundtrack (--soundtrack MUSIC) on one time axis: a contact sheet of the placement.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>

#include "av/error.hpp"
#include "av/file_set.hpp"
#include "av/media_plugin.hpp"
#include "av/path_extension.hpp"
#include "commands.hpp"
#include "option_checks.hpp"
#include "plot_panels.hpp"
#include "plot_stream.hpp"
#include "stretch_target.hpp"

namespace tfwarp {
namespace {

struct PlotRequest {
    std::string input, warped, png, what = "curves", music;
    PixelSize size{1200, 700};
    double from = 0, to = 0;
    long long window = 0;
    int stream = -1;
};

// IN, and WARPED when given, loaded and analysed as `stretch` would.
struct PlotInputs {
    PlotStream in;
    PlotWindows windows;
    std::optional<PlotStream> out;
};

std::string base_name(const std::string& path) { return std::filesystem::path(path).filename().string(); }

// A panel's title names the file, and the part of it analysed when that is not all of it.
std::string titled(const std::string& path, const PlotStream& s) {
    if (!s.excerpted()) return base_name(path);
    char span[96];
    std::snprintf(span, sizeof span, " (its first %.1f s of %.1f s)", s.seconds(), s.total_frames / s.rate);
    return base_name(path) + span;
}

// Panel i (0: IN, 1: WARPED) of one below the other.
av::PanelRect panel_rect(const av::PlotPicture& picture, int i, int panels) {
    return av::PanelRect{0, static_cast<double>(picture.height) * i / panels,
                         static_cast<double>(picture.width), static_cast<double>(picture.height) / panels};
}

void add_line_panel(av::PlotPicture& picture, const av::PanelRect& area, const av::LinePlot& plot) {
    av::PlotPanel p;
    p.area = area;
    p.line = plot;
    picture.panels.push_back(std::move(p));
}

void add_tf_panel(av::PlotPicture& picture, const av::PanelRect& area, const av::TfPlot& plot) {
    av::PlotPanel p;
    p.area = area;
    p.tf = true;
    p.tf_plot = plot;
    picture.panels.push_back(std::move(p));
}

// Curves and tf draw the whole file; only the windows (curves) or all (cycle) are of the excerpt.
void note_excerpt(const std::string& path, const PlotStream& s, const std::string& what) {
    if (!s.excerpted() || what == "tf") return;
    std::fprintf(stderr, "tfwarp: note: %s: the %s are of its first %.1f s (of %.1f s)\n", path.c_str(),
                 what == "curves" ? "windows marked" : "plot shows", s.seconds(), s.total_frames / s.rate);
}

// A soundtrack's beats cost little per frame, so its excerpt is longer: a song of six minutes
// at 44.1 kHz is drawn whole.
constexpr std::size_t kMaxSoundtrackFrames = kMaxPlotFrames * 4;

using DrawPanels = void (*)(const PlotRequest&, const PlotInputs&, av::PlotPicture&);

void draw_curves(const PlotRequest& request, const PlotInputs& p, av::PlotPicture& picture) {
    const int panels = p.out ? 2 : 1;
    const std::vector<std::size_t> chosen =
        p.in.motion ? chosen_curves(p.in, p.windows) : std::vector<std::size_t>{};
    const CurvesView view{request.from, request.to, picture.width - 100.0};
    add_line_panel(picture, panel_rect(picture, 0, panels),
                   input_curves_panel(p.in, p.windows, chosen, view, "input: " + base_name(request.input)));
    if (p.out)
        add_line_panel(picture, panel_rect(picture, 1, panels),
                       warped_curves_panel(p.in, p.windows, *p.out, chosen, view, request.window,
                                           "warped: " + base_name(request.warped)));
}

void draw_cycles(const PlotRequest& request, const PlotInputs& p, av::PlotPicture& picture) {
    const int panels = p.out ? 2 : 1;
    add_line_panel(picture, panel_rect(picture, 0, panels),
                   cycle_panel(p.in, p.windows, "input: " + titled(request.input, p.in), kInputColour));
    if (p.out)
        add_line_panel(picture, panel_rect(picture, 1, panels),
                       cycle_panel(*p.out, analyse_plot_stream(*p.out, request.window),
                                   "warped: " + titled(request.warped, *p.out), kWarpedColour));
}

void draw_tf(const PlotRequest& request, const PlotInputs& p, av::PlotPicture& picture) {
    const int panels = p.out ? 2 : 1;
    add_tf_panel(picture, panel_rect(picture, 0, panels),
                 tf_panel(p.in, p.windows, "input: " + base_name(request.input)));
    if (p.out)
        add_tf_panel(
            picture, panel_rect(picture, 1, panels),
            tf_panel(*p.out, p.out->motion ? analyse_plot_stream(*p.out, request.window) : PlotWindows{},
                     "warped: " + base_name(request.warped)));
}

void draw_beats(const PlotRequest& request, const PlotInputs& p, av::PlotPicture& picture) {
    if (!p.in.motion) throw av::Error(request.input + ": --what beats needs a motion (BVH) as IN");
    if (p.in.stream.skeleton.joints.empty())
        throw av::Error(request.input + ": --what beats needs a skeleton (BVH) to find footfalls");
    const PlotStream music = load_plot_stream(request.music, -1, kMaxSoundtrackFrames);
    note_excerpt(request.music, music, "beats");
    if (music.motion) throw av::Error(request.music + ": --soundtrack is music, not motion");
    const PlotBeats beats = soundtrack_beats(music);
    const int panels = p.out ? 2 : 1;
    const std::string on = " on the beats of " + base_name(request.music);
    add_line_panel(picture, panel_rect(picture, 0, panels),
                   beats_panel(p.in, beats, "input: " + titled(request.input, p.in) + on));
    if (p.out)
        add_line_panel(picture, panel_rect(picture, 1, panels),
                       beats_panel(*p.out, beats, "warped: " + titled(request.warped, *p.out) + on));
}

const std::map<std::string, DrawPanels> kPlots = {
    {"curves", draw_curves}, {"cycle", draw_cycles}, {"tf", draw_tf}, {"beats", draw_beats}};

// Excerpts of a long IN and its WARPED cover the same span of the source, so the warped panel's
// plan (a uniform stretch by the ratio of the whole lengths) lines up with what is drawn.
void match_excerpts(PlotStream& in, PlotStream& out) {
    if (in.motion || (!in.excerpted() && !out.excerpted())) return;
    const double ratio = static_cast<double>(out.total_frames) / static_cast<double>(in.total_frames);
    const std::size_t in_span =
        std::min(in.mono.size(), static_cast<std::size_t>(static_cast<double>(out.mono.size()) / ratio));
    const std::size_t out_span = std::min(
        out.mono.size(), static_cast<std::size_t>(std::llround(static_cast<double>(in_span) * ratio)));
    in.mono.resize(std::max<std::size_t>(64, in_span));
    out.mono.resize(std::max<std::size_t>(64, out_span));
}

// Curves and tf read all of an audio file, reduced to the panel's pixels as it is read: the
// envelope of the seconds shown (IN's --from/--to, WARPED's as far along), or the LCT image.
PlotReductionFor reduction(const PlotRequest& request, int panel, double in_seconds) {
    if (request.what != "curves" && request.what != "tf") return {};
    const av::PlotPicture picture{request.size.width, request.size.height, {}, {}};
    const av::PanelRect area = panel_rect(picture, panel, request.warped.empty() ? 1 : 2);
    return [=](double seconds, double rate) {
        PlotReduction r;
        const double scale = panel == 0 ? 1.0 : seconds / in_seconds;
        const bool zoom = request.to > request.from;
        r.x_from = zoom || panel == 0 ? std::max(0.0, request.from) * scale : 0.0;
        r.x_to = zoom ? std::min(request.to * scale, seconds) : seconds;
        if (request.what == "tf") r.x_from = 0, r.x_to = seconds;
        if (!(r.x_to > r.x_from))
            throw av::Error((panel == 0 ? request.input : request.warped) + ": --from " +
                            format_number(request.from) + " s is past its end (" + format_number(seconds) +
                            " s)");
        r.envelope = request.what == "curves", r.tf = !r.envelope;
        r.axes_width = av::plot_axes_width(area);
        r.tf_size = av::tf_image_size(area);
        r.max_frequency = std::min(rate / 2, 8000.0);
        r.window = request.window;
        return r;
    };
}

PlotInputs load_inputs(const PlotRequest& request) {
    PlotInputs p{load_plot_stream(request.input, request.stream, kMaxPlotFrames, reduction(request, 0, 0)),
                 {},
                 std::nullopt};
    if (!request.warped.empty()) {
        p.out = load_plot_stream(request.warped, request.stream, kMaxPlotFrames,
                                 reduction(request, 1, p.in.total_seconds()));
        if (p.out->motion != p.in.motion)
            throw av::Error(request.warped + ": WARPED must be the same kind of stream as IN");
        if (p.in.motion && p.out->curves.track.channel_count() != p.in.curves.track.channel_count())
            throw av::Error(request.warped + ": WARPED has other channels than IN (" +
                            std::to_string(p.out->curves.track.channel_count()) + " curves, not " +
                            std::to_string(p.in.curves.track.channel_count()) + ")");
        match_excerpts(p.in, *p.out);
    }
    note_excerpt(request.input, p.in, request.what);
    if (p.out) note_excerpt(request.warped, *p.out, request.what);
    // The audio image was made as it was read, over its own sections.
    if (p.in.motion || request.what != "tf") p.windows = analyse_plot_stream(p.in, request.window);
    return p;
}

int run_plot(const PlotRequest& request) {
    // A bad output path fails before the drawing, not after it; PNG bytes in a .jpg would
    // mislead every viewer that trusts the name.
    if (av::lowercase_extension(request.png) != "png")
        throw av::Error(request.png + ": the picture is a PNG: name it .png");
    if ((request.what == "beats") != !request.music.empty())
        throw av::Error(request.music.empty() ? "--what beats needs the music: --soundtrack MUSIC"
                                              : "--soundtrack is for --what beats");
    av::declare_files({request.input, request.warped, request.music}, {request.png});
    const PlotInputs inputs = load_inputs(request);
    // Drawn by the media plugin (cairo), which only `plot` and `preview` load.
    av::PlotPicture picture;
    picture.width = request.size.width;
    picture.height = request.size.height;
    kPlots.at(request.what)(request, inputs, picture);
    av::media_plugin().save_plot_png(request.png, picture);
    if (!quiet())
        std::printf("%s: %dx%d, %s of %s%s\n", request.png.c_str(), picture.width, picture.height,
                    request.what.c_str(), request.input.c_str(),
                    inputs.out ? (" and " + request.warped).c_str() : "");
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
    cmd->add_option("--what", req->what, "curves (default), cycle, tf or beats")
        ->check(CLI::IsMember(kPlots));
    cmd->add_option("--size", req->size, "picture size WxH (default 1200x700)")
        ->type_name("WxH")
        ->check(pixel_size_in({200, 150}, {8000, 8000}));
    cmd->add_option("--from", req->from, "curves: first second of IN shown")->type_name("S");
    cmd->add_option("--to", req->to, "curves: last second of IN shown")->type_name("S");
    cmd->add_option("--window", req->window, "fixed window (frames) instead of the adaptive/cycle one")
        ->type_name("N");
    cmd->add_option("--soundtrack", req->music, "beats: the music whose beats are drawn")->type_name("MUSIC");
    cmd->add_option("--stream", req->stream, "audio: stream N of the container")->type_name("N");
    return [req]() { return run_plot(*req); };
}

}  // namespace tfwarp
