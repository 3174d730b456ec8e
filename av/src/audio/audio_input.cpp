#include "av/audio_input.hpp"
#include "av/path_extension.hpp"

#include <cctype>

#include "av/error.hpp"
#include "av/file_set.hpp"
#include "av/media_plugin.hpp"

namespace av {
namespace {

// Extensions libsndfile claims: its error (empty, truncated) is then the true one.
bool sndfile_extension(const std::string& ext) {
    return ext == "wav" || ext == "wave" || ext == "flac" || ext == "aif" || ext == "aiff" || ext == "aifc" ||
           ext == "au" || ext == "snd" || ext == "caf" || ext == "w64" || ext == "rf64";
}

// Ogg holds Vorbis (libsndfile) or Opus (FFmpeg only in Debian 12's libsndfile 1.2): try
// both before reporting.
bool ogg_extension(const std::string& ext) { return ext == "ogg" || ext == "oga"; }

bool media_container_extension(const std::string& ext) {
    static const char* const kNames[] = {"mp4", "m4a",  "m4v", "mov", "mkv", "mka", "webm", "mp3",
                                         "aac", "opus", "avi", "wma", "ac3", "3gp", "ts"};
    for (const char* n : kNames)
        if (ext == n) return true;
    return false;
}

AudioInput from_ffmpeg(const std::string& path, int stream) {
    note_input(path);
    DecodedAudio d = media_plugin().decode_audio(path, stream);
    AudioInput in;
    in.track = std::move(d.track);
    in.decoder = d.codec;
    in.format_name = d.container + " / " + d.codec;
    in.stream = stream;
    if (stream < 0) {
        for (const MediaStream& s : media_plugin().probe_media(path).streams)
            if (s.type == "audio" && s.is_default) in.stream = s.index;
    }
    return in;
}

}  // namespace

bool is_sndfile_extension(const std::string& path) { return sndfile_extension(lowercase_extension(path)); }

AudioInput read_audio_any(const std::string& path, int stream) {
    if (stream < -1) throw Error(path + ": --stream " + std::to_string(stream) + " is not a stream number");
    const std::string ext = lowercase_extension(path);
    // libsndfile files hold one stream, number 0; other numbers are FFmpeg's to judge.
    if (stream <= 0) {
        try {
            AudioFile f = read_audio_file(path);
            AudioInput in;
            in.track = std::move(f.track);
            in.format = f.format;
            in.decoder = "libsndfile";
            in.format_name = audio_format_name(f.format);
            return in;
        } catch (const Error&) {
            if (sndfile_extension(ext)) throw;
            if (ogg_extension(ext)) {
                try {
                    return from_ffmpeg(path, stream);
                } catch (const Error&) {}
                throw;  // neither reads it: libsndfile's message names the Ogg problem
            }
        }
    }
    return from_ffmpeg(path, stream);
}

AudioInfo probe_audio_any(const std::string& path, int stream) {
    const std::string ext = lowercase_extension(path);
    if (stream <= 0) {
        try {
            return probe_audio_file(path);
        } catch (const Error&) {
            if (sndfile_extension(ext)) throw;
        }
    }
    // Decoding is the only exact length for MP3/Opus (their stated durations include encoder
    // delay), and audio files are small next to the work done on them.
    const AudioInput in = from_ffmpeg(path, stream);
    AudioInfo info = info_of(in);
    info.format_name += " (stream " + std::to_string(in.stream) + ")";
    return info;
}

AudioInfo info_of(const AudioInput& in) {
    AudioInfo info;
    info.frames = in.track.frames();
    info.rate = in.track.rate;
    info.channels = in.track.channel_count();
    info.seconds = in.track.seconds();
    info.format = in.format;
    info.format_name = in.format_name;
    return info;
}

void check_audio_output_extension(const std::string& path) {
    const std::string ext = lowercase_extension(path);
    if (media_container_extension(ext))
        throw Error(path +
                    ": write audio as .wav/.flac/.ogg/.aif (audio is written with "
                    "libsndfile; ." +
                    ext + " is read, not written)");
    try {
        audio_format_for_path(path);
    } catch (const Error&) {
        throw Error(path + ": write audio as .wav/.flac/.ogg/.aif (unknown extension '" + ext + "')");
    }
}

}  // namespace av
