// Listen-free sanity checks of the adaptive audio warp: analysis, planner and warp together.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <utility>

#include "audio/onset.hpp"
#include "core/warp.hpp"
#include "warp/audio_analysis.hpp"
#include "warp/planner.hpp"

using namespace warp;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRate = 44100.0;

struct Stretched {
    AudioAnalysis analysis;
    Plan plan;
    Track out;
};

Stretched stretch(const Track& in, double factor) {
    Stretched s;
    s.analysis = analyse_audio(in);
    const std::size_t m = static_cast<std::size_t>(std::llround(factor * in.frames()));
    s.plan = plan_warp(s.analysis.partition, s.analysis.cost, TimeMap::from_factor(factor, in.seconds()),
                       in.rate, m, s.analysis.planner);
    s.out = apply_plan(in, s.plan);
    return s;
}

// Twelve decaying noise clicks 0.23 s apart over -60 dB noise (bench/signals.py's click train).
Track click_train(std::vector<std::size_t>& onsets) {
    std::mt19937 rng(3);
    std::normal_distribution<double> g;
    const std::size_t n = static_cast<std::size_t>(3.0 * kRate);
    Track t = make_track(1, n, kRate);
    for (float& v : t.channels[0]) v = static_cast<float>(0.001 * g(rng));
    for (int k = 0; k < 12; ++k) {
        const std::size_t at = static_cast<std::size_t>(std::lround((0.15 + 0.23 * k) * kRate));
        onsets.push_back(at);
        for (std::size_t i = 0; i < 530; ++i)
            t.channels[0][at + i] +=
                static_cast<float>((i == 0 ? 0.8 : 0.3 * g(rng)) * std::exp(-double(i) / 66.0));
    }
    return t;
}

// Positions of events: samples whose magnitude exceeds `level`, at least `gap` apart.
std::vector<std::size_t> events(const std::vector<float>& x, double level, std::size_t gap) {
    std::vector<std::size_t> e;
    for (std::size_t i = 0; i < x.size(); ++i)
        if (std::abs(x[i]) > level && (e.empty() || i > e.back() + gap)) e.push_back(i);
    return e;
}

Track vibrato_tone(std::size_t n) {
    Track t = make_track(1, n, kRate);
    double phase = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        const double f0 = 220.0 * std::pow(2.0, 30.0 / 1200.0 * std::sin(2 * kPi * 5.0 * i / kRate));
        phase += 2 * kPi * f0 / kRate;
        double v = 0.0;
        for (int k = 1; k <= 10; ++k) v += std::sin(k * phase) / k;
        t.channels[0][i] = static_cast<float>(0.25 * v);
    }
    return t;
}

}  // namespace

TEST_CASE("spectral flux finds every click of a click train and nothing in a steady tone", "[audio]") {
    std::vector<std::size_t> truth;
    const Track clicks = click_train(truth);
    std::vector<double> x(clicks.channels[0].begin(), clicks.channels[0].end());
    const auto found = detect_onsets(x.data(), x.size(), kRate);
    REQUIRE(found.size() == truth.size());
    for (std::size_t k = 0; k < truth.size(); ++k)
        REQUIRE(std::abs(double(found[k]) - double(truth[k])) <= 0.002 * kRate);
    const Track tone = vibrato_tone(88200);
    std::vector<double> y(tone.channels[0].begin(), tone.channels[0].end());
    REQUIRE(detect_onsets(y.data(), y.size(), kRate).empty());
}

TEST_CASE("a click train keeps 12 clicks, none doubled, each within 10 ms of map(t)", "[audio]") {
    std::vector<std::size_t> truth;
    const Track in = click_train(truth);
    for (double r : {0.5, 0.75, 1.5, 2.0, 4.0}) {
        INFO("r = " << r);
        const Stretched s = stretch(in, r);
        REQUIRE(s.out.frames() == static_cast<std::size_t>(std::llround(r * in.frames())));
        const auto e = events(s.out.channels[0], 0.4, static_cast<std::size_t>(0.02 * kRate));
        REQUIRE(e.size() == truth.size());
        for (std::size_t k = 0; k < truth.size(); ++k)
            REQUIRE(std::abs(double(e[k]) - r * double(truth[k])) <= 0.010 * kRate);
    }
}

