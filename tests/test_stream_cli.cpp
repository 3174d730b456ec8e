// `tfwarp stretch` streams: standard input and output work for WAV, and give the same bytes as
// files; a long input is processed in several sections.
#include <catch2/catch.hpp>

#include <sys/wait.h>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>

#include <nlohmann/json.hpp>

#include "cli_run.hpp"
#include "temp_dir.hpp"

using tfwarp_test::slurp;

namespace {

int sh(const std::string& cmd) {
    const int raw = std::system(cmd.c_str());
    return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

}  // namespace

TEST_CASE("stretch from standard input to standard output equals the file path", "[stream][cli]") {
    tfwarp_test::TempDir dir;
    const std::string bin = TFWARP_BINARY;
    const std::string voice = std::string(TFWARP_SOURCE_DIR) + "/media/voice.wav";
    REQUIRE(sh(bin + " stretch " + voice + " " + dir.file("file.wav") + " --factor 1.3 > /dev/null") == 0);
    REQUIRE(sh(bin + " stretch - - --factor 1.3 < " + voice + " > " + dir.file("pipe.wav") + " 2> " +
               dir.file("err.txt")) == 0);
    REQUIRE(slurp(dir.file("pipe.wav")) == slurp(dir.file("file.wav")));
    // The summary went to standard error, not into the audio.
    REQUIRE(slurp(dir.file("err.txt")).find("-> -:") != std::string::npos);
    // A pipe has no known length: only --factor can say how long the output is.
    REQUIRE(sh("cat " + voice + " | " + bin + " stretch - " + dir.file("x.wav") +
               " --length 1000 2> /dev/null") == 2);
}

TEST_CASE("a long input is stretched in sections with an exact length", "[stream][cli]") {
    tfwarp_test::TempDir dir;
    const std::string bin = TFWARP_BINARY;
    const std::string in = dir.file("long.wav");
    REQUIRE(sh("sox -n -r 16000 -c 2 -b 16 " + in +
               " synth 40 sine 300:900 pinknoise vol 0.3 2> /dev/null") == 0);
    REQUIRE(sh(bin + " stretch " + in + " " + dir.file("out.wav") + " --factor 1.1 --report " +
               dir.file("r.json") + " > /dev/null") == 0);
    const auto report = nlohmann::json::parse(slurp(dir.file("r.json")));
    REQUIRE(report["sections"].get<int>() == 7);  // six of 6 s and the 4 s remainder
    REQUIRE(report["output_frames"].get<long>() == std::lround(1.1 * 16000 * 40));
}

TEST_CASE("stretch takes the audio of a media container; a film container as output is a film",
          "[stream][cli]") {
    tfwarp_test::TempDir dir;
    const std::string bin = TFWARP_BINARY;
    const std::string mp4 = dir.file("clip.mp4");
    REQUIRE(sh("ffmpeg -nostdin -v error -y -f lavfi -i sine=frequency=440:duration=2 -f lavfi -i "
               "testsrc=duration=2:size=64x48 -shortest " +
               mp4) == 0);
    REQUIRE(sh(bin + " stretch " + mp4 + " " + dir.file("out.wav") + " --factor 1.5 --report " +
               dir.file("r.json") + " > /dev/null") == 0);
    const auto report = nlohmann::json::parse(slurp(dir.file("r.json")));
    const long in_frames = report["input_frames"].get<long>();
    REQUIRE(std::abs(in_frames - 88200) <= 45);  // AAC padding trimmed to the stated duration
    REQUIRE(report["output_frames"].get<long>() == std::lround(1.5 * in_frames));
    // An audio-only container is read, not written; a film container gets the retimed film.
    REQUIRE(sh(bin + " stretch " + mp4 + " " + dir.file("out.m4a") + " --factor 1.5 2> /dev/null") == 2);
    REQUIRE(sh(bin + " stretch " + mp4 + " " + dir.file("out.mp4") +
               " --factor 1.5 --preset ultrafast > /dev/null") == 0);
    REQUIRE(dir.temp_leftovers().empty());
}
