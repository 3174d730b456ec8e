// Bad input for every subcommand, run through the real binary: each case must exit 2 with one
// line on stderr, "tfwarp: error: ...", naming the file (or option) and the problem, and leave
// the folder exactly as it was (no output, no temporary, inputs untouched). Every bad file is
// made here, in a temporary folder.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <sndfile.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli_run.hpp"
#include "sndfile_fixture.hpp"
#include "temp_dir.hpp"

using tfwarp_test::quote;
using tfwarp_test::Run;
using tfwarp_test::slurp;
using tfwarp_test::TempDir;

namespace {

void spit(const std::string& path, const std::string& bytes) {
    std::ofstream(path, std::ios::binary) << bytes;
}

Run tfwarp(const std::vector<std::string>& args, const std::string& prefix = "") {
    return tfwarp_test::run_tfwarp(args, prefix);
}

std::string lower(std::string s) {
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

std::size_t line_count(const std::string& s) {
    return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n'));
}

// Every regular file in the folder (hidden ones too) with its bytes, and every other entry
// by name: what must not change when a command fails.
std::map<std::string, std::string> snapshot(const TempDir& dir) {
    std::map<std::string, std::string> files;
    for (const auto& name : dir.entries()) {
        struct stat st {};
        const std::string path = dir.file(name);
        if (lstat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode))
            files[name] = slurp(path);
        else
            files[name] = "<not a regular file>";
    }
    return files;
}

// A two-joint walk-like BVH: a hip sway and a leg swing with a 1 s period, travelling forward.
std::string walk_bvh(int frames) {
    std::string s =
        "HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0 0\n"
        "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
        "\tJOINT Leg\n\t{\n\t\tOFFSET 0 -1 0\n\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
        "\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 -1 0\n\t\t}\n\t}\n}\nMOTION\n";
    s += "Frames: " + std::to_string(frames) + "\nFrame Time: 0.0333333\n";
    const double pi = 3.14159265358979323846;
    char row[512];
    for (int f = 0; f < frames; ++f) {
        const double t = f / 30.0, p = 2 * pi * t;
        std::snprintf(row, sizeof row, "%.5f %.5f 0 %.5f %.5f 0 %.5f %.5f %.5f\n", t * 10,
                      90 + 2 * std::sin(2 * p), 5 * std::sin(p), 3 * std::cos(p), 30 * std::sin(p),
                      10 * std::cos(p), 2 * std::sin(2 * p));
        s += row;
    }
    return s;
}

std::string replace_once(std::string s, const std::string& from, const std::string& to) {
    const auto at = s.find(from);
    REQUIRE(at != std::string::npos);
    return s.replace(at, from.size(), to);
}

// The 4th value of the 3rd motion row replaced by `token`.
std::string with_motion_value(const std::string& bvh, const std::string& token) {
    auto pos = bvh.find("Frame Time:");
    for (int k = 0; k < 3; ++k) pos = bvh.find('\n', pos) + 1;  // start of row 3
    for (int k = 0; k < 3; ++k) pos = bvh.find(' ', pos) + 1;   // start of value 4
    const auto end = bvh.find(' ', pos);
    return std::string(bvh).replace(pos, end - pos, token);
}

// The folder every case runs in: good inputs, and one bad file of each kind.
class Inputs {
public:
    Inputs() {
        tfwarp_test::write_raw(dir.file("in.wav"), SF_FORMAT_WAV | SF_FORMAT_PCM_16, 16000, 1,
                               tfwarp_test::harmonic_pcm16(16000, 1, 16000, 150.0));
        const std::string wav = slurp(dir.file("in.wav"));
        spit(dir.file("trunc.wav"), wav.substr(0, wav.size() / 2));  // data chunk cut in half
        spit(dir.file("text.wav"), "this is a text file, renamed .wav\n");
        spit(dir.file("empty.wav"), "");
        tfwarp_test::write_raw(dir.file("zero.wav"), SF_FORMAT_WAV | SF_FORMAT_PCM_16, 16000, 1, {});
        REQUIRE(mkdir(dir.file("folder.wav").c_str(), 0755) == 0);
        REQUIRE(mkdir(dir.file("folder.bvh").c_str(), 0755) == 0);

        const std::string bvh = walk_bvh(120);
        spit(dir.file("walk.bvh"), bvh);
        spit(dir.file("empty.bvh"), "");
        spit(dir.file("cut_hierarchy.bvh"), bvh.substr(0, bvh.find("JOINT Leg") + 13));
        spit(dir.file("cut_row.bvh"), bvh.substr(0, bvh.size() - 20));
        spit(dir.file("nan.bvh"), with_motion_value(bvh, "nan"));
        spit(dir.file("inf.bvh"), with_motion_value(bvh, "inf"));
        spit(dir.file("channels0.bvh"),
             replace_once(bvh, "CHANNELS 3 Zrotation Xrotation Yrotation", "CHANNELS 0"));
        spit(dir.file("channels1000.bvh"),
             replace_once(bvh, "CHANNELS 3 Zrotation", "CHANNELS 1000 Zrotation"));
        spit(dir.file("huge_frames.bvh"), replace_once(bvh, "Frames: 120", "Frames: 999999999999"));
        spit(dir.file("negative_frame_time.bvh"),
             replace_once(bvh, "Frame Time: 0.0333333", "Frame Time: -0.0333333"));
        spit(dir.file("no_frames.bvh"),
             bvh.substr(0, bvh.find("Frames:")) + "Frames: 0\nFrame Time: 0.0333333\n");
        spit(dir.file("empty.csv"), "");
        spit(dir.file("text_curves.csv"), "time,a\n0,1\n0.1,x\n");

        spit(dir.file("backwards.csv"), "input_s,output_s\n0,0\n0.5,0.6\n0.4,0.9\n");
        spit(dir.file("no_pairs.csv"), "# nothing but a comment\n");
        spit(dir.file("not_numbers.csv"), "input_s,output_s\n0,0\n0.5,half\n");
        spit(dir.file("backwards.json"), "{\"points\": [[0, 0], [0.5, 0.6], [0.4, 0.9]]}");
        spit(dir.file("no_pairs.json"), "{\"points\": []}");
        spit(dir.file("not_numbers.json"), "{\"points\": [[0, 0], [0.5, \"half\"]]}");
        spit(dir.file("broken.json"), "{\"points\": [[0, 0], [0.5, ");
        spit(dir.file("huge_number.json"), "{\"points\": [[0, 0], [0.5, 1e999]]}");
    }

