#pragma once
// The retimed picture of a film encoded as H.264 (libx264, yuv420p) into a stream of an
// OutputContainer, frame k at k / fps.
#include <string>

#include "av/mp4_writer.hpp"
#include "media/ffmpeg_handles.hpp"
#include "media/output_container.hpp"

namespace av::ff {

struct X264Params {
    int width = 0, height = 0;  // even
    Rational fps{25, 1};
    int crf = 23;
    std::string preset = "medium";
};

class X264Encoder {
public:
    // Adds the stream and opens the encoder: before out.write_header().
    X264Encoder(OutputContainer& out, const X264Params& params);
    // `picture` (yuv420p, the size asked for) as frame `index`.
    void encode(const AVFrame* picture, int64_t index);
    void finish();
    AVStream* stream() const { return stream_; }

private:
    void send(const AVFrame* frame);

    OutputContainer& out_;
    CodecContext enc_;
    AVStream* stream_ = nullptr;
    Packet pkt_;
};

}  // namespace av::ff
