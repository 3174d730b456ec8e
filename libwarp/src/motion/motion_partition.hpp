#pragma once
// Phase-matched windows for motion (design §4, the motion counterpart of the audio path's
// pitch-synchronous partition): a window repeats (or drops) without a seam only when its end
// looks like its start, over the span the fold mixes, i.e. when its length is one cycle there.
// Bounds at multiples of a 33.2-frame cycle make every fifth window 34 frames, 0.8 frame off;
// a walk's cadence also wanders. So every bound is placed where the pose is most like itself
// one window later, with window lengths searched around the nominal cycle. The first bound need not be frame
// 0: the edge windows (never repeated) take whatever is left at both ends, so a clip of two cycles still has
// a whole interior cycle to repeat.
#include <algorithm>
#include <cstddef>
#include <limits>
#include <mutex>
#include <vector>

#include "warp/partition.hpp"
#include "warp/planner.hpp"
#include "warp/track.hpp"

namespace warp {

// The curves of a pose, each divided by its scale, for comparing frames with each other.
class PoseDistance {
public:
    PoseDistance() = default;
    // scale: one per channel of `curves` (only `channels` are read); > 0. threads: the copy and
    // the whole-clip queries (mismatches, squared_mismatch_at_lags) share their frames or pairs
    // out over up to this many threads; each value is summed as on one, so the same values.
    PoseDistance(const Track& curves, const std::vector<std::size_t>& channels,
                 const std::vector<double>& scale, unsigned threads = 1);

    std::size_t frames() const { return frames_; }
    // RMS (over channels and i in [-radius, radius)) of the difference between frame b + i and
    // frame a + i, over the i for which both exist; infinity when none does.
    double mismatch(std::size_t a, std::size_t b, std::size_t radius) const;
    // out[k] = mismatch(a, b_first + k, radius) for k < count: the same values (each sum runs
    // in mismatch's order), several landings side by side, since one sum waits on each addition.
    void mismatch_at_landings(double* out, std::size_t a, std::size_t b_first, std::size_t count,
                              std::size_t radius) const;
    // mismatch(a[k], b[k], radius) for every k (a and b of one size): the same values.
    std::vector<double> mismatches(const std::vector<std::size_t>& a, const std::vector<std::size_t>& b,
                                   std::size_t radius) const;
    // mismatch(a, a + lag, radius) squared for every a (size frames()), where the whole span
    // exists (radius <= a, a + lag + radius <= frames()); infinity elsewhere.
    std::vector<double> squared_mismatch_at_lag(std::size_t lag, std::size_t radius) const;
    // squared_mismatch_at_lag(lag_first + k, radius) for k < count, in one pass over the curves
    // (the same values).
    std::vector<std::vector<double>> squared_mismatch_at_lags(std::size_t lag_first, std::size_t count,
                                                              std::size_t radius) const;

private:
    std::vector<double> mismatches_in(const std::vector<std::size_t>& a, const std::vector<std::size_t>& b,
                                      std::size_t first, std::size_t last, std::size_t radius) const;

    std::vector<std::vector<float>> x_;  // scaled curves
    std::size_t frames_ = 0;
    unsigned threads_ = 1;
};

// The join cost the planner uses for motion: how unlike the frames around `to` are to those
// around `from` (PoseDistance::mismatch over the partition's fold radius; the radius the
// planner passes is 0 for motion, whose jumps fold with the partition's own radii).
// On a continued clip (MotionAnalysis::continued) a jump may only land on the clip's frames
// [first, last): a landing that would play the continuation costs infinity.
// The planner asks for the landings of one jump one after another, the latest first (a jump's
// shifts, warp/planner.hpp): a landing that is not at hand is computed with the kLandings - 1
// before it (PoseDistance::mismatch_at_landings, the same values, for about the price of one),
// kept for the next calls. Calls from several threads are serialised; costs() (a run of
// landings in lanes, nothing kept) needs no lock.
class PoseJoinCost : public JoinCostModel {
public:
    PoseJoinCost(PoseDistance distance, std::size_t radius, std::size_t first = 0,
                 std::size_t last = std::numeric_limits<std::size_t>::max())
        : distance_(std::move(distance)), radius_(radius), first_(first), last_(last) {}
    double cost(std::size_t from, std::size_t to, std::size_t radius) const override;
    void costs(std::size_t from, std::size_t to_first, std::size_t count, std::size_t radius,
               double* out) const override;

    static constexpr std::size_t kLandings = 8;

private:
    // A landing a continued clip does not allow (it would play the continuation): infinity.
    bool barred(std::size_t from, std::size_t to) const { return to < first_ || from > last_; }
    // A block of kLandings landings holding `to` has the whole span on both sides of each
    // (else `to` goes one by one); its start, from `wanted`, moved back to the last that fits.
    bool in_lanes(std::size_t to) const {
        const std::size_t n = distance_.frames();
        return n >= 2 * radius_ + kLandings && to >= radius_ && to + radius_ <= n;
    }
    std::size_t block_start(std::size_t wanted) const {
        return std::min(distance_.frames() - radius_ - (kLandings - 1), wanted);
    }

    PoseDistance distance_;
    std::size_t radius_;
    std::size_t first_, last_;
    // Landings [known_to_, known_to_ + known_count_) of a jump from known_from_.
    mutable std::mutex known_mutex_;
    mutable std::size_t known_from_ = 0, known_to_ = 0, known_count_ = 0;
    mutable double known_[kLandings] = {};
};

struct PhaseMatchParams {
    std::size_t radius = 16;        // compared span each side of a bound = the fold radius
    double search_fraction = 0.06;  // window lengths within this share of the cycle (>= 1 frame) of it
    // Frames at each end of the curves that are not the clip but its continuation by one cycle
    // (warp/motion_warp.hpp: a clip too short for a cycle and its folds), there for the folds
    // to read: no bound lies in them, each edge window keeps at least one frame of the clip.
    std::size_t continued = 0;
};

struct PhaseMatchedPartition {
    Partition partition;
    // Per window: PoseDistance::mismatch between its two bounds (the seam a repeat or a drop of
    // it makes); infinity for the edge windows.
    std::vector<double> seam_mismatch;
};

// Interior windows of lengths round(cycle) +- the search between two edge windows of at least
// `radius` frames each, their bounds chosen by dynamic programming: the chain maximises the
// sum over its windows of (threshold^2 - seam^2), threshold twice the clip's typical best seam,
// so clean cycles are all kept and a start-up or stop at the ends goes to the edge windows. The radius
// shrinks (to no less than 2) when the clip cannot otherwise hold one interior window; with none at all, one
// window [0, n). Interior radii are min(radius, half of each neighbour); the first and last interior bounds
// may fold over the whole edge window.
PhaseMatchedPartition phase_matched_partition(const PoseDistance& distance, double cycle_frames,
                                              const PhaseMatchParams& params = {});

}  // namespace warp
