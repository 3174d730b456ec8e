#pragma once
// Running the real tfwarp binary from a test, as a user runs it: arguments quoted for the
// shell, stdout and stderr captured through files kept outside any folder under test (so a
// test can check that its folder holds nothing unexpected).
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <cstdlib>

#include "temp_dir.hpp"

namespace tfwarp_test {

// `s` as one single-quoted /bin/sh word.
inline std::string quote(const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

// The whole file as bytes ("" when it cannot be read).
inline std::string slurp(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

struct Run {
    int status = -1;  // exit status, -1 when killed by a signal
    std::string out, err;
};

// Runs `prefix tfwarp args...` under /bin/sh (prefix: e.g. "ulimit -f 50;", may be empty).
inline Run run_tfwarp(const std::vector<std::string>& args, const std::string& prefix = "") {
    static TempDir logs;
    std::string cmd = quote(TFWARP_BINARY);
    for (const auto& a : args) cmd += " " + quote(a);
    cmd = prefix + " " + cmd + " >" + quote(logs.file("out")) + " 2>" + quote(logs.file("err"));
    const int raw = std::system(("/bin/sh -c " + quote(cmd)).c_str());
    Run r;
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    r.out = slurp(logs.file("out"));
    r.err = slurp(logs.file("err"));
    return r;
}

}  // namespace tfwarp_test
