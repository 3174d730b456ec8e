#include <catch2/catch.hpp>

#include <csignal>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "av/atomic_file.hpp"
#include "av/error.hpp"
#include "av/file_set.hpp"
#include "av/mapped_file.hpp"
#include "temp_dir.hpp"

using tfwarp_test::TempDir;

namespace {

void write_file(const std::string& path, const std::string& text) {
    std::ofstream(path, std::ios::binary) << text;
}

std::string read_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

bool exists(const std::string& path) {
    struct stat st {};
    return lstat(path.c_str(), &st) == 0;
}

}  // namespace

TEST_CASE("AtomicFile creates a hidden temporary beside the target and renames it on commit",
          "[atomic_file]") {
    TempDir dir;
    const std::string target = dir.file("out.wav");
    {
        av::AtomicFile file(target);
        const std::string temp = file.temp_path();
        // Hidden, named for this process, with the target's extension, not its whole name.
        const std::string prefix = dir.path() + "/.tfw" + std::to_string(getpid()) + "-";
        CHECK(temp.rfind(prefix, 0) == 0);
        CHECK(temp.size() == (prefix + "XXXXXX.wav").size());
        CHECK(temp.substr(temp.size() - 4) == ".wav");
        CHECK(exists(temp));
        CHECK_FALSE(exists(target));
        write_file(temp, "finished");
        file.commit();
        CHECK_FALSE(exists(temp));
    }
    CHECK(read_file(target) == "finished");
    CHECK(dir.entries() == std::vector<std::string>{"out.wav"});
}

TEST_CASE("AtomicFile without commit removes its temporary and leaves an existing target alone",
          "[atomic_file]") {
    TempDir dir;
    const std::string target = dir.file("keep.txt");
    write_file(target, "old");
    std::string temp;
    try {
        av::AtomicFile file(target);
        temp = file.temp_path();
        write_file(temp, "half-written");
        throw std::runtime_error("failure mid-write");
    } catch (const std::runtime_error&) {}
    CHECK_FALSE(temp.empty());
    CHECK_FALSE(exists(temp));
    CHECK(read_file(target) == "old");
    CHECK(dir.entries() == std::vector<std::string>{"keep.txt"});
}

TEST_CASE("AtomicFile gives a new file the umask's permissions, a replaced file its old ones",
          "[atomic_file]") {
    TempDir dir;
    const mode_t mask = umask(022);
    {
        av::AtomicFile file(dir.file("new.txt"));
        file.commit();
    }
    struct stat st {};
    REQUIRE(stat(dir.file("new.txt").c_str(), &st) == 0);
    CHECK((st.st_mode & 0777) == 0644);

    chmod(dir.file("new.txt").c_str(), 0640);
    {
        av::AtomicFile file(dir.file("new.txt"));
        file.commit();
    }
    REQUIRE(stat(dir.file("new.txt").c_str(), &st) == 0);
    CHECK((st.st_mode & 0777) == 0640);
    umask(mask);
}

TEST_CASE("AtomicFile in a missing folder throws av::Error naming the target", "[atomic_file]") {
    TempDir dir;
    const std::string target = dir.file("nope/out.wav");
    CHECK_THROWS_WITH(av::AtomicFile(target), Catch::Contains(target));
}

TEST_CASE("SIGTERM and SIGINT remove live temporaries and exit 143 / 130", "[atomic_file]") {
    for (const int sig : {SIGTERM, SIGINT}) {
        TempDir dir;
        const std::string target = dir.file("out.wav");
        const pid_t pid = fork();
        REQUIRE(pid >= 0);
        if (pid == 0) {
            av::install_interrupt_cleanup();
            av::AtomicFile a(target);
            av::AtomicFile b(dir.file("report.json"));
            raise(sig);
            _exit(0);  // not reached: the handler exits
        }
        int status = 0;
        REQUIRE(waitpid(pid, &status, 0) == pid);
        REQUIRE(WIFEXITED(status));
        CHECK(WEXITSTATUS(status) == 128 + sig);
        CHECK(dir.entries().empty());
    }
}

