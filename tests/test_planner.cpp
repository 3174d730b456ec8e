// The planner: exact lengths, following the map, never touching protected windows.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>

#include "warp/error.hpp"
#include "warp/planner.hpp"

using namespace warp;

namespace {

// Output window k's input start for every output frame, to locate where input frames land.
std::vector<std::size_t> copies_per_window(const Plan& plan, const Partition& p) {
    std::vector<std::size_t> copies(p.window_count(), 0);
    for (const OutputWindow& s : plan.windows)
        for (std::size_t j = 0; j < p.window_count(); ++j)
            if (s.in_begin <= p.begin(j) && s.in_begin + s.length >= p.end(j)) ++copies[j];
    return copies;
}

}  // namespace

TEST_CASE("the plan has exactly the requested length for factors 0.25 to 4", "[planner]") {
    for (std::size_t n : {1000u, 4410u, 44100u, 100003u}) {
        for (std::size_t window : {7u, 115u, 1024u}) {
            const Partition p = make_uniform_partition(n, window, window / 4);
            const std::vector<double> cost(p.window_count(), 0.0);
            for (double r = 0.25; r <= 4.0001; r += 0.25) {
                const double rate = 44100;
                const std::size_t m = static_cast<std::size_t>(std::llround(r * n));
                const Plan plan = plan_warp(p, cost, TimeMap::from_factor(r, n / rate), rate, m);
                INFO("n=" << n << " window=" << window << " r=" << r);
                REQUIRE(plan.output_frames() == m);
                REQUIRE(check_plan(plan).empty());
            }
        }
    }
}

TEST_CASE("the plan hits many arbitrary target lengths exactly", "[planner]") {
    std::mt19937 rng(11);
    const std::size_t n = 22050;
    const Partition p = make_uniform_partition(n, 441, 110);
    const std::vector<double> cost(p.window_count(), 0.0);
    std::uniform_int_distribution<std::size_t> target(n / 4, 4 * n);
    for (int i = 0; i < 300; ++i) {
        const std::size_t m = target(rng);
        const Plan plan = plan_warp(p, cost, TimeMap::from_durations(0.5, m / 44100.0), 44100, m);
        REQUIRE(plan.output_frames() == m);
        REQUIRE(check_plan(plan).empty());
    }
    // Tiny changes and one-window inputs too.
    for (std::size_t m : {n - 1, n + 1, n + 3, n - 200}) {
        const Plan plan = plan_warp(p, cost, TimeMap::from_durations(0.5, m / 44100.0), 44100, m);
        REQUIRE(plan.output_frames() == m);
    }
    const Partition one = make_uniform_partition(300, 1000, 100);
    const Plan plan = plan_warp(one, {0.0}, TimeMap::from_factor(2.5, 300 / 100.0), 100, 750);
    REQUIRE(plan.output_frames() == 750);
    REQUIRE(check_plan(plan).empty());
}

TEST_CASE("the same length gives the identity plan", "[planner]") {
    const Partition p = make_uniform_partition(10000, 100, 25);
    const Plan plan = plan_warp(p, std::vector<double>(p.window_count(), 0.0), TimeMap::from_factor(1.0, 1.0),
                                10000, 10000);
    REQUIRE(plan.jump_count() == 0);
    REQUIRE(plan.output_frames() == 10000);
}

TEST_CASE("equal costs replicate windows uniformly (the paper's rule)", "[planner]") {
    const Partition p = make_uniform_partition(3300, 33, 8);  // 100 windows
    const std::vector<double> cost(p.window_count(), 0.0);
    const Plan plan = plan_warp(p, cost, TimeMap::from_factor(3.0, 3300 / 30.0), 30, 9900);
    const auto copies = copies_per_window(plan, p);
    for (std::size_t j = 1; j + 1 < copies.size(); ++j) REQUIRE((copies[j] >= 2 && copies[j] <= 4));
    REQUIRE(copies.front() == 1);
    REQUIRE(copies.back() == 1);
}

