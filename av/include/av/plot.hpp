#pragma once
// Pictures for `tfwarp plot` (cairo, PNG): curves or waveforms against time in seconds with
// window boundaries marked (the paper's Figs. 14-18), an autocorrelation with the chosen
// cycle, and an LCT time x frequency image (Figs. 7-9). Plain data in, pixels out: what to
// plot is decided by the caller.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "av/canvas.hpp"
#include "av/skeleton_renderer.hpp"  // PanelRect

namespace av {

struct PlotSeries {
    std::vector<float> values;
    double x0 = 0.0;   // x of values[0]
    double dx = 1.0;   // x step between values (seconds per sample, or per lag)
    std::string name;  // legend; "" for none
    Rgba colour{0.2, 0.45, 0.8, 1};
    // An envelope already reduced (instead of values): the lowest and highest sample under each
    // pixel column of the axes, line_plot_columns() of them; filled[c] 0 where none fell.
    std::vector<float> low, high;
    std::vector<char> filled;
};

struct LinePlot {
    std::string title;
    std::string x_label = "time (s)";
    std::string y_label;
    std::vector<PlotSeries> series;
    bool envelope = false;                // audio: min/max per pixel column instead of a line
    double x_from = 0, x_to = 0;          // shown range; x_to <= x_from: the data's range
    std::vector<double> marks;            // x of window boundaries (thin dashed)
    std::vector<double> strong_marks;     // x of jumps or the chosen cycle (thick, accent)
    std::string strong_label;             // legend for strong_marks
    double shade_from = 0, shade_to = 0;  // a shaded x range (e.g. the cycle search range)
    std::string note;                     // one line under the title (e.g. "312 windows")
};

// Where the drawing puts the data inside a panel, so a caller can reduce its samples to the
// pixels they are shown at before drawing.
inline double plot_font_size(const PanelRect& area) { return std::clamp(area.height / 22.0, 11.0, 16.0); }
inline double plot_axes_width(const PanelRect& area) {
    const double fs = plot_font_size(area);
    return area.width - fs * 5.2 - fs * 1.2;
}
// Pixel columns of a line plot's envelope.
inline int line_plot_columns(const PanelRect& area) { return static_cast<int>(plot_axes_width(area)); }

// The samples under pixel column `column` of an envelope showing [x0, x1) over axes `width`
// pixels wide, of a series of samples dx apart from x = series_x0 (clamped below at 0 only).
struct SampleSpan {
    long begin = 0, end = 0;
};
inline SampleSpan envelope_column_span(int column, double width, double x0, double x1, double series_x0,
                                       double dx) {
    const double per_px = (x1 - x0) / width;
    const double xa = x0 + column * per_px, xb = xa + per_px;
    return SampleSpan{std::max(0L, static_cast<long>(std::floor((xa - series_x0) / dx))),
                      static_cast<long>(std::ceil((xb - series_x0) / dx))};
}

// Axes with ticks and labels, the series, the marks and a legend, inside `area`.
void draw_line_plot(Canvas& canvas, const PanelRect& area, const LinePlot& plot);

// One column of a time x frequency image: the magnitudes of a window's coefficients.
struct TfColumn {
    double t0 = 0, t1 = 0;          // seconds covered
    std::vector<double> magnitude;  // coefficient m at frequency (m + 1/2) / (2 L) x rate
};

struct TfPlot {
    std::string title;
    double rate = 1;           // samples per second (frequency axis up to rate / 2)
    double max_frequency = 0;  // 0: rate / 2
    std::string frequency_unit = "Hz";
    std::vector<TfColumn> columns;
    // Instead of columns: magnitudes already at the image's pixels (tf_image_size(area)), row by
    // row from the top, covering 0 .. seconds.
    std::vector<float> image;
    double seconds = 0;
    double dynamic_range_db = 80;
};

// The pixels of a time x frequency panel's image.
struct ImageSize {
    int width = 1, height = 1;
};
inline ImageSize tf_image_size(const PanelRect& area) {
    PanelRect inner = area;
    inner.width -= plot_font_size(area) * 5.5;  // the colour bar
    const double fs = plot_font_size(inner), top = inner.y + fs * 2.0;
    return ImageSize{std::max(1, static_cast<int>(plot_axes_width(inner))),
                     std::max(1, static_cast<int>(inner.height - (top - inner.y) - fs * 3.4))};
}

// A magnitude image in dB (brightest = loudest) with a colour bar, time in seconds across
// and frequency up.
void draw_tf_plot(Canvas& canvas, const PanelRect& area, const TfPlot& plot);

}  // namespace av
