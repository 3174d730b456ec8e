#include "warp/dtw.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <string>

#include "warp/error.hpp"

namespace warp {

namespace {

// What a clean match (the same words, other noise and EQ) typically scores as contrast; an
// unrelated pair of recordings scores well under half of it. Measured in bench/align.py.
constexpr double kCleanContrast = 0.55;

struct Step {
    int dub = 1, guide = 1;
    bool pause_only = false;  // taken only while the dub is silent
};
constexpr int kMaxStep = 4;  // frames a step moves on either side in speech
// In a pause of the dub there is no pitch or timbre for a steep rate to damage (silence is
// repeated or dropped), and two takes' pauses differ far more than their words: there the
// path may move up to kPauseStep guide frames per dub frame, or the reverse.
constexpr int kPauseStep = 8;
// Each pause step also costs this many typical frame distances of its row: a real pause is
// crossed in a few steps, while a path that merely wanders through a quiet stretch (where
// every guide frame fits about as well) pays for every turn.
constexpr double kPauseStepCost = 2.0;

std::vector<Step> make_steps(double max_rate) {
    std::vector<Step> steps;
    for (int a = 1; a <= kMaxStep; ++a)
        for (int b = 1; b <= kMaxStep; ++b) {
            if (std::gcd(a, b) != 1) continue;
            const double slope = static_cast<double>(b) / a;
            if (slope > max_rate * (1 + 1e-9) || slope < (1 - 1e-9) / max_rate) continue;
            steps.push_back({a, b});
        }
    for (int k = 2; k <= kPauseStep; ++k) {
        if (k <= max_rate * (1 + 1e-9) && k <= kMaxStep) continue;
        steps.push_back({1, k, true});
        steps.push_back({k, 1, true});
    }
    return steps;
}

// The band: for every dub frame i, the guide frames [lo[i], hi[i]] and where row i starts in
// the flat cell arrays.
struct Band {
    std::vector<std::size_t> lo, hi, base;
    std::size_t cells = 0;