TEST_CASE("protected windows are copied exactly once and land where the map sends them", "[planner]") {
    const std::size_t n = 44100;
    const Partition p = make_uniform_partition(n, 441, 110);  // 100 windows of 10 ms
    std::vector<double> cost(p.window_count(), 0.0);
    for (std::size_t j = 10; j < p.window_count(); j += 17) cost[j] = 1.0;
    for (double r : {0.6, 1.5, 2.5}) {
        const std::size_t m = static_cast<std::size_t>(std::llround(r * n));
        const Plan plan = plan_warp(p, cost, TimeMap::from_factor(r, 1.0), 44100, m);
        REQUIRE(plan.output_frames() == m);
        std::size_t out = 0;
        std::vector<int> seen(p.window_count(), 0);
        for (const OutputWindow& s : plan.windows) {
            for (std::size_t j = 0; j < p.window_count(); ++j) {
                if (cost[j] < 1.0 || s.in_begin != p.begin(j)) continue;
                ++seen[j];
                // within 10 ms of where the map sends the window's start (half its length extra)
                REQUIRE(std::abs(static_cast<double>(out) - r * p.begin(j)) <=
                        441.0 * 0.5 * std::abs(r - 1) + 441);
            }
            out += s.length;
        }
        for (std::size_t j = 0; j < p.window_count(); ++j)
            if (cost[j] >= 1.0) REQUIRE(seen[j] == 1);
    }
}

TEST_CASE("a time-varying map is followed", "[planner]") {
    const std::size_t n = 44100 * 2;
    const Partition p = make_uniform_partition(n, 441, 110);
    const TimeMap map = TimeMap::from_points({{0.5, 0.5}, {1.0, 1.5}, {2.0, 2.0}}, 2.0);
    const Plan plan = plan_warp(p, std::vector<double>(p.window_count(), 0.0), map, 44100, 88200);
    std::size_t out = 0;
    double worst = 0;
    for (const OutputWindow& s : plan.windows) {
        worst = std::max(worst, std::abs(out - map.output_of_input(s.in_begin / 44100.0) * 44100));
        out += s.length;
    }
    REQUIRE(worst <= 441.0 * 1.5);
}

TEST_CASE("with a join cost, the exact length is reached and each span's joins share its landing evenly",
          "[planner]") {
    // A signal of period 200 frames: a jump is seamless when its distance is a multiple of 200.
    // Every window is one period, so error diffusion's jumps are whole periods; what moves a
    // join off a period is landing a protected window (or the end) exactly on its target. The
    // periodic jumps of the span before it share that remainder as evenly as the join cost
    // allows, so within a span the joins are off a period by amounts at most a frame apart.
    // Where a span has at least as many jumps as its remainder has frames, that is one frame
    // at most. At r = 1.5 it has not: the 51 jumps before the protected window must take up a
    // remainder of 133 frames (the span is -133 = +67 (mod 200) off whichever windows are
    // repeated), 2 or 3 frames each. Landing it within a frame would need the landing to be up
    // to a period off its target and to look ahead at the next span's remainder, which would
    // change every audio plan; the planner does not do that, and this test pins what it does.
    const std::size_t n = 44100, period = 200;
    const Partition p = make_uniform_partition(n, period, 50);
    std::vector<double> cost(p.window_count(), 0.0);
    const std::size_t onset = 100;
    cost[onset] = 1.0;  // one protected window in the middle (an onset)
    PlannerParams params;
    params.jump_radius = 100;
    params.recovery_frames = 600;
    params.choice_frames = 110;
    struct PeriodJoin final : JoinCostModel {
        long period;
        explicit PeriodJoin(long p) : period(p) {}
        double cost(std::size_t from, std::size_t to, std::size_t) const override {
            const long d = (static_cast<long>(from) - static_cast<long>(to)) % period;
            const double off = std::min<double>(std::abs(d), static_cast<double>(period - std::abs(d)));
            return off * off / 100.0;
        }
    };
    params.join_cost = std::make_shared<PeriodJoin>(static_cast<long>(period));
    for (double r : {0.75, 1.3, 1.5, 2.0}) {
        INFO("r = " << r);
        const std::size_t m =
            static_cast<std::size_t>(std::llround(r * n)) + 37;  // not a whole number of periods
        const Plan plan = plan_warp(p, cost, TimeMap::from_factor(r, 1.0), 44100, m, params);
        REQUIRE(plan.output_frames() == m);
        REQUIRE(check_plan(plan).empty());
        // The output segment that holds the protected window: the jumps up to it land it.
        std::size_t landing = plan.windows.size();
        for (std::size_t k = 0; k < plan.windows.size(); ++k) {
            const OutputWindow& s = plan.windows[k];
            if (s.in_begin <= p.begin(onset) && s.in_begin + s.length >= p.begin(onset + 1)) landing = k;
        }
        REQUIRE(landing < plan.windows.size());
        long lo[2] = {static_cast<long>(period), static_cast<long>(period)}, hi[2] = {0, 0};
        for (std::size_t k = 1; k < plan.windows.size(); ++k) {
            if (!plan.is_jump(k)) continue;
            const auto& a = plan.windows[k - 1];
            const long d =
                (static_cast<long>(a.in_begin + a.length) - static_cast<long>(plan.windows[k].in_begin)) %
                static_cast<long>(period);
            const long off = std::min<long>(std::abs(d), static_cast<long>(period) - std::abs(d));
            const int span = k <= landing ? 0 : 1;
            lo[span] = std::min(lo[span], off);
            hi[span] = std::max(hi[span], off);
        }
        for (int span = 0; span < 2; ++span) {
            INFO("span " << span << ": joins off a period by " << lo[span] << " to " << hi[span]
                         << " frames");
            REQUIRE(hi[span] - lo[span] <= 1);
            // 133 frames over 51 jumps: at most 3 each; every other span within a frame.
            REQUIRE(hi[span] <= (r == 1.5 && span == 0 ? 3 : 1));
        }
    }
}

