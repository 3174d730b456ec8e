#pragma once
// The panels of `tfwarp plot`, as plain data for av's drawing code (av/plot.hpp): what is shown
// is decided here, how it looks there.
#include <cstddef>
#include <string>
#include <vector>

#include "av/plot.hpp"
#include "plot_stream.hpp"

namespace tfwarp {

// The part of IN shown by the curves panels (--from/--to; to <= from: all of it) and the
// width in pixels the marks are spread over.
struct CurvesView {
    double from = 0, to = 0;
    double plot_pixels = 0;
};

// IN's curves (motion) or waveform (audio) with the analysis' window boundaries.
av::LinePlot input_curves_panel(const PlotStream& in, const PlotWindows& windows,
                                const std::vector<std::size_t>& chosen, const CurvesView& view,
                                const std::string& title);

// WARPED's curves with the windows of the plan `stretch` makes for a uniform stretch of IN to
// WARPED's length, its jumps marked in red. `window` as --window.
av::LinePlot warped_curves_panel(const PlotStream& in, const PlotWindows& windows, const PlotStream& out,
                                 const std::vector<std::size_t>& chosen, const CurvesView& view,
                                 long long window, const std::string& title);

// The normalised autocorrelation (mean over the driving group's curves, or of the mono mix)
// with the cycle found and the search range shaded; `name` starts the title.
av::LinePlot cycle_panel(const PlotStream& s, const PlotWindows& windows, const std::string& name,
                         av::Rgba colour);

// The LCT time x frequency image of the most varied curve or of the mix, over the partition.
av::TfPlot tf_panel(const PlotStream& s, const PlotWindows& windows, const std::string& name);

// The soundtrack of a beats plot: its onset envelope and its beats, as `sync --beats` finds them.
struct PlotBeats {
    std::vector<float> onsets;
    double hop_seconds = 0, bpm = 0;
    std::vector<double> times;
};
PlotBeats soundtrack_beats(const PlotStream& music);

// The motion's footfalls (thick) and the soundtrack's beats (dashed) over its onset envelope, on
// one time axis, with the mean footfall-to-beat offset in the note.
av::LinePlot beats_panel(const PlotStream& motion, const PlotBeats& beats, const std::string& title);

extern const av::Rgba kInputColour, kWarpedColour;

}  // namespace tfwarp
