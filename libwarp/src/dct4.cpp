#include "warp/dct4.hpp"

#include <kissfft.hh>

#include <cmath>
#include <cstdint>

namespace warp {

namespace {

constexpr double kPi = 3.14159265358979323846;
using cpx = std::complex<double>;

std::size_t largest_prime_factor(std::size_t n) {
    std::size_t largest = 1;
    for (std::size_t p = 2; p * p <= n; ++p)
        while (n % p == 0) { largest = p; n /= p; }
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

bool is_power_of_two(std::size_t n) { return n >= 4 && (n & (n - 1)) == 0; }

// Power-of-two sizes (the onset detector's frames, every Bluestein transform): a bit-reversed
// copy, then the radix-2 stages fused two at a time, so each pass keeps four points in
// registers and the twiddles come from one table. About 3x fewer instructions than KissFFT's
// recursive std::complex butterflies at the onset detector's 512 points.
class Pow2Fft {
public:
    explicit Pow2Fft(std::size_t n) : n_(n), rev_(n), tw_(n / 2) {
        std::size_t bits = 0;
        while ((std::size_t{1} << bits) < n) ++bits;
        rev_[0] = 0;
        for (std::size_t i = 1; i < n; ++i)
            rev_[i] = static_cast<std::uint32_t>((rev_[i >> 1] >> 1) | ((i & 1) << (bits - 1)));
        // Plans are made per call by some users (one per motion curve), so only the first
        // eighth of the circle is evaluated; the rest follows by exact symmetries:
        // W^k = (-Im W^(n/4-k), -Re W^(n/4-k)) on (n/8, n/4], (Im W^(k-n/4), -Re W^(k-n/4)) beyond.
        const std::size_t q = n / 4, e = n / 8;
        for (std::size_t k = 0; k <= e; ++k)
            tw_[k] = std::polar(1.0, -2.0 * kPi * static_cast<double>(k) / static_cast<double>(n));
        for (std::size_t k = e + 1; k <= q && k < n / 2; ++k) tw_[k] = cpx(-tw_[q - k].imag(), -tw_[q - k].real());
        for (std::size_t k = q + 1; k < n / 2; ++k) tw_[k] = cpx(tw_[k - q].imag(), -tw_[k - q].real());
    }

    // out = DFT(in), forward sign; conj_in/conj_out conjugate on the way in/out (inverse DFT).
    void forward(cpx* out, const cpx* in, bool conj_in = false, bool conj_out = false) const {
        const std::size_t n = n_;
        double* y = reinterpret_cast<double*>(out);
        const double* x = reinterpret_cast<const double*>(in);
        const double* w = reinterpret_cast<const double*>(tw_.data());
        const double s_in = conj_in ? -1.0 : 1.0;
        for (std::size_t i = 0; i < n; ++i) {
            y[2 * i] = x[2 * rev_[i]];
            y[2 * i + 1] = s_in * x[2 * rev_[i] + 1];
        }
        std::size_t h = 1;
        std::size_t levels = 0;
        while ((std::size_t{1} << levels) < n) ++levels;
        if (levels % 2 == 1) {  // one plain radix-2 stage first
            for (std::size_t i = 0; i < n; i += 2) {
                const double ar = y[2 * i], ai = y[2 * i + 1], br = y[2 * i + 2], bi = y[2 * i + 3];
                y[2 * i] = ar + br;
                y[2 * i + 1] = ai + bi;
                y[2 * i + 2] = ar - br;
                y[2 * i + 3] = ai - bi;
            }
            h = 2;
        }
        // Stages of span h and 2h in one pass over blocks of 4h:
        // w1 = W_{2h}^j, w2 = W_{4h}^j, and W_{4h}^{j+h} = -i w2.
        for (; h < n; h *= 4) {
            const std::size_t s1 = n / (2 * h), s2 = n / (4 * h);  // table strides
            for (std::size_t base = 0; base < n; base += 4 * h) {
                double* p = y + 2 * base;
                for (std::size_t j = 0; j < h; ++j) {
                    const double w1r = w[2 * j * s1], w1i = w[2 * j * s1 + 1];
                    const double w2r = w[2 * j * s2], w2i = w[2 * j * s2 + 1];
                    double* a = p + 2 * j;
                    double* b = a + 2 * h;
                    double* c = b + 2 * h;
                    double* d = c + 2 * h;
                    const double tbr = w1r * b[0] - w1i * b[1], tbi = w1r * b[1] + w1i * b[0];
                    const double tdr = w1r * d[0] - w1i * d[1], tdi = w1r * d[1] + w1i * d[0];
                    const double a1r = a[0] + tbr, a1i = a[1] + tbi;
                    const double b1r = a[0] - tbr, b1i = a[1] - tbi;
                    const double c1r = c[0] + tdr, c1i = c[1] + tdi;
                    const double d1r = c[0] - tdr, d1i = c[1] - tdi;
                    const double tcr = w2r * c1r - w2i * c1i, tci = w2r * c1i + w2i * c1r;
                    const double ur = w2r * d1r - w2i * d1i, ui = w2r * d1i + w2i * d1r;  // w2 d1
                    const double tdr2 = ui, tdi2 = -ur;                                   // -i w2 d1
                    a[0] = a1r + tcr;
                    a[1] = a1i + tci;
                    c[0] = a1r - tcr;
                    c[1] = a1i - tci;
                    b[0] = b1r + tdr2;
                    b[1] = b1i + tdi2;
                    d[0] = b1r - tdr2;
                    d[1] = b1i - tdi2;
                }
            }
        }
        if (conj_out)
            for (std::size_t i = 0; i < n; ++i) y[2 * i + 1] = -y[2 * i + 1];
    }

private:
    std::size_t n_;
    std::vector<std::uint32_t> rev_;
    std::vector<cpx> tw_;  // W_n^k = e^{-2 pi i k / n}, k < n/2
};

}  // namespace

struct Fft::Impl {
    std::size_t n = 0;
    bool bluestein = false;
    bool pow2 = false;                  // n a power of two: Pow2Fft instead of KissFFT
    kissfft<double> direct;             // size n, neither Bluestein nor a power of two
    std::unique_ptr<Pow2Fft> fast;      // size n (pow2) or m (Bluestein: forward and inverse)
    std::size_t m = 0;
    std::vector<cpx> chirp;             // e^{-i pi k^2 / n}, size n
    std::vector<cpx> kernel_spectrum;   // FFT of the conjugate chirp, size m
    mutable std::vector<cpx> work, work2;

