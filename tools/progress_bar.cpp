#include "progress_bar.hpp"

#include <algorithm>
#include <cstdlib>

#include <unistd.h>

namespace tfwarp {
namespace {

thread_local bool g_bars_off = false;

}  // namespace

double ProgressBarParams::default_after_seconds() {
    const char* env = std::getenv("TFWARP_PROGRESS_AFTER_SECONDS");
    char* end = nullptr;
    const double v = env ? std::strtod(env, &end) : 0.0;
    return env && end != env && v >= 0 ? v : 2.0;
}

ProgressBarsOff::ProgressBarsOff() : previous_(g_bars_off) { g_bars_off = true; }
ProgressBarsOff::~ProgressBarsOff() { g_bars_off = previous_; }

ProgressBar::ProgressBar(std::string label, ProgressBarParams params)
    : label_(std::move(label)),
      params_(params),
      on_(!g_bars_off && params.enabled && params.out &&
          (!params.require_terminal || isatty(fileno(params.out)))),
      start_(std::chrono::steady_clock::now()) {}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::update(double done, double total) {
    if (!on_) return;
    std::lock_guard<std::mutex> lock(mutex_);
    done_ = done;
    total_ = total;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    if (elapsed < params_.after_seconds) return;
    const int percent = total > 0 ? static_cast<int>(std::clamp(100.0 * done / total, 0.0, 100.0)) : -1;
    if (drawn_ && percent == last_percent_ && percent >= 0) return;
    last_percent_ = percent;
    draw(elapsed);
}

void ProgressBar::draw(double elapsed) {
    drawn_ = true;
    constexpr int kWidth = 30;
    if (last_percent_ < 0) {
        std::fprintf(params_.out, "\r%s %.1f (%.0f s)", label_.c_str(), done_, elapsed);
    } else {
        const int filled = kWidth * last_percent_ / 100;
        std::fprintf(params_.out, "\r%s [%.*s%*s] %3d%%", label_.c_str(), filled,
                     "##############################", kWidth - filled, "", last_percent_);
    }
    std::fflush(params_.out);
}

void ProgressBar::print_above(const std::string& line) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!drawn_) {
        std::fputs(line.c_str(), params_.out);
        std::fflush(params_.out);
        return;
    }
    // Back to the start of the bar's line, cleared to its end (ANSI: the bar is on a terminal).
    std::fprintf(params_.out, "\r\033[K%s", line.c_str());
    draw(std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count());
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