TEST_CASE("a repeat goes further to a clean window only where none close by is clean", "[planner]") {
    // 100 windows of 100 frames, stretched x1.1: ten repeats, one due every ten windows. Every
    // tenth window is clean (cost 0), the rest cost 0.3; the short reach (10 frames of timing
    // error) cannot get to the clean ones, the wide one (40) can.
    const Partition p = make_uniform_partition(10000, 100, 8);
    std::vector<double> cost(p.window_count(), 0.3);
    for (std::size_t j = 8; j + 1 < cost.size(); j += 10) cost[j] = 0.0;
    PlannerParams params;
    params.choice_frames = 10;
    std::size_t dropped = 0;
    auto repeated_costs = [&](const PlannerParams& pp) {
        const Plan plan = plan_warp(p, cost, TimeMap::from_factor(1.1, 10.0), 1000, 11000, pp);
        REQUIRE(plan.output_frames() == 11000);
        const auto copies = copies_per_window(plan, p);
        std::vector<double> costs;
        dropped = static_cast<std::size_t>(std::count(copies.begin(), copies.end(), std::size_t{0}));
        for (std::size_t j = 0; j < copies.size(); ++j)
            if (copies[j] > 1) costs.push_back(cost[j]);
        return costs;
    };
    const auto narrow = repeated_costs(params);
    REQUIRE(*std::max_element(narrow.begin(), narrow.end()) == 0.3);
    params.choice_wide_frames = 40;
    params.choice_cheap_cost = 0.1;
    const auto wide = repeated_costs(params);
    REQUIRE(wide.size() == 10);  // ten clean repeats, no repeat-drop-repeat detours
    REQUIRE(std::count(wide.begin(), wide.end(), 0.0) == 10);
    REQUIRE(dropped == 0);
    params.choice_cheap_cost = 0.5;  // every window counts as clean: the short reach is kept
    REQUIRE(repeated_costs(params) == narrow);
}

