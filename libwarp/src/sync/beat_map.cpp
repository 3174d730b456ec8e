#include "warp/beat_map.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>

namespace warp {

namespace {

double median_spacing(const std::vector<double>& t) {
    std::vector<double> d;
    for (std::size_t k = 1; k < t.size(); ++k) d.push_back(t[k] - t[k - 1]);
    if (d.empty()) return 0.0;
    std::nth_element(d.begin(), d.begin() + static_cast<long>(d.size() / 2), d.end());
    return d[d.size() / 2];
}

std::string pairing_name(int steps, int beats) {
    return steps == 2 ? "2 steps per beat" : beats == 2 ? "1 step per 2 beats" : "1 step per beat";
}

using Pairing = std::pair<int, int>;  // steps, beats

// One step per beat, two steps per beat and one step per two beats, by how far their pace strays
// from base_rate, least first.
std::vector<Pairing> pairings_by_change(const BeatMap& out, double base_rate) {
    std::vector<Pairing> all{{1, 1}, {2, 1}, {1, 2}};
    auto change = [&](const Pairing& p) {
        return std::abs(std::log(p.second * out.beat_seconds / (p.first * out.step_seconds) / base_rate));
    };
    std::stable_sort(all.begin(), all.end(),
                     [&](const Pairing& a, const Pairing& b) { return change(a) < change(b); });
    return all;
}

// Sets the pairing; out.choice says which, its pace and the others' (`why`: why this one).
void set_pairing(BeatMap& out, const Pairing& p, double base_rate, const std::string& why) {
    out.steps = p.first;
    out.beats = p.second;
    out.pace = out.beats * out.beat_seconds / (out.steps * out.step_seconds);
    std::string others;
    for (const Pairing& q : std::vector<Pairing>{{1, 1}, {2, 1}, {1, 2}}) {
        if (q == p) continue;
        char buf[96];
        std::snprintf(buf, sizeof buf, "%s%s x%.2f", others.empty() ? "" : ", ",
                      pairing_name(q.first, q.second).c_str(),
                      q.second * out.beat_seconds / (q.first * out.step_seconds) / base_rate);
        others += buf;
    }
    char buf[400];
    std::snprintf(buf, sizeof buf, "%s (steps every %.3f s, beats every %.3f s): %s, x%.2f (%s)",
                  pairing_name(out.steps, out.beats).c_str(), out.step_seconds, out.beat_seconds, why.c_str(),
                  out.pace / base_rate, others.c_str());
    out.choice = buf;
}

// The footfalls (inside the input) and the beats (inside the output) a chain may anchor, the
// pairing and the pace range, global and at each beat; tries every start.
class ChainSearch {
public:
    ChainSearch(const BeatMap& pairing, const std::vector<double>& steps_in, const std::vector<double>& beats,
                double input_seconds, double output_seconds, double lo, double hi, std::vector<double> lo_at,
                std::vector<double> hi_at)
        : pairing_(pairing),
          steps_in_(steps_in),
          beats_(beats),
          input_seconds_(input_seconds),
          output_seconds_(output_seconds),
          lo_(lo),
          hi_(hi),
          lo_at_(std::move(lo_at)),
          hi_at_(std::move(hi_at)) {}

    bool in_range(double r) const { return r >= lo_ * (1 - 1e-9) && r <= hi_ * (1 + 1e-9); }
    // Within the range at beat j: the local tempo's pace may stray as far as the nominal one.
    bool in_range_at(double r, std::size_t j) const {
        return r >= lo_at_[j] * (1 - 1e-9) && r <= hi_at_[j] * (1 + 1e-9);
    }

