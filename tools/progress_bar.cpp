#include "progress_bar.hpp"

#include <algorithm>

#include <unistd.h>

namespace tfwarp {

ProgressBar::ProgressBar(std::string label, ProgressBarParams params)
    : label_(std::move(label)),
      params_(params),
      on_(params.enabled && params.out && (!params.require_terminal || isatty(fileno(params.out)))),
      start_(std::chrono::steady_clock::now()) {}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::update(double done, double total) {
    if (!on_) return;
    std::lock_guard<std::mutex> lock(mutex_);
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    if (elapsed < params_.after_seconds) return;
    const int percent = total > 0 ? static_cast<int>(std::clamp(100.0 * done / total, 0.0, 100.0)) : -1;
    if (drawn_ && percent == last_percent_ && percent >= 0) return;
    last_percent_ = percent;
    drawn_ = true;
    constexpr int kWidth = 30;
    if (percent < 0) {
        std::fprintf(params_.out, "\r%s %.1f (%.0f s)", label_.c_str(), done, elapsed);
    } else {
        const int filled = kWidth * percent / 100;
        std::fprintf(params_.out, "\r%s [%.*s%*s] %3d%%", label_.c_str(), filled,
                     "##############################", kWidth - filled, "", percent);
    }
    std::fflush(params_.out);
}

void ProgressBar::finish() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!drawn_) return;
    std::fputc('\n', params_.out);
    std::fflush(params_.out);
    drawn_ = false;
    on_ = false;
}

}  // namespace tfwarp
