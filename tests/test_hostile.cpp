// Hostile input through the real binary: outputs that name an input or each other by another
// spelling, inputs that never end (/dev/zero, a pipe without a writer, a huge side file),
// frame times that would size the work by billions of frames, motion written under an audio
// name, jobs that share standard output, and a run whose last output fails. Each case must
// exit with a one-line error and leave the folder as it was. Every input is made here; the
// memory cases run under `ulimit -v` so that a regression fails instead of exhausting memory.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <cairo.h>
#include <sndfile.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli_run.hpp"
#include "sndfile_fixture.hpp"
#include "temp_dir.hpp"

using tfwarp_test::Run;
using tfwarp_test::slurp;
using tfwarp_test::TempDir;

namespace {

// A gigabyte of address space: far more than any case here needs once fixed, far less than
// reading /dev/zero or a nanosecond frame time asked for before.
#if defined(__SANITIZE_ADDRESS__)
// AddressSanitizer maps terabytes of shadow address space, which `ulimit -v` forbids: the
// sanitizer build runs these cases unbounded, the Release build under the limit.
const std::string kMemoryLimit = "";
#else
const std::string kMemoryLimit = "ulimit -v 1000000;";
#endif

void spit(const std::string& path, const std::string& bytes) {
    std::ofstream(path, std::ios::binary) << bytes;
}

// A two-joint walk with a 1 s cycle, `frames` frames of `frame_time` seconds.
std::string walk_bvh(int frames, const std::string& frame_time = "0.0333333") {
    std::string s =
        "HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0 0\n"
        "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
        "\tJOINT Leg\n\t{\n\t\tOFFSET 0 -1 0\n\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
        "\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 -1 0\n\t\t}\n\t}\n}\nMOTION\n";
    s += "Frames: " + std::to_string(frames) + "\nFrame Time: " + frame_time + "\n";
    char row[512];
    for (int f = 0; f < frames; ++f) {
        const double p = 2 * 3.14159265358979323846 * f / 30.0;
        std::snprintf(row, sizeof row, "%.5f %.5f 0 %.5f %.5f 0 %.5f %.5f %.5f\n", f / 3.0,
                      90 + 2 * std::sin(2 * p), 5 * std::sin(p), 3 * std::cos(p), 30 * std::sin(p),
                      10 * std::cos(p), 2 * std::sin(2 * p));
        s += row;
    }
    return s;
}

// A parameter track: a time column at `step` seconds and `columns` sine curves.
std::string curves_csv(int rows, int columns, double step) {
    std::string s = "time";
    for (int c = 0; c < columns; ++c) s += ",c" + std::to_string(c);
    s += "\n";
    char cell[64];
    for (int r = 0; r < rows; ++r) {
        std::snprintf(cell, sizeof cell, "%.9g", r * step);
        s += cell;
        for (int c = 0; c < columns; ++c) {
            std::snprintf(cell, sizeof cell, ",%.6f", std::sin(0.1 * r + c));
            s += cell;
        }
        s += "\n";
    }
    return s;
}

std::map<std::string, std::string> snapshot(const TempDir& dir) {
    std::map<std::string, std::string> files;
    for (const auto& name : dir.entries()) {
        struct stat st {};
        const std::string path = dir.file(name);
        files[name] = lstat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode) ? slurp(path) : "<other>";
    }
    return files;
}

// The folder the cases run in (as the current folder, so that names can be spelled freely).
struct Folder {
    TempDir dir;
    Folder() {
        tfwarp_test::write_raw(dir.file("in.wav"), SF_FORMAT_WAV | SF_FORMAT_PCM_16, 16000, 1,
                               tfwarp_test::harmonic_pcm16(16000, 1, 16000, 150.0));
        tfwarp_test::write_raw(dir.file("ref.wav"), SF_FORMAT_WAV | SF_FORMAT_PCM_16, 16000, 1,
                               tfwarp_test::harmonic_pcm16(20000, 1, 16000, 150.0));
        spit(dir.file("walk.bvh"), walk_bvh(120));
        spit(dir.file("m.csv"), curves_csv(30, 2, 1.0 / 30));
        spit(dir.file("map.csv"), "0,0\n1,1.5\n");
        spit(dir.file("groups.bvh"), "{\"all\": [\"Hips\", \"Leg\"]}\n");
        spit(dir.file("o.wav"), "the previous output, which must survive\n");
        REQUIRE(mkdir(dir.file("sub").c_str(), 0755) == 0);
        REQUIRE(symlink("in.wav", dir.file("link.json").c_str()) == 0);
    }
};

