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
    // Shown only for runs longer than this. TFWARP_PROGRESS_AFTER_SECONDS replaces the default,
    // so a test on a pseudo-terminal need not make a run last.
    double after_seconds = default_after_seconds();
    static double default_after_seconds();
};

// While one lives, bars made on the calling thread stay off: a batch job's own bar would
// interleave with its neighbours'; the batch draws one for all of them.
class ProgressBarsOff {
public:
    ProgressBarsOff();
    ~ProgressBarsOff();
    ProgressBarsOff(const ProgressBarsOff&) = delete;
    ProgressBarsOff& operator=(const ProgressBarsOff&) = delete;

private:
    bool previous_;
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
    // Prints `line` (ending in a newline) on the bar's stream above the bar, which is redrawn
    // under it: a line never lands in the middle of the bar.
    void print_above(const std::string& line);
    // Ends the bar's line if one was drawn (the destructor does it too).
    void finish();
    // Whether the bar may be drawn at all (enabled, on a terminal, not turned off).
    bool on() const { return on_; }

private:
    void draw(double elapsed);

    std::string label_;
    ProgressBarParams params_;
    bool on_;
    bool drawn_ = false;
    int last_percent_ = -1;
    double done_ = 0, total_ = 0;
    std::chrono::steady_clock::time_point start_;
    std::mutex mutex_;
};

}  // namespace tfwarp
