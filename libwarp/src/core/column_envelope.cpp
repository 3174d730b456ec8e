#include "warp/column_envelope.hpp"

#include <algorithm>
#include <utility>

namespace warp {

ColumnEnvelope::ColumnEnvelope(ColumnRanges ranges, bool include_zero)
    : ranges_(std::move(ranges)),
      low_(ranges_.begin.size(), 0.0f),
      high_(ranges_.begin.size(), 0.0f),
      filled_(ranges_.begin.size(), include_zero ? 1 : 0) {
    ranges_.end.resize(ranges_.begin.size(), 0);
}

void ColumnEnvelope::add(const float* samples, std::size_t frames) {
    const std::size_t from = seen_, to = seen_ + frames;
    const std::size_t n = columns();
    for (std::size_t c = first_open_; c < n && ranges_.begin[c] < to; ++c) {
        const std::size_t a = std::max(ranges_.begin[c], from), b = std::min(ranges_.end[c], to);
        if (a >= b) continue;
        const auto [lo, hi] = std::minmax_element(samples + (a - from), samples + (b - from));
        if (!filled_[c]) low_[c] = high_[c] = *lo;
        low_[c] = std::min(low_[c], *lo);
        high_[c] = std::max(high_[c], *hi);
        filled_[c] = 1;
    }
    while (first_open_ < n && ranges_.end[first_open_] <= to) ++first_open_;
    seen_ = to;
}

}  // namespace warp