// tfwarp run in `dir` as its current folder.
Run tfwarp_in(const TempDir& dir, const std::vector<std::string>& args, const std::string& prefix = "") {
    return tfwarp_test::run_tfwarp(args, "cd " + tfwarp_test::quote(dir.path()) + " && " + prefix);
}

void check_refused(const TempDir& dir, const std::vector<std::string>& args, const std::string& why,
                   const std::string& prefix = "") {
    std::string shown = "tfwarp";
    for (const auto& a : args) shown += " " + a;
    INFO(prefix + shown);
    const auto before = snapshot(dir);
    const Run r = tfwarp_in(dir, args, prefix);
    INFO("stderr: " << r.err);
    CHECK(r.status == 2);
    CHECK(r.err.rfind("tfwarp: error: ", 0) == 0);
    CHECK(r.err.find(why) != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK(snapshot(dir) == before);
}

}  // namespace

TEST_CASE("an output that is an input or another output, by any name, is refused", "[hostile]") {
    const Folder f;
    const std::vector<std::vector<std::string>> cases = {
        {"stretch", "walk.bvh", "o.bvh", "--factor", "1.5", "--report", "walk.bvh"},
        {"stretch", "walk.bvh", "o.bvh", "--factor", "1.5", "--report", "./o.bvh"},
        {"stretch", "in.wav", "o.wav", "--factor", "1.5", "--report", "./o.wav"},
        {"stretch", "in.wav", "sub/../n.wav", "--factor", "1.5", "--report", "n.wav"},
        {"stretch", "in.wav", "n.wav", "--timemap", "map.csv", "--report", "map.csv"},
        {"stretch", "in.wav", "n.wav", "--factor", "1.5", "--report", "link.json"},
        {"sync", "in.wav", "ref.wav", "--to", "ref.wav"},
        {"sync", "in.wav", "n.wav", "--to", "ref.wav", "--report", "./ref.wav"},
        {"align", "ref.wav", "in.wav", "n.wav", "--retime-motion", "m.csv", "ref.wav"},
        {"align", "ref.wav", "in.wav", "n.wav", "--map-out", "ref.wav"},
        {"align", "ref.wav", "in.wav", "n.wav", "--report", "sub/../n.wav"},
        {"loop", "walk.bvh", "groups.bvh", "--groups", "groups.bvh"},
        {"stretch", "walk.bvh", "n.bvh", "--factor", "1.5", "--groups", "groups.bvh", "--report",
         "./groups.bvh"},
    };
    for (const auto& args : cases) check_refused(f.dir, args, "is the same file as the");
}

TEST_CASE("a batch job may not write its jobs file, another job's output, or share stdout", "[hostile]") {
    const Folder f;
    const TempDir& dir = f.dir;
    spit(dir.file("self.csv"), "stretch,in.wav,self.csv,--factor 2\n");
    const std::string jobs = slurp(dir.file("self.csv"));
    Run r = tfwarp_in(dir, {"batch", "self.csv"});
    CHECK(r.status == 1);
    CHECK(r.err.find("self.csv: is the same file as the input") != std::string::npos);
    CHECK(slurp(dir.file("self.csv")) == jobs);

    // One of the two writers of x.wav fails; the file is the other's whole output.
    spit(dir.file("twice.csv"), "stretch,in.wav,x.wav,--factor 2\nstretch,in.wav,./x.wav,--factor 1.5\n");
    r = tfwarp_in(dir, {"batch", "twice.csv"});
    CHECK(r.status == 1);
    CHECK(r.err.find("is the same file as the output") != std::string::npos);
    const tfwarp_test::RawAudio x = tfwarp_test::read_raw(dir.file("x.wav"));
    CHECK((x.frames() == 32000 || x.frames() == 24000));

    // Refused when the file is read, before any job runs.
    spit(dir.file("stdout.csv"), "stretch,in.wav,-,--factor 2\nstretch,in.wav,-,--factor 1.5\n");
    check_refused(dir, {"batch", "stdout.csv"}, "standard output (-) is already used by the job of line 1");
}

