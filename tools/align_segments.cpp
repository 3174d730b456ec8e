#include "align_segments.hpp"

#include <cstdio>

namespace tfwarp {
namespace {

// Where a segment's alignment is called poor in the report and on stderr.
constexpr double kSegmentMinConfidence = 0.5;
constexpr double kSegmentMaxResidualMs = 45.0;  // ITU-R BT.1359: early sound detectable beyond
constexpr double kMinSpeechFraction = 0.2;
}  // namespace

void report_segments(const std::vector<warp::AlignmentSegment>& segments, AlignReport& report) {
    report.segments.emplace();
    for (const warp::AlignmentSegment& s : segments) {
        AlignSegmentReport seg;
        static_cast<warp::AlignmentSegment&>(seg) = s;
        const bool speech = s.speech_fraction >= kMinSpeechFraction;
        seg.poor = speech && (s.confidence < kSegmentMinConfidence || s.residual_ms > kSegmentMaxResidualMs);
        report.segments->push_back(seg);
        if (!seg.poor) continue;
        char buf[256];
        std::snprintf(
            buf, sizeof buf, "dub %.2f-%.2f s: %s (confidence %.2f, residual %.0f ms)", s.dub_begin,
            s.dub_end,
            s.confidence < kSegmentMinConfidence ? "weak match" : "the map could not follow the path",
            s.confidence, s.residual_ms);
        report.warnings.push_back(buf);
    }
}

}  // namespace tfwarp
