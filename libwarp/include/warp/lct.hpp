#pragma once
// The discrete orthonormal lapped cosine transform over an arbitrary Partition (design §3).
//
// Fold at a boundary a with radius e, for k = 0 .. e-1, u = (k + 1/2) / e:
//   f+[a+k]   = r(u) f[a+k]   + r(-u) f[a-1-k]
//   f-[a-1-k] = r(u) f[a-1-k] - r(-u) f[a+k]
// then an orthonormal DCT-IV of each window. Unfold is the exact inverse of fold.
// The fold touches only samples within a radius of interior boundaries; outer edges are cut.
#include <cstddef>
#include <vector>

#include "warp/bell.hpp"
#include "warp/partition.hpp"

namespace warp {

// Fold a whole signal of p.frames() samples over partition p. out and in may be the same.
template <class T>
void lct_fold(T* out, const T* in, const Partition& p, BellCache& bells);

// Inverse of lct_fold. out and in may be the same.
template <class T>
void lct_unfold(T* out, const T* in, const Partition& p, BellCache& bells);

// Fold one window taken from anywhere in a signal: out[0 .. length) is the folded window
// covering signal[begin .. begin+length), folded with radius_left at its start and
// radius_right at its end. Reads signal[begin - radius_left .. begin + length + radius_right),
// which must lie inside the signal. The warp uses it to give a window bells that match
// whichever window it is joined to in the output.
template <class T>
void lct_fold_window(T* out, const T* signal, std::size_t begin, std::size_t length, std::size_t radius_left,
                     std::size_t radius_right, BellCache& bells);

// The windows x frequencies image of one channel: coefficients[j] holds the DCT-IV of window j
// (length(j) values, coefficient m at frequency (m + 1/2) / (2 length(j)) cycles per sample).
struct LctImage {
    Partition partition;
    std::vector<std::vector<double>> coefficients;
};

LctImage lct_forward(const double* signal, const Partition& p, BellShape shape = BellShape::Smooth);
std::vector<double> lct_inverse(const LctImage& image, BellShape shape = BellShape::Smooth);

}  // namespace warp
