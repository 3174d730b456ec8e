#pragma once
// Marker files for `sync --markers`: one `in_s,ref_s` pair per line (seconds; comma,
// semicolon, tab or spaces between them). '#' starts a comment, blank lines are skipped, the
// first non-comment line may be a header. Each marker keeps its line number, so a marker the
// engine rejects (out of order, outside a stream, too close) is reported as "FILE:LINE: ...".
#include <string>
#include <string_view>
#include <vector>

#include "warp/markers.hpp"

namespace av {

// Throws av::Error "<path>:<line>: <problem>" for a line that is not two numbers, and
// "<path>: no markers" for a file without any.
std::vector<warp::Marker> read_markers_csv(const std::string& path);
// The same on a file's text, errors naming `path`.
std::vector<warp::Marker> parse_markers_csv(std::string_view text, const std::string& path);

// warp::time_map_from_markers with its "line N: ..." errors rethrown as av::Error
// "<path>:N: ...".
warp::TimeMap read_marker_time_map(const std::string& path, double in_seconds, double ref_seconds,
                                   const warp::MarkerLimits& limits = {});

}  // namespace av
