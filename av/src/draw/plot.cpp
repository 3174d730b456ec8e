#include "av/plot.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace av {
namespace {

const Rgba kInk{0.12, 0.12, 0.14, 1};
const Rgba kGrey{0.45, 0.45, 0.5, 1};
const Rgba kGrid{0.88, 0.89, 0.91, 1};
const Rgba kStrong{0.85, 0.2, 0.15, 1};

void colour(cairo_t* cr, const Rgba& c) { cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a); }

double text_width(cairo_t* cr, const std::string& s, double size) {
    cairo_set_font_size(cr, size);
    cairo_text_extents_t e;
    cairo_text_extents(cr, s.c_str(), &e);
    return e.x_advance;
}

// align 0 left, 0.5 centre, 1 right of x; baseline at y.
void text(cairo_t* cr, double x, double y, const std::string& s, double size, const Rgba& c, double align = 0,
          bool bold = false) {
    cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                           bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
    const double w = text_width(cr, s, size);
    colour(cr, c);
    cairo_move_to(cr, x - align * w, y);
    cairo_show_text(cr, s.c_str());
}

void vertical_text(cairo_t* cr, double x, double y, const std::string& s, double size, const Rgba& c) {
    cairo_save(cr);
    cairo_translate(cr, x, y);
    cairo_rotate(cr, -M_PI / 2);
    text(cr, 0, 0, s, size, c, 0.5);
    cairo_restore(cr);
}

double nice_step(double x) {
    if (!(x > 0)) return 1.0;
    const double p = std::pow(10.0, std::floor(std::log10(x)));
    const double m = x / p;
    return (m < 1.5 ? 1.0 : m < 3.5 ? 2.0 : m < 7.5 ? 5.0 : 10.0) * p;
}

std::string tick_text(double v, double step) {
    char buf[64];
    const int decimals = step >= 1 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
    std::snprintf(buf, sizeof buf, "%.*f", std::min(decimals, 6), std::abs(v) < step * 1e-6 ? 0.0 : v);
    return buf;
}

struct Axes {
    double left, top, width, height;  // plotting rectangle (pixels)
    double x0, x1, y0, y1;            // data ranges
    double px(double x) const { return left + (x - x0) / (x1 - x0) * width; }
    double py(double y) const { return top + height - (y - y0) / (y1 - y0) * height; }
};

double font_size(const PanelRect& area) { return plot_font_size(area); }

// Frame, grid, ticks and labels; returns the plotting rectangle.
Axes draw_axes(cairo_t* cr, const PanelRect& area, double x0, double x1, double y0, double y1,
               const std::string& title, const std::string& note, const std::string& x_label,
               const std::string& y_label) {
    const double fs = font_size(area);
    Axes a;
    a.left = area.x + fs * 5.2;
    a.top = area.y + fs * (note.empty() ? 2.0 : 3.2);
    a.width = area.width - fs * 5.2 - fs * 1.2;
    a.height = area.height - (a.top - area.y) - fs * 3.4;
    a.x0 = x0;
    a.x1 = x1 > x0 ? x1 : x0 + 1;
    a.y0 = y0;
    a.y1 = y1 > y0 ? y1 : y0 + 1;
    text(cr, area.x + fs * 0.5, area.y + fs * 1.3, title, fs * 1.05, kInk, 0, true);
    if (!note.empty()) text(cr, area.x + fs * 0.5, area.y + fs * 2.5, note, fs * 0.85, kGrey);

    cairo_set_line_width(cr, 1.0);
    const double xs = nice_step((a.x1 - a.x0) / std::max(2.0, a.width / (fs * 6))),
                 ys = nice_step((a.y1 - a.y0) / std::max(2.0, a.height / (fs * 3)));
    for (double x = std::ceil(a.x0 / xs) * xs; x <= a.x1 + xs * 1e-6; x += xs) {
        const double X = std::round(a.px(x)) + 0.5;
        colour(cr, kGrid);
        cairo_move_to(cr, X, a.top);
        cairo_line_to(cr, X, a.top + a.height);
        cairo_stroke(cr);
        text(cr, X, a.top + a.height + fs * 1.2, tick_text(x, xs), fs * 0.85, kInk, 0.5);
    }
    for (double y = std::ceil(a.y0 / ys) * ys; y <= a.y1 + ys * 1e-6; y += ys) {
        const double Y = std::round(a.py(y)) + 0.5;
        colour(cr, kGrid);
        cairo_move_to(cr, a.left, Y);
        cairo_line_to(cr, a.left + a.width, Y);
        cairo_stroke(cr);
        text(cr, a.left - fs * 0.4, Y + fs * 0.3, tick_text(y, ys), fs * 0.85, kInk, 1.0);
    }
    colour(cr, kGrey);
    cairo_rectangle(cr, a.left + 0.5, a.top + 0.5, a.width, a.height);
    cairo_stroke(cr);
    text(cr, a.left + a.width / 2, a.top + a.height + fs * 2.6, x_label, fs * 0.9, kInk, 0.5);
    vertical_text(cr, area.x + fs * 1.0, a.top + a.height / 2, y_label, fs * 0.9, kInk);
    return a;
}

