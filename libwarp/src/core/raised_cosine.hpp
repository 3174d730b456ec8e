#pragma once
// A raised-cosine smoothing kernel: `width` weights 0.5 - 0.5 cos(2 pi (i + 1/2) / width),
// divided by their sum so that they add up to 1 (a kernel of width 1 is the weight 1).
#include <cmath>
#include <cstddef>
#include <vector>

namespace warp {

inline std::vector<double> raised_cosine_kernel(std::size_t width) {
    constexpr double kPi = 3.14159265358979323846;
    std::vector<double> kernel(width);
    double sum = 0.0;
    for (std::size_t i = 0; i < width; ++i) {
        kernel[i] =
            0.5 - 0.5 * std::cos(2.0 * kPi * (static_cast<double>(i) + 0.5) / static_cast<double>(width));
        sum += kernel[i];
    }
    for (double& k : kernel) k /= sum;
    return kernel;
}

}  // namespace warp
