#include "media/picture_window.hpp"

#include <utility>

namespace av::ff {

PictureWindow::PictureWindow(VideoFrames& frames) : frames_(frames) {
    if (!frames_.next(a_)) throw Error("the film has no decodable video frame");
    has_b_ = frames_.next(b_);
}

void PictureWindow::advance_to(double seconds) {
    while (has_b_ && b_.seconds <= seconds) {
        a_ = std::move(b_);
        has_b_ = frames_.next(b_);
        ++serial_;
    }
}

}  // namespace av::ff
