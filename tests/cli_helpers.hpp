#pragma once
// What the command-line tests of audio share: running tfwarp, reading its messages, and a short
// harmonic WAV to feed it.
#include <cstddef>
#include <string>
#include <vector>

#include <sndfile.h>

#include "cli_run.hpp"
#include "sndfile_fixture.hpp"
#include "temp_dir.hpp"

namespace tfwarp_test {

inline Run tfwarp(const std::vector<std::string>& args) { return run_tfwarp(args); }

inline std::size_t line_count(const std::string& s) {
    std::size_t n = 0;
    for (char c : s) n += c == '\n';
    return n;
}

inline bool contains(const std::string& s, const std::string& part) {
    return s.find(part) != std::string::npos;
}

// A mono 16-bit WAV of `frames` frames of a 150 Hz harmonic tone.
inline std::string make_wav(const TempDir& dir, const std::string& name, std::size_t frames,
                            int rate = 22050) {
    const std::string path = dir.file(name);
    write_raw(path, SF_FORMAT_WAV | SF_FORMAT_PCM_16, rate, 1, harmonic_pcm16(frames, 1, rate, 150.0));
    return path;
}

}  // namespace tfwarp_test
