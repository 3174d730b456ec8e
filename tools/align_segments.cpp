#include "align_segments.hpp"

#include <cstdio>

#include "warp/align_quality.hpp"

namespace tfwarp {

void report_segments(const std::vector<warp::AlignmentSegment>& segments, AlignReport& report) {
    report.segments.emplace();
    for (const warp::AlignmentSegment& s : segments) {
        AlignSegmentReport seg;
        static_cast<warp::AlignmentSegment&>(seg) = s;
        const char* reason = warp::poor_segment_reason(s);
        seg.poor = reason != nullptr;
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