    bool contains(std::size_t i, std::size_t j) const { return j >= lo[i] && j <= hi[i]; }
    std::size_t at(std::size_t i, std::size_t j) const { return base[i] + (j - lo[i]); }
};

Band make_band(std::size_t m, std::size_t n, double half_width) {
    Band band;
    band.lo.resize(m);
    band.hi.resize(m);
    band.base.resize(m);
    const double slope = static_cast<double>(n - 1) / static_cast<double>(m - 1);
    for (std::size_t i = 0; i < m; ++i) {
        const double c = static_cast<double>(i) * slope;
        band.lo[i] = static_cast<std::size_t>(std::max(0.0, std::floor(c - half_width)));
        band.hi[i] =
            static_cast<std::size_t>(std::min(static_cast<double>(n - 1), std::ceil(c + half_width)));
        band.base[i] = band.cells;
        band.cells += band.hi[i] - band.lo[i] + 1;
    }
    return band;
}

float frame_distance(const float* a, const float* b, std::size_t dims) {
    float s = 0.0f;
    for (std::size_t d = 0; d < dims; ++d) {
        const float x = a[d] - b[d];
        s += x * x;
    }
    return std::sqrt(s);
}

std::string seconds_text(double s) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3f", s);
    return buf;
}

// Moving average of g over [s, e] with the curve continued by odd reflection about both end
// points: the ends stay where they are and every increment stays within the bounds the
// original increments had.
void smooth_span(std::vector<double>& out, const std::vector<double>& g, std::size_t s, std::size_t e,
                 std::size_t half) {
    half = std::min(half, e - s);
    if (half == 0) {
        for (std::size_t i = s; i <= e; ++i) out[i] = g[i];
        return;
    }
    auto value = [&](long k) {
        const long ls = static_cast<long>(s), le = static_cast<long>(e);
        if (k < ls) return 2.0 * g[s] - g[static_cast<std::size_t>(2 * ls - k)];
        if (k > le) return 2.0 * g[e] - g[static_cast<std::size_t>(2 * le - k)];
        return g[static_cast<std::size_t>(k)];
    };
    const double inv = 1.0 / static_cast<double>(2 * half + 1);
    for (std::size_t i = s; i <= e; ++i) {
        double acc = 0.0;
        for (long k = -static_cast<long>(half); k <= static_cast<long>(half); ++k)
            acc += value(static_cast<long>(i) + k);
        out[i] = acc * inv;
    }
    out[s] = g[s];
    out[e] = g[e];
}

double median_of(std::vector<float>& v) {
    if (v.empty()) return 0.0;
    auto mid = v.begin() + static_cast<long>(v.size() / 2);
    std::nth_element(v.begin(), mid, v.end());
    return *mid;
}

void check_inputs(const FeatureFrames& guide, const FeatureFrames& dub, double guide_seconds,
                  double dub_seconds, const DtwParams& params) {
    if (guide.frames() < 2 || !(guide_seconds > 0)) throw Error("the guide is empty");
    if (dub.frames() < 2 || !(dub_seconds > 0)) throw Error("the dub is empty");
    if (guide.dims != dub.dims) throw Error("the guide's and the dub's features differ in size");
    if (!(params.max_rate > 1.0) || !std::isfinite(params.max_rate))
        throw Error("the rate limit must be a number > 1");
    if (!(params.max_shift_seconds > 0) || !std::isfinite(params.max_shift_seconds))
        throw Error("the maximum shift must be a positive number of seconds");
    const double ratio = guide_seconds / dub_seconds;
    if (ratio > params.max_rate || ratio < 1.0 / params.max_rate)
        throw Error("the guide (" + seconds_text(guide_seconds) + " s) and the dub (" +
                    seconds_text(dub_seconds) + " s) differ in length by more than the rate limit " +
                    seconds_text(params.max_rate) + " allows");
}

// 1 for every dub frame inside a protected region (the regions checked for sense first).
std::vector<std::uint8_t> locked_frames(const std::vector<TimeRange>& protect, std::size_t m,
                                        double dub_seconds, double hop_d) {
    std::vector<std::uint8_t> locked(m, 0);
    for (const TimeRange& p : protect) {
        if (!(p.begin_seconds >= 0 && p.end_seconds > p.begin_seconds && p.end_seconds <= dub_seconds + 1e-9))
            throw Error("protected region " + seconds_text(p.begin_seconds) + "-" +
                        seconds_text(p.end_seconds) + " must lie inside the dub (0-" +
                        seconds_text(dub_seconds) + " s) and end after it begins");
        const auto a = static_cast<std::size_t>(std::ceil(p.begin_seconds / hop_d - 1e-9));
        const auto b = std::min(m - 1, static_cast<std::size_t>(std::floor(p.end_seconds / hop_d + 1e-9)));
        for (std::size_t i = a; i <= b; ++i) locked[i] = 1;
    }
    return locked;
}

constexpr double kInf = std::numeric_limits<double>::infinity();

// The shortest quiet run taken for a pause.
std::size_t pause_frames(double hop) { return static_cast<std::size_t>(std::lround(0.08 / hop)); }

// A pause's level is never above the loudest frame less this. A take's pauses hold its noise,
// so in a noisy dub they lie not far under its loudest frame: a ceiling set much lower finds
// no pause there at all, and the path cannot cross the pauses steeply. Continuous speech meets
// its quietest tenth + 6 dB first.
constexpr float kPauseCeilingDb = 12.0f;

// Frames of one take quieter than its pauses' level: a little over its quietest tenth, and
// never above (loudest - kPauseCeilingDb).
std::vector<std::uint8_t> quiet_frames(const FeatureFrames& f, std::size_t min_frames) {
    std::vector<float> v = f.energy_db;
    auto at = v.begin() + static_cast<long>(v.size() / 10);
    std::nth_element(v.begin(), at, v.end());
    const float loud = *std::max_element(f.energy_db.begin(), f.energy_db.end());
    const float level = std::min(*at + 6.0f, loud - kPauseCeilingDb);
    std::vector<std::uint8_t> quiet(f.energy_db.size());
    for (std::size_t k = 0; k < quiet.size(); ++k) quiet[k] = f.energy_db[k] < level;
    // A stop's closure inside a word is as quiet as a pause but short: runs under min_frames
    // are not pauses.
    for (std::size_t k = 0; k < quiet.size();) {
        std::size_t e = k;
        while (e < quiet.size() && quiet[e]) ++e;
        if (e - k < min_frames)
            std::fill(quiet.begin() + static_cast<long>(k), quiet.begin() + static_cast<long>(e), 0);
        k = e + 1;
    }
    return quiet;
}

// The accumulated-cost recursion over the band. The frame distances and accumulated costs
// are kept only for the rows a step can reach back to (kMaxStep + 1 rows, reused in turn):
// the back-track needs only each cell's choice, and the quality measure only each row's
// median distance, kept as the row is made. An hour of dub held 12 bytes a cell in these,
// most of the alignment's memory.
class BandedDtw {
public:
    BandedDtw(const FeatureFrames& guide, const FeatureFrames& dub, const std::vector<std::uint8_t>& locked,
              const std::vector<std::uint8_t>& dub_quiet, const std::vector<std::uint8_t>& guide_quiet,
              const Band& band, const std::vector<Step>& steps)
        : guide_(guide),
          dub_(dub),
          locked_(locked),
          dub_quiet_(dub_quiet),
          guide_quiet_(guide_quiet),
          band_(band),
          steps_(steps),
          m_(dub.frames()),
          n_(guide.frames()) {
        any_locked_ = std::find(locked.begin(), locked.end(), 1) != locked.end();
        for (std::size_t i = 0; i < m_; ++i) widest_ = std::max(widest_, band.hi[i] - band.lo[i] + 1);
        cost_rows_.assign(kRows * widest_, kInf);
        dist_rows_.assign(kRows * widest_, 0.0f);
        typical.assign(m_, 0.0);
        choice.assign(band.cells, 0);
    }

