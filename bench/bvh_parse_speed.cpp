// BVH parse and format speed against the floor a text parser can hope for: a plain strtod loop
// over the same motion numbers (no line tracking, no checks). Wall and process CPU time (all
// threads), best of the repeats; on a shared machine compare the CPU figures. "quick" runs only
// what `tfwarp stretch` runs (float columns in, fixed decimals out, write_motion into /tmp).
// Not part of the CMake build; build by hand after building the library (one line):
//   g++ -O2 -std=c++17 -Iav/include -Ilibwarp/include -I/usr/include/eigen3 bench/bvh_parse_speed.cpp
//       build/libav.a build/libwarp.a -lpthread -o /tmp/bvh_parse_speed
//   /tmp/bvh_parse_speed /tmp/big.bvh 3 quick
#include "av/bvh.hpp"
#include "av/motion_clip.hpp"
#include "av/text_file.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>
#include <vector>

namespace {

double process_cpu_seconds() {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Best wall time of `repeats` runs; the process CPU time (all threads) of the same run in
// *cpu: on a shared machine the CPU time is the figure to compare.
template <class F>
double best_seconds(int repeats, F&& f, double* cpu = nullptr) {
    double best = 1e300, best_cpu = 1e300;
    for (int i = 0; i < repeats; ++i) {
        const auto t0 = std::chrono::steady_clock::now();
        const double c0 = process_cpu_seconds();
        f();
        const double c1 = process_cpu_seconds();
        const auto t1 = std::chrono::steady_clock::now();
        best = std::min(best, std::chrono::duration<double>(t1 - t0).count());
        best_cpu = std::min(best_cpu, c1 - c0);
    }
    if (cpu) *cpu = best_cpu;
    return best;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: %s FILE.bvh [repeats] [quick]\n", argv[0]);
        return 2;
    }
    const std::string text = av::read_text_file(argv[1]);
    const int repeats = argc > 2 ? std::atoi(argv[2]) : 30;
    // "quick": only what `tfwarp stretch` runs (float columns in, fixed decimals out).
    const bool quick = argc > 3 && std::string(argv[3]) == "quick";
    // The rows start on the line after "Frame Time:".
    const std::size_t ft = text.find("Frame Time:");
    const std::size_t rows_at = text.find('\n', ft) + 1;
    const char* const rows_begin = text.c_str() + rows_at;
    const double mb = static_cast<double>(text.size()) / 1e6;

    std::size_t parsed_values = 0;
    double cpu = 0;
    const auto line = [&](const char* what, double wall, double cpu_s, const std::string& extra) {
        std::printf("%-30s %9.2f ms wall %9.2f ms CPU  %6.1f ns/value CPU%s\n", what, wall * 1e3, cpu_s * 1e3,
                    cpu_s * 1e9 / static_cast<double>(std::max<std::size_t>(1, parsed_values)),
                    extra.c_str());
    };
    const av::Bvh parsed = av::parse_bvh(text, argv[1]);
    parsed_values = parsed.values.size();
    std::printf("%s: %.2f MB, %zu values\n", argv[1], mb, parsed_values);
    if (!quick) {
        const double t_parse = best_seconds(
            repeats, [&] { av::parse_bvh(text, argv[1]); }, &cpu);
        line("parse_bvh (doubles)", t_parse, cpu, "");
        std::vector<double> plain;
        const double t_strtod = best_seconds(
            repeats,
            [&] {
                plain.clear();
                plain.reserve(parsed_values);
                const char* p = rows_begin;
                for (;;) {
                    char* end = nullptr;
                    const double v = std::strtod(p, &end);
                    if (end == p) break;
                    plain.push_back(v);
                    p = end;
                }
            },
            &cpu);
        line("strtod loop (the floor)", t_strtod, cpu, " (" + std::to_string(plain.size()) + " values)");
        std::size_t formatted_bytes = 0;
        const double t_format = best_seconds(
            repeats, [&] { formatted_bytes = av::format_bvh(parsed).size(); }, &cpu);
        line("format_bvh (doubles)", t_format, cpu, "");
    }

    // What `tfwarp stretch` does: the rows straight into float channels, and back out of them.
    std::vector<std::vector<float>> columns;
    std::vector<int> decimals;
    double t = best_seconds(
        repeats, [&] { av::parse_bvh_columns(columns, decimals, text, argv[1]); }, &cpu);
    line("parse_bvh_columns (float)", t, cpu, "");
    t = best_seconds(
        repeats, [&] { av::parse_bvh_columns(columns, decimals, text, argv[1], nullptr, 2); }, &cpu);
    line("parse_bvh_columns, 2 threads", t, cpu, "");

    av::MotionClip stream;
    stream.bvh = av::parse_bvh_columns(stream.raw.channels, text, argv[1]);
    stream.raw.rate = 1.0 / stream.bvh.frame_time;
    std::size_t bytes = 0;
    if (!quick) {
        t = best_seconds(
            repeats, [&] { bytes = av::format_motion(stream, stream.raw).size(); }, &cpu);
        line("format_motion (floats)", t, cpu, " (" + std::to_string(bytes) + " bytes)");
    }
    // What write_motion does for a file read by read_motion: each channel at its input's
    // precision plus av::kExtraDecimals.
    stream.decimals = decimals;
    t = best_seconds(
        repeats, [&] { bytes = av::format_motion(stream, stream.raw).size(); }, &cpu);
    line("format_motion (fixed)", t, cpu, " (" + std::to_string(bytes) + " bytes)");
    // Into a file as `tfwarp stretch` writes it (blocks through av::TextFileWriter).
    const std::string out_path = "/tmp/bvh_parse_speed_out.bvh";
    for (unsigned threads : {1u, 2u}) {
        t = best_seconds(
            repeats, [&] { av::write_motion(out_path, stream, stream.raw, threads); }, &cpu);
        line(threads == 1 ? "write_motion, 1 thread" : "write_motion, 2 threads", t, cpu, "");
    }
    std::remove(out_path.c_str());
    return 0;
}
