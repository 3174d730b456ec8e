#include "warp/warp.hpp"

#include <algorithm>
#include <cassert>
#include <cstddef>
#include <vector>

#include "warp/dct4.hpp"
#include "warp/lct.hpp"

namespace warp {

namespace {

// Output bound k sits between output windows k-1 and k. Where the two are neighbours in the
// input and the radius is the input's own, folding and unfolding cancel and the samples are
// copied unchanged; only a jump needs the fold-select-unfold arithmetic.
template <class T>
void join_at_jump(T* out, std::size_t out_bound, const T* in, std::size_t left_end,
                  std::size_t right_begin, const BellTable& bell) {
    // left window continues the input at left_end, right window starts at right_begin.
    // Folded samples: g+[k] from the right window's start, g-[-1-k] from the left window's end.
    const T* p = in + left_end;
    const T* q = in + right_begin;
    for (std::size_t k = 0; k < bell.radius; ++k) {
        const std::ptrdiff_t m = -1 - static_cast<std::ptrdiff_t>(k);
        const double g_right = bell.rise[k] * q[k] + bell.fall[k] * q[m];
        const double g_left = bell.rise[k] * p[m] - bell.fall[k] * p[k];
        out[out_bound + k] = static_cast<T>(bell.rise[k] * g_right - bell.fall[k] * g_left);
        out[out_bound - 1 - k] = static_cast<T>(bell.rise[k] * g_left + bell.fall[k] * g_right);
    }
}

}  // namespace

Track apply_plan(const Track& input, const Plan& plan, BellShape shape) {
    assert(check_plan(plan).empty());
    assert(input.frames() == plan.input_frames);
    // Each channel is built by appending its windows (no zero fill first: every output sample
    // is written once by a copy, the joins then rewrite a few around each jump).
    Track out;
    out.rate = input.rate;
    out.channels.resize(input.channel_count());
    BellCache bells(shape);
    for (std::size_t c = 0; c < input.channel_count(); ++c) {
        const float* x = input.channels[c].data();
        std::vector<float>& yc = out.channels[c];
        yc.reserve(plan.output_frames());
        for (const Segment& s : plan.windows) yc.insert(yc.end(), x + s.in_begin, x + s.in_begin + s.length);
        float* y = yc.data();
        std::size_t pos = 0;
        for (std::size_t k = 0; k < plan.windows.size(); ++k) {
            if (plan.is_jump(k) && plan.radii[k] > 0) {
                const Segment& prev = plan.windows[k - 1];
                join_at_jump(y, pos, x, prev.in_begin + prev.length, plan.windows[k].in_begin,
                             bells.table(plan.radii[k]));
            }
            pos += plan.windows[k].length;
        }
    }
    return out;
}

Track apply_plan_via_coefficients(const Track& input, const Plan& plan, BellShape shape) {
    assert(check_plan(plan).empty());
    Track out = make_track(input.channel_count(), plan.output_frames(), input.rate);
    BellCache bells(shape);
    Dct4Cache dcts;
    Partition out_partition;
    out_partition.bounds.push_back(0);
    for (const Segment& s : plan.windows) out_partition.bounds.push_back(out_partition.bounds.back() + s.length);
    out_partition.radii = plan.radii;

    std::vector<double> x(input.frames()), folded, coefficients, image(plan.output_frames());
    for (std::size_t c = 0; c < input.channel_count(); ++c) {
        std::copy(input.channels[c].begin(), input.channels[c].end(), x.begin());
        std::size_t pos = 0;
        for (std::size_t k = 0; k < plan.windows.size(); ++k) {
            const Segment& s = plan.windows[k];
            folded.resize(s.length);
            coefficients.resize(s.length);
            // Each selected window gets the bells of the output bounds it sits between, so
            // neighbours in the output always share a fold.
            lct_fold_window(folded.data(), x.data(), s.in_begin, s.length, plan.radii[k],
                            plan.radii[k + 1], bells);
            const Dct4& dct = dcts.plan(s.length);
            dct.transform(coefficients.data(), folded.data());   // the window's coefficients
            dct.transform(image.data() + pos, coefficients.data());  // and back (self-inverse)
            pos += s.length;
        }
        lct_unfold(image.data(), image.data(), out_partition, bells);
        for (std::size_t i = 0; i < image.size(); ++i) out.channels[c][i] = static_cast<float>(image[i]);
    }
    return out;
}

}  // namespace warp
