#include "warp/audio_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <optional>
#include <tuple>
#include <utility>
#include <vector>

#include "audio/onset.hpp"
#include "warp/avx2_multiversion.hpp"

namespace warp {

namespace {

// An array of n values left unset, for one written whole right away (a vector would zero-fill
// it first: the section's sample copies are the analysis' largest buffers).
template <class T>
class Scratch {
public:
    explicit Scratch(std::size_t n = 0) : data_(new T[n]), size_(n) {}
    T* data() { return data_.get(); }
    const T* data() const { return data_.get(); }
    std::size_t size() const { return size_; }
    T& operator[](std::size_t i) { return data_[i]; }
    const T& operator[](std::size_t i) const { return data_[i]; }

private:
    std::unique_ptr<T[]> data_;
    std::size_t size_;
};

// The channels' mean, one pass per frame (the same additions in the same order as channel by
// channel), with its float copy for the partition search and the join cost.
WARP_AVX2_MULTIVERSION void mono_mix(Scratch<double>& mono, Scratch<float>& mono_float, const Track& track) {
    const std::size_t n = track.frames(), channels = track.channel_count();
    mono = Scratch<double>(n);
    mono_float = Scratch<float>(n);
    if (channels == 0) return;
    const double g = 1.0 / static_cast<double>(channels);
    const float* c0 = track.channels[0].data();
    if (channels == 2) {
        const float* c1 = track.channels[1].data();
        for (std::size_t i = 0; i < n; ++i) {
            const double v = (static_cast<double>(c0[i]) + c1[i]) * g;
            mono[i] = v;
            mono_float[i] = static_cast<float>(v);
        }
        return;
    }
    for (std::size_t i = 0; i < n; ++i) {
        double v = c0[i];
        for (std::size_t c = 1; c < channels; ++c) v += track.channels[c][i];
        v *= g;
        mono[i] = v;
        mono_float[i] = static_cast<float>(v);
    }
}

// Sum of p[i] * q[i] for i < n in eight independent partial sums of floats, a shape the
// compiler turns into SIMD multiply-adds (the partition search and the join cost are mostly
// this; float keeps 7 digits, far more than a similarity threshold needs).
WARP_AVX2_MULTIVERSION float dot(const float* p, const float* q, std::size_t n) {
    float acc[8] = {0, 0, 0, 0, 0, 0, 0, 0};
    std::size_t i = 0;
    for (; i + 8 <= n; i += 8)
        for (std::size_t k = 0; k < 8; ++k) acc[k] += p[i + k] * q[i + k];
    float s = ((acc[0] + acc[4]) + (acc[1] + acc[5])) + ((acc[2] + acc[6]) + (acc[3] + acc[7]));
    for (; i < n; ++i) s += p[i] * q[i];
    return s;
}

// out[j] = dot(p, q + j, n) for j < 4 in one pass over p: each lag's eight partial sums are
// dot's, added in the same order (the same bits), but p is loaded once for four lags (the
// coarse period scan correlates one window with every lag in turn).
WARP_AVX2_MULTIVERSION void dot4(float* out, const float* p, const float* q, std::size_t n) {
    typedef float V8 __attribute__((vector_size(32)));
    V8 acc[4] = {};
    std::size_t i = 0;
    for (; i + 8 <= n; i += 8) {
        V8 pv, qv;  // unaligned loads
        std::memcpy(&pv, p + i, sizeof pv);
        for (std::size_t j = 0; j < 4; ++j) {
            std::memcpy(&qv, q + j + i, sizeof qv);
            acc[j] += pv * qv;
        }
    }
    for (std::size_t j = 0; j < 4; ++j) {
        const V8& a = acc[j];
        float s = ((a[0] + a[4]) + (a[1] + a[5])) + ((a[2] + a[6]) + (a[3] + a[7]));
        for (std::size_t t = i; t < n; ++t) s += p[t] * q[j + t];
        out[j] = s;
    }
}

// Prefix sums of x^2 in double, so a window's energy is a difference of two of them (written
// once each: no zero fill of the n + 1 values first).
struct PrefixEnergy {
    std::unique_ptr<double[]> sums;
    explicit PrefixEnergy(const Scratch<float>& x) : sums(new double[x.size() + 1]) {
        double s = 0.0;
        double* out = sums.get();
        out[0] = s;
        for (std::size_t i = 0; i < x.size(); ++i) out[i + 1] = (s += double(x[i]) * x[i]);
    }
    double operator[](std::size_t i) const { return sums[i]; }
};

// Normalised correlation of x[a-h, a+h) with x[b-h, b+h), energies from sq (PrefixEnergy of x)
// (both owned by the caller: the full-rate ones are shared with the planner's join cost).
class Similarity {
public:
    Similarity(const Scratch<float>& x, const PrefixEnergy& sq) : x_(x), sq_(sq) {}
    double energy(std::size_t a, std::size_t h) const { return sq_[a + h] - sq_[a - h]; }
    double ncc(std::size_t a, std::size_t b, std::size_t h) const {
        return normalise(dot(x_.data() + a - h, x_.data() + b - h, 2 * h), a, b, h);
    }
    // out[j] = ncc(a, b + j, h) for j < count, four lags per pass where four are left.
    void ncc_range(double* out, std::size_t a, std::size_t b, std::size_t count, std::size_t h) const {
        std::size_t j = 0;
        for (; j + 4 <= count; j += 4) {
            float s[4];
            dot4(s, x_.data() + a - h, x_.data() + b + j - h, 2 * h);
            for (std::size_t k = 0; k < 4; ++k) out[j + k] = normalise(s[k], a, b + j + k, h);
        }
        for (; j < count; ++j) out[j] = ncc(a, b + j, h);
    }
    std::size_t size() const { return x_.size(); }

private:
    double normalise(double s, std::size_t a, std::size_t b, std::size_t h) const {
        const double ea = energy(a, h), eb = energy(b, h);
        if (ea <= 1e-18 || eb <= 1e-18) return ea <= 1e-18 && eb <= 1e-18 ? 1.0 : 0.0;
        return s / std::sqrt(ea * eb);
    }