TEST_CASE("when a later output fails, the earlier ones are not committed either", "[hostile]") {
    const Folder f;
    const TempDir& dir = f.dir;
    // The warped dub (32 kB) fits under the 100 kB file-size limit; the retimed track
    // (240 columns over 1 s at 60 fps, about 130 kB) does not, and it is written last.
    spit(dir.file("big.csv"), curves_csv(60, 240, 1.0 / 60));
    check_refused(dir, {"align", "in.wav", "in.wav", "o.wav", "--retime-motion", "big.csv", "big_out.csv"},
                  "ile too large", "ulimit -f 100;");
}

TEST_CASE("inputs without an end are refused instead of read until memory runs out", "[hostile]") {
    const Folder f;
    const TempDir& dir = f.dir;
    REQUIRE(symlink("/dev/zero", dir.file("zero.bvh").c_str()) == 0);
    REQUIRE(symlink("/dev/zero", dir.file("zero.csv").c_str()) == 0);
    const std::string device = "not a regular file";
    check_refused(dir, {"info", "zero.bvh"}, device, kMemoryLimit);
    check_refused(dir, {"stretch", "zero.bvh", "n.bvh", "--factor", "2"}, device, kMemoryLimit);
    check_refused(dir, {"stretch", "zero.csv", "n.csv", "--factor", "2"}, device, kMemoryLimit);
    check_refused(dir, {"stretch", "in.wav", "n.wav", "--timemap", "/dev/zero"}, device, kMemoryLimit);
    check_refused(dir, {"stretch", "walk.bvh", "n.bvh", "--factor", "2", "--groups", "/dev/zero"}, device,
                  kMemoryLimit);
    check_refused(dir, {"sync", "in.wav", "n.wav", "--to", "ref.wav", "--markers", "/dev/zero"}, device,
                  kMemoryLimit);
    check_refused(dir, {"batch", "/dev/zero"}, device, kMemoryLimit);

    // A side file far larger than any time map: refused by its size, not read.
    {
        std::ofstream(dir.file("huge.csv")) << "0,0\n";
        REQUIRE(truncate(dir.file("huge.csv").c_str(), off_t{65} << 20) == 0);
    }
    check_refused(dir, {"stretch", "in.wav", "n.wav", "--timemap", "huge.csv"}, "larger than 64 MiB",
                  kMemoryLimit);
    // A motion file past the BVH cap (sparse: nothing is written): refused by its size, not
    // mapped. Checked here rather than by check_refused, whose snapshots would read it whole.
    spit(dir.file("huge.bvh"), walk_bvh(2));
    REQUIRE(truncate(dir.file("huge.bvh").c_str(), (off_t{2} << 30) + 1) == 0);
    const Run huge = tfwarp_in(dir, {"info", "huge.bvh"}, kMemoryLimit);
    CHECK(huge.status == 2);
    CHECK(huge.err == "tfwarp: error: huge.bvh: larger than 2048 MiB, more than this input may be\n");
    REQUIRE(std::remove(dir.file("huge.bvh").c_str()) == 0);

    // A named pipe nobody writes to: an error, not a wait for ever (timeout ends a hang).
    REQUIRE(mkfifo(dir.file("pipe.csv").c_str(), 0644) == 0);
    check_refused(dir, {"stretch", "in.wav", "n.wav", "--timemap", "pipe.csv"}, "pipe.csv", "timeout 60");
}

