#pragma once
// Which segments of an alignment are too uncertain to trust, by one rule for the command's
// warnings and the library's segments alike.
#include "warp/dtw.hpp"

namespace warp {

// Why segment `s` is poor: a weak match, a map that could not follow the path, or a word
// entered steeply from a pause in a segment that matches only fairly. nullptr when it is
// not, or when it holds too little speech to judge.
const char* poor_segment_reason(const AlignmentSegment& s);

}  // namespace warp
