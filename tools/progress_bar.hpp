#pragma once
// A one-line progress bar on standard error for a run that lasts: drawn only on a terminal,
// only once the run has taken `after_seconds`, and redrawn only when the percentage changes,
// so pipes, logs and short runs never see it.
#include <chrono>
#include <cstddef>
#include <cstdio>
#include <mutex>
#include <string>

namespace tfwarp {

struct ProgressBarParams {
    std::FILE* out = stderr;
    bool enabled = true;  // the caller's say (false with -q); the terminal check comes on top
    bool require_terminal = true;
    double after_seconds = 2.0;  // shown only for runs longer than this
};

class ProgressBar {
public:
    ProgressBar(std::string label, ProgressBarParams params = {});
    ~ProgressBar();
    ProgressBar(const ProgressBar&) = delete;
    ProgressBar& operator=(const ProgressBar&) = delete;

    // `done` of `total` units (seconds, frames, jobs); total 0: the total is not known. Safe to
    // call from several threads.
    void update(double done, double total);
    // Ends the bar's line if one was drawn (the destructor does it too).
    void finish();

private:
    std::string label_;
    ProgressBarParams params_;
    bool on_;
    bool drawn_ = false;
    int last_percent_ = -1;
    std::chrono::steady_clock::time_point start_;
    std::mutex mutex_;
};

}  // namespace tfwarp