TEST_CASE("frame times under 10 microseconds or over 10 seconds are refused", "[hostile]") {
    const Folder f;
    const TempDir& dir = f.dir;
    spit(dir.file("fast.bvh"), walk_bvh(120, "1e-9"));
    spit(dir.file("slow.bvh"), walk_bvh(120, "20"));
    spit(dir.file("fast.csv"), curves_csv(120, 2, 1e-9));
    check_refused(dir, {"stretch", "fast.bvh", "n.bvh", "--factor", "2"}, "frame time", kMemoryLimit);
    check_refused(dir, {"loop", "fast.bvh", "n.bvh"}, "frame time", kMemoryLimit);
    check_refused(dir, {"stretch", "slow.bvh", "n.bvh", "--factor", "2"}, "frame time", kMemoryLimit);
    check_refused(dir, {"stretch", "fast.csv", "n.csv", "--factor", "2"}, "time step", kMemoryLimit);
    // The fastest allowed rate still runs, in bounded memory.
    spit(dir.file("edge.bvh"), walk_bvh(120, "0.00001"));
    const Run r = tfwarp_in(dir, {"stretch", "edge.bvh", "n.bvh", "--factor", "2"}, kMemoryLimit);
    INFO(r.err);
    CHECK(r.status == 0);
}

TEST_CASE("options that would be ignored are refused: --groups for audio, an empty group, --fps 0.001",
          "[hostile]") {
    const Folder f;
    const TempDir& dir = f.dir;
    spit(dir.file("empty_group.json"), "{\"legs\": [], \"all\": [\"Hips\", \"Leg\"]}\n");
    spit(dir.file("groups.json"), "{\"all\": [\"Hips\", \"Leg\"]}\n");
    check_refused(dir, {"stretch", "in.wav", "n.wav", "--factor", "1.5", "--groups", "groups.json"},
                  "joint groups are for motion");
    check_refused(dir, {"stretch", "walk.bvh", "n.bvh", "--factor", "1.5", "--groups", "empty_group.json"},
                  "group 'legs' names no joints");
    check_refused(dir, {"preview", "n.mp4", "--motion", "walk.bvh", "--fps", "0.001"}, "--fps");
    spit(dir.file("help.csv"), "stretch,in.wav,n.wav,--help\n");
    const Run r = tfwarp_in(dir, {"batch", "help.csv"});
    CHECK(r.status == 1);
    CHECK(r.err.find("--help and --version are not jobs") != std::string::npos);
}

TEST_CASE("motion is written only under its own format's extension", "[hostile]") {
    const Folder f;
    const TempDir& dir = f.dir;
    const std::string why = "the motion is written in the input's format";
    check_refused(dir, {"stretch", "walk.bvh", "n.wav", "--factor", "1.2"}, why);
    check_refused(dir, {"stretch", "walk.bvh", "n.csv", "--factor", "1.2"}, why);
    check_refused(dir, {"stretch", "m.csv", "n.bvh", "--factor", "1.2"}, why);
    check_refused(dir, {"loop", "walk.bvh", "n.csv"}, why);
    check_refused(dir, {"sync", "walk.bvh", "o.wav", "--to", "in.wav"}, why);
    check_refused(dir, {"align", "ref.wav", "in.wav", "n.wav", "--retime-motion", "walk.bvh", "n.csv"}, why);
}

namespace {

// A mono 16-bit 8 kHz WAV of `frames` frames whose data chunk declares `data_size` bytes.
std::string wav_declaring(std::size_t frames, std::uint32_t data_size) {
    auto le32 = [](std::uint32_t v) {
        return std::string{static_cast<char>(v & 255), static_cast<char>((v >> 8) & 255),
                           static_cast<char>((v >> 16) & 255), static_cast<char>(v >> 24)};
    };
    std::string s = "RIFF" + le32(data_size == 0xFFFFFFFFu ? data_size : data_size + 36) + "WAVEfmt " +
                    le32(16) + std::string("\x01\x00\x01\x00", 4) + le32(8000) + le32(16000) +
                    std::string("\x02\x00\x10\x00", 4) + "data" + le32(data_size);
    for (std::size_t i = 0; i < frames; ++i) {
        const auto v =
            static_cast<std::int16_t>(8000 * std::sin(2 * 3.14159265358979323846 * 150.0 * i / 8000));
        s += static_cast<char>(v & 255);
        s += static_cast<char>((v >> 8) & 255);
    }
    return s;
}

}  // namespace

