#include "av/preview.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "av/canvas.hpp"
#include "av/error.hpp"
#include "av/film.hpp"
#include "av/skeleton_renderer.hpp"
#include "draw/curve_panel.hpp"
#include "draw/film_picture.hpp"
#include "warp/channel_mix.hpp"
#include "warp/column_envelope.hpp"

namespace av {
namespace {

const Rgba kBackground{0.07, 0.08, 0.10, 1};
const Rgba kPanel{0.11, 0.12, 0.15, 1};
const Rgba kText{0.86, 0.88, 0.92, 1};
const Rgba kDim{0.55, 0.58, 0.64, 1};
const Rgba kAccent{1.0, 0.83, 0.3, 1};

double nice_step(double x) {
    if (!(x > 0)) return 1.0;
    const double p = std::pow(10.0, std::floor(std::log10(x)));
    const double m = x / p;
    return (m < 1.5 ? 1.0 : m < 3.5 ? 2.0 : m < 7.5 ? 5.0 : 10.0) * p;
}

void set_colour(cairo_t* cr, const Rgba& c) { cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a); }

void text(cairo_t* cr, double x, double y, const std::string& s, double size, const Rgba& c,
          double align = 0.0) {
    cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, size);
    cairo_text_extents_t e;
    cairo_text_extents(cr, s.c_str(), &e);
    set_colour(cr, c);
    cairo_move_to(cr, x - align * e.x_advance, y);
    cairo_show_text(cr, s.c_str());
}

std::string seconds_text(double s, int decimals) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f s", decimals, s);
    return buf;
}

// Frames read from a track at a time.
constexpr std::size_t kAudioBlockFrames = 1 << 16;

// Per pixel column of the strip: the lowest and highest sample of the mono mix.
struct Envelope {
    std::vector<float> lo, hi;
    float peak = 0;
};

// One pass over the track, its mono mix reduced as it is read.
Envelope envelope(PreviewAudio& audio, int columns, double seconds_per_column) {
    warp::ColumnRanges ranges;
    for (int c = 0; c < columns; ++c) {
        ranges.begin.push_back(static_cast<std::size_t>(std::llround(c * seconds_per_column * audio.rate())));
        ranges.end.push_back(
            static_cast<std::size_t>(std::llround((c + 1) * seconds_per_column * audio.rate())));
    }
    warp::ColumnEnvelope reduced(std::move(ranges), true);
    const std::unique_ptr<warp::AudioSource> pass = audio.open_pass();
    std::vector<std::vector<float>> block(audio.channels(), std::vector<float>(kAudioBlockFrames));
    std::vector<float*> planar;
    for (auto& b : block) planar.push_back(b.data());
    std::vector<float> mono;
    while (const std::size_t n = pass->read(planar.data(), kAudioBlockFrames)) {
        mono.clear();
        warp::append_mono_mix(mono, planar.data(), planar.size(), n);
        reduced.add(mono.data(), n);
    }
    Envelope e{reduced.low(), reduced.high(), 0.0f};
    for (std::size_t c = 0; c < e.lo.size(); ++c) e.peak = std::max(e.peak, std::max(e.hi[c], -e.lo[c]));
    return e;
}

struct Layout {
    PanelRect left, right;  // right unused without a side by side
    PanelRect film;         // unused without a film
    PanelRect wave, guide;  // guide unused without a guide
    PanelRect ruler;
    double font = 12;
};

void draw_waveform(cairo_t* cr, const Layout& L, const PanelRect& w, const Envelope& env, double t,
                   double total, const std::string& label) {
    cairo_save(cr);
    set_colour(cr, kPanel);
    cairo_rectangle(cr, w.x, w.y, w.width, w.height);
    cairo_fill(cr);
    const double mid = w.y + w.height / 2, half = w.height * 0.42;
    const float gain = env.peak > 0 ? 1.0f / env.peak : 1.0f;
    const double play_x = w.x + w.width * (total > 0 ? t / total : 0);
    cairo_set_line_width(cr, 1.0);
    for (std::size_t c = 0; c < env.lo.size(); ++c) {
        const double x = w.x + static_cast<double>(c) + 0.5;
        if (x <= play_x)
            cairo_set_source_rgba(cr, 0.45, 0.85, 0.6, 1);
        else
            cairo_set_source_rgba(cr, 0.3, 0.5, 0.4, 1);
        cairo_move_to(cr, x, mid - env.hi[c] * gain * half - 0.5);
        cairo_line_to(cr, x, mid - env.lo[c] * gain * half + 0.5);
        cairo_stroke(cr);
    }
    set_colour(cr, kAccent);
    cairo_set_line_width(cr, 2.0);
    cairo_move_to(cr, play_x, w.y);
    cairo_line_to(cr, play_x, w.y + w.height);
    cairo_stroke(cr);
    text(cr, w.x + 8, w.y + L.font * 1.3, label, L.font, kDim);
    cairo_restore(cr);
}

