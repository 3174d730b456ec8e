#pragma once
// CSV parameter tracks: the second motion format, for animation parameters such as mouth-open
// or viseme weights. A header row of names, then one row per frame, evenly spaced in time:
// either a `time` column (seconds) gives the rate, or the caller does.
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace av {

struct CurveTable {
    std::vector<std::string> names;            // one per curve; the time column is not one
    double rate = 0;                           // frames per second, > 0
    std::vector<std::vector<double>> columns;  // columns[curve][frame], all finite, equal length
    bool had_time_column = false;              // written back with a time column when true
    double start_time = 0;                     // time of frame 0 in seconds (from the time column)

    std::size_t frames() const { return columns.empty() ? 0 : columns[0].size(); }
};

// Parses CSV text: comma, semicolon or tab separated (whichever the header uses), optional
// "double quotes" around fields, blank lines and lines starting with '#' skipped, any line
// ends. A column named `time` (any case) is the frame time in seconds: it must rise in even
// steps and sets `rate`. Without one, `rate` (frames per second) must be given (> 0). When both
// are there, the time column wins and a warning says so if they disagree. Throws
// av::Error("NAME:LINE: problem").
CurveTable parse_motion_csv(std::string_view text, const std::string& name_for_errors, double rate = 0,
                            std::vector<std::string>* warnings = nullptr);
CurveTable read_motion_csv(const std::string& path, double rate = 0,
                           std::vector<std::string>* warnings = nullptr);

// Comma-separated text, a `time` column first when `had_time_column`, values in shortest
// round-trip form. Throws av::Error if the table is inconsistent.
std::string format_motion_csv(const CurveTable& t);
// Writes format_motion_csv(t) atomically.
void write_motion_csv(const std::string& path, const CurveTable& t);

}  // namespace av
