#include "av/mp4_writer.hpp"

#include <algorithm>
#include <vector>

extern "C" {
#include <libavutil/opt.h>
}

#include "av/atomic_file.hpp"
#include "media/ffmpeg_handles.hpp"

namespace av {

struct Mp4Writer::Impl {
    // Declared first so it is destroyed last: the muxer's file is closed before the
    // temporary is removed.
    std::unique_ptr<AtomicFile> temp;
    Mp4WriterParams p;
    int width = 0, height = 0;
    ff::OutputFormat fmt;
    ff::CodecContext venc, aenc;
    AVStream* vst = nullptr;
    AVStream* ast = nullptr;
    ff::Frame vframe, aframe;
    ff::Packet pkt;
    ff::Sws sws;
    ff::AudioFifo fifo;
    int audio_frame_size = 0;
    int64_t video_frames = 0;
    int64_t audio_sent = 0;  // samples handed to the AAC encoder
    bool finished = false;
    bool broken = false;

    const std::string& path() const { return p.path; }

    void fail_if_unusable() const {
        if (finished) throw Error(path() + ": the MP4 is already finished");
        if (broken) throw Error(path() + ": the MP4 writer failed earlier");
    }

    void open_video() {
        const AVCodec* codec = avcodec_find_encoder_by_name(p.video_codec.c_str());
        if (!codec || codec->type != AVMEDIA_TYPE_VIDEO)
            throw Error(path() + ": video encoder '" + p.video_codec + "' is not available (try mpeg4)");
        venc.reset(avcodec_alloc_context3(codec));
        if (!venc) throw Error(path() + ": out of memory allocating the video encoder");
        venc->width = width;
        venc->height = height;
        venc->pix_fmt = AV_PIX_FMT_YUV420P;
        // libx264 refuses to open without a time base; one tick per frame keeps pts = index.
        venc->time_base = AVRational{p.fps.den, p.fps.num};
        venc->framerate = AVRational{p.fps.num, p.fps.den};
        venc->gop_size = std::max(1, 2 * p.fps.num / p.fps.den);
        venc->color_range = AVCOL_RANGE_MPEG;
        venc->colorspace = AVCOL_SPC_BT709;
        venc->color_primaries = AVCOL_PRI_BT709;
        venc->color_trc = AVCOL_TRC_BT709;
        if (p.video_bitrate > 0) {
            venc->bit_rate = p.video_bitrate;
        } else if (std::string(codec->name) == "libx264") {
            av_opt_set_int(venc->priv_data, "crf", p.crf, 0);
        } else {
            venc->bit_rate =
                std::max<int64_t>(400000, static_cast<int64_t>(0.2 * width * height * p.fps.num / p.fps.den));
        }
        if (std::string(codec->name) == "libx264") {
            av_opt_set(venc->priv_data, "preset", p.x264_preset.c_str(), 0);
            // x264 holds a picture in each lookahead, B-frame and frame-thread slot; beyond 4K
            // UHD one picture is tens of megabytes, so those slots, not what is drawn, would
            // size the memory: such a picture is encoded by one thread with
            // neither lookahead nor B-frames, one picture in flight.
            if (static_cast<int64_t>(width) * height > int64_t{3840} * 2160) {
                venc->thread_count = 1;
                av_opt_set(venc->priv_data, "x264-params", "rc-lookahead=0:sync-lookahead=0:bframes=0", 0);
            }
        }
        // MP4 keeps SPS/PPS (or the MPEG-4 VOL header) in the stream header, not in-band.
        if (fmt->oformat->flags & AVFMT_GLOBALHEADER) venc->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
        ff::check(avcodec_open2(venc.get(), codec, nullptr), path(),
                  "cannot open the " + p.video_codec + " encoder");

        vst = avformat_new_stream(fmt.get(), nullptr);
        if (!vst) throw Error(path() + ": out of memory adding the video stream");
        ff::check(avcodec_parameters_from_context(vst->codecpar, venc.get()), path(),
                  "cannot set the video stream parameters");
        vst->time_base = venc->time_base;  // a hint only: the muxer picks its own
        vst->avg_frame_rate = venc->framerate;

        vframe = ff::make_frame(path());
        vframe->format = AV_PIX_FMT_YUV420P;
        vframe->width = width;
        vframe->height = height;
        ff::check(av_frame_get_buffer(vframe.get(), 0), path(), "cannot allocate a video frame");

        sws.reset(sws_getContext(width, height, AV_PIX_FMT_RGBA, width, height, AV_PIX_FMT_YUV420P,
                                 SWS_BICUBIC | SWS_ACCURATE_RND, nullptr, nullptr, nullptr));
        if (!sws) throw Error(path() + ": cannot set up RGBA to yuv420p conversion");
        // Full-range RGB in, limited-range BT.709 out, matching the tags set above.
        const int* bt709 = sws_getCoefficients(SWS_CS_ITU709);
        sws_setColorspaceDetails(sws.get(), bt709, 1, bt709, 0, 0, 1 << 16, 1 << 16);
    }