TEST_CASE("the adaptive warp gives the exact length, no NaN and no clipping, 0.25 to 4", "[audio]") {
    Track in = vibrato_tone(66150);
    float peak_in = 0.0f;
    for (float v : in.channels[0]) peak_in = std::max(peak_in, std::abs(v));
    for (float& v : in.channels[0]) v *= 0.85f / peak_in;  // 1.4 dB of headroom
    for (double r : {0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 2.0, 3.0, 4.0}) {
        INFO("r = " << r);
        const Stretched s = stretch(in, r);
        REQUIRE(check_plan(s.plan).empty());
        REQUIRE(s.out.frames() == static_cast<std::size_t>(std::llround(r * in.frames())));
        float peak = 0.0f;
        for (float v : s.out.channels[0]) {
            REQUIRE(std::isfinite(v));
            peak = std::max(peak, std::abs(v));
        }
        // Every join stays within a few samples of a whole period, so the output peaks where
        // the input does (the old exact-length correction moved one jump by a third of a
        // period and peaked at 1.10); a full-scale output would clip.
        REQUIRE(peak <= 0.9f);
    }
}

TEST_CASE("a harmonic tone is cut into windows of one pitch period", "[audio]") {
    const Track in = vibrato_tone(44100);
    const AudioAnalysis a = analyse_audio(in);
    std::size_t near_period = 0, inner = 0;
    for (std::size_t j = 1; j + 1 < a.partition.window_count(); ++j, ++inner)
        near_period += std::abs(double(a.partition.length(j)) - 200.0) <= 6.0 ? 1 : 0;
    REQUIRE(near_period >= inner * 9 / 10);
}

TEST_CASE("a compressed vibrato tone's joins stay on whole periods up to the section's end", "[audio]") {
    // The diffusion may leave a span half a window plus its choice reach off its landing;
    // taken up a frame per jump, the sub-sample landing undid each frame and carried it as a
    // drift that had to come back before the end, every join then a sample or more off its
    // period (the pitch sharp by some cents). Whole windows are dropped first.
    const std::size_t n = 132300;
    const Track in = vibrato_tone(n);
    std::vector<double> cycles(n);  // the tone's phase in cycles after each sample
    double sum = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        const double f0 = 220.0 * std::pow(2.0, 30.0 / 1200.0 * std::sin(2 * kPi * 5.0 * i / kRate));
        cycles[i] = sum += f0 / kRate;
    }
    auto phase_at = [&](double x) {
        const std::size_t i = std::min<std::size_t>(static_cast<std::size_t>(x), n - 2);
        return cycles[i] + (x - static_cast<double>(i)) * (cycles[i + 1] - cycles[i]);
    };
    for (double r : {0.5, 0.6}) {
        INFO("r = " << r);
        const Stretched s = stretch(in, r);
        REQUIRE(s.out.frames() == static_cast<std::size_t>(std::llround(r * n)));
        double total = 0.0, worst = 0.0;
        std::size_t joins = 0;
        for (std::size_t k = 1; k < s.plan.windows.size(); ++k) {
            if (!s.plan.is_jump(k)) continue;
            const OutputWindow& a = s.plan.windows[k - 1];
            const OutputWindow& b = s.plan.windows[k];
            const double from = static_cast<double>(a.in_begin + a.length) + a.offset;
            const double to = static_cast<double>(b.in_begin) + b.offset;
            const double d = phase_at(to) - phase_at(from);
            const double period =
                1.0 / (cycles[static_cast<std::size_t>(from)] - cycles[static_cast<std::size_t>(from) - 1]);
            const double off = std::abs(d - std::round(d)) * period;  // frames off a whole period
            total += off;
            worst = std::max(worst, off);
            ++joins;
        }
        REQUIRE(joins > 100);
        CAPTURE(total / joins, worst);
        REQUIRE(total / joins < 0.25);
        REQUIRE(worst < 1.0);
    }
}

TEST_CASE("stretched noise has no short-lag periodicity (no buzz)", "[audio]") {
    std::mt19937 rng(9);
    std::normal_distribution<float> g(0.0f, 0.1f);
    Track in = make_track(1, 88200, kRate);
    for (float& v : in.channels[0]) v = g(rng);
    for (double r : {2.0, 4.0}) {
        INFO("r = " << r);
        const Stretched s = stretch(in, r);
        const std::vector<float>& y = s.out.channels[0];
        double e0 = 0.0;
        for (float v : y) e0 += double(v) * v;
        // Normalised autocorrelation at every lag from 1 ms to 20 ms stays small.
        double worst = 0.0;
        for (std::size_t lag = 44; lag <= 882; ++lag) {
            double c = 0.0;
            for (std::size_t i = 0; i + lag < y.size(); ++i) c += double(y[i]) * y[i + lag];
            worst = std::max(worst, c / e0);
        }
        REQUIRE(worst < 0.2);
    }
}

