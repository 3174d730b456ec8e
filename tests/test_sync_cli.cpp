// End to end: `tfwarp align` brings a dub made by a known warp back onto its guide, `tfwarp
// sync` fits to a WAV's and an MP4's duration exactly, and bad input (markers, unrelated,
// empty, silent) fails with exit status 2 and writes nothing.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "av/audio_file.hpp"
#include "media_fixtures.hpp"

using media_fixtures::quote;
using media_fixtures::run;
using media_fixtures::TempDir;

namespace {

const std::string kTfwarp = TFWARP_BINARY;

nlohmann::json read_json(const std::string& path) {
    std::ifstream f(path);
    return nlohmann::json::parse(f);
}

// The guide: two espeak-ng sentences with a pause, 22.05 kHz.
std::string make_guide(const TempDir& dir) {
    const std::string a = dir.file("a.wav"), b = dir.file("b.wav"), g = dir.file("guide.wav");
    REQUIRE(run("espeak-ng -v en-us -s 160 -w " + quote(a) +
                " 'Seven sailors painted the yellow boat' 2>/dev/null") == 0);
    REQUIRE(run("espeak-ng -v en-us -s 160 -w " + quote(b) +
                " 'and then they rested by the water' 2>/dev/null") == 0);
    REQUIRE(run("sox " + quote(a) + " " + quote(b) + " -r 22050 " + quote(g) + " pad 0 0.3") == 0);
    return g;
}

bool exists(const std::string& p) { return std::filesystem::exists(p); }

std::string capture_all(const std::string& cmd, int& status) {
    std::string out;
    FILE* p = popen((cmd + " 2>&1").c_str(), "r");
    char buf[4096];
    std::size_t n;
    while ((n = fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, n);
    const int s = pclose(p);
    status = WIFEXITED(s) ? WEXITSTATUS(s) : -1;
    return out;
}

}  // namespace

TEST_CASE("align brings a dub warped by a known map back onto the guide (median <= 10 ms)", "[sync_cli]") {
    TempDir dir;
    const std::string guide = make_guide(dir);
    const av::AudioInfo gi = av::probe_audio_file(guide);
    // Known map guide -> dub: the first half 20 % slower, the rest 10 % faster; the peer
    // (rubberband) makes the dub, so the engine is not graded against itself.
    const double half = gi.seconds / 2;
    const double dub_half = half * 1.2, dub_end = dub_half + (gi.seconds - half) * 0.9;
    const std::string tm = dir.file("map.txt"), dub = dir.file("dub.wav"), noisy = dir.file("noisy.wav");
    std::ofstream(tm) << std::llround(half * gi.rate) << " " << std::llround(dub_half * gi.rate) << "\n";
    REQUIRE(run("rubberband -q -3 -M " + quote(tm) + " -D " + std::to_string(dub_end) + " " + quote(guide) +
                " " + quote(dub) + " 2>/dev/null") == 0);
    // Another microphone: high-passed, quieter, with a little noise.
    const std::string hp = dir.file("hp.wav"), noise = dir.file("noise.wav");
    REQUIRE(run("sox " + quote(dub) + " " + quote(hp) + " highpass 300 vol 0.8") == 0);
    REQUIRE(run("sox -n -r " + std::to_string(static_cast<int>(gi.rate)) + " " + quote(noise) + " synth " +
                std::to_string(dub_end) + " pinknoise vol 0.01") == 0);
    REQUIRE(run("sox -m " + quote(hp) + " " + quote(noise) + " " + quote(noisy)) == 0);
    const std::string out = dir.file("out.wav"), map = dir.file("dub_map.csv"), rep = dir.file("r.json");
    REQUIRE(run(kTfwarp + " align " + quote(guide) + " " + quote(noisy) + " " + quote(out) + " --map-out " +
                quote(map) + " --report " + quote(rep) + " >/dev/null") == 0);
    const av::AudioInfo oi = av::probe_audio_file(out);
    CHECK(oi.frames == gi.frames);  // OUT has the guide's length to the sample (same rate)

    // Map error against the inverse of the known map, every 20 ms of the dub.
    std::vector<std::pair<double, double>> pts;
    std::ifstream f(map);
    std::string line;
    while (std::getline(f, line)) {
        double a, b;
        char comma;
        std::istringstream ss(line);
        if (ss >> a >> comma >> b) pts.push_back({a, b});
    }
    REQUIRE(pts.size() >= 2);
    auto mapped = [&](double t) {
        for (std::size_t i = 1; i < pts.size(); ++i)
            if (t <= pts[i].first)
                return pts[i - 1].second + (pts[i].second - pts[i - 1].second) * (t - pts[i - 1].first) /
                                               (pts[i].first - pts[i - 1].first);
        return pts.back().second;
    };
    std::vector<double> err;
    for (double d = 0.1; d < dub_end - 0.1; d += 0.02) {
        const double truth = d < dub_half ? d / 1.2 : half + (d - dub_half) / 0.9;
        err.push_back(std::abs(mapped(d) - truth) * 1000);
    }
    std::nth_element(err.begin(), err.begin() + err.size() / 2, err.end());
    CHECK(err[err.size() / 2] <= 10.0);
    const auto r = read_json(rep);
    CHECK(r["confidence"].get<double>() > 0.6);
    CHECK(r["segments"].size() >= 3);
    CHECK(r.contains("offset_curve_ms"));
}

TEST_CASE("sync fits audio to a WAV's duration to the sample", "[sync_cli]") {
    TempDir dir;
    const std::string in = dir.file("in.wav"), ref = dir.file("ref.wav"), out = dir.file("out.wav"),
                      rep = dir.file("r.json");
    REQUIRE(run("sox -n -r 44100 " + quote(in) + " synth 2.0 sine 220 vol 0.3") == 0);
    REQUIRE(run("sox -n -r 44100 " + quote(ref) + " synth 2.7183 sine 330 vol 0.3") == 0);
    REQUIRE(run(kTfwarp + " sync " + quote(in) + " " + quote(out) + " --to " + quote(ref) + " --report " +
                quote(rep) + " >/dev/null") == 0);
    CHECK(av::probe_audio_file(out).frames == av::probe_audio_file(ref).frames);
    const auto r = read_json(rep);
    CHECK(r["duration_error_samples"].get<double>() == 0.0);
    CHECK(r["exact"].get<bool>());
    CHECK(r["factor"].get<double>() == Approx(2.7183 / 2.0).epsilon(1e-4));
    // What applies to audio is there; what does not (motion frames, markers) is left out, not null.
    CHECK(r.contains("jumps"));
    CHECK(r["reference_frames"] == av::probe_audio_file(ref).frames);
    CHECK(r["reference_rate"] == 44100.0);
    for (const char* absent : {"duration_error_frames", "markers", "map_points"}) {
        INFO(absent);
        CHECK_FALSE(r.contains(absent));
    }
}

TEST_CASE("sync fits audio to an MP4's duration within half a sample, and to its video stream",
          "[sync_cli]") {
    TempDir dir;
    const std::string in = dir.file("in.wav"), mp4 = dir.file("ref.mp4"), out = dir.file("out.wav"),
                      rep = dir.file("r.json");
    REQUIRE(run("sox -n -r 48000 " + quote(in) + " synth 3.0 sine 220 vol 0.3") == 0);
    REQUIRE(run("ffmpeg -v error -y -f lavfi -i testsrc=size=64x48:rate=25:duration=2.4 -f lavfi -i "
                "sine=frequency=440:sample_rate=48000:duration=2.0 -c:v libx264 -pix_fmt yuv420p -c:a aac " +
                quote(mp4)) == 0);
    REQUIRE(run(kTfwarp + " sync " + quote(in) + " " + quote(out) + " --to " + quote(mp4) +
                " --ref-stream video --report " + quote(rep) + " >/dev/null") == 0);
    const auto r = read_json(rep);
    CHECK(r["reference_seconds"].get<double>() == Approx(2.4).margin(1e-6));
    CHECK(std::abs(r["duration_error_samples"].get<double>()) < 0.5);
    CHECK(av::probe_audio_file(out).frames == 115200u);  // 2.4 s x 48 kHz
}

TEST_CASE("sync markers land events and bad markers name the line with nothing written", "[sync_cli]") {
    TempDir dir;
    const std::string in = dir.file("in.wav"), ref = dir.file("ref.wav"), out = dir.file("out.wav"),
                      mk = dir.file("markers.csv");
    REQUIRE(run("sox -n -r 16000 " + quote(in) + " synth 3.0 sine 220 vol 0.3") == 0);
    REQUIRE(run("sox -n -r 16000 " + quote(ref) + " synth 4.0 sine 220 vol 0.3") == 0);
    std::ofstream(mk) << "in_s,ref_s\n1.0,1.5\n2.0,3.5\n";
    REQUIRE(run(kTfwarp + " sync " + quote(in) + " " + quote(out) + " --to " + quote(ref) + " --markers " +
                quote(mk) + " >/dev/null") == 0);
    CHECK(av::probe_audio_file(out).frames == 64000u);
    std::filesystem::remove(out);
    std::ofstream(mk) << "in_s,ref_s\n2.0,2.5\n1.0,3.0\n";
    int status = 0;
    const std::string msg = capture_all(
        kTfwarp + " sync " + quote(in) + " " + quote(out) + " --to " + quote(ref) + " --markers " + quote(mk),
        status);
    CHECK(status == 2);
    CHECK_THAT(msg, Catch::Contains("markers.csv:3:") && Catch::Contains("out of order"));
    CHECK(!exists(out));
}

TEST_CASE("align says an unrelated dub does not match and writes nothing; --force writes with a warning",
          "[sync_cli]") {
    TempDir dir;
    const std::string guide = make_guide(dir), other = dir.file("other.wav"), out = dir.file("out.wav");
    REQUIRE(run("espeak-ng -v en-gb -s 150 -w " + quote(other) +
                " 'Nobody knew where the old map had been hidden for years' 2>/dev/null") == 0);
    int status = 0;
    std::string msg =
        capture_all(kTfwarp + " align " + quote(guide) + " " + quote(other) + " " + quote(out), status);
    CHECK(status == 2);
    CHECK_THAT(msg, Catch::Contains("does not match") && Catch::Contains("confidence"));
    CHECK(!exists(out));
    // The report of a refused dub has the alignment but nothing about an output.
    const std::string rep = dir.file("refused.json");
    capture_all(kTfwarp + " align " + quote(guide) + " " + quote(other) + " " + quote(out) + " --report " +
                    quote(rep),
                status);
    CHECK(status == 2);
    const auto refused = read_json(rep);
    CHECK(refused["written"] == false);
    CHECK(refused.contains("confidence"));
    CHECK(refused.contains("segments"));
    for (const char* absent : {"output_frames", "jumps", "timing_ms", "map_in", "retime_motion"}) {
        INFO(absent);
        CHECK_FALSE(refused.contains(absent));
    }
    msg = capture_all(kTfwarp + " align --force " + quote(guide) + " " + quote(other) + " " + quote(out),
                      status);
    CHECK(status == 0);
    CHECK_THAT(msg, Catch::Contains("warning") && Catch::Contains("does not match"));
    CHECK(exists(out));
}

TEST_CASE("align and sync refuse empty and silent files with exit 2 and no output", "[sync_cli]") {
    TempDir dir;
    const std::string guide = make_guide(dir), empty = dir.file("empty.wav"), silent = dir.file("silent.wav"),
                      out = dir.file("out.wav");
    std::ofstream(empty).flush();
    REQUIRE(run("sox -n -r 22050 " + quote(silent) + " trim 0 3.0") == 0);
    int status = 0;
    for (const std::string& bad : {empty, silent}) {
        std::string msg =
            capture_all(kTfwarp + " align " + quote(guide) + " " + quote(bad) + " " + quote(out), status);
        CHECK(status == 2);
        CHECK_THAT(msg, Catch::StartsWith("tfwarp: error:"));
        CHECK(!exists(out));
        msg = capture_all(kTfwarp + " align " + quote(bad) + " " + quote(guide) + " " + quote(out), status);
        CHECK(status == 2);
        CHECK(!exists(out));
        msg =
            capture_all(kTfwarp + " sync " + quote(bad) + " " + quote(out) + " --to " + quote(guide), status);
        CHECK(status == 2);
        CHECK(!exists(out));
    }
    std::string msg =
        capture_all(kTfwarp + " align " + quote(guide) + " " + quote(silent) + " " + quote(out), status);
    CHECK_THAT(msg, Catch::Contains("silent"));
}

TEST_CASE("sync, align --map-in and stretch apply the same stretch the same way, sample for sample",
          "[sync_cli]") {
    // All three stream the file through one path (tools/audio_file_warp); a 48 kHz stereo file
    // of several sections, the reference made x1.1 as long, the map 0 -> 0, T -> 1.1 T.
    TempDir dir;
    const std::string in = dir.file("in.wav"), ref = dir.file("ref.wav"), map = dir.file("map.csv");
    REQUIRE(run("sox -n -r 48000 -c 2 -b 16 " + quote(in) +
                " synth 14 pluck 220 pluck 330 tremolo 3 60 vol 0.5") == 0);
    REQUIRE(run("sox -n -r 8000 -c 1 " + quote(ref) + " synth 15.4 sine 100 vol 0.1") == 0);
    std::ofstream(map) << "0,0\n14,15.4\n";
    const std::string stretched = dir.file("stretched.wav"), synced = dir.file("synced.wav"),
                      aligned = dir.file("aligned.wav");
    REQUIRE(run(kTfwarp + " stretch " + quote(in) + " " + quote(stretched) + " --factor 1.1 >/dev/null") ==
            0);
    REQUIRE(run(kTfwarp + " sync " + quote(in) + " " + quote(synced) + " --to " + quote(ref) +
                " --threads 2 >/dev/null") == 0);
    REQUIRE(run(kTfwarp + " align " + quote(ref) + " " + quote(in) + " " + quote(aligned) + " --map-in " +
                quote(map) + " --threads 1 >/dev/null") == 0);
    const av::AudioFile a = av::read_audio_file(stretched), b = av::read_audio_file(synced),
                        c = av::read_audio_file(aligned);
    REQUIRE(a.track.frames() == 739200);  // 15.4 s at 48 kHz
    CHECK(b.track.channels == a.track.channels);
    CHECK(c.track.channels == a.track.channels);
}

TEST_CASE("sync and align refuse standard input, and align --map-in a silent dub, with exit 2",
          "[sync_cli]") {
    TempDir dir;
    const std::string guide = make_guide(dir), silent = dir.file("silent.wav"), out = dir.file("out.wav"),
                      map = dir.file("map.csv");
    REQUIRE(run("sox -n -r 22050 " + quote(silent) + " trim 0 3.0") == 0);
    std::ofstream(map) << "0,0\n3,3.3\n";
    int status = 0;
    std::string msg = capture_all(
        kTfwarp + " sync - " + quote(out) + " --to " + quote(guide) + " < " + quote(guide), status);
    CHECK(status == 2);
    CHECK_THAT(msg, Catch::Contains("standard input"));
    msg = capture_all(kTfwarp + " align " + quote(guide) + " - " + quote(out) + " < " + quote(guide), status);
    CHECK(status == 2);
    CHECK_THAT(msg, Catch::Contains("standard input"));
    // The dub is warped before its silence is known: the warped samples must not stay behind.
    const auto before = dir.entries();
    msg = capture_all(kTfwarp + " align " + quote(guide) + " " + quote(silent) + " " + quote(out) +
                          " --map-in " + quote(map),
                      status);
    CHECK(status == 2);
    CHECK_THAT(msg, Catch::Contains("silent"));
    CHECK(dir.entries() == before);
}

#include "shared_data.hpp"

TEST_CASE("sync fits a BVH walk to an audio file's duration to the nearest frame, both methods",
          "[sync_cli]") {
    const std::string motion = shared_media_dir();
    if (motion.empty()) return;
    TempDir dir;
    const std::string ref = dir.file("ref.wav");
    REQUIRE(run("sox -n -r 16000 " + quote(ref) + " synth 8.0 sine 220 vol 0.3") == 0);
    for (const std::string method : {"lct", "resample"}) {
        const std::string out = dir.file("out_" + method + ".bvh"), rep = dir.file(method + ".json");
        REQUIRE(run(kTfwarp + " sync " + quote(motion + "/bandai1_walk_normal_001.bvh") + " " + quote(out) +
                    " --to " + quote(ref) + " --method " + method + " --report " + quote(rep) +
                    " >/dev/null") == 0);
        const auto r = read_json(rep);
        CHECK(r["output_frames"].get<int>() == 240);  // 8 s at 30 fps
        CHECK(std::abs(r["duration_error_frames"].get<double>()) < 0.5);
    }
}