    TempDir dir;
};

struct BadCase {
    std::vector<std::string> args;     // "@name" is the file `name` in the folder
    std::vector<std::string> names;    // must all appear in the message ("@name" as above)
    std::vector<std::string> problem;  // one of these must appear (case-insensitive)
};

std::string expand(const TempDir& dir, const std::string& s) {
    return !s.empty() && s[0] == '@' ? dir.file(s.substr(1)) : s;
}

void check_bad_case(const TempDir& dir, const BadCase& c) {
    std::vector<std::string> args;
    std::string shown = "tfwarp";
    for (const auto& a : c.args) {
        args.push_back(expand(dir, a));
        shown += " " + a;
    }
    INFO(shown);
    const auto before = snapshot(dir);
    const Run r = tfwarp(args);
    INFO("stderr: " << r.err);
    INFO("stdout: " << r.out);
    CHECK(r.status == 2);
    CHECK(r.err.rfind("tfwarp: error: ", 0) == 0);
    CHECK(line_count(r.err) == 1);
    for (const auto& name : c.names) CHECK(r.err.find(expand(dir, name)) != std::string::npos);
    bool named = c.problem.empty();
    for (const auto& p : c.problem) named = named || lower(r.err).find(lower(p)) != std::string::npos;
    CHECK(named);
    const auto after = snapshot(dir);
    CHECK(after == before);
}

void check_all(const TempDir& dir, const std::vector<BadCase>& cases) {
    for (const auto& c : cases) check_bad_case(dir, c);
}

// The problem each bad audio file must be reported as.
const std::vector<std::pair<std::string, std::vector<std::string>>> kBadAudio = {
    {"missing.wav", {"no such file"}},
    {"folder.wav", {"directory"}},
    {"empty.wav", {"empty"}},
    {"trunc.wav", {"truncated"}},
    {"text.wav", {"not a readable audio file"}},
};

const std::vector<std::pair<std::string, std::vector<std::string>>> kBadMotion = {
    {"missing.bvh", {"no such file"}},
    {"folder.bvh", {"directory"}},
    {"empty.bvh", {"empty"}},
    {"cut_hierarchy.bvh", {"ended inside joint"}},
    {"cut_row.bvh", {"truncated"}},
    {"nan.bvh", {"not a finite number"}},
    {"inf.bvh", {"not a finite number"}},
    {"channels0.bvh", {"channel count of 0"}},
    {"channels1000.bvh", {"channel count of 1000"}},
    {"negative_frame_time.bvh", {"frame time must be positive"}},
    {"empty.csv", {"empty"}},
    {"text_curves.csv", {"not a number"}},
};

const std::vector<std::pair<std::string, std::vector<std::string>>> kBadMaps = {
    {"missing.csv", {"no such file"}},
    {"backwards.csv", {"backwards", "out of order"}},
    {"no_pairs.csv", {"no time pairs", "no markers"}},
    {"not_numbers.csv", {"expected two numbers"}},
    {"backwards.json", {"backwards"}},
    {"no_pairs.json", {"empty"}},
    {"not_numbers.json", {"not a pair of numbers"}},
    {"broken.json", {"invalid JSON"}},
    {"huge_number.json", {"invalid JSON"}},
};

// Each command's cases for every bad file of a kind; split over several TEST_CASEs so that each
// stays short under the sanitizers.
std::vector<BadCase> audio_cases(const std::vector<std::string>& commands) {
    std::vector<BadCase> cases;
    auto wants = [&](const std::string& c) {
        return std::find(commands.begin(), commands.end(), c) != commands.end();
    };
    for (const auto& [file, problem] : kBadAudio) {
        const std::string f = "@" + file;
        if (wants("stretch")) cases.push_back({{"stretch", f, "@out.wav", "--factor", "2"}, {f}, problem});
        if (wants("info")) cases.push_back({{"info", f, "--json"}, {f}, problem});
        if (wants("cycle")) cases.push_back({{"cycle", f}, {f}, problem});
        if (wants("sync")) cases.push_back({{"sync", f, "@out.wav", "--to", "@in.wav"}, {f}, problem});
        if (wants("align")) {
            cases.push_back({{"align", f, "@in.wav", "@out.wav"}, {f}, problem});
            cases.push_back({{"align", "@in.wav", f, "@out.wav"}, {f}, problem});
        }
    }
    return cases;
}

std::vector<BadCase> motion_cases(const std::vector<std::string>& commands) {
    std::vector<BadCase> cases;
    auto wants = [&](const std::string& c) {
        return std::find(commands.begin(), commands.end(), c) != commands.end();
    };
    for (const auto& [file, problem] : kBadMotion) {
        const std::string f = "@" + file;
        const bool csv = file.size() > 4 && file.substr(file.size() - 4) == ".csv";
        const std::string out = csv ? "@out.csv" : "@out.bvh";
        if (wants("stretch")) cases.push_back({{"stretch", f, out, "--factor", "2"}, {f}, problem});
        if (wants("info")) cases.push_back({{"info", f}, {f}, problem});
        if (wants("cycle")) cases.push_back({{"cycle", f}, {f}, problem});
        if (wants("loop")) cases.push_back({{"loop", f, out}, {f}, problem});
        if (wants("sync") && !csv) {
            cases.push_back({{"sync", f, out, "--to", "@walk.bvh"}, {f}, problem});
            cases.push_back({{"sync", "@walk.bvh", "@out.bvh", "--to", f}, {f}, problem});
        }
    }
    return cases;
}

}  // namespace