    const Scratch<float>& x_;
    const PrefixEnergy& sq_;
};

// Deterministic lengths for noise-like windows (no global state: one generator per analysis).
struct Lcg {
    std::uint64_t s = 0x9e3779b97f4a7c15ull;
    double uniform() {
        s = s * 6364136223846793005ull + 1442695040888963407ull;
        return static_cast<double>(s >> 11) * (1.0 / 9007199254740992.0);
    }
};

// The planner's join cost: how unlike the signal around `to` is to the signal around `from`
// (1 - normalised correlation over +-h), i.e. what a jump from one to the other leaves to hide.
// A fold is judged on the second difference as well (spectrum tilted up by 12 dB an octave):
// a polyphonic join matches best in its low partials, so over a short fold the plain signal
// looks clean while the high partials are cut, which is heard as a new attack.
struct JoinCost final : JoinCostModel {
    Scratch<float> x;
    PrefixEnergy sq;
    Scratch<float> dx;
    PrefixEnergy dsq;
    explicit JoinCost(Scratch<float> mono)
        : x(std::move(mono)), sq(x), dx(difference(difference(x))), dsq(dx) {}
    double cost(std::size_t from, std::size_t to, std::size_t h) const override {
        return unlike(x, sq, from, to, h);
    }
    double fold_cost(std::size_t from, std::size_t to, std::size_t h) const override {
        return std::max(unlike(x, sq, from, to, h), unlike(dx, dsq, from, to, h));
    }

private:
    static Scratch<float> difference(const Scratch<float>& v) {
        Scratch<float> d(v.size());
        if (v.size() > 0) d[0] = 0.0f;
        for (std::size_t i = 1; i < v.size(); ++i) d[i] = v[i] - v[i - 1];
        return d;
    }
    static double unlike(const Scratch<float>& v, const PrefixEnergy& e, std::size_t from, std::size_t to,
                         std::size_t h) {
        const std::size_t n = v.size();
        std::size_t w = std::min({h, from, to, n - std::min(n, from), n - std::min(n, to)});
        if (w < 8) return 1.0;
        const double s = dot(v.data() + from - w, v.data() + to - w, 2 * w);
        const double ea = e[from + w] - e[from - w], eb = e[to + w] - e[to - w];
        if (ea <= 1e-18 || eb <= 1e-18) return ea <= 1e-18 && eb <= 1e-18 ? 0.0 : 1.0;
        return 1.0 - s / std::sqrt(ea * eb);
    }
};

std::size_t frames_of(double seconds, double rate) {
    return std::max<std::size_t>(2, static_cast<std::size_t>(std::lround(seconds * rate)));
}

// The analysis' lengths in frames at the full rate, and in the 4x decimated copy (suffix d).
struct SearchFrames {
    static constexpr std::size_t D = 4;  // decimation of the coarse copy
    std::size_t lo, hi;                  // lags searched
    std::size_t h;                       // match half-width
    std::size_t short_lo, clean_lo;      // see short_lag_seconds, clean_lag_seconds
    std::size_t noise_lo, noise_hi;      // noise-like window lengths
    std::size_t radius;                  // jump radius
    // Lags from main_lo up are searched everywhere; shorter ones (down to lo) only where the
    // signal is clean (see clean_lag_seconds).
    std::size_t main_lo;
    std::size_t hd, lod, hid, lod_short;

