#include "warp/partition.hpp"

#include <algorithm>
#include <string>

namespace warp {

std::string check_partition(const Partition& p, std::size_t n) {
    if (p.bounds.size() < 2) return "a partition needs at least one window";
    if (p.radii.size() != p.bounds.size()) return "a partition needs one radius per bound";
    if (p.bounds.front() != 0 || p.bounds.back() != n)
        return "the partition must cover [0, " + std::to_string(n) + ")";
    if (p.radii.front() != 0 || p.radii.back() != 0) return "the outer radii must be 0";
    for (std::size_t j = 0; j + 1 < p.bounds.size(); ++j) {
        if (p.bounds[j + 1] <= p.bounds[j]) return "window " + std::to_string(j) + " is empty or reversed";
        if (p.radii[j] + p.radii[j + 1] > p.length(j))
            return "the overlap radii of window " + std::to_string(j) + " exceed its length";
    }
    return {};
}

Partition make_partition_from_bounds(std::vector<std::size_t> bounds, std::size_t radius) {
    Partition p;
    p.bounds = std::move(bounds);
    p.radii.assign(p.bounds.size(), 0);
    // Each window gives at most half its length to each of its two folds, so the radii fit.
    for (std::size_t j = 1; j + 1 < p.bounds.size(); ++j) {
        const std::size_t left = p.bounds[j] - p.bounds[j - 1];
        const std::size_t right = p.bounds[j + 1] - p.bounds[j];
        p.radii[j] = std::min({radius, left / 2, right / 2});
    }
    return p;
}

Partition make_uniform_partition(std::size_t n, std::size_t window, std::size_t radius) {
    std::vector<std::size_t> bounds{0};
    if (window == 0) window = n;
    while (n > 0 && bounds.back() + window < n) bounds.push_back(bounds.back() + window);
    if (n > 0) {
        // A remainder shorter than half a window joins the previous window.
        if (bounds.size() > 1 && n - bounds.back() < window / 2) bounds.pop_back();
        bounds.push_back(n);
    }
    return make_partition_from_bounds(std::move(bounds), radius);
}

}  // namespace warp