    explicit Impl(std::size_t size)
        : n(size),
          bluestein(size > 1 && largest_prime_factor(size) > kMaxDirectPrime),
          pow2(!bluestein && is_power_of_two(size)),
          direct(bluestein || pow2 ? 1 : (size ? size : 1), false) {
        if (pow2) fast = std::make_unique<Pow2Fft>(n);
        if (!bluestein) return;
        m = next_power_of_two(2 * n - 1);
        fast = std::make_unique<Pow2Fft>(m);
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
        fast->forward(kernel_spectrum.data(), kernel.data());
        work.resize(m);
        work2.resize(m);
    }

    void forward(cpx* out, const cpx* in) const {
        if (pow2) {
            fast->forward(out, in);
            return;
        }
        if (!bluestein) {
            direct.transform(in, out);
            return;
        }
        // X[k] = conj-chirp-free form: X[k] = c[k] sum_j (x[j] c[j]) conj(c[k - j]).
        for (std::size_t j = 0; j < n; ++j) work[j] = in[j] * chirp[j];
        for (std::size_t j = n; j < m; ++j) work[j] = cpx(0.0, 0.0);
        fast->forward(work2.data(), work.data());
        for (std::size_t j = 0; j < m; ++j) work2[j] *= kernel_spectrum[j];
        // Unscaled inverse DFT = conj(DFT(conj(x))).
        fast->forward(work.data(), work2.data(), true, true);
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
Dct4::Dct4(std::size_t length)
    : length_(length), fft_(length % 2 == 0 ? length / 2 : 2 * length) {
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
        for (std::size_t n = 0; n < length; ++n)
            sum += in[n] * std::cos(pi / L * (n + 0.5L) * (m + 0.5L));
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
