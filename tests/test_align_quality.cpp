// Which alignment segments are reported poor: one rule for the command's warnings and the
// library's segments.
#include <catch2/catch.hpp>

#include <string>

#include "warp/align_quality.hpp"

namespace {

warp::AlignmentSegment segment(double confidence, double entry_rate, double residual_ms = 5.0,
                               double speech_fraction = 0.8) {
    warp::AlignmentSegment s;
    s.dub_end = 1.0;
    s.confidence = confidence;
    s.entry_rate = entry_rate;
    s.residual_ms = residual_ms;
    s.speech_fraction = speech_fraction;
    return s;
}

std::string reason(const warp::AlignmentSegment& s) {
    const char* r = warp::poor_segment_reason(s);
    return r ? r : "";
}

}  // namespace

TEST_CASE("A segment is poor when weak, unfollowed, or entered steeply at a fair match", "[align]") {
    CHECK(reason(segment(0.95, 1.0)).empty());
    CHECK(reason(segment(0.4, 1.0)) == "weak match");
    CHECK(reason(segment(0.95, 1.0, 60.0)) == "the map could not follow the path");
    // A steep entry counts only where the match is not clearly good.
    CHECK(reason(segment(0.85, 3.0)).find("entered steeply") != std::string::npos);
    CHECK(reason(segment(0.95, 3.0)).empty());
    CHECK(reason(segment(0.85, 2.0)).empty());
    // Too little speech to judge: never poor.
    CHECK(reason(segment(0.1, 3.0, 60.0, 0.1)).empty());
}