TEST_CASE("bad audio inputs fail cleanly in stretch, info and cycle", "[bad_input]") {
    Inputs in;
    check_all(in.dir, audio_cases({"stretch", "info", "cycle"}));
}

TEST_CASE("bad audio inputs fail cleanly in sync and align", "[bad_input]") {
    Inputs in;
    check_all(in.dir, audio_cases({"sync", "align"}));
}

TEST_CASE("bad motion inputs fail cleanly in stretch and info", "[bad_input]") {
    Inputs in;
    check_all(in.dir, motion_cases({"stretch", "info"}));
}

TEST_CASE("bad motion inputs fail cleanly in cycle and loop", "[bad_input]") {
    Inputs in;
    check_all(in.dir, motion_cases({"cycle", "loop"}));
}

TEST_CASE("bad motion inputs fail cleanly in sync, as input and as reference", "[bad_input]") {
    Inputs in;
    check_all(in.dir, motion_cases({"sync"}));
}

TEST_CASE("a BVH whose Frames: header claims 999999999999 rows is read by its rows, with a warning",
          "[bad_input]") {
    // Design §6: real files' Frames: may disagree with the rows; the rows are counted and a
    // warning printed. What must never happen is an allocation sized by the claim.
    Inputs in;
    const Run r =
        tfwarp({"stretch", in.dir.file("huge_frames.bvh"), in.dir.file("out.bvh"), "--factor", "2"});
    INFO(r.err);
    CHECK(r.status == 0);
    CHECK(r.err.find("tfwarp: warning: " + in.dir.file("huge_frames.bvh")) == 0);
    CHECK(r.err.find("999999999999") != std::string::npos);
    CHECK(slurp(in.dir.file("out.bvh")).find("Frames: 240") != std::string::npos);
    CHECK(in.dir.temp_leftovers().empty());
}

