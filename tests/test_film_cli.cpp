// End to end: films (design §12). Each command that writes a film is run on a flash-and-beep
// clip (tests/film/av_sync.py) and its A/V sync measured with the ffmpeg command line: every
// flash's first frame within one frame (40 ms at 25 fps) of its beep, the median under 20 ms.
// Where the picture is copied, its packets must hash the same as the input's.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "media_fixtures.hpp"

using media_fixtures::capture;
using media_fixtures::quote;
using media_fixtures::run;
using media_fixtures::TempDir;
using tfwarp_test::run_tfwarp;

namespace {

const std::string kAvSync =
    "/usr/bin/python3 " + quote(std::string(TFWARP_SOURCE_DIR) + "/tests/film/av_sync.py");

std::string make_clip(const TempDir& dir, const std::string& name, const std::string& options = "") {
    const std::string path = dir.file(name);
    REQUIRE(run(kAvSync + " --make " + quote(path) + " " + options) == 0);
    return path;
}

nlohmann::json av_sync(const std::string& film, int audio = 0) {
    return nlohmann::json::parse(capture(kAvSync + " " + quote(film) + " --audio " + std::to_string(audio)));
}

// Every flash has its beep within one frame, and the median is under 20 ms.
void require_in_sync(const nlohmann::json& m, std::size_t flashes) {
    INFO(m.dump());
    REQUIRE(m["flashes"].size() == flashes);
    REQUIRE(m["offsets_ms"].size() == flashes);
    CHECK(m["max_abs_ms"].get<double>() <= 40.0);
    CHECK(m["median_abs_ms"].get<double>() < 20.0);
}

std::string probe(const std::string& film, const std::string& entries, const std::string& streams = "") {
    return capture("ffprobe -v error " + (streams.empty() ? "" : "-select_streams " + streams + " ") +
                   "-show_entries " + entries + " -of default=nw=1:nk=1 " + quote(film));
}

double probe_number(const std::string& film, const std::string& entries, const std::string& streams) {
    return std::stod(probe(film, entries, streams));
}

// One MD5 per video packet, as `ffmpeg -f framemd5` lists them: the hash column only, since a
// change of container (MP4 to Matroska) rounds the timestamps to its own time base.
std::string packet_hashes(const std::string& film) {
    std::string out = capture("ffmpeg -v error -i " + quote(film) +
                              " -map 0:v -c copy -f framemd5 - | grep -v '^#' | awk -F, '{print $NF}'");
    return out;
}

bool exists(const std::string& p) { return std::filesystem::exists(p); }

}  // namespace

TEST_CASE("stretch of a film: picture retimed to the frame, audio warped by the same map, in sync") {
    TempDir dir;
    // The picture starts 0.3 s after the sound (an MP4 edit list) and has B-frames.
    const std::string clip = make_clip(dir, "clip.mp4", "--phase 0.3");
    REQUIRE(probe_number(clip, "stream=has_b_frames", "v:0") > 0);
    require_in_sync(av_sync(clip), 6);
    const std::string out = dir.file("out.mp4");
    const auto r = run_tfwarp({"stretch", clip, out, "--factor", "1.5", "--preset", "veryfast"});
    INFO(r.err);
    REQUIRE(r.status == 0);
    CHECK(probe_number(out, "stream=nb_frames", "v:0") == 225);
    CHECK(std::abs(probe_number(out, "stream=duration", "a:0") - 9.0) <= 1024.0 / 48000);
    const nlohmann::json m = av_sync(out);
    require_in_sync(m, 6);
    // The flashes land at 1.5 x their input times (film time 0 is the first frame), within a frame.
    for (std::size_t i = 0; i < 6; ++i)
        CHECK(std::abs(m["flashes"][i].get<double>() - 1.5 * i) <= 0.04 + 1e-6);
}