namespace {

// Median and largest, over 100 ms blocks (every fourth), of the block's highest normalised
// correlation with itself delayed by 2 ms to 50 ms: a short window repeated back to back shows
// as a peak near 1 at its length.
std::pair<double, double> local_periodicity(const std::vector<float>& y) {
    const std::size_t block = 4410, lo = 88, hi = 2205;
    std::vector<double> peaks;
    for (std::size_t s = 0; s + block + hi <= y.size(); s += 4 * block) {
        double ea = 0.0;
        for (std::size_t i = 0; i < block; ++i) ea += double(y[s + i]) * y[s + i];
        double best = 0.0;
        for (std::size_t lag = lo; lag <= hi; ++lag) {
            double c = 0.0, eb = 0.0;
            for (std::size_t i = 0; i < block; ++i) {
                c += double(y[s + i]) * y[s + lag + i];
                eb += double(y[s + lag + i]) * y[s + lag + i];
            }
            if (ea > 0.0 && eb > 0.0) best = std::max(best, c / std::sqrt(ea * eb));
        }
        peaks.push_back(best);
    }
    std::sort(peaks.begin(), peaks.end());
    return {peaks[peaks.size() / 2], peaks.back()};
}

}  // namespace

TEST_CASE("white noise stretched x4 repeats nothing within 50 ms (no buzz)", "[audio]") {
    std::mt19937 rng(9);
    std::normal_distribution<float> g(0.0f, 0.1f);
    Track in = make_track(1, 88200, kRate);
    for (float& v : in.channels[0]) v = g(rng);
    const auto [in_median, in_max] = local_periodicity(in.channels[0]);
    for (double r : {3.5, 4.0}) {
        INFO("r = " << r);
        const Stretched s = stretch(in, r);
        REQUIRE(s.out.frames() == static_cast<std::size_t>(std::llround(r * in.frames())));
        const auto [median, max] = local_periodicity(s.out.channels[0]);
        // Repeating each 20-45 ms noise window back to back gave a median of 0.65 and a
        // largest of 1.0 (the input: 0.05 and 0.06).
        REQUIRE(median <= in_median + 0.05);
        REQUIRE(max <= in_max + 0.2);
    }
}

TEST_CASE("a stereo image keeps its inter-channel delay through the adaptive warp", "[audio]") {
    const std::size_t n = 66150;
    const Track centre = vibrato_tone(n + 13);
    Track in = make_track(2, n, kRate);
    std::mt19937 rng(4);
    std::normal_distribution<float> g(0.0f, 0.02f);
    for (std::size_t i = 0; i < n; ++i) {
        in.channels[0][i] = centre.channels[0][i + 13] + g(rng);
        in.channels[1][i] = centre.channels[0][i] + g(rng);
    }
    for (double r : {0.75, 1.5}) {
        const Stretched s = stretch(in, r);
        int best_lag = 0;
        double best = -1e300;
        for (int lag = -40; lag <= 40; ++lag) {
            double c = 0.0;
            for (std::size_t i = 100; i + 100 < s.out.frames(); ++i)
                c += double(s.out.channels[0][i]) * s.out.channels[1][i + lag];
            if (c > best) {
                best = c;
                best_lag = lag;
            }
        }
        REQUIRE(best_lag == 13);
    }
}

namespace {

// Energy of y outside the best-fitting sinusoid of frequency f (cycles per sample), relative to
// y's energy, over blocks of 2048 (a join's phase step leaves energy off the sinusoid).
double off_sine_share(const std::vector<float>& y, double f, std::size_t from, std::size_t to) {
    double off = 0.0, total = 0.0;
    for (std::size_t s = from; s + 2048 <= to; s += 2048) {
        double sc = 0.0, cc = 0.0, ss = 0.0, e = 0.0;
        for (std::size_t i = 0; i < 2048; ++i) {
            const double c = std::cos(2 * kPi * f * double(s + i)),
                         sn = std::sin(2 * kPi * f * double(s + i));
            cc += y[s + i] * c;
            ss += y[s + i] * sn;
            e += double(y[s + i]) * y[s + i];
        }
        sc = (cc * cc + ss * ss) / 1024.0;  // energy of the fitted sinusoid over the block
        off += std::max(0.0, e - sc);
        total += e;
    }
    return off / total;
}

}  // namespace