TEST_CASE(
    "a WAV's data size is one rule by path and on standard input: placeholders stream, lies are "
    "truncated",
    "[hostile]") {
    const Folder f;
    const TempDir& dir = f.dir;
    spit(dir.file("lie.wav"), wav_declaring(1000, 4000000000u));
    spit(dir.file("ffmpeg.wav"), wav_declaring(1000, 0xFFFFFFFFu));  // ffmpeg's and tfwarp's placeholder
    spit(dir.file("sox.wav"), wav_declaring(1000, 0x7ffff000u));     // sox's
    for (const char* prefix : {"", "cat lie.wav | ", "exec < lie.wav; "}) {
        const std::string in = *prefix ? "-" : "lie.wav";
        check_refused(dir, {"stretch", in, "n.wav", "--factor", "1.5"}, "truncated", prefix);
        check_refused(dir, {"cycle", in}, "truncated", prefix);
    }
    check_refused(dir, {"info", "lie.wav"}, "truncated");
    for (const std::string name : {"ffmpeg.wav", "sox.wav"})
        for (const std::string& prefix : {std::string(), "cat " + name + " | ", "exec < " + name + "; "}) {
            INFO(prefix << name);
            const Run r =
                tfwarp_in(dir, {"stretch", prefix.empty() ? name : "-", "n.wav", "--factor", "1.5"}, prefix);
            INFO(r.err);
            REQUIRE(r.status == 0);
            CHECK(tfwarp_test::read_raw(dir.file("n.wav")).frames() == 1500);
            CHECK(tfwarp_in(dir, {"info", name}).status == 0);
        }
}

TEST_CASE("a damaged MP3 gives tfwarp's one error line, not the decoder's complaints", "[hostile]") {
    const Folder f;
    const TempDir& dir = f.dir;
    std::vector<float> tone(44100 * 3);
    for (std::size_t i = 0; i < tone.size(); ++i)
        tone[i] = static_cast<float>(0.5 * std::sin(2 * 3.14159265358979323846 * 440.0 * i / 44100));
    tfwarp_test::write_raw_float(dir.file("good.mp3"), SF_FORMAT_MPEG | SF_FORMAT_MPEG_LAYER_III, 44100, 1,
                                 tone);
    std::string bytes = slurp(dir.file("good.mp3"));
    REQUIRE(bytes.size() > 4000);
    for (std::size_t i = 200; i < bytes.size(); i += 97) bytes[i] = static_cast<char>((i * 131 + 7) & 255);
    spit(dir.file("bad.mp3"), bytes);
    for (const std::vector<std::string>& args :
         {std::vector<std::string>{"stretch", "bad.mp3", "n.wav", "--factor", "1.2"}, {"cycle", "bad.mp3"}}) {
        const Run r = tfwarp_in(dir, args);
        INFO(args.front() << ": " << r.err);
        CHECK(r.err.find("Note:") == std::string::npos);
        CHECK(r.err.find("Illegal") == std::string::npos);
        if (r.status != 0) {
            CHECK(r.status == 2);
            CHECK(r.err.rfind("tfwarp: error: ", 0) == 0);
            CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
        }
    }
}

TEST_CASE("cycle on a long audio file runs in bounded memory and says what it analysed", "[hostile]") {
    // Two hours at 8 kHz (115 MB; a tone for the first 10 minutes, sparse after): the whole mix
    // and its autocorrelation were held before, gigabytes beyond the limit.
    const Folder f;
    const TempDir& dir = f.dir;
    const std::size_t frames = std::size_t{8000} * 7200;
    spit(dir.file("long.wav"), wav_declaring(8000 * 600, static_cast<std::uint32_t>(2 * frames)));
    REQUIRE(truncate(dir.file("long.wav").c_str(), static_cast<off_t>(44 + 2 * frames)) == 0);
    const Run r = tfwarp_in(dir, {"cycle", "long.wav", "--json"}, kMemoryLimit);
    INFO(r.out << r.err);
    REQUIRE(r.status == 0);
    CHECK(r.out.find("\"found\": true") != std::string::npos);
    CHECK(r.out.find("\"analysed_seconds\"") != std::string::npos);
    CHECK(r.err.find("first") != std::string::npos);
#if !defined(__SANITIZE_ADDRESS__)
    // What even the excerpt needs, under a limit too small for it: the allocation that failed
    // is named, not "Resource temporarily unavailable".
    check_refused(dir, {"cycle", "long.wav"},
                  "out of memory: an allocation failed (is the address space limited", "ulimit -v 300000;");
#endif
    // A short input is analysed whole, as before: no note, no field.
    const Run s = tfwarp_in(dir, {"cycle", "in.wav", "--json"}, kMemoryLimit);
    CHECK(s.status == 0);
    CHECK(s.out.find("analysed_seconds") == std::string::npos);
    CHECK(s.err.empty());
}

