#include "media/video_frames.hpp"

#include "media/media_input.hpp"

namespace av::ff {

VideoFrames::VideoFrames(const std::string& path, int stream) : path_(path), fmt_(open_media_input(path)) {
    index_ = stream >= 0 ? stream : av_find_best_stream(fmt_.get(), AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
    if (index_ < 0 || index_ >= static_cast<int>(fmt_->nb_streams) ||
        fmt_->streams[index_]->codecpar->codec_type != AVMEDIA_TYPE_VIDEO)
        throw Error(path + ": no video stream");
    for (unsigned i = 0; i < fmt_->nb_streams; ++i)
        if (static_cast<int>(i) != index_) fmt_->streams[i]->discard = AVDISCARD_ALL;
    const AVStream* st = fmt_->streams[index_];
    const AVCodec* codec = avcodec_find_decoder(st->codecpar->codec_id);
    if (!codec)
        throw Error(path + ": no decoder for video codec '" + avcodec_get_name(st->codecpar->codec_id) + "'");
    dec_.reset(avcodec_alloc_context3(codec));
    if (!dec_) throw Error(path + ": out of memory allocating a decoder");
    check(avcodec_parameters_to_context(dec_.get(), st->codecpar), path, "bad video parameters");
    dec_->pkt_timebase = st->time_base;
    dec_->thread_count = 0;  // as many as FFmpeg sees fit
    check(avcodec_open2(dec_.get(), codec, nullptr), path,
          std::string("cannot open the ") + codec->name + " decoder");
    width_ = dec_->width & ~1;
    height_ = dec_->height & ~1;
    if (width_ < 2 || height_ < 2) throw Error(path + ": the video has no usable frame size");
    pkt_ = make_packet(path);
    decoded_ = make_frame(path);
}

void VideoFrames::convert(const AVFrame* src, Picture& out) {
    sws_.reset(sws_getCachedContext(sws_.release(), src->width, src->height,
                                    static_cast<AVPixelFormat>(src->format), width_, height_,
                                    AV_PIX_FMT_YUV420P, SWS_BICUBIC, nullptr, nullptr, nullptr));
    if (!sws_) throw Error(path_ + ": cannot convert the picture to yuv420p");
    out.frame = make_frame(path_);
    out.frame->format = AV_PIX_FMT_YUV420P;
    out.frame->width = width_;
    out.frame->height = height_;
    check(av_frame_get_buffer(out.frame.get(), 0), path_, "cannot allocate a video frame");
    sws_scale(sws_.get(), src->data, src->linesize, 0, src->height, out.frame->data, out.frame->linesize);
    out.frame->color_range = AVCOL_RANGE_MPEG;
    out.frame->colorspace = src->colorspace;
    out.frame->color_primaries = src->color_primaries;
    out.frame->color_trc = src->color_trc;
}

bool VideoFrames::receive(Picture& out) {
    int r = avcodec_receive_frame(dec_.get(), decoded_.get());
    if (r == AVERROR(EAGAIN)) return false;
    if (r == AVERROR_EOF) {
        done_ = true;
        return false;
    }
    check(r, path_, "cannot decode the video");
    int64_t pts = decoded_->best_effort_timestamp;
    if (pts == AV_NOPTS_VALUE) pts = decoded_->pts;
    if (first_pts_ == AV_NOPTS_VALUE) first_pts_ = pts;
    convert(decoded_.get(), out);
    out.seconds = seconds(pts - first_pts_, stream()->time_base, 0.0);
    av_frame_unref(decoded_.get());
    return true;
}

bool VideoFrames::next(Picture& out) {
    while (!done_) {
        if (receive(out)) return true;
        if (done_) break;
        if (draining_) continue;
        int r = av_read_frame(fmt_.get(), pkt_.get());
        if (r == AVERROR_EOF) {
            draining_ = true;
            check(avcodec_send_packet(dec_.get(), nullptr), path_, "cannot flush the decoder");
            continue;
        }
        check(r, path_, "cannot read the film (corrupt or truncated)");
        if (pkt_->stream_index == index_) {
            r = avcodec_send_packet(dec_.get(), pkt_.get());
            if (r < 0 && r != AVERROR(EAGAIN)) check(r, path_, "cannot decode the video");
        }
        av_packet_unref(pkt_.get());
    }
    return false;
}

}  // namespace av::ff