TEST_CASE("jumps land between samples: a tone whose period is not whole stretches without phase steps",
          "[audio]") {
    // 2 kHz: a period of 22.05 samples, so whole-sample jumps of a few periods are 0.3 off.
    const std::size_t n = 66150;
    const double f = 2000.0 / kRate;
    Track in = make_track(1, n, kRate);
    for (std::size_t i = 0; i < n; ++i)
        in.channels[0][i] = static_cast<float>(0.5 * std::sin(2 * kPi * f * i));
    for (double r : {0.75, 1.5}) {
        INFO("r = " << r);
        const std::size_t m = static_cast<std::size_t>(std::llround(r * n));
        AudioAnalysis a = analyse_audio(in);
        REQUIRE(a.planner.subsample_joins);
        const TimeMap map = TimeMap::from_factor(r, in.seconds());
        const Plan sub = plan_warp(a.partition, a.cost, map, in.rate, m, a.planner);
        std::size_t shifted = 0;
        for (const OutputWindow& s : sub.windows) shifted += s.offset != 0.0 ? 1 : 0;
        REQUIRE(shifted > sub.windows.size() / 2);
        a.planner.subsample_joins = false;
        const Plan whole = plan_warp(a.partition, a.cost, map, in.rate, m, a.planner);
        const Track y_sub = apply_plan(in, sub), y_whole = apply_plan(in, whole);
        REQUIRE(y_sub.frames() == m);
        // The output is one sinusoid only up to a phase that may drift; compare block by block.
        const double e_sub = off_sine_share(y_sub.channels[0], f, 4096, m - 4096);
        const double e_whole = off_sine_share(y_whole.channels[0], f, 4096, m - 4096);
        CAPTURE(e_sub, e_whole);
        REQUIRE(e_sub < 1e-3);
        REQUIRE(e_sub < 0.02 * e_whole);
    }
}

TEST_CASE("a clean high tone gets windows of a few periods under 3 ms", "[audio]") {
    const std::size_t n = 44100;
    Track in = make_track(1, n, kRate);
    for (std::size_t i = 0; i < n; ++i)
        in.channels[0][i] = static_cast<float>(0.5 * std::sin(2 * kPi * 3600.0 * i / kRate));
    const AudioAnalysis a = analyse_audio(in);
    std::vector<std::size_t> lengths;
    for (std::size_t j = 1; j + 1 < a.partition.window_count(); ++j) lengths.push_back(a.partition.length(j));
    std::sort(lengths.begin(), lengths.end());
    REQUIRE(lengths[lengths.size() / 2] < 132);  // 3 ms
    REQUIRE(lengths.front() >= 44);              // 1 ms
}

TEST_CASE("a chord whose notes realign only after 15 ms gets windows of that period", "[audio]") {
    // C4, E4 and G4, equal-tempered, five harmonics each: within the period search's usual
    // reach (15 ms) no lag brings all three notes back at once, so without the loose-match
    // search the chord is cut like noise; they realign near 15.29 ms (a C2 period, 674 frames),
    // which the loose-match search finds.
    Track in = make_track(1, 44100, kRate);
    for (std::size_t i = 0; i < in.frames(); ++i) {
        double v = 0.0;
        for (const double f : {261.63, 329.63, 392.00})
            for (int k = 1; k <= 5; ++k) v += std::sin(2 * kPi * k * f * i / kRate) / (k * 3.0);
        in.channels[0][i] = static_cast<float>(0.3 * v);
    }
    auto share_near_common_period = [&](const AudioAnalysisParams& params) {
        const AudioAnalysis a = analyse_audio(in, params);
        std::size_t near = 0, inner = 0;
        for (std::size_t j = 1; j + 1 < a.partition.window_count(); ++j, ++inner)
            near += std::abs(double(a.partition.length(j)) - kRate / 65.41) <= 7.0 ? 1 : 0;
        REQUIRE(inner > 10);
        return double(near) / double(inner);
    };
    AudioAnalysisParams usual;
    usual.loose_similarity = -2.0;  // never look further than max_seconds
    CHECK(share_near_common_period(usual) < 0.5);
    CHECK(share_near_common_period(AudioAnalysisParams{}) >= 0.8);
}
