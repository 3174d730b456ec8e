#pragma once
// The pictures of a film's video stream in presentation order, each converted to yuv420p at an
// even size and stamped with its film time (seconds since the first frame): decoded one at a
// time, so memory holds a few frames whatever the film's length.
#include <string>

#include "media/ffmpeg_handles.hpp"

namespace av::ff {

struct Picture {
    Frame frame;  // yuv420p, width() x height()
    double seconds = 0.0;
};

class VideoFrames {
public:
    // Throws av::Error "<path>: ..." when the stream cannot be decoded.
    VideoFrames(const std::string& path, int stream);

    // The next picture; false at the end of the stream.
    bool next(Picture& out);
    int width() const { return width_; }
    int height() const { return height_; }
    const AVStream* stream() const { return fmt_->streams[index_]; }

private:
    bool receive(Picture& out);
    void convert(const AVFrame* src, Picture& out);

    std::string path_;
    InputFormat fmt_;
    int index_ = -1;
    CodecContext dec_;
    Packet pkt_;
    Frame decoded_;
    Sws sws_;
    int width_ = 0, height_ = 0;
    int64_t first_pts_ = AV_NOPTS_VALUE;
    bool draining_ = false, done_ = false;
};

}  // namespace av::ff
