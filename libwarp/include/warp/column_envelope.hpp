#pragma once
// A waveform reduced to what a picture of it shows: the lowest and highest sample under each
// pixel column, gathered block by block as the samples arrive. A plot of a file of any length
// holds one pair per column, never the file.
#include <cstddef>
#include <vector>

namespace warp {

// Column c covers the samples [begin[c], end[c]) of the stream. Both lists ascend (neither
// ever goes down from one column to the next); neighbours may share samples, and a column may
// be empty (begin >= end) or reach past the stream's end.
struct ColumnRanges {
    std::vector<std::size_t> begin, end;
};

class ColumnEnvelope {
public:
    // include_zero: every column's range starts as [0, 0], as a strip drawn about its centre
    // line shows a silent column; otherwise a column holds only what fell in it.
    explicit ColumnEnvelope(ColumnRanges ranges, bool include_zero = false);

    // The stream's next `frames` samples (after every sample added before).
    void add(const float* samples, std::size_t frames);

    std::size_t columns() const { return ranges_.begin.size(); }
    // Whether any sample fell in column c (always true with include_zero).
    bool filled(std::size_t c) const { return filled_[c] != 0; }
    const std::vector<float>& low() const { return low_; }    // columns() values
    const std::vector<float>& high() const { return high_; }  // columns() values
    std::size_t samples_seen() const { return seen_; }

private:
    ColumnRanges ranges_;
    std::vector<float> low_, high_;
    std::vector<char> filled_;
    std::size_t seen_ = 0;
    std::size_t first_open_ = 0;  // the first column whose range ends after the samples seen
};

}  // namespace warp
