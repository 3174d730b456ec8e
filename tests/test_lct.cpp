// Perfect reconstruction and orthonormality of the lapped cosine transform.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

#include "warp/lct.hpp"

using namespace warp;

namespace {

// Random bounds with windows of 1..120 samples and random radii that fit.
Partition random_partition(std::size_t n, std::mt19937& rng) {
    std::uniform_int_distribution<std::size_t> len(1, 120);
    std::vector<std::size_t> bounds{0};
    while (bounds.back() < n) bounds.push_back(std::min(n, bounds.back() + len(rng)));
    Partition p;
    p.bounds = bounds;
    p.radii.assign(bounds.size(), 0);
    for (std::size_t j = 1; j + 1 < bounds.size(); ++j) {
        const std::size_t room = std::min((bounds[j] - bounds[j - 1]) / 2, (bounds[j + 1] - bounds[j]) / 2);
        p.radii[j] = std::uniform_int_distribution<std::size_t>(0, room)(rng);
    }
    return p;
}

template <class T>
std::vector<T> random_signal(std::size_t n, std::mt19937& rng) {
    std::normal_distribution<double> g(0.0, 1.0);
    std::vector<T> x(n);
    for (T& v : x) v = static_cast<T>(g(rng));
    return x;
}

template <class T>
double relative_error(const std::vector<T>& a, const std::vector<T>& b) {
    double num = 0, den = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        num += (double(a[i]) - double(b[i])) * (double(a[i]) - double(b[i]));
        den += double(a[i]) * double(a[i]);
    }
    return std::sqrt(num / den);
}

}  // namespace

TEST_CASE("random partitions are valid", "[lct]") {
    std::mt19937 rng(1);
    for (int trial = 0; trial < 50; ++trial) {
        const Partition p = random_partition(1000 + trial * 37, rng);
        REQUIRE(check_partition(p, p.frames()).empty());
    }
}

TEST_CASE("fold then unfold reconstructs random signals in double to 1e-12", "[lct]") {
    std::mt19937 rng(2);
    BellCache bells;
    for (int trial = 0; trial < 50; ++trial) {
        const std::size_t n = 500 + 97 * trial;
        const Partition p = random_partition(n, rng);
        const auto x = random_signal<double>(n, rng);
        std::vector<double> y(n), z(n);
        lct_fold(y.data(), x.data(), p, bells);
        lct_unfold(z.data(), y.data(), p, bells);
        REQUIRE(relative_error(x, z) <= 1e-12);
    }
}

TEST_CASE("the full LCT round trip reconstructs in double to 1e-12 and float to 1e-5", "[lct]") {
    std::mt19937 rng(3);
    for (int trial = 0; trial < 30; ++trial) {
        const std::size_t n = 300 + 131 * trial;
        const Partition p = random_partition(n, rng);
        const auto x = random_signal<double>(n, rng);
        const LctImage image = lct_forward(x.data(), p);
        const std::vector<double> z = lct_inverse(image);
        REQUIRE(relative_error(x, z) <= 1e-12);

        // Float: fold/unfold in float precision.
        std::vector<float> xf(x.begin(), x.end()), yf(n), zf(n);
        BellCache bells;
        lct_fold(yf.data(), xf.data(), p, bells);
        lct_unfold(zf.data(), yf.data(), p, bells);
        REQUIRE(relative_error(xf, zf) <= 1e-5);
    }
}

TEST_CASE("the forward LCT preserves energy (orthonormal) with either bell", "[lct]") {
    std::mt19937 rng(4);
    for (BellShape shape : {BellShape::Smooth, BellShape::Sine}) {
        const std::size_t n = 4000;
        const Partition p = random_partition(n, rng);
        const auto x = random_signal<double>(n, rng);
        const LctImage image = lct_forward(x.data(), p, shape);
        double ex = 0, ec = 0;
        for (double v : x) ex += v * v;
        for (const auto& w : image.coefficients)
            for (double c : w) ec += c * c;
        REQUIRE(std::abs(ex - ec) <= 1e-12 * ex);
    }
}

TEST_CASE("folding one window from the signal equals that window of the whole fold", "[lct]") {
    std::mt19937 rng(5);
    BellCache bells;
    const std::size_t n = 3000;
    const Partition p = random_partition(n, rng);
    const auto x = random_signal<double>(n, rng);
    std::vector<double> whole(n);
    lct_fold(whole.data(), x.data(), p, bells);
    for (std::size_t j = 0; j < p.window_count(); ++j) {
        std::vector<double> one(p.length(j));
        lct_fold_window(one.data(), x.data(), p.begin(j), p.length(j), p.radii[j], p.radii[j + 1], bells);
        for (std::size_t i = 0; i < one.size(); ++i)
            REQUIRE(one[i] == Approx(whole[p.begin(j) + i]).margin(1e-14));
    }
}

TEST_CASE("bells satisfy r(t)^2 + r(-t)^2 = 1", "[lct][bell]") {
    for (BellShape shape : {BellShape::Smooth, BellShape::Sine})
        for (double t = -1.2; t <= 1.2; t += 0.01) {
            const double a = bell_value(shape, t), b = bell_value(shape, -t);
            REQUIRE(a * a + b * b == Approx(1.0).margin(1e-15));
        }
}
