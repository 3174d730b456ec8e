// The picture of a film read from its packets: exact start, end and frame count, whether the
// rate varies, and the rotation a player applies.
#include <algorithm>
#include <cmath>
#include <vector>

extern "C" {
#include <libavutil/display.h>
}

#include "av/film.hpp"
#include "media/ffmpeg_handles.hpp"
#include "media/media_input.hpp"

namespace av {
namespace {

int pick_video_stream(AVFormatContext* fmt, const std::string& path, int stream) {
    if (stream < 0) {
        int best = av_find_best_stream(fmt, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
        if (best < 0) throw Error(path + ": no video stream");
        return best;
    }
    if (stream >= static_cast<int>(fmt->nb_streams))
        throw Error(path + ": there is no stream " + std::to_string(stream) + " (the file has " +
                    std::to_string(fmt->nb_streams) + ")");
    if (fmt->streams[stream]->codecpar->codec_type != AVMEDIA_TYPE_VIDEO)
        throw Error(path + ": stream " + std::to_string(stream) + " is not video");
    return stream;
}

double rotation_of(const AVStream* st) {
    std::size_t size = 0;
    const uint8_t* m = av_stream_get_side_data(st, AV_PKT_DATA_DISPLAYMATRIX, &size);
    if (!m || size < 9 * sizeof(int32_t)) return 0.0;
    double r = av_display_rotation_get(reinterpret_cast<const int32_t*>(m));
    return std::isfinite(r) ? r + 0.0 : 0.0;
}

// Every packet's pts and duration, in the stream's ticks.
struct PacketTimes {
    std::vector<int64_t> pts;
    int64_t end = AV_NOPTS_VALUE;
    bool last_has_duration = true;  // the packet that ends last states how long it lasts
};

PacketTimes read_packet_times(AVFormatContext* fmt, int idx, const std::string& path) {
    PacketTimes t;
    ff::Packet pkt = ff::make_packet(path);
    for (;;) {
        int r = av_read_frame(fmt, pkt.get());
        if (r == AVERROR_EOF) break;
        ff::check(r, path, "cannot read the file (corrupt or truncated)");
        if (pkt->stream_index == idx && pkt->pts != AV_NOPTS_VALUE) {
            t.pts.push_back(pkt->pts);
            const int64_t end = pkt->pts + std::max<int64_t>(pkt->duration, 0);
            if (t.end == AV_NOPTS_VALUE || end > t.end) {
                t.end = end;
                t.last_has_duration = pkt->duration > 0;
            }
        }
        av_packet_unref(pkt.get());
    }
    return t;
}

bool varies(std::vector<int64_t> pts) {
    std::sort(pts.begin(), pts.end());
    if (pts.size() < 3) return false;
    int64_t lo = INT64_MAX, hi = 0;
    for (std::size_t i = 1; i < pts.size(); ++i) {
        lo = std::min(lo, pts[i] - pts[i - 1]);
        hi = std::max(hi, pts[i] - pts[i - 1]);
    }
    return hi - lo > 1;
}

}  // namespace

FilmVideo probe_film_video(const std::string& path, int stream) {
    ff::InputFormat fmt = ff::open_media_input(path);
    FilmVideo v;
    v.stream = pick_video_stream(fmt.get(), path, stream);
    const AVStream* st = fmt->streams[v.stream];
    v.codec = avcodec_get_name(st->codecpar->codec_id);
    v.width = st->codecpar->width;
    v.height = st->codecpar->height;
    v.rotation = rotation_of(st);
    if (st->avg_frame_rate.num > 0 && st->avg_frame_rate.den > 0)
        v.fps = Rational{st->avg_frame_rate.num, st->avg_frame_rate.den};
    for (unsigned i = 0; i < fmt->nb_streams; ++i)
        if (static_cast<int>(i) != v.stream) fmt->streams[i]->discard = AVDISCARD_ALL;
    const PacketTimes t = read_packet_times(fmt.get(), v.stream, path);
    if (t.pts.empty()) throw Error(path + ": video stream " + std::to_string(v.stream) + " has no frames");
    if (st->nb_frames > 0 && static_cast<int64_t>(t.pts.size()) < st->nb_frames)
        throw Error(path + ": truncated: " + std::to_string(t.pts.size()) + " of the " +
                    std::to_string(st->nb_frames) + " video frames the file states");
    v.frames = static_cast<long long>(t.pts.size());
    const int64_t first = *std::min_element(t.pts.begin(), t.pts.end());
    // Packets without durations (some muxers write none): the last frame lasts as long as the
    // one before it.
    int64_t end = t.end;
    if (!t.last_has_duration && t.pts.size() > 1) {
        std::vector<int64_t> sorted = t.pts;
        std::sort(sorted.begin(), sorted.end());
        end += sorted.back() - sorted[sorted.size() - 2];
    }
    v.start_seconds = ff::seconds(first, st->time_base, 0.0);
    v.seconds = ff::seconds(end - first, st->time_base, 0.0);
    v.variable_rate = varies(t.pts);
    if (v.fps.num <= 0 && v.seconds > 0)
        v.fps = Rational{static_cast<int>(std::lround(v.frames / v.seconds)), 1};
    return v;
}

}  // namespace av
