#pragma once
// The audio of `tfwarp plot`, read whole block by block and reduced as it is read to what the
// picture shows: the waveform's envelope per pixel column of the view, and the LCT image at the
// panel's pixels. Memory is bounded by the picture and by the first frames kept for the windows'
// analysis, not by the file's length.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "av/plot.hpp"

namespace tfwarp {

// What to reduce, decided once the file's length is known.
struct PlotReduction {
    bool envelope = false;
    double x_from = 0, x_to = 0;  // seconds of the file shown
    double axes_width = 0;        // pixels (av::plot_axes_width)
    bool tf = false;
    av::ImageSize tf_size;
    double max_frequency = 0;
    long long window = 0;  // --window: fixed windows of that many frames (0: adaptive)
};

// The reduction for a file of `seconds` at `rate` frames per second.
using PlotReductionFor = std::function<PlotReduction(double seconds, double rate)>;

struct PlotAudio {
    double rate = 0;
    std::size_t total_frames = 0;
    std::vector<float> mono;       // the mix of the first max_frames frames
    std::vector<float> low, high;  // the envelope, when asked for
    std::vector<char> filled;      // per column: whether any sample fell in it
    std::vector<float> tf_image;   // the LCT image, when asked for
    std::size_t tf_windows = 0;    // windows the image was made of
};

// Throws av::Error "<path>: ..." for a file without samples. Standard input whose header does
// not give its length is held (its mix) before it is reduced: the view is laid out first.
PlotAudio read_plot_audio(const std::string& path, int stream, std::size_t max_frames,
                          const PlotReductionFor& reduce);

}  // namespace tfwarp
