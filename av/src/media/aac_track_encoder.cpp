#include "media/aac_track_encoder.hpp"

#include <algorithm>
#include <cmath>

namespace av::ff {

AacTrackEncoder::AacTrackEncoder(OutputContainer& out, const warp::Track& track, const AacTrackParams& p)
    : out_(out), track_(track) {
    const std::string& path = out.path();
    const int channels = static_cast<int>(track.channel_count());
    const int rate = static_cast<int>(std::lround(track.rate));
    if (channels < 1 || channels > 8)
        throw Error(path + ": " + std::to_string(channels) + " audio channels (AAC holds 1 to 8)");
    if (rate <= 0 || track.frames() == 0) throw Error(path + ": an audio track has no samples");
    const AVCodec* codec = avcodec_find_encoder(AV_CODEC_ID_AAC);
    if (!codec) throw Error(path + ": no AAC encoder in this FFmpeg");
    enc_.reset(avcodec_alloc_context3(codec));
    if (!enc_) throw Error(path + ": out of memory allocating the audio encoder");
    enc_->sample_fmt = AV_SAMPLE_FMT_FLTP;
    enc_->sample_rate = rate;
    av_channel_layout_default(&enc_->ch_layout, channels);
    enc_->bit_rate = static_cast<int64_t>(p.bitrate_per_channel) * channels;
    enc_->time_base = AVRational{1, rate};
    if (out.wants_global_header()) enc_->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    check(avcodec_open2(enc_.get(), codec, nullptr), path,
          "cannot open the AAC encoder at " + std::to_string(rate) + " Hz");
    if (enc_->frame_size > 0) frame_size_ = enc_->frame_size;

    stream_ = out.add_stream();
    check(avcodec_parameters_from_context(stream_->codecpar, enc_.get()), path,
          "cannot set the audio stream parameters");
    stream_->time_base = enc_->time_base;
    if (!p.language.empty()) av_dict_set(&stream_->metadata, "language", p.language.c_str(), 0);
    if (!p.title.empty()) {
        av_dict_set(&stream_->metadata, "title", p.title.c_str(), 0);
        av_dict_set(&stream_->metadata, "handler_name", p.title.c_str(), 0);
    }
    start_pts_ = std::llround(p.start_seconds * rate);

    frame_ = make_frame(path);
    frame_->format = AV_SAMPLE_FMT_FLTP;
    frame_->sample_rate = rate;
    frame_->nb_samples = frame_size_;
    check(av_channel_layout_copy(&frame_->ch_layout, &enc_->ch_layout), path,
          "cannot copy the channel layout");
    check(av_frame_get_buffer(frame_.get(), 0), path, "cannot allocate an audio frame");
    pkt_ = make_packet(path);
}

void AacTrackEncoder::send(const AVFrame* frame) {
    check(avcodec_send_frame(enc_.get(), frame), out_.path(), "audio encoding failed");
    for (;;) {
        int r = avcodec_receive_packet(enc_.get(), pkt_.get());
        if (r == AVERROR(EAGAIN) || r == AVERROR_EOF) return;
        check(r, out_.path(), "audio encoding failed");
        av_packet_rescale_ts(pkt_.get(), enc_->time_base, stream_->time_base);
        pkt_->stream_index = stream_->index;
        out_.write(pkt_.get());
    }
}

void AacTrackEncoder::encode_until(double seconds) {
    const long long total = samples();
    const double rate = track_.rate;
    while (sent_ < total && static_cast<double>(start_pts_ + sent_) / rate < seconds) {
        const int n = static_cast<int>(std::min<long long>(frame_size_, total - sent_));
        check(av_frame_make_writable(frame_.get()), out_.path(), "cannot reuse an audio frame");
        frame_->nb_samples = n;
        for (std::size_t c = 0; c < track_.channel_count(); ++c) {
            auto* dst = reinterpret_cast<float*>(frame_->extended_data[c]);
            std::copy_n(track_.channels[c].data() + sent_, n, dst);
        }
        frame_->pts = start_pts_ + sent_;
        sent_ += n;
        send(frame_.get());
    }
}

void AacTrackEncoder::finish() {
    encode_until(1e300);
    send(nullptr);
}

}  // namespace av::ff
