// A film's picture retimed by a TimeMap: output frame k shows the input at map⁻¹(t_k), decoded,
// picked (or blended) and encoded one frame at a time; the audio tracks, warped by the same map
// beforehand, encoded beside it.
#include <cmath>
#include <memory>
#include <vector>

#include "av/film.hpp"
#include "media/aac_track_encoder.hpp"
#include "media/output_container.hpp"
#include "media/picture_window.hpp"
#include "media/video_frames.hpp"
#include "media/x264_encoder.hpp"

namespace av {
namespace {

// (1 - w) a + w b, plane by plane, into `out` (yuv420p, the same size).
void blend_into(const AVFrame* a, const AVFrame* b, double w, AVFrame* out) {
    const int weight = static_cast<int>(std::lround(w * 256.0));
    for (int plane = 0; plane < 3; ++plane) {
        const int width = plane == 0 ? out->width : out->width / 2;
        const int height = plane == 0 ? out->height : out->height / 2;
        for (int y = 0; y < height; ++y) {
            const uint8_t* pa = a->data[plane] + y * a->linesize[plane];
            const uint8_t* pb = b->data[plane] + y * b->linesize[plane];
            uint8_t* po = out->data[plane] + y * out->linesize[plane];
            for (int x = 0; x < width; ++x)
                po[x] = static_cast<uint8_t>((pa[x] * (256 - weight) + pb[x] * weight + 128) >> 8);
        }
    }
}

using Encoders = std::vector<std::unique_ptr<ff::AacTrackEncoder>>;

Encoders add_audio(ff::OutputContainer& out, const FilmRetimeParams& p) {
    Encoders encoders;
    for (const FilmAudioTrack& t : p.audio) {
        ff::AacTrackParams ap;
        ap.language = t.language;
        ap.title = t.title;
        if (p.audio_bitrate > 0) ap.bitrate_per_channel = p.audio_bitrate;
        encoders.push_back(std::make_unique<ff::AacTrackEncoder>(out, t.audio, ap));
    }
    return encoders;
}

void copy_display_matrix(const AVStream* src, AVStream* dst, const std::string& path) {
    std::size_t size = 0;
    const uint8_t* m = av_stream_get_side_data(src, AV_PKT_DATA_DISPLAYMATRIX, &size);
    if (!m) return;
    uint8_t* data = av_stream_new_side_data(dst, AV_PKT_DATA_DISPLAYMATRIX, size);
    if (!data) throw Error(path + ": out of memory copying the rotation");
    std::copy(m, m + size, data);
}

struct RetimeLoop {
    const FilmRetimeParams& p;
    ff::PictureWindow& window;
    ff::X264Encoder& video;
    Encoders& audio;
    ff::Frame blended;

    void run() {
        const double frame_seconds = static_cast<double>(p.fps.den) / p.fps.num;
        for (long long k = 0; k < p.frames; ++k) {
            const double start = k * frame_seconds;
            if (p.sampling == FrameSampling::Nearest) {
                // The input frame on screen at the middle of output frame k.
                window.advance_to(p.map.input_of_output(start + 0.5 * frame_seconds));
                video.encode(window.a().frame.get(), k);
            } else {
                encode_blend(p.map.input_of_output(start), k);
            }
            for (auto& e : audio) e->encode_until((k + 1) * frame_seconds);
        }
    }

    void encode_blend(double t, long long k) {
        window.advance_to(t);
        const ff::Picture* b = window.b();
        const double span = b ? b->seconds - window.a().seconds : 0.0;
        const double w = span > 0 ? (t - window.a().seconds) / span : 0.0;
        if (!b || w <= 1.0 / 512) return video.encode(window.a().frame.get(), k);
        if (!blended) {
            blended = ff::make_frame(p.output);
            av_frame_copy_props(blended.get(), window.a().frame.get());
            blended->format = AV_PIX_FMT_YUV420P;
            blended->width = window.a().frame->width;
            blended->height = window.a().frame->height;
            ff::check(av_frame_get_buffer(blended.get(), 0), p.output, "cannot allocate a video frame");
        }
        ff::check(av_frame_make_writable(blended.get()), p.output, "cannot reuse a video frame");
        blend_into(window.a().frame.get(), b->frame.get(), w, blended.get());
        video.encode(blended.get(), k);
    }
};

}  // namespace

FilmWriteResult write_film_retimed(const FilmRetimeParams& p) {
    if (p.fps.num <= 0 || p.fps.den <= 0) throw Error(p.output + ": frame rate must be positive");
    if (p.frames <= 0) throw Error(p.output + ": no video frames to write");
    ff::VideoFrames frames(p.film, p.video_stream);
    ff::OutputContainer out(p.output);
    ff::X264Params vp;
    vp.width = frames.width();
    vp.height = frames.height();
    vp.fps = p.fps;
    vp.crf = p.crf;
    vp.preset = p.preset;
    ff::X264Encoder video(out, vp);
    copy_display_matrix(frames.stream(), video.stream(), p.output);
    Encoders audio = add_audio(out, p);
    out.write_header();

    ff::PictureWindow window(frames);
    RetimeLoop{p, window, video, audio, nullptr}.run();
    video.finish();
    FilmWriteResult result;
    for (auto& e : audio) {
        e->finish();
        result.audio_samples.push_back(e->samples());
    }
    out.finish();
    result.video_frames = p.frames;
    result.video_seconds = static_cast<double>(p.frames) * p.fps.den / p.fps.num;
    return result;
}

}  // namespace av