TEST_CASE("check_output_path refuses the input itself, by any name", "[atomic_file]") {
    TempDir dir;
    const std::string in = dir.file("in.wav");
    write_file(in, "audio");

    CHECK_THROWS_AS(av::check_output_path(in, in), av::Error);
    CHECK_THROWS_WITH(av::check_output_path(in, in), Catch::Contains("same file"));

    REQUIRE(symlink(in.c_str(), dir.file("link.wav").c_str()) == 0);
    CHECK_THROWS_WITH(av::check_output_path(in, dir.file("link.wav")), Catch::Contains("same file"));
    CHECK_THROWS_WITH(av::check_output_path(dir.file("link.wav"), in), Catch::Contains("same file"));

    REQUIRE(link(in.c_str(), dir.file("hard.wav").c_str()) == 0);
    CHECK_THROWS_WITH(av::check_output_path(in, dir.file("hard.wav")), Catch::Contains("same file"));

    REQUIRE(mkdir(dir.file("sub").c_str(), 0755) == 0);
    CHECK_THROWS_WITH(av::check_output_path(in, dir.file("sub/../in.wav")), Catch::Contains("same file"));
    // A symlinked folder leading back to the input.
    REQUIRE(symlink(dir.path().c_str(), dir.file("sub/up").c_str()) == 0);
    CHECK_THROWS_WITH(av::check_output_path(in, dir.file("sub/up/in.wav")), Catch::Contains("same file"));

    CHECK_NOTHROW(av::check_output_path(in, dir.file("other.wav")));
    write_file(dir.file("existing.wav"), "x");
    CHECK_NOTHROW(av::check_output_path(in, dir.file("existing.wav")));
}

TEST_CASE("check_output_path refuses a missing folder, a folder as output, and a file as folder",
          "[atomic_file]") {
    TempDir dir;
    const std::string in = dir.file("in.wav");
    write_file(in, "audio");
    CHECK_THROWS_WITH(av::check_output_path(in, dir.file("missing/out.wav")),
                      Catch::Contains("does not exist"));
    CHECK_THROWS_WITH(av::check_output_path(in, dir.path()), Catch::Contains("is a directory"));
    CHECK_THROWS_WITH(av::check_output_path(in, dir.path() + "/"), Catch::Contains("is a directory"));
    CHECK_THROWS_WITH(av::check_output_path(in, in + "/out.wav"), Catch::Contains("not a folder"));
    CHECK_THROWS_AS(av::check_output_path(in, ""), av::Error);
}

TEST_CASE("check_output_path refuses a folder without write permission", "[atomic_file]") {
    TempDir dir;
    REQUIRE(mkdir(dir.file("ro").c_str(), 0555) == 0);
    if (geteuid() == 0) {
        // root may write anywhere, so access() cannot refuse; nothing to check here.
        SUCCEED("running as root: write permission is not enforced");
        return;
    }
    CHECK_THROWS_WITH(av::check_output_path("", dir.file("ro/out.wav")), Catch::Contains("not writable"));
}

