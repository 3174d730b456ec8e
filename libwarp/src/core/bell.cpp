#include "warp/bell.hpp"

#include <cmath>

namespace warp {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

double bell_value(BellShape shape, double t) {
    if (t <= -1.0) return 0.0;
    if (t >= 1.0) return 1.0;
    // Both satisfy r(t)^2 + r(-t)^2 = 1 because they are sin(pi/4 (1 + s(t))) with s odd.
    const double s = shape == BellShape::Smooth ? std::sin(kPi * t / 2.0) : t;
    return std::sin(kPi / 4.0 * (1.0 + s));
}

BellTable make_bell_table(BellShape shape, std::size_t radius) {
    BellTable table;
    table.radius = radius;
    table.rise.resize(radius);
    table.fall.resize(radius);
    for (std::size_t k = 0; k < radius; ++k) {
        const double u = (static_cast<double>(k) + 0.5) / static_cast<double>(radius);
        table.rise[k] = bell_value(shape, u);
        table.fall[k] = bell_value(shape, -u);
    }
    return table;
}

const BellTable& BellCache::table(std::size_t radius) {
    if (radius >= tables_.size()) tables_.resize(radius + 1);
    BellTable& t = tables_[radius];
    if (t.radius != radius || t.rise.size() != radius) t = make_bell_table(shape_, radius);
    return t;
}

}  // namespace warp