    SearchFrames(const AudioAnalysisParams& params, double rate) {
        lo = frames_of(params.min_seconds, rate);
        hi = std::max(lo + 1, frames_of(params.max_seconds, rate));
        h = frames_of(params.match_seconds, rate);
        short_lo = frames_of(params.short_lag_seconds, rate);
        clean_lo = frames_of(params.clean_lag_seconds, rate);
        noise_lo = frames_of(params.noise_min_seconds, rate);
        noise_hi = std::max(noise_lo, frames_of(params.noise_max_seconds, rate));
        radius = frames_of(params.jump_radius_seconds, rate);
        main_lo = std::max(lo, clean_lo);
        hd = std::max<std::size_t>(2, h / D);
        lod = std::max<std::size_t>(1, main_lo / D);
        hid = hi / D;
        lod_short = std::max<std::size_t>(2, lo / D);
    }
};

// The mono mix decimated 4x (each value the mean of four), where the period is found cheaply.
Scratch<float> decimated(const Scratch<double>& mono, std::size_t n) {
    constexpr std::size_t D = SearchFrames::D;
    Scratch<float> dec(n / D);
    for (std::size_t i = 0; i < dec.size(); ++i)
        dec[i] =
            static_cast<float>(0.25 * (mono[D * i] + mono[D * i + 1] + mono[D * i + 2] + mono[D * i + 3]));
    return dec;
}

// The lag in [main_lo, hi] at which the signal around a frame best repeats: the shortest lag
// whose similarity is close to the best one (the period, not one of its multiples). Found on the
// decimated copy, refined at the full rate.
class PeriodSearch {
public:
    using Found = std::pair<std::size_t, double>;  // lag (0: none), similarity

    PeriodSearch(const Similarity& full, const Similarity& coarse, const SearchFrames& f,
                 const AudioAnalysisParams& params)
        : full_(full), coarse_(coarse), f_(f), params_(params) {}

    // `predicted`: the previous window's lag (0: none), tried first.
    Found search(std::size_t a, std::size_t predicted) {
        if (predicted) {
            const std::size_t floor = predicted >= f_.main_lo ? f_.main_lo : f_.lo;
            const auto [best, best_s] =
                best_full_lag(a, std::max(floor, predicted - std::min(predicted, std::size_t{3})),
                              std::min(f_.hi, predicted + 3));
            if (best_s >= (best < f_.main_lo ? std::max(0.97, params_.clean_lag_similarity) : 0.97))
                return {best, best_s};
        }
        const std::size_t ad = a / SearchFrames::D;
        if (ad < f_.hd || ad + f_.hid + f_.hd > coarse_.size()) return {0, 0.0};
        scores_.assign(f_.hid + 2, -2.0);
        top_ = -2.0;
        if (f_.lod <= f_.hid)
            coarse_.ncc_range(&scores_[f_.lod], ad, ad + f_.lod, f_.hid - f_.lod + 1, f_.hd);
        for (std::size_t L = f_.lod; L <= f_.hid; ++L) top_ = std::max(top_, scores_[L]);
        if (top_ < params_.periodic_similarity) return {0, top_};
        auto found = refine_first_peak(a, f_.lod);
        // A very short lag is a period only of something clean (a high tone, a chirp); in a
        // drum's decay it is a fraction of a low period that happens to correlate.
        if (found.first < f_.short_lo && found.second < params_.short_lag_similarity &&
            f_.short_lo / SearchFrames::D < f_.hid)
            found = refine_first_peak(a, std::max(f_.lod, f_.short_lo / SearchFrames::D));
        if (found.second >= params_.clean_lag_similarity && f_.lod_short < f_.lod) {
            if (const std::optional<Found> clean = clean_short_lag(a, ad)) return *clean;
        }
        return found;
    }

private:
    // The lag in [from, to] most similar at the full rate (the first of equals), and its similarity.
    Found best_full_lag(std::size_t a, std::size_t from, std::size_t to) {
        std::size_t best = 0;
        double best_s = -2.0;
        if (from > to) return {best, best_s};
        sims_.resize(to - from + 1);
        full_.ncc_range(sims_.data(), a, a + from, sims_.size(), f_.h);
        for (std::size_t L = from; L <= to; ++L)
            if (sims_[L - from] > best_s) {
                best_s = sims_[L - from];
                best = L;
            }
        return {best, best_s};
    }