void draw_ruler(cairo_t* cr, const Layout& L, double t, double total, int64_t frame, int64_t frames) {
    const PanelRect& r = L.ruler;
    cairo_save(cr);
    const double x0 = r.x, x1 = r.x + r.width, y = r.y + 2;
    const double step = nice_step(total / 8.0);
    const double minor = step / 5.0;
    set_colour(cr, kDim);
    cairo_set_line_width(cr, 1.0);
    for (int k = 0; k * minor <= total + 1e-9; ++k) {
        const double x = x0 + (x1 - x0) * (k * minor / total);
        const bool major = k % 5 == 0;
        cairo_move_to(cr, std::round(x) + 0.5, y);
        cairo_line_to(cr, std::round(x) + 0.5, y + (major ? r.height * 0.35 : r.height * 0.18));
    }
    cairo_stroke(cr);
    const int decimals = step >= 1 ? 0 : step >= 0.1 ? 1 : 2;
    for (int k = 0; k * step <= total + 1e-9; ++k) {
        const double x = x0 + (x1 - x0) * (k * step / total);
        const double align = k == 0 ? 0.0 : (x > x1 - 3 * L.font ? 1.0 : 0.5);
        text(cr, x + (k == 0 ? 2 : 0), y + r.height * 0.35 + L.font, seconds_text(k * step, decimals),
             L.font * 0.85, kDim, align);
    }
    // Cursor and the exact time and frame.
    const double cx = x0 + (x1 - x0) * (total > 0 ? t / total : 0);
    set_colour(cr, kAccent);
    cairo_move_to(cr, cx, y);
    cairo_line_to(cr, cx - 5, y + 9);
    cairo_line_to(cr, cx + 5, y + 9);
    cairo_close_path(cr);
    cairo_fill(cr);
    cairo_restore(cr);
    char buf[96];
    std::snprintf(buf, sizeof buf, "%.3f / %.3f s   frame %lld / %lld", t, total,
                  static_cast<long long>(frame), static_cast<long long>(frames));
    // Over the film's label strip when there is a film: a side panel may be too narrow for it.
    const PanelRect& top = L.film.width > 0 ? L.film : L.left.width > 0 ? L.left : L.wave;
    const double right_edge =
        L.film.width == 0 && L.right.width > 0 ? L.right.x + L.right.width : top.x + top.width;
    text(cr, right_edge - 8, top.y + L.font * 1.4, buf, L.font * 0.9, kText, 1.0);
}

}  // namespace

Rational rational_frame_rate(double fps) {
    if (!(fps > 0) || !std::isfinite(fps)) return Rational{30, 1};
    const double whole = std::round(fps);
    if (std::abs(fps - whole) < 0.01 && whole >= 1) return Rational{static_cast<int>(whole), 1};
    const double ntsc = std::round(fps * 1.001);
    if (std::abs(fps * 1.001 - ntsc) < 0.01) return Rational{static_cast<int>(ntsc) * 1000, 1001};
    return Rational{static_cast<int>(std::llround(fps * 1000)), 1000};
}