TEST_CASE("bad time maps and marker files fail cleanly", "[bad_input]") {
    Inputs in;
    std::vector<BadCase> cases;
    for (const auto& [file, problem] : kBadMaps) {
        const std::string f = "@" + file;
        cases.push_back({{"stretch", "@in.wav", "@out.wav", "--timemap", f}, {f}, problem});
        cases.push_back({{"stretch", "@walk.bvh", "@out.bvh", "--timemap", f}, {f}, problem});
        cases.push_back({{"align", "@in.wav", "@in.wav", "@out.wav", "--map-in", f}, {f}, problem});
        if (file.find(".csv") != std::string::npos)
            cases.push_back(
                {{"sync", "@in.wav", "@out.wav", "--to", "@in.wav", "--markers", f}, {f}, problem});
    }
    check_all(in.dir, cases);
}

TEST_CASE("impossible factors, lengths and durations fail cleanly", "[bad_input]") {
    Inputs in;
    std::vector<BadCase> cases;
    for (const std::string input : {"@in.wav", "@walk.bvh"}) {
        const bool audio = input == "@in.wav";
        const std::string out = audio ? "@out.wav" : "@out.bvh";
        for (const std::string f : {"0", "-1", "nan", "inf", "-inf"})
            cases.push_back(
                {{"stretch", input, out, "--factor", f}, {"--factor"}, {"must be", "out of range"}});
        // Motion has no ratio bound, only one on the output's size.
        if (audio)
            cases.push_back({{"stretch", input, out, "--factor", "1e9"}, {"--factor"}, {"out of range"}});
        else
            cases.push_back({{"stretch", input, out, "--factor", "1e9"}, {}, {"a motion may have"}});
        for (const std::string d : {"0", "-1", "nan"})
            cases.push_back({{"stretch", input, out, "--duration", d}, {"--duration"}, {"must be"}});
        cases.push_back({{"stretch", input, out, "--length", "0"}, {"--length"}, {"must be"}});
        if (audio) cases.push_back({{"stretch", input, out, "--length", "1"}, {}, {"range"}});
    }
    // A reference of zero duration is a target duration of 0.
    cases.push_back(
        {{"sync", "@walk.bvh", "@out.bvh", "--to", "@no_frames.bvh"}, {"@no_frames.bvh"}, {"no frames"}});
    cases.push_back({{"loop", "@walk.bvh", "@out.bvh", "--cycles", "0"}, {"--cycles"}, {}});
    cases.push_back({{"loop", "@walk.bvh", "@out.bvh", "--cycles", "-1"}, {"--cycles"}, {}});
    cases.push_back({{"align", "@in.wav", "@in.wav", "@out.wav", "--max-rate", "0"}, {"--max-rate"}, {}});
    cases.push_back({{"align", "@in.wav", "@in.wav", "@out.wav", "--max-rate", "nan"}, {"--max-rate"}, {}});
    cases.push_back({{"align", "@in.wav", "@in.wav", "@out.wav", "--max-shift", "-1"}, {"--max-shift"}, {}});
    check_all(in.dir, cases);
}

