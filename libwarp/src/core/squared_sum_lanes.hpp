#pragma once
// Eight sums of squares side by side, two lanes to a register (GCC/Clang vector extension; SSE2
// on plain x86-64), four registers held apart so that each stays a register. One running sum
// waits on each of its additions; eight independent ones keep the adder busy, and each lane adds
// its terms in the order one sum alone would, so the same values (the pose mismatches of
// motion_partition.cpp and the window costs of motion_warp.cpp).
#include <cstddef>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace warp {

typedef double Double2 __attribute__((vector_size(16)));

struct SquaredSumLanes {
    static constexpr std::size_t kLanes = 8;
    Double2 s0 = {}, s1 = {}, s2 = {}, s3 = {};

    // Lane 2k + i gets d_k[i] squared.
    void add(Double2 d0, Double2 d1, Double2 d2, Double2 d3) {
        s0 += d0 * d0;
        s1 += d1 * d1;
        s2 += d2 * d2;
        s3 += d3 * d3;
    }
    double lane(std::size_t l) const {
        const Double2& r = l < 2 ? s0 : l < 4 ? s1 : l < 6 ? s2 : s3;
        return r[l % 2];
    }
};

// p[0..3] as doubles, two to a register (the conversion is exact). GCC turns a generic
// float-to-double vector conversion into one scalar conversion per lane, so SSE2 says it.
inline void load4(Double2& lo, Double2& hi, const float* p) {
#if defined(__SSE2__)
    const __m128 v = _mm_loadu_ps(p);
    lo = reinterpret_cast<Double2>(_mm_cvtps_pd(v));
    hi = reinterpret_cast<Double2>(_mm_cvtps_pd(_mm_movehl_ps(v, v)));
#else
    lo = Double2{p[0], p[1]};
    hi = Double2{p[2], p[3]};
#endif
}

}  // namespace warp