    // Every start (one of the first max_lead_steps footfalls on any beat the head's pace
    // allows, or on a beat the pairing's pace brings it within a period of) is tried; the
    // chain that anchors the most footfalls wins, then the one whose pace strays least.
    void run(std::size_t max_lead_steps) {
        const double period = pairing_.beats * pairing_.beat_seconds;
        for (std::size_t i0 = 0; i0 < std::min(max_lead_steps, steps_in_.size()); ++i0)
            for (std::size_t j0 = 0; j0 < beats_.size(); ++j0) {
                const double early = beats_[j0] - pairing_.pace * steps_in_[i0];
                if (in_range_at(beats_[j0] / steps_in_[i0], j0) ||
                    (early <= period && -early <= 0.5 * period))
                    try_start(i0, j0);
            }
    }

    std::vector<TimePoint> anchors;  // the best chain (empty: none fits)
    TimePoint lead;                  // where the map starts: (0, 0), or a cut or a hold
    double end = 0.0;                // where it sends the input's end
    std::vector<TimePoint> tail;     // after the last anchor: a hold or a cut before the end

private:
    // The map's start for a first anchor: (0, 0) where a rate within the range reaches it;
    // else the input before it cut (the footfall comes too late for the beat) or its first
    // instant held (too early), least, then the range's edge rate up to the anchor, so that the
    // footfalls before it keep the pace instead of the whole lead-in bending to reach it.
    // Input time -1: no start there.
    TimePoint lead_of(const TimePoint& a, std::size_t j) const {
        const double r = a.output_seconds / a.input_seconds, lo = lo_at_[j], hi = hi_at_[j];
        if (in_range_at(r, j)) return {0.0, 0.0};
        if (r < lo) {
            // A cut must leave the footfall the approach the input gave it (up to half a
            // step), or the footfall would start the output with no descent to be seen by.
            if (a.output_seconds < std::min(a.input_seconds, 0.5 * pairing_.step_seconds)) return {-1.0, 0.0};
            return {a.input_seconds - a.output_seconds / lo, 0.0};
        }
        return {0.0, a.output_seconds - hi * a.input_seconds};
    }

    void try_start(std::size_t i0, std::size_t j0) {
        std::vector<TimePoint> chain{{steps_in_[i0], beats_[j0]}};
        std::vector<std::size_t> beat_of{j0};  // each anchor's beat
        const TimePoint start = lead_of(chain.front(), j0);
        if (start.input_seconds < 0) return;
        // One pair that asks too much (a footfall early or late, a beat missed) is passed over:
        // the chain goes on from the next pair if that one fits.
        const std::size_t s = pairing_.steps, b = pairing_.beats;
        for (std::size_t i = i0 + s, j = j0 + b; i < steps_in_.size() && j < beats_.size();) {
            const TimePoint p = chain.back();
            bool linked = false;
            for (std::size_t skip = 0; skip <= 1 && !linked; ++skip) {
                const std::size_t ii = i + skip * s, jj = j + skip * b;
                if (ii >= steps_in_.size() || jj >= beats_.size()) break;
                const double r = (beats_[jj] - p.output_seconds) / (steps_in_[ii] - p.input_seconds);
                if (!in_range_at(r, jj) && !in_range_at(r, beat_of.back())) continue;
                chain.push_back({steps_in_[ii], beats_[jj]});
                beat_of.push_back(jj);
                i = ii + s;
                j = jj + b;
                linked = true;
            }
            if (!linked) break;
        }
        double e = 0.0;
        std::vector<TimePoint> tail;
        if (!chain_end(chain, beat_of, e, tail)) return;
        const double dev = pace_deviation(chain, start, e);
        const bool better =
            chain.size() > anchors.size() || (chain.size() == anchors.size() && dev < best_dev_);
        if (better) {
            anchors = chain;
            lead = start;
            this->tail = tail;
            best_dev_ = dev;
            end = e;
        }
    }

