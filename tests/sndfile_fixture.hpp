#pragma once
// Test inputs written and read directly with libsndfile, independent of av's own reader and
// writer, so a round trip through av is checked against the library itself.
#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <sndfile.h>

namespace tfwarp_test {

struct RawAudio {
    int rate = 0;
    int channels = 0;
    int format = 0;
    std::vector<int> samples;  // interleaved, as sf_readf_int gives them (top bits of int32)
    std::size_t frames() const { return channels ? samples.size() / channels : 0; }
};

// Writes interleaved int32 samples (full-scale int range) with libsndfile.
inline void write_raw(const std::string& path, int format, int rate, int channels,
                      const std::vector<int>& interleaved) {
    SF_INFO info{};
    info.samplerate = rate;
    info.channels = channels;
    info.format = format;
    SNDFILE* f = sf_open(path.c_str(), SFM_WRITE, &info);
    if (!f) throw std::runtime_error(path + ": " + sf_strerror(nullptr));
    sf_writef_int(f, interleaved.data(), static_cast<sf_count_t>(interleaved.size() / channels));
    sf_close(f);
}

// Writes floats (for float and lossy formats).
inline void write_raw_float(const std::string& path, int format, int rate, int channels,
                            const std::vector<float>& interleaved) {
    SF_INFO info{};
    info.samplerate = rate;
    info.channels = channels;
    info.format = format;
    SNDFILE* f = sf_open(path.c_str(), SFM_WRITE, &info);
    if (!f) throw std::runtime_error(path + ": " + sf_strerror(nullptr));
    sf_writef_float(f, interleaved.data(), static_cast<sf_count_t>(interleaved.size() / channels));
    sf_close(f);
}

inline RawAudio read_raw(const std::string& path) {
    SF_INFO info{};
    SNDFILE* f = sf_open(path.c_str(), SFM_READ, &info);
    if (!f) throw std::runtime_error(path + ": " + sf_strerror(nullptr));
    RawAudio a;
    a.rate = info.samplerate;
    a.channels = info.channels;
    a.format = info.format;
    a.samples.resize(static_cast<std::size_t>(info.frames) * info.channels);
    const sf_count_t got = sf_readf_int(f, a.samples.data(), info.frames);
    a.samples.resize(static_cast<std::size_t>(got) * info.channels);
    sf_close(f);
    return a;
}

// `frames` x `channels` random 16-bit values (including both extremes) as int32 top bits.
inline std::vector<int> random_pcm16(std::size_t frames, int channels, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> dist(-32768, 32767);
    std::vector<int> v(frames * channels);
    for (auto& s : v) s = dist(rng) * 65536;
    if (v.size() >= 2) {
        v[0] = -32768 * 65536;
        v[1] = 32767 * 65536;
    }
    return v;
}

// A harmonic signal with some noise, quantised to 16 bits: speech-like enough for the
// analysis to find windows, and deterministic.
inline std::vector<int> harmonic_pcm16(std::size_t frames, int channels, int rate, double f0,
                                       unsigned seed = 1) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> noise(0.0, 0.01);
    std::vector<int> v(frames * channels);
    const double pi = 3.14159265358979323846;
    for (std::size_t i = 0; i < frames; ++i) {
        double x = 0.0;
        for (int h = 1; h <= 5; ++h) x += 0.3 / h * std::sin(2 * pi * f0 * h * i / rate);
        x += noise(rng);
        const int s = static_cast<int>(std::lround(std::max(-1.0, std::min(1.0, x)) * 32767.0));
        for (int c = 0; c < channels; ++c) v[i * channels + c] = (c % 2 ? -s : s) * 65536;
    }
    return v;
}

}  // namespace tfwarp_test
