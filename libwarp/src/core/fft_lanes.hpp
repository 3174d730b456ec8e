#pragma once
// Floats in lanes that KissFFT's C++ transform (kissfft.hh) takes as its scalar, so that one
// kissfft<FloatLanes> runs KissFFT's own algorithm on several real frames at once, lane f being
// frame f: a 512-sample frame costs about a third of a kiss_fftr call. The lanes never mix: every
// operation is lane by lane (GCC/Clang vector extension). FloatLanes, four lanes, is one SSE2
// register on plain x86-64, so passing one by value is the same on every x86-64 target (eight
// lanes on plain x86-64 are two registers and were measured no faster); the onset detector's
// AVX2 path (onset_spectrum_avx2.cpp) uses eight, one AVX register. `Tag` keeps a width's
// instantiations apart: a type from an unnamed namespace gives them internal linkage, so code
// compiled for AVX2 can never stand in for another file's.
//
// kissfft.hh needs of its scalar: arithmetic with itself and with plain numbers, construction
// from a number, and acos (qualified std::, hence the conversion to float), exp, cos, sin (found
// by argument-dependent lookup in std::complex's exp) for its twiddle factors, which it computes
// from equal lanes. std::complex of a type other than float/double/long double is left
// unspecified by the standard; libstdc++'s and libc++'s generic complex are textbook formulas
// over the scalar's operators, which is all kissfft.hh uses (tests/test_fft_lanes.cpp checks the
// spectra against kiss_fftr's).
#include <cmath>
#include <type_traits>

namespace warp {

// GCC drops vector_size from a typedef whose size depends on a template parameter: one
// specialisation per width.
template <int Width>
struct LaneVector;
template <>
struct LaneVector<4> {
    typedef float type __attribute__((vector_size(16)));
};
template <>
struct LaneVector<8> {
    typedef float type __attribute__((vector_size(32)));
};

template <int Width, class Tag = void>
struct FloatLanesOf {
    static constexpr int kWidth = Width;
    typedef typename LaneVector<Width>::type Vector;
    // Aligned to its size whatever the target: GCC aligns a 32-byte vector to 32 only where AVX
    // is enabled, and the vectors std::vector allocates must suit the AVX2 code's loads.
    alignas(4 * Width) Vector v;

    FloatLanesOf() : v{} {}
    FloatLanesOf(Vector x) : v(x) {}
    template <class A, class = std::enable_if_t<std::is_arithmetic_v<A>>>
    FloatLanesOf(A a) : v{} {
        v += static_cast<float>(a);
    }
    // Only for kissfft.hh's std::acos(scalar(-1)) (pi): every lane holds the same value there.
    operator float() const { return v[0]; }
    FloatLanesOf& operator+=(FloatLanesOf o) {
        v += o.v;
        return *this;
    }
    FloatLanesOf& operator-=(FloatLanesOf o) {
        v -= o.v;
        return *this;
    }
    FloatLanesOf& operator*=(FloatLanesOf o) {
        v *= o.v;
        return *this;
    }
    FloatLanesOf& operator/=(FloatLanesOf o) {
        v /= o.v;
        return *this;
    }
};

using FloatLanes = FloatLanesOf<4>;

#define WARP_LANES template <int W, class T>
#define WARP_L FloatLanesOf<W, T>
WARP_LANES inline WARP_L operator+(WARP_L a, WARP_L b) { return a.v + b.v; }
WARP_LANES inline WARP_L operator-(WARP_L a, WARP_L b) { return a.v - b.v; }
WARP_LANES inline WARP_L operator*(WARP_L a, WARP_L b) { return a.v * b.v; }
WARP_LANES inline WARP_L operator/(WARP_L a, WARP_L b) { return a.v / b.v; }
WARP_LANES inline WARP_L operator-(WARP_L a) { return -a.v; }

// With a plain number on either side (exact matches, so never the float conversion).
template <int W, class T, class A, class = std::enable_if_t<std::is_arithmetic_v<A>>>
inline WARP_L operator*(A a, WARP_L b) {
    return WARP_L(a) * b;
}
template <int W, class T, class A, class = std::enable_if_t<std::is_arithmetic_v<A>>>
inline WARP_L operator*(WARP_L a, A b) {
    return a * WARP_L(b);
}
template <int W, class T, class A, class = std::enable_if_t<std::is_arithmetic_v<A>>>
inline WARP_L operator/(WARP_L a, A b) {
    return a / WARP_L(b);
}
template <int W, class T, class A, class = std::enable_if_t<std::is_arithmetic_v<A>>>
inline WARP_L operator+(WARP_L a, A b) {
    return a + WARP_L(b);
}
template <int W, class T, class A, class = std::enable_if_t<std::is_arithmetic_v<A>>>
inline WARP_L operator-(WARP_L a, A b) {
    return a - WARP_L(b);
}
// std::polar's debug assertion (rho >= 0).
template <int W, class T, class A, class = std::enable_if_t<std::is_arithmetic_v<A>>>
inline bool operator>=(WARP_L a, A b) {
    for (int i = 0; i < W; ++i)
        if (!(a.v[i] >= static_cast<float>(b))) return false;
    return true;
}

// Lane by lane, for the twiddle factors (made once per transform size).
template <int W, class T, class F>
inline WARP_L map_lanes(WARP_L a, F f) {
    WARP_L r;
    for (int i = 0; i < W; ++i) r.v[i] = f(a.v[i]);
    return r;
}
WARP_LANES inline WARP_L cos(WARP_L a) {
    return map_lanes(a, [](float x) { return std::cos(x); });
}
WARP_LANES inline WARP_L sin(WARP_L a) {
    return map_lanes(a, [](float x) { return std::sin(x); });
}
WARP_LANES inline WARP_L exp(WARP_L a) {
    return map_lanes(a, [](float x) { return std::exp(x); });
}
#undef WARP_L
#undef WARP_LANES

}  // namespace warp