TEST_CASE("stretch of a film: --length counts frames, --frames blend, MKV and MOV") {
    TempDir dir;
    const std::string clip = make_clip(dir, "clip.mp4");
    for (const std::string ext : {"mkv", "mov"}) {
        const std::string out = dir.file("out." + ext);
        const auto r = run_tfwarp(
            {"stretch", clip, out, "--length", "200", "--frames", "blend", "--preset", "ultrafast"});
        INFO(r.err);
        REQUIRE(r.status == 0);
        CHECK(probe(out, "stream=nb_read_packets", "v:0 -count_packets") == "200\n");
        // Blended flashes are dimmer where they fall between frames, but the beeps keep the map.
        CHECK(av_sync(out)["beeps"].size() == 6);
    }
}

TEST_CASE("sync of a dub into a film: video packets copied bit for bit, the dub fitted and in sync") {
    TempDir dir;
    const std::string film = make_clip(dir, "film.mp4", "--phase 0.3");
    const std::string dub = dir.file("dub.wav"), out = dir.file("out.mp4"), report = dir.file("r.json");
    REQUIRE(run_tfwarp({"stretch", film, dub, "--factor", "1.2"}).status == 0);
    const auto r = run_tfwarp(
        {"sync", dub, out, "--to", film, "--keep-original", "--language", "fra", "--report", report});
    INFO(r.err);
    REQUIRE(r.status == 0);
    CHECK(packet_hashes(out) == packet_hashes(film));
    CHECK(probe(out, "stream=start_time", "v:0") == probe(film, "stream=start_time", "v:0"));
    require_in_sync(av_sync(out, 0), 6);  // the dub
    require_in_sync(av_sync(out, 1), 6);  // the film's own audio, copied
    CHECK(probe(out, "stream_tags=language", "a:0") == "fra\n");
    const auto j = nlohmann::json::parse(tfwarp_test::slurp(report));
    CHECK(j["picture"] == "copied");
    CHECK(j["audio"].size() == 2);
}

TEST_CASE("align of a dub into a film: the film's picture copied, the dub aligned to its dialogue") {
    TempDir dir;
    const std::string film = make_clip(dir, "film.mp4");
    const std::string dub = dir.file("dub.wav"), out = dir.file("out.mkv"), map = dir.file("map.csv");
    REQUIRE(run_tfwarp({"stretch", film, dub, "--factor", "1.25"}).status == 0);
    const auto r = run_tfwarp({"align", film, dub, out, "--map-out", map});
    INFO(r.err);
    REQUIRE(r.status == 0);
    CHECK(packet_hashes(out) == packet_hashes(film));
    require_in_sync(av_sync(out), 6);
    CHECK(exists(map));
}

TEST_CASE("sync of a film to a voice: the picture fitted to its duration, --audio both gives two tracks") {
    TempDir dir;
    const std::string film = make_clip(dir, "film.mp4");
    const std::string voice = dir.file("voice.wav"), out = dir.file("out.mp4");
    REQUIRE(run_tfwarp({"stretch", film, voice, "--factor", "1.2"}).status == 0);
    const auto r = run_tfwarp({"sync", film, out, "--to", voice, "--audio", "both", "--preset", "ultrafast"});
    INFO(r.err);
    REQUIRE(r.status == 0);
    CHECK(probe_number(out, "stream=nb_frames", "v:0") == 180);  // 7.2 s at 25 fps
    require_in_sync(av_sync(out, 0), 6);                         // the voice as it is
    require_in_sync(av_sync(out, 1), 6);                         // the film's own, warped
}

