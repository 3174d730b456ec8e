#pragma once
// The preview video `tfwarp preview` writes: the skeleton (or two side by side), the audio's
// waveform with a playhead, and a time ruler, encoded by Mp4Writer (H.264/AAC, +faststart).
//
// Timing: video frame k shows time k / fps. At the default fps (the motion's rate) frame k is
// motion frame k, so every motion frame is one video frame. The video lasts as long as the
// longer of motion and audio (the shorter holds its last pose / goes silent); audio sample n
// is written at n / rate, so an event in both at time t lands in the same video frame.
#include <cstdint>
#include <functional>
#include <string>

#include "av/bvh.hpp"
#include "av/mp4_writer.hpp"
#include "warp/track.hpp"

namespace av {

struct PreviewInput {
    const Bvh* motion = nullptr;    // the motion shown (the warped one in a side by side)
    const Bvh* original = nullptr;  // optional: drawn on the left, the motion on the right
    const warp::Track* audio = nullptr;
    std::string motion_label = "motion";
    std::string original_label = "input";
    std::string audio_label = "audio";
};

// The sizes render_preview accepts, in pixels.
constexpr int kPreviewMinWidth = 160, kPreviewMinHeight = 120;
constexpr int kPreviewMaxWidth = 7680, kPreviewMaxHeight = 4320;

struct PreviewParams {
    std::string path;
    int width = 960, height = 540;
    Rational fps{0, 1};  // num 0: the motion's frame rate, or 30 without motion
    std::string video_codec = "libx264";
    // Called after each frame with (frames done, frames in all).
    std::function<void(int64_t, int64_t)> progress;
};

struct PreviewResult {
    int64_t video_frames = 0;
    Rational fps;
    int width = 0, height = 0;  // encoded (even) size
    double seconds = 0;         // video_frames / fps
};

// The frame rate nearest `frames_per_second` as a fraction (integers exactly; NTSC rates as
// N*1000/1001; otherwise milli-frames).
Rational rational_frame_rate(double frames_per_second);

// Throws av::Error naming params.path (nothing to draw, size too small, encoder failures).
PreviewResult render_preview(const PreviewInput& input, const PreviewParams& params);

}  // namespace av
