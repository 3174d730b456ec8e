#include "core/warp.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <type_traits>
#include <vector>

#include "core/dct4.hpp"
#include "core/parallel_for.hpp"
#include "warp/avx2_multiversion.hpp"
#include "warp/lct.hpp"

namespace warp {

namespace {

// Output bound k sits between output windows k-1 and k. Where the two are neighbours in the
// input and the radius is the input's own, folding and unfolding cancel and the samples are
// copied unchanged; only a jump needs the fold-select-unfold arithmetic.
// p points at the left window's continuation (its sample at its input end), q at the right
// window's first sample; both are readable `radius` samples either side.
template <class T>
void join_at_jump(T* out, std::size_t out_bound, const T* p, const T* q, const BellTable& bell) {
    // Folded samples: g+[k] from the right window's start, g-[-1-k] from the left window's end.
    for (std::size_t k = 0; k < bell.radius; ++k) {
        const std::ptrdiff_t m = -1 - static_cast<std::ptrdiff_t>(k);
        const double g_right = bell.rise[k] * q[k] + bell.fall[k] * q[m];
        const double g_left = bell.rise[k] * p[m] - bell.fall[k] * p[k];
        out[out_bound + k] = static_cast<T>(bell.rise[k] * g_right - bell.fall[k] * g_left);
        out[out_bound - 1 - k] = static_cast<T>(bell.rise[k] * g_left + bell.fall[k] * g_right);
    }
}

// Band-limited reading between samples: a Kaiser-windowed sinc of 2 * kHalfTaps taps, its error
// under -73 dB up to 10 kHz and -65 dB at 15 kHz at 44.1 kHz (32 taps: -84 dB to 18 kHz, at
// twice the cost). The taps are made once per window (the offset is constant along it).
constexpr std::ptrdiff_t kHalfTaps = 8;

struct FractionalTaps {
    double h[2 * kHalfTaps];  // y[i] = sum_j h[j] x[i + j - kHalfTaps + 1]
};

FractionalTaps fractional_taps(double offset) {
    constexpr double kPi = 3.14159265358979323846, kBeta = 7.0;
    auto bessel_i0 = [](double x) {
        double sum = 1.0, term = 1.0;
        for (int k = 1; k < 40 && term > 1e-13 * sum; ++k) {
            term *= (x / (2.0 * k)) * (x / (2.0 * k));
            sum += term;
        }
        return sum;
    };
    FractionalTaps t{};
    double total = 0.0;
    for (std::ptrdiff_t j = 0; j < 2 * kHalfTaps; ++j) {
        const double d = static_cast<double>(j - kHalfTaps + 1) - offset;  // distance from the read point
        const double w = d / static_cast<double>(kHalfTaps);
        const double window = std::abs(w) < 1.0 ? bessel_i0(kBeta * std::sqrt(1.0 - w * w)) : 0.0;
        const double sinc = std::abs(d) < 1e-12 ? 1.0 : std::sin(kPi * d) / (kPi * d);
        t.h[j] = sinc * window;
        total += t.h[j];
    }
    for (double& v : t.h) v /= total;  // unit gain at DC (the window's own scale cancels here)
    return t;
}

// a[i] = ((0 + h[0] src[i]) + h[1] src[i + 1]) + ... + h[15] src[i + 15] for i < count, in
// float: each output's taps summed in tap order, as a tap-by-tap pass over the whole window
// would (the same bits), but eight outputs at a time held in a register across all the taps,
// so the window is not loaded and stored again for every tap.
WARP_AVX2_MULTIVERSION void fir_taps(float* a, const float* src, const float* h, std::size_t count) {
    typedef float V8 __attribute__((vector_size(32)));
    std::size_t i = 0;
    for (; i + 8 <= count; i += 8) {
        V8 acc{};
        for (std::ptrdiff_t j = 0; j < 2 * kHalfTaps; ++j) {
            V8 p;  // unaligned load
            std::memcpy(&p, src + i + j, sizeof p);
            acc += h[j] * p;
        }
        std::memcpy(a + i, &acc, sizeof acc);
    }
    for (; i < count; ++i) {
        float acc = 0.0f;
        for (std::ptrdiff_t j = 0; j < 2 * kHalfTaps; ++j) acc += h[j] * src[i + j];
        a[i] = acc;
    }
}

// y[i] = x(first + i + offset) for i < count, x read as its edge sample outside [0, n): in
// float by fir_taps, in double (the coefficient path, a reference) tap by tap over the whole
// window, the same sums in the same order; `padded` is scratch for the input stretch the taps
// read where it runs past an end of the input.
template <class T>
void read_shifted(std::vector<T>& y, std::vector<float>& padded, const float* x, std::size_t n,
                  std::ptrdiff_t first, std::size_t count, const FractionalTaps& taps) {
    const std::size_t span = count + 2 * kHalfTaps - 1;
    const std::ptrdiff_t last = static_cast<std::ptrdiff_t>(n) - 1, start = first - kHalfTaps + 1;
    const float* src = nullptr;
    if (start >= 0 && start + static_cast<std::ptrdiff_t>(span) - 1 <= last) {
        src = x + start;
    } else {
        padded.resize(span);
        for (std::size_t i = 0; i < span; ++i)
            padded[i] = x[std::clamp<std::ptrdiff_t>(start + static_cast<std::ptrdiff_t>(i), 0, last)];
        src = padded.data();
    }
    if constexpr (std::is_same_v<T, float>) {
        y.resize(count);
        float h[2 * kHalfTaps];
        for (std::ptrdiff_t j = 0; j < 2 * kHalfTaps; ++j) h[j] = static_cast<float>(taps.h[j]);
        fir_taps(y.data(), src, h, count);
    } else {
        y.assign(count, T(0));
        T* a = y.data();
        for (std::ptrdiff_t j = 0; j < 2 * kHalfTaps; ++j) {
            const T h = static_cast<T>(taps.h[j]);
            const float* p = src + j;
            for (std::size_t i = 0; i < count; ++i) a[i] += h * p[i];
        }
    }
}

// Where output window k reads from: the input itself, or (a sub-sample offset) its shifted copy
// covering the window and the fold radii either side. at(i) points at input frame in_begin + i.
template <class T>
class WindowSource {
public:
    void set(const float* x, std::size_t n, const OutputWindow& s, std::size_t radius_left,
             std::size_t radius_right, const FractionalTaps& taps) {
        if (s.offset == 0.0) {
            begin_ = nullptr;
            direct_ = x + s.in_begin;
            return;
        }
        read_shifted(buffer_, padded_, x, n,
                     static_cast<std::ptrdiff_t>(s.in_begin) - static_cast<std::ptrdiff_t>(radius_left),
                     radius_left + s.length + radius_right, taps);
        begin_ = buffer_.data() + radius_left;
    }
    const T* at(std::ptrdiff_t i) const { return (begin_ ? begin_ : direct_) + i; }
    bool shifted() const { return begin_ != nullptr; }

private:
    std::vector<T> buffer_;
    std::vector<float> padded_;
    const T* begin_ = nullptr;
    const float* direct_ = nullptr;
};

// What every channel reads of a plan, made once: the taps of windows that read between
// samples, and the bell of each bound where a jump is joined. Read-only while the channels are
// warped, so any number of threads can share them.
struct PlanTables {
    bool any_offset = false;
    std::vector<FractionalTaps> taps;         // per window; empty when no window has an offset
    std::vector<const BellTable*> join_bell;  // per bound: the fold at a jump, else null
};

PlanTables plan_tables(const Plan& plan, BellCache& bells) {
    PlanTables t;
    for (const OutputWindow& s : plan.windows) t.any_offset |= s.offset != 0.0;
    t.taps.resize(t.any_offset ? plan.windows.size() : 0);
    for (std::size_t k = 0; k < t.taps.size(); ++k)
        if (plan.windows[k].offset != 0.0) t.taps[k] = fractional_taps(plan.windows[k].offset);
    auto joined = [&](std::size_t k) { return plan.is_jump(k) && plan.radii[k] > 0; };
    // Every table first, then their addresses: building one may move those built before.
    for (std::size_t k = 0; k < plan.windows.size(); ++k)
        if (joined(k)) bells.table(plan.radii[k]);
    t.join_bell.assign(plan.windows.size(), nullptr);
    for (std::size_t k = 0; k < plan.windows.size(); ++k)
        if (joined(k)) t.join_bell[k] = &bells.table(plan.radii[k]);
    return t;
}

// Output channel yc (empty) from input channel x (n frames), built by appending its windows (no
// zero fill first: every output sample is written once by a copy, the joins then rewrite a few
// around each jump).
void warp_channel(std::vector<float>& yc, const float* x, std::size_t n, const Plan& plan,
                  const PlanTables& t) {
    yc.reserve(plan.output_frames());
    if (!t.any_offset) {
        for (const OutputWindow& s : plan.windows)
            yc.insert(yc.end(), x + s.in_begin, x + s.in_begin + s.length);
        float* y = yc.data();
        std::size_t pos = 0;
        for (std::size_t k = 0; k < plan.windows.size(); ++k) {
            if (t.join_bell[k]) {
                const OutputWindow& prev = plan.windows[k - 1];
                join_at_jump(y, pos, x + prev.in_begin + prev.length, x + plan.windows[k].in_begin,
                             *t.join_bell[k]);
            }
            pos += plan.windows[k].length;
        }
        return;
    }
    // Some windows read between samples: each window's source is made as it comes, the
    // previous one kept for the fold between them. Appended window by window as above (the
    // join at bound k rewrites radii[k] samples either side of it, all appended by then).
    WindowSource<float> sources[2];
    std::size_t pos = 0;
    for (std::size_t k = 0; k < plan.windows.size(); ++k) {
        const OutputWindow& s = plan.windows[k];
        WindowSource<float>& src = sources[k % 2];
        src.set(x, n, s, plan.radii[k], plan.radii[k + 1], t.taps[k]);
        yc.insert(yc.end(), src.at(0), src.at(static_cast<std::ptrdiff_t>(s.length)));
        float* y = yc.data();
        if (t.join_bell[k]) {
            assert(plan.radii[k] <= s.length);
            const WindowSource<float>& prev = sources[(k + 1) % 2];
            join_at_jump(y, pos, prev.at(static_cast<std::ptrdiff_t>(plan.windows[k - 1].length)), src.at(0),
                         *t.join_bell[k]);
        }
        pos += s.length;
    }
}

// release: when not null, input channels it does not keep are emptied (their memory returned
// to the heap) as soon as their output is made.
Track apply_plan_on_threads(const Track& input, const Plan& plan, BellCache& bells, unsigned threads,
                            Track* release = nullptr, const KeptChannels* kept = nullptr) {
    assert(check_plan(plan).empty());
    assert(input.frames() == plan.input_frames);
    Track out;
    out.rate = input.rate;
    out.channels.resize(input.channel_count());
    const std::size_t n = input.frames();
    const PlanTables tables = plan_tables(plan, bells);
    parallel_for(input.channel_count(), threads, [&](std::size_t c, std::size_t) {
        warp_channel(out.channels[c], input.channels[c].data(), n, plan, tables);
        if (release && !kept->keeps(c)) std::vector<float>().swap(release->channels[c]);
    });
    return out;
}

}  // namespace

Track apply_plan(const Track& input, const Plan& plan, BellShape shape) {
    BellCache bells(shape);
    return apply_plan_on_threads(input, plan, bells, 1);
}

Track apply_plan(const Track& input, const Plan& plan, BellShape shape, unsigned threads) {
    BellCache bells(shape);
    return apply_plan_on_threads(input, plan, bells, threads);
}

Track apply_plan(const Track& input, const Plan& plan, BellCache& bells) {
    return apply_plan_on_threads(input, plan, bells, 1);
}

Track apply_plan(Track& input, const Plan& plan, BellShape shape, unsigned threads,
                 const KeptChannels& kept) {
    BellCache bells(shape);
    return apply_plan_on_threads(input, plan, bells, threads, &input, &kept);
}

Track apply_plan_via_coefficients(const Track& input, const Plan& plan, BellShape shape) {
    assert(check_plan(plan).empty());
    Track out = make_track(input.channel_count(), plan.output_frames(), input.rate);
    BellCache bells(shape);
    Dct4Cache dcts;
    Partition out_partition;
    out_partition.bounds.push_back(0);
    for (const OutputWindow& s : plan.windows)
        out_partition.bounds.push_back(out_partition.bounds.back() + s.length);
    out_partition.radii = plan.radii;

    std::vector<double> x(input.frames()), folded, coefficients, image(plan.output_frames()), shifted;
    std::vector<float> padded;
    for (std::size_t c = 0; c < input.channel_count(); ++c) {
        std::copy(input.channels[c].begin(), input.channels[c].end(), x.begin());
        std::size_t pos = 0;
        for (std::size_t k = 0; k < plan.windows.size(); ++k) {
            const OutputWindow& s = plan.windows[k];
            folded.resize(s.length);
            coefficients.resize(s.length);
            // Each selected window gets the bells of the output bounds it sits between, so
            // neighbours in the output always share a fold.
            if (s.offset == 0.0) {
                lct_fold_window(folded.data(), x.data(), s.in_begin, s.length, plan.radii[k],
                                plan.radii[k + 1], bells);
            } else {
                // The window's shifted copy with its fold radii, folded where it starts.
                read_shifted(
                    shifted, padded, input.channels[c].data(), input.frames(),
                    static_cast<std::ptrdiff_t>(s.in_begin) - static_cast<std::ptrdiff_t>(plan.radii[k]),
                    plan.radii[k] + s.length + plan.radii[k + 1], fractional_taps(s.offset));
                lct_fold_window(folded.data(), shifted.data(), plan.radii[k], s.length, plan.radii[k],
                                plan.radii[k + 1], bells);
            }
            const Dct4& dct = dcts.plan(s.length);
            dct.transform(coefficients.data(), folded.data());       // the window's coefficients
            dct.transform(image.data() + pos, coefficients.data());  // and back (self-inverse)
            pos += s.length;
        }
        lct_unfold(image.data(), image.data(), out_partition, bells);
        for (std::size_t i = 0; i < image.size(); ++i) out.channels[c][i] = static_cast<float>(image[i]);
    }
    return out;
}

}  // namespace warp
