#include "core/dct4.hpp"

#include <kissfft.hh>

#include <cmath>

namespace warp {

namespace {

constexpr double kPi = 3.14159265358979323846;
using cpx = std::complex<double>;

std::size_t largest_prime_factor(std::size_t n) {
    std::size_t largest = 1;
    for (std::size_t p = 2; p * p <= n; ++p)
        while (n % p == 0) {
            largest = p;
            n /= p;
        }
    return n > 1 ? n : largest;
}

std::size_t next_power_of_two(std::size_t n) {
    std::size_t p = 1;
    while (p < n) p <<= 1;
    return p;
}

// KissFFT's generic butterfly costs O(p) per point for a prime factor p; past this size
// Bluestein's algorithm (three power-of-two FFTs) is cheaper.
constexpr std::size_t kMaxDirectPrime = 31;

}  // namespace

struct Fft::Impl {
    std::size_t n = 0;
    bool bluestein = false;
    kissfft<double> direct;   // size n (direct) or m (Bluestein)
    kissfft<double> inverse;  // size m, Bluestein only
    std::size_t m = 0;
    std::vector<cpx> chirp;            // e^{-i pi k^2 / n}, size n
    std::vector<cpx> kernel_spectrum;  // FFT of the conjugate chirp, size m
    mutable std::vector<cpx> work, work2;

    explicit Impl(std::size_t size)
        : n(size),
          bluestein(size > 1 && largest_prime_factor(size) > kMaxDirectPrime),
          direct(bluestein ? next_power_of_two(2 * size - 1) : (size ? size : 1), false),
          inverse(bluestein ? next_power_of_two(2 * size - 1) : 1, true) {
        if (!bluestein) return;
        m = next_power_of_two(2 * n - 1);
        chirp.resize(n);
        for (std::size_t k = 0; k < n; ++k) {
            // k^2 mod 2n keeps the phase argument small, so the chirp stays accurate for large n.
            const std::size_t k2 = (k * k) % (2 * n);
            chirp[k] = std::polar(1.0, -kPi * static_cast<double>(k2) / static_cast<double>(n));
        }
        std::vector<cpx> kernel(m, cpx(0.0, 0.0));
        kernel[0] = std::conj(chirp[0]);
        for (std::size_t k = 1; k < n; ++k) kernel[k] = kernel[m - k] = std::conj(chirp[k]);
        kernel_spectrum.resize(m);
        direct.transform(kernel.data(), kernel_spectrum.data());
        work.resize(m);
        work2.resize(m);
    }

    void forward(cpx* out, const cpx* in) const {
        if (!bluestein) {
            direct.transform(in, out);
            return;
        }
        // X[k] = conj-chirp-free form: X[k] = c[k] sum_j (x[j] c[j]) conj(c[k - j]).
        for (std::size_t j = 0; j < n; ++j) work[j] = in[j] * chirp[j];
        for (std::size_t j = n; j < m; ++j) work[j] = cpx(0.0, 0.0);
        direct.transform(work.data(), work2.data());
        for (std::size_t j = 0; j < m; ++j) work2[j] *= kernel_spectrum[j];
        inverse.transform(work2.data(), work.data());
        const double scale = 1.0 / static_cast<double>(m);
        for (std::size_t k = 0; k < n; ++k) out[k] = work[k] * chirp[k] * scale;
    }
};

Fft::Fft(std::size_t n) : impl_(std::make_unique<Impl>(n)) {}
Fft::~Fft() = default;
Fft::Fft(Fft&&) noexcept = default;
Fft& Fft::operator=(Fft&&) noexcept = default;
std::size_t Fft::size() const { return impl_->n; }
void Fft::forward(cpx* out, const cpx* in) const { impl_->forward(out, in); }

// Even L (derivation in tests/test_dct4.cpp's comment): with c[p] = x[2p] + i x[L-1-2p],
// Y[q] = e^{-i pi (q + 1/4) / L} FFT_{L/2}(c[p] e^{-i pi p / L})[q] gives
// X[2q] = Re Y[q] and X[L-1-2q] = -Im Y[q].
// Odd L: X[m] = Re(e^{-i pi (2m+1) / (4L)} FFT_{2L}(x[n] e^{-i pi n / (2L)})[m]).
Dct4::Dct4(std::size_t length) : length_(length), fft_(length % 2 == 0 ? length / 2 : 2 * length) {
    const double L = static_cast<double>(length);
    const std::size_t n = fft_.size();
    pre_.resize(n);
    post_.resize(length % 2 == 0 ? n : length);
    if (length % 2 == 0) {
        for (std::size_t p = 0; p < n; ++p) pre_[p] = std::polar(1.0, -kPi * p / L);
        for (std::size_t q = 0; q < n; ++q) post_[q] = std::polar(1.0, -kPi * (q + 0.25) / L);
    } else {
        for (std::size_t p = 0; p < n; ++p) pre_[p] = std::polar(1.0, -kPi * p / (2.0 * L));
        for (std::size_t q = 0; q < length; ++q)
            post_[q] = std::polar(1.0, -kPi * (2.0 * q + 1.0) / (4.0 * L));
    }
    a_.resize(n);
    b_.resize(n);
}

void Dct4::transform(double* out, const double* in) const {
    const std::size_t L = length_;
    if (L == 0) return;
    const double scale = std::sqrt(2.0 / static_cast<double>(L));
    const std::size_t n = fft_.size();
    if (L % 2 == 0) {
        for (std::size_t p = 0; p < n; ++p) a_[p] = cpx(in[2 * p], in[L - 1 - 2 * p]) * pre_[p];
        fft_.forward(b_.data(), a_.data());
        for (std::size_t q = 0; q < n; ++q) {
            const cpx y = b_[q] * post_[q];
            out[2 * q] = scale * y.real();
            out[L - 1 - 2 * q] = -scale * y.imag();
        }
    } else {
        for (std::size_t p = 0; p < L; ++p) a_[p] = in[p] * pre_[p];
        for (std::size_t p = L; p < n; ++p) a_[p] = cpx(0.0, 0.0);
        fft_.forward(b_.data(), a_.data());
        for (std::size_t q = 0; q < L; ++q) out[q] = scale * (b_[q] * post_[q]).real();
    }
}

void dct4_direct(double* out, const double* in, std::size_t length) {
    const long double L = static_cast<long double>(length);
    const long double pi = 3.141592653589793238462643383279502884L;
    std::vector<long double> result(length);
    for (std::size_t m = 0; m < length; ++m) {
        long double sum = 0;
        for (std::size_t n = 0; n < length; ++n) sum += in[n] * std::cos(pi / L * (n + 0.5L) * (m + 0.5L));
        result[m] = sum * std::sqrt(2.0L / L);
    }
    for (std::size_t m = 0; m < length; ++m) out[m] = static_cast<double>(result[m]);
}

const Dct4& Dct4Cache::plan(std::size_t length) {
    if (length >= plans_.size()) plans_.resize(length + 1);
    if (!plans_[length]) plans_[length] = std::make_unique<Dct4>(length);
    return *plans_[length];
}

}  // namespace warp
