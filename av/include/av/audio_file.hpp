#pragma once
// Audio files through libsndfile: WAV, FLAC, OGG/Vorbis, AIFF (and whatever else libsndfile
// reads). Reading keeps what a writer needs to write the stream back the same way.
//
// Exactness: integer PCM is read as 32-bit ints and divided by 2^31, so 8-, 16- and 24-bit
// samples are exact in float; writing rounds back to the same bit depth, so a file that passes
// through unchanged comes back bit for bit.
#include <cstddef>
#include <string>

#include "warp/track.hpp"

namespace av {

struct AudioFormat {
    // libsndfile's SF_FORMAT_* word: container (SF_FORMAT_TYPEMASK) | sample type
    // (SF_FORMAT_SUBMASK). 0 = nothing known: the container follows the extension, 16-bit PCM.
    int sndfile_format = 0;
};

struct AudioFile {
    warp::Track track;
    AudioFormat format;
};

struct AudioInfo {
    std::size_t frames = 0;
    double rate = 0.0;
    std::size_t channels = 0;
    double seconds = 0.0;
    AudioFormat format;
    std::string format_name;  // e.g. "WAV, 16-bit PCM"
};

struct AudioWriteResult {
    AudioFormat format;               // what was written
    std::size_t clipped_samples = 0;  // samples outside the format's range, clamped
};

// Throws av::Error("<path>: <problem>") for a missing, empty, unreadable, non-audio or
// truncated file.
AudioFile read_audio_file(const std::string& path);
// The same reader on a file's bytes in memory (`size` bytes at `data`, not copied); errors
// name `name`.
AudioFile read_audio_memory(const void* data, std::size_t size, const std::string& name);
AudioInfo probe_audio_file(const std::string& path);

// The format a file written to `path` gets: the container from the extension (.wav .flac .ogg
// .oga .aif .aiff), keeping `source`'s sample type where the container can hold it (PCM
// depth; float in WAV/AIFF), otherwise the container's nearest (FLAC: 16/24-bit PCM;
// OGG: Vorbis; WAV/AIFF from a lossy or coded source such as MP3: 16-bit PCM). Throws
// av::Error for any other extension.
AudioFormat audio_format_for_path(const std::string& path, const AudioFormat& source = {});

// "WAV, 16-bit PCM", "OGG, Vorbis", ...
std::string audio_format_name(const AudioFormat& format);

// Writes atomically (temporary file beside the target, renamed on success). `format` is
// resolved with audio_format_for_path first. Throws av::Error.
AudioWriteResult write_audio_file(const std::string& path, const warp::Track& track,
                                  const AudioFormat& format = {});

}  // namespace av
