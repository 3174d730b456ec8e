#pragma once
// Films (MP4/M4V/MOV/MKV) as a stream beside audio and motion (design §12). The picture is never
// LCT-warped: it is either copied packet for packet (a dub laid into a film) or retimed by the
// same TimeMap the audio is warped with (output frame k shows the input at map⁻¹(k / fps)),
// decoded, picked and encoded one frame at a time. Audio given as Tracks is encoded as AAC.
//
// Timeline: film time 0 is the first video frame's presentation time. Audio tracks handed in
// start at film time 0 as well; the streams of a copied film keep their offsets to each other.
#include <string>
#include <vector>

#include "av/mp4_writer.hpp"
#include "av/path_extension.hpp"
#include "warp/time_map.hpp"
#include "warp/track.hpp"

namespace av {

// The picture of a film as its packets say it is (read without decoding).
struct FilmVideo {
    int stream = -1;             // stream index, as ffprobe numbers them
    std::string codec;           // e.g. "h264"
    int width = 0, height = 0;   // coded size
    Rational fps{0, 1};          // average frame rate (num 0: unknown)
    bool variable_rate = false;  // frame durations differ by more than a tick
    long long frames = 0;        // packets of the stream
    double start_seconds = 0.0;  // first frame's presentation time on the file's timeline
    double seconds = 0.0;        // first frame to the end of the last one
    double rotation = 0.0;       // degrees counter-clockwise to display upright (side data)
};

// The video stream `stream` (-1: the file's best), every packet read. Throws av::Error
// "<path>: ..." when there is none, or the file is corrupt or truncated.
FilmVideo probe_film_video(const std::string& path, int stream = -1);

// Whether `path` names a container a film is written to: .mp4, .m4v, .mov, .mkv.
inline bool is_film_path(const std::string& path) {
    const std::string ext = lowercase_extension(path);
    return ext == "mp4" || ext == "m4v" || ext == "mov" || ext == "mkv";
}

struct FilmAudioTrack {
    warp::Track audio;  // planar float
    // Film time of sample 0 (negative: before the first video frame). A retimed film's
    // tracks start with its picture, at 0.
    double start_seconds = 0.0;
    std::string language;  // ISO 639-2 ("eng"), empty: not tagged
    std::string title;     // handler name / track title, empty: none
};

struct FilmWriteResult {
    long long video_frames = 0;
    double video_seconds = 0.0;
    std::vector<long long> audio_samples;  // per written audio track, new ones first
    long long copied_packets = 0;          // packets copied as they were (video and audio)
};

// OUT is `film` with its video packets copied bit for bit (no decode, no re-encode), then the
// tracks of `audio` encoded as AAC, then (keep_original) the film's own audio streams copied.
struct FilmCopyParams {
    std::string film;
    std::string output;  // .mp4/.m4v/.mov/.mkv; written to a temporary, renamed at the end
    std::vector<FilmAudioTrack> audio;
    bool keep_original_audio = false;
    int audio_bitrate = 0;  // bits/s per channel; 0: 96 kb/s
};

FilmWriteResult write_film_copy(const FilmCopyParams& params);

enum class FrameSampling { Nearest, Blend };

// OUT is the film's picture retimed by `map` (film time -> output time) to exactly `frames`
// frames at `fps`, encoded with libx264 in yuv420p, and the tracks of `audio` as AAC.
struct FilmRetimeParams {
    std::string film;
    int video_stream = -1;
    std::string output;
    warp::TimeMap map = warp::TimeMap::from_factor(1.0, 1.0);
    Rational fps{25, 1};
    long long frames = 0;
    FrameSampling sampling = FrameSampling::Nearest;
    int crf = 23;                   // x264's constant rate factor, 0 .. 51
    std::string preset = "medium";  // x264's preset names, ultrafast .. placebo
    std::vector<FilmAudioTrack> audio;
    int audio_bitrate = 0;  // bits/s per channel; 0: 96 kb/s
};

FilmWriteResult write_film_retimed(const FilmRetimeParams& params);

// x264's preset names, fastest first.
inline const std::vector<std::string>& x264_presets() {
    static const std::vector<std::string> names{"ultrafast", "superfast", "veryfast", "faster",   "fast",
                                                "medium",    "slow",      "slower",   "veryslow", "placebo"};
    return names;
}

}  // namespace av
