// End to end: the tfwarp binary run as a user runs it, on files made here with libsndfile.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <sndfile.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include "cli_run.hpp"
#include "sndfile_fixture.hpp"
#include "temp_dir.hpp"

using tfwarp_test::quote;
using tfwarp_test::Run;
using tfwarp_test::slurp;
using tfwarp_test::TempDir;

namespace {

Run tfwarp(const std::vector<std::string>& args) { return tfwarp_test::run_tfwarp(args); }

bool exists(const std::string& path) {
    struct stat st {};
    return lstat(path.c_str(), &st) == 0;
}

std::size_t line_count(const std::string& s) {
    std::size_t n = 0;
    for (char c : s) n += c == '\n';
    return n;
}

// A failure as the tools promise it: exit 2, one line on stderr, nothing on stdout.
void check_error_run(const Run& r, const std::string& expect_in_message = "") {
    INFO("stderr: " << r.err);
    CHECK(r.status == 2);
    CHECK(r.err.rfind("tfwarp: error: ", 0) == 0);
    CHECK(line_count(r.err) == 1);
    CHECK(r.out.empty());
    if (!expect_in_message.empty()) CHECK(r.err.find(expect_in_message) != std::string::npos);
}

std::string make_wav(const TempDir& dir, const std::string& name, std::size_t frames, int channels = 1,
                     int rate = 22050) {
    const std::string path = dir.file(name);
    tfwarp_test::write_raw(path, SF_FORMAT_WAV | SF_FORMAT_PCM_16, rate, channels,
                           tfwarp_test::harmonic_pcm16(frames, channels, rate, 150.0));
    return path;
}

}  // namespace

TEST_CASE("tfwarp --help and --version exit 0", "[cli]") {
    const Run help = tfwarp({"--help"});
    CHECK(help.status == 0);
    CHECK(help.out.find("stretch") != std::string::npos);
    const Run sub_help = tfwarp({"stretch", "--help"});
    CHECK(sub_help.status == 0);
    CHECK(sub_help.out.find("--factor") != std::string::npos);
    CHECK(tfwarp({"cycle", "--help"}).status == 0);
    CHECK(tfwarp({"info", "--help"}).status == 0);
    const Run version = tfwarp({"--version"});
    CHECK(version.status == 0);
    CHECK(version.out.rfind("tfwarp ", 0) == 0);
}

TEST_CASE("tfwarp stretch --factor gives exactly round(R x N) samples", "[cli]") {
    TempDir dir;
    const std::size_t n = 22050;  // 1 s
    const std::string in = make_wav(dir, "in.wav", n);
    for (const double r : {0.25, 0.5, 0.8, 1.0, 1.37, 2.0, 3.3, 4.0}) {
        INFO("factor " << r);
        const std::string out = dir.file("out.wav");
        const Run run = tfwarp({"stretch", in, out, "--factor", std::to_string(r)});
        INFO(run.err);
        REQUIRE(run.status == 0);
        CHECK(line_count(run.out) == 1);
        const auto a = tfwarp_test::read_raw(out);
        CHECK(a.frames() == static_cast<std::size_t>(std::llround(r * n)));
        CHECK(a.rate == 22050);
        CHECK(a.format == (SF_FORMAT_WAV | SF_FORMAT_PCM_16));
    }
    CHECK(dir.temp_leftovers().empty());
}

TEST_CASE("tfwarp stretch --factor 1 returns the 16-bit input bit for bit", "[cli]") {
    TempDir dir;
    const std::string in = make_wav(dir, "in.wav", 30000, 2);
    const std::string out = dir.file("same.wav");
    REQUIRE(tfwarp({"stretch", in, out, "--factor", "1"}).status == 0);
    CHECK(tfwarp_test::read_raw(out).samples == tfwarp_test::read_raw(in).samples);
}

TEST_CASE("tfwarp stretch --length and --duration give exactly the requested samples", "[cli]") {
    TempDir dir;
    const std::size_t n = 20000;
    const std::string in = make_wav(dir, "in.wav", n);
    const std::string out = dir.file("out.wav");
    for (const long long len : {5000LL, 5001LL, 12345LL, 19999LL, 20000LL, 20001LL, 33333LL, 80000LL}) {
        INFO("length " << len);
        const Run run = tfwarp({"stretch", in, out, "--length", std::to_string(len)});
        INFO(run.err);
        REQUIRE(run.status == 0);
        CHECK(tfwarp_test::read_raw(out).frames() == static_cast<std::size_t>(len));
    }
    for (const double s : {0.5, 1.2345, 2.0, 3.0}) {
        INFO("duration " << s);
        const Run run = tfwarp({"stretch", in, out, "--duration", std::to_string(s)});
        INFO(run.err);
        REQUIRE(run.status == 0);
        CHECK(tfwarp_test::read_raw(out).frames() == static_cast<std::size_t>(std::llround(s * 22050)));
    }
}

