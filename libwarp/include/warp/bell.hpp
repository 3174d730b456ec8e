#pragma once
// Bell functions of the lapped cosine transform (design §3): r on [-1, 1] with
// r(t)^2 + r(-t)^2 = 1, r = 0 below -1 and 1 above 1.
#include <cstddef>
#include <vector>

namespace warp {

enum class BellShape {
    Smooth,  // r(t) = sin(pi/4 (1 + sin(pi t / 2))): continuous first derivative at the ends
    Sine,    // r(t) = sin(pi/4 (1 + t)): the sine bell, only continuous
};

double bell_value(BellShape shape, double t);

// r(u) and r(-u) sampled at u = (k + 1/2) / radius, k = 0 .. radius-1: the two weights the fold
// and unfold of design §3 use at distance k from a boundary.
struct BellTable {
    std::size_t radius = 0;
    std::vector<double> rise;  // r(u_k), size radius
    std::vector<double> fall;  // r(-u_k), size radius
};

BellTable make_bell_table(BellShape shape, std::size_t radius);

// Owns one table per radius that is asked for, so a per-window loop never recomputes sines.
class BellCache {
public:
    explicit BellCache(BellShape shape = BellShape::Smooth) : shape_(shape) {}
    const BellTable& table(std::size_t radius);
    BellShape shape() const { return shape_; }

private:
    BellShape shape_;
    std::vector<BellTable> tables_;  // indexed by radius; empty entries not built yet
};

}  // namespace warp
