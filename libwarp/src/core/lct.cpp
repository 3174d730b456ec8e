#include "warp/lct.hpp"

#include <algorithm>
#include <cstddef>

#include "core/dct4.hpp"

namespace warp {

namespace {

// Fold one boundary in place: x points at the boundary a (x[k] = f[a+k], x[-1-k] = f[a-1-k]).
template <class T>
void fold_boundary(T* x, const BellTable& bell) {
    for (std::size_t k = 0; k < bell.radius; ++k) {
        const double right = x[k];
        const double left = x[-1 - static_cast<std::ptrdiff_t>(k)];
        x[k] = static_cast<T>(bell.rise[k] * right + bell.fall[k] * left);
        x[-1 - static_cast<std::ptrdiff_t>(k)] = static_cast<T>(bell.rise[k] * left - bell.fall[k] * right);
    }
}

template <class T>
void unfold_boundary(T* x, const BellTable& bell) {
    for (std::size_t k = 0; k < bell.radius; ++k) {
        const double right = x[k];
        const double left = x[-1 - static_cast<std::ptrdiff_t>(k)];
        x[k] = static_cast<T>(bell.rise[k] * right - bell.fall[k] * left);
        x[-1 - static_cast<std::ptrdiff_t>(k)] = static_cast<T>(bell.rise[k] * left + bell.fall[k] * right);
    }
}

}  // namespace

template <class T>
void lct_fold(T* out, const T* in, const Partition& p, BellCache& bells) {
    const std::size_t n = p.frames();
    if (out != in) std::copy(in, in + n, out);
    for (std::size_t j = 1; j + 1 < p.bounds.size(); ++j)
        if (p.radii[j] > 0) fold_boundary(out + p.bounds[j], bells.table(p.radii[j]));
}

template <class T>
void lct_unfold(T* out, const T* in, const Partition& p, BellCache& bells) {
    const std::size_t n = p.frames();
    if (out != in) std::copy(in, in + n, out);
    for (std::size_t j = 1; j + 1 < p.bounds.size(); ++j)
        if (p.radii[j] > 0) unfold_boundary(out + p.bounds[j], bells.table(p.radii[j]));
}

template <class T>
void lct_fold_window(T* out, const T* signal, std::size_t begin, std::size_t length, std::size_t radius_left,
                     std::size_t radius_right, BellCache& bells) {
    std::copy(signal + begin, signal + begin + length, out);
    const T* a = signal + begin;           // a[k] = f[begin + k]
    const T* b = signal + begin + length;  // b[k] = f[end + k]
    if (radius_left > 0) {
        // The right-hand half of a fold at `begin`: f+[a+k] = r(u) f[a+k] + r(-u) f[a-1-k].
        const BellTable& bell = bells.table(radius_left);
        for (std::size_t k = 0; k < radius_left; ++k)
            out[k] =
                static_cast<T>(bell.rise[k] * a[k] + bell.fall[k] * a[-1 - static_cast<std::ptrdiff_t>(k)]);
    }
    if (radius_right > 0) {
        // The left-hand half of a fold at `end`: f-[e-1-k] = r(u) f[e-1-k] - r(-u) f[e+k].
        const BellTable& bell = bells.table(radius_right);
        for (std::size_t k = 0; k < radius_right; ++k)
            out[length - 1 - k] =
                static_cast<T>(bell.rise[k] * b[-1 - static_cast<std::ptrdiff_t>(k)] - bell.fall[k] * b[k]);
    }
}

LctImage lct_forward(const double* signal, const Partition& p, BellShape shape) {
    BellCache bells(shape);
    Dct4Cache dcts;
    std::vector<double> folded(p.frames());
    lct_fold(folded.data(), signal, p, bells);
    LctImage image;
    image.partition = p;
    image.coefficients.resize(p.window_count());
    for (std::size_t j = 0; j < p.window_count(); ++j) {
        image.coefficients[j].resize(p.length(j));
        dcts.plan(p.length(j)).transform(image.coefficients[j].data(), folded.data() + p.begin(j));
    }
    return image;
}

std::vector<double> lct_inverse(const LctImage& image, BellShape shape) {
    const Partition& p = image.partition;
    BellCache bells(shape);
    Dct4Cache dcts;
    std::vector<double> signal(p.frames());
    for (std::size_t j = 0; j < p.window_count(); ++j)
        dcts.plan(p.length(j)).transform(signal.data() + p.begin(j), image.coefficients[j].data());
    lct_unfold(signal.data(), signal.data(), p, bells);
    return signal;
}

template void lct_fold<float>(float*, const float*, const Partition&, BellCache&);
template void lct_fold<double>(double*, const double*, const Partition&, BellCache&);
template void lct_unfold<float>(float*, const float*, const Partition&, BellCache&);
template void lct_unfold<double>(double*, const double*, const Partition&, BellCache&);
template void lct_fold_window<float>(float*, const float*, std::size_t, std::size_t, std::size_t, std::size_t,
                                     BellCache&);
template void lct_fold_window<double>(double*, const double*, std::size_t, std::size_t, std::size_t,
                                      std::size_t, BellCache&);

}  // namespace warp