TEST_CASE("a jump's fold radius follows the join model's fold cost, not its landing cost", "[planner]") {
    // Every landing matches as well as any other; over a short fold the plain cost looks
    // clean (it grows with the radius), but the model's fold cost is the same at every radius
    // (a join whose high partials differ: any fold leaves that much), so a short fold buys
    // nothing and the longest one that fits is kept.
    const Partition p = make_uniform_partition(40000, 400, 50);
    const std::vector<double> cost(p.window_count(), 0.1);
    struct Join : JoinCostModel {
        double cost(std::size_t, std::size_t, std::size_t radius) const override {
            return 0.001 * static_cast<double>(radius);
        }
    };
    struct HighPartials final : Join {
        double fold_cost(std::size_t, std::size_t, std::size_t) const override { return 0.2; }
    };
    for (const bool subsample : {false, true}) {
        INFO("subsample joins " << subsample);
        PlannerParams params;
        params.jump_radius = 160;
        params.subsample_joins = subsample;
        auto jump_radii = [&](std::shared_ptr<const JoinCostModel> join) {
            params.join_cost = std::move(join);
            const Plan plan = plan_warp(p, cost, TimeMap::from_factor(1.3, 1.0), 44100, 52000, params);
            REQUIRE(plan.output_frames() == 52000);
            std::vector<std::size_t> radii;
            for (std::size_t k = 1; k < plan.windows.size(); ++k)
                if (plan.is_jump(k)) radii.push_back(plan.radii[k]);
            REQUIRE(radii.size() > 10);
            return radii;
        };
        const auto plain = jump_radii(std::make_shared<Join>());
        const auto fold = jump_radii(std::make_shared<HighPartials>());
        CHECK(*std::max_element(plain.begin(), plain.end()) < params.jump_radius);
        CHECK(*std::min_element(fold.begin(), fold.end()) == params.jump_radius);
    }
}

TEST_CASE("a fold shorter than the longest that fits is taken only where its join is clean", "[planner]") {
    // Fold costs in proportion to the radius, so per sqrt(radius) the shortest fold scores
    // best. Where even the shortest costs more than short_fold_max_cost (a loose join: several
    // notes at once), the longest fold is kept; where it is clean (a tone, a chirp), the short one.
    const Partition p = make_uniform_partition(40000, 400, 50);
    const std::vector<double> cost(p.window_count(), 0.1);
    struct Growing : JoinCostModel {
        double slope;
        explicit Growing(double s) : slope(s) {}
        double cost(std::size_t, std::size_t, std::size_t radius) const override {
            return slope * static_cast<double>(radius);
        }
    };
    for (const bool subsample : {false, true}) {
        INFO("subsample joins " << subsample);
        PlannerParams params;
        params.jump_radius = 160;
        params.subsample_joins = subsample;
        auto jump_radii = [&](double slope, double short_max) {
            params.join_cost = std::make_shared<Growing>(slope);
            params.short_fold_max_cost = short_max;
            const Plan plan = plan_warp(p, cost, TimeMap::from_factor(1.3, 1.0), 44100, 52000, params);
            REQUIRE(plan.output_frames() == 52000);
            std::vector<std::size_t> radii;
            for (std::size_t k = 1; k < plan.windows.size(); ++k)
                if (plan.is_jump(k)) radii.push_back(plan.radii[k]);
            REQUIRE(radii.size() > 10);
            return radii;
        };
        const auto loose_any = jump_radii(0.005, 1.0);
        const auto loose = jump_radii(0.005, 0.02);
        const auto clean = jump_radii(0.0001, 0.02);
        CHECK(*std::max_element(loose_any.begin(), loose_any.end()) < params.jump_radius);
        CHECK(*std::min_element(loose.begin(), loose.end()) == params.jump_radius);
        CHECK(*std::max_element(clean.begin(), clean.end()) < params.jump_radius);
    }
}

