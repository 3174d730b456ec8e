#pragma once
// Four floats that KissFFT's C++ transform (kissfft.hh) takes as its scalar, so that one
// kissfft<FloatLanes> runs KissFFT's own algorithm on four real frames at once, lane f being
// frame f: a 512-sample frame costs about a third of a kiss_fftr call. The lanes never mix: every
// operation is lane by lane (GCC/Clang vector extension; one SSE2 register on plain x86-64, so
// passing one by value is the same on every x86-64 target; eight lanes, two registers, measured
// no faster).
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

struct FloatLanes {
    static constexpr int kWidth = 4;
    typedef float Vector __attribute__((vector_size(4 * kWidth)));
    Vector v;

    FloatLanes() : v{} {}
    FloatLanes(Vector x) : v(x) {}
    template <class A, class = std::enable_if_t<std::is_arithmetic_v<A>>>
    FloatLanes(A a) : v{} {
        v += static_cast<float>(a);
    }
    // Only for kissfft.hh's std::acos(scalar(-1)) (pi): every lane holds the same value there.
    operator float() const { return v[0]; }
    FloatLanes& operator+=(FloatLanes o) { v += o.v; return *this; }
    FloatLanes& operator-=(FloatLanes o) { v -= o.v; return *this; }
    FloatLanes& operator*=(FloatLanes o) { v *= o.v; return *this; }
    FloatLanes& operator/=(FloatLanes o) { v /= o.v; return *this; }
};

inline FloatLanes operator+(FloatLanes a, FloatLanes b) { return a.v + b.v; }
inline FloatLanes operator-(FloatLanes a, FloatLanes b) { return a.v - b.v; }
inline FloatLanes operator*(FloatLanes a, FloatLanes b) { return a.v * b.v; }
inline FloatLanes operator/(FloatLanes a, FloatLanes b) { return a.v / b.v; }
inline FloatLanes operator-(FloatLanes a) { return -a.v; }

// With a plain number on either side (exact matches, so never the float conversion).
template <class A, class = std::enable_if_t<std::is_arithmetic_v<A>>>
inline FloatLanes operator*(A a, FloatLanes b) { return FloatLanes(a) * b; }
template <class A, class = std::enable_if_t<std::is_arithmetic_v<A>>>
inline FloatLanes operator*(FloatLanes a, A b) { return a * FloatLanes(b); }
template <class A, class = std::enable_if_t<std::is_arithmetic_v<A>>>
inline FloatLanes operator/(FloatLanes a, A b) { return a / FloatLanes(b); }
template <class A, class = std::enable_if_t<std::is_arithmetic_v<A>>>
inline FloatLanes operator+(FloatLanes a, A b) { return a + FloatLanes(b); }
template <class A, class = std::enable_if_t<std::is_arithmetic_v<A>>>
inline FloatLanes operator-(FloatLanes a, A b) { return a - FloatLanes(b); }
// std::polar's debug assertion (rho >= 0).
template <class A, class = std::enable_if_t<std::is_arithmetic_v<A>>>
inline bool operator>=(FloatLanes a, A b) {
    for (int i = 0; i < FloatLanes::kWidth; ++i)
        if (!(a.v[i] >= static_cast<float>(b))) return false;
    return true;
}

// Lane by lane, for the twiddle factors (made once per transform size).
template <class F>
inline FloatLanes map_lanes(FloatLanes a, F f) {
    FloatLanes r;
    for (int i = 0; i < FloatLanes::kWidth; ++i) r.v[i] = f(a.v[i]);
    return r;
}
inline FloatLanes cos(FloatLanes a) { return map_lanes(a, [](float x) { return std::cos(x); }); }
inline FloatLanes sin(FloatLanes a) { return map_lanes(a, [](float x) { return std::sin(x); }); }
inline FloatLanes exp(FloatLanes a) { return map_lanes(a, [](float x) { return std::exp(x); }); }

}  // namespace warp
