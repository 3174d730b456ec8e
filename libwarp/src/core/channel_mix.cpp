#include "warp/channel_mix.hpp"

#include <algorithm>

#include "warp/cycle.hpp"

namespace warp {

std::vector<float> mono_mix(const Track& track) {
    std::vector<float> mono;
    std::vector<const float*> planar;
    for (const auto& channel : track.channels) planar.push_back(channel.data());
    append_mono_mix(mono, planar.data(), planar.size(), track.frames());
    return mono;
}

void append_mono_mix(std::vector<float>& mono, const float* const* planar, std::size_t channels,
                     std::size_t frames) {
    const float scale = 1.0f / static_cast<float>(std::max<std::size_t>(1, channels));
    const std::size_t at = mono.size();
    mono.resize(at + frames, 0.0f);
    for (std::size_t c = 0; c < channels; ++c)
        for (std::size_t i = 0; i < frames; ++i) mono[at + i] += planar[c][i] * scale;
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