    void open_audio() {
        const AVCodec* codec = avcodec_find_encoder(AV_CODEC_ID_AAC);
        if (!codec) throw Error(path() + ": no AAC encoder in this FFmpeg");
        aenc.reset(avcodec_alloc_context3(codec));
        if (!aenc) throw Error(path() + ": out of memory allocating the audio encoder");
        aenc->sample_fmt = AV_SAMPLE_FMT_FLTP;
        aenc->sample_rate = p.audio_rate;
        av_channel_layout_default(&aenc->ch_layout, p.audio_channels);
        aenc->bit_rate = p.audio_bitrate > 0 ? p.audio_bitrate : 64000 * p.audio_channels;
        aenc->time_base = AVRational{1, p.audio_rate};
        if (fmt->oformat->flags & AVFMT_GLOBALHEADER) aenc->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
        ff::check(avcodec_open2(aenc.get(), codec, nullptr), path(),
                  "cannot open the AAC encoder at " + std::to_string(p.audio_rate) + " Hz");
        audio_frame_size = (codec->capabilities & AV_CODEC_CAP_VARIABLE_FRAME_SIZE) || aenc->frame_size <= 0
                               ? 1024
                               : aenc->frame_size;

        ast = avformat_new_stream(fmt.get(), nullptr);
        if (!ast) throw Error(path() + ": out of memory adding the audio stream");
        ff::check(avcodec_parameters_from_context(ast->codecpar, aenc.get()), path(),
                  "cannot set the audio stream parameters");
        ast->time_base = aenc->time_base;

        fifo.reset(av_audio_fifo_alloc(AV_SAMPLE_FMT_FLTP, p.audio_channels, 4 * audio_frame_size));
        if (!fifo) throw Error(path() + ": out of memory allocating the audio queue");
        aframe = ff::make_frame(path());
        aframe->format = AV_SAMPLE_FMT_FLTP;
        aframe->sample_rate = p.audio_rate;
        aframe->nb_samples = audio_frame_size;
        ff::check(av_channel_layout_copy(&aframe->ch_layout, &aenc->ch_layout), path(),
                  "cannot copy the channel layout");
        ff::check(av_frame_get_buffer(aframe.get(), 0), path(), "cannot allocate an audio frame");
    }

    // Sends `frame` (nullptr: flush) and muxes every packet that comes out.
    void encode(AVCodecContext* enc, AVStream* st, const AVFrame* frame) {
        ff::check(avcodec_send_frame(enc, frame), path(), "encoding failed");
        for (;;) {
            int r = avcodec_receive_packet(enc, pkt.get());
            if (r == AVERROR(EAGAIN) || r == AVERROR_EOF) return;
            ff::check(r, path(), "encoding failed");
            // libx264 leaves packet durations at 0; the muxer then gives the last frame no
            // time and players drop it. One tick of the encoder time base is one frame.
            if (enc == venc.get() && pkt->duration <= 0) pkt->duration = 1;
            // The header fixed the stream's own time base (MP4: e.g. 1/15360).
            av_packet_rescale_ts(pkt.get(), enc->time_base, st->time_base);
            pkt->stream_index = st->index;
            ff::check(av_interleaved_write_frame(fmt.get(), pkt.get()), path(), "write failed");
        }
    }

    // The audio sample at which the video written so far ends.
    int64_t video_end_sample() const {
        return av_rescale(video_frames, static_cast<int64_t>(p.audio_rate) * p.fps.den, p.fps.num);
    }

    // Encodes queued audio up to `limit` samples in all; only whole AAC frames unless `last`.
    void encode_audio_until(int64_t limit, bool last) {
        for (;;) {
            int64_t room = limit - audio_sent;
            int n =
                static_cast<int>(std::min<int64_t>({room, audio_frame_size, av_audio_fifo_size(fifo.get())}));
            if (n <= 0 || (n < audio_frame_size && !last)) return;
            ff::check(av_frame_make_writable(aframe.get()), path(), "cannot reuse an audio frame");
            aframe->nb_samples = n;
            if (av_audio_fifo_read(fifo.get(), reinterpret_cast<void**>(aframe->extended_data), n) != n)
                throw Error(path() + ": audio queue read failed");
            aframe->pts = audio_sent;
            audio_sent += n;
            encode(aenc.get(), ast, aframe.get());
        }
    }