    // The first coarse peak from `from` within reach of the best, refined at the full rate.
    Found refine_first_peak(std::size_t a, std::size_t from) {
        std::size_t pick = 0;
        for (std::size_t L = from; L <= f_.hid; ++L) {
            const bool peak =
                (L == from || scores_[L] >= scores_[L - 1]) && (L == f_.hid || scores_[L] >= scores_[L + 1]);
            if (peak && scores_[L] >= top_ - 0.04) {
                pick = L;
                break;
            }
        }
        constexpr std::size_t D = SearchFrames::D;
        const std::size_t c = pick * D;
        return best_full_lag(a, std::max(f_.main_lo, c > D + 2 ? c - D - 2 : 0), std::min(f_.hi, c + D + 2));
    }

    // Where it repeats near perfectly (a clean chirp), a few periods under main_lo: shorter
    // repeats step a chirp's frequency back less (the step is proportional to the length).
    // None when the first short peak is not clean enough.
    std::optional<Found> clean_short_lag(std::size_t a, std::size_t ad) {
        constexpr std::size_t D = SearchFrames::D;
        coarse_.ncc_range(&scores_[f_.lod_short - 1], ad, ad + f_.lod_short - 1, f_.lod - f_.lod_short + 1,
                          f_.hd);
        for (std::size_t L = f_.lod_short; L < f_.lod; ++L) {
            if (!(scores_[L] >= scores_[L - 1] && scores_[L] >= scores_[L + 1] && scores_[L] >= 0.5))
                continue;
            const auto [best, best_s] =
                best_full_lag(a, std::max(f_.lo, L * D - D - 2), std::min(f_.main_lo - 1, L * D + D + 2));
            if (best_s >= params_.clean_lag_similarity) return Found{best, best_s};
            break;
        }
        return std::nullopt;
    }