// Inferno-like: black, purple, orange, pale yellow.
Rgba heat(double v) {
    v = std::clamp(v, 0.0, 1.0);
    static const double k[5][3] = {
        {0.0, 0.0, 0.02}, {0.34, 0.06, 0.43}, {0.73, 0.21, 0.33}, {0.98, 0.55, 0.04}, {0.99, 1.0, 0.64}};
    const double s = v * 4;
    const int i = std::min(3, static_cast<int>(s));
    const double f = s - i;
    return Rgba{k[i][0] + f * (k[i + 1][0] - k[i][0]), k[i][1] + f * (k[i + 1][1] - k[i][1]),
                k[i][2] + f * (k[i + 1][2] - k[i][2]), 1};
}

}  // namespace

namespace {

// The x range shown and the y range of what lies in it.
struct DataRange {
    double x0, x1, y0, y1;
};

DataRange data_range(const LinePlot& p) {
    double x0 = p.x_from, x1 = p.x_to;
    if (!(x1 > x0)) {
        x0 = std::numeric_limits<double>::max();
        x1 = std::numeric_limits<double>::lowest();
        for (const auto& s : p.series) {
            if (s.values.empty()) continue;
            x0 = std::min(x0, s.x0);
            x1 = std::max(x1, s.x0 + s.dx * static_cast<double>(s.values.size() - 1));
        }
        if (!(x1 > x0)) x0 = 0, x1 = 1;
    }
    double y0 = std::numeric_limits<double>::max(), y1 = std::numeric_limits<double>::lowest();
    for (const auto& s : p.series)
        for (std::size_t c = 0; c < s.low.size(); ++c)
            if (s.filled[c]) {
                y0 = std::min(y0, static_cast<double>(s.low[c]));
                y1 = std::max(y1, static_cast<double>(s.high[c]));
            }
    for (const auto& s : p.series)
        for (std::size_t i = 0; i < s.values.size(); ++i) {
            const double x = s.x0 + s.dx * static_cast<double>(i);
            if (x < x0 || x > x1) continue;
            y0 = std::min(y0, static_cast<double>(s.values[i]));
            y1 = std::max(y1, static_cast<double>(s.values[i]));
        }
    if (!(y1 > y0)) {
        y0 = (y0 < y1 + 1 ? y0 : 0) - 1;
        y1 = y0 + 2;
    }
    if (p.envelope) {  // symmetric about 0
        const double m = std::max(std::abs(y0), std::abs(y1));
        y0 = -m, y1 = m;
    }
    return DataRange{x0, x1, y0, y1};
}

// The shaded range and the window boundaries, dashed (only where they can be told apart).
void draw_shade_and_marks(cairo_t* cr, const Axes& a, const LinePlot& p, double x0, double x1) {
    if (p.shade_to > p.shade_from) {
        cairo_set_source_rgba(cr, 0.2, 0.6, 0.3, 0.1);
        cairo_rectangle(cr, a.px(p.shade_from), a.top, a.px(p.shade_to) - a.px(p.shade_from), a.height);
        cairo_fill(cr);
    }
    const double dash[] = {3.0, 3.0};
    cairo_set_dash(cr, dash, 2, 0);
    cairo_set_line_width(cr, 1.0);
    cairo_set_source_rgba(cr, 0.35, 0.35, 0.4, 0.55);
    for (double m : p.marks) {
        if (m < x0 || m > x1) continue;
        const double X = std::round(a.px(m)) + 0.5;
        cairo_move_to(cr, X, a.top);
        cairo_line_to(cr, X, a.top + a.height);
    }
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0);
}

// Audio: the lowest and highest sample under each pixel column, reduced here from the samples
// or by the caller as they were read.
void draw_envelope(cairo_t* cr, const Axes& a, const PlotSeries& s, double x0, double x1) {
    cairo_set_line_width(cr, 1.0);
    const int columns = static_cast<int>(a.width);
    const bool reduced = !s.low.empty();
    for (int c = 0; c < columns; ++c) {
        float lo, hi;
        if (reduced) {
            if (static_cast<std::size_t>(c) >= s.low.size() || !s.filled[static_cast<std::size_t>(c)])
                continue;
            lo = s.low[static_cast<std::size_t>(c)], hi = s.high[static_cast<std::size_t>(c)];
        } else {
            const SampleSpan span = envelope_column_span(c, a.width, x0, x1, s.x0, s.dx);
            const long ia = span.begin, ib = std::min(static_cast<long>(s.values.size()), span.end);
            if (ia >= ib) continue;
            const auto [l, h] = std::minmax_element(s.values.begin() + ia, s.values.begin() + ib);
            lo = *l, hi = *h;
        }
        const double X = a.left + c + 0.5;
        cairo_move_to(cr, X, a.py(hi) - 0.5);
        cairo_line_to(cr, X, a.py(lo) + 0.5);
    }
    cairo_stroke(cr);
}