TEST_CASE("option values out of range or of the wrong shape fail while parsing, before any file is read",
          "[bad_input]") {
    // Every input here is missing: the option's error must come first.
    Inputs in;
    const std::vector<std::string> align = {"align", "@missing.wav", "@missing.wav", "@out.wav"};
    auto with = [](std::vector<std::string> args, const std::vector<std::string>& more) {
        args.insert(args.end(), more.begin(), more.end());
        return args;
    };
    check_all(
        in.dir,
        {
            {with(align, {"--max-rate", "5"}), {"--max-rate", "5"}, {"at most 4"}},
            {with(align, {"--max-shift", "inf"}), {"--max-shift", "inf"}, {"positive number"}},
            {with(align, {"--protect", "2-1"}), {"--protect", "2-1"}, {"BEGIN < END"}},
            {with(align, {"--protect", "1"}), {"--protect"}, {"BEGIN-END"}},
            {with(align, {"--protect", "0-1", "--map-in", "@map.csv"}),
             {"--protect", "--map-in"},
             {"excludes"}},
            {{"sync", "@missing.wav", "@out.wav", "--to", "@in.wav", "--method", "fast"},
             {"--method", "fast"},
             {}},
            {{"sync", "@missing.wav", "@out.wav", "--to", "@in.wav", "--ref-stream", "subtitle"},
             {"--ref-stream", "subtitle"},
             {}},
            {{"stretch", "@missing.wav", "@out.wav", "--factor", "nan"}, {"--factor", "nan"}, {"must be"}},
            {{"stretch", "@missing.wav", "@out.wav", "--window", "-2"}, {"--window"}, {"must be"}},
            {{"cycle", "@missing.wav", "--min-seconds", "-1"}, {"--min-seconds"}, {"positive number"}},
            {{"plot", "@missing.wav", "--png", "@out.png", "--what", "pie"}, {"--what", "pie"}, {}},
            {{"plot", "@missing.wav", "--png", "@out.png", "--size", "100x100"},
             {"--size", "100x100"},
             {"outside 200x150 .. 8000x8000"}},
            {{"preview", "@out.mp4", "--motion", "@missing.bvh", "--size", "960"},
             {"--size"},
             {"expected WxH"}},
            {{"preview", "@out.mp4", "--motion", "@missing.bvh", "--fps", "2000"}, {"--fps"}, {"1 .. 1000"}},
        });
}

TEST_CASE("an output path equal to an input, also through a symlink, fails cleanly", "[bad_input]") {
    Inputs in;
    REQUIRE(symlink(in.dir.file("in.wav").c_str(), in.dir.file("link.wav").c_str()) == 0);
    REQUIRE(symlink(in.dir.file("walk.bvh").c_str(), in.dir.file("link.bvh").c_str()) == 0);
    const std::vector<std::string> same = {"same file"};
    check_all(
        in.dir,
        {
            {{"stretch", "@in.wav", "@in.wav", "--factor", "2"}, {"@in.wav"}, same},
            {{"stretch", "@in.wav", "@link.wav", "--factor", "2"}, {"@link.wav"}, same},
            {{"stretch", "@link.wav", "@in.wav", "--factor", "2"}, {"@in.wav"}, same},
            {{"stretch", "@walk.bvh", "@walk.bvh", "--factor", "2"}, {"@walk.bvh"}, same},
            {{"stretch", "@walk.bvh", "@link.bvh", "--factor", "2"}, {"@link.bvh"}, same},
            {{"stretch", "@in.wav", "@out.wav", "--factor", "2", "--report", "@in.wav"}, {"@in.wav"}, same},
            {{"loop", "@walk.bvh", "@walk.bvh"}, {"@walk.bvh"}, same},
            {{"loop", "@walk.bvh", "@link.bvh"}, {"@link.bvh"}, same},
            {{"sync", "@in.wav", "@in.wav", "--to", "@in.wav"}, {"@in.wav"}, same},
            {{"sync", "@in.wav", "@link.wav", "--to", "@in.wav"}, {"@link.wav"}, same},
            {{"sync", "@walk.bvh", "@link.bvh", "--to", "@in.wav"}, {"@link.bvh"}, same},
            {{"align", "@in.wav", "@in.wav", "@link.wav"}, {"@link.wav"}, same},
            {{"align", "@in.wav", "@in.wav", "@out.wav", "--map-out", "@in.wav"}, {"@in.wav"}, same},
            {{"align", "@in.wav", "@in.wav", "@out.wav", "--retime-motion", "@walk.bvh", "@link.bvh"},
             {"@link.bvh"},
             same},
        });
}

