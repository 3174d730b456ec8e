// The progress bar through the real binary on a pseudo-terminal, as a user at a terminal sees
// it: motion, align and batch draw one on stderr (audio's own is tested with the unit); none
// with -q, and none when stderr is a pipe or a file. TFWARP_PROGRESS_AFTER_SECONDS=0 stands in
// for a run that lasts longer than the bar's delay.
#include <catch2/catch.hpp>

#include <cerrno>
#include <fstream>
#include <string>
#include <vector>

#include <pty.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli_helpers.hpp"
#include "cli_run.hpp"
#include "preview_fixtures.hpp"
#include "temp_dir.hpp"

using tfwarp_test::TempDir;

namespace {

struct PtyRun {
    int status = -1;
    std::string terminal;  // what the program wrote to the terminal (stdout and stderr)
};

// tfwarp `args` with stdout and stderr on a new pseudo-terminal; its output as the terminal got it.
PtyRun run_on_terminal(const std::vector<std::string>& args) {
    int master = -1;
    const pid_t pid = forkpty(&master, nullptr, nullptr, nullptr);
    REQUIRE(pid >= 0);
    if (pid == 0) {
        setenv("TFWARP_PROGRESS_AFTER_SECONDS", "0", 1);
        std::vector<char*> argv{const_cast<char*>(TFWARP_BINARY)};
        for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
        argv.push_back(nullptr);
        execv(TFWARP_BINARY, argv.data());
        _exit(127);
    }
    PtyRun r;
    char buf[4096];
    for (;;) {
        const ssize_t n = read(master, buf, sizeof buf);
        if (n > 0) r.terminal.append(buf, static_cast<std::size_t>(n));
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) break;  // EIO once the child has closed its side
    }
    close(master);
    int status = 0;
    REQUIRE(waitpid(pid, &status, 0) == pid);
    r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
}

bool has_bar(const std::string& s) {
    return s.find("100%") != std::string::npos && s.find("[#") != std::string::npos;
}

}  // namespace

TEST_CASE("motion, align and batch draw a progress bar on a terminal, none with -q", "[progress_cli]") {
    TempDir dir;
    const std::string walk = dir.file("walk.bvh");
    preview_fixtures::write_text(walk, preview_fixtures::event_bvh(120, 30, 60, 1.0));
    const std::string guide = tfwarp_test::make_wav(dir, "guide.wav", 22050 * 2);
    const std::string dub = tfwarp_test::make_wav(dir, "dub.wav", 22050 * 2 + 2000);
    const std::string jobs = dir.file("jobs.csv");
    std::ofstream(jobs) << "stretch," << guide << "," << dir.file("j1.wav") << ",--factor 1.5\n"
                        << "stretch," << walk << "," << dir.file("j2.bvh") << ",--factor 2\n";
    const std::vector<std::vector<std::string>> commands = {
        {"stretch", walk, dir.file("out.bvh"), "--factor", "1.5"},
        {"loop", walk, dir.file("loop.bvh"), "--cycles", "2", "--window", "30"},
        {"align", guide, dub, dir.file("aligned.wav"), "--force"},
        {"batch", jobs},
    };
    for (const auto& args : commands) {
        INFO(args.front());
        const PtyRun shown = run_on_terminal(args);
        INFO(shown.terminal);
        CHECK(shown.status == 0);
        CHECK(has_bar(shown.terminal));
        std::vector<std::string> quiet = args;
        quiet.push_back("-q");
        const PtyRun hidden = run_on_terminal(quiet);
        INFO(hidden.terminal);
        CHECK(hidden.status == 0);
        CHECK(hidden.terminal.find('%') == std::string::npos);
        // Into a file (not a terminal) there is no bar even with no delay.
        const tfwarp_test::Run piped = tfwarp_test::run_tfwarp(args, "TFWARP_PROGRESS_AFTER_SECONDS=0");
        CHECK(piped.status == 0);
        CHECK(piped.err.find('%') == std::string::npos);
    }
}
