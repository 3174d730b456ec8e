#pragma once
// The alignment's segments as `align` reports them: each one into the report, and a poor one
// where there is speech also as a warning.
#include <vector>

#include "reports.hpp"
#include "warp/dtw.hpp"

namespace tfwarp {

void report_segments(const std::vector<warp::AlignmentSegment>& segments, AlignReport& report);

}  // namespace tfwarp