TEST_CASE("AtomicFile::reserve leaves the size alone and commit gives back what was not written",
          "[atomic_file]") {
    TempDir dir;
    const std::string target = dir.file("big.bin");
    const std::string text(3 << 20, 'x');  // 3 MiB written of 8 MiB reserved
    {
        av::AtomicFile f(target);
        f.reserve(8ull << 20);
        struct stat st {};
        REQUIRE(stat(f.temp_path().c_str(), &st) == 0);
        CHECK(st.st_size == 0);  // blocks past the end only: nothing a reader could see
        // Where the file system supports it, the space is allocated now.
        INFO("blocks after reserve: " << st.st_blocks * 512);
        // Written as a writer does, without truncating (a truncation would free the blocks).
        const int fd = open(f.temp_path().c_str(), O_WRONLY);
        REQUIRE(fd >= 0);
        CHECK(write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size()));
        REQUIRE(fstat(fd, &st) == 0);
        close(fd);
        const bool reserved = st.st_blocks * 512 > static_cast<long long>(text.size()) + 65536;
        if (!reserved) WARN("this file system ignored the reservation: nothing to give back");
        f.commit();
    }
    CHECK(read_file(target) == text);
    struct stat st {};
    REQUIRE(stat(target.c_str(), &st) == 0);
    CHECK(st.st_size == static_cast<off_t>(text.size()));
    // Nothing past the end is kept (a page or file-system block of slack at most).
    CHECK(st.st_blocks * 512 <= static_cast<long long>(text.size()) + 65536);
}

TEST_CASE("AtomicFile::reserve of an absurd size (a lying header) reserves nothing and fails nothing",
          "[atomic_file]") {
    TempDir dir;
    const std::string target = dir.file("absurd.bin");
    {
        av::AtomicFile f(target);
        f.reserve(1ull << 60);
        struct stat st {};
        REQUIRE(stat(f.temp_path().c_str(), &st) == 0);
        CHECK(st.st_size == 0);
        CHECK(st.st_blocks == 0);
        write_file(f.temp_path(), "ok");
        f.commit();
    }
    CHECK(read_file(target) == "ok");
}

TEST_CASE("every catchable signal that ends the process removes all live temporaries, however many",
          "[atomic_file]") {
    for (const int sig : {SIGHUP, SIGQUIT, SIGPIPE, SIGALRM, SIGUSR1, SIGXCPU, SIGTERM}) {
        INFO("signal " << sig);
        TempDir dir;
        const pid_t pid = fork();
        REQUIRE(pid >= 0);
        if (pid == 0) {
            av::install_interrupt_cleanup();
            // More than any fixed table would hold (batch -j 70 has 70 live at once, and more).
            std::vector<std::unique_ptr<av::AtomicFile>> files;
            for (int i = 0; i < 200; ++i)
                files.push_back(
                    std::make_unique<av::AtomicFile>(dir.file("out" + std::to_string(i) + ".wav")));
            raise(sig);
            _exit(0);  // not reached: the handler exits
        }
        int status = 0;
        REQUIRE(waitpid(pid, &status, 0) == pid);
        REQUIRE(WIFEXITED(status));
        CHECK(WEXITSTATUS(status) == 128 + sig);
        CHECK(dir.entries().empty());
    }
}

