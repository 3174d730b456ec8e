#pragma once
// BVH motion capture as real files write it (design §6): a joint hierarchy with per-joint
// channel layouts, then one row of channel values per frame. The model is plain data: what
// the file says, in the file's order, so a file written back unchanged keeps its layout.
#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace av {

enum class BvhChannel : unsigned char { Xposition, Yposition, Zposition, Xrotation, Yrotation, Zrotation };

// "Xposition" ... "Zrotation", as BVH spells them.
const char* bvh_channel_name(BvhChannel c);
inline bool is_position(BvhChannel c) { return c <= BvhChannel::Zposition; }
inline bool is_rotation(BvhChannel c) { return c >= BvhChannel::Xrotation; }
// 0 for X, 1 for Y, 2 for Z.
inline int channel_axis(BvhChannel c) { return static_cast<int>(c) % 3; }

struct BvhJoint {
    std::string name;                  // ROOT/JOINT name: the rest of its line, trimmed
    int parent = -1;                   // index into Bvh::joints, -1 for a root
    std::array<double, 3> offset{};    // OFFSET; position channels, where present, replace it
    std::vector<BvhChannel> channels;  // in file order (1..6, each at most once)
    bool has_end_site = false;
    std::array<double, 3> end_offset{};
    std::string end_site_name;  // text after "End Site", usually empty
};

struct Bvh {
    std::vector<BvhJoint> joints;   // depth-first file order; a parent precedes its children
    double frame_time = 0;          // seconds per frame, > 0
    std::size_t channel_count = 0;  // sum of all joints' channel counts
    std::vector<double> values;     // frames() x channel_count, row-major, all finite

    std::size_t frames() const { return channel_count ? values.size() / channel_count : 0; }
    double value(std::size_t frame, std::size_t column) const {
        return values[frame * channel_count + column];
    }
    double& value(std::size_t frame, std::size_t column) { return values[frame * channel_count + column]; }

    // Column of joint `joint`'s first channel in a row.
    std::size_t first_channel(std::size_t joint) const;
    // Column of joint `joint`'s channel number `k` (file order within the joint).
    std::size_t channel_index(std::size_t joint, std::size_t k) const;
    // The joint's rotation channels' axes in file order, e.g. "ZXY"; "" if it has none.
    // Rotations apply in that order as written: R = R_first * R_second * R_third.
    std::string rotation_order(std::size_t joint) const;
    // Column of the joint's X, Y, Z position channel, -1 where it has none.
    std::array<long, 3> position_channels(std::size_t joint) const;
    // Column of the joint's X, Y, Z rotation channel, -1 where it has none.
    std::array<long, 3> rotation_channels(std::size_t joint) const;
    // The same two given the joint's first_channel, which a caller walking the joints in order
    // keeps as a running sum: first_channel alone is linear in the joints before it.
    std::array<long, 3> position_channels(std::size_t joint, std::size_t first) const;
    std::array<long, 3> rotation_channels(std::size_t joint, std::size_t first) const;
    // Index of the joint named `name`, -1 if none.
    long find_joint(std::string_view name) const;
};

// Parses BVH text. Throws av::Error("NAME:LINE: problem") on anything that cannot be read
// unambiguously; conditions where the file is still usable (the `Frames:` header disagrees
// with the rows, duplicate joint names) go to `warnings` when given, as "NAME:LINE: ..." lines.
// Memory used is bounded by the size of `text`, never by a number the file claims.
Bvh parse_bvh(std::string_view text, const std::string& name_for_errors,
              std::vector<std::string>* warnings = nullptr);
// parse_bvh with the motion stored as floats, one vector per channel (columns[c][frame]), as
// the engine's Track holds it, instead of in b.values (left empty): a long file's values are
// never held as doubles. Each value is the float nearest to the double parse_bvh reads; the
// same errors and warnings.
Bvh parse_bvh_columns(std::vector<std::vector<float>>& columns, std::string_view text,
                      const std::string& name_for_errors, std::vector<std::string>* warnings = nullptr);
// The same, and per channel the most digits after the point that a value of it printed
// (decimals[c]; "12.5" 1, "7" 0, "1e-05" 5): the precision the file was written with. With
// threads > 1, the rows of a long file are read in two halves at once (split at a line end;
// the same values, errors and line numbers).
Bvh parse_bvh_columns(std::vector<std::vector<float>>& columns, std::vector<int>& decimals,
                      std::string_view text, const std::string& name_for_errors,
                      std::vector<std::string>* warnings = nullptr, unsigned threads = 1);
// Reads and parses the file; errors name `path`.
Bvh read_bvh(const std::string& path, std::vector<std::string>* warnings = nullptr);

struct BvhFormat {
    // Motion values: -1 prints the shortest text that reads back as exactly the same double
    // (a file read and written unchanged stays as short as its source); 0..17 prints that many
    // decimals, the usual choice for computed motion (6 is what most exporters write).
    int decimals = -1;
};

// BVH text with tab indentation and LF line ends; with the default format,
// parse_bvh(format_bvh(b)) == b exactly. OFFSETs and Frame Time are always printed exactly.
// Throws av::Error if `b` is inconsistent (joint order, channel_count, values size,
// non-finite values, names that cannot be written) or `format.decimals` is out of range.
std::string format_bvh(const Bvh& b, BvhFormat format = {});
// The text of format_bvh up to the motion rows: the hierarchy, "Frames: <frames>" and the
// Frame Time line, for writers that format the rows themselves (block by block, from floats).
// Checks `b` as format_bvh does, except b.values, which is not looked at.
std::string format_bvh_header(const Bvh& b, std::size_t frames);
// Writes format_bvh(b, format) atomically (temporary file, renamed on success).
void write_bvh(const std::string& path, const Bvh& b, BvhFormat format = {});

}  // namespace av
