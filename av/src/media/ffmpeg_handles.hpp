#pragma once
// Owning handles for FFmpeg's C objects, so no error path can leak one; and FFmpeg error codes
// turned into readable text. Internal to av/: nothing outside av/ includes an FFmpeg header.
extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/audio_fifo.h>
#include <libavutil/channel_layout.h>
#include <libavutil/frame.h>
#include <libswresample/swresample.h>
#include <libswscale/swscale.h>
}

#include <memory>
#include <string>

#include "av/error.hpp"

namespace av::ff {

// Input and output format contexts are freed differently: an input one must be closed
// (which also closes its AVIOContext); an output one owns its pb only if we opened it.
struct InputFormatDeleter {
    void operator()(AVFormatContext* c) const { avformat_close_input(&c); }
};
struct OutputFormatDeleter {
    void operator()(AVFormatContext* c) const {
        if (c->pb && !(c->oformat->flags & AVFMT_NOFILE)) avio_closep(&c->pb);
        avformat_free_context(c);
    }
};
struct CodecContextDeleter {
    void operator()(AVCodecContext* c) const { avcodec_free_context(&c); }
};
struct FrameDeleter {
    void operator()(AVFrame* f) const { av_frame_free(&f); }
};
struct PacketDeleter {
    void operator()(AVPacket* p) const { av_packet_free(&p); }
};
struct SwrDeleter {
    void operator()(SwrContext* s) const { swr_free(&s); }
};
struct SwsDeleter {
    void operator()(SwsContext* s) const { sws_freeContext(s); }
};
struct AudioFifoDeleter {
    void operator()(AVAudioFifo* f) const { av_audio_fifo_free(f); }
};
struct DictDeleter {
    void operator()(AVDictionary* d) const { av_dict_free(&d); }
};

using InputFormat = std::unique_ptr<AVFormatContext, InputFormatDeleter>;
using OutputFormat = std::unique_ptr<AVFormatContext, OutputFormatDeleter>;
using CodecContext = std::unique_ptr<AVCodecContext, CodecContextDeleter>;
using Frame = std::unique_ptr<AVFrame, FrameDeleter>;
using Packet = std::unique_ptr<AVPacket, PacketDeleter>;
using Swr = std::unique_ptr<SwrContext, SwrDeleter>;
using Sws = std::unique_ptr<SwsContext, SwsDeleter>;
using AudioFifo = std::unique_ptr<AVAudioFifo, AudioFifoDeleter>;

// AVChannelLayout may own a heap map (custom order); it must be copied with
// av_channel_layout_copy and released with av_channel_layout_uninit, never struct-assigned.
class ChannelLayout {
public:
    ChannelLayout() = default;
    explicit ChannelLayout(int channels) { av_channel_layout_default(&layout_, channels); }
    ChannelLayout(const ChannelLayout&) = delete;
    ChannelLayout& operator=(const ChannelLayout&) = delete;
    ~ChannelLayout() { av_channel_layout_uninit(&layout_); }

    // A copy of `src`, or the default layout for its channel count when `src` says only
    // how many channels there are (unspecified order), so swresample gets a usable layout.
    void assign_usable(const AVChannelLayout& src) {
        av_channel_layout_uninit(&layout_);
        if (src.order == AV_CHANNEL_ORDER_UNSPEC || av_channel_layout_check(&src) == 0 ||
            av_channel_layout_copy(&layout_, &src) < 0)
            av_channel_layout_default(&layout_, src.nb_channels > 0 ? src.nb_channels : 1);
    }
    const AVChannelLayout* get() const { return &layout_; }
    AVChannelLayout* get() { return &layout_; }
    int channels() const { return layout_.nb_channels; }

private:
    AVChannelLayout layout_{};
};

inline std::string error_text(int code) {
    char buf[AV_ERROR_MAX_STRING_SIZE] = {};
    av_strerror(code, buf, sizeof buf);
    return buf;
}

// Throws "<path>: <what>: <FFmpeg's reason>" when `code` is negative; returns it otherwise.
inline int check(int code, const std::string& path, const std::string& what) {
    if (code < 0) throw Error(path + ": " + what + ": " + error_text(code));
    return code;
}

inline Frame make_frame(const std::string& path) {
    Frame f(av_frame_alloc());
    if (!f) throw Error(path + ": out of memory allocating a frame");
    return f;
}
inline Packet make_packet(const std::string& path) {
    Packet p(av_packet_alloc());
    if (!p) throw Error(path + ": out of memory allocating a packet");
    return p;
}

// Seconds of a stream timestamp or duration; `fallback` when FFmpeg does not know it.
inline double seconds(int64_t ts, AVRational tb, double fallback) {
    return ts == AV_NOPTS_VALUE ? fallback : static_cast<double>(ts) * av_q2d(tb);
}

}  // namespace av::ff