    // Fills every row; returns the cost of the path's end cell (kInf: no path).
    double run() {
        make_row(0);
        cost_at(0, 0) = 2.0 * dist_at(0, 0);
        for (std::size_t i = 1; i < m_; ++i) {
            make_row(i);
            std::fill_n(cost_rows_.begin() + static_cast<long>((i % kRows) * widest_), widest_, kInf);
            for (std::size_t j = std::max<std::size_t>(band_.lo[i], 1); j <= band_.hi[i]; ++j)
                fill_cell(i, j);
        }
        return cost_at(m_ - 1, n_ - 1);
    }

    std::vector<double> typical;       // each row's median distance
    std::vector<std::uint8_t> choice;  // per band cell: the step that reached it

private:
    static constexpr std::size_t kRows = static_cast<std::size_t>(kPauseStep) + 1;

    double& cost_at(std::size_t i, std::size_t j) {
        return cost_rows_[(i % kRows) * widest_ + (j - band_.lo[i])];
    }
    float dist_at(std::size_t i, std::size_t j) const {
        return dist_rows_[(i % kRows) * widest_ + (j - band_.lo[i])];
    }

    void make_row(std::size_t i) {
        float* d = dist_rows_.data() + (i % kRows) * widest_;
        for (std::size_t j = band_.lo[i]; j <= band_.hi[i]; ++j)
            d[j - band_.lo[i]] = frame_distance(dub_.frame(i), guide_.frame(j), dub_.dims);
        row_.assign(d, d + (band_.hi[i] - band_.lo[i] + 1));
        typical[i] = median_of(row_);
    }

    void fill_cell(std::size_t i, std::size_t j) {
        double best = kInf;
        std::uint8_t best_step = 0;
        for (std::size_t s = 0; s < steps_.size(); ++s) {
            const Step st = steps_[s];
            if (static_cast<std::size_t>(st.dub) > i || static_cast<std::size_t>(st.guide) > j) continue;
            const std::size_t pi = i - st.dub, pj = j - st.guide;
            if (!band_.contains(pi, pj)) continue;
            const double from = cost_at(pi, pj);
            if (from == kInf) continue;
            if (any_locked_ && (st.dub != 1 || st.guide != 1) && touches_lock(pi, i)) continue;
            // Dropping dub frames needs a dub pause; holding one may also fill a guide pause
            // (the dub's reverberation tail against the guide's silence).
            if (st.pause_only && !quiet_span(dub_quiet_, pi, i) &&
                (st.dub != 1 || !quiet_span(guide_quiet_, pj, j)))
                continue;
            // Symmetric weighting: a step costs its cells' distances times (a + b) / K,
            // so every complete path carries the same total weight m + n.
            const int K = std::max(st.dub, st.guide);
            const double w = static_cast<double>(st.dub + st.guide) / K;
            double c = from;
            bool inside = true;
            for (int t = 1; t <= K && inside; ++t) {
                const std::size_t ci = pi + static_cast<std::size_t>((st.dub * t + K / 2) / K);
                const std::size_t cj = pj + static_cast<std::size_t>((st.guide * t + K / 2) / K);
                if (!band_.contains(ci, cj))
                    inside = false;
                else
                    c += w * dist_at(ci, cj);
            }
            if (st.pause_only) c += kPauseStepCost * typical[i];
            if (inside && c < best) {
                best = c;
                best_step = static_cast<std::uint8_t>(s);
            }
        }
        cost_at(i, j) = best;
        choice[band_.at(i, j)] = best_step;
    }

