#include "warp/audio_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <complex>

#include "warp/dct4.hpp"

namespace warp {

namespace {

std::size_t next_power_of_two(std::size_t n) {
    std::size_t p = 1;
    while (p < n) p <<= 1;
    return p;
}

std::vector<double> mono_mix(const Track& track) {
    std::vector<double> mono(track.frames(), 0.0);
    for (const auto& ch : track.channels)
        for (std::size_t i = 0; i < ch.size(); ++i) mono[i] += ch[i];
    const double g = track.channel_count() ? 1.0 / static_cast<double>(track.channel_count()) : 0.0;
    for (double& v : mono) v *= g;
    return mono;
}

// Normalised cross-correlation of the reference x[a-h, a+h) with x[a+L-h, a+L+h) for every
// L in [lo, hi], by one FFT correlation over the whole search region.
class SimilaritySearch {
public:
    SimilaritySearch(std::size_t half, std::size_t lo, std::size_t hi)
        : half_(half), lo_(lo), hi_(hi), size_(next_power_of_two(4 * half + (hi - lo) + 1)), fft_(size_),
          a_(size_), b_(size_), fa_(size_), fb_(size_) {}

    // best lag and its normalised correlation; x must hold [a-h, a+hi+h).
    std::pair<std::size_t, double> best(const std::vector<double>& x, std::size_t a, std::size_t nominal) {
        const std::size_t h = half_, span = (hi_ - lo_) + 2 * h;
        std::fill(a_.begin(), a_.end(), 0.0);
        std::fill(b_.begin(), b_.end(), 0.0);
        double ref_energy = 0.0;
        for (std::size_t i = 0; i < 2 * h; ++i) {
            a_[i] = x[a - h + i];
            ref_energy += x[a - h + i] * x[a - h + i];
        }
        for (std::size_t i = 0; i < span; ++i) b_[i] = x[a + lo_ - h + i];
        fft_.forward(fa_.data(), a_.data());
        fft_.forward(fb_.data(), b_.data());
        // corr[s] = sum_i a[i] b[i + s]: inverse FFT of conj(A) B, via conj(FFT(conj(.))).
        for (std::size_t i = 0; i < size_; ++i) fb_[i] = std::conj(std::conj(fa_[i]) * fb_[i]);
        fft_.forward(fa_.data(), fb_.data());
        // Energy of each candidate segment by a running sum.
        double energy = 0.0;
        for (std::size_t i = 0; i < 2 * h; ++i) energy += b_[i].real() * b_[i].real();
        std::size_t best_lag = nominal;
        double best_score = -2.0, best_ncc = 0.0;
        for (std::size_t s = 0; s + lo_ <= hi_; ++s) {
            if (s > 0) {
                const double out = b_[s - 1].real(), in = b_[s - 1 + 2 * h].real();
                energy += in * in - out * out;
            }
            const double corr = fa_[s].real() / static_cast<double>(size_);
            const double denom = std::sqrt(std::max(ref_energy * energy, 1e-30));
            const double ncc = ref_energy > 1e-20 && energy > 1e-20 ? corr / denom : 1.0;
            const std::size_t lag = lo_ + s;
            // A slight pull towards the nominal length breaks ties between period multiples.
            const double pull = 0.02 * std::abs(static_cast<double>(lag) - static_cast<double>(nominal)) /
                                static_cast<double>(hi_ - lo_ + 1);
            if (ncc - pull > best_score) {
                best_score = ncc - pull;
                best_lag = lag;
                best_ncc = ncc;
            }
        }
        return {best_lag, best_ncc};
    }

private:
    std::size_t half_, lo_, hi_, size_;
    Fft fft_;
    std::vector<std::complex<double>> a_, b_, fa_, fb_;
};

}  // namespace

Analysis analyse_audio(const Track& track, const AudioAnalysisParams& params) {
    Analysis result;
    const std::size_t n = track.frames();
    if (n == 0) return result;
    if (params.fixed_window > 0) {
        const std::size_t w = params.fixed_window;
        result.partition = make_uniform_partition(n, w, static_cast<std::size_t>(w * params.radius_fraction / 2.0) + 0);
        result.cost.assign(result.partition.window_count(), 0.0);
        return result;
    }
    const std::vector<double> mono = mono_mix(track);
    const auto frames_of = [&](double s) { return std::max<std::size_t>(4, static_cast<std::size_t>(std::lround(s * track.rate))); };
    const std::size_t lo = frames_of(params.min_seconds), hi = std::max(lo + 1, frames_of(params.max_seconds));
    const std::size_t nominal = std::clamp(frames_of(params.nominal_seconds), lo, hi);
    const std::size_t half = std::max<std::size_t>(2, static_cast<std::size_t>(lo * params.radius_fraction / 2.0));

    std::vector<std::size_t> bounds{0};
    std::vector<double> similarity;
    SimilaritySearch search(half, lo, hi);
    // The first window ends at a nominal length; after that every boundary is placed where
    // the signal best resembles itself one window earlier, so repeating or dropping that
    // window joins like with like.
    std::size_t a = std::min(nominal, n);
    if (a < n) bounds.push_back(a);
    while (a < n) {
        if (a < half || a + hi + half > n) {
            const std::size_t next = n - a < lo + lo / 2 ? n : std::min(n, a + nominal);
            if (next >= n) break;
            bounds.push_back(next);
            similarity.push_back(0.0);
            a = next;
            continue;
        }
        const auto [lag, ncc] = search.best(mono, a, nominal);
        if (a + lag >= n || n - (a + lag) < lo / 2) break;
        similarity.push_back(ncc);
        a += lag;
        bounds.push_back(a);
    }
    if (bounds.back() != n) bounds.push_back(n);
    result.partition = make_partition_from_bounds(std::move(bounds), half);

    // Cost: dissimilar windows are poor places to repeat; windows where the energy jumps
    // (an onset) are never repeated or dropped.
    const Partition& p = result.partition;
    const std::size_t J = p.window_count();
    result.cost.assign(J, 0.5);
    std::vector<double> energy(J, 0.0);
    for (std::size_t j = 0; j < J; ++j) {
        for (std::size_t i = p.begin(j); i < p.end(j); ++i) energy[j] += mono[i] * mono[i];
        energy[j] /= static_cast<double>(p.length(j));
    }
    for (std::size_t j = 0; j < J; ++j) {
        // The window starting at bound j was measured against the one after it.
        const double ncc = j >= 1 && j - 1 < similarity.size() ? similarity[j - 1] : 0.0;
        result.cost[j] = std::clamp(1.0 - ncc, 0.0, 0.95);
        const double before = j > 0 ? energy[j - 1] : energy[j];
        const double after = j + 1 < J ? energy[j + 1] : energy[j];
        if (energy[j] > 4.0 * before + 1e-9 || after > 4.0 * energy[j] + 1e-9) result.cost[j] = 1.0;
    }
    return result;
}

}  // namespace warp
