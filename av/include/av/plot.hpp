#pragma once
// Pictures for `tfwarp plot` (cairo, PNG): curves or waveforms against time in seconds with
// window boundaries marked (the paper's Figs. 14-18), an autocorrelation with the chosen
// cycle, and an LCT time x frequency image (Figs. 7-9). Plain data in, pixels out: what to
// plot is decided by the caller.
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
    double dynamic_range_db = 80;
};

// A magnitude image in dB (brightest = loudest) with a colour bar, time in seconds across
// and frequency up.
void draw_tf_plot(Canvas& canvas, const PanelRect& area, const TfPlot& plot);

}  // namespace av
