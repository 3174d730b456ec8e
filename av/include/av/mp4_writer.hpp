#pragma once
// An MP4 that plays in a browser: H.264 (libx264, or the native MPEG-4 Part 2 encoder as the
// LGPL fallback) in yuv420p, AAC audio, moov in front (+faststart). Audio and video start at 0
// and end together: at finish() the audio is padded with silence or cut to the video's end.
// The file appears at `path` only when finish() succeeds (written to a temporary beside it).
#include <cstdint>
#include <memory>
#include <string>

namespace av {

struct Rational {
    int num = 30;
    int den = 1;
};

struct Mp4WriterParams {
    std::string path;
    int width = 960;  // odd sizes lose their last column / row (yuv420p)
    int height = 540;
    Rational fps{30, 1};
    int audio_rate = 48000;
    int audio_channels = 0;               // 0: no audio stream
    std::string video_codec = "libx264";  // or "mpeg4"
    int crf = 20;                         // libx264 quality (lower is better), when video_bitrate is 0
    std::string x264_preset = "veryfast";
    int64_t video_bitrate = 0;  // bits/s; 0: crf for libx264, ~0.2 bit/pixel for mpeg4
    int64_t audio_bitrate = 0;  // bits/s; 0: 64 kb/s per channel
};

class Mp4Writer {
public:
    // Opens the encoders and the temporary output; throws av::Error "<path>: <problem>".
    explicit Mp4Writer(const Mp4WriterParams& params);
    ~Mp4Writer();  // without finish(): removes the temporary, leaves `path` untouched
    Mp4Writer(const Mp4Writer&) = delete;
    Mp4Writer& operator=(const Mp4Writer&) = delete;

    // Encoded frame size: the requested one rounded down to even.
    int width() const;
    int height() const;

    // One frame of width() x height() RGBA pixels (R first, 4 bytes each); `stride` is the
    // byte distance between rows (>= 4 * width()).
    void write_video_frame(const uint8_t* rgba, int stride);

    // `frames` samples for each of audio_channels planar channels: planar[c][0..frames).
    // Any amount at a time; audio beyond the video's end is dropped at finish().
    void write_audio(const float* const* planar, int frames);

    int64_t video_frames_written() const;

    // Flushes both encoders, writes the trailer (moving moov to the front) and renames the
    // temporary onto `path`. Throws av::Error; at least one video frame is required.
    void finish();

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace av