TEST_CASE("a length off whole periods is cut from the ends where the jumps are too few to share it",
          "[planner]") {
    // Five windows of one 32-frame period (a walk of four and a half cycles, motion's settings):
    // shortened to 73 frames, the 73 frames dropped are 2 periods and 9 frames, and the one jump
    // the plan has would land 9 frames off a period. Cut from the ends instead, every jump is a
    // whole number of periods and the length is still exact.
    const std::size_t period = 32;
    const Partition p = make_partition_from_bounds({0, 33, 65, 97, 129, 146}, 16);
    const std::vector<double> cost{1.0, 0.0, 0.0, 0.0, 1.0};
    struct PeriodJoin final : JoinCostModel {
        double cost(std::size_t from, std::size_t to, std::size_t) const override {
            const long d = (static_cast<long>(from) - static_cast<long>(to)) % 32;
            const double off = std::min<double>(std::abs(d), 32.0 - std::abs(d));
            return off * off / 100.0;
        }
    };
    PlannerParams params;
    params.join_cost = std::make_shared<PeriodJoin>();
    params.recovery_frames = period;
    params.free_shift_cost = params.protect_cost;
    params.shift_frames = 3;
    const auto worst_off = [&](const Plan& plan) {
        long worst = 0;
        for (std::size_t k = 1; k < plan.windows.size(); ++k) {
            if (!plan.is_jump(k)) continue;
            const auto& a = plan.windows[k - 1];
            const long d =
                (static_cast<long>(a.in_begin + a.length) - static_cast<long>(plan.windows[k].in_begin)) %
                static_cast<long>(period);
            worst = std::max(worst, std::min<long>(std::abs(d), static_cast<long>(period) - std::abs(d)));
        }
        return worst;
    };
    for (std::size_t m : {73, 105, 114}) {
        INFO("output " << m << " frames");
        const Plan plain = plan_warp(p, cost, TimeMap::from_factor(m / 146.0, 1.0), 30, m, params);
        PlannerParams trimming = params;
        trimming.trim_period_frames = static_cast<double>(period);
        trimming.trim_frames = period / 3;
        const Plan cut = plan_warp(p, cost, TimeMap::from_factor(m / 146.0, 1.0), 30, m, trimming);
        REQUIRE(check_plan(cut).empty());
        REQUIRE(cut.output_frames() == m);
        const std::size_t off = (146 - m) % period;
        if (off > 0 && off <= period / 3) {
            CHECK(worst_off(plain) >= static_cast<long>(off) / 2);
            CHECK(worst_off(cut) <= 1);
            CHECK(cut.windows.front().in_begin > 0);  // the cut: a later start, an earlier end
            CHECK(cut.windows.back().in_begin + cut.windows.back().length < 146);
        } else {
            CHECK(worst_off(cut) == worst_off(plain));  // nothing to gain: the same plan
            CHECK(cut.windows.front().in_begin == 0);
        }
    }
}

TEST_CASE("a drop due at a clean window is made there, so the output stays about half a window from the map",
          "[planner]") {
    // Windows of 50 frames, all clean (cost 0.01) but every seventh cleaner still (0): with a
    // choice reach of 110 frames the cheapest window within reach takes each drop, up to the
    // reach plus half a window late. With due_drop_cost the drop is made where it is due.
    const std::size_t n = 44100, window = 50;
    const Partition p = make_uniform_partition(n, window, 12);
    std::vector<double> cost(p.window_count(), 0.01);
    for (std::size_t j = 3; j < cost.size(); j += 7) cost[j] = 0.0;
    PlannerParams params;
    params.choice_frames = 110;
    auto worst_lag = [&](double r) {
        const std::size_t m = static_cast<std::size_t>(std::llround(r * n));
        const Plan plan = plan_warp(p, cost, TimeMap::from_factor(r, 1.0), 44100, m, params);
        REQUIRE(plan.output_frames() == m);
        double worst = 0.0, out = 0.0;
        for (const OutputWindow& s : plan.windows) {
            if (s.in_begin > 0 && s.in_begin + s.length < n)
                worst = std::max(worst, std::abs(out - r * static_cast<double>(s.in_begin)));
            out += static_cast<double>(s.length);
        }
        return worst;
    };
    for (double r : {0.5, 0.75}) {
        INFO("r = " << r);
        params.due_drop_cost = 0.0;
        const double reach = worst_lag(r);
        params.due_drop_cost = 0.05;
        const double due = worst_lag(r);
        CAPTURE(reach, due);
        REQUIRE(due <= 0.6 * window);
        REQUIRE(reach > 2 * due);
    }
}
