#include "av/audio_file.hpp"
#include "av/path_extension.hpp"

#include <limits>
#include <vector>

#include <sndfile.h>

#include "audio/sndfile_handle.hpp"
#include "audio/stderr_silence.hpp"
#include "audio/wav_declared_size.hpp"
#include "av/audio_stream.hpp"
#include "av/error.hpp"

namespace av {
namespace {

int container_of(int format) { return format & SF_FORMAT_TYPEMASK; }
int sample_type_of(int format) { return format & SF_FORMAT_SUBMASK; }

bool is_float_type(int sample_type) {
    return sample_type == SF_FORMAT_FLOAT || sample_type == SF_FORMAT_DOUBLE;
}

bool is_plain_sample_type(int sample_type) {
    switch (sample_type) {
        case SF_FORMAT_PCM_S8:
        case SF_FORMAT_PCM_U8:
        case SF_FORMAT_PCM_16:
        case SF_FORMAT_PCM_24:
        case SF_FORMAT_PCM_32:
            return true;
        default:
            return is_float_type(sample_type);
    }
}

// The container an extension asks for, and whether `container` already is one of its kind
// (so .wav keeps WAVEX or RF64 input as it was).
int container_for_extension(const std::string& ext) {
    if (ext == "wav" || ext == "wave") return SF_FORMAT_WAV;
    if (ext == "flac") return SF_FORMAT_FLAC;
    if (ext == "ogg" || ext == "oga") return SF_FORMAT_OGG;
    if (ext == "aif" || ext == "aiff" || ext == "aifc") return SF_FORMAT_AIFF;
    return 0;
}

bool same_kind(int container, int wanted) {
    if (wanted == SF_FORMAT_WAV)
        return container == SF_FORMAT_WAV || container == SF_FORMAT_WAVEX || container == SF_FORMAT_RF64;
    return container == wanted;
}

bool format_ok(int format, int channels, int rate) {
    SF_INFO info{};
    info.format = format;
    info.channels = channels;
    info.samplerate = rate;
    return sf_format_check(&info) != 0;
}

int fallback_sample_type(int container, int source_type) {
    switch (container) {
        case SF_FORMAT_OGG:
            return SF_FORMAT_VORBIS;
        case SF_FORMAT_FLAC:
            // FLAC holds integers up to 24 bits: deeper or float input keeps the most it can.
            return (source_type == SF_FORMAT_PCM_24 || source_type == SF_FORMAT_PCM_32 ||
                    is_float_type(source_type))
                       ? SF_FORMAT_PCM_24
                       : SF_FORMAT_PCM_16;
        default:
            return SF_FORMAT_PCM_16;
    }
}

std::string container_name(int container) {
    switch (container) {
        case SF_FORMAT_WAV:
            return "WAV";
        case SF_FORMAT_WAVEX:
            return "WAVEX";
        case SF_FORMAT_RF64:
            return "RF64";
        case SF_FORMAT_AIFF:
            return "AIFF";
        case SF_FORMAT_FLAC:
            return "FLAC";
        case SF_FORMAT_OGG:
            return "OGG";
        default:
            break;
    }
    SF_FORMAT_INFO info{};
    info.format = container;
    if (sf_command(nullptr, SFC_GET_FORMAT_INFO, &info, sizeof info) == 0 && info.name) return info.name;
    return "unknown container";
}

std::string sample_type_name(int sample_type) {
    switch (sample_type) {
        case SF_FORMAT_PCM_S8:
            return "8-bit PCM";
        case SF_FORMAT_PCM_U8:
            return "8-bit unsigned PCM";
        case SF_FORMAT_PCM_16:
            return "16-bit PCM";
        case SF_FORMAT_PCM_24:
            return "24-bit PCM";
        case SF_FORMAT_PCM_32:
            return "32-bit PCM";
        case SF_FORMAT_FLOAT:
            return "32-bit float";
        case SF_FORMAT_DOUBLE:
            return "64-bit float";
        case SF_FORMAT_VORBIS:
            return "Vorbis";
        case SF_FORMAT_OPUS:
            return "Opus";
        default:
            break;
    }
    SF_FORMAT_INFO info{};
    info.format = sample_type;
    if (sf_command(nullptr, SFC_GET_FORMAT_INFO, &info, sizeof info) == 0 && info.name) return info.name;
    return "unknown encoding";
}

SndfileHandle open_for_reading(const std::string& path, SF_INFO& info) {
    check_readable_file(path);
    info = SF_INFO{};
    SndfileHandle file;
    {
        StderrSilence quiet(may_be_mpeg(file_head(path, 16)));
        file.reset(sf_open(path.c_str(), SFM_READ, &info));
    }
    if (!file) {
        std::string why = sf_strerror(nullptr);
        throw Error(path + ": not a readable audio file (" + why + ")");
    }
    if (info.channels < 1 || info.samplerate <= 0)
        throw Error(path + ": audio header has no channels or no sample rate");
    return file;
}

// The whole stream, block by block through the one PCM conversion (av/audio_stream.hpp).
AudioFile read_all(AudioReader& reader) {
    const AudioInfo& info = reader.info();
    AudioFile out;
    out.format = info.format;
    out.track.rate = info.rate;
    out.track.channels.assign(info.channels, {});
    // The header's count is a claim, not a fact (a 100-byte FLAC can promise 2^36 frames):
    // reserve only what a plausible file needs, and let longer ones grow.
    if (info.frames > 0 && info.frames <= (std::size_t{1} << 26) / info.channels)
        for (auto& c : out.track.channels) c.reserve(info.frames);
    while (reader.read(out.track.channels, std::numeric_limits<std::size_t>::max()) > 0) {}
    return out;
}

}  // namespace

AudioFormat audio_format_for_path(const std::string& path, const AudioFormat& source) {
    const int wanted = container_for_extension(lowercase_extension(path));
    const int source_container = container_of(source.sndfile_format);
    const int source_type = sample_type_of(source.sndfile_format);

    // A name the container does not match would mislead every later reader of the file.
    if (wanted == 0) throw Error(path + ": unknown audio file extension (use .wav, .flac, .ogg or .aiff)");
    int container;
    if (source_container != 0 && same_kind(source_container, wanted)) {
        container = source_container;
    } else {
        container = wanted;
    }

    int sample_type = source_type;
    // A lossy or otherwise coded source (MP3, Vorbis, ADPCM, ...) decodes to PCM: a WAV or AIFF
    // output holds plain samples, not a re-encoding in the source's codec.
    const bool plain_container = container != SF_FORMAT_OGG && container != SF_FORMAT_FLAC;
    if (plain_container && !is_plain_sample_type(sample_type)) sample_type = 0;
    if (sample_type == 0 || !format_ok(container | sample_type, 1, 44100))
        sample_type = fallback_sample_type(container, source_type);
    return AudioFormat{container | sample_type};
}

std::string audio_format_name(const AudioFormat& format) {
    if (format.sndfile_format == 0) return "unknown";
    return container_name(container_of(format.sndfile_format)) + ", " +
           sample_type_name(sample_type_of(format.sndfile_format));
}

AudioInfo probe_audio_file(const std::string& path) {
    SF_INFO info{};
    SndfileHandle file = open_for_reading(path, info);
    // The reader's rule for a WAV's data size (av/audio_stream.hpp), without reading the samples.
    const WavDeclaredSize declared = wav_declared_size(file_head(path, kWavHeadBytes));
    if (declared.frames > 0 && static_cast<sf_count_t>(declared.frames) > info.frames)
        throw Error(path + ": truncated: the header promises " + std::to_string(declared.frames) +
                    " frames, the file holds " + std::to_string(info.frames));
    if (!declared.placeholder && log_says_truncated(file.get()))
        throw Error(path + ": truncated: the audio data ends before the header says it does");
    AudioInfo out;
    out.frames = info.frames > 0 ? static_cast<std::size_t>(info.frames) : 0;
    out.rate = info.samplerate;
    out.channels = static_cast<std::size_t>(info.channels);
    out.seconds = static_cast<double>(out.frames) / out.rate;
    out.format = AudioFormat{info.format};
    out.format_name = audio_format_name(out.format);
    return out;
}

AudioFile read_audio_memory(const void* data, std::size_t size, const std::string& name) {
    AudioReader reader(data, size, name);
    return read_all(reader);
}

AudioFile read_audio_file(const std::string& path) {
    AudioReader reader(path);
    return read_all(reader);
}

AudioWriteResult write_audio_file(const std::string& path, const warp::Track& track,
                                  const AudioFormat& format) {
    audio_format_for_path(path, format);  // an unknown extension is the first thing to say
    const std::size_t channels = track.channel_count();
    const std::size_t frames = track.frames();
    if (channels == 0) throw Error(path + ": nothing to write (no channels)");
    for (const auto& c : track.channels)
        if (c.size() != frames) throw Error(path + ": channels of different lengths");
    AudioWriter writer(path, format, channels, track.rate);
    writer.reserve(frames);
    writer.write(track.channels, 0, frames);
    return writer.finish();
}

}  // namespace av
