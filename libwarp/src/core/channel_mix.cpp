#include "warp/channel_mix.hpp"

#include <algorithm>

#include "warp/cycle.hpp"

namespace warp {

std::vector<float> mono_mix(const Track& track) {
    std::vector<float> mono(track.frames(), 0.0f);
    const float scale = 1.0f / static_cast<float>(std::max<std::size_t>(1, track.channel_count()));
    for (const auto& channel : track.channels)
        for (std::size_t i = 0; i < mono.size(); ++i) mono[i] += channel[i] * scale;
    return mono;
}

std::vector<double> mean_autocorrelation(const Track& track, const std::vector<std::size_t>& channels) {
    std::vector<double> sum(track.frames(), 0.0);
    std::size_t used = 0;
    for (std::size_t c : channels) {
        const auto rho = autocorrelation(track.channels[c].data(), track.frames());
        if (rho.empty() || rho[0] < 0.5) continue;
        for (std::size_t k = 0; k < sum.size(); ++k) sum[k] += rho[k];
        ++used;
    }
    for (double& v : sum) v /= std::max<std::size_t>(1, used);
    return sum;
}

}  // namespace warp