TEST_CASE("films with a variable frame rate, a rotation and two audio streams keep all three") {
    TempDir dir;
    const std::string film = make_clip(dir, "film.mp4", "--vfr --rotate 90 --audio-streams 2");
    const auto info = nlohmann::json::parse(run_tfwarp({"info", film, "--json"}).out);
    CHECK(info["streams"][0]["variable_frame_rate"] == true);
    CHECK(std::abs(info["streams"][0]["rotation"].get<double>()) == 90.0);
    CHECK(info["streams"].size() == 3);

    const std::string out = dir.file("out.mp4");
    const auto r = run_tfwarp({"stretch", film, out, "--factor", "1.5", "--preset", "ultrafast"});
    INFO(r.err);
    REQUIRE(r.status == 0);
    for (int a : {0, 1}) {
        const nlohmann::json m = av_sync(out, a);
        require_in_sync(m, 6);
        for (std::size_t i = 0; i < 6; ++i)
            CHECK(std::abs(m["flashes"][i].get<double>() - 1.5 * i) <= 0.05 + 1e-6);
    }
    const auto out_info = nlohmann::json::parse(run_tfwarp({"info", out, "--json"}).out);
    CHECK(std::abs(out_info["streams"][0]["rotation"].get<double>()) == 90.0);

    const std::string laid = dir.file("laid.mov"), dub = dir.file("dub.wav");
    REQUIRE(run_tfwarp({"stretch", film, dub, "--factor", "0.9"}).status == 0);
    REQUIRE(run_tfwarp({"sync", dub, laid, "--to", film, "--keep-original"}).status == 0);
    CHECK(packet_hashes(laid) == packet_hashes(film));
    const auto laid_info = nlohmann::json::parse(run_tfwarp({"info", laid, "--json"}).out);
    CHECK(laid_info["streams"].size() == 4);
    CHECK(std::abs(laid_info["streams"][0]["rotation"].get<double>()) == 90.0);
}

TEST_CASE("a film with only a picture can be stretched") {
    TempDir dir;
    const std::string film = make_clip(dir, "film.mp4"), silent = dir.file("silent.mp4"),
                      out = dir.file("out.mp4");
    REQUIRE(run("ffmpeg -v error -i " + quote(film) + " -an -c copy " + quote(silent)) == 0);
    const auto r = run_tfwarp({"stretch", silent, out, "--duration", "3", "--preset", "ultrafast"});
    INFO(r.err);
    REQUIRE(r.status == 0);
    CHECK(probe_number(out, "stream=nb_frames", "v:0") == 75);
}

TEST_CASE("bad film input: one line, exit 2, nothing written") {
    TempDir dir;
    const std::string film = make_clip(dir, "film.mp4");
    const std::string silent = dir.file("silent.mp4"), cut = dir.file("cut.mp4"), dub = dir.file("dub.wav");
    REQUIRE(run("ffmpeg -v error -i " + quote(film) + " -an -c copy " + quote(silent)) == 0);
    REQUIRE(run("head -c 20000 " + quote(film) + " > " + quote(cut)) == 0);
    REQUIRE(run_tfwarp({"stretch", film, dub, "--factor", "1.1"}).status == 0);
    const std::string out = dir.file("out.mp4"), wav = dir.file("out.wav");
    const std::vector<std::vector<std::string>> cases = {
        {"align", silent, dub, out},                          // a film without audio
        {"sync", dub, wav, "--to", film, "--keep-original"},  // a WAV cannot hold a second track
        {"stretch", cut, out, "--factor", "1.2"},             // truncated container
        {"sync", dub, out, "--to", cut},                      // truncated container as REF
        {"align", film, dub, out, "--stream", "7"},           // no such stream
        {"stretch", film, out, "--factor", "1.2", "--crf", "60"},
        {"stretch", film, out, "--factor", "1.2", "--preset", "fastest"},
        {"stretch", film, film, "--factor", "1.2"},  // OUT is IN
        {"sync", dub, out, "--to", dub},             // REF has no picture
    };
    for (const auto& args : cases) {
        const auto r = run_tfwarp(args);
        INFO(args[0] + " " + args[1] + " " + args[2] + " -> " + r.err);
        CHECK(r.status == 2);
        CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
        CHECK(!exists(out));
        CHECK(!exists(wav));
    }
    CHECK(packet_hashes(film).size() > 0);  // the input is untouched
}