    const Similarity& full_;
    const Similarity& coarse_;
    const SearchFrames& f_;
    const AudioAnalysisParams& params_;
    std::vector<double> scores_, sims_;  // coarse similarity per decimated lag; full-rate per lag
    double top_ = -2.0;                  // the best coarse similarity of the current search
};

// Onsets first: each gets a protected stretch centred on it, which becomes one window, so
// the planner (which pins protected windows centred on where the map sends them) lands
// the onset itself on the map. Overlapping stretches are merged.
std::vector<std::pair<std::size_t, std::size_t>> onset_zones(const std::vector<std::size_t>& onsets,
                                                             std::size_t guard, std::size_t n) {
    std::vector<std::pair<std::size_t, std::size_t>> zones;
    for (std::size_t onset : onsets) {
        const std::size_t from = onset > guard ? onset - guard : 0, to = std::min(n, onset + guard);
        if (!zones.empty() && from <= zones.back().second)
            zones.back().second = to;
        else
            zones.push_back({from, to});
    }
    return zones;
}

// The window bounds, found left to right, and the similarity of each window's start with its
// end (-1 = protected).
struct WindowBounds {
    std::vector<std::size_t> bounds{0};
    std::vector<double> similarity;
};

// Where the best period repeats only loosely (several notes at once), a lag of up to
// `wide`'s longest may match better: all the notes realign there, and longer windows mean fewer
// jumps, each with room for a long fold.
struct WideSearch {
    PeriodSearch& periods;
    const SearchFrames& f;
    double below;  // tried where the period's similarity is under this
};

WindowBounds place_bounds(PeriodSearch& periods, const Similarity& full,
                          const std::vector<std::pair<std::size_t, std::size_t>>& zones,
                          const SearchFrames& f, std::size_t n, const WideSearch& wide) {
    WindowBounds w;
    Lcg rng;
    std::size_t a = std::min(n, std::max(f.noise_lo, f.h));
    std::size_t predicted = 0, zone = 0;
    while (zone < zones.size() && zones[zone].second <= a) ++zone;
    if (zone < zones.size() && zones[zone].first < a) a = zones[zone++].second;
    while (a < n) {
        w.bounds.push_back(a);
        if (a + f.hi + f.h > n) break;
        auto [lag, s] = periods.search(a, predicted);
        if (s < wide.below && a + wide.f.hi + wide.f.h <= n) {
            const auto [wide_lag, wide_s] = wide.periods.search(a, 0);
            if (wide_lag != 0 && wide_s > s) std::tie(lag, s) = std::pair{wide_lag, wide_s};
        }
        if (lag == 0) {
            lag = f.noise_lo +
                  static_cast<std::size_t>(rng.uniform() * static_cast<double>(f.noise_hi - f.noise_lo));
            if (a + lag + f.h > n) break;
            s = full.ncc(a, a + lag, f.h);
            predicted = 0;
        } else {
            predicted = lag;
        }
        if (zone < zones.size() && a + lag > zones[zone].first) {
            // Stop at the protected stretch, make it one window, and go on after it.
            if (zones[zone].first > a) {
                w.similarity.push_back(0.0);
                w.bounds.push_back(zones[zone].first);
            }
            w.similarity.push_back(-1.0);
            a = zones[zone++].second;
            predicted = 0;
            continue;
        }
        w.similarity.push_back(s);
        a += lag;
    }
    if (w.bounds.back() != n) w.bounds.push_back(n);
    return w;
}

// A window may be repeated or dropped at the price of how unlike its end is to its start.
std::vector<double> window_costs(std::size_t windows, const std::vector<double>& similarity) {
    std::vector<double> cost(windows, 0.9);
    for (std::size_t j = 1; j < windows && j - 1 < similarity.size(); ++j)
        cost[j] = similarity[j - 1] < -0.5 ? 1.0 : std::clamp(1.0 - similarity[j - 1], 0.0, 0.9);
    return cost;
}

PlannerParams audio_planner_params(const AudioAnalysisParams& params, double rate, std::size_t radius,
                                   std::shared_ptr<const JoinCostModel> join) {
    PlannerParams planner;
    planner.jump_radius = radius;
    planner.recovery_frames = frames_of(params.recovery_seconds, rate);
    planner.choice_frames = frames_of(params.choice_seconds, rate);
    planner.choice_wide_frames = frames_of(params.choice_wide_seconds, rate);
    planner.choice_cheap_cost = params.choice_cheap_cost;
    planner.due_drop_cost = params.due_drop_cost;
    planner.shift_frames = frames_of(params.shift_seconds, rate);
    planner.noise_repeat_frames = frames_of(params.noise_repeat_seconds, rate);
    planner.join_cost = std::move(join);
    planner.short_fold_max_cost = params.short_fold_max_cost;
    planner.subsample_joins = params.subsample_joins;
    planner.land_whole_windows = true;
    return planner;
}

}  // namespace

AudioAnalysis analyse_audio(const Track& track, const AudioAnalysisParams& params) {
    AudioAnalysis result;
    const std::size_t n = track.frames();
    if (n == 0) return result;
    if (params.fixed_window > 0) {
        const std::size_t w = params.fixed_window;
        result.partition =
            make_uniform_partition(n, w, static_cast<std::size_t>(w * params.radius_fraction / 2.0));
        result.cost.assign(result.partition.window_count(), 0.0);
        return result;
    }
    const double rate = track.rate;
    const SearchFrames f(params, rate);

    Scratch<double> mono;
    Scratch<float> mono_float;
    mono_mix(mono, mono_float, track);
    // The planner's join cost and the partition search read the same float copy and prefix sums.
    auto join = std::make_shared<JoinCost>(std::move(mono_float));
    const Similarity full(join->x, join->sq);
    const Scratch<float> dec = decimated(mono, n);
    const PrefixEnergy dec_sq(dec);
    const Similarity coarse(dec, dec_sq);
    PeriodSearch periods(full, coarse, f, params);
    AudioAnalysisParams wide_params = params;
    wide_params.max_seconds = std::max(params.max_seconds, params.loose_max_seconds);
    const SearchFrames wide_frames(wide_params, rate);
    PeriodSearch wide_periods(full, coarse, wide_frames, wide_params);

    result.onsets = detect_onsets(mono.data(), n, rate, params.onset);
    const std::size_t guard = f.radius + frames_of(params.onset_guard_seconds, rate);
    WindowBounds w = place_bounds(periods, full, onset_zones(result.onsets, guard, n), f, n,
                                  WideSearch{wide_periods, wide_frames, params.loose_similarity});
    result.partition = make_partition_from_bounds(std::move(w.bounds), f.h);
    result.cost = window_costs(result.partition.window_count(), w.similarity);
    result.planner = audio_planner_params(params, rate, f.radius, std::move(join));
    return result;
}

}  // namespace warp
