#include "warp/audio_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <utility>
#include <vector>

#include "warp/vector_clones.hpp"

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
WARP_VECTOR_CLONES void mono_mix(Scratch<double>& mono, Scratch<float>& mono_float, const Track& track) {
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
WARP_VECTOR_CLONES float dot(const float* p, const float* q, std::size_t n) {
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
WARP_VECTOR_CLONES void dot4(float* out, const float* p, const float* q, std::size_t n) {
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
struct JoinCost final : JoinCostModel {
    Scratch<float> x;
    PrefixEnergy sq;
    explicit JoinCost(Scratch<float> mono) : x(std::move(mono)), sq(x) {}
    double cost(std::size_t from, std::size_t to, std::size_t h) const override {
        const std::size_t n = x.size();
        std::size_t w = std::min({h, from, to, n - std::min(n, from), n - std::min(n, to)});
        if (w < 8) return 1.0;
        const double s = dot(x.data() + from - w, x.data() + to - w, 2 * w);
        const double ea = sq[from + w] - sq[from - w], eb = sq[to + w] - sq[to - w];
        if (ea <= 1e-18 || eb <= 1e-18) return ea <= 1e-18 && eb <= 1e-18 ? 0.0 : 1.0;
        return 1.0 - s / std::sqrt(ea * eb);
    }
};

}  // namespace

Analysis analyse_audio(const Track& track, const AudioAnalysisParams& params) {
    Analysis result;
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
    const auto frames_of = [&](double s) {
        return std::max<std::size_t>(2, static_cast<std::size_t>(std::lround(s * rate)));
    };
    const std::size_t lo = frames_of(params.min_seconds),
                      hi = std::max(lo + 1, frames_of(params.max_seconds));
    const std::size_t h = frames_of(params.match_seconds);
    const std::size_t short_lo = frames_of(params.short_lag_seconds);
    const std::size_t clean_lo = frames_of(params.clean_lag_seconds);
    const std::size_t noise_lo = frames_of(params.noise_min_seconds);
    const std::size_t noise_hi = std::max(noise_lo, frames_of(params.noise_max_seconds));
    const std::size_t radius = frames_of(params.jump_radius_seconds);

    Scratch<double> mono;
    Scratch<float> mono_float;
    mono_mix(mono, mono_float, track);
    // The planner's join cost and the partition search read the same float copy and prefix sums.
    auto join = std::make_shared<JoinCost>(std::move(mono_float));
    const Similarity full(join->x, join->sq);
    // A 4x decimated copy finds the period cheaply; the full rate refines it.
    constexpr std::size_t D = 4;
    Scratch<float> dec(n / D);
    for (std::size_t i = 0; i < dec.size(); ++i)
        dec[i] =
            static_cast<float>(0.25 * (mono[D * i] + mono[D * i + 1] + mono[D * i + 2] + mono[D * i + 3]));
    const PrefixEnergy dec_sq(dec);
    const Similarity coarse(dec, dec_sq);
    // Lags from main_lo up are searched everywhere; shorter ones (down to lo) only where the
    // signal is clean (see clean_lag_seconds).
    const std::size_t main_lo = std::max(lo, clean_lo);
    const std::size_t hd = std::max<std::size_t>(2, h / D), lod = std::max<std::size_t>(1, main_lo / D),
                      hid = hi / D;
    const std::size_t lod_short = std::max<std::size_t>(2, lo / D);

    // The lag in [main_lo, hi] at which the signal around a best repeats: the shortest lag whose
    // similarity is close to the best one (the period, not one of its multiples).
    std::vector<double> scores, sims;
    // The lag in [from, to] most similar at the full rate (the first of equals), and its similarity.
    auto best_full_lag = [&](std::size_t a, std::size_t from,
                             std::size_t to) -> std::pair<std::size_t, double> {
        std::size_t best = 0;
        double best_s = -2.0;
        if (from > to) return {best, best_s};
        sims.resize(to - from + 1);
        full.ncc_range(sims.data(), a, a + from, sims.size(), h);
        for (std::size_t L = from; L <= to; ++L)
            if (sims[L - from] > best_s) {
                best_s = sims[L - from];
                best = L;
            }
        return {best, best_s};
    };
    auto search = [&](std::size_t a, std::size_t predicted) -> std::pair<std::size_t, double> {
        if (predicted) {
            const std::size_t floor = predicted >= main_lo ? main_lo : lo;
            const auto [best, best_s] =
                best_full_lag(a, std::max(floor, predicted - std::min(predicted, std::size_t{3})),
                              std::min(hi, predicted + 3));
            if (best_s >= (best < main_lo ? std::max(0.97, params.clean_lag_similarity) : 0.97))
                return {best, best_s};
        }
        const std::size_t ad = a / D;
        if (ad < hd || ad + hid + hd > dec.size()) return {0, 0.0};
        scores.assign(hid + 2, -2.0);
        double top = -2.0;
        if (lod <= hid) coarse.ncc_range(&scores[lod], ad, ad + lod, hid - lod + 1, hd);
        for (std::size_t L = lod; L <= hid; ++L) top = std::max(top, scores[L]);
        if (top < params.periodic_similarity) return {0, top};
        // The first peak from `from` within reach of the best, refined at the full rate.
        auto refine_first_peak = [&](std::size_t from) -> std::pair<std::size_t, double> {
            std::size_t pick = 0;
            for (std::size_t L = from; L <= hid; ++L) {
                const bool peak =
                    (L == from || scores[L] >= scores[L - 1]) && (L == hid || scores[L] >= scores[L + 1]);
                if (peak && scores[L] >= top - 0.04) {
                    pick = L;
                    break;
                }
            }
            const std::size_t c = pick * D;
            return best_full_lag(a, std::max(main_lo, c > D + 2 ? c - D - 2 : 0), std::min(hi, c + D + 2));
        };
        auto found = refine_first_peak(lod);
        // A very short lag is a period only of something clean (a high tone, a chirp); in a
        // drum's decay it is a fraction of a low period that happens to correlate.
        if (found.first < short_lo && found.second < params.short_lag_similarity && short_lo / D < hid)
            found = refine_first_peak(std::max(lod, short_lo / D));
        // Where it repeats near perfectly (a clean chirp), a few periods under main_lo: shorter
        // repeats step a chirp's frequency back less (the step is proportional to the length).
        if (found.second >= params.clean_lag_similarity && lod_short < lod) {
            coarse.ncc_range(&scores[lod_short - 1], ad, ad + lod_short - 1, lod - lod_short + 1, hd);
            for (std::size_t L = lod_short; L < lod; ++L) {
                if (!(scores[L] >= scores[L - 1] && scores[L] >= scores[L + 1] && scores[L] >= 0.5)) continue;
                const auto [best, best_s] =
                    best_full_lag(a, std::max(lo, L * D - D - 2), std::min(main_lo - 1, L * D + D + 2));
                if (best_s >= params.clean_lag_similarity) return {best, best_s};
                break;
            }
        }
        return found;
    };

    // Onsets first: each gets a protected stretch centred on it, which becomes one window, so
    // the planner (which pins protected windows centred on where the map sends them) lands
    // the onset itself on the map.
    result.onsets = detect_onsets(mono.data(), n, rate, params.onset);
    const std::size_t guard = radius + frames_of(params.onset_guard_seconds);
    std::vector<std::pair<std::size_t, std::size_t>> zones;
    for (std::size_t onset : result.onsets) {
        const std::size_t from = onset > guard ? onset - guard : 0, to = std::min(n, onset + guard);
        if (!zones.empty() && from <= zones.back().second)
            zones.back().second = to;
        else
            zones.push_back({from, to});
    }

    std::vector<std::size_t> bounds{0};
    std::vector<double> similarity;  // of each window's start with its end; -1 = protected
    Lcg rng;
    std::size_t a = std::min(n, std::max(noise_lo, h));
    std::size_t predicted = 0, zone = 0;
    while (zone < zones.size() && zones[zone].second <= a) ++zone;
    if (zone < zones.size() && zones[zone].first < a) a = zones[zone++].second;
    while (a < n) {
        bounds.push_back(a);
        if (a + hi + h > n) break;
        auto [lag, s] = search(a, predicted);
        if (lag == 0) {
            lag =
                noise_lo + static_cast<std::size_t>(rng.uniform() * static_cast<double>(noise_hi - noise_lo));
            if (a + lag + h > n) break;
            s = full.ncc(a, a + lag, h);
            predicted = 0;
        } else {
            predicted = lag;
        }
        if (zone < zones.size() && a + lag > zones[zone].first) {
            // Stop at the protected stretch, make it one window, and go on after it.
            if (zones[zone].first > a) {
                similarity.push_back(0.0);
                bounds.push_back(zones[zone].first);
            }
            similarity.push_back(-1.0);
            a = zones[zone++].second;
            predicted = 0;
            continue;
        }
        similarity.push_back(s);
        a += lag;
    }
    if (bounds.back() != n) bounds.push_back(n);
    result.partition = make_partition_from_bounds(std::move(bounds), h);
    const Partition& p = result.partition;
    const std::size_t J = p.window_count();

    // A window may be repeated or dropped at the price of how unlike its end is to its start.
    result.cost.assign(J, 0.9);
    for (std::size_t j = 1; j < J && j - 1 < similarity.size(); ++j)
        result.cost[j] = similarity[j - 1] < -0.5 ? 1.0 : std::clamp(1.0 - similarity[j - 1], 0.0, 0.9);
    result.planner.jump_radius = radius;
    result.planner.recovery_frames = frames_of(params.recovery_seconds);
    result.planner.choice_frames = frames_of(params.choice_seconds);
    result.planner.choice_wide_frames = frames_of(params.choice_wide_seconds);
    result.planner.choice_cheap_cost = params.choice_cheap_cost;
    result.planner.shift_frames = frames_of(params.shift_seconds);
    result.planner.noise_repeat_frames = frames_of(params.noise_repeat_seconds);
    result.planner.join_cost = std::move(join);
    result.planner.subsample_joins = params.subsample_joins;
    return result;
}

}  // namespace warp