    // From the last anchor a to the pinned end: a rate within the range, or where that leaves
    // the end too late or too early, the input slowed from the range's edge rate to a stop at
    // the end, or run at the edge rate and its end cut (within a frame's time of output), as
    // at the lead, when that holds back or cuts no more than half a step:
    // the last footfalls stay on their beats instead of the chain ending a step or two early.
    // false when neither fits; tail: the points after a (empty for a plain tail).
    bool tail_to_end(const TimePoint& a, std::size_t j, std::vector<TimePoint>& tail) const {
        tail.clear();
        const double din = input_seconds_ - a.input_seconds, dout = output_seconds_ - a.output_seconds;
        const std::size_t last = beats_.size() - 1;
        if (in_range_at(dout / din, j) || in_range_at(dout / din, last)) return true;
        const double lo = std::min(lo_at_[j], lo_at_[last]), hi = std::max(hi_at_[j], hi_at_[last]);
        const double half_step = 0.5 * pairing_.step_seconds, instant = std::min(1e-3, 0.01 * din);
        if (dout / din > hi && dout - hi * din <= half_step && din > 2 * instant) {
            // Slowed to a stop, not held: the input's speed eases from the range's edge to zero
            // at the end, u = din (1 - (1 - t/dout)^e) with e = rate / edge, so the walk does
            // not freeze in mid-stride (a jump as large as its velocity). e is bounded so that
            // every piece keeps some input time.
            const double e = std::min(4.0, dout / din / hi);
            const int pieces = 8;
            for (int k = 1; k < pieces; ++k) {
                const double t = static_cast<double>(k) / pieces;
                tail.push_back(
                    {a.input_seconds + din * (1.0 - std::pow(1.0 - t, e)), a.output_seconds + t * dout});
            }
            return true;
        }
        if (dout / din < lo && din - dout / lo <= half_step && dout > 2 * instant) {
            tail.push_back({a.input_seconds + (dout - instant) / lo, output_seconds_ - instant});
            return true;
        }
        return false;
    }

    // Where the chain sends the input's end (e); false when it cannot meet the pinned end.
    bool chain_end(std::vector<TimePoint>& chain, std::vector<std::size_t>& beat_of, double& e,
                   std::vector<TimePoint>& tail) const {
        tail.clear();
        if (output_seconds_ > 0) {
            // The tail to the pinned end must keep within the range too (that of the tempo where
            // it starts or where the soundtrack ends), or be mended as the lead is.
            while (chain.size() > 1 && !tail_to_end(chain.back(), beat_of.back(), tail)) {
                chain.pop_back();
                beat_of.pop_back();
            }
            if (!tail_to_end(chain.back(), beat_of.back(), tail)) return false;
            e = output_seconds_;
            return true;
        }
        const std::size_t k = chain.size();
        const double last_rate = k > 1 ? (chain[k - 1].output_seconds - chain[k - 2].output_seconds) /
                                             (chain[k - 1].input_seconds - chain[k - 2].input_seconds)
                                       : pairing_.pace;
        e = chain.back().output_seconds + last_rate * (input_seconds_ - chain.back().input_seconds);
        return true;
    }

    // The largest |log| of a piece's rate over the pace, from the lead to the tail to (input
    // end, e).
    double pace_deviation(const std::vector<TimePoint>& chain, const TimePoint& start, double e) const {
        double dev = 0.0;
        TimePoint prev = start;
        for (const TimePoint& p : chain) {
            dev = std::max(dev, std::abs(std::log((p.output_seconds - prev.output_seconds) /
                                                  (p.input_seconds - prev.input_seconds) / pairing_.pace)));
            prev = p;
        }
        return std::max(dev, std::abs(std::log((e - prev.output_seconds) /
                                               (input_seconds_ - prev.input_seconds) / pairing_.pace)));
    }

