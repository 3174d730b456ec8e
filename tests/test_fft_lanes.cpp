// FloatLanes (libwarp/src/fft_lanes.hpp): KissFFT's C++ real transform run on four frames at
// once gives, in every lane, that frame's spectrum as KissFFT's C real transform computes it, to
// float rounding, for a power-of-two size and for one with radix 3 and 5 stages.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <complex>
#include <random>
#include <vector>

#include <kissfft/kiss_fftr.h>
#include <kissfft/kissfft.hh>

#include "../libwarp/src/fft_lanes.hpp"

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
                const std::complex<float> lane = k == 0       ? std::complex<float>(out[0].real().v[f], 0.0f)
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
