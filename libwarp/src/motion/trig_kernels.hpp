#pragma once
// sin/cos and atan2 as straight-line polynomials for the per-frame rotation conversions
// (rotation.cpp): no calls and no branches, so a loop over a curve's frames inlines them and
// the compiler may vectorise it; libm's calls were a third of a long motion's stretch.
//
// Accuracy (tests/test_rotation.cpp checks both against long double libm on dense grids):
// sin_cos_kernel within 4e-16 absolute for |x| <= kSinCosKernelBound; atan2_kernel within
// 5e-16 absolute (radians) for any finite y, x. The coefficients are our own least-squares
// fits (relative error of the polynomial part below 2e-17 on the reduced interval; fitted in
// long double on 4,000 Chebyshev nodes) to
//   sin r = r + r^3 P(r^2), cos r = 1 - r^2/2 + r^4 Q(r^2) on |r| <= pi/4,
//   atan t = t + t^3 A(t^2) on |t| <= tan(pi/8).
#include <cmath>
#include <cstdint>

namespace warp {
namespace kernel {

// Beyond this |x| the two-part reduction by pi/2 below is no longer exact enough; callers
// use std::sin / std::cos there (rotation angles in radians are far below it).
constexpr double kSinCosKernelBound = 1e5;

// Inlined into every loop, however long: a call would keep the loop from being vectorised.
#define TFWARP_KERNEL [[gnu::always_inline]] inline

TFWARP_KERNEL void sin_cos_kernel(double x, double& sin_out, double& cos_out) {
    // x = k pi/2 + r, |r| <= pi/4 (plus a hair): pi/2 in two parts, the first of 33 bits, so
    // k x first part is exact for |k| < 2^20 (Cody and Waite's reduction).
    constexpr double kTwoOverPi = 0.6366197723675814;
    constexpr double kPiOver2High = 1.5707963267341256;
    constexpr double kPiOver2Low = 6.077100506506192e-11;
    // Nearest integer by the 1.5 x 2^52 shift (ties to even), below 2^17 here.
    constexpr double kShift = 6755399441055744.0;
    const double k = (x * kTwoOverPi + kShift) - kShift;
    const double r = (x - k * kPiOver2High) - k * kPiOver2Low;
    const double u = r * r;
    const double p =
        -0.1666666666666663 +
        u * (0.0083333333333222136 +
             u * (-0.00019841269829677893 +
                  u * (2.7557313653728397e-06 + u * (-2.5050752898987868e-08 + u * 1.5896526479600063e-10))));
    const double q =
        0.041666666666666595 +
        u * (-0.001388888888887362 +
             u * (2.4801587289210554e-05 + u * (-2.7557314283068197e-07 +
                                                u * (2.0875714820011898e-09 + u * -1.1359249772309334e-11))));
    const double s = r + r * u * p;
    const double c = (1.0 - 0.5 * u) + u * u * q;
    // Quadrant k mod 4: (s, c), (c, -s), (-s, -c), (-c, s).
    const int quadrant = static_cast<int>(k) & 3;
    const double swapped_s = (quadrant & 1) ? c : s;
    const double swapped_c = (quadrant & 1) ? s : c;
    sin_out = (quadrant & 2) ? -swapped_s : swapped_s;
    cos_out = ((quadrant + 1) & 2) ? -swapped_c : swapped_c;
}

// atan2(y, x) in (-pi, pi], the sign of a zero y kept as std::atan2 keeps it; (0, 0) gives 0.
TFWARP_KERNEL double atan2_kernel(double y, double x) {
    constexpr double kPi = 3.141592653589793;
    constexpr double kPiOver2 = 1.5707963267948966;
    constexpr double kPiOver4 = 0.7853981633974483;
    constexpr double kTanPiOver8 = 0.41421356237309503;
    const double ax = std::fabs(x), ay = std::fabs(y);
    const double big = ax > ay ? ax : ay, small = ax > ay ? ay : ax;
    // Every operation unconditional, the choices as selects: a division inside a branch may
    // not be speculated (it could trap), and that would keep loops from being vectorised.
    // t = small / big in [0, 1]; above tan(pi/8), atan t = pi/4 + atan((t - 1) / (t + 1)), the
    // argument then within it: (small - big) / (small + big), one division either way.
    const bool upper = small > kTanPiOver8 * big;
    const double numerator = upper ? small - big : small;
    const double denominator = upper ? small + big : (big > 0.0 ? big : 1.0);
    const double z = numerator / denominator;
    const double u = z * z;
    const double a =
        -0.33333333333333187 +
        u * (0.19999999999951781 +
             u * (-0.14285714280039896 +
                  u * (0.1111111077653536 + u * (-0.090908975785484819 +
                                                 u * (0.076920573110653867 +
                                                      u * (-0.066630736932914422 +
                                                           u * (0.058476846730179277 +
                                                                u * (-0.050384454668894373 +
                                                                     u * (0.038044121565210788 +
                                                                          u * -0.017886172714804607)))))))));
    double angle = (upper ? kPiOver4 : 0.0) + (z + z * u * a);
    angle = ay > ax ? kPiOver2 - angle : angle;
    angle = std::copysign(1.0, x) < 0.0 ? kPi - angle : angle;  // signbit(x), as a select
    return std::copysign(angle, y);
}

}  // namespace kernel
}  // namespace warp
