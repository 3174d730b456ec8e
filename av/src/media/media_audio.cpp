#include "av/media_audio.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "media/ffmpeg_handles.hpp"
#include "media/media_input.hpp"

namespace av {
namespace {

// Matroska states per-track durations only as a "DURATION" tag ("HH:MM:SS.nnnnnnnnn").
double tag_duration(const AVStream* st) {
    const AVDictionaryEntry* e = av_dict_get(st->metadata, "DURATION", nullptr, 0);
    if (!e) return 0.0;
    int h = 0, m = 0;
    double s = 0.0;
    if (std::sscanf(e->value, "%d:%d:%lf", &h, &m, &s) != 3) return 0.0;
    return h * 3600.0 + m * 60.0 + s;
}

// Whether FFmpeg read the durations from the file rather than guessing them from the
// bitrate (MP3 without a Xing header, raw ADTS): only read ones may trim or flag truncation.
bool durations_are_stated(const AVFormatContext* fmt) {
    return fmt->duration_estimation_method != AVFMT_DURATION_FROM_BITRATE;
}

double stream_seconds(const AVStream* st) {
    double d = ff::seconds(st->duration, st->time_base, 0.0);
    if (d > 0.0) return d;
    // FFmpeg's Matroska muxer writes the stream's end time as DURATION; a stream shifted
    // to start later (video beside AAC's priming) starts at start_time.
    double end = tag_duration(st);
    double start = ff::seconds(st->start_time, st->time_base, 0.0);
    return end > 0.0 ? end - std::max(0.0, start) : 0.0;
}

double container_seconds(const AVFormatContext* fmt) {
    return fmt->duration == AV_NOPTS_VALUE ? 0.0 : static_cast<double>(fmt->duration) / AV_TIME_BASE;
}

const char* type_name(AVMediaType t) {
    const char* s = av_get_media_type_string(t);
    return s ? s : "unknown";
}

// Converts every decoded frame to planar float at the stream's rate and channel count,
// appending to the track. Rebuilt whenever the decoder's output format changes mid-stream.
class Converter {
public:
    Converter(const std::string& path, const AVChannelLayout& layout, int rate, warp::Track& out)
        : path_(path), out_(out), rate_(rate) {
        out_layout_.assign_usable(layout);
        out_.rate = rate;
        out_.channels.assign(static_cast<std::size_t>(out_layout_.channels()), {});
    }

    void push(const AVFrame* f) {
        if (!swr_ || f->format != in_format_ || f->sample_rate != in_rate_ ||
            av_channel_layout_compare(&f->ch_layout, in_layout_.get()) != 0)
            rebuild(f);
        convert(const_cast<const uint8_t**>(f->extended_data), f->nb_samples);
    }

    // Room for the frames the file states, so the track is not grown by doubling: each
    // regrowth holds the old and the new buffer at once, well over twice the track's size.
    void reserve(std::size_t frames) {
        for (auto& ch : out_.channels) ch.reserve(frames);
    }

    // Resampler delay, only non-zero when the input rate changed mid-stream.
    void drain() {
        if (swr_) convert(nullptr, 0);
    }

private:
    void rebuild(const AVFrame* f) {
        if (swr_) drain();
        in_layout_.assign_usable(f->ch_layout);
        in_format_ = f->format;
        in_rate_ = f->sample_rate > 0 ? f->sample_rate : rate_;
        SwrContext* raw = nullptr;
        ff::check(swr_alloc_set_opts2(&raw, out_layout_.get(), AV_SAMPLE_FMT_FLTP, rate_, in_layout_.get(),
                                      static_cast<AVSampleFormat>(in_format_), in_rate_, 0, nullptr),
                  path_, "cannot set up sample conversion");
        swr_.reset(raw);
        ff::check(swr_init(raw), path_, "cannot set up sample conversion");
    }

    void convert(const uint8_t** in, int in_samples) {
        int room = swr_get_out_samples(swr_.get(), in_samples);
        if (room <= 0) return;
        std::size_t at = out_.frames();
        std::vector<uint8_t*> dst(out_.channels.size());
        for (std::size_t c = 0; c < dst.size(); ++c) {
            out_.channels[c].resize(at + static_cast<std::size_t>(room));
            dst[c] = reinterpret_cast<uint8_t*>(out_.channels[c].data() + at);
        }
        int got = ff::check(swr_convert(swr_.get(), dst.data(), room, in, in_samples), path_,
                            "sample conversion failed");
        for (auto& ch : out_.channels) ch.resize(at + static_cast<std::size_t>(got));
    }