TEST_CASE("a missing, non-folder or read-only output folder fails cleanly", "[bad_input]") {
    Inputs in;
    // Root ignores permission bits, so the read-only folder is a read-only tmpfs mounted on it
    // (root) or a folder without write permission (anyone else).
    const std::string ro = in.dir.file("readonly");
    REQUIRE(mkdir(ro.c_str(), 0755) == 0);
    bool mounted = false;
    if (geteuid() == 0) {
        mounted = mount("tfwarp-test", ro.c_str(), "tmpfs", MS_RDONLY, "size=64k") == 0;
    } else {
        REQUIRE(chmod(ro.c_str(), 0555) == 0);
    }
    const bool have_readonly = mounted || geteuid() != 0;
    if (!have_readonly) WARN("skipped the read-only folder: cannot mount a tmpfs here");

    std::vector<BadCase> cases;
    const std::vector<std::pair<std::string, std::vector<std::string>>> folders = {
        {"no/such/folder/", {"does not exist"}},
        {"in.wav/", {"not a folder"}},  // a regular file where a folder should be
        {"readonly/", {"not writable", "read-only"}},
    };
    for (const auto& [folder, problem] : folders) {
        if (folder == "readonly/" && !have_readonly) continue;
        const std::string wav = "@" + folder + "out.wav", bvh = "@" + folder + "out.bvh";
        const std::string json = "@" + folder + "report.json";
        cases.push_back({{"stretch", "@in.wav", wav, "--factor", "2"}, {wav}, problem});
        cases.push_back({{"stretch", "@walk.bvh", bvh, "--factor", "2"}, {bvh}, problem});
        cases.push_back(
            {{"stretch", "@in.wav", "@out.wav", "--factor", "2", "--report", json}, {json}, problem});
        cases.push_back({{"loop", "@walk.bvh", bvh}, {bvh}, problem});
        cases.push_back({{"sync", "@in.wav", wav, "--to", "@in.wav"}, {wav}, problem});
        cases.push_back(
            {{"sync", "@in.wav", "@out.wav", "--to", "@in.wav", "--report", json}, {json}, problem});
        cases.push_back({{"align", "@in.wav", "@in.wav", wav}, {wav}, problem});
        cases.push_back({{"align", "@in.wav", "@in.wav", "@out.wav", "--map-out", json}, {json}, problem});
        cases.push_back({{"align", "@in.wav", "@in.wav", "@out.wav", "--report", json}, {json}, problem});
        cases.push_back({{"align", "@in.wav", "@in.wav", "@out.wav", "--retime-motion", "@walk.bvh", bvh},
                         {bvh},
                         problem});
    }
    check_all(in.dir, cases);
    if (mounted) umount(ro.c_str());
    chmod(ro.c_str(), 0755);
}