    static bool quiet_span(const std::vector<std::uint8_t>& quiet, std::size_t first, std::size_t last) {
        for (std::size_t k = first; k <= last; ++k)
            if (!quiet[k]) return false;
        return true;
    }

    bool touches_lock(std::size_t first, std::size_t last) const {
        for (std::size_t k = first; k <= last; ++k)
            if (locked_[k]) return true;
        return false;
    }

    const FeatureFrames& guide_;
    const FeatureFrames& dub_;
    const std::vector<std::uint8_t>& locked_;
    const std::vector<std::uint8_t>& dub_quiet_;
    const std::vector<std::uint8_t>& guide_quiet_;
    const Band& band_;
    const std::vector<Step>& steps_;
    std::size_t m_, n_;
    bool any_locked_ = false;
    std::size_t widest_ = 0;
    std::vector<double> cost_rows_;
    std::vector<float> dist_rows_, row_;
};

// The path from the end cell back to (0, 0), in forward order.
std::vector<std::pair<std::size_t, std::size_t>> back_track(const Band& band, const std::vector<Step>& steps,
                                                            const std::vector<std::uint8_t>& choice,
                                                            std::size_t m, std::size_t n) {
    std::vector<std::pair<std::size_t, std::size_t>> path{{m - 1, n - 1}};
    while (path.back().first > 0) {
        const auto [i, j] = path.back();
        const Step st = steps[choice[band.at(i, j)]];
        path.push_back({i - st.dub, j - st.guide});
    }
    std::reverse(path.begin(), path.end());
    return path;
}

// The guide position of every dub frame by linear interpolation along each (straight) step.
std::vector<double> guide_positions(const std::vector<std::pair<std::size_t, std::size_t>>& path,
                                    std::size_t m) {
    std::vector<double> g(m, 0.0);
    for (std::size_t p = 1; p < path.size(); ++p) {
        const auto [i0, j0] = path[p - 1];
        const auto [i1, j1] = path[p];
        for (std::size_t i = i0; i <= i1; ++i)
            g[i] = static_cast<double>(j0) +
                   static_cast<double>(j1 - j0) * static_cast<double>(i - i0) / static_cast<double>(i1 - i0);
    }
    return g;
}

// In a pause on both sides the frames carry no timing (noise against silence matches
// anything equally well), so the path there is replaced by the straight line between
// the pause's ends, where speech pins it. A chord of a rate-bounded curve is rate-bounded.
// Returns 1 for every frame of a straightened pause, its two end frames included: the
// smoothing keeps them as they are, so a pause's steep chord is not averaged into the
// word beside it (that would move the word's onset).
struct StraightPauses {
    std::vector<std::uint8_t> kept;                         // per dub frame
    std::vector<std::pair<std::size_t, std::size_t>> runs;  // each chord's end frames
};

StraightPauses straighten_pauses(std::vector<double>& g, const std::vector<std::uint8_t>& quiet_g,
                                 const std::vector<std::uint8_t>& quiet_d,
                                 const std::vector<std::uint8_t>& locked, double hop_d) {
    const std::size_t m = quiet_d.size(), n = quiet_g.size();
    std::vector<std::uint8_t> pause(m, 0);
    StraightPauses out;
    out.kept.assign(m, 0);
    for (std::size_t i = 0; i < m; ++i) {
        const auto j =
            static_cast<std::size_t>(std::clamp<long>(std::lround(g[i]), 0, static_cast<long>(n - 1)));
        pause[i] = quiet_d[i] && quiet_g[j] && !locked[i];
    }
    const auto min_run = static_cast<std::size_t>(std::lround(0.06 / hop_d));
    for (std::size_t i = 0; i < m;) {
        if (!pause[i]) {
            ++i;
            continue;
        }
        std::size_t e = i;
        while (e < m && pause[e]) ++e;
        const std::size_t a = i == 0 ? 0 : i - 1, b = std::min(e, m - 1);
        if (e - i >= min_run && b > a) {
            for (std::size_t k = a + 1; k < b; ++k)
                g[k] = g[a] + (g[b] - g[a]) * static_cast<double>(k - a) / static_cast<double>(b - a);
            std::fill(out.kept.begin() + static_cast<long>(a), out.kept.begin() + static_cast<long>(b) + 1,
                      1);
            out.runs.push_back({a, b});
        }
        i = e;
    }
    return out;
}

// The last frames of a pause's chord before a word, at the rate the word starts with. The
// dub's word starts where its energy leaves the pause, which the quiet frames place only to a
// frame or two (a weak lead-in, a reverberant tail); on a chord at rate 6 a frame of dub is 60
// ms of guide, at the word's own rate about 10. The chord's ends stay where the path put them.
constexpr double kPauseEaseSeconds = 0.06;

void ease_pause_ends(std::vector<double>& g, const std::vector<std::pair<std::size_t, std::size_t>>& runs,
                     double hop_d, double max_rate) {
    const std::size_t m = g.size();
    const auto ease = static_cast<std::size_t>(std::lround(kPauseEaseSeconds / hop_d));
    const auto ahead = std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(0.1 / hop_d)));
    for (const auto& [a, b] : runs) {
        const std::size_t len = std::min(ease, (b - a) / 2);
        if (len == 0 || b + 1 >= m) continue;
        const std::size_t k = std::min(ahead, m - 1 - b);
        const double rate = std::clamp((g[b + k] - g[b]) / static_cast<double>(k), 1.0 / max_rate, max_rate);
        const std::size_t p = b - len;
        const double gp = g[b] - rate * static_cast<double>(len);
        // The chord's first part must still advance (a pause step's rate at the least).
        if (gp - g[a] < static_cast<double>(p - a) / kPauseStep) continue;
        for (std::size_t q = a + 1; q < b; ++q)
            g[q] = q <= p ? g[a] + (gp - g[a]) * static_cast<double>(q - a) / static_cast<double>(p - a)
                          : gp + rate * static_cast<double>(q - p);
    }
}