namespace {

// Two hours at 8 kHz (115 MB, sparse): silent but for a 150 Hz tone in its last 10 minutes, past
// any excerpt of its first frames.
void write_long_wav_ending_in_tone(const std::string& path) {
    const std::size_t frames = std::size_t{8000} * 7200, tone = std::size_t{8000} * 600;
    spit(path, wav_declaring(0, static_cast<std::uint32_t>(2 * frames)));
    REQUIRE(truncate(path.c_str(), static_cast<off_t>(44 + 2 * frames)) == 0);
    const std::string samples = wav_declaring(tone, 0).substr(44);
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(44 + 2 * (frames - tone)));
    f.write(samples.data(), static_cast<std::streamsize>(samples.size()));
    REQUIRE(f.good());
}

// Pixels of a PNG in columns [x0, x1) for which `is` holds of (red, green, blue).
template <class Is>
int count_pixels(const std::string& png, int x0, int x1, Is is) {
    cairo_surface_t* s = cairo_image_surface_create_from_png(png.c_str());
    int n = 0;
    if (cairo_surface_status(s) == CAIRO_STATUS_SUCCESS) {
        const unsigned char* d = cairo_image_surface_get_data(s);
        const int stride = cairo_image_surface_get_stride(s), height = cairo_image_surface_get_height(s);
        for (int y = 0; y < height; ++y)
            for (int x = x0; x < x1; ++x) {
                const std::uint32_t v = reinterpret_cast<const std::uint32_t*>(d + y * stride)[x];
                n += is((v >> 16) & 255, (v >> 8) & 255, v & 255) ? 1 : 0;
            }
    }
    cairo_surface_destroy(s);
    return n;
}

}  // namespace

TEST_CASE("plot of a long audio file draws all of it in bounded memory", "[hostile]") {
    // The whole mix, its analysis and its LCT image were held before, gigabytes beyond the
    // limit; then only the first 2^22 frames were drawn, where this file is silent.
    const Folder f;
    const TempDir& dir = f.dir;
    write_long_wav_ending_in_tone(dir.file("long.wav"));
    const Run c = tfwarp_in(dir, {"plot", "long.wav", "--png", "curves.png"}, kMemoryLimit);
    INFO(c.out << c.err);
    REQUIRE(c.status == 0);
    CHECK(c.err.find("note: long.wav: the windows marked are of its first") != std::string::npos);
    // The tone's envelope fills the right of the axes (1200 px wide: the axes end at 1181) in
    // the waveform's blue; a silent excerpt drew one blue line there.
    auto blue = [](unsigned r, unsigned g, unsigned b) { return r < 80 && g > 70 && g < 140 && b > 150; };
    CHECK(count_pixels(dir.file("curves.png"), 1110, 1170, blue) > 60 * 100);
    CHECK(count_pixels(dir.file("curves.png"), 200, 900, blue) < 700 * 4);
    const Run t = tfwarp_in(dir, {"plot", "long.wav", "--png", "tf.png", "--what", "tf"}, kMemoryLimit);
    INFO(t.out << t.err);
    REQUIRE(t.status == 0);
    CHECK(t.err.empty());
    // The tone is the image's brightest row, at its right end only (the image ends near 1090 px).
    auto bright = [](unsigned r, unsigned g, unsigned b) { return r > 200 && g > 150 && b < 200; };
    CHECK(count_pixels(dir.file("tf.png"), 1010, 1080, bright) > 70 * 5);
    CHECK(count_pixels(dir.file("tf.png"), 200, 900, bright) == 0);
    // With WARPED, both are drawn whole; the windows are those of the excerpts.
    const Run w = tfwarp_in(dir, {"plot", "long.wav", "long.wav", "--png", "both.png"}, kMemoryLimit);
    CHECK(w.status == 0);
    // Any second of it can be zoomed into; past its end is refused.
    const Run z = tfwarp_in(dir, {"plot", "long.wav", "--png", "far.png", "--from", "7000", "--to", "7001"},
                            kMemoryLimit);
    CHECK(z.status == 0);
    check_refused(dir, {"plot", "long.wav", "--png", "past.png", "--from", "8000"}, "past its end",
                  kMemoryLimit);
    // A short input is plotted whole, as before: no note.
    const Run s = tfwarp_in(dir, {"plot", "in.wav", "--png", "short.png"}, kMemoryLimit);
    CHECK(s.status == 0);
    CHECK(s.err.empty());
}