TEST_CASE("tfwarp stretch --timemap ends at the last pair, or at --duration", "[cli]") {
    TempDir dir;
    const std::string in = make_wav(dir, "in.wav", 22050);  // 1 s
    const std::string map = dir.file("map.csv");
    std::ofstream(map) << "input_s,output_s\n# slow start, fast end\n0.5,0.8\n1.0,1.25\n";
    const std::string out = dir.file("out.wav");
    Run run = tfwarp({"stretch", in, out, "--timemap", map});
    INFO(run.err);
    REQUIRE(run.status == 0);
    CHECK(tfwarp_test::read_raw(out).frames() == static_cast<std::size_t>(std::llround(1.25 * 22050)));

    const std::string partial = dir.file("partial.json");
    std::ofstream(partial) << "{\"points\": [[0.5, 0.6]]}";
    run = tfwarp({"stretch", in, out, "--timemap", partial, "--duration", "1.5"});
    INFO(run.err);
    REQUIRE(run.status == 0);
    CHECK(tfwarp_test::read_raw(out).frames() == static_cast<std::size_t>(std::llround(1.5 * 22050)));
}

TEST_CASE("tfwarp stretch keeps a stereo file's two channels on one plan", "[cli]") {
    TempDir dir;
    // The right channel is the left one negated: one shared plan keeps it so exactly.
    const std::string in = make_wav(dir, "stereo.wav", 22050, 2);
    const std::string out = dir.file("out.wav");
    REQUIRE(tfwarp({"stretch", in, out, "--factor", "1.5"}).status == 0);
    const auto a = tfwarp_test::read_raw(out);
    REQUIRE(a.channels == 2);
    CHECK(a.frames() == 33075);
    std::size_t mismatched = 0;
    for (std::size_t f = 0; f < a.frames(); ++f)
        mismatched += std::abs(a.samples[2 * f] / 65536 + a.samples[2 * f + 1] / 65536) > 1;
    CHECK(mismatched == 0);
}

TEST_CASE("tfwarp stretch --report writes the lengths, windows and timing", "[cli]") {
    TempDir dir;
    const std::string in = make_wav(dir, "in.wav", 22050);
    const std::string out = dir.file("out.flac");
    const std::string report = dir.file("report.json");
    const Run run = tfwarp({"stretch", in, out, "--factor", "2", "--window", "441", "--report", report});
    INFO(run.err);
    REQUIRE(run.status == 0);
    const auto j = nlohmann::json::parse(slurp(report));
    CHECK(j["input_frames"] == 22050);
    CHECK(j["output_frames"] == 44100);
    CHECK(j["rate"] == 22050.0);
    CHECK(j["channels"] == 1);
    CHECK(j["window_mode"] == "fixed");
    CHECK(j["input_windows"].get<int>() > 10);
    CHECK(j["output_windows"].get<int>() > j["input_windows"].get<int>());
    CHECK(j["jumps"].get<int>() > 0);
    CHECK(j["clipped_samples"] == 0);
    for (const char* phase : {"read", "analyse", "plan", "warp", "write", "total"})
        CHECK(j["timing_ms"].contains(phase));
    const auto a = tfwarp_test::read_raw(out);
    CHECK((a.format & SF_FORMAT_TYPEMASK) == SF_FORMAT_FLAC);
    CHECK(a.frames() == 44100);
}

TEST_CASE("tfwarp stretch --report on motion times each stage, within the total", "[cli]") {
    TempDir dir;
    const std::string out = dir.file("out.bvh"), report = dir.file("report.json");
    const Run run = tfwarp({"stretch", std::string(TFWARP_SOURCE_DIR) + "/media/walk.bvh", out, "--factor",
                            "2", "--report", report});
    INFO(run.err);
    REQUIRE(run.status == 0);
    const auto j = nlohmann::json::parse(slurp(report));
    CHECK(j["output_frames"].get<int>() == 2 * j["input_frames"].get<int>());
    double stages = 0;
    for (const char* phase : {"read", "curves", "analyse", "warp", "euler", "feet", "write"}) {
        INFO(phase);
        REQUIRE(j["timing_ms"].contains(phase));
        CHECK(j["timing_ms"][phase].get<double>() >= 0.0);
        stages += j["timing_ms"][phase].get<double>();
    }
    // The stages are laps of one clock, so together they cannot exceed its total.
    CHECK(stages > 0.0);
    CHECK(stages <= j["timing_ms"]["total"].get<double>() + 1e-6);
}

