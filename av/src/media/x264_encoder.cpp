#include "media/x264_encoder.hpp"

#include <algorithm>

extern "C" {
#include <libavutil/opt.h>
}

namespace av::ff {

X264Encoder::X264Encoder(OutputContainer& out, const X264Params& p) : out_(out) {
    const std::string& path = out.path();
    const AVCodec* codec = avcodec_find_encoder_by_name("libx264");
    if (!codec) throw Error(path + ": this FFmpeg has no libx264 encoder");
    enc_.reset(avcodec_alloc_context3(codec));
    if (!enc_) throw Error(path + ": out of memory allocating the video encoder");
    enc_->width = p.width;
    enc_->height = p.height;
    enc_->pix_fmt = AV_PIX_FMT_YUV420P;
    enc_->time_base = AVRational{p.fps.den, p.fps.num};
    enc_->framerate = AVRational{p.fps.num, p.fps.den};
    enc_->gop_size = std::max(1, 10 * p.fps.num / std::max(1, p.fps.den));
    enc_->color_range = AVCOL_RANGE_MPEG;
    check(av_opt_set_int(enc_->priv_data, "crf", p.crf, 0), path, "cannot set --crf");
    check(av_opt_set(enc_->priv_data, "preset", p.preset.c_str(), 0), path, "cannot set --preset");
    if (out.wants_global_header()) enc_->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    check(avcodec_open2(enc_.get(), codec, nullptr), path, "cannot open the libx264 encoder");
    stream_ = out.add_stream();
    check(avcodec_parameters_from_context(stream_->codecpar, enc_.get()), path,
          "cannot set the video stream parameters");
    stream_->time_base = enc_->time_base;
    stream_->avg_frame_rate = enc_->framerate;
    pkt_ = make_packet(path);
}

void X264Encoder::send(const AVFrame* frame) {
    check(avcodec_send_frame(enc_.get(), frame), out_.path(), "video encoding failed");
    for (;;) {
        int r = avcodec_receive_packet(enc_.get(), pkt_.get());
        if (r == AVERROR(EAGAIN) || r == AVERROR_EOF) return;
        check(r, out_.path(), "video encoding failed");
        // libx264 leaves durations at 0; the muxer would then give the last frame no time.
        if (pkt_->duration <= 0) pkt_->duration = 1;
        av_packet_rescale_ts(pkt_.get(), enc_->time_base, stream_->time_base);
        pkt_->stream_index = stream_->index;
        out_.write(pkt_.get());
    }
}

void X264Encoder::encode(const AVFrame* picture, int64_t index) {
    Frame f(av_frame_clone(picture));
    if (!f) throw Error(out_.path() + ": out of memory referencing a frame");
    f->pts = index;
    f->pict_type = AV_PICTURE_TYPE_NONE;
    send(f.get());
}

void X264Encoder::finish() { send(nullptr); }

}  // namespace av::ff
