#include "av/path_extension.hpp"
#include "av/audio_file.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <vector>

#include <sndfile.h>
#include <sys/stat.h>

#include "av/atomic_file.hpp"
#include "av/error.hpp"

namespace av {
namespace {

struct SndfileCloser {
    void operator()(SNDFILE* file) const { sf_close(file); }
};
using SndfileHandle = std::unique_ptr<SNDFILE, SndfileCloser>;

constexpr sf_count_t kChunkFrames = 16384;

int container_of(int format) { return format & SF_FORMAT_TYPEMASK; }
int sample_type_of(int format) { return format & SF_FORMAT_SUBMASK; }

bool is_integer_pcm(int sample_type) {
    switch (sample_type) {
        case SF_FORMAT_PCM_S8:
        case SF_FORMAT_PCM_U8:
        case SF_FORMAT_PCM_16:
        case SF_FORMAT_PCM_24:
        case SF_FORMAT_PCM_32:
            return true;
        default:
            return false;
    }
}

bool is_float_type(int sample_type) {
    return sample_type == SF_FORMAT_FLOAT || sample_type == SF_FORMAT_DOUBLE;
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
        return container == SF_FORMAT_WAV || container == SF_FORMAT_WAVEX ||
               container == SF_FORMAT_RF64;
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
        case SF_FORMAT_WAV: return "WAV";
        case SF_FORMAT_WAVEX: return "WAVEX";
        case SF_FORMAT_RF64: return "RF64";
        case SF_FORMAT_AIFF: return "AIFF";
        case SF_FORMAT_FLAC: return "FLAC";
        case SF_FORMAT_OGG: return "OGG";
        default: break;
    }
    SF_FORMAT_INFO info{};
    info.format = container;
    if (sf_command(nullptr, SFC_GET_FORMAT_INFO, &info, sizeof info) == 0 && info.name)
        return info.name;
    return "unknown container";
}

std::string sample_type_name(int sample_type) {
    switch (sample_type) {
        case SF_FORMAT_PCM_S8: return "8-bit PCM";
        case SF_FORMAT_PCM_U8: return "8-bit unsigned PCM";
        case SF_FORMAT_PCM_16: return "16-bit PCM";
        case SF_FORMAT_PCM_24: return "24-bit PCM";
        case SF_FORMAT_PCM_32: return "32-bit PCM";
        case SF_FORMAT_FLOAT: return "32-bit float";
        case SF_FORMAT_DOUBLE: return "64-bit float";
        case SF_FORMAT_VORBIS: return "Vorbis";
        case SF_FORMAT_OPUS: return "Opus";
        default: break;
    }
    SF_FORMAT_INFO info{};
    info.format = sample_type;
    if (sf_command(nullptr, SFC_GET_FORMAT_INFO, &info, sizeof info) == 0 && info.name)
        return info.name;
    return "unknown encoding";
}

// Refuses what libsndfile would report less clearly: missing, a folder, empty.
void check_readable_file(const std::string& path) {
    struct stat st {};
    if (stat(path.c_str(), &st) != 0) {
        const int err = errno;
        if (err == ENOENT) throw Error(path + ": no such file");
        throw Error(path + ": " + std::strerror(err));
    }
    if (S_ISDIR(st.st_mode)) throw Error(path + ": is a directory, not an audio file");
    if (S_ISREG(st.st_mode) && st.st_size == 0) throw Error(path + ": file is empty");
}

SndfileHandle open_for_reading(const std::string& path, SF_INFO& info) {
    check_readable_file(path);
    info = SF_INFO{};
    SndfileHandle file(sf_open(path.c_str(), SFM_READ, &info));
    if (!file) {
        std::string why = sf_strerror(nullptr);
        throw Error(path + ": not a readable audio file (" + why + ")");
    }
    if (info.channels < 1 || info.samplerate <= 0)
        throw Error(path + ": audio header has no channels or no sample rate");
    return file;
}

// libsndfile trims a data chunk that claims more bytes than the file has and only says so in
// its log ("data : 264600 (should be 132278)"); a cut-off file must not pass as a shorter one.
bool log_says_truncated(SNDFILE* file) {
    char log[8192] = {0};
    sf_command(file, SFC_GET_LOG_INFO, log, sizeof log - 1);
    const std::string text(log);
    std::size_t pos = 0;
    while (pos < text.size()) {
        std::size_t end = text.find('\n', pos);
        if (end == std::string::npos) end = text.size();
        const std::string line = text.substr(pos, end - pos);
        pos = end + 1;
        const auto first = line.find_first_not_of(' ');
        if (first == std::string::npos) continue;
        const bool data_chunk = line.compare(first, 4, "data") == 0 || line.compare(first, 4, "SSND") == 0;
        const auto should = line.find("(should be ");
        const auto colon = line.find(':');
        if (!data_chunk || should == std::string::npos || colon == std::string::npos) continue;
        const long long claimed = std::atoll(line.c_str() + colon + 1);
        const long long actual = std::atoll(line.c_str() + should + 11);
        if (claimed > actual) return true;
    }
    return false;
}

// Rounds to the nearest step of an integer format with `bits` bits, clamping to its range.
// Returns the integer value; counts a clamp (or a NaN) in `clipped`.
inline std::int32_t quantise(float x, double scale, double lo, double hi, std::size_t& clipped) {
    double v = static_cast<double>(x) * scale;
    if (std::isnan(v)) {
        ++clipped;
        return 0;
    }
    v = std::nearbyint(v);
    if (v < lo) {
        ++clipped;
        v = lo;
    } else if (v > hi) {
        ++clipped;
        v = hi;
    }
    return static_cast<std::int32_t>(v);
}

}  // namespace