TEST_CASE("tfwarp info and cycle report the file's facts", "[cli]") {
    TempDir dir;
    const std::string in = make_wav(dir, "in.wav", 44100, 2, 44100);
    Run run = tfwarp({"info", in, "--json"});
    REQUIRE(run.status == 0);
    auto j = nlohmann::json::parse(run.out);
    CHECK(j["frames"] == 44100);
    CHECK(j["rate"] == 44100.0);
    CHECK(j["channels"] == 2);
    CHECK(j["duration_seconds"] == Approx(1.0));
    CHECK(j["format"] == "WAV, 16-bit PCM");
    CHECK(tfwarp({"info", in}).status == 0);

    // The fixture's stereo right channel is the left one negated, so its mix is silence:
    // the cycle is measured on a mono 150 Hz harmonic signal.
    const std::string mono = make_wav(dir, "mono.wav", 44100, 1, 44100);
    run = tfwarp({"cycle", mono, "--json"});
    INFO(run.err);
    REQUIRE(run.status == 0);
    j = nlohmann::json::parse(run.out);
    CHECK(j["found"] == true);
    CHECK(j["cycle_samples"].get<double>() == Approx(44100.0 / 150.0).margin(1.0));
    CHECK(j["cycle_seconds"].get<double>() == Approx(1.0 / 150.0).margin(1.0 / 44100));
    CHECK(j["confidence"].get<double>() > 0.5);
    CHECK(tfwarp({"cycle", mono}).status == 0);
}