// The dub frames of every step steeper than the rate limit (a pause step) marked to keep: the
// smoothing must not average a pause's steep rate into the speech beside it.
// Returns the runs of such steps (first and last dub frame of each).
std::vector<std::pair<std::size_t, std::size_t>> keep_pause_steps(
    std::vector<std::uint8_t>& kept, const std::vector<std::pair<std::size_t, std::size_t>>& path,
    double max_rate) {
    std::vector<std::pair<std::size_t, std::size_t>> runs;
    for (std::size_t p = 1; p < path.size(); ++p) {
        const auto a = static_cast<double>(path[p].first - path[p - 1].first);
        const auto b = static_cast<double>(path[p].second - path[p - 1].second);
        if (b > max_rate * a * (1 + 1e-9) || a > max_rate * b * (1 + 1e-9)) {
            for (std::size_t i = path[p - 1].first; i <= path[p].first; ++i) kept[i] = 1;
            if (!runs.empty() && runs.back().second == path[p - 1].first)
                runs.back().second = path[p].first;
            else
                runs.push_back({path[p - 1].first, path[p].first});
        }
    }
    return runs;
}

// g smoothed over each free span between anchors (the ends and the protected regions' edges).
std::vector<double> smooth_free_spans(const std::vector<double>& g, const std::vector<std::uint8_t>& locked,
                                      std::size_t half) {
    const std::size_t m = g.size();
    std::vector<double> f = g;
    std::size_t s = 0;
    while (s < m - 1) {
        if (locked[s] && locked[s + 1]) {
            ++s;
            continue;
        }
        std::size_t e = s + 1;
        while (e < m - 1 && !(locked[e] && locked[e + 1])) ++e;
        smooth_span(f, g, s, e, half);
        s = e;
    }
    return f;
}

double to_confidence(double contrast) { return std::clamp(contrast / kCleanContrast, 0.0, 1.0); }

// Quality: contrast of the matched guide frame against the band's typical frame, over
// frames where either side has sound.
struct MatchQuality {
    std::vector<double> contrast;      // per dub frame
    std::vector<std::uint8_t> speech;  // per dub frame: either side has sound
    double confidence = 0.0;           // over all speech frames
};