TEST_CASE("preview of a long audio track streams it into the encoder in bounded memory", "[hostile]") {
    // Ten minutes of 64 channels at 8 kHz (614 MB, sparse): 1.2 GB of samples when held whole.
    const Folder f;
    const TempDir& dir = f.dir;
    const std::size_t frames = std::size_t{8000} * 600, channels = 64;
    const auto data = static_cast<std::uint32_t>(frames * channels * 2);
    std::string header = wav_declaring(0, data);
    header[22] = static_cast<char>(channels);  // channels
    const std::uint32_t byte_rate = 8000 * channels * 2;
    for (int i = 0; i < 4; ++i) header[28 + i] = static_cast<char>((byte_rate >> (8 * i)) & 255);
    header[32] = static_cast<char>(channels * 2);  // block align
    spit(dir.file("wide.wav"), header);
    REQUIRE(truncate(dir.file("wide.wav").c_str(), static_cast<off_t>(44 + data)) == 0);
    const Run r = tfwarp_in(
        dir, {"preview", "p.mp4", "--audio", "wide.wav", "--size", "160x120", "--fps", "1"}, kMemoryLimit);
    INFO(r.out << r.err);
    REQUIRE(r.status == 0);
    CHECK(r.out.find("600 frames at 1 fps (600.000 s), H.264 + AAC") != std::string::npos);
    CHECK(slurp(dir.file("p.mp4")).size() > 10000);
}

TEST_CASE("preview at 7680x4320 holds one picture in the encoder, not a lookahead of them", "[hostile]") {
    // x264's lookahead, B-frame and thread slots each held an 8K picture before, far past the
    // limit here.
    const Folder f;
    const TempDir& dir = f.dir;
    const Run r =
        tfwarp_in(dir, {"preview", "big.mp4", "--motion", "walk.bvh", "--size", "7680x4320", "--fps", "1"},
                  kMemoryLimit.empty() ? "" : "ulimit -v 1500000;");
    INFO(r.out << r.err);
    REQUIRE(r.status == 0);
    CHECK(r.out.find("7680x4320") != std::string::npos);
}

TEST_CASE("a BVH of 200,000 joints loads in time linear in its joints", "[hostile]") {
    // Each joint's first column was the sum over the joints before it, quadratic in the joints
    // and far past the cap here. The cap is CPU seconds, a bound against a hang rather than a
    // measurement.
    const Folder f;
    const TempDir& dir = f.dir;
    const int joints = 200000;
    std::string s =
        "HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0 0\n"
        "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n";
    for (int j = 0; j < joints; ++j)
        s += "\tJOINT J" + std::to_string(j) +
             "\n\t{\n\t\tOFFSET 0 1 0\n\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
             "\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 1 0\n\t\t}\n\t}\n";
    s += "}\nMOTION\nFrames: 2\nFrame Time: 0.0333333\n";
    std::string row;
    for (int c = 0; c < 6 + 3 * joints; ++c) row += c ? " 0" : "0";
    s += row + "\n" + row + "\n";
    spit(dir.file("wide.bvh"), s);
    const Run r = tfwarp_in(dir, {"info", "wide.bvh"}, "ulimit -t 20;");
    INFO(r.err);
    REQUIRE(r.status == 0);
    CHECK(r.out.find("200001 joints") != std::string::npos);
}