    const std::string& path_;
    warp::Track& out_;
    int rate_;
    ff::ChannelLayout out_layout_, in_layout_;
    int in_format_ = -1, in_rate_ = 0;
    ff::Swr swr_;
};

void drop_front(warp::Track& t, std::size_t n) {
    n = std::min(n, t.frames());
    for (auto& ch : t.channels) ch.erase(ch.begin(), ch.begin() + static_cast<std::ptrdiff_t>(n));
}

void keep_front(warp::Track& t, std::size_t n) {
    for (auto& ch : t.channels)
        if (ch.size() > n) ch.resize(n);
}

// The audio stream to decode (the best one for stream_index < 0); every other is discarded.
int pick_audio_stream(AVFormatContext* fmt, const std::string& path, int stream_index) {
    int idx = stream_index;
    if (stream_index < 0) {
        idx = av_find_best_stream(fmt, AVMEDIA_TYPE_AUDIO, -1, -1, nullptr, 0);
        if (idx < 0) throw Error(path + ": no audio stream");
    } else if (static_cast<unsigned>(stream_index) >= fmt->nb_streams) {
        throw Error(path + ": no stream " + std::to_string(stream_index) + " (the file has " +
                    std::to_string(fmt->nb_streams) + ")");
    } else if (fmt->streams[idx]->codecpar->codec_type != AVMEDIA_TYPE_AUDIO) {
        throw Error(path + ": stream " + std::to_string(idx) + " is " +
                    type_name(fmt->streams[idx]->codecpar->codec_type) + ", not audio");
    }
    for (unsigned i = 0; i < fmt->nb_streams; ++i)
        if (static_cast<int>(i) != idx) fmt->streams[i]->discard = AVDISCARD_ALL;
    return idx;
}

ff::CodecContext open_decoder(const AVCodec* codec, const AVStream* st, const std::string& path, int idx) {
    ff::CodecContext dec(avcodec_alloc_context3(codec));
    if (!dec) throw Error(path + ": out of memory allocating a decoder");
    ff::check(avcodec_parameters_to_context(dec.get(), st->codecpar), path, "bad audio parameters");
    // Needed so the decoder can shift timestamps when it drops priming (skip_samples).
    dec->pkt_timebase = st->time_base;
    ff::check(avcodec_open2(dec.get(), codec, nullptr), path,
              std::string("cannot open the ") + codec->name + " decoder");
    if (dec->sample_rate <= 0 || dec->ch_layout.nb_channels <= 0)
        throw Error(path + ": audio stream " + std::to_string(idx) +
                    " states no sample rate or channel count");
    return dec;
}

// Reads every packet of stream idx through the decoder into the converter; returns the first
// decoded frame's pts (AV_NOPTS_VALUE if it had none). Throws if the stream has no data.
int64_t decode_all(AVFormatContext* fmt, AVCodecContext* dec, Converter& conv, const std::string& path,
                   int idx) {
    const AVStream* st = fmt->streams[idx];
    ff::Packet pkt = ff::make_packet(path);
    ff::Frame frame = ff::make_frame(path);
    int64_t first_pts = AV_NOPTS_VALUE;
    bool any_frame = false;
    auto receive_all = [&] {
        for (;;) {
            int r = avcodec_receive_frame(dec, frame.get());
            if (r == AVERROR(EAGAIN) || r == AVERROR_EOF) return;
            ff::check(r, path, "corrupt audio data");
            if (!any_frame) first_pts = frame->pts;
            any_frame = true;
            conv.push(frame.get());
            av_frame_unref(frame.get());
        }
    };
    for (;;) {
        int r = av_read_frame(fmt, pkt.get());
        if (r == AVERROR_EOF) break;
        ff::check(r, path, "read error");
        if (pkt->stream_index == idx) {
            if (pkt->flags & AV_PKT_FLAG_CORRUPT) {
                double at = ff::seconds(pkt->pts, st->time_base, 0.0);
                av_packet_unref(pkt.get());
                throw Error(path + ": corrupt or truncated audio data at " + std::to_string(at) + " s");
            }
            r = avcodec_send_packet(dec, pkt.get());
            av_packet_unref(pkt.get());
            ff::check(r, path, "corrupt audio data");
            receive_all();
        } else {
            av_packet_unref(pkt.get());
        }
    }
    ff::check(avcodec_send_packet(dec, nullptr), path, "cannot flush the decoder");
    receive_all();
    conv.drain();
    if (!any_frame) throw Error(path + ": audio stream " + std::to_string(idx) + " has no data");
    return first_pts;
}

// Cuts the decoded track to what the file states: priming before the start time, padding
// after the stated duration; sets the result's stream duration.
void trim_to_stated(DecodedAudio& result, const AVFormatContext* fmt, const AVStream* st, int64_t first_pts,
                    int rate, const std::string& path) {
    warp::Track& track = result.track;
    // Priming the demuxer did not flag for skipping shows as samples before the start time.
    int64_t start_ts = st->start_time == AV_NOPTS_VALUE ? 0 : st->start_time;
    if (first_pts != AV_NOPTS_VALUE && first_pts < start_ts) {
        double early = static_cast<double>(start_ts - first_pts) * av_q2d(st->time_base);
        drop_front(track, static_cast<std::size_t>(std::llround(early * rate)));
    }

    double stated = stream_seconds(st);
    if (stated <= 0.0 && container_seconds(fmt) > 0.0)
        stated = container_seconds(fmt) - std::max(0.0, result.start_time);
    result.stream_duration = stated > 0.0 ? stated : 0.0;
    if (stated > 0.0 && durations_are_stated(fmt)) {
        auto want = static_cast<std::size_t>(std::llround(stated * rate));
        double missing = stated - track.seconds();
        // A truncated file decodes short without any error from FFmpeg; half a file is not
        // a usable input, but a codec's last partial frame is.
        if (missing > 0.1 && missing > 0.01 * stated)
            throw Error(path + ": truncated: decoded " + std::to_string(track.seconds()) + " s of the " +
                        std::to_string(stated) + " s the file states");
        keep_front(track, want);  // end padding of the last codec frame
        // FFmpeg's Ogg demuxer discards 128 samples too many at the end of a Vorbis stream
        // (`ffmpeg -i` decodes the same); a few ms of silence restore the stated length.
        if (st->codecpar->codec_id == AV_CODEC_ID_VORBIS && result.container == "ogg" &&
            track.frames() < want && missing < 0.01)
            for (auto& ch : track.channels) ch.resize(want, 0.0f);
    }
}

// The frames the stream states it has (0 when it states nothing believable), with a second
// to spare for priming and the last codec frame's padding.
std::size_t stated_frames(const AVFormatContext* fmt, const AVStream* st, int rate) {
    constexpr double kMaxReservedSeconds = 6 * 3600.0;
    double stated = stream_seconds(st);
    if (stated <= 0.0) stated = container_seconds(fmt);
    if (!durations_are_stated(fmt) || !(stated > 0.0) || stated > kMaxReservedSeconds) return 0;
    return static_cast<std::size_t>(std::llround((stated + 1.0) * rate));
}

}  // namespace

DecodedAudio decode_audio(const std::string& path, int stream_index) {
    ff::InputFormat fmt = ff::open_media_input(path);
    const int idx = pick_audio_stream(fmt.get(), path, stream_index);
    AVStream* st = fmt->streams[idx];

    const AVCodec* codec = avcodec_find_decoder(st->codecpar->codec_id);
    if (!codec)
        throw Error(path + ": no decoder for audio codec '" + avcodec_get_name(st->codecpar->codec_id) + "'");
    ff::CodecContext dec = open_decoder(codec, st, path, idx);

    DecodedAudio result;
    result.codec = codec->name;
    result.container = fmt->iformat->name;
    result.start_time = ff::seconds(st->start_time, st->time_base, 0.0);
    const int rate = dec->sample_rate;
    Converter conv(path, dec->ch_layout, rate, result.track);
    conv.reserve(stated_frames(fmt.get(), st, rate));
    const int64_t first_pts = decode_all(fmt.get(), dec.get(), conv, path, idx);
    trim_to_stated(result, fmt.get(), st, first_pts, rate, path);
    return result;
}

void quiet_ffmpeg_log() { av_log_set_level(AV_LOG_QUIET); }

MediaInfo probe_media(const std::string& path) {
    ff::InputFormat fmt = ff::open_media_input(path);
    MediaInfo info;
    info.container = fmt->iformat->name;
    info.container_duration = container_seconds(fmt.get());
    int best_audio = av_find_best_stream(fmt.get(), AVMEDIA_TYPE_AUDIO, -1, -1, nullptr, 0);
    int best_video = av_find_best_stream(fmt.get(), AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
    for (unsigned i = 0; i < fmt->nb_streams; ++i) {
        const AVStream* st = fmt->streams[i];
        const AVCodecParameters* par = st->codecpar;
        MediaStream s;
        s.index = static_cast<int>(i);
        s.type = type_name(par->codec_type);
        s.codec = avcodec_get_name(par->codec_id);
        s.start_time = ff::seconds(st->start_time, st->time_base, 0.0);
        s.duration = stream_seconds(st);
        if (const AVDictionaryEntry* lang = av_dict_get(st->metadata, "language", nullptr, 0))
            s.language = lang->value;
        if (par->codec_type == AVMEDIA_TYPE_AUDIO) {
            s.sample_rate = par->sample_rate;
            s.channels = par->ch_layout.nb_channels;
            s.is_default = s.index == best_audio;
            if (s.is_default) info.audio_duration = s.duration;
        } else if (par->codec_type == AVMEDIA_TYPE_VIDEO) {
            s.width = par->width;
            s.height = par->height;
            if (st->avg_frame_rate.num > 0 && st->avg_frame_rate.den > 0) s.fps = av_q2d(st->avg_frame_rate);
            s.is_default = s.index == best_video;
            if (s.is_default) info.video_duration = s.duration;
        }
        info.streams.push_back(s);
    }
    return info;
}

}  // namespace av
