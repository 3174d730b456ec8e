// An interrupted run (SIGINT, SIGTERM) removes its temporary file, leaves the previous output
// as it was and exits non-zero; a finished run exits 0 only with its output in place. Through
// the real binary, with the signal sent while the output is being written: the test waits for
// the temporary file to appear, then signals.
#include <catch2/catch.hpp>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <sndfile.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli_run.hpp"
#include "sndfile_fixture.hpp"
#include "temp_dir.hpp"

using tfwarp_test::slurp;
using tfwarp_test::TempDir;

namespace {

// Starts tfwarp with `args`, stdout and stderr to /dev/null; returns its pid.
pid_t spawn_tfwarp(const std::vector<std::string>& args) {
    const pid_t pid = fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
        const int null = open("/dev/null", O_WRONLY);
        dup2(null, 1);
        dup2(null, 2);
        std::vector<char*> argv;
        std::string binary = TFWARP_BINARY;
        argv.push_back(&binary[0]);
        std::vector<std::string> copy = args;
        for (auto& a : copy) argv.push_back(&a[0]);
        argv.push_back(nullptr);
        execv(binary.c_str(), argv.data());
        _exit(127);
    }
    return pid;
}

struct Outcome {
    bool signalled_mid_write = false;  // the temporary existed when the signal was sent
    int exit_status = -1;              // -1: killed by a signal rather than exiting
};

// Runs the job, waits (polling every millisecond) for its temporary file, then sends `sig`.
// If the job finishes before a temporary is seen, no signal is sent.
Outcome interrupt_while_writing(const TempDir& dir, const std::vector<std::string>& args, int sig) {
    Outcome o;
    const pid_t pid = spawn_tfwarp(args);
    int status = 0;
    for (;;) {
        if (!dir.temp_leftovers().empty()) {
            kill(pid, sig);
            o.signalled_mid_write = true;
            break;
        }
        if (waitpid(pid, &status, WNOHANG) == pid) {
            o.exit_status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
            return o;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    REQUIRE(waitpid(pid, &status, 0) == pid);
    o.exit_status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return o;
}

}  // namespace

TEST_CASE("SIGINT or SIGTERM during the write removes the temporary and keeps the previous output",
          "[interrupt]") {
    TempDir dir;
    const std::string in = dir.file("long.wav");
    const std::string out = dir.file("out.ogg");
    // 8 s stereo, x4 with a fixed window: the analysis is quick, and the Vorbis encoding of
    // 32 s of output keeps the temporary file open long enough to be caught.
    tfwarp_test::write_raw(in, SF_FORMAT_WAV | SF_FORMAT_PCM_16, 44100, 2,
                           tfwarp_test::harmonic_pcm16(44100 * 8, 2, 44100, 150.0));
    const std::string previous = "the previous output, which must survive\n";
    const std::vector<std::string> args = {"stretch", in, out, "--factor", "4", "--window", "1024"};

    for (const int sig : {SIGINT, SIGTERM, SIGHUP, SIGQUIT}) {
        INFO("signal " << sig);
        std::ofstream(out, std::ios::binary) << previous;
        // A loaded machine may finish before the poll sees the temporary: try a few times.
        Outcome o;
        for (int attempt = 0; attempt < 3 && !o.signalled_mid_write; ++attempt) {
            o = interrupt_while_writing(dir, args, sig);
            if (!o.signalled_mid_write) {
                CHECK(o.exit_status == 0);
                std::ofstream(out, std::ios::binary) << previous;
            }
        }
        REQUIRE(o.signalled_mid_write);
        CHECK(o.exit_status == 128 + sig);  // 130 / 143, as a shell reports a signal
        CHECK(dir.temp_leftovers().empty());
        CHECK(slurp(out) == previous);
    }
}

// A walk long enough that its video is still being encoded when the poll sees the temporary.
std::string long_walk_bvh(int frames) {
    std::string s =
        "HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0 0\n"
        "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
        "\tJOINT Leg\n\t{\n\t\tOFFSET 0 -10 0\n\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
        "\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 -10 0\n\t\t}\n\t}\n}\nMOTION\n";
    s += "Frames: " + std::to_string(frames) + "\nFrame Time: 0.0333333\n";
    for (int f = 0; f < frames; ++f)
        s += std::to_string(f * 0.3) + " 20 0 0 0 0 " + std::to_string(30 * ((f / 15) % 2 ? 1 : -1)) +
             " 0 0\n";
    return s;
}

TEST_CASE("a signal during preview removes the media plugin's temporary video too", "[interrupt]") {
    TempDir dir;
    std::ofstream(dir.file("walk.bvh"), std::ios::binary) << long_walk_bvh(3000);
    const std::string out = dir.file("preview.mp4");
    const std::vector<std::string> args = {"preview", out,      "--motion", dir.file("walk.bvh"),
                                           "--size",  "320x240"};
    for (const int sig : {SIGTERM, SIGHUP}) {
        INFO("signal " << sig);
        Outcome o;
        for (int attempt = 0; attempt < 3 && !o.signalled_mid_write; ++attempt) {
            o = interrupt_while_writing(dir, args, sig);
            if (!o.signalled_mid_write) std::remove(out.c_str());
        }
        REQUIRE(o.signalled_mid_write);
        CHECK(o.exit_status == 128 + sig);
        CHECK(dir.temp_leftovers().empty());
        CHECK_FALSE(std::ifstream(out).good());
    }
}

TEST_CASE("a run that is not interrupted exits 0 with its output in place", "[interrupt]") {
    TempDir dir;
    const std::string in = dir.file("in.wav");
    const std::string out = dir.file("out.wav");
    tfwarp_test::write_raw(in, SF_FORMAT_WAV | SF_FORMAT_PCM_16, 16000, 1,
                           tfwarp_test::harmonic_pcm16(16000, 1, 16000, 150.0));
    const pid_t pid = spawn_tfwarp({"stretch", in, out, "--factor", "1.5", "--report", dir.file("r.json")});
    int status = 0;
    REQUIRE(waitpid(pid, &status, 0) == pid);
    REQUIRE(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 0);
    CHECK(tfwarp_test::read_raw(out).frames() == 24000);
    CHECK(slurp(dir.file("r.json")).find("\"output_frames\": 24000") != std::string::npos);
    CHECK(dir.temp_leftovers().empty());
}
