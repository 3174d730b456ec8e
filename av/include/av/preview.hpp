#pragma once
// The preview video `tfwarp preview` writes: a film's picture, the skeleton (or two side by
// side) or a CSV parameter track (a mouth curve drawn as a face), the waveforms of the audio and
// of a guide take with a playhead, and a time ruler, encoded by Mp4Writer (H.264/AAC, +faststart).
//
// Timing: video frame k shows time k / fps. At the default fps (the film's rate, else the
// motion's) frame k is film or motion frame k. The film's picture at time t is the one on
// screen then by its timestamps, so a variable frame rate keeps its timing. The video lasts as
// long as the longest input (the shorter ones hold their last picture or pose, or go silent);
// audio sample n is written at n / rate, so an event in both at time t lands in the same frame.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "av/bvh.hpp"
#include "av/motion_csv.hpp"
#include "av/mp4_writer.hpp"
#include "warp/audio_source.hpp"

namespace av {

// An audio track read in passes (one for its waveform, one into the encoder), so a preview of
// any length never holds the track whole.
struct PreviewAudio {
    virtual ~PreviewAudio() = default;
    virtual double rate() const = 0;
    virtual std::size_t channels() const = 0;
    virtual std::size_t frames() const = 0;  // exactly as many as a pass reads
    // A new pass from the first frame.
    virtual std::unique_ptr<warp::AudioSource> open_pass() = 0;
    double seconds() const { return rate() > 0 ? static_cast<double>(frames()) / rate() : 0.0; }
};

struct PreviewInput {
    const Bvh* motion = nullptr;    // the motion shown (the warped one in a side by side)
    const Bvh* original = nullptr;  // optional: drawn on the left, the motion on the right
    PreviewAudio* audio = nullptr;  // the preview's sound, drawn as a waveform
    std::string motion_label = "motion";
    std::string original_label = "input";
    std::string audio_label = "audio";
    // A film whose picture is drawn (empty: none), decoded one frame at a time while drawing;
    // film time 0 (its first frame) is preview time 0.
    std::string film;
    int film_stream = -1;  // -1: the file's best video stream
    std::string film_label = "film";
    PreviewAudio* guide = nullptr;  // a second waveform under the audio's (not heard)
    std::string guide_label = "guide";
    const CurveTable* curves = nullptr;  // a CSV parameter track, drawn where a skeleton would be
    std::string curves_label = "curves";
};

// The sizes render_preview accepts, in pixels.
constexpr int kPreviewMinWidth = 160, kPreviewMinHeight = 120;
constexpr int kPreviewMaxWidth = 7680, kPreviewMaxHeight = 4320;

struct PreviewParams {
    std::string path;
    int width = 960, height = 540;
    Rational fps{0, 1};  // num 0: the film's frame rate, else the motion's or the curves', else 30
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