    void queue_silence(int64_t samples) {
        std::vector<float> zeros(static_cast<std::size_t>(audio_frame_size), 0.0f);
        std::vector<void*> planes(static_cast<std::size_t>(p.audio_channels), zeros.data());
        while (samples > 0) {
            int n = static_cast<int>(std::min<int64_t>(samples, audio_frame_size));
            if (av_audio_fifo_write(fifo.get(), planes.data(), n) != n)
                throw Error(path() + ": out of memory queueing audio");
            samples -= n;
        }
    }
};

Mp4Writer::Mp4Writer(const Mp4WriterParams& params) : impl_(std::make_unique<Impl>()) {
    Impl& m = *impl_;
    m.p = params;
    const std::string& path = params.path;
    if (params.fps.num <= 0 || params.fps.den <= 0) throw Error(path + ": frame rate must be positive");
    m.width = params.width & ~1;
    m.height = params.height & ~1;
    if (m.width < 2 || m.height < 2)
        throw Error(path + ": video size " + std::to_string(params.width) + "x" +
                    std::to_string(params.height) + " is too small");
    if (params.audio_channels < 0 || params.audio_channels > 8)
        throw Error(path + ": " + std::to_string(params.audio_channels) +
                    " audio channels (AAC in MP4: 1 to 8)");
    if (params.audio_channels > 0 && params.audio_rate <= 0)
        throw Error(path + ": audio sample rate must be positive");

    m.temp = std::make_unique<AtomicFile>(path);
    AVFormatContext* raw = nullptr;
    // The temporary's name does not end in .mp4, so the muxer is named, not guessed.
    ff::check(avformat_alloc_output_context2(&raw, nullptr, "mp4", m.temp->temp_path().c_str()), path,
              "cannot set up the MP4 muxer");
    m.fmt.reset(raw);
    m.pkt = ff::make_packet(path);
    m.open_video();
    if (params.audio_channels > 0) m.open_audio();

    ff::check(avio_open(&m.fmt->pb, m.temp->temp_path().c_str(), AVIO_FLAG_WRITE), path,
              "cannot write " + m.temp->temp_path());
    AVDictionary* opts = nullptr;
    // moov before mdat, so a browser can start playing before the whole file has arrived.
    av_dict_set(&opts, "movflags", "+faststart", 0);
    int r = avformat_write_header(m.fmt.get(), &opts);
    av_dict_free(&opts);
    ff::check(r, path, "cannot write the MP4 header");
}

Mp4Writer::~Mp4Writer() = default;

int Mp4Writer::width() const { return impl_->width; }
int Mp4Writer::height() const { return impl_->height; }
int64_t Mp4Writer::video_frames_written() const { return impl_->video_frames; }

void Mp4Writer::write_video_frame(const uint8_t* rgba, int stride) {
    Impl& m = *impl_;
    m.fail_if_unusable();
    if (stride < 4 * m.width)
        throw Error(m.path() + ": RGBA stride " + std::to_string(stride) + " is less than 4 x " +
                    std::to_string(m.width));
    try {
        ff::check(av_frame_make_writable(m.vframe.get()), m.path(), "cannot reuse a video frame");
        const uint8_t* src[1] = {rgba};
        const int src_stride[1] = {stride};
        sws_scale(m.sws.get(), src, src_stride, 0, m.height, m.vframe->data, m.vframe->linesize);
        m.vframe->pts = m.video_frames++;
        m.encode(m.venc.get(), m.vst, m.vframe.get());
        if (m.aenc) m.encode_audio_until(m.video_end_sample(), false);
    } catch (...) {
        m.broken = true;
        throw;
    }
}

void Mp4Writer::write_audio(const float* const* planar, int frames) {
    Impl& m = *impl_;
    m.fail_if_unusable();
    if (!m.aenc) throw Error(m.path() + ": this MP4 has no audio stream");
    if (frames <= 0) return;
    std::vector<void*> planes(static_cast<std::size_t>(m.p.audio_channels));
    for (int c = 0; c < m.p.audio_channels; ++c) planes[c] = const_cast<float*>(planar[c]);
    if (av_audio_fifo_write(m.fifo.get(), planes.data(), frames) != frames) {
        m.broken = true;
        throw Error(m.path() + ": out of memory queueing audio");
    }
    try {
        m.encode_audio_until(m.video_end_sample(), false);
    } catch (...) {
        m.broken = true;
        throw;
    }
}

void Mp4Writer::finish() {
    Impl& m = *impl_;
    m.fail_if_unusable();
    if (m.video_frames == 0) throw Error(m.path() + ": no video frames to write");
    try {
        if (m.aenc) {
            // Audio ends with the video: silence fills a short soundtrack; a long one is cut.
            int64_t end = m.video_end_sample();
            int64_t queued = m.audio_sent + av_audio_fifo_size(m.fifo.get());
            if (queued < end) m.queue_silence(end - queued);
            m.encode_audio_until(end, true);
            m.encode(m.aenc.get(), m.ast, nullptr);
        }
        m.encode(m.venc.get(), m.vst, nullptr);
        ff::check(av_write_trailer(m.fmt.get()), m.path(), "cannot finish the MP4");
        ff::check(avio_closep(&m.fmt->pb), m.path(), "cannot close " + m.temp->temp_path());
        m.temp->commit();
        m.finished = true;
    } catch (...) {
        m.broken = true;
        throw;
    }
}

}  // namespace av