MatchQuality match_quality(const FeatureFrames& guide, const FeatureFrames& dub, const Band& band,
                           const std::vector<double>& typical, const std::vector<double>& g,
                           double speech_db) {
    const std::size_t m = dub.frames();
    float loud_d = -1e30f, loud_g = -1e30f;
    for (float e : dub.energy_db) loud_d = std::max(loud_d, e);
    for (float e : guide.energy_db) loud_g = std::max(loud_g, e);
    MatchQuality q;
    q.contrast.assign(m, 0.0);
    q.speech.assign(m, 0);
    for (std::size_t i = 0; i < m; ++i) {
        const auto j = static_cast<std::size_t>(std::clamp<long>(
            std::lround(g[i]), static_cast<long>(band.lo[i]), static_cast<long>(band.hi[i])));
        const float matched = frame_distance(dub.frame(i), guide.frame(j), dub.dims);
        q.contrast[i] = typical[i] > 0 ? 1.0 - matched / typical[i] : 0.0;
        q.speech[i] =
            (dub.energy_db[i] > loud_d - speech_db || guide.energy_db[j] > loud_g - speech_db) ? 1 : 0;
    }
    double sum = 0.0;
    std::size_t count = 0;
    for (std::size_t i = 0; i < m; ++i)
        if (q.speech[i]) {
            sum += q.contrast[i];
            ++count;
        }
    q.confidence = count ? to_confidence(sum / static_cast<double>(count)) : 0.0;
    return q;
}

// The alignment's positions, frame by frame: raw (g) and smoothed (f) guide frames per dub frame.
struct AlignedFrames {
    const std::vector<double>& g;
    const std::vector<double>& f;
    const std::vector<double>& chords;  // f with the pauses' chords not eased
    const std::vector<std::uint8_t>& quiet_d;
    double hop_g, hop_d;
};

// The map's rate over the 100 ms before dub frame i (at least one frame).
double entry_rate(const AlignedFrames& frames, std::size_t i) {
    const auto k =
        std::min(i, std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(0.1 / frames.hop_d))));
    return (frames.chords[i] - frames.chords[i - k]) * frames.hop_g / (static_cast<double>(k) * frames.hop_d);
}

std::vector<AlignmentSegment> quality_segments(const Alignment& out, const AlignedFrames& frames,
                                               const MatchQuality& q, double dub_seconds,
                                               double segment_seconds) {
    const std::size_t m = frames.g.size();
    const double hop_g = frames.hop_g, hop_d = frames.hop_d;
    const double seg = segment_seconds > 0 ? segment_seconds : 1.0;
    const auto segments =
        std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(dub_seconds / seg - 1e-9)));
    std::vector<AlignmentSegment> result;
    for (std::size_t k = 0; k < segments; ++k) {
        AlignmentSegment sg;
        sg.dub_begin = static_cast<double>(k) * seg;
        sg.dub_end = std::min(dub_seconds, static_cast<double>(k + 1) * seg);
        sg.guide_begin = out.map.output_of_input(sg.dub_begin);
        sg.guide_end = out.map.output_of_input(sg.dub_end);
        const auto a = static_cast<std::size_t>(std::ceil(sg.dub_begin / hop_d - 1e-9));
        const auto b = std::min(m - 1, static_cast<std::size_t>(std::floor(sg.dub_end / hop_d + 1e-9)));
        double csum = 0.0, osum = 0.0, resid = 0.0, entry = 0.0;
        std::size_t sp = 0, all = 0;
        for (std::size_t i = a; i <= b; ++i) {
            ++all;
            osum += frames.f[i] * hop_g - static_cast<double>(i) * hop_d;
            resid = std::max(resid, std::abs(frames.g[i] - frames.f[i]) * hop_g);
            if (i > 0 && frames.quiet_d[i - 1] && !frames.quiet_d[i])
                entry = std::max(entry, entry_rate(frames, i));
            if (q.speech[i]) {
                csum += q.contrast[i];
                ++sp;
            }
        }
        sg.speech_fraction = all ? static_cast<double>(sp) / static_cast<double>(all) : 0.0;
        sg.confidence = sp ? to_confidence(csum / static_cast<double>(sp)) : out.confidence;
        sg.offset_ms = all ? 1000.0 * osum / static_cast<double>(all) : 0.0;
        sg.residual_ms = 1000.0 * resid;
        sg.entry_rate = entry;
        result.push_back(sg);
    }
    return result;
}

}  // namespace

