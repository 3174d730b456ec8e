#pragma once
// Sub-sample peaks: the vertex of the parabola through three equally spaced values, the usual
// refinement of a lag or a time picked on a grid (cycle lags, beat times).
#include <algorithm>
#include <cmath>

namespace warp {

// Offset in [-0.5, 0.5] from the middle sample of the vertex of the parabola through (-1, a),
// (0, b), (1, c); 0 when the three are (nearly) on a line.
inline double parabola_vertex_offset(double a, double b, double c) {
    const double curvature = a - 2.0 * b + c;
    return std::abs(curvature) > 1e-12 ? std::clamp(0.5 * (a - c) / curvature, -0.5, 0.5) : 0.0;
}

}  // namespace warp
