#pragma once
// An LCT time x frequency image reduced to the pixels it is shown at, window by window as the
// stream is transformed: memory is one value per pixel, not one per coefficient of the input.
//
// Pixel column x shows the seconds [x, x + 1) * seconds / width; row y (top first) shows the
// frequency (height - y - 1/2) / height * max_frequency, read from the coefficient of each
// window nearest it. A cell is the RMS of the windows under its column, each weighted by how
// long it overlaps the column: a column inside one window shows that window as it is, and a
// column over thousands of windows shows their mean energy rather than one picked at random.
#include <cstddef>
#include <vector>

#include "warp/lct.hpp"

namespace warp {

struct TfRasterParams {
    int width = 1, height = 1;  // pixels
    double seconds = 1;         // time at the right edge
    double rate = 1;            // samples per second of the transformed stream
    double max_frequency = 0;   // frequency at the top edge; 0: rate / 2
};

class TfRaster {
public:
    explicit TfRaster(const TfRasterParams& params);

    // One window covering [t0, t1) seconds, with its `length` coefficients.
    void add_window(double t0, double t1, const double* coefficients, std::size_t length);
    // Every window of `image`, whose frame 0 is frame `offset` of the stream.
    void add_image(const LctImage& image, std::size_t offset);

    // width x height magnitudes, row by row from the top; 0 where no window was added.
    std::vector<float> magnitudes() const;
    std::size_t windows() const { return windows_; }
    const TfRasterParams& params() const { return params_; }

private:
    // Row y's coefficient in a window of `length` coefficients, kept per length seen.
    const std::vector<std::size_t>& rows_of(std::size_t length);

    TfRasterParams params_;
    std::vector<double> energy_;  // per cell: sum of weight x coefficient^2
    std::vector<double> weight_;  // per column: seconds of windows added
    std::vector<std::vector<std::size_t>> rows_by_length_;
    std::size_t windows_ = 0;
};

}  // namespace warp
