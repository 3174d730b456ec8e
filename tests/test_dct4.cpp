// The fast DCT-IV and FFT against their plain formulas.
#include <catch2/catch.hpp>

#include <cmath>
#include <complex>
#include <random>
#include <vector>

#include "core/dct4.hpp"

using warp::Dct4;

namespace {

std::vector<double> random_vector(std::size_t n, unsigned seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> g(0.0, 1.0);
    std::vector<double> v(n);
    for (double& x : v) x = g(rng);
    return v;
}

double max_abs_diff(const std::vector<double>& a, const std::vector<double>& b) {
    double m = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) m = std::max(m, std::abs(a[i] - b[i]));
    return m;
}

}  // namespace

TEST_CASE("DCT-IV matches the direct formula for every length 1..130 and for primes", "[dct4]") {
    std::vector<std::size_t> lengths;
    for (std::size_t L = 1; L <= 130; ++L) lengths.push_back(L);
    for (std::size_t L : {197u, 211u, 256u, 509u, 1021u, 1024u, 1031u, 1500u, 2003u}) lengths.push_back(L);
    for (std::size_t L : lengths) {
        const std::vector<double> x = random_vector(L, static_cast<unsigned>(L));
        std::vector<double> fast(L), direct(L);
        Dct4(L).transform(fast.data(), x.data());
        warp::dct4_direct(direct.data(), x.data(), L);
        INFO("L = " << L);
        REQUIRE(max_abs_diff(fast, direct) <= 1e-11 * std::sqrt(static_cast<double>(L)));
    }
}

TEST_CASE("DCT-IV is its own inverse and preserves energy", "[dct4]") {
    for (std::size_t L : {2u, 7u, 64u, 115u, 997u, 1000u}) {
        const std::vector<double> x = random_vector(L, 7);
        std::vector<double> y(L), z(L);
        Dct4 dct(L);
        dct.transform(y.data(), x.data());
        dct.transform(z.data(), y.data());
        double ex = 0, ey = 0;
        for (std::size_t i = 0; i < L; ++i) {
            ex += x[i] * x[i];
            ey += y[i] * y[i];
        }
        INFO("L = " << L);
        REQUIRE(max_abs_diff(x, z) <= 1e-12);
        REQUIRE(std::abs(ex - ey) <= 1e-12 * ex);
    }
}

TEST_CASE("FFT with a large prime factor (Bluestein) matches the plain DFT", "[dct4][fft]") {
    for (std::size_t n : {1u, 2u, 5u, 37u, 74u, 211u, 422u, 1031u}) {
        const std::vector<double> re = random_vector(n, 3), im = random_vector(n, 4);
        std::vector<std::complex<double>> in(n), out(n);
        for (std::size_t i = 0; i < n; ++i) in[i] = {re[i], im[i]};
        warp::Fft(n).forward(out.data(), in.data());
        double err = 0.0;
        for (std::size_t k = 0; k < n; ++k) {
            std::complex<long double> sum = 0;
            for (std::size_t j = 0; j < n; ++j) {
                const long double phase = -2.0L * 3.141592653589793238462643383279502884L *
                                          static_cast<long double>((j * k) % n) / static_cast<long double>(n);
                sum += std::complex<long double>(in[j].real(), in[j].imag()) *
                       std::complex<long double>(std::cos(phase), std::sin(phase));
            }
            err = std::max(err, static_cast<double>(
                                    std::abs(sum - std::complex<long double>(out[k].real(), out[k].imag()))));
        }
        INFO("n = " << n);
        REQUIRE(err <= 1e-10 * std::sqrt(static_cast<double>(n)));
    }
}

// Power-of-two sizes take their own radix-2x2 path (odd and even numbers of stages).
TEST_CASE("FFT of power-of-two sizes matches the plain DFT", "[dct4][fft]") {
    for (std::size_t n : {4u, 8u, 16u, 32u, 64u, 128u, 256u, 512u, 1024u, 2048u}) {
        const std::vector<double> re = random_vector(n, 5), im = random_vector(n, 6);
        std::vector<std::complex<double>> in(n), out(n);
        for (std::size_t i = 0; i < n; ++i) in[i] = {re[i], im[i]};
        warp::Fft(n).forward(out.data(), in.data());
        double err = 0.0;
        for (std::size_t k = 0; k < n; ++k) {
            std::complex<long double> sum = 0;
            for (std::size_t j = 0; j < n; ++j) {
                const long double phase = -2.0L * 3.141592653589793238462643383279502884L *
                                          static_cast<long double>((j * k) % n) / static_cast<long double>(n);
                sum += std::complex<long double>(in[j].real(), in[j].imag()) *
                       std::complex<long double>(std::cos(phase), std::sin(phase));
            }
            err = std::max(err, static_cast<double>(
                                    std::abs(sum - std::complex<long double>(out[k].real(), out[k].imag()))));
        }
        INFO("n = " << n);
        REQUIRE(err <= 1e-12 * std::sqrt(static_cast<double>(n)));
    }
}