void draw_line(cairo_t* cr, const Axes& a, const PlotSeries& s, double x0, double x1) {
    cairo_set_line_width(cr, 1.6);
    bool started = false;
    for (std::size_t i = 0; i < s.values.size(); ++i) {
        const double x = s.x0 + s.dx * static_cast<double>(i);
        if (x < x0 - s.dx || x > x1 + s.dx) continue;
        if (!started)
            cairo_move_to(cr, a.px(x), a.py(s.values[i]));
        else
            cairo_line_to(cr, a.px(x), a.py(s.values[i]));
        started = true;
    }
    cairo_stroke(cr);
}

void draw_strong_marks(cairo_t* cr, const Axes& a, const LinePlot& p, double x0, double x1) {
    colour(cr, kStrong);
    cairo_set_line_width(cr, 2.0);
    for (double m : p.strong_marks) {
        if (m < x0 || m > x1) continue;
        cairo_move_to(cr, a.px(m), a.top);
        cairo_line_to(cr, a.px(m), a.top + a.height);
    }
    cairo_stroke(cr);
}

// Top right inside the axes.
void draw_legend(cairo_t* cr, const Axes& a, const LinePlot& p, double fs) {
    std::vector<std::pair<std::string, Rgba>> legend;
    for (const auto& s : p.series)
        if (!s.name.empty()) legend.emplace_back(s.name, s.colour);
    if (!p.marks.empty()) legend.emplace_back("window boundaries", Rgba{0.35, 0.35, 0.4, 1});
    if (!p.strong_marks.empty() && !p.strong_label.empty()) legend.emplace_back(p.strong_label, kStrong);
    double wmax = 0;
    for (const auto& l : legend) wmax = std::max(wmax, text_width(cr, l.first, fs * 0.85));
    const double lx = a.left + a.width - wmax - fs * 3.2, ly = a.top + fs * 0.5;
    if (!legend.empty()) {
        cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
        cairo_rectangle(cr, lx - fs * 0.4, ly, wmax + fs * 3.2, fs * 1.3 * legend.size() + fs * 0.3);
        cairo_fill(cr);
    }
    for (std::size_t i = 0; i < legend.size(); ++i) {
        const double y = ly + fs * 1.3 * (i + 1) - fs * 0.1;
        colour(cr, legend[i].second);
        cairo_set_line_width(cr, 2.5);
        cairo_move_to(cr, lx, y - fs * 0.35);
        cairo_line_to(cr, lx + fs * 1.8, y - fs * 0.35);
        cairo_stroke(cr);
        text(cr, lx + fs * 2.3, y, legend[i].first, fs * 0.85, kInk);
    }
}

}  // namespace

void draw_line_plot(Canvas& canvas, const PanelRect& area, const LinePlot& p) {
    cairo_t* cr = canvas.context();
    cairo_save(cr);
    const DataRange d = data_range(p);
    const double pad = 0.06 * (d.y1 - d.y0);
    const Axes a =
        draw_axes(cr, area, d.x0, d.x1, d.y0 - pad, d.y1 + pad, p.title, p.note, p.x_label, p.y_label);
    cairo_rectangle(cr, a.left, a.top, a.width, a.height);
    cairo_clip(cr);
    draw_shade_and_marks(cr, a, p, d.x0, d.x1);
    for (const auto& s : p.series) {
        colour(cr, s.colour);
        if (p.envelope)
            draw_envelope(cr, a, s, d.x0, d.x1);
        else
            draw_line(cr, a, s, d.x0, d.x1);
    }
    draw_strong_marks(cr, a, p, d.x0, d.x1);
    cairo_reset_clip(cr);
    draw_legend(cr, a, p, font_size(area));
    cairo_restore(cr);
}

