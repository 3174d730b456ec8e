#pragma once
// The one entry point for audio input: whatever file the user gives, the audio in it.
// libsndfile first for what it reads (it keeps the sample format, so `stretch` writes the
// same format back); any other container FFmpeg reads (MP4/M4A/MOV/AAC, MKV/WebM, Ogg/Opus,
// MP3, the audio of a video) through av::decode_audio.
#include <string>

#include "av/audio_file.hpp"
#include "warp/track.hpp"

namespace av {

struct AudioInput {
    warp::Track track;
    AudioFormat format;       // libsndfile's format; sndfile_format 0 when decoded by FFmpeg
    std::string decoder;      // "libsndfile" or the FFmpeg codec name ("aac", "opus", ...)
    std::string format_name;  // "WAV, 16-bit PCM", or e.g. "mov,mp4,m4a,3gp,3g2,mj2 / aac"
    int stream = 0;           // the stream read (as ffprobe numbers them)
};

// stream -1: the file's audio (libsndfile's only stream, or FFmpeg's best audio stream);
// N: stream N of the container (`--stream N`). Files libsndfile recognises by extension
// (.wav .flac .ogg .aif ...) keep libsndfile's error when it cannot read them (empty,
// truncated); others fall back to FFmpeg. Throws av::Error "<path>: <problem>".
AudioInput read_audio_any(const std::string& path, int stream = -1);

// What a decoded input is: its length, rate, channels, format and format name.
AudioInfo info_of(const AudioInput& in);

// Duration, rate, channels and format without decoding where the file states them.
AudioInfo probe_audio_any(const std::string& path, int stream = -1);

// True for the extensions libsndfile claims (.wav .flac .aif ...): a file with one that
// libsndfile refuses is broken, not something for FFmpeg to guess at.
bool is_sndfile_extension(const std::string& path);

// Audio is written by libsndfile: throws av::Error "<path>: write audio as
// .wav/.flac/.ogg/.aif ..." for a media container extension (.mp4, .m4a, .mkv, .mp3 ...)
// or any other extension libsndfile cannot write.
void check_audio_output_extension(const std::string& path);

}  // namespace av
