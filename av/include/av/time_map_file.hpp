#pragma once
// Time maps as files, so a user can write, apply and inspect them (design §7).
//
// CSV: one pair `input_s,output_s` per line (seconds; a comma, semicolon, tab or spaces between
// the two numbers). '#' starts a comment; blank lines are ignored; the first non-comment line
// may be a header (anything that is not two numbers). Line ends LF, CRLF or CR.
//
//   # input_s,output_s
//   input_s,output_s
//   0,0
//   1.5,2.25
//
// JSON: an object with "points", a list of [input_s, output_s] pairs; other keys are ignored.
// What write_time_map_json writes:
//
//   {"format": "tfwarp-timemap", "version": 1,
//    "input_seconds": 3.0, "output_seconds": 4.5,
//    "points": [[0, 0], [1.5, 2.25], [3.0, 4.5]]}
#include <string>
#include <string_view>
#include <vector>

#include "warp/time_map.hpp"

namespace av {

// The points in `text`; errors name `name` as if it were the file's path, so the readers
// below are these parsers on the file's bytes (and a fuzzer can call them in memory).
// Throws av::Error "<name>:<line>: <problem>" for a malformed line, "<name>: ..." otherwise.
std::vector<warp::TimePoint> parse_time_points_csv(std::string_view text, const std::string& name);
std::vector<warp::TimePoint> parse_time_points_json(std::string_view text, const std::string& name);

// Throws av::Error "<path>:<line>: <problem>" for a malformed line, "<path>: ..." otherwise.
std::vector<warp::TimePoint> read_time_points_csv(const std::string& path);
std::vector<warp::TimePoint> read_time_points_json(const std::string& path);
// By extension: .json is JSON, anything else CSV.
std::vector<warp::TimePoint> read_time_points(const std::string& path);

// The points of `path` as a TimeMap over an input of `input_seconds` (see
// warp::TimeMap::from_points for output_seconds); engine errors are reported with the path.
warp::TimeMap read_time_map(const std::string& path, double input_seconds, double output_seconds = 0.0);

// The same text the writers put in a file.
std::string time_map_to_csv(const warp::TimeMap& map);
std::string time_map_to_json(const warp::TimeMap& map);

// Atomic writes (temporary file, renamed). write_time_map picks JSON for .json, else CSV.
void write_time_map_csv(const std::string& path, const warp::TimeMap& map);
void write_time_map_json(const std::string& path, const warp::TimeMap& map);
void write_time_map(const std::string& path, const warp::TimeMap& map);

}  // namespace av
