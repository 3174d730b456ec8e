#pragma once
// The two pictures of a film around a film time, read forward one frame at a time: the one on
// screen at that time and the one after it. Retiming picks or blends them; the preview draws
// the first.
#include "media/video_frames.hpp"

namespace av::ff {

class PictureWindow {
public:
    // Reads the first two pictures; throws av::Error when the film has none.
    explicit PictureWindow(VideoFrames& frames);

    // Moves forward until a() is the last picture with a.seconds <= seconds (the first one
    // before the film's start). Times must not go back.
    void advance_to(double seconds);

    const Picture& a() const { return a_; }
    const Picture* b() const { return has_b_ ? &b_ : nullptr; }
    // How many times a() has changed: the same count, the same picture.
    long long serial() const { return serial_; }

private:
    VideoFrames& frames_;
    Picture a_, b_;
    bool has_b_ = false;
    long long serial_ = 0;
};

}  // namespace av::ff