TEST_CASE("a new temporary removes those nobody holds locked, whatever pid their name gives",
          "[atomic_file]") {
    // Names from another PID namespace (a container sharing the folder) may name no process
    // here although their owner runs, or a live process here although their owner is gone:
    // only the owner's lock tells.
    TempDir dir;
    const pid_t dead = fork();
    REQUIRE(dead >= 0);
    if (dead == 0) _exit(0);
    REQUIRE(waitpid(dead, nullptr, 0) == dead);
    const std::string stale = ".tfw" + std::to_string(dead) + "-a1b2c3.wav";
    const std::string reused = ".tfw" + std::to_string(getppid()) + "-d4e5f6.wav";
    const std::string live_elsewhere = ".tfw" + std::to_string(dead) + "-g7h8i9.wav";
    const std::string live_here = ".tfw" + std::to_string(getppid()) + "-j0k1l2.wav";
    write_file(dir.file(stale), "left by a killed run");
    write_file(dir.file(reused), "left by a killed run whose pid now names another process");
    write_file(dir.file(live_elsewhere), "being written in another PID namespace");
    write_file(dir.file(live_here), "being written by a running one");
    write_file(dir.file(".tfwnotapid-a1b2c3.wav"), "not ours");
    // The owners' locks, held from a child as another process would hold them.
    int ready[2], done[2];
    REQUIRE(pipe(ready) == 0);
    REQUIRE(pipe(done) == 0);
    const pid_t owner = fork();
    REQUIRE(owner >= 0);
    if (owner == 0) {
        const int a = open(dir.file(live_elsewhere).c_str(), O_RDONLY);
        const int b = open(dir.file(live_here).c_str(), O_RDONLY);
        const bool locked = flock(a, LOCK_EX) == 0 && flock(b, LOCK_EX) == 0;
        (void)!write(ready[1], locked ? "y" : "n", 1);
        char c;
        (void)!read(done[0], &c, 1);
        _exit(0);
    }
    char c = 0;
    REQUIRE(read(ready[0], &c, 1) == 1);
    REQUIRE(c == 'y');
    {
        av::AtomicFile f(dir.file("out.wav"));
        write_file(f.temp_path(), "new");
        f.commit();
    }
    (void)!write(done[1], "x", 1);
    REQUIRE(waitpid(owner, nullptr, 0) == owner);
    for (int fd : {ready[0], ready[1], done[0], done[1]}) close(fd);
    CHECK_FALSE(exists(dir.file(stale)));
    CHECK_FALSE(exists(dir.file(reused)));
    CHECK(exists(dir.file(live_elsewhere)));
    CHECK(exists(dir.file(live_here)));
    CHECK(exists(dir.file(".tfwnotapid-a1b2c3.wav")));
    CHECK(read_file(dir.file("out.wav")) == "new");
}

TEST_CASE("a temporary is locked while it is registered, also when staged in a file set", "[atomic_file]") {
    TempDir dir;
    auto locked = [](const std::string& path) {
        const int fd = open(path.c_str(), O_RDONLY);
        if (fd < 0) return false;
        const bool taken = flock(fd, LOCK_EX | LOCK_NB) == 0;
        close(fd);
        return !taken;
    };
    av::FileSet set;
    std::string temp;
    {
        av::AtomicFile f(dir.file("out.wav"));
        temp = f.temp_path();
        CHECK(locked(temp));
        write_file(temp, "staged");
        f.commit();
    }
    CHECK(locked(temp));  // staged, not yet renamed: still live
    set.commit();
    CHECK(read_file(dir.file("out.wav")) == "staged");
    CHECK_FALSE(locked(dir.file("out.wav")));
}

TEST_CASE("any name the folder takes can be a target: the temporary's name does not grow with it",
          "[atomic_file]") {
    TempDir dir;
    const std::string name = std::string(251, 'n') + ".wav";  // 255, the usual NAME_MAX
    {
        av::AtomicFile f(dir.file(name));
        CHECK(f.temp_path().size() < dir.path().size() + 40);
        write_file(f.temp_path(), "long");
        f.commit();
    }
    CHECK(read_file(dir.file(name)) == "long");
}

TEST_CASE("a mapped input truncated while it is read ends the run with one error line, exit 2",
          "[atomic_file]") {
    TempDir dir;
    const std::string input = dir.file("big.bvh");
    write_file(input, std::string(1 << 20, 'x'));
    const std::string err = dir.file("err.txt");
    const pid_t pid = fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
        const int fd = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        dup2(fd, 2);
        av::install_interrupt_cleanup();
        av::AtomicFile out(dir.file("out.bvh"));
        const av::MappedTextFile mapped(input);
        if (truncate(input.c_str(), 0) != 0) _exit(5);
        volatile char c = mapped.text()[600000];  // past the new end: SIGBUS
        (void)c;
        _exit(0);
    }
    int status = 0;
    REQUIRE(waitpid(pid, &status, 0) == pid);
    REQUIRE(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 2);
    CHECK(read_file(err) == "tfwarp: error: an input file was truncated while it was being read\n");
    CHECK_FALSE(exists(dir.file("out.bvh")));
    CHECK(dir.temp_leftovers().empty());
}
