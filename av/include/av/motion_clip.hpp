#pragma once
// A motion clip: a whole BVH or CSV parameter-track file in memory, as the engine sees it: one
// Track channel per column of the file, beside what the writer needs to write it back with the
// same layout (design §2: the engine sees only channels).
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "av/bvh.hpp"
#include "av/motion_csv.hpp"
#include "warp/motion_curves.hpp"
#include "warp/track.hpp"

namespace av {

enum class MotionFormat { Bvh, Csv };

struct MotionClip {
    MotionFormat format = MotionFormat::Bvh;
    warp::Track raw;                  // one channel per BVH channel column or CSV curve
    Bvh bvh;                          // BVH: hierarchy and frame time (values left empty)
    CurveTable csv;                   // CSV: names, time column, start (columns left empty)
    warp::SkeletonChannels skeleton;  // BVH: channel indices per joint; CSV: no joints
    // BVH read by read_motion: per channel, the most digits after the point its values printed
    // (a joint's three rotation channels share the largest of theirs, since a warped rotation
    // mixes them). write_motion prints channel c with decimals[c] + kExtraDecimals digits after
    // the point (trailing zeros dropped), or, beyond text::kMaxFixedDecimals or when this is
    // empty, the shortest text that reads back as the same float.
    std::vector<int> decimals;
};

// The written precision's margin over the input's: a value computed from the input (a warp
// mixes frames near window joins; rotations go through quaternions) is written to within a
// twentieth of the input's last printed digit.
constexpr int kExtraDecimals = 1;

// By extension: .bvh or .csv (any case). csv_rate: frames per second for a CSV without a time
// column. threads: a long BVH's rows are read on up to 2 (parse_bvh_columns). Throws av::Error
// "path:line: problem".
MotionClip read_motion(const std::string& path, double csv_rate = 0,
                       std::vector<std::string>* warnings = nullptr, unsigned threads = 1);
MotionClip motion_from_bvh(Bvh bvh);

// Throws av::Error unless `path` ends in the format's extension (.bvh, .csv): a BVH written
// to out.wav is a file nothing reads.
void check_motion_output_extension(const std::string& path, MotionFormat format);

// The layout of `like` with the frames of `raw` (same channel count; any frame count and the
// same rate), BVH values at like.decimals' precision. Written atomically (temporary file,
// renamed). Throws av::Error.
void write_motion(const std::string& path, const MotionClip& like, const warp::Track& raw);
// The same, BVH text formatted on up to `threads` threads (same bytes for any count).
void write_motion(const std::string& path, const MotionClip& like, const warp::Track& raw, unsigned threads);
// The same as text, for tests and reports.
std::string format_motion(const MotionClip& like, const warp::Track& raw);

warp::SkeletonChannels skeleton_channels(const Bvh& bvh);

// --groups FILE.json: {"groups": {"legs": ["LeftUpLeg", ...], "arms": [...]}} or the object
// itself ({"legs": [...], ...}); order of groups as in the file. Throws av::Error naming the file.
std::vector<std::pair<std::string, std::vector<std::string>>> read_joint_groups_json(const std::string& path);
// The same on a file's text, errors naming `path`.
std::vector<std::pair<std::string, std::vector<std::string>>> parse_joint_groups_json(
    std::string_view text, const std::string& path);

}  // namespace av
