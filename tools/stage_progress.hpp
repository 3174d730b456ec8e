#pragma once
// A progress bar for work counted in stages (read, warp, write) rather than in samples: the
// engine's calls report nothing while they run, so a thread redraws the bar until the stages
// are done, and a long stage still shows it once ProgressBar's delay has passed.
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

#include "progress_bar.hpp"

namespace tfwarp {

class StageProgress {
public:
    // enabled: the caller's say (false with -q), as ProgressBarParams::enabled.
    StageProgress(std::string label, int stages, bool enabled, ProgressBarParams params = {});
    ~StageProgress();  // stops the redrawing and ends the bar's line where it stands
    StageProgress(const StageProgress&) = delete;
    StageProgress& operator=(const StageProgress&) = delete;

    // One more stage is finished.
    void stage_done();
    // Every stage is finished: the bar at 100 % and its line ended (the destructor ends it too).
    void finish();

private:
    void redraw_until_stopped();
    void stop();

    ProgressBar bar_;
    int stages_;
    int done_ = 0;
    bool stop_ = false;
    std::mutex mutex_;
    std::condition_variable wake_;
    std::thread redraw_;
};

}  // namespace tfwarp
