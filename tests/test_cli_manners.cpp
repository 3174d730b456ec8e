// The command line as a new user meets it: mistyped commands and options, a bare `tfwarp`, and
// -q/-v on every command. Run through the real binary.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <sndfile.h>
#include <nlohmann/json.hpp>

#include "cli_helpers.hpp"
#include "cli_run.hpp"
#include "sndfile_fixture.hpp"
#include "temp_dir.hpp"

using tfwarp_test::contains;
using tfwarp_test::line_count;
using tfwarp_test::make_wav;
using tfwarp_test::quote;
using tfwarp_test::Run;
using tfwarp_test::slurp;
using tfwarp_test::TempDir;
using tfwarp_test::tfwarp;

TEST_CASE("a mistyped command or option gets the nearest name and the usage, in one line", "[cli]") {
    TempDir dir;
    const std::string in = make_wav(dir, "in.wav", 8000);
    const Run cmd = tfwarp({"strech", in, dir.file("o.wav"), "--factor", "1.2"});
    CHECK(cmd.status == 2);
    CHECK(line_count(cmd.err) == 1);
    CHECK(contains(cmd.err, "did you mean 'stretch'?"));
    const Run opt = tfwarp({"stretch", in, dir.file("o.wav"), "--facter", "1.2"});
    CHECK(opt.status == 2);
    CHECK(line_count(opt.err) == 1);
    CHECK(contains(opt.err, "did you mean '--factor'?"));
    CHECK(contains(opt.err, "usage: tfwarp stretch"));
    const Run swapped = tfwarp({"cycle", in, "--jsno"});
    CHECK(contains(swapped.err, "did you mean '--json'?"));
    const Run far = tfwarp({"stretch", in, dir.file("o.wav"), "--bogus", "1"});
    CHECK(far.status == 2);
    CHECK_FALSE(contains(far.err, "did you mean"));
    const Run bare = tfwarp({});
    CHECK(bare.status == 2);
    CHECK(line_count(bare.err) == 1);
    for (const std::string c :
         {"stretch", "cycle", "loop", "sync", "align", "preview", "plot", "info", "batch"})
        CHECK(contains(bare.err, c));
    CHECK(dir.entries() == std::vector<std::string>{"in.wav"});
}

TEST_CASE("every command takes --quiet and --verbose: quiet drops the summary, verbose adds the stages",
          "[cli]") {
    for (const std::string c :
         {"stretch", "cycle", "loop", "sync", "align", "preview", "plot", "info", "batch"}) {
        const Run help = tfwarp({c, "--help"});
        INFO(c);
        CHECK(contains(help.out, "-q,--quiet"));
        CHECK(contains(help.out, "-v,--verbose"));
    }
    TempDir dir;
    const std::string in = make_wav(dir, "in.wav", 22050);
    const Run normal = tfwarp({"stretch", in, dir.file("a.wav"), "--factor", "1.3"});
    CHECK(line_count(normal.out) == 1);
    const Run quiet = tfwarp({"stretch", in, dir.file("b.wav"), "--factor", "1.3", "-q"});
    CHECK(quiet.status == 0);
    CHECK(quiet.out.empty());
    CHECK(quiet.err.empty());
    CHECK(slurp(dir.file("a.wav")) == slurp(dir.file("b.wav")));
    const Run verbose = tfwarp({"stretch", in, dir.file("c.wav"), "--factor", "1.3", "--verbose"});
    CHECK(line_count(verbose.out) == 1);
    CHECK(contains(verbose.err, "analyse"));
    CHECK(tfwarp({"stretch", in, dir.file("d.wav"), "--factor", "1.3", "-q", "-v"}).status == 2);
}

TEST_CASE("cycle with the period beyond its search range says where the strongest repetition is", "[cli]") {
    // The paper's Fig. 14 kind of signal at 1 kHz: periods of 115 and 23 samples, so the cycle
    // (115 ms) lies beyond audio's default 2 .. 50 ms, where only the 23-sample part repeats.
    TempDir dir;
    std::vector<float> x(4000);
    for (std::size_t t = 0; t < x.size(); ++t)
        x[t] = static_cast<float>(0.5 * std::sin(2 * M_PI * t / 115.0) + 0.3 * std::sin(2 * M_PI * t / 23.0));
    const std::string in = dir.file("fig14.wav");
    tfwarp_test::write_raw_float(in, SF_FORMAT_WAV | SF_FORMAT_FLOAT, 1000, 1, x);
    const Run r = tfwarp({"cycle", in});
    CHECK(r.status == 0);
    CHECK(contains(r.out, "no clear cycle in 2 .. 50 ms"));
    CHECK(contains(r.out, "use --max-seconds"));
    const Run json = tfwarp({"cycle", in, "--json"});
    const nlohmann::json j = nlohmann::json::parse(json.out);
    CHECK_FALSE(j["found"].get<bool>());
    CHECK(std::abs(j["beyond_seconds"].get<double>() - 0.115) < 0.0005);
    CHECK(j["beyond_confidence"].get<double>() > j["confidence"].get<double>() + 0.1);
    const Run wide = tfwarp({"cycle", in, "--max-seconds", "0.2"});
    CHECK(contains(wide.out, "cycle 115.0"));
    // A cycle inside the range is reported as before.
    for (std::size_t t = 0; t < x.size(); ++t) x[t] = static_cast<float>(0.5 * std::sin(2 * M_PI * t / 23.0));
    tfwarp_test::write_raw_float(in, SF_FORMAT_WAV | SF_FORMAT_FLOAT, 1000, 1, x);
    CHECK(contains(tfwarp({"cycle", in}).out, "cycle 23.0"));
}