namespace {

// The magnitude shown at each pixel (row by row from the top) and the one shown brightest.
struct TfPixels {
    std::vector<double> magnitude;
    double reference = 1;
};

// Each pixel from the window under its centre and the coefficient nearest its frequency; the
// brightest is the largest coefficient of any window.
TfPixels tf_pixels_from_columns(const TfPlot& p, int W, int H, double fmax, double t1) {
    TfPixels px;
    px.magnitude.assign(static_cast<std::size_t>(W) * static_cast<std::size_t>(H), 0.0);
    double peak = 0;
    for (const auto& c : p.columns)
        for (double m : c.magnitude) peak = std::max(peak, std::abs(m));
    px.reference = peak > 0 ? peak : 1.0;
    if (p.columns.empty()) return px;
    std::size_t col = 0;
    for (int x = 0; x < W; ++x) {
        const double t = (x + 0.5) / W * t1;
        while (col + 1 < p.columns.size() && p.columns[col].t1 <= t) ++col;
        const auto& c = p.columns[col];
        const std::size_t L = c.magnitude.size();
        for (int y = 0; y < H; ++y) {
            const double f = (H - y - 0.5) / H * fmax;  // frequency of this row
            const double m = f / (p.rate / 2) * L - 0.5;
            const std::size_t mi =
                static_cast<std::size_t>(std::clamp(std::lround(m), 0L, static_cast<long>(L) - 1));
            px.magnitude[static_cast<std::size_t>(y) * W + x] = std::abs(c.magnitude[mi]);
        }
    }
    return px;
}

// An image reduced by the caller at tf_image_size's pixels (resampled to the nearest pixel if
// the panel came out otherwise); the brightest pixel is the reference.
TfPixels tf_pixels_from_image(const TfPlot& p, const PanelRect& area, int W, int H) {
    const ImageSize size = tf_image_size(area);
    TfPixels px;
    px.magnitude.resize(static_cast<std::size_t>(W) * static_cast<std::size_t>(H));
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const std::size_t sx = static_cast<std::size_t>(x) * size.width / W,
                              sy = static_cast<std::size_t>(y) * size.height / H;
            const std::size_t at = sy * size.width + sx;
            px.magnitude[static_cast<std::size_t>(y) * W + x] = at < p.image.size() ? p.image[at] : 0.0;
        }
    double peak = 0;
    for (float m : p.image) peak = std::max(peak, static_cast<double>(m));
    px.reference = peak > 0 ? peak : 1.0;
    return px;
}

}  // namespace

void draw_tf_plot(Canvas& canvas, const PanelRect& area, const TfPlot& p) {
    cairo_t* cr = canvas.context();
    cairo_save(cr);
    const double t1 = !p.image.empty() ? p.seconds : p.columns.empty() ? 1.0 : p.columns.back().t1;
    const double fmax = p.max_frequency > 0 ? p.max_frequency : p.rate / 2;
    const double fs = font_size(area);
    PanelRect inner = area;
    inner.width -= fs * 5.5;  // colour bar
    const Axes a =
        draw_axes(cr, inner, 0, t1, 0, fmax, p.title, "", "time (s)", "frequency (" + p.frequency_unit + ")");

    // Pixels straight into an image surface: one value per pixel, no resampling artefacts.
    const int W = std::max(1, static_cast<int>(a.width)), H = std::max(1, static_cast<int>(a.height));
    const TfPixels pixels =
        p.image.empty() ? tf_pixels_from_columns(p, W, H, fmax, t1) : tf_pixels_from_image(p, area, W, H);
    cairo_surface_t* img = cairo_image_surface_create(CAIRO_FORMAT_RGB24, W, H);
    unsigned char* data = cairo_image_surface_get_data(img);
    const int stride = cairo_image_surface_get_stride(img);
    cairo_surface_flush(img);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const double m = pixels.magnitude[static_cast<std::size_t>(y) * W + x];
            const bool shown = !p.columns.empty() || !p.image.empty();
            const double db = 20 * std::log10(m / pixels.reference + 1e-12);
            const Rgba h = heat(shown ? 1.0 + db / p.dynamic_range_db : 0.0);
            auto* px = reinterpret_cast<uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride) + x;
            *px = (static_cast<uint32_t>(h.r * 255) << 16) | (static_cast<uint32_t>(h.g * 255) << 8) |
                  static_cast<uint32_t>(h.b * 255);
        }
    cairo_surface_mark_dirty(img);
    cairo_set_source_surface(cr, img, a.left + 1, a.top + 1);
    cairo_paint(cr);
    cairo_surface_destroy(img);

    // Colour bar with dB labels.
    const double bx = area.x + area.width - fs * 4.6, bw = fs * 1.0;
    for (int y = 0; y < H; ++y) {
        colour(cr, heat(1.0 - static_cast<double>(y) / H));
        cairo_rectangle(cr, bx, a.top + y, bw, 1.0);
        cairo_fill(cr);
    }
    const double step = nice_step(p.dynamic_range_db / 5);
    for (double db = 0; db >= -p.dynamic_range_db - 1e-9; db -= step) {
        const double y = a.top + (-db / p.dynamic_range_db) * H;
        text(cr, bx + bw + fs * 0.3, y + fs * 0.3, tick_text(db, step), fs * 0.8, kInk);
    }
    text(cr, bx - fs * 0.2, a.top - fs * 0.5, "dB", fs * 0.85, kInk);
    cairo_restore(cr);
}

}  // namespace av
