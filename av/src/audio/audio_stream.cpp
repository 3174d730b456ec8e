#include "av/audio_stream.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <optional>

#include <sndfile.h>
#include <unistd.h>

#include "audio/pipe_wav_sink.hpp"
#include "audio/sndfile_handle.hpp"
#include "audio/stderr_silence.hpp"
#include "audio/wav_declared_size.hpp"
#include "av/atomic_file.hpp"
#include "av/error.hpp"
#include "warp/avx2_multiversion.hpp"

namespace av {

namespace {

constexpr std::size_t kBlockFrames = 16384;

int bits_of(int type) {
    switch (type) {
        case SF_FORMAT_PCM_16:
            return 16;
        case SF_FORMAT_PCM_24:
            return 24;
        case SF_FORMAT_PCM_32:
            return 32;
        default:
            return 8;
    }
}

// True when every |in[f]| <= limit (false for a NaN).
[[gnu::always_inline]] inline bool all_within(const float* in, std::size_t n, float limit) {
    std::uint32_t outside = 0;
    for (std::size_t f = 0; f < n; ++f) outside |= !(std::fabs(in[f]) <= limit);
    return outside == 0;
}

// in * scale rounded to the nearest integer and shifted left by `shift`. Adding and subtracting
// 1.5 * 2^52 rounds any |v| < 2^51 exactly as nearbyint does in the default rounding mode.
template <typename T>
[[gnu::always_inline]] inline T quantise_unclamped(float in, double scale, int shift) {
    constexpr double kRound = 6755399441055744.0;
    const double r = (static_cast<double>(in) * scale + kRound) - kRound;
    return static_cast<T>(static_cast<std::uint32_t>(static_cast<std::int32_t>(r)) << shift);
}

// The same, clamped to [lo, hi] (NaN: 0), counting in `clipped` the values clamped or NaN. The
// clamp is a chain of selects and the count a sum of non-short-circuit tests (`|` on their 0 or
// 1, not `||`), so the loop has no branch and vectorises.
template <typename T>
[[gnu::always_inline]] inline T quantise_clamped(float in, double scale, double lo, double hi, int shift,
                                                 std::size_t& clipped) {
    constexpr double kRound = 6755399441055744.0;
    double r = (static_cast<double>(in) * scale + kRound) - kRound;
    clipped += static_cast<unsigned>(!(r >= lo)) | static_cast<unsigned>(!(r <= hi));
    r = r < lo ? lo : r;
    r = r > hi ? hi : r;
    r = r == r ? r : 0.0;
    return static_cast<T>(static_cast<std::uint32_t>(static_cast<std::int32_t>(r)) << shift);
}

// out[f * stride] = in[f] quantised for f < n (Stride 0: given at run time); returns how many
// samples were clamped or NaN.
template <std::size_t Stride, typename T>
[[gnu::always_inline]] inline std::size_t quantise_channel(T* out, std::size_t stride, const float* in,
                                                           std::size_t n, double scale, double lo, double hi,
                                                           int shift) {
    const std::size_t step = Stride ? Stride : stride;
    if (all_within(in, n, 0.99f)) {
        for (std::size_t f = 0; f < n; ++f) out[f * step] = quantise_unclamped<T>(in[f], scale, shift);
        return 0;
    }
    std::size_t clipped = 0;
    for (std::size_t f = 0; f < n; ++f)
        out[f * step] = quantise_clamped<T>(in[f], scale, lo, hi, shift, clipped);
    return clipped;
}

// out[f * channels + c] = in[c][f] quantised, for f < n; returns how many samples were clamped
// or NaN. A block that stays within 0.99 of full scale cannot clamp and takes the plain loop.
// Stereo goes frame by frame, both channels in one loop, so the stores are contiguous (channel
// by channel they would be single-lane stores two ints apart, which is slower).
template <typename T>
[[gnu::always_inline]] inline std::size_t quantise_interleaved(T* out, const float* const* in,
                                                               std::size_t channels, std::size_t n,
                                                               double scale, double lo, double hi,
                                                               int shift) {
    std::size_t clipped = 0;
    if (channels == 2) {
        const float *a = in[0], *b = in[1];
        if (all_within(a, n, 0.99f) && all_within(b, n, 0.99f)) {
            for (std::size_t f = 0; f < n; ++f) {
                out[2 * f] = quantise_unclamped<T>(a[f], scale, shift);
                out[2 * f + 1] = quantise_unclamped<T>(b[f], scale, shift);
            }
            return 0;
        }
        for (std::size_t f = 0; f < n; ++f) {
            out[2 * f] = quantise_clamped<T>(a[f], scale, lo, hi, shift, clipped);
            out[2 * f + 1] = quantise_clamped<T>(b[f], scale, lo, hi, shift, clipped);
        }
        return clipped;
    }
    if (channels == 1) return quantise_channel<1>(out, 1, in[0], n, scale, lo, hi, shift);
    for (std::size_t c = 0; c < channels; ++c)
        clipped += quantise_channel<0>(out + c, channels, in[c], n, scale, lo, hi, shift);
    return clipped;
}

// The writer's conversions compiled for plain x86-64 and for AVX2 (warp/avx2_multiversion.hpp; the
// helpers above are inlined into each).

WARP_AVX2_MULTIVERSION std::size_t quantise_pcm16(short* out, const float* const* in, std::size_t channels,
                                                  std::size_t n) {
    return quantise_interleaved(out, in, channels, n, 32768.0, -32768.0, 32767.0, 0);
}

WARP_AVX2_MULTIVERSION std::size_t quantise_pcm32(int* out, const float* const* in, std::size_t channels,
                                                  std::size_t n, int bits) {
    const double scale = std::ldexp(1.0, bits - 1);
    return quantise_interleaved(out, in, channels, n, scale, -scale, scale - 1.0, 32 - bits);
}

// out[f] = in[f * stride] / 2^31 (integer PCM arrives in an int32's top bits). Rounding the
// int to float and then scaling by a power of two equals rounding the exact quotient.
template <std::size_t Stride>
[[gnu::always_inline]] inline void int_to_float_channel(float* out, const int* in, std::size_t stride,
                                                        std::size_t n) {
    constexpr float kIntScale = 1.0f / 2147483648.0f;
    const std::size_t step = Stride ? Stride : stride;
    for (std::size_t f = 0; f < n; ++f) out[f] = static_cast<float>(in[f * step]) * kIntScale;
}

template <std::size_t Stride>
void float_channel(float* out, const float* in, std::size_t stride, std::size_t n) {
    const std::size_t step = Stride ? Stride : stride;
    for (std::size_t f = 0; f < n; ++f) out[f] = in[f * step];
}

// Integer PCM to planar floats, compiled like the writer's conversions.
WARP_AVX2_MULTIVERSION void int_to_float_planar(float* const* out, const int* in, std::size_t channels,
                                                std::size_t n) {
    for (std::size_t c = 0; c < channels; ++c) {
        if (channels == 1)
            int_to_float_channel<1>(out[c], in + c, 1, n);
        else if (channels == 2)
            int_to_float_channel<2>(out[c], in + c, 2, n);
        else
            int_to_float_channel<0>(out[c], in + c, channels, n);
    }
}

// A file's bytes in memory for libsndfile's virtual I/O: reads from a fixed buffer, never writes.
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
        case SEEK_SET:
            base = 0;
            break;
        case SEEK_CUR:
            base = m->pos;
            break;
        case SEEK_END:
            base = m->size;
            break;
        default:
            return -1;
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

}  // namespace

struct AudioReader::Impl {
    std::string path;
    SndfileHandle file;
    SF_INFO sf{};
    AudioInfo info;
    bool integer = false;
    bool ended = false;
    std::size_t total = 0;
    sf_count_t claimed = 0;    // frames the header promises (0: unknown, a pipe)
    WavDeclaredSize declared;  // av's own reading of a WAV header (wav_declared_size.hpp)
    bool mpeg = false;         // decoded by libmpg123, which prints to stderr
    MemoryFile memory;
    std::vector<int> ibuf;
    std::vector<float> fbuf;