Alignment align_features(const FeatureFrames& guide, const FeatureFrames& dub, double guide_seconds,
                         double dub_seconds, const DtwParams& params) {
    check_inputs(guide, dub, guide_seconds, dub_seconds, params);
    const std::size_t n = guide.frames(), m = dub.frames();
    const double hop_g = guide_seconds / static_cast<double>(n - 1);
    const double hop_d = dub_seconds / static_cast<double>(m - 1);
    const std::vector<std::uint8_t> locked = locked_frames(params.protect, m, dub_seconds, hop_d);

    const Band band = make_band(m, n, params.max_shift_seconds / hop_g);
    const std::vector<Step> steps = make_steps(params.max_rate);
    const std::vector<std::uint8_t> quiet_d = quiet_frames(dub, pause_frames(hop_d));
    const std::vector<std::uint8_t> quiet_g = quiet_frames(guide, pause_frames(hop_g));
    BandedDtw dtw(guide, dub, locked, quiet_d, quiet_g, band, steps);
    if (dtw.run() == kInf)
        throw Error(params.protect.empty()
                        ? "no alignment fits within the maximum shift and rate limit"
                        : "no alignment keeps the protected regions at rate 1 within the maximum "
                          "shift and rate limit (widen --max-shift or shorten the regions)");

    const std::vector<std::pair<std::size_t, std::size_t>> path = back_track(band, steps, dtw.choice, m, n);
    std::vector<double> g = guide_positions(path, m);
    StraightPauses pauses = straighten_pauses(g, quiet_g, quiet_d, locked, hop_d);
    std::vector<std::uint8_t>& kept = pauses.kept;
    for (std::size_t i = 0; i < m; ++i) kept[i] |= locked[i];
    // A run of steep steps that ends outside a chord crosses a pause too short in the dub to
    // straighten (the dub frames held against the guide's pause): its end is eased the same way.
    const std::vector<std::uint8_t> in_chord = kept;
    for (const auto& run : keep_pause_steps(kept, path, params.max_rate))
        if (!in_chord[run.second]) pauses.runs.push_back(run);
    const auto half = static_cast<std::size_t>(std::lround(0.5 * params.smooth_seconds / hop_d));
    // How steeply a word is entered is the chord's rate, before its end is eased.
    const std::vector<double> chords = smooth_free_spans(g, kept, half);
    ease_pause_ends(g, pauses.runs, hop_d, params.max_rate);
    const std::vector<double> f = smooth_free_spans(g, kept, half);

    Alignment out;
    std::vector<TimePoint> points(m);
    for (std::size_t i = 0; i < m; ++i) points[i] = {static_cast<double>(i) * hop_d, f[i] * hop_g};
    points.back() = {dub_seconds, guide_seconds};
    out.map = TimeMap::from_points(thin_time_points(points, 2e-4), dub_seconds, guide_seconds);
    out.raw_path.reserve(path.size());
    for (const auto& [i, j] : path)
        out.raw_path.push_back({static_cast<double>(i) * hop_d, static_cast<double>(j) * hop_g});

    const MatchQuality quality = match_quality(guide, dub, band, dtw.typical, g, params.speech_db);
    out.confidence = quality.confidence;
    out.segments = quality_segments(out, AlignedFrames{g, f, chords, quiet_d, hop_g, hop_d}, quality,
                                    dub_seconds, params.segment_seconds);
    return out;
}

std::vector<TimePoint> thin_time_points(const std::vector<TimePoint>& points, double tolerance) {
    if (points.size() <= 2) return points;
    std::vector<TimePoint> out{points.front()};
    std::size_t anchor = 0;
    std::size_t i = 1;
    while (i < points.size() - 1) {
        // Extend the run from `anchor` as long as every point in between stays on the line.
        const std::size_t next = i + 1;
        const TimePoint a = points[anchor], b = points[next];
        bool straight = true;
        for (std::size_t k = anchor + 1; k < next && straight; ++k) {
            const double t =
                (points[k].input_seconds - a.input_seconds) / (b.input_seconds - a.input_seconds);
            const double on_line = a.output_seconds + t * (b.output_seconds - a.output_seconds);
            straight = std::abs(on_line - points[k].output_seconds) <= tolerance;
        }
        if (!straight) {
            out.push_back(points[i]);
            anchor = i;
        }
        ++i;
    }
    out.push_back(points.back());
    return out;
}

}  // namespace warp
