#pragma once
// Helpers for tests that make media with the ffmpeg command line and check it with ffprobe:
// running a shell command for its exit code or its output.
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <stdexcept>
#include <string>

#include "cli_run.hpp"
#include "temp_dir.hpp"

namespace media_fixtures {

// One temporary-folder helper for every test (tests/temp_dir.hpp).
using TempDir = tfwarp_test::TempDir;
using tfwarp_test::quote;

// Exit status of `cmd` run by /bin/sh.
inline int run(const std::string& cmd) {
    int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Standard output of `cmd`; throws when it cannot be started or exits non-zero.
inline std::string capture(const std::string& cmd) {
    FILE* p = popen(cmd.c_str(), "r");
    if (!p) throw std::runtime_error("cannot run: " + cmd);
    std::string out;
    std::array<char, 65536> buf;
    std::size_t n;
    while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) out.append(buf.data(), n);
    int status = pclose(p);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) throw std::runtime_error("command failed: " + cmd);
    return out;
}

}  // namespace media_fixtures