    const BeatMap& pairing_;
    const std::vector<double>& steps_in_;
    const std::vector<double>& beats_;
    double input_seconds_, output_seconds_, lo_, hi_;
    std::vector<double> lo_at_, hi_at_;
    double best_dev_ = std::numeric_limits<double>::infinity();
};

// The median of the (up to four) beat intervals around beat j: the local tempo's beat.
double local_spacing(const std::vector<double>& beats, std::size_t j) {
    std::vector<double> d;
    for (std::size_t k = j > 1 ? j - 1 : 1; k <= j + 2 && k < beats.size(); ++k)
        d.push_back(beats[k] - beats[k - 1]);
    std::sort(d.begin(), d.end());
    return d.empty() ? 0.0 : 0.5 * (d[(d.size() - 1) / 2] + d[d.size() / 2]);
}

std::vector<double> inside(const std::vector<double>& times, double end) {
    std::vector<double> kept;
    for (double t : times)
        if (t > 0 && t < end) kept.push_back(t);
    return kept;
}

// Places out's pairing: the best chain of footfalls on beats within the pace range; false (and
// out.why) when there is none.
bool place_pairing(BeatMap& out, const std::vector<double>& steps_in, const std::vector<double>& beats,
                   double input_seconds, double output_seconds, double base_rate,
                   const BeatMapParams& params) {
    // Local rates near the pairing's pace or near the base rate (the motion as it is), within
    // the largest change allowed.
    const double lo = std::max(base_rate / params.max_pace, std::min(out.pace, base_rate) / params.max_local),
                 hi = std::min(base_rate * params.max_pace, std::max(out.pace, base_rate) * params.max_local);
    std::vector<double> lo_at(beats.size()), hi_at(beats.size());
    for (std::size_t j = 0; j < beats.size(); ++j) {
        const double local = out.beats * local_spacing(beats, j) / (out.steps * out.step_seconds);
        lo_at[j] = std::min(
            lo, std::max(base_rate / params.max_pace, std::min(local, base_rate) / params.max_local));
        hi_at[j] = std::max(
            hi, std::min(base_rate * params.max_pace, std::max(local, base_rate) * params.max_local));
    }
    ChainSearch search(out, steps_in, beats, input_seconds, output_seconds, lo, hi, lo_at, hi_at);
    char buf[768];
    if (!search.in_range(out.pace)) {
        std::snprintf(buf, sizeof buf,
                      "steps every %.3f s against beats every %.3f s would change the pace by x%.2f, "
                      "beyond the x%.2f allowed either way: give music nearer the walk's cadence",
                      out.step_seconds, out.beat_seconds, out.pace / base_rate, params.max_pace);
        out.why = buf;
        return false;
    }
    search.run(params.max_lead_steps);
    if (search.anchors.empty()) {
        std::snprintf(buf, sizeof buf,
                      output_seconds > 0
                          ? "%s, but no chain of footfalls on beats keeps every local pace within "
                            "x%.2f..x%.2f and meets the soundtrack's start and end (its tempo changes too "
                            "much there): give a steadier excerpt"
                          : "%s, but no beat near the first footfalls keeps the pace within x%.2f..x%.2f "
                            "(the tempo changes too much at the start): give a steadier excerpt",
                      out.choice.c_str(), lo / base_rate, hi / base_rate);
        out.why = buf;
        return false;
    }
    out.anchors = search.anchors;
    std::vector<TimePoint> points{search.lead};
    points.insert(points.end(), search.anchors.begin(), search.anchors.end());
    points.insert(points.end(), search.tail.begin(), search.tail.end());
    out.map = TimeMap::from_points_with_lead(points, input_seconds, search.end);
    out.placed = true;
    return true;
}

// Where one foot's step (its footfall to the other's) and the other's differ by more than the
// local pace range spans (max_local either way), a footfall on every beat would change the pace
// beyond it within each cycle, so one foot's footfalls stay off the beats: what to tell the user.
std::string uneven_steps(const std::vector<double>& steps_in, double max_local) {
    std::vector<double> odd, even;
    for (std::size_t k = 1; k < steps_in.size(); ++k)
        (k % 2 ? odd : even).push_back(steps_in[k] - steps_in[k - 1]);
    if (odd.empty() || even.empty()) return "";
    auto median = [](std::vector<double> v) {
        std::sort(v.begin(), v.end());
        return 0.5 * (v[(v.size() - 1) / 2] + v[v.size() / 2]);
    };
    const double a = median(odd), b = median(even);
    if (std::max(a, b) <= max_local * max_local * std::min(a, b)) return "";
    char buf[320];
    std::snprintf(buf, sizeof buf,
                  "the feet's steps are uneven (%.3f s and %.3f s, beyond the x%.2f pace range either way): "
                  "only one foot's footfalls can land on the beats; give a capture of an even walk",
                  std::min(a, b), std::max(a, b), max_local);
    return buf;
}

}  // namespace

BeatMap plan_beat_map(const std::vector<double>& footfalls, const std::vector<double>& beat_times,
                      double input_seconds, double output_seconds, double base_rate,
                      const BeatMapParams& params) {
    BeatMap out;
    const double fit_end = output_seconds > 0 ? output_seconds : base_rate * input_seconds;
    out.map = TimeMap::from_durations(input_seconds, fit_end);
    const std::vector<double> steps_in = inside(footfalls, input_seconds);
    const std::vector<double> beats = inside(beat_times, fit_end);
    if (steps_in.size() < 2) {
        out.why =
            "the motion has fewer than two footfalls (its feet must come down at least twice: is it a walk?)";
        return out;
    }
    if (beats.size() < 2) {
        out.why =
            "the soundtrack has fewer than two beats where the motion plays (give music with a steady beat)";
        return out;
    }
    out.step_seconds = median_spacing(steps_in);
    out.beat_seconds = median_spacing(beats);
    // The pairing that needs least change of pace, or where its chain cannot start (a pace near
    // the edge between two pairings), the next that places them, if it needs little more change
    // (else whole cycles, not a far pace, should make up the difference).
    const std::vector<Pairing> order = pairings_by_change(out, base_rate);
    // A pairing whose chain anchors under half the footfalls (it meets the ends only by giving
    // up the rest) yields to the next that anchors more, within the same change.
    auto covered = [&](const BeatMap& m) {
        return static_cast<double>(m.anchors.size() * static_cast<std::size_t>(m.steps)) /
               static_cast<double>(steps_in.size());
    };
    BeatMap first, partial;
    for (std::size_t k = 0; k < order.size(); ++k) {
        BeatMap trial = out;
        set_pairing(trial, order[k], base_rate,
                    k == 0 ? "the least change of pace"
                           : "the least change that places them (" +
                                 pairing_name(order[0].first, order[0].second) +
                                 (first.placed ? " anchors under half of them)" : " does not)"));
        if (k > 0 && std::abs(std::log(trial.pace / base_rate)) >
                         std::abs(std::log(first.pace / base_rate)) + std::log(params.max_local))
            break;
        if (place_pairing(trial, steps_in, beats, input_seconds, output_seconds, base_rate, params)) {
            if (trial.steps == 1) trial.uneven = uneven_steps(steps_in, params.max_local);
            if (covered(trial) >= 0.5) return trial;
            if (!partial.placed || covered(trial) > covered(partial)) partial = trial;
        }
        if (k == 0) first = trial;
    }
    return partial.placed ? partial : first;
}

double mean_offset_to_beats(const std::vector<double>& times, const std::vector<double>& beat_times,
                            bool subdivide) {
    std::vector<double> grid = beat_times;
    if (subdivide)
        for (std::size_t k = 1; k < beat_times.size(); ++k)
            grid.push_back(0.5 * (beat_times[k - 1] + beat_times[k]));
    std::sort(grid.begin(), grid.end());
    if (grid.size() < 2) return std::numeric_limits<double>::quiet_NaN();
    const double half = 0.5 * median_spacing(grid);
    double sum = 0.0;
    std::size_t n = 0;
    for (double t : times) {
        if (t < grid.front() - half || t > grid.back() + half) continue;
        const auto it = std::lower_bound(grid.begin(), grid.end(), t);
        double d = std::numeric_limits<double>::infinity();
        if (it != grid.end()) d = *it - t;
        if (it != grid.begin()) d = std::min(d, t - *(it - 1));
        sum += d;
        ++n;
    }
    return n ? sum / static_cast<double>(n) : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace warp
