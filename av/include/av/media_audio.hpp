#pragma once
// Audio from any container FFmpeg reads (MP4/M4A/MOV with AAC, MKV/WebM/Ogg with Vorbis or
// Opus, MP3, WAV, FLAC…), decoded to the engine's planar float at the stream's own rate, and
// a probe of a media file's streams and durations (for `sync --to REF`).
#include <string>
#include <vector>

#include "warp/track.hpp"

namespace av {

struct DecodedAudio {
    warp::Track track;      // planar float, the stream's own rate and channel count
    std::string codec;      // decoder name, e.g. "aac", "opus", "pcm_s16le"
    std::string container;  // demuxer name, e.g. "mov,mp4,m4a,3gp,3g2,mj2", "matroska,webm"
    // Seconds the file states for this stream (0: not stated). MP3 and Ogg/Opus state the
    // encoded length, encoder delay and padding included; track.seconds() is the content's.
    double stream_duration = 0.0;
    double start_time = 0.0;  // seconds at which the stream starts on the file's timeline
};

// Decodes one audio stream: `stream_index` -1 picks the file's best audio stream, N picks
// stream N (as `ffprobe` numbers them; `--stream N`). Encoder priming (AAC, Opus, MP3) is
// dropped and end padding trimmed, so track.seconds() matches the stated duration.
// Throws av::Error "<path>: <problem>" for unreadable, corrupt or truncated files, "no audio
// stream", or a stream N that does not exist or is not audio.
DecodedAudio decode_audio(const std::string& path, int stream_index = -1);

struct MediaStream {
    int index = 0;
    std::string type;         // "audio", "video", "subtitle", "data", "attachment", "unknown"
    std::string codec;        // codec name, e.g. "h264", "aac"
    double start_time = 0.0;  // seconds
    // Seconds as stated (0 when neither the stream nor its tags state it); for MP3 and
    // Ogg/Opus it includes encoder delay and padding (up to ~50 ms): where an audio file's
    // exact length matters, use decode_audio(...).track.seconds().
    double duration = 0.0;
    int sample_rate = 0;        // audio only
    int channels = 0;           // audio only
    int width = 0, height = 0;  // video only
    double fps = 0.0;           // video only: average frame rate, 0 when unknown
    bool is_default = false;    // the stream FFmpeg would pick for its type
    std::string language;       // the stream's language tag ("eng"), empty when untagged
};

struct MediaInfo {
    std::string container;
    double container_duration = 0.0;  // seconds; 0 when unknown
    double audio_duration = 0.0;      // the default audio stream's; 0 when none
    double video_duration = 0.0;      // the default video stream's; 0 when none
    std::vector<MediaStream> streams;

    // The duration `sync --to` fits to: the longest stream's (the container's when no
    // stream states one).
    double duration() const;
};

// FFmpeg logs warnings ("moov atom not found") to stderr by itself; every failure we report
// already reaches the caller as an av::Error. Process-wide: call once, from main or a test.
void quiet_ffmpeg_log();

// Reads headers (and a little of the data when headers do not say); throws av::Error.
MediaInfo probe_media(const std::string& path);

}  // namespace av