namespace {

void check_preview(const PreviewInput& in, const PreviewParams& p) {
    if (!in.motion && !in.audio && !in.curves && in.film.empty())
        throw Error(p.path + ": nothing to draw: give a film, a motion, an audio track or several");
    if (in.original && !in.motion)
        throw Error(p.path + ": a side by side needs the motion beside the original");
    if (in.motion && in.curves) throw Error(p.path + ": draw a skeleton or a CSV track, not both");
    if (p.width < kPreviewMinWidth || p.height < kPreviewMinHeight || p.width > kPreviewMaxWidth ||
        p.height > kPreviewMaxHeight)
        throw Error(p.path + ": size " + std::to_string(p.width) + "x" + std::to_string(p.height) +
                    " is outside " + std::to_string(kPreviewMinWidth) + "x" +
                    std::to_string(kPreviewMinHeight) + " .. " + std::to_string(kPreviewMaxWidth) + "x" +
                    std::to_string(kPreviewMaxHeight));
    if (in.audio && (in.audio->frames() == 0 || !(in.audio->rate() > 0)))
        throw Error(p.path + ": the audio has no samples");
    if (in.guide && (in.guide->frames() == 0 || !(in.guide->rate() > 0)))
        throw Error(p.path + ": the guide has no samples");
    if (in.curves && (in.curves->frames() == 0 || !(in.curves->rate > 0)))
        throw Error(p.path + ": the CSV track has no frames");
}

// The video's frame rate and length: as long as the longest input.
struct VideoClock {
    Rational fps;
    double rate = 0;  // fps as a number
    int64_t frames = 0;
    double total = 0;  // seconds
};

// What sets the clock: the rate of the input that leads (film, motion, CSV track) and how
// long every input lasts.
struct ClockSources {
    Rational rate{30, 1};
    std::vector<double> seconds;
};

VideoClock video_clock(const PreviewParams& p, const ClockSources& sources) {
    VideoClock c;
    c.fps = p.fps.num > 0 && p.fps.den > 0 ? p.fps : sources.rate;
    c.rate = static_cast<double>(c.fps.num) / c.fps.den;
    for (double seconds : sources.seconds)
        c.frames = std::max(c.frames, static_cast<int64_t>(std::ceil(seconds * c.rate - 1e-6)));
    c.frames = std::max<int64_t>(c.frames, 1);
    c.total = static_cast<double>(c.frames) / c.rate;
    return c;
}

// Top row: the film, then the skeletons or the CSV track beside it; under them the audio's and
// the guide's waveforms; the ruler at the bottom.
Layout make_layout(int W, int H, const PreviewInput& in) {
    Layout L;
    const bool film = !in.film.empty(), side = in.motion || in.curves, top = film || side;
    const int strips = (in.audio ? 1 : 0) + (in.guide ? 1 : 0);
    L.font = std::max(11.0, H / 36.0);
    const double ruler_h = std::round(std::max(34.0, 0.08 * H));
    const double margin = std::round(std::max(6.0, W / 120.0));
    const double waves_h = strips == 0 ? 0.0
                           : top       ? std::round((strips == 1 ? 0.2 : 0.3) * H)
                                       : H - ruler_h - 2 * margin;
    const double panel_h = H - ruler_h - waves_h - (strips > 0 && top ? 3 : 2) * margin;
    L.ruler = PanelRect{margin, H - ruler_h, W - 2 * margin, ruler_h};
    const double waves_y = top ? margin * 2 + panel_h : margin;
    if (strips == 1) (in.audio ? L.wave : L.guide) = PanelRect{margin, waves_y, W - 2 * margin, waves_h};
    if (strips == 2) {
        const double h = std::round((waves_h - margin) / 2);
        L.wave = PanelRect{margin, waves_y, W - 2 * margin, h};
        L.guide = PanelRect{margin, waves_y + h + margin, W - 2 * margin, waves_h - margin - h};
    }
    double x = margin, width = W - 2 * margin;
    if (film) {
        const double film_w = side ? std::round((W - 3 * margin) * 0.62) : width;
        L.film = PanelRect{margin, margin, film_w, panel_h};
        x += film_w + margin;
        width -= film_w + margin;
    }
    if (in.original) {
        const double w = (width - margin) / 2;
        L.left = PanelRect{x, margin, w, panel_h};
        L.right = PanelRect{x + w + margin, margin, w, panel_h};
    } else if (side || !film) {
        L.left = PanelRect{x, margin, width, panel_h};
    }
    return L;
}

// What every frame draws: the film, the skeletons with their framing or the CSV track, the
// waveforms and the layout.
struct Scene {
    const PreviewInput* in = nullptr;
    std::unique_ptr<SkeletonView> motion, original;
    SkeletonFraming frame_motion, frame_original;
    std::unique_ptr<CurvePanel> curves;
    FilmVideo film_video;
    std::unique_ptr<FilmPicture> film;
    Layout layout;
    Envelope envelope, guide_envelope;
};

// One scale for both panels, so what the warp did is what differs between them.
void frame_skeletons(Scene& scene) {
    if (scene.motion) scene.frame_motion = scene.motion->framing();
    if (scene.original) {
        scene.frame_original = scene.original->framing();
        scene.frame_motion.body_size = scene.frame_original.body_size =
            std::max(scene.frame_motion.body_size, scene.frame_original.body_size);
        scene.frame_motion.view_azimuth = scene.frame_original.view_azimuth;
    }
}

ClockSources clock_sources(const Scene& scene) {
    ClockSources s;
    const PreviewInput& in = *scene.in;
    if (scene.film) {
        const FilmVideo& v = scene.film_video;
        s.rate = v.fps.num > 0 && v.fps.den > 0
                     ? rational_frame_rate(static_cast<double>(v.fps.num) / v.fps.den)
                     : Rational{30, 1};
        s.seconds.push_back(v.seconds);
    } else if (scene.motion) {
        s.rate = rational_frame_rate(1.0 / scene.motion->frame_time());
    } else if (scene.curves) {
        s.rate = rational_frame_rate(scene.curves->rate());
    }
    for (const SkeletonView* v : {scene.motion.get(), scene.original.get()})
        if (v) s.seconds.push_back(v->frames() * v->frame_time());
    if (scene.curves) s.seconds.push_back(scene.curves->seconds());
    for (const PreviewAudio* a : {in.audio, in.guide})
        if (a) s.seconds.push_back(a->seconds());
    return s;
}

// The film's picture under a strip for its label (and the time, drawn with the ruler).
void draw_film(Canvas& canvas, const Scene& scene, double t) {
    const Layout& L = scene.layout;
    const PanelRect& f = L.film;
    canvas.fill_rect(f.x, f.y, f.width, f.height, kPanel);
    const double strip = std::round(L.font * 2), inset = 4;
    scene.film->draw(canvas,
                     PanelRect{f.x + inset, f.y + strip, f.width - 2 * inset, f.height - strip - inset}, t);
    text(canvas.context(), f.x + 8, f.y + L.font * 1.4, scene.in->film_label, L.font, kText);
}

void draw_frame(Canvas& canvas, const Scene& scene, const VideoClock& clock, int64_t k) {
    const double t = static_cast<double>(k) / clock.rate;
    const Layout& L = scene.layout;
    cairo_t* cr = canvas.context();
    canvas.clear(kBackground);
    auto motion_frame = [&](const SkeletonView& v) {
        return static_cast<std::size_t>(std::max<long long>(0, std::llround(t / v.frame_time())));
    };
    if (scene.original) {
        canvas.fill_rect(L.left.x, L.left.y, L.left.width, L.left.height, kPanel);
        scene.original->draw(canvas, L.left, motion_frame(*scene.original), scene.frame_original,
                             Rgba{0.8, 0.8, 0.82, 1});
        text(cr, L.left.x + 8, L.left.y + L.font * 1.4, scene.in->original_label, L.font, kText);
    }
    if (scene.motion) {
        const PanelRect& r = scene.original ? L.right : L.left;
        canvas.fill_rect(r.x, r.y, r.width, r.height, kPanel);
        scene.motion->draw(canvas, r, motion_frame(*scene.motion), scene.frame_motion,
                           Rgba{0.95, 0.95, 0.97, 1});
        text(cr, r.x + 8, r.y + L.font * 1.4, scene.in->motion_label, L.font, kText);
    }
    if (scene.curves) {
        scene.curves->draw(canvas, L.left, std::round(L.font * 2), L.font, t);
        text(cr, L.left.x + 8, L.left.y + L.font * 1.4, scene.in->curves_label, L.font, kText);
    }
    if (scene.film) draw_film(canvas, scene, t);
    if (scene.in->audio) draw_waveform(cr, L, L.wave, scene.envelope, t, clock.total, scene.in->audio_label);
    if (scene.in->guide)
        draw_waveform(cr, L, L.guide, scene.guide_envelope, t, clock.total, scene.in->guide_label);
    draw_ruler(cr, L, t, clock.total, k, clock.frames);
}

// The audio written as the video goes: up to the end of frame k after it (sample n plays at
// n / rate, as frame k at k / fps), read from one pass block by block; mono or stereo as given,
// more channels mixed to mono.
class AudioFeed {
public:
    explicit AudioFeed(PreviewAudio& audio)
        : audio_(audio),
          pass_(audio.open_pass()),
          block_(audio.channels(), std::vector<float>(kAudioBlockFrames)) {
        for (auto& b : block_) planar_.push_back(b.data());
    }
    static int channels_written(const PreviewAudio& audio) {
        return audio.channels() <= 2 ? static_cast<int>(audio.channels()) : 1;
    }
    void write_until_frame_end(Mp4Writer& writer, int64_t k, double fps) {
        const auto until = std::min<std::size_t>(
            audio_.frames(), static_cast<std::size_t>(std::llround((k + 1) * audio_.rate() / fps)));
        while (done_ < until) {
            const std::size_t n = pass_->read(planar_.data(), std::min(kAudioBlockFrames, until - done_));
            if (n == 0)
                throw Error("the audio ended before its length (" + std::to_string(audio_.frames()) +
                            " frames)");
            if (planar_.size() <= 2) {
                writer.write_audio(planar_.data(), static_cast<int>(n));
            } else {
                mono_.clear();
                warp::append_mono_mix(mono_, planar_.data(), planar_.size(), n);
                const float* one = mono_.data();
                writer.write_audio(&one, static_cast<int>(n));
            }
            done_ += n;
        }
    }

private:
    PreviewAudio& audio_;
    std::unique_ptr<warp::AudioSource> pass_;
    std::vector<std::vector<float>> block_;
    std::vector<float*> planar_;
    std::vector<float> mono_;
    std::size_t done_ = 0;
};

}  // namespace