    void describe(bool known_length) {
        if (sf.channels < 1 || sf.samplerate <= 0)
            throw Error(path + ": audio header has no channels or no sample rate");
        integer = is_integer_pcm(sf.format & SF_FORMAT_SUBMASK);
        info.rate = sf.samplerate;
        info.channels = static_cast<std::size_t>(sf.channels);
        claimed = known_length && sf.frames > 0 ? sf.frames : 0;
        // A WAV's own data size holds by path and on a pipe alike (libsndfile cuts a file's
        // to what the file holds, and takes a pipe's on trust).
        if (declared.frames > 0) claimed = static_cast<sf_count_t>(declared.frames);
        mpeg = (sf.format & SF_FORMAT_TYPEMASK) == SF_FORMAT_MPEG;
        // A pipe reports an unknown (huge) length.
        const bool plausible = known_length && sf.frames > 0 && sf.frames < (sf_count_t{1} << 40);
        // A WAV header that states its size makes a pipe's length known as well: the claim is
        // held to (a shorter stream is refused as truncated).
        info.frames = plausible ? static_cast<std::size_t>(sf.frames) : static_cast<std::size_t>(claimed);
        info.seconds = static_cast<double>(info.frames) / info.rate;
        info.format = AudioFormat{sf.format};
        info.format_name = audio_format_name(info.format);
    }
};

AudioReader::AudioReader(const std::string& path) : impl_(std::make_unique<Impl>()) {
    Impl& m = *impl_;
    m.path = path;
    if (path == "-") {
        const std::string head = standard_input_head(kWavHeadBytes);
        m.declared = wav_declared_size(head);
        {
            StderrSilence quiet(may_be_mpeg(head));
            m.file.reset(sf_open_fd(STDIN_FILENO, SFM_READ, &m.sf, 0));
        }
        if (!m.file)
            throw Error("standard input: not a readable audio stream (" + std::string(sf_strerror(nullptr)) +
                        ")");
    } else {
        check_readable_file(path);
        const std::string head = file_head(path, kWavHeadBytes);
        m.declared = wav_declared_size(head);
        {
            StderrSilence quiet(may_be_mpeg(head));
            m.file.reset(sf_open(path.c_str(), SFM_READ, &m.sf));
        }
        if (!m.file)
            throw Error(path + ": not a readable audio file (" + std::string(sf_strerror(nullptr)) + ")");
    }
    m.describe(path != "-");
}

AudioReader::AudioReader(const void* data, std::size_t size, const std::string& name)
    : impl_(std::make_unique<Impl>()) {
    Impl& m = *impl_;
    m.path = name;
    if (size == 0) throw Error(name + ": file is empty");
    m.memory = MemoryFile{static_cast<const unsigned char*>(data), static_cast<sf_count_t>(size), 0};
    SF_VIRTUAL_IO io{};
    io.get_filelen = memory_length;
    io.seek = memory_seek;
    io.read = memory_read;
    io.write = memory_write;
    io.tell = memory_tell;
    const std::string head(static_cast<const char*>(data), std::min(size, kWavHeadBytes));
    m.declared = wav_declared_size(head);
    // libsndfile keeps its own copy of the callbacks; the user pointer is m.memory, which lives
    // as long as the handle.
    // Bytes in memory come from the fuzzers, not from a user's file: stderr is left alone, so a
    // sanitizer's report from inside the decoder is never lost.
    m.file.reset(sf_open_virtual(&io, SFM_READ, &m.sf, &m.memory));
    if (!m.file)
        throw Error(name + ": not a readable audio file (" + std::string(sf_strerror(nullptr)) + ")");
    m.describe(true);
    m.mpeg = false;
}

AudioReader::~AudioReader() = default;
const AudioInfo& AudioReader::info() const { return impl_->info; }
std::size_t AudioReader::block_frames() { return kBlockFrames; }

std::size_t AudioReader::read(std::vector<std::vector<float>>& planar, std::size_t max_frames) {
    Impl& m = *impl_;
    const std::size_t channels = m.info.channels;
    planar.resize(channels);
    if (m.ended || max_frames == 0) return 0;
    const std::size_t want = std::min(max_frames, kBlockFrames);
    std::vector<float*> at(channels);
    for (std::size_t c = 0; c < channels; ++c) {
        planar[c].resize(planar[c].size() + want);
        at[c] = planar[c].data() + planar[c].size() - want;
    }
    std::size_t n = 0;
    try {
        n = read(at.data(), want);
    } catch (...) {
        for (auto& ch : planar) ch.resize(ch.size() - want);
        throw;
    }
    for (auto& ch : planar) ch.resize(ch.size() - want + n);
    return n;
}

std::size_t AudioReader::read(float* const* planar, std::size_t max_frames) {
    Impl& m = *impl_;
    const std::size_t channels = m.info.channels;
    if (m.ended || max_frames == 0) return 0;
    const std::size_t want = std::min(max_frames, kBlockFrames);
    sf_count_t got;
    {
        StderrSilence quiet(m.mpeg);
        if (m.integer) {
            m.ibuf.resize(want * channels);
            got = sf_readf_int(m.file.get(), m.ibuf.data(), static_cast<sf_count_t>(want));
        } else {
            m.fbuf.resize(want * channels);
            got = sf_readf_float(m.file.get(), m.fbuf.data(), static_cast<sf_count_t>(want));
        }
    }
    const std::size_t n = got > 0 ? static_cast<std::size_t>(got) : 0;
    if (m.integer) {
        int_to_float_planar(planar, m.ibuf.data(), channels, n);
    } else {
        for (std::size_t c = 0; c < channels; ++c) {
            const float* in = m.fbuf.data() + c;
            if (channels == 1)
                float_channel<1>(planar[c], in, 1, n);
            else if (channels == 2)
                float_channel<2>(planar[c], in, 2, n);
            else
                float_channel<0>(planar[c], in, channels, n);
        }
    }
    m.total += n;
    if (n == 0) {
        m.ended = true;
        const int err = sf_error(m.file.get());
        if (err != SF_ERR_NO_ERROR)
            throw Error(m.path + ": cannot decode audio (" + sf_error_number(err) + ")");
        if (m.total == 0) throw Error(m.path + ": contains no audio samples");
        if (m.claimed > 0 && static_cast<sf_count_t>(m.total) < m.claimed)
            throw Error(m.path + ": truncated: the header promises " + std::to_string(m.claimed) +
                        " frames, the file holds " + std::to_string(m.total));
        if (!m.declared.placeholder && log_says_truncated(m.file.get()))
            throw Error(m.path + ": truncated: the audio data ends before the header says it does");
    }
    return n;
}

struct AudioWriter::Impl {
    std::string path;
    std::optional<AtomicFile> temp;
    std::optional<PipeWavSink> pipe;  // "-" that cannot seek: a pipe, a socket, a terminal
    SndfileHandle file;
    AudioWriteResult result;
    std::size_t channels = 0;
    int type = 0;
    std::vector<short> sbuf;
    std::vector<int> ibuf;
    std::vector<float> fbuf;
    std::vector<const float*> sources;
};

AudioWriter::AudioWriter(const std::string& path, const AudioFormat& format, std::size_t channels,
                         double rate)
    : impl_(std::make_unique<Impl>()) {
    Impl& m = *impl_;
    m.path = path;
    m.channels = channels;
    const bool to_stdout = path == "-";
    m.result.format =
        to_stdout ? audio_format_for_path("stdout.wav", format) : audio_format_for_path(path, format);
    if (channels == 0) throw Error(path + ": nothing to write (no channels)");
    const double rounded = std::round(rate);
    if (!(rate > 0) || std::abs(rate - rounded) > 1e-6 || rounded > 1e7)
        throw Error(path + ": sample rate " + std::to_string(rate) +
                    " is not a whole positive number of hertz");
    SF_INFO info{};
    info.samplerate = static_cast<int>(rounded);
    info.channels = static_cast<int>(channels);
    info.format = m.result.format.sndfile_format;
    if (!sf_format_check(&info))
        throw Error(path + ": cannot write " + audio_format_name(m.result.format) + " with " +
                    std::to_string(channels) + " channels at " + std::to_string(info.samplerate) + " Hz");
    if (to_stdout && ::lseek(STDOUT_FILENO, 0, SEEK_CUR) < 0) {
        m.pipe.emplace(STDOUT_FILENO);
        SF_VIRTUAL_IO io = PipeWavSink::io();
        m.file.reset(sf_open_virtual(&io, SFM_WRITE, &info, &*m.pipe));
    } else if (to_stdout) {
        m.file.reset(sf_open_fd(STDOUT_FILENO, SFM_WRITE, &info, 0));
    } else {
        m.temp.emplace(path);
        m.file.reset(sf_open(m.temp->temp_path().c_str(), SFM_WRITE, &info));
    }
    if (!m.file) throw Error(path + ": cannot open for writing (" + std::string(sf_strerror(nullptr)) + ")");
    m.type = m.result.format.sndfile_format & SF_FORMAT_SUBMASK;
}

AudioWriter::~AudioWriter() = default;

void AudioWriter::reserve(std::size_t frames) {
    Impl& m = *impl_;
    // FLAC holds PCM subtypes too, compressed: its size is not known in advance.
    if ((m.result.format.sndfile_format & SF_FORMAT_TYPEMASK) == SF_FORMAT_FLAC) return;
    // Fixed-size samples only: integer PCM (bits_of), float and double.
    const std::size_t bytes_per_sample = is_integer_pcm(m.type)
                                             ? static_cast<std::size_t>(bits_of(m.type) / 8)
                                         : m.type == SF_FORMAT_FLOAT  ? 4
                                         : m.type == SF_FORMAT_DOUBLE ? 8
                                                                      : 0;
    if (bytes_per_sample == 0) return;  // compressed: the size is not known in advance
    if (m.pipe) m.pipe->expect(frames, bytes_per_sample * m.channels);
    if (!m.temp) return;
    // The samples only, not the header: an exact hint reserves no more than is written.
    if (frames > (std::size_t{1} << 40) / (bytes_per_sample * m.channels)) return;
    m.temp->reserve(static_cast<unsigned long long>(frames * m.channels * bytes_per_sample));
}

void AudioWriter::write(const std::vector<std::vector<float>>& planar, std::size_t begin,
                        std::size_t frames) {
    Impl& m = *impl_;
    const std::size_t channels = m.channels;
    if (planar.size() != channels) throw Error(m.path + ": wrong channel count");
    for (const auto& c : planar)
        if (c.size() < begin + frames) throw Error(m.path + ": channels shorter than the frames to write");
    std::size_t& clipped = m.result.clipped_samples;
    if (m.pipe && !m.pipe->send_header()) throw Error(m.path + ": write failed (the pipe is closed)");
    m.sources.resize(channels);
    for (std::size_t start = begin; start < begin + frames; start += kBlockFrames) {
        const std::size_t n = std::min(kBlockFrames, begin + frames - start);
        for (std::size_t c = 0; c < channels; ++c) m.sources[c] = planar[c].data() + start;
        const float* const* src = m.sources.data();
        sf_count_t wrote;
        if (m.type == SF_FORMAT_PCM_16) {
            m.sbuf.resize(n * channels);
            clipped += quantise_pcm16(m.sbuf.data(), src, channels, n);
            wrote = sf_writef_short(m.file.get(), m.sbuf.data(), static_cast<sf_count_t>(n));
        } else if (is_integer_pcm(m.type)) {
            // Round at the file's own depth, then place the value in the top bits of an int32.
            m.ibuf.resize(n * channels);
            clipped += quantise_pcm32(m.ibuf.data(), src, channels, n, bits_of(m.type));
            wrote = sf_writef_int(m.file.get(), m.ibuf.data(), static_cast<sf_count_t>(n));
        } else {
            // Float formats hold any value; lossy codecs and the rest clip at full scale.
            const bool clamp = m.type != SF_FORMAT_FLOAT && m.type != SF_FORMAT_DOUBLE;
            m.fbuf.resize(n * channels);
            for (std::size_t f = 0; f < n; ++f)
                for (std::size_t c = 0; c < channels; ++c) {
                    float x = src[c][f];
                    if (clamp && !(std::abs(x) <= 1.0f)) {
                        ++clipped;
                        x = std::isnan(x) ? 0.0f : std::clamp(x, -1.0f, 1.0f);
                    }
                    m.fbuf[f * channels + c] = x;
                }
            wrote = sf_writef_float(m.file.get(), m.fbuf.data(), static_cast<sf_count_t>(n));
        }
        if (wrote != static_cast<sf_count_t>(n))
            throw Error(m.path + ": write failed (" + std::string(sf_strerror(m.file.get())) + ")");
        if (m.pipe && !m.pipe->ok()) throw Error(m.path + ": write failed (the pipe is closed)");
    }
}

AudioWriteResult AudioWriter::finish() {
    Impl& m = *impl_;
    const int err = sf_close(m.file.release());
    if (err != 0)
        throw Error(m.path + ": could not finish writing (" + std::string(sf_error_number(err)) + ")");
    if (m.pipe && !(m.pipe->send_header() && m.pipe->ok()))
        throw Error(m.path + ": write failed (the pipe is closed)");
    if (m.temp) m.temp->commit();
    return m.result;
}

}  // namespace av
