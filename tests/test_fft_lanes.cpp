// FloatLanes (libwarp/src/core/fft_lanes.hpp): KissFFT's C++ real transform run on four frames at
// once gives, in every lane, that frame's spectrum as KissFFT's C real transform computes it, to
// float rounding, for a power-of-two size and for one with radix 3 and 5 stages.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstring>
#include <random>
#include <vector>

#include <kissfft/kiss_fftr.h>
#include <kissfft/kissfft.hh>

#include "audio/onset_spectrum_lanes.hpp"
#include "core/fft_lanes.hpp"

using warp::FloatLanes;

TEST_CASE("kissfft on float lanes gives each lane's kiss_fftr spectrum", "[fft_lanes]") {
    for (std::size_t n : {512u, 480u}) {
        constexpr std::size_t L = FloatLanes::kWidth;
        std::mt19937 rng(5);
        std::normal_distribution<float> g(0.0f, 1.0f);
        std::vector<std::vector<float>> frames(L, std::vector<float>(n));
        for (std::size_t f = 0; f < L; ++f)
            for (std::size_t i = 0; i < n; ++i)
                frames[f][i] = (f == 3 ? 0.0f : g(rng)) + std::sin(0.05f * static_cast<float>((f + 1) * i));

        std::vector<FloatLanes> in(n);
        for (std::size_t i = 0; i < n; ++i)
            for (std::size_t f = 0; f < L; ++f) in[i].v[f] = frames[f][i];
        kissfft<FloatLanes> fft(n / 2, false);
        std::vector<std::complex<FloatLanes>> out(n / 2);
        fft.transform_real(in.data(), out.data());

        kiss_fftr_cfg cfg = kiss_fftr_alloc(static_cast<int>(n), 0, nullptr, nullptr);
        REQUIRE(cfg != nullptr);
        std::vector<kiss_fft_cpx> ref(n / 2 + 1);
        for (std::size_t f = 0; f < L; ++f) {
            kiss_fftr(cfg, frames[f].data(), ref.data());
            float largest = 0.0f, worst = 0.0f;
            for (std::size_t k = 0; k <= n / 2; ++k) {
                // Bin n/2 (real) sits in bin 0's imaginary part.
                const std::complex<float> lane =
                    k == 0       ? std::complex<float>(out[0].real().v[f], 0.0f)
                    : k == n / 2 ? std::complex<float>(out[0].imag().v[f], 0.0f)
                                 : std::complex<float>(out[k].real().v[f], out[k].imag().v[f]);
                const std::complex<float> want(ref[k].r, ref[k].i);
                largest = std::max(largest, std::abs(want));
                worst = std::max(worst, std::abs(lane - want));
            }
            INFO("n " << n << ", lane " << f);
            REQUIRE(largest > 10.0f);
            REQUIRE(worst <= 1e-5f * largest);
        }
        kiss_fftr_free(cfg);
    }
}

TEST_CASE("the onset band powers on eight AVX2 lanes equal the four-lane ones bit for bit", "[fft_lanes]") {
    // Frame counts that fill the last batch of eight and that leave it partly silent, a
    // power-of-two frame and one with a radix-3 stage (480).
    for (const std::size_t F : {512u, 480u}) {
        for (const std::size_t frames : {1u, 7u, 8u, 33u, 1030u}) {
            const std::size_t H = F / 2, n = (frames - 1) * H + F, bands = (F / 2 + 1 + 7) / 8;
            std::mt19937 rng(static_cast<unsigned>(F + frames));
            std::normal_distribution<double> g(0.0, 0.1);
            std::vector<double> x(n), window(F);
            for (std::size_t i = 0; i < n; ++i)
                x[i] = std::sin(0.013 * static_cast<double>(i) * (1.0 + i / 5000.0)) + g(rng);
            for (std::size_t i = 0; i < F; ++i)
                window[i] = 0.5 - 0.5 * std::cos(2 * 3.14159265358979323846 * (i + 0.5) / F);
            std::vector<float> four(frames * bands, -1.0f), eight(frames * bands, -1.0f);
            warp::band_powers_in_lanes<FloatLanes>(four.data(), x.data(), window.data(), frames, F, H, bands,
                                                   8, kissfft<FloatLanes>(F / 2, false));
            if (!warp::onset_band_powers_avx2(eight.data(), x.data(), window.data(), frames, F, H, bands,
                                              8)) {
                WARN("no AVX2 in this build or on this processor: only the four-lane path runs here");
                return;
            }
            INFO("frame " << F << ", " << frames << " frames");
            CHECK(std::memcmp(four.data(), eight.data(), four.size() * sizeof(float)) == 0);
            CHECK(*std::min_element(four.begin(), four.end()) >= 0.0f);  // every value written
        }
    }
}
