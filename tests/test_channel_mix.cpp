// warp/channel_mix.hpp: the mono mix and the mean autocorrelation of a group of curves.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "warp/channel_mix.hpp"
#include "warp/cycle.hpp"

namespace {

constexpr double kPi = 3.14159265358979323846;

std::vector<float> sine(std::size_t n, double period) {
    std::vector<float> x(n);
    for (std::size_t i = 0; i < n; ++i) x[i] = static_cast<float>(std::sin(2 * kPi * i / period));
    return x;
}

}  // namespace

TEST_CASE("mono_mix is the mean of the channels, frame by frame", "[channel_mix]") {
    warp::Track t;
    t.rate = 100;
    t.channels = {{1.0f, 2.0f, -4.0f}, {3.0f, 0.0f, 4.0f}};
    CHECK(warp::mono_mix(t) == std::vector<float>{2.0f, 1.0f, 0.0f});
    t.channels.resize(1);
    CHECK(warp::mono_mix(t) == t.channels[0]);  // one channel: itself
    CHECK(warp::mono_mix(warp::Track{}).empty());
}

TEST_CASE("mean_autocorrelation averages the curves that vary and leaves constant ones out",
          "[channel_mix]") {
    warp::Track t;
    t.rate = 30;
    t.channels = {sine(300, 30), std::vector<float>(300, 0.5f), sine(300, 30)};
    const std::vector<double> one = warp::autocorrelation(t.channels[0].data(), 300);
    const std::vector<double> mean = warp::mean_autocorrelation(t, {0, 1, 2});
    REQUIRE(mean.size() == one.size());
    for (std::size_t k = 0; k < one.size(); ++k) CHECK(mean[k] == Approx(one[k]).margin(1e-12));
    // Only constant curves: all zeros, not NaN.
    for (double v : warp::mean_autocorrelation(t, {1})) CHECK(v == 0.0);
}