TEST_CASE("a video without an audio stream fails cleanly where audio is needed", "[bad_input]") {
    Inputs in;
    const std::string mp4 = in.dir.file("video_only.mp4");
    const std::string make =
        "ffmpeg -nostdin -v error -f lavfi -i testsrc=duration=1:size=64x64:rate=10 "
        "-c:v mpeg4 -an -y " +
        quote(mp4);
    REQUIRE(std::system(make.c_str()) == 0);
    const std::vector<std::string> no_audio = {"no audio stream", "no duration for the audio stream"};
    check_all(in.dir,
              {
                  {{"align", "@video_only.mp4", "@in.wav", "@out.wav"}, {"@video_only.mp4"}, no_audio},
                  {{"align", "@in.wav", "@video_only.mp4", "@out.wav"}, {"@video_only.mp4"}, no_audio},
                  {{"sync", "@video_only.mp4", "@out.wav", "--to", "@in.wav"}, {"@video_only.mp4"}, no_audio},
                  {{"sync", "@in.wav", "@out.wav", "--to", "@video_only.mp4", "--ref-stream", "audio"},
                   {"@video_only.mp4"},
                   no_audio},
                  {{"stretch", "@video_only.mp4", "@out.wav", "--factor", "2"},
                   {"@video_only.mp4"},
                   {"no audio stream", "not a readable audio file"}},
                  // `info` lists a film's streams, with or without audio.
                  {{"info", "@video_only.mp4", "--stream", "0"},
                   {"@video_only.mp4"},
                   {"not audio", "no audio stream", "not a readable audio file"}},
              });
}

TEST_CASE("the jobs file of batch fails cleanly when it is missing, a folder or empty", "[bad_input]") {
    Inputs in;
    check_all(in.dir, {
                          {{"batch", "@missing.csv"}, {"@missing.csv"}, {"no such file"}},
                          {{"batch", "@folder.wav"}, {"@folder.wav"}, {"directory"}},
                      });
}

TEST_CASE("preview and plot fail cleanly on bad inputs and outputs", "[bad_input]") {
    Inputs in;
    std::vector<BadCase> cases;
    for (const auto& [file, problem] : kBadAudio) {
        const std::string f = "@" + file;
        cases.push_back({{"preview", "@out.mp4", "--audio", f}, {f}, problem});
        cases.push_back({{"plot", f, "--png", "@out.png"}, {f}, problem});
    }
    for (const auto& [file, problem] : kBadMotion) {
        const std::string f = "@" + file;
        if (file.find(".bvh") != std::string::npos)
            cases.push_back({{"preview", "@out.mp4", "--motion", f}, {f}, problem});
        cases.push_back({{"plot", f, "--png", "@out.png"}, {f}, problem});
    }
    cases.push_back({{"preview", "@no/such/out.mp4", "--motion", "@walk.bvh"},
                     {"@no/such/out.mp4"},
                     {"does not exist", "no such file"}});
    cases.push_back({{"preview", "@in.wav/out.mp4", "--audio", "@in.wav"},
                     {"@in.wav/out.mp4"},
                     {"not a folder", "not a directory"}});
    cases.push_back({{"plot", "@in.wav", "--png", "@no/such/out.png"},
                     {"@no/such/out.png"},
                     {"does not exist", "no such file"}});
    cases.push_back({{"plot", "@walk.bvh", "--png", "@in.wav/out.png"},
                     {"@in.wav/out.png"},
                     {"not a folder", "not a directory"}});
    // PNG bytes under another picture format's name.
    cases.push_back({{"plot", "@in.wav", "--png", "@out.jpg"}, {"@out.jpg"}, {"PNG", ".png"}});
    cases.push_back({{"plot", "@walk.bvh", "--png", "@out"}, {"@out"}, {"PNG"}});
    check_all(in.dir, cases);
}

TEST_CASE("every subcommand of tfwarp --help has bad-input cases here", "[bad_input]") {
    // A new subcommand must get its cases in this file: this lists what the binary offers.
    const Run help = tfwarp({"--help"});
    REQUIRE(help.status == 0);
    const std::vector<std::string> covered = {"stretch", "cycle", "info",    "loop", "sync",
                                              "align",   "batch", "preview", "plot"};
    std::istringstream lines(help.out.substr(help.out.find("Subcommands:")));
    std::string line;
    std::getline(lines, line);
    while (std::getline(lines, line)) {
        std::istringstream words(line);
        std::string name;
        if (!(words >> name)) continue;
        INFO("subcommand " << name);
        CHECK(std::find(covered.begin(), covered.end(), name) != covered.end());
    }
}

