#pragma once
// One audio track of a film being written: planar float samples encoded as AAC into a stream of
// an OutputContainer, a frame at a time as the muxer's clock advances, so that audio and video
// packets go out interleaved and nothing waits in the muxer's queue.
#include <string>

#include "media/ffmpeg_handles.hpp"
#include "media/output_container.hpp"
#include "warp/track.hpp"

namespace av::ff {

struct AacTrackParams {
    std::string language;  // ISO 639-2, empty: not tagged
    std::string title;
    int bitrate_per_channel = 96000;
    // Where sample 0 is on the output's timeline, in seconds (the film's first video frame).
    double start_seconds = 0.0;
};

class AacTrackEncoder {
public:
    // Adds the stream and opens the encoder: before out.write_header(). `track` must outlive
    // the encoder. Throws av::Error "<path>: ...".
    AacTrackEncoder(OutputContainer& out, const warp::Track& track, const AacTrackParams& params);

    // Encodes every whole AAC frame that starts before `seconds` on the output's timeline.
    void encode_until(double seconds);
    // The rest of the track, then the encoder's delayed packets.
    void finish();
    long long samples() const { return static_cast<long long>(track_.frames()); }

private:
    void send(const AVFrame* frame);

    OutputContainer& out_;
    const warp::Track& track_;
    CodecContext enc_;
    AVStream* stream_ = nullptr;
    Frame frame_;
    Packet pkt_;
    int frame_size_ = 1024;
    long long start_pts_ = 0;  // sample 0's pts in the encoder's time base (1 / rate)
    long long sent_ = 0;       // samples handed to the encoder
};

}  // namespace av::ff
