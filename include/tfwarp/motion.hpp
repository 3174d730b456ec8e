#pragma once
// Motion: a BVH skeleton (or CSV curves) and its channels, the stretch and loop that
// `tfwarp stretch` and `tfwarp loop` run on it. A motion read, stretched and written here gives
// the same file, byte for byte, as the command.
#include <array>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "tfwarp/audio.hpp"
#include "tfwarp/export.hpp"

namespace tfwarp {

// One BVH joint: channels name its columns in file order ("Xposition" .. "Zrotation"; degrees
// for rotations, applied in that order).
struct Joint {
    std::string name;
    int parent = -1;  // index into joints(), -1 for the root
    std::array<double, 3> offset{};
    std::vector<std::string> channels;
    bool has_end_site = false;
    std::array<double, 3> end_offset{};
};

class TFWARP_API Motion {
public:
    Motion();
    // BVH or CSV by extension. Throws FileError "path:line: problem".
    static Motion read(const std::string& path);
    // A skeleton made by a program (an armature): channels[c][frame] for the joints' channels in
    // order, `rate` frames per second.
    static Motion from_joints(std::vector<Joint> joints, double rate,
                              std::vector<std::vector<float>> channels);
    Motion(const Motion&);
    Motion& operator=(const Motion&);
    Motion(Motion&&) noexcept;
    Motion& operator=(Motion&&) noexcept;
    ~Motion();

    // Written atomically in the motion's own format (BVH, or CSV for curves read from a CSV),
    // BVH values at the precision of the file it was read from. Throws FileError.
    void write(const std::string& path, unsigned threads = 1) const;

    bool is_bvh() const;
    double rate() const;  // frames per second
    std::size_t frames() const;
    std::size_t channel_count() const;
    std::vector<Joint> joints() const;                        // empty for CSV curves
    std::vector<std::string> channel_names() const;           // "Joint.Xrotation" or the CSV's column names
    const std::vector<std::vector<float>>& channels() const;  // channels[c][frame]
    // New values for every channel (the same count, any number of frames > 0).
    void set_channels(std::vector<std::vector<float>> channels);

    struct Impl;
    explicit Motion(std::unique_ptr<Impl> impl);
    const Impl& impl() const { return *impl_; }

private:
    std::unique_ptr<Impl> impl_;
};

enum class RootMode { Travel, InPlace };    // root travel kept, or removed (the turns kept)
enum class FeetMode { Lock, Free };         // planted feet held by leg IK, or left as warped
enum class MotionMethod { Lct, Resample };  // whole cycles repeated or dropped, or plain resampling

struct MotionOptions {
    RootMode root = RootMode::Travel;
    FeetMode feet = FeetMode::Lock;
    MotionMethod method = MotionMethod::Lct;
    std::size_t window = 0;  // > 0: cycle length in frames (4 .. frames) instead of the detected one
    unsigned threads = 1;    // the same output for any count
};

// Any ratio: whole cycles dropped down to one, below one cycle the steadiest run of frames,
// whole cycles repeated to lengthen; only an output of more than 2^31 values (frames x
// channels) is refused. Throws Error as `tfwarp stretch` reports it.
TFWARP_API Motion stretch_motion(const Motion& input, const StretchTarget& target,
                                 const MotionOptions& options = {});
// `cycles` whole cycles whose last frame flows into the first. Throws Error when no cycle is
// found and no window given.
TFWARP_API Motion loop_motion(const Motion& input, std::size_t cycles, const MotionOptions& options = {});

}  // namespace tfwarp
