#include "motion/frame_time_snap.hpp"

#include <cmath>
#include <cstddef>

namespace av {
namespace {

// Film, PAL and NTSC with their multiples, and the usual capture rates.
// clang-format off
constexpr double kCommonRates[] = {
    24000.0 / 1001, 24, 25, 30000.0 / 1001, 30, 48, 50, 60000.0 / 1001, 60,
    8, 10, 12, 15, 72, 90, 96, 100, 110, 120, 144, 150, 180, 200, 240,
    250, 300, 360, 480, 500, 960, 1000};
// clang-format on

// Digits after the decimal point; -1 when the text is not a plain decimal.
int decimals_of(std::string_view text) {
    const std::size_t dot = text.find('.');
    if (text.find_first_of("eE") != std::string_view::npos) return -1;
    if (dot == std::string_view::npos) return 0;
    int n = 0;
    for (std::size_t i = dot + 1; i < text.size(); ++i) {
        if (text[i] < '0' || text[i] > '9') return -1;
        ++n;
    }
    return n;
}

}  // namespace

double snap_frame_time(double seconds, std::string_view text) {
    const int decimals = decimals_of(text);
    if (decimals < 0 || decimals > 12 || !(seconds > 0)) return seconds;
    // Half a unit of the last printed digit, and a hair more for the parse's own rounding.
    const double tolerance = 0.5 * std::pow(10.0, -decimals) * (1 + 1e-9);
    double best = seconds, best_error = tolerance;
    for (const double rate : kCommonRates) {
        const double error = std::abs(1.0 / rate - seconds);
        if (error <= best_error) {
            best = 1.0 / rate;
            best_error = error;
        }
    }
    return best;
}

}  // namespace av
