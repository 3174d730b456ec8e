#include "warp/tf_raster.hpp"

#include <algorithm>
#include <cmath>

namespace warp {

TfRaster::TfRaster(const TfRasterParams& params) : params_(params) {
    params_.width = std::max(1, params_.width);
    params_.height = std::max(1, params_.height);
    if (!(params_.max_frequency > 0)) params_.max_frequency = params_.rate / 2;
    energy_.assign(static_cast<std::size_t>(params_.width) * static_cast<std::size_t>(params_.height), 0.0);
    weight_.assign(static_cast<std::size_t>(params_.width), 0.0);
}

const std::vector<std::size_t>& TfRaster::rows_of(std::size_t length) {
    if (length >= rows_by_length_.size()) rows_by_length_.resize(length + 1);
    std::vector<std::size_t>& rows = rows_by_length_[length];
    if (!rows.empty()) return rows;
    const int H = params_.height;
    rows.resize(static_cast<std::size_t>(H));
    for (int y = 0; y < H; ++y) {
        const double f = (H - y - 0.5) / H * params_.max_frequency;
        const double m = f / (params_.rate / 2) * static_cast<double>(length) - 0.5;
        rows[static_cast<std::size_t>(y)] =
            static_cast<std::size_t>(std::clamp(std::lround(m), 0L, static_cast<long>(length) - 1));
    }
    return rows;
}

void TfRaster::add_window(double t0, double t1, const double* coefficients, std::size_t length) {
    if (length == 0 || !(t1 > t0)) return;
    ++windows_;
    const int W = params_.width;
    const double per_column = params_.seconds / W;
    const int x0 = std::max(0, static_cast<int>(std::floor(t0 / per_column)));
    const int x1 = std::min(W, static_cast<int>(std::ceil(t1 / per_column)));
    if (x0 >= x1) return;
    const std::vector<std::size_t>& rows = rows_of(length);
    for (int x = x0; x < x1; ++x) {
        const double overlap = std::min(t1, (x + 1) * per_column) - std::max(t0, x * per_column);
        if (!(overlap > 0)) continue;
        weight_[static_cast<std::size_t>(x)] += overlap;
        for (std::size_t y = 0; y < rows.size(); ++y) {
            const double c = coefficients[rows[y]];
            energy_[y * static_cast<std::size_t>(W) + static_cast<std::size_t>(x)] += overlap * c * c;
        }
    }
}

void TfRaster::add_image(const LctImage& image, std::size_t offset) {
    const double rate = params_.rate;
    for (std::size_t j = 0; j < image.partition.window_count(); ++j)
        add_window(static_cast<double>(offset + image.partition.begin(j)) / rate,
                   static_cast<double>(offset + image.partition.end(j)) / rate, image.coefficients[j].data(),
                   image.coefficients[j].size());
}

std::vector<float> TfRaster::magnitudes() const {
    const std::size_t W = static_cast<std::size_t>(params_.width);
    std::vector<float> m(energy_.size(), 0.0f);
    for (std::size_t i = 0; i < energy_.size(); ++i) {
        const double w = weight_[i % W];
        if (w > 0) m[i] = static_cast<float>(std::sqrt(energy_[i] / w));
    }
    return m;
}

}  // namespace warp
