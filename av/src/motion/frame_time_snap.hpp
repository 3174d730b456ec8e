#pragma once
// A BVH's Frame Time is printed with a few decimals (most writers: 6), so 30 fps arrives as
// 0.033333 s, which is 30.00003 fps, and a 9 s clip as 8.99991 s. The rate a writer meant is
// the common rate whose frame time rounds to the printed text.
#include <string_view>

namespace av {

// `seconds` as parsed from `text`: 1/R for the common frame rate R (24000/1001, 24, 25,
// 30000/1001, 30, 50, 60, 120, ...) nearest to it whose frame time lies within half a unit of
// the text's last decimal; otherwise `seconds` unchanged (also for text with an exponent).
double snap_frame_time(double seconds, std::string_view text);

}  // namespace av
