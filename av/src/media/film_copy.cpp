// A dub laid into a film: the video packets copied as they are (the picture is never decoded),
// the new audio encoded, the film's own audio optionally copied after it.
#include <memory>
#include <vector>

#include "av/film.hpp"
#include "media/aac_track_encoder.hpp"
#include "media/ffmpeg_handles.hpp"
#include "media/media_input.hpp"
#include "media/output_container.hpp"
#include "media/stream_copy.hpp"

namespace av {
namespace {

using Encoders = std::vector<std::unique_ptr<ff::AacTrackEncoder>>;

Encoders add_audio_tracks(ff::OutputContainer& out, const std::vector<FilmAudioTrack>& tracks, double start,
                          int bitrate) {
    Encoders encoders;
    for (const FilmAudioTrack& t : tracks) {
        ff::AacTrackParams p;
        p.language = t.language;
        p.title = t.title;
        p.start_seconds = start + t.start_seconds;
        if (bitrate > 0) p.bitrate_per_channel = bitrate;
        encoders.push_back(std::make_unique<ff::AacTrackEncoder>(out, t.audio, p));
    }
    return encoders;
}

// Reads every packet; each one of a copied stream goes out with its timestamps rescaled, after
// the new audio has caught up with it.
long long copy_packets(AVFormatContext* in, ff::OutputContainer& out, const std::vector<AVStream*>& map,
                       Encoders& encoders, const std::string& path) {
    ff::Packet pkt = ff::make_packet(path);
    long long copied = 0;
    for (;;) {
        int r = av_read_frame(in, pkt.get());
        if (r == AVERROR_EOF) break;
        ff::check(r, path, "cannot read the film (corrupt or truncated)");
        AVStream* dst = map[pkt->stream_index];
        if (!dst) {
            av_packet_unref(pkt.get());
            continue;
        }
        const AVStream* src = in->streams[pkt->stream_index];
        const int64_t ts = pkt->dts != AV_NOPTS_VALUE ? pkt->dts : pkt->pts;
        const double t = ff::seconds(ts, src->time_base, 0.0);
        for (auto& e : encoders) e->encode_until(t);
        av_packet_rescale_ts(pkt.get(), src->time_base, dst->time_base);
        pkt->stream_index = dst->index;
        pkt->pos = -1;
        out.write(pkt.get());  // takes the packet's reference
        ++copied;
    }
    return copied;
}

}  // namespace

FilmWriteResult write_film_copy(const FilmCopyParams& params) {
    const FilmVideo video = probe_film_video(params.film);
    ff::InputFormat in = ff::open_media_input(params.film);
    ff::OutputContainer out(params.output);
    std::vector<AVStream*> map(in->nb_streams, nullptr);
    map[video.stream] = ff::add_copied_stream(out, in.get(), video.stream);
    Encoders encoders = add_audio_tracks(out, params.audio, video.start_seconds, params.audio_bitrate);
    for (unsigned i = 0; i < in->nb_streams; ++i) {
        const bool audio = in->streams[i]->codecpar->codec_type == AVMEDIA_TYPE_AUDIO;
        if (audio && params.keep_original_audio)
            map[i] = ff::add_copied_stream(out, in.get(), static_cast<int>(i));
        if (!map[i]) in->streams[i]->discard = AVDISCARD_ALL;
    }
    out.write_header();

    FilmWriteResult result;
    result.copied_packets = copy_packets(in.get(), out, map, encoders, params.film);
    for (auto& e : encoders) {
        e->finish();
        result.audio_samples.push_back(e->samples());
    }
    out.finish();
    result.video_frames = video.frames;
    result.video_seconds = video.seconds;
    return result;
}

}  // namespace av