PreviewResult render_preview(const PreviewInput& in, const PreviewParams& p) {
    check_preview(in, p);
    Scene scene;
    scene.in = &in;
    if (in.motion) scene.motion = std::make_unique<SkeletonView>(*in.motion);
    if (in.original) scene.original = std::make_unique<SkeletonView>(*in.original);
    if (in.curves) scene.curves = std::make_unique<CurvePanel>(*in.curves);
    if (!in.film.empty()) {
        scene.film_video = probe_film_video(in.film, in.film_stream);
        scene.film = std::make_unique<FilmPicture>(in.film, scene.film_video);
    }
    const VideoClock clock = video_clock(p, clock_sources(scene));

    Mp4WriterParams wp;
    wp.path = p.path;
    wp.width = p.width;
    wp.height = p.height;
    wp.fps = clock.fps;
    wp.video_codec = p.video_codec;
    if (in.audio) {
        wp.audio_rate = static_cast<int>(std::lround(in.audio->rate()));
        wp.audio_channels = AudioFeed::channels_written(*in.audio);
    }
    Mp4Writer writer(wp);
    const int W = writer.width(), H = writer.height();
    Canvas canvas(W, H);
    scene.layout = make_layout(W, H, in);
    frame_skeletons(scene);
    if (in.audio)
        scene.envelope = envelope(*in.audio, static_cast<int>(scene.layout.wave.width),
                                  clock.total / scene.layout.wave.width);
    if (in.guide)
        scene.guide_envelope = envelope(*in.guide, static_cast<int>(scene.layout.guide.width),
                                        clock.total / scene.layout.guide.width);

    std::optional<AudioFeed> feed;
    if (in.audio) feed.emplace(*in.audio);
    for (int64_t k = 0; k < clock.frames; ++k) {
        draw_frame(canvas, scene, clock, k);
        writer.write_video_frame(canvas.rgba(), canvas.rgba_stride());
        if (feed) feed->write_until_frame_end(writer, k, clock.rate);
        if (p.progress) p.progress(k + 1, clock.frames);
    }
    writer.finish();

    PreviewResult res;
    res.video_frames = clock.frames;
    res.fps = clock.fps;
    res.width = W;
    res.height = H;
    res.seconds = clock.total;
    return res;
}

}  // namespace av