TEST_CASE("tfwarp errors exit 2 with one line and leave no output or temporary file", "[cli]") {
    TempDir dir;
    const std::string in = make_wav(dir, "in.wav", 22050);
    const std::string out = dir.file("out.wav");
    const std::vector<std::string> before = dir.entries();

    auto check_clean = [&](const Run& r, const std::string& expect = "") {
        check_error_run(r, expect);
        CHECK_FALSE(exists(out));
        CHECK(dir.entries() == before);
    };

    SECTION("missing input") {
        check_clean(tfwarp({"stretch", dir.file("nope.wav"), out, "--factor", "2"}), "no such file");
    }
    SECTION("empty input") {
        const std::string empty = dir.file("empty.wav");
        std::ofstream(empty).close();
        const auto with_empty = dir.entries();
        check_error_run(tfwarp({"stretch", empty, out, "--factor", "2"}), "empty");
        CHECK(dir.entries() == with_empty);
    }
    SECTION("a text file renamed .wav") {
        const std::string text = dir.file("text.wav");
        std::ofstream(text) << "not audio at all\n";
        const auto with_text = dir.entries();
        check_error_run(tfwarp({"stretch", text, out, "--factor", "2"}), text);
        CHECK(dir.entries() == with_text);
    }
    SECTION("factors that are not a stretch") {
        for (const std::string f : {"0", "-1", "nan", "inf", "1e9", "0.04", "21", "abc"}) {
            INFO("factor " << f);
            check_clean(tfwarp({"stretch", in, out, "--factor", f}));
        }
        check_clean(tfwarp({"stretch", in, out, "--factor", "1e9"}), "0.05 .. 20");
    }
    SECTION("lengths and durations that are not possible") {
        check_clean(tfwarp({"stretch", in, out, "--length", "0"}));
        check_clean(tfwarp({"stretch", in, out, "--length", "-5"}));
        check_clean(tfwarp({"stretch", in, out, "--length", "1000000"}), "0.05 .. 20");
        check_clean(tfwarp({"stretch", in, out, "--duration", "-1"}));
        check_clean(tfwarp({"stretch", in, out, "--duration", "nan"}));
    }
    SECTION("OUT equal to IN, by name or through a symlink or hard link") {
        check_clean(tfwarp({"stretch", in, in, "--factor", "2"}), "same file");
        REQUIRE(symlink(in.c_str(), dir.file("link.wav").c_str()) == 0);
        REQUIRE(link(in.c_str(), dir.file("hard.wav").c_str()) == 0);
        const auto with_links = dir.entries();
        check_error_run(tfwarp({"stretch", in, dir.file("link.wav"), "--factor", "2"}), "same file");
        check_error_run(tfwarp({"stretch", in, dir.file("hard.wav"), "--factor", "2"}), "same file");
        check_error_run(tfwarp({"stretch", dir.file("link.wav"), in, "--factor", "2"}), "same file");
        CHECK(dir.entries() == with_links);
        CHECK(tfwarp_test::read_raw(in).frames() == 22050);
    }
    SECTION("missing output folder, or a folder as output") {
        check_clean(tfwarp({"stretch", in, dir.file("no/such/out.wav"), "--factor", "2"}), "does not exist");
        check_clean(tfwarp({"stretch", in, dir.path(), "--factor", "2"}), "is a directory");
    }
    SECTION("not exactly one length option") {
        check_clean(tfwarp({"stretch", in, out, "--factor", "2", "--length", "1000"}), "exactly one");
        check_clean(tfwarp({"stretch", in, out, "--factor", "2", "--duration", "1"}), "exactly one");
        check_clean(tfwarp({"stretch", in, out}), "exactly one");
    }
    SECTION("a bad time map") {
        const std::string map = dir.file("bad.csv");
        std::ofstream(map) << "input_s,output_s\n0,0\n0.5,x\n";
        const auto with_map = dir.entries();
        check_error_run(tfwarp({"stretch", in, out, "--timemap", map}), map + ":3:");
        CHECK(dir.entries() == with_map);
        std::ofstream(map) << "0.5,0.5\n0.4,0.9\n";  // not increasing
        check_error_run(tfwarp({"stretch", in, out, "--timemap", map}), map);
        check_error_run(tfwarp({"stretch", in, out, "--timemap", dir.file("none.csv")}), "no such file");
        CHECK(dir.entries() == with_map);
    }
    SECTION("unknown output extension") {
        check_clean(tfwarp({"stretch", in, dir.file("out.mp3"), "--factor", "2"}), "write audio as");
        CHECK_FALSE(exists(dir.file("out.mp3")));
    }
    SECTION("command line errors") {
        check_clean(tfwarp({"stretch", in}));
        check_clean(tfwarp({"stretch", in, out, "--factor"}));
        check_clean(tfwarp({"stretch", in, out, "--bogus", "1"}));
        check_clean(tfwarp({}));
        check_clean(tfwarp({"frobnicate"}));
        check_clean(tfwarp({"stretch", in, out, "--factor", "2", "--window", "1"}));
    }
    SECTION("a broken motion file goes the same way") {
        const std::string bvh = dir.file("walk.bvh");
        std::ofstream(bvh) << "HIERARCHY\n";
        const auto with_bvh = dir.entries();
        check_error_run(tfwarp({"stretch", bvh, dir.file("out.bvh"), "--factor", "2"}), bvh);
        check_error_run(tfwarp({"info", bvh}), bvh);
        CHECK(dir.entries() == with_bvh);
    }
    SECTION("info and cycle on a missing file") {
        check_clean(tfwarp({"info", dir.file("nope.wav")}), "no such file");
        check_clean(tfwarp({"cycle", dir.file("nope.wav"), "--json"}), "no such file");
    }
}

TEST_CASE("tfwarp interrupted by SIGTERM leaves no temporary file", "[cli]") {
    TempDir dir;
    // Long enough that the signal arrives while it works (analysis of 60 s stereo).
    const std::string in = make_wav(dir, "long.wav", 44100 * 60, 2, 44100);
    const std::string out = dir.file("out.wav");
    const std::string cmd = quote(TFWARP_BINARY) + " stretch " + quote(in) + " " + quote(out) +
                            " --factor 1.5 >/dev/null 2>&1 & pid=$!; sleep 0.3; kill -TERM $pid; "
                            "wait $pid; echo $? >" +
                            quote(dir.file("rc"));
    std::system(cmd.c_str());
    const std::string rc = slurp(dir.file("rc"));
    std::remove(dir.file("rc").c_str());
    // 143 when the signal came in time; 0 when the machine finished first. Either way: no
    // temporary, and an output only if it finished.
    CHECK((rc == "143\n" || rc == "0\n"));
    CHECK(dir.temp_leftovers().empty());
    if (rc == "143\n") CHECK_FALSE(exists(out));
}
