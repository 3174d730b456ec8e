#include "draw/film_picture.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>

#include "media/picture_window.hpp"
#include "media/video_frames.hpp"

namespace av {
namespace {

struct SurfaceDeleter {
    void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
using Surface = std::unique_ptr<cairo_surface_t, SurfaceDeleter>;

// Players turn a picture by whole quarter turns; so does the preview (an odd angle is rounded).
int clockwise_quarter_turns(double rotation_ccw_degrees) {
    const long turns = std::lround(-rotation_ccw_degrees / 90.0);
    return static_cast<int>(((turns % 4) + 4) % 4);
}

// The picture's size on screen (aspect and rotation applied) fitted into the panel.
struct Fit {
    int screen_width = 1, screen_height = 1;  // as drawn, upright
    int stored_width = 1, stored_height = 1;  // the scaled picture before it is turned
};

Fit fit_picture(int width, int height, double sample_aspect, int quarter_turns, const PanelRect& panel) {
    double w = width * sample_aspect, h = height;
    if (quarter_turns % 2) std::swap(w, h);
    const double scale = std::min(panel.width / w, panel.height / h);
    Fit f;
    f.screen_width = std::max(1, static_cast<int>(std::lround(w * scale)));
    f.screen_height = std::max(1, static_cast<int>(std::lround(h * scale)));
    f.stored_width = quarter_turns % 2 ? f.screen_height : f.screen_width;
    f.stored_height = quarter_turns % 2 ? f.screen_width : f.screen_height;
    return f;
}

}  // namespace

struct FilmPicture::Impl {
    std::string path;
    ff::VideoFrames frames;
    ff::PictureWindow window;
    int quarter_turns = 0;
    double sample_aspect = 1.0;
    ff::Sws sws;
    Surface surface;
    Fit fit;
    long long drawn_serial = -1;  // the picture now in `surface`

    Impl(const std::string& p, const FilmVideo& v)
        : path(p), frames(p, v.stream), window(frames), quarter_turns(clockwise_quarter_turns(v.rotation)) {
        const AVRational sar = frames.stream()->codecpar->sample_aspect_ratio;
        if (sar.num > 0 && sar.den > 0) sample_aspect = av_q2d(sar);
    }

    void make_surface(const Fit& f) {
        surface.reset(cairo_image_surface_create(CAIRO_FORMAT_RGB24, f.stored_width, f.stored_height));
        if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS)
            throw Error(path + ": cannot make a surface for the picture");
        fit = f;
        drawn_serial = -1;
    }

    // The current picture scaled into the surface: yuv420p to cairo's native-endian xRGB words.
    void convert() {
        const AVFrame* src = window.a().frame.get();
        sws.reset(sws_getCachedContext(sws.release(), src->width, src->height, AV_PIX_FMT_YUV420P,
                                       fit.stored_width, fit.stored_height, AV_PIX_FMT_RGB32, SWS_BICUBIC,
                                       nullptr, nullptr, nullptr));
        if (!sws) throw Error(path + ": cannot scale the picture");
        cairo_surface_flush(surface.get());
        uint8_t* dst[4] = {cairo_image_surface_get_data(surface.get()), nullptr, nullptr, nullptr};
        int dst_stride[4] = {cairo_image_surface_get_stride(surface.get()), 0, 0, 0};
        sws_scale(sws.get(), src->data, src->linesize, 0, src->height, dst, dst_stride);
        cairo_surface_mark_dirty(surface.get());
        drawn_serial = window.serial();
    }
};

FilmPicture::FilmPicture(const std::string& path, const FilmVideo& video)
    : impl_(std::make_unique<Impl>(path, video)) {}

FilmPicture::~FilmPicture() = default;

void FilmPicture::draw(Canvas& canvas, const PanelRect& panel, double seconds) {
    Impl& m = *impl_;
    // A preview frame at exactly a film frame's time shows that frame, whatever the rounding.
    m.window.advance_to(seconds + 1e-6);
    if (panel.width < 1 || panel.height < 1) return;
    const Fit f = fit_picture(m.frames.width(), m.frames.height(), m.sample_aspect, m.quarter_turns, panel);
    if (!m.surface || f.stored_width != m.fit.stored_width || f.stored_height != m.fit.stored_height)
        m.make_surface(f);
    if (m.drawn_serial != m.window.serial()) m.convert();

    // Corners on whole pixels, so quarter turns move pixels without resampling them.
    const double x0 = std::round(panel.x + (panel.width - f.screen_width) / 2);
    const double y0 = std::round(panel.y + (panel.height - f.screen_height) / 2);
    cairo_t* cr = canvas.context();
    cairo_save(cr);
    cairo_translate(cr, x0 + f.screen_width / 2.0, y0 + f.screen_height / 2.0);
    cairo_rotate(cr, m.quarter_turns * M_PI / 2);  // clockwise on screen: y points down
    cairo_translate(cr, -f.stored_width / 2.0, -f.stored_height / 2.0);
    cairo_set_source_surface(cr, m.surface.get(), 0, 0);
    cairo_rectangle(cr, 0, 0, f.stored_width, f.stored_height);
    cairo_fill(cr);
    cairo_restore(cr);
}

}  // namespace av
