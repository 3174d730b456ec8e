#include "stage_progress.hpp"

#include <chrono>

namespace tfwarp {
namespace {

// Often enough that the bar appears close to its delay; rarely enough to cost nothing.
constexpr std::chrono::milliseconds kRedrawEvery{250};

}  // namespace

namespace {

ProgressBarParams enabled_if(bool enabled, ProgressBarParams params) {
    params.enabled = params.enabled && enabled;
    return params;
}

}  // namespace

StageProgress::StageProgress(std::string label, int stages, bool enabled, ProgressBarParams params)
    : bar_(std::move(label), enabled_if(enabled, params)), stages_(stages) {
    if (bar_.on()) redraw_ = std::thread([this] { redraw_until_stopped(); });
}

StageProgress::~StageProgress() {
    stop();
    bar_.finish();
}

void StageProgress::stop() {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        stop_ = true;
    }
    wake_.notify_all();
    if (redraw_.joinable()) redraw_.join();
}

void StageProgress::finish() {
    stop();
    bar_.update(stages_, stages_);
    bar_.finish();
}

void StageProgress::stage_done() {
    int done;
    {
        std::lock_guard<std::mutex> lock(mutex_);
        done = ++done_;
    }
    bar_.update(done, stages_);
}

void StageProgress::redraw_until_stopped() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!stop_) {
        const int done = done_;
        lock.unlock();
        bar_.update(done, stages_);
        lock.lock();
        wake_.wait_for(lock, kRedrawEvery, [this] { return stop_; });
    }
}

}  // namespace tfwarp