// Known bugs, reported to the lead: they run and print, but do not fail the suite until fixed.
TEST_CASE(
    "broken references, empty motions, bad motions to retime and empty job files fail before any output",
    "[bad_input]") {
    Inputs in;
    check_all(
        in.dir,
        {
            // A reference libsndfile refuses is not handed to FFmpeg to guess at (it once passed
            // a truncated WAV with the wrong duration).
            {{"sync", "@in.wav", "@out.wav", "--to", "@trunc.wav"}, {"@trunc.wav"}, {"truncated"}},
            {{"sync", "@in.wav", "@out.wav", "--to", "@zero.wav"},
             {"@zero.wav"},
             {"no samples", "no duration"}},
            // The motion error names the file.
            {{"stretch", "@no_frames.bvh", "@out.bvh", "--factor", "2"}, {"@no_frames.bvh"}, {"no frames"}},
            // align reads the motion to retime before it writes OUT.
            {{"align", "@in.wav", "@in.wav", "@out.wav", "--retime-motion", "@nan.bvh", "@out.bvh"},
             {"@nan.bvh"},
             {"not a finite number"}},
            {{"align", "@in.wav", "@in.wav", "@out.wav", "--retime-motion", "@missing.bvh", "@out.bvh"},
             {"@missing.bvh"},
             {"no such file"}},
            // An empty jobs file is an error, not a successful run of nothing.
            {{"batch", "@empty.csv"}, {"@empty.csv"}, {"empty", "no jobs"}},
        });
}

// ----- Disk full, simulated with a file-size limit in a child shell -----------------------------

TEST_CASE("a write that hits the file-size limit fails, keeps the previous output, leaves no temporary",
          "[bad_input]") {
    Inputs in;
    const TempDir& dir = in.dir;
    // 3 s at 16 kHz, 16-bit: 96 kB in, 192 kB out at x2, past a 50 kB limit (ulimit -f counts
    // 1024-byte blocks in bash and dash).
    tfwarp_test::write_raw(dir.file("long.wav"), SF_FORMAT_WAV | SF_FORMAT_PCM_16, 16000, 1,
                           tfwarp_test::harmonic_pcm16(48000, 1, 16000, 150.0));
    spit(dir.file("walk_long.bvh"), walk_bvh(3000));  // 100 s: loops of 150 cycles fit in it
    spit(dir.file("previous.wav"), "the previous output, which must survive\n");
    spit(dir.file("previous.bvh"), "the previous motion, which must survive\n");
    spit(dir.file("previous.json"), "{\"previous\": true}\n");
    const std::string limit = "ulimit -f 50;";
    struct LimitCase {
        std::vector<std::string> args;
        std::string target;
    };
    const std::vector<LimitCase> cases = {
        {{"stretch", "@long.wav", "@previous.wav", "--factor", "2"}, "previous.wav"},
        {{"stretch", "@long.wav", "@previous.flac", "--factor", "2"}, "previous.flac"},
        {{"stretch", "@walk.bvh", "@previous.bvh", "--factor", "20"}, "previous.bvh"},
        {{"loop", "@walk_long.bvh", "@previous.bvh", "--cycles", "150"}, "previous.bvh"},
        {{"sync", "@in.wav", "@previous.wav", "--to", "@long.wav", "--method", "resample"}, "previous.wav"},
        {{"sync", "@in.wav", "@previous.wav", "--to", "@long.wav"}, "previous.wav"},
        {{"align", "@long.wav", "@long.wav", "@previous.wav"}, "previous.wav"},
    };
    for (const auto& c : cases) {
        std::vector<std::string> args;
        std::string shown = limit + " tfwarp";
        for (const auto& a : c.args) {
            args.push_back(expand(dir, a));
            shown += " " + a;
        }
        INFO(shown);
        const auto before = snapshot(dir);
        const Run r = tfwarp(args, limit);
        INFO("stderr: " << r.err);
        CHECK(r.status == 2);
        CHECK(r.err.rfind("tfwarp: error: " + dir.file(c.target), 0) == 0);
        CHECK(lower(r.err).find("file too large") != std::string::npos);
        CHECK(line_count(r.err) == 1);
        CHECK(snapshot(dir) == before);  // previous output intact, no temporary
    }
}
