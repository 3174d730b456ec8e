#pragma once
// Shared by the preview, plot and browser tests: a tiny BVH whose arm points sideways in one
// frame only (an event), a click track with a click at the same time, and running tfwarp.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "av/audio_file.hpp"
#include "media_fixtures.hpp"
#include "warp/track.hpp"

namespace preview_fixtures {

// Root at height 100 (cm-like units), a leg down to the floor and an arm up; in frame
// `event_frame` the arm turns 90 degrees about Z (points sideways). `frames` at `fps`.
inline std::string event_bvh(int frames, int fps, int event_frame, double travel_per_frame = 0.0) {
    std::string s =
        "HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0 0\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation "
        "Xrotation Yrotation\n"
        "\tJOINT LeftLeg\n\t{\n\t\tOFFSET 10 -90 0\n\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
        "\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 -10 0\n\t\t}\n\t}\n"
        "\tJOINT Arm\n\t{\n\t\tOFFSET 0 50 0\n\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
        "\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 40 0\n\t\t}\n\t}\n}\n";
    char buf[128];
    std::snprintf(buf, sizeof buf, "MOTION\nFrames: %d\nFrame Time: %.10g\n", frames, 1.0 / fps);
    s += buf;
    for (int f = 0; f < frames; ++f) {
        std::snprintf(buf, sizeof buf, "%g 100 0 0 0 0 0 0 0 %d 0 0\n", f * travel_per_frame,
                      f == event_frame ? 90 : 0);
        s += buf;
    }
    return s;
}

inline void write_text(const std::string& path, const std::string& text) {
    std::ofstream(path, std::ios::binary) << text;
}

// Silence with one 1 ms click starting at `click_seconds` (its peak 0.5 ms later).
inline warp::Track click_track(double seconds, double click_seconds, double rate = 48000) {
    warp::Track t = warp::make_track(1, static_cast<std::size_t>(std::llround(seconds * rate)), rate);
    const auto at = static_cast<std::size_t>(std::llround(click_seconds * rate));
    const auto len = static_cast<std::size_t>(0.001 * rate);
    for (std::size_t i = 0; i < len; ++i)
        t.channels[0][at + i] = static_cast<float>(0.9 * std::sin(M_PI * (i + 0.5) / len));
    return t;
}

// Runs tfwarp with `args` (already quoted); returns its exit status, stderr in `err`.
inline int tfwarp(const std::string& args, std::string* err = nullptr) {
    media_fixtures::TempDir dir;
    const std::string err_file = dir.file("stderr.txt");
    const int rc = media_fixtures::run(media_fixtures::quote(TFWARP_BINARY) + " " + args + " >/dev/null 2>" +
                                       media_fixtures::quote(err_file));
    if (err) {
        std::ifstream in(err_file);
        err->assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    return rc;
}

}  // namespace preview_fixtures
