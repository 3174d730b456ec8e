#pragma once
// Orthonormal DCT-IV of any length L >= 1 in O(L log L):
//   X[m] = sqrt(2/L) sum_n x[n] cos(pi/L (n + 1/2)(m + 1/2)).
// It is its own inverse. Even L: one complex FFT of L/2 points with pre- and post-twiddles;
// odd L: one complex FFT of 2L points. FFT sizes with a large prime factor go through
// Bluestein's chirp-z algorithm, so no length degrades to O(L^2).
#include <complex>
#include <cstddef>
#include <memory>
#include <vector>

namespace warp {

// Complex DFT of one size, forward (e^{-2 pi i nk/N}) and unscaled. Owns all its tables.
class Fft {
public:
    explicit Fft(std::size_t n);
    ~Fft();
    Fft(Fft&&) noexcept;
    Fft& operator=(Fft&&) noexcept;
    Fft(const Fft&) = delete;
    Fft& operator=(const Fft&) = delete;

    std::size_t size() const;
    // out[k] = sum_n in[n] e^{-2 pi i n k / N}; both of size N; in and out may not alias.
    void forward(std::complex<double>* out, const std::complex<double>* in) const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

class Dct4 {
public:
    explicit Dct4(std::size_t length);
    std::size_t length() const { return length_; }
    // out: L coefficients; in: L samples. May alias. Not thread-safe (uses scratch buffers).
    void transform(double* out, const double* in) const;

private:
    std::size_t length_;
    Fft fft_;
    std::vector<std::complex<double>> pre_, post_;
    mutable std::vector<std::complex<double>> a_, b_;
};

// The plain O(L^2) formula, in long double: the reference the fast transform is tested against.
void dct4_direct(double* out, const double* in, std::size_t length);

// One Dct4 per length, built on first use.
class Dct4Cache {
public:
    const Dct4& plan(std::size_t length);

private:
    std::vector<std::unique_ptr<Dct4>> plans_;  // indexed by length
};

}  // namespace warp
