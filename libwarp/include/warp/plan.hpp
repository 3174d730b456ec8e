#pragma once
// What the warp does, decided before any sample is touched: the output is a sequence of
// windows, each a copy of an input range, joined by folds whose radii both sides share.
// Consecutive output windows that are neighbours in the input reproduce the input exactly;
// a backwards jump repeats input, a forwards jump drops it.
#include <cstddef>
#include <string>
#include <vector>

namespace warp {

struct OutputWindow {
    std::size_t in_begin = 0;  // first input frame of this output window
    std::size_t length = 0;    // frames; the output window covers input [in_begin, in_begin+length)
    // A fraction of a frame (|offset| <= 0.5) added to every read position of this window: the
    // copy reads the input between samples (band-limited interpolation), so a jump can land on
    // the sub-sample lag at which the signal repeats (audio: a 3.6 kHz tone's period is 12.25
    // samples; a whole-sample jump leaves a phase step of up to 1/24 of a period). 0 = copy.
    double offset = 0.0;
};

struct Plan {
    std::size_t input_frames = 0;
    std::vector<OutputWindow> windows;  // output windows in output order
    std::vector<std::size_t> radii;     // fold radius at each output bound; size windows.size()+1, ends 0

    std::size_t output_frames() const;
    // True when output window k (k >= 1) does not continue where window k-1 ended in the input
    // (at a different frame or a different sub-sample offset).
    bool is_jump(std::size_t k) const;
    std::size_t jump_count() const;
};

// Empty when valid: radii fit each window (left + right <= length), every fold reads only
// input frames that exist, windows non-empty, offsets within half a frame. Otherwise a
// sentence saying what is wrong. (Interpolation near the input's ends reads the edge sample.)
std::string check_plan(const Plan& plan);

// Every input window once, in order: the warp then returns the input unchanged.
struct Partition;
Plan make_identity_plan(const Partition& p);

}  // namespace warp
