// BVH parse and format speed against the floor a text parser can hope for: a plain strtod loop
// over the same motion numbers (no line tracking, no checks); ratios below 1 are faster than it.
// Not part of the CMake build; build by hand after building the library:
//   g++ -O2 -std=c++17 -Iav/include -Ilibwarp/include -I/usr/include/eigen3 bench/bvh_parse_speed.cpp \
//       build/libav.a build/libwarp.a -o /tmp/bvh_parse_speed
//   /tmp/bvh_parse_speed ../shared/media/motion/fairmotion_cmu_01_01.bvh
#include "av/bvh.hpp"
#include "av/motion_stream.hpp"
#include "av/text_file.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

template <class F>
double best_seconds(int repeats, F&& f) {
    double best = 1e300;
    for (int i = 0; i < repeats; ++i) {
        const auto t0 = std::chrono::steady_clock::now();
        f();
        const auto t1 = std::chrono::steady_clock::now();
        best = std::min(best, std::chrono::duration<double>(t1 - t0).count());
    }
    return best;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: %s FILE.bvh [repeats]\n", argv[0]);
        return 2;
    }
    const std::string text = av::read_text_file(argv[1]);
    const int repeats = argc > 2 ? std::atoi(argv[2]) : 30;
    // The rows start on the line after "Frame Time:".
    const std::size_t ft = text.find("Frame Time:");
    const std::size_t rows_at = text.find('\n', ft) + 1;
    const char* const rows_begin = text.c_str() + rows_at;

    std::size_t parsed_values = 0;
    const double t_parse = best_seconds(repeats, [&] {
        const av::Bvh b = av::parse_bvh(text, argv[1]);
        parsed_values = b.values.size();
    });

    std::vector<double> plain;
    const double t_strtod = best_seconds(repeats, [&] {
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
    });

    // What `tfwarp stretch` does: the rows straight into float channels, and back out of them.
    std::vector<std::vector<float>> columns;
    std::vector<int> decimals;
    const double t_columns = best_seconds(repeats, [&] { av::parse_bvh_columns(columns, decimals, text, argv[1]); });
    const double t_columns2 =
        best_seconds(repeats, [&] { av::parse_bvh_columns(columns, decimals, text, argv[1], nullptr, 2); });

    const av::Bvh parsed = av::parse_bvh(text, argv[1]);
    std::size_t formatted_bytes = 0;
    const double t_format = best_seconds(repeats, [&] { formatted_bytes = av::format_bvh(parsed).size(); });

    av::MotionStream stream;
    stream.bvh = av::parse_bvh_columns(stream.raw.channels, text, argv[1]);
    stream.raw.rate = 1.0 / stream.bvh.frame_time;
    std::size_t float_bytes = 0;
    const double t_format_floats =
        best_seconds(repeats, [&] { float_bytes = av::format_motion(stream, stream.raw).size(); });
    // What write_motion does for a file read by read_motion: each channel at its input's
    // precision plus av::kExtraDecimals.
    stream.decimals = decimals;
    std::size_t fixed_bytes = 0;
    const double t_format_fixed =
        best_seconds(repeats, [&] { fixed_bytes = av::format_motion(stream, stream.raw).size(); });

    const double mb = static_cast<double>(text.size()) / 1e6;
    std::printf("%s: %.2f MB, %zu values (strtod loop read %zu)\n", argv[1], mb, parsed_values, plain.size());
    std::printf("strtod loop              %8.2f ms  %7.1f MB/s\n", t_strtod * 1e3, mb / t_strtod);
    std::printf("parse_bvh (doubles)      %8.2f ms  %7.1f MB/s  ratio to strtod %.2f\n", t_parse * 1e3, mb / t_parse,
                t_parse / t_strtod);
    std::printf("parse_bvh_columns (float)%8.2f ms  %7.1f MB/s  ratio to strtod %.2f\n", t_columns * 1e3,
                mb / t_columns, t_columns / t_strtod);
    std::printf("parse_bvh_columns, 2 threads%5.2f ms  %7.1f MB/s  ratio to strtod %.2f (wall)\n", t_columns2 * 1e3,
                mb / t_columns2, t_columns2 / t_strtod);
    std::printf("format_bvh (doubles)     %8.2f ms  (%.2f MB of text)  ratio to strtod %.2f\n", t_format * 1e3,
                static_cast<double>(formatted_bytes) / 1e6, t_format / t_strtod);
    std::printf("format_motion (floats)   %8.2f ms  (%.2f MB of text)  ratio to strtod %.2f\n", t_format_floats * 1e3,
                static_cast<double>(float_bytes) / 1e6, t_format_floats / t_strtod);
    std::printf("format_motion (fixed)    %8.2f ms  (%.2f MB of text)  ratio to strtod %.2f\n", t_format_fixed * 1e3,
                static_cast<double>(fixed_bytes) / 1e6, t_format_fixed / t_strtod);
    std::printf("ratio parse_bvh / strtod: %.2f\n", t_parse / t_strtod);
    return parsed_values == plain.size() ? 0 : 1;
}
