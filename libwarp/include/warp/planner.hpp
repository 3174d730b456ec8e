#pragma once
// The one planner for every stream (design §4): given the input's partition, a cost per window
// of being repeated or dropped, and a TimeMap, choose the output windows so that the output
// follows the map and has exactly the requested length, taking the stretch where the cost is
// lowest. Equal costs give the paper's uniform replication.
#include <cstddef>
#include <memory>
#include <vector>

#include "warp/partition.hpp"
#include "warp/plan.hpp"
#include "warp/time_map.hpp"

namespace warp {

// How audible a jump is: see PlannerParams::join_cost. An interface held by shared pointer
// (not a std::function) so copies of the parameters share one model and stay cheap.
struct JoinCostModel {
    virtual ~JoinCostModel() = default;
    virtual double cost(std::size_t from, std::size_t to, std::size_t radius) const = 0;
    // out[k] = cost(from, to_first + k, radius) for k < count: the same values. The planner asks
    // for a jump's landings this way, from up to PlannerParams::threads threads at once, so a
    // model used with threads > 1 must allow concurrent calls (the default asks cost()).
    virtual void costs(std::size_t from, std::size_t to_first, std::size_t count, std::size_t radius,
                       double* out) const {
        for (std::size_t k = 0; k < count; ++k) out[k] = cost(from, to_first + k, radius);
    }
    // The cost a fold of this radius leaves audible, used to pick a jump's fold radius. A
    // short fold over a join that matches only in its low partials (several notes at once)
    // is a click, so a model may weigh the high partials here (the default asks cost()).
    virtual double fold_cost(std::size_t from, std::size_t to, std::size_t radius) const {
        return cost(from, to, radius);
    }
};

struct PlannerParams {
    // Windows with cost >= protect_cost are never repeated or dropped (onsets in audio, one-off
    // events such as a turn, a stop or a jump in motion). Edge windows are always protected.
    double protect_cost = 1.0;
    // Largest share of a window's length by which the exact-length correction may move one
    // jump (the rest goes to other jumps, or to a new jump at the cheapest bound).
    double max_residual_share = 0.25;
    // The stream's fundamental period in frames (motion: the detected cycle), 0 = unknown.
    // With it, the exact-length correction lengthens or shortens, one frame at a time, the
    // jump whose distance then stays closest to a whole number of periods, so seams keep their
    // phase (a 33.2-frame cycle: a 34-frame jump is shortened before a 33-frame one).
    double period_frames = 0.0;
    // 0: every output window is one input window and a jump folds with the partition's own
    // radius (the paper's rule; motion). > 0: consecutive input windows are merged into one
    // output segment and every jump folds with this radius, or as much of it as both
    // segments can carry (audio: a long crossfade keeps tones clean).
    std::size_t jump_radius = 0;
    // 0: the offset a protected run forces is blended linearly across the free span up to the
    // next run. > 0: it fades out over about this many input frames, so the output is back on
    // the map soon after a protected run (audio: pitch and timing follow the map closely).
    std::size_t recovery_frames = 0;
    // 0: a free window is repeated or dropped as soon as that brings the output closer to its
    // target (error diffusion). > 0: the jump may come up to this many frames of timing error
    // earlier or later, at the cheapest window in that reach (audio: the join is made where
    // the signal best matches itself; equal costs keep the earliest window).
    std::size_t choice_frames = 0;
    // > choice_frames: where no window within choice_frames costs at most choice_cheap_cost,
    // the jump may move this far instead, to the cheapest window in the wider reach (a chirp's
    // clean joins are sparse; a steady or vibrato tone's are everywhere and keep the short
    // reach, so its timing stays close to the map).
    std::size_t choice_wide_frames = 0;
    double choice_cheap_cost = 0.0;
    // > 0: a drop that is due (dropping the window brings the output closer to its target) at
    // a window costing at most this is made there, not at a cheaper window within the reach:
    // with sub-sample landing such a join is seamless anyway, and the output stays within half
    // a window of the map (a chirp read a millisecond off the map is a frequency off).
    double due_drop_cost = 0.0;
    // With recovery_frames > 0, the offset left before a protected run (or the end) is taken
    // up by moving the jumps just before it. Jumps at windows costing at least this much
    // (noise-like: no lag matches better than another) may move by up to max_residual_share
    // of their length; cheaper (periodic) ones by as few frames as possible, one each when
    // there are enough jumps, so each join stays within a sample of a whole period.
    double free_shift_cost = 0.4;
    // How audible a jump is that ends one output window at input frame `from` and starts the
    // next at input frame `to`, compared over +-radius frames (0 = seamless, 1 = unrelated).
    // When set: the periodic jumps' share of the landing is chosen to keep the total of these
    // costs lowest (each jump may move by up to shift_frames), which also moves every such
    // jump to its best nearby lag; and each jump folds with jump_radius, a half or a quarter
    // of it, whichever has the lowest cost per sqrt(radius) (a join that drifts apart, as in a
    // chirp, gets a short fold; a steady one the longest).
    std::shared_ptr<const JoinCostModel> join_cost;
    // A fold shorter than the longest that fits is taken only where its join costs under this
    // (JoinCostModel::fold_cost): a clean tone or chirp, whose phases drift apart away from the
    // join. Where even a short fold's join is loose (several notes at once), cutting it short
    // switches the unmatched partials abruptly, which is heard as a new attack. 1 or more: any.
    double short_fold_max_cost = 1.0;
    // > 0: where the map asks for at least twice the input's length, a noise-like window (cost
    // >= free_shift_cost) due to be copied back to back is not; the stretch of at least this
    // many frames ending with it is replayed instead,
    // so repeated noise is periodic only at lags this long, never at one short window's length
    // (audio: no buzz at large factors).
    std::size_t noise_repeat_frames = 0;
    std::size_t shift_frames = 24;
    // The join costs of every jump's possible landings (join_cost->costs) are asked on up to
    // this many threads before the exact-length shifts are chosen: the same plan for any count.
    unsigned threads = 1;
    // With join_cost: every jump between periodic windows (cost < free_shift_cost, no
    // protected window in the one it lands on) lands on the sub-sample lag at which its join
    // matches best (the join cost's minimum, parabola through three whole lags), the fraction
    // carried on as the landing window's OutputWindow::offset and the whole part moved into its
    // start; so the phase step of whole-sample jumps is gone (a chirp's joins; audio).
    bool subsample_joins = false;
    // The join cost's minimum is looked for downhill from the planner's lag (with the drift the
    // windows before carry), at most this many frames; where the drift has grown past it, the
    // minimum nearest the planner's own place wins if closer (the drift, a timing error, comes
    // back by a period).
    std::size_t subsample_reach = 64;
    // The output's first window has no fold before it and its last none after: true lets the
    // jumps next to them fold over the whole of such a window instead of half of it (motion: a
    // clip of two cycles shortened to one has one jump between two short edge windows).
    bool whole_edge_folds = false;
    // > 0 (motion: the cycle): a length that is not the input's plus or minus a whole number of
    // these periods makes some jump land off a whole period (a clip of a few cycles has few jumps
    // to share the difference). Where the plan's jumps are too few to share it at an eighth of
    // a period each, up to trim_frames of the difference are cut from the output's ends instead
    // (the first window starts later, the last ends earlier), when that lowers the costliest
    // join (join_cost).
    double trim_period_frames = 0.0;
    std::size_t trim_frames = 0;
    // With recovery_frames > 0: a free span that ends half a window or more off its target
    // drops or repeats whole windows (the cheapest where the output is already off that way)
    // before its jumps are moved, so the joins stay on whole periods (audio).
    bool land_whole_windows = false;
};

// window_cost: one value per input window, 0 = repeat freely, >= protect_cost = never.
// Throws warp::Error when the request cannot be met (no interior window may be repeated or
// dropped but the length must change).
Plan plan_warp(const Partition& input, const std::vector<double>& window_cost, const TimeMap& map,
               double rate, std::size_t output_frames, const PlannerParams& params = {});

}  // namespace warp
