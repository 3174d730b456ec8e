#include "align_segments.hpp"

#include <cstdio>

namespace tfwarp {
namespace {

// Where a segment's alignment is called poor in the report and on stderr.
constexpr double kSegmentMinConfidence = 0.5;
constexpr double kSegmentMaxResidualMs = 45.0;  // ITU-R BT.1359: early sound detectable beyond
constexpr double kMinSpeechFraction = 0.2;
// A word entered this steeply from a pause, in a segment that matches only fairly, is as often
// off by more than the limit as a weak segment is.
constexpr double kSteepEntryRate = 2.2;
constexpr double kSteepEntryMaxConfidence = 0.8;

const char* poor_reason(const warp::AlignmentSegment& s) {
    if (s.confidence < kSegmentMinConfidence) return "weak match";
    if (s.residual_ms > kSegmentMaxResidualMs) return "the map could not follow the path";
    if (s.entry_rate > kSteepEntryRate && s.confidence < kSteepEntryMaxConfidence)
        return "a word entered steeply from a pause, its onset may be off";
    return nullptr;
}
}  // namespace

void report_segments(const std::vector<warp::AlignmentSegment>& segments, AlignReport& report) {
    report.segments.emplace();
    for (const warp::AlignmentSegment& s : segments) {
        AlignSegmentReport seg;
        static_cast<warp::AlignmentSegment&>(seg) = s;
        const bool speech = s.speech_fraction >= kMinSpeechFraction;
        const char* reason = poor_reason(s);
        seg.poor = speech && reason != nullptr;
        report.segments->push_back(seg);
        if (!seg.poor) continue;
        char buf[256];
        std::snprintf(buf, sizeof buf,
                      "dub %.2f-%.2f s: %s (confidence %.2f, residual %.0f ms, entry rate %.1f)", s.dub_begin,
                      s.dub_end, reason, s.confidence, s.residual_ms, s.entry_rate);
        report.warnings.push_back(buf);
    }
}

}  // namespace tfwarp
