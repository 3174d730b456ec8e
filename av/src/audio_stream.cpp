#include "av/audio_stream.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <optional>

#include <sndfile.h>
#include <sys/stat.h>
#include <unistd.h>

#include "av/atomic_file.hpp"
#include "av/error.hpp"

namespace av {

namespace {

struct SndfileCloser {
    void operator()(SNDFILE* file) const { sf_close(file); }
};
using SndfileHandle = std::unique_ptr<SNDFILE, SndfileCloser>;

constexpr std::size_t kBlockFrames = 16384;

bool is_integer_pcm(int type) {
    return type == SF_FORMAT_PCM_S8 || type == SF_FORMAT_PCM_U8 || type == SF_FORMAT_PCM_16 ||
           type == SF_FORMAT_PCM_24 || type == SF_FORMAT_PCM_32;
}

int bits_of(int type) {
    switch (type) {
        case SF_FORMAT_PCM_16: return 16;
        case SF_FORMAT_PCM_24: return 24;
        case SF_FORMAT_PCM_32: return 32;
        default: return 8;
    }
}

// Rounds to the nearest step of the format, clamping to its range; counts clamps and NaNs.
// Adding and subtracting 1.5 * 2^52 rounds any |v| < 2^51 to an integer in the current rounding
// mode, exactly as nearbyint does, without a libm call per sample.
inline std::int32_t quantise(float x, double scale, double lo, double hi, std::size_t& clipped) {
    constexpr double kRound = 6755399441055744.0;
    const double r = (static_cast<double>(x) * scale + kRound) - kRound;
    if (r >= lo && r <= hi) return static_cast<std::int32_t>(r);
    ++clipped;
    return std::isnan(r) ? 0 : static_cast<std::int32_t>(r < lo ? lo : hi);
}

// libsndfile shortens a data chunk that claims more than the file holds and says so only in
// its log ("data : 264600 (should be 132278)").
bool log_says_truncated(SNDFILE* file) {
    char log[8192] = {0};
    sf_command(file, SFC_GET_LOG_INFO, log, sizeof log - 1);
    for (const char* line = log; *line;) {
        const char* end = std::strchr(line, '\n');
        const std::string text(line, end ? end : line + std::strlen(line));
        line = end ? end + 1 : line + text.size();
        const auto first = text.find_first_not_of(' ');
        const auto should = text.find("(should be ");
        const auto colon = text.find(':');
        if (first == std::string::npos || should == std::string::npos || colon == std::string::npos) continue;
        if (text.compare(first, 4, "data") != 0 && text.compare(first, 4, "SSND") != 0) continue;
        if (std::atoll(text.c_str() + colon + 1) > std::atoll(text.c_str() + should + 11)) return true;
    }
    return false;
}

}  // namespace

struct AudioReader::Impl {
    std::string path;
    SndfileHandle file;
    SF_INFO sf{};
    AudioInfo info;
    bool integer = false;
    bool ended = false;
    std::size_t total = 0;
    std::vector<int> ibuf;
    std::vector<float> fbuf;
};

AudioReader::AudioReader(const std::string& path) : impl_(std::make_unique<Impl>()) {
    Impl& m = *impl_;
    m.path = path;
    if (path == "-") {
        m.file.reset(sf_open_fd(STDIN_FILENO, SFM_READ, &m.sf, 0));
        if (!m.file) throw Error("standard input: not a readable audio stream (" + std::string(sf_strerror(nullptr)) + ")");
    } else {
        struct stat st {};
        if (stat(path.c_str(), &st) != 0)
            throw Error(path + (errno == ENOENT ? ": no such file" : ": " + std::string(std::strerror(errno))));
        if (S_ISDIR(st.st_mode)) throw Error(path + ": is a directory, not an audio file");
        if (S_ISREG(st.st_mode) && st.st_size == 0) throw Error(path + ": file is empty");
        m.file.reset(sf_open(path.c_str(), SFM_READ, &m.sf));
        if (!m.file) throw Error(path + ": not a readable audio file (" + std::string(sf_strerror(nullptr)) + ")");
    }
    if (m.sf.channels < 1 || m.sf.samplerate <= 0) throw Error(path + ": audio header has no channels or no sample rate");
    m.integer = is_integer_pcm(m.sf.format & SF_FORMAT_SUBMASK);
    m.info.rate = m.sf.samplerate;
    m.info.channels = static_cast<std::size_t>(m.sf.channels);
    // A pipe reports an unknown (huge) length.
    const bool known = path != "-" && m.sf.frames > 0 && m.sf.frames < (sf_count_t{1} << 40);
    m.info.frames = known ? static_cast<std::size_t>(m.sf.frames) : 0;
    m.info.seconds = static_cast<double>(m.info.frames) / m.info.rate;
    m.info.format = AudioFormat{m.sf.format};
    m.info.format_name = audio_format_name(m.info.format);
}

AudioReader::~AudioReader() = default;
const AudioInfo& AudioReader::info() const { return impl_->info; }

std::size_t AudioReader::read(std::vector<std::vector<float>>& planar, std::size_t max_frames) {
    Impl& m = *impl_;
    const std::size_t channels = m.info.channels;
    planar.resize(channels);
    if (m.ended || max_frames == 0) return 0;
    const std::size_t want = std::min(max_frames, kBlockFrames);
    constexpr double kIntScale = 1.0 / 2147483648.0;  // integer PCM arrives in an int32's top bits
    sf_count_t got;
    if (m.integer) {
        m.ibuf.resize(want * channels);
        got = sf_readf_int(m.file.get(), m.ibuf.data(), static_cast<sf_count_t>(want));
    } else {
        m.fbuf.resize(want * channels);
        got = sf_readf_float(m.file.get(), m.fbuf.data(), static_cast<sf_count_t>(want));
    }
    const std::size_t n = got > 0 ? static_cast<std::size_t>(got) : 0;
    for (std::size_t c = 0; c < channels; ++c) {
        auto& dst = planar[c];
        const std::size_t base = dst.size();
        dst.resize(base + n);
        for (std::size_t f = 0; f < n; ++f)
            dst[base + f] = m.integer ? static_cast<float>(m.ibuf[f * channels + c] * kIntScale) : m.fbuf[f * channels + c];
    }
    m.total += n;
    if (n == 0) {
        m.ended = true;
        const int err = sf_error(m.file.get());
        if (err != SF_ERR_NO_ERROR) throw Error(m.path + ": cannot decode audio (" + sf_error_number(err) + ")");
        if (m.total == 0) throw Error(m.path + ": contains no audio samples");
        if (m.info.frames > 0 && m.total < m.info.frames)
            throw Error(m.path + ": truncated: the header promises " + std::to_string(m.info.frames) +
                        " frames, the file holds " + std::to_string(m.total));
        if (log_says_truncated(m.file.get()))
            throw Error(m.path + ": truncated: the audio data ends before the header says it does");
    }
    return n;
}

struct AudioWriter::Impl {
    std::string path;
    std::optional<AtomicFile> temp;
    SndfileHandle file;
    AudioWriteResult result;
    std::size_t channels = 0;
    int type = 0;
    std::vector<short> sbuf;
    std::vector<int> ibuf;
    std::vector<float> fbuf;
};

AudioWriter::AudioWriter(const std::string& path, const AudioFormat& format, std::size_t channels, double rate)
    : impl_(std::make_unique<Impl>()) {
    Impl& m = *impl_;
    m.path = path;
    m.channels = channels;
    const bool to_stdout = path == "-";
    m.result.format = to_stdout ? audio_format_for_path("stdout.wav", format) : audio_format_for_path(path, format);
    if (channels == 0) throw Error(path + ": nothing to write (no channels)");
    const double rounded = std::round(rate);
    if (!(rate > 0) || std::abs(rate - rounded) > 1e-6 || rounded > 1e7)
        throw Error(path + ": sample rate " + std::to_string(rate) + " is not a whole positive number of hertz");
    SF_INFO info{};
    info.samplerate = static_cast<int>(rounded);
    info.channels = static_cast<int>(channels);
    info.format = m.result.format.sndfile_format;
    if (!sf_format_check(&info))
        throw Error(path + ": cannot write " + audio_format_name(m.result.format) + " with " +
                    std::to_string(channels) + " channels at " + std::to_string(info.samplerate) + " Hz");
    if (to_stdout) {
        m.file.reset(sf_open_fd(STDOUT_FILENO, SFM_WRITE, &info, 0));
    } else {
        m.temp.emplace(path);
        m.file.reset(sf_open(m.temp->temp_path().c_str(), SFM_WRITE, &info));
    }
    if (!m.file) throw Error(path + ": cannot open for writing (" + std::string(sf_strerror(nullptr)) + ")");
    m.type = m.result.format.sndfile_format & SF_FORMAT_SUBMASK;
}

AudioWriter::~AudioWriter() = default;

void AudioWriter::write(const std::vector<std::vector<float>>& planar, std::size_t begin, std::size_t frames) {
    Impl& m = *impl_;
    const std::size_t channels = m.channels;
    if (planar.size() != channels) throw Error(m.path + ": wrong channel count");
    std::size_t& clipped = m.result.clipped_samples;
    for (std::size_t start = begin; start < begin + frames; start += kBlockFrames) {
        const std::size_t n = std::min(kBlockFrames, begin + frames - start);
        sf_count_t wrote;
        if (m.type == SF_FORMAT_PCM_16) {
            m.sbuf.resize(n * channels);
            for (std::size_t f = 0; f < n; ++f)
                for (std::size_t c = 0; c < channels; ++c)
                    m.sbuf[f * channels + c] = static_cast<short>(quantise(planar[c][start + f], 32768.0, -32768.0, 32767.0, clipped));
            wrote = sf_writef_short(m.file.get(), m.sbuf.data(), static_cast<sf_count_t>(n));
        } else if (is_integer_pcm(m.type)) {
            // Round at the file's own depth, then place the value in the top bits of an int32.
            const int bits = bits_of(m.type);
            const double scale = std::ldexp(1.0, bits - 1);
            m.ibuf.resize(n * channels);
            for (std::size_t f = 0; f < n; ++f)
                for (std::size_t c = 0; c < channels; ++c)
                    m.ibuf[f * channels + c] = static_cast<int>(
                        static_cast<std::uint32_t>(quantise(planar[c][start + f], scale, -scale, scale - 1.0, clipped)) << (32 - bits));
            wrote = sf_writef_int(m.file.get(), m.ibuf.data(), static_cast<sf_count_t>(n));
        } else {
            const bool clamp = m.type != SF_FORMAT_FLOAT && m.type != SF_FORMAT_DOUBLE;
            m.fbuf.resize(n * channels);
            for (std::size_t f = 0; f < n; ++f)
                for (std::size_t c = 0; c < channels; ++c) {
                    float x = planar[c][start + f];
                    if (clamp && !(std::abs(x) <= 1.0f)) { ++clipped; x = std::isnan(x) ? 0.0f : std::clamp(x, -1.0f, 1.0f); }
                    m.fbuf[f * channels + c] = x;
                }
            wrote = sf_writef_float(m.file.get(), m.fbuf.data(), static_cast<sf_count_t>(n));
        }
        if (wrote != static_cast<sf_count_t>(n)) throw Error(m.path + ": write failed (" + std::string(sf_strerror(m.file.get())) + ")");
    }
}

AudioWriteResult AudioWriter::finish() {
    Impl& m = *impl_;
    const int err = sf_close(m.file.release());
    if (err != 0) throw Error(m.path + ": could not finish writing (" + std::string(sf_error_number(err)) + ")");
    if (m.temp) m.temp->commit();
    return m.result;
}

}  // namespace av