AudioFormat audio_format_for_path(const std::string& path, const AudioFormat& source) {
    const int wanted = container_for_extension(lowercase_extension(path));
    const int source_container = container_of(source.sndfile_format);
    const int source_type = sample_type_of(source.sndfile_format);

    // A name the container does not match would mislead every later reader of the file.
    if (wanted == 0)
        throw Error(path + ": unknown audio file extension (use .wav, .flac, .ogg or .aiff)");
    int container;
    if (source_container != 0 && same_kind(source_container, wanted)) {
        container = source_container;
    } else {
        container = wanted;
    }

    int sample_type = source_type;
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
    if (log_says_truncated(file.get()))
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

namespace {

// An in-memory file for libsndfile's virtual I/O: reads from a fixed buffer, never writes.
struct MemoryFile {
    const unsigned char* data = nullptr;
    sf_count_t size = 0;
    sf_count_t pos = 0;
};

sf_count_t memory_length(void* user) { return static_cast<MemoryFile*>(user)->size; }

sf_count_t memory_seek(sf_count_t offset, int whence, void* user) {
    auto* m = static_cast<MemoryFile*>(user);
    sf_count_t base = 0;
    switch (whence) {
        case SEEK_SET: base = 0; break;
        case SEEK_CUR: base = m->pos; break;
        case SEEK_END: base = m->size; break;
        default: return -1;
    }
    // Guard the sum: a header field can ask for any offset.
    if ((offset > 0 && base > std::numeric_limits<sf_count_t>::max() - offset) || base + offset < 0)
        return -1;
    m->pos = base + offset;
    return m->pos;
}

sf_count_t memory_read(void* ptr, sf_count_t count, void* user) {
    auto* m = static_cast<MemoryFile*>(user);
    if (count <= 0 || m->pos >= m->size) return 0;
    const sf_count_t n = std::min(count, m->size - m->pos);
    std::memcpy(ptr, m->data + m->pos, static_cast<std::size_t>(n));
    m->pos += n;
    return n;
}

sf_count_t memory_write(const void*, sf_count_t, void*) { return 0; }

sf_count_t memory_tell(void* user) { return static_cast<MemoryFile*>(user)->pos; }

// Everything after opening, shared by the file and memory readers; errors name `name`.
AudioFile decode_audio(SNDFILE* handle, const SF_INFO& info, const std::string& path) {
    SndfileHandle file(handle);
    if (info.channels < 1 || info.samplerate <= 0)
        throw Error(path + ": audio header has no channels or no sample rate");
    const auto channels = static_cast<std::size_t>(info.channels);
    const bool integer = is_integer_pcm(sample_type_of(info.format));

    AudioFile out;
    out.format = AudioFormat{info.format};
    out.track.rate = info.samplerate;
    out.track.channels.assign(channels, {});
    // The header's count is a claim, not a fact (a 100-byte FLAC can promise 2^36 frames):
    // reserve only what a plausible file needs, and let longer ones grow.
    if (info.frames > 0 && info.frames <= (sf_count_t{1} << 26) / info.channels)
        for (auto& c : out.track.channels) c.reserve(static_cast<std::size_t>(info.frames));

    // 2^-31: libsndfile hands integer PCM of any depth as the top bits of an int32.
    constexpr double kIntScale = 1.0 / 2147483648.0;
    std::vector<int> ibuf(integer ? static_cast<std::size_t>(kChunkFrames) * channels : 0);
    std::vector<float> fbuf(integer ? 0 : static_cast<std::size_t>(kChunkFrames) * channels);
    for (;;) {
        const sf_count_t got = integer ? sf_readf_int(file.get(), ibuf.data(), kChunkFrames)
                                       : sf_readf_float(file.get(), fbuf.data(), kChunkFrames);
        if (got <= 0) break;
        for (std::size_t c = 0; c < channels; ++c) {
            auto& dst = out.track.channels[c];
            const std::size_t base = dst.size();
            dst.resize(base + static_cast<std::size_t>(got));
            for (sf_count_t f = 0; f < got; ++f) {
                const std::size_t k = static_cast<std::size_t>(f) * channels + c;
                dst[base + static_cast<std::size_t>(f)] =
                    integer ? static_cast<float>(ibuf[k] * kIntScale) : fbuf[k];
            }
        }
        if (got < kChunkFrames) break;
    }

    const int err = sf_error(file.get());
    if (err != SF_ERR_NO_ERROR)
        throw Error(path + ": cannot decode audio (" + sf_error_number(err) + ")");
    const std::size_t frames = out.track.frames();
    if (frames == 0) throw Error(path + ": contains no audio samples");
    if (info.frames > 0 && static_cast<sf_count_t>(frames) < info.frames)
        throw Error(path + ": truncated: the header promises " + std::to_string(info.frames) +
                    " frames, the file holds " + std::to_string(frames));
    if (log_says_truncated(file.get()))
        throw Error(path + ": truncated: the audio data ends before the header says it does");
    return out;
}

}  // namespace

AudioFile read_audio_file(const std::string& path) {
    SF_INFO info{};
    SndfileHandle file = open_for_reading(path, info);
    return decode_audio(file.release(), info, path);
}

AudioFile read_audio_memory(const void* data, std::size_t size, const std::string& name) {
    if (size == 0) throw Error(name + ": file is empty");
    MemoryFile memory{static_cast<const unsigned char*>(data), static_cast<sf_count_t>(size), 0};
    SF_VIRTUAL_IO io{};
    io.get_filelen = memory_length;
    io.seek = memory_seek;
    io.read = memory_read;
    io.write = memory_write;
    io.tell = memory_tell;
    SF_INFO info{};
    SNDFILE* handle = sf_open_virtual(&io, SFM_READ, &info, &memory);
    if (!handle)
        throw Error(name + ": not a readable audio file (" + sf_strerror(nullptr) + ")");
    return decode_audio(handle, info, name);
}

AudioWriteResult write_audio_file(const std::string& path, const warp::Track& track,
                                  const AudioFormat& format) {
    AudioWriteResult result;
    result.format = audio_format_for_path(path, format);
    const int fmt = result.format.sndfile_format;

    const std::size_t channels = track.channel_count();
    const std::size_t frames = track.frames();
    if (channels == 0) throw Error(path + ": nothing to write (no channels)");
    for (const auto& c : track.channels)
        if (c.size() != frames) throw Error(path + ": channels of different lengths");
    const double rounded_rate = std::round(track.rate);
    if (!(track.rate > 0) || std::abs(track.rate - rounded_rate) > 1e-6 || rounded_rate > 1e7)
        throw Error(path + ": sample rate " + std::to_string(track.rate) +
                    " is not a whole positive number of hertz");

    SF_INFO info{};
    info.samplerate = static_cast<int>(rounded_rate);
    info.channels = static_cast<int>(channels);
    info.format = fmt;
    if (!sf_format_check(&info))
        throw Error(path + ": cannot write " + audio_format_name(result.format) + " with " +
                    std::to_string(channels) + " channels at " +
                    std::to_string(info.samplerate) + " Hz");

    AtomicFile temp(path);
    SndfileHandle file(sf_open(temp.temp_path().c_str(), SFM_WRITE, &info));
    if (!file)
        throw Error(path + ": cannot open for writing (" + sf_strerror(nullptr) + ")");

    const int type = sample_type_of(fmt);
    std::vector<short> sbuf;
    std::vector<int> ibuf;
    std::vector<float> fbuf;
    std::size_t& clipped = result.clipped_samples;
    for (std::size_t start = 0; start < frames; start += kChunkFrames) {
        const std::size_t n = std::min<std::size_t>(kChunkFrames, frames - start);
        sf_count_t wrote = 0;
        if (type == SF_FORMAT_PCM_16) {
            sbuf.resize(n * channels);
            for (std::size_t f = 0; f < n; ++f)
                for (std::size_t c = 0; c < channels; ++c)
                    sbuf[f * channels + c] = static_cast<short>(
                        quantise(track.channels[c][start + f], 32768.0, -32768.0, 32767.0, clipped));
            wrote = sf_writef_short(file.get(), sbuf.data(), static_cast<sf_count_t>(n));
        } else if (is_integer_pcm(type)) {
            // Round at the file's own depth, then place the value in the top bits of an int32,
            // where libsndfile expects it.
            const int bits = type == SF_FORMAT_PCM_24 ? 24 : type == SF_FORMAT_PCM_32 ? 32 : 8;
            const double scale = std::ldexp(1.0, bits - 1);
            const int shift = 32 - bits;
            ibuf.resize(n * channels);
            for (std::size_t f = 0; f < n; ++f)
                for (std::size_t c = 0; c < channels; ++c) {
                    const std::int32_t q = quantise(track.channels[c][start + f], scale, -scale,
                                                    scale - 1.0, clipped);
                    ibuf[f * channels + c] = static_cast<int>(
                        static_cast<std::uint32_t>(q) << shift);
                }
            wrote = sf_writef_int(file.get(), ibuf.data(), static_cast<sf_count_t>(n));
        } else {
            // Float formats hold any value; lossy codecs and the rest clip at full scale.
            const bool clamp = !is_float_type(type);
            fbuf.resize(n * channels);
            for (std::size_t f = 0; f < n; ++f)
                for (std::size_t c = 0; c < channels; ++c) {
                    float x = track.channels[c][start + f];
                    if (clamp && !(std::abs(x) <= 1.0f)) {
                        ++clipped;
                        x = std::isnan(x) ? 0.0f : std::clamp(x, -1.0f, 1.0f);
                    }
                    fbuf[f * channels + c] = x;
                }
            wrote = sf_writef_float(file.get(), fbuf.data(), static_cast<sf_count_t>(n));
        }
        if (wrote != static_cast<sf_count_t>(n))
            throw Error(path + ": write failed (" + sf_strerror(file.get()) + ")");
    }

    const int close_err = sf_close(file.release());
    if (close_err != 0)
        throw Error(path + ": could not finish writing (" + sf_error_number(close_err) + ")");
    temp.commit();
    return result;
}

}  // namespace av
