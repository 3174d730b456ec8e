// The thread pool every threaded part runs on: each item runs once, exceptions come back to
// the caller, nested loops finish, and queued work runs before the pool goes.
#include "warp/thread_pool.hpp"

#include <catch2/catch.hpp>

#include <atomic>
#include <stdexcept>
#include <vector>

TEST_CASE("parallel_for runs every index once, on at most the threads asked for", "[thread_pool]") {
    for (unsigned threads : {1u, 2u, 3u, 8u}) {
        for (std::size_t count : {std::size_t{0}, std::size_t{1}, std::size_t{5}, std::size_t{1000}}) {
            std::vector<std::atomic<int>> runs(count);
            std::atomic<std::size_t> most_w{0};
            warp::parallel_for(count, threads, [&](std::size_t i, std::size_t w) {
                ++runs[i];
                std::size_t seen = most_w.load();
                while (w > seen && !most_w.compare_exchange_weak(seen, w)) {}
            });
            for (std::size_t i = 0; i < count; ++i) CHECK(runs[i] == 1);
            CHECK(most_w < threads);
        }
    }
}

TEST_CASE("parallel_for rethrows the first exception by item after every item ran", "[thread_pool]") {
    std::atomic<int> ran{0};
    try {
        warp::parallel_for(100, 4, [&](std::size_t i, std::size_t) {
            ++ran;
            if (i == 30 || i == 70) throw std::runtime_error("item " + std::to_string(i));
        });
        FAIL("no exception");
    } catch (const std::runtime_error& e) {
        CHECK(std::string(e.what()) == "item 30");
    }
    CHECK(ran == 100);
}

TEST_CASE("submit hands back the task's result and its exception", "[thread_pool]") {
    warp::ThreadPool pool(2);
    CHECK(pool.size() == 2);
    std::atomic<int> sum{0};
    std::atomic<unsigned> most_worker{0};  // Catch's checks are for this thread only
    std::vector<std::future<void>> done;
    for (int k = 1; k <= 50; ++k)
        done.push_back(pool.submit([&sum, &most_worker, k](unsigned worker) {
            unsigned seen = most_worker.load();
            while (worker > seen && !most_worker.compare_exchange_weak(seen, worker)) {}
            sum += k;
        }));
    for (auto& f : done) f.get();
    CHECK(sum == 1275);
    CHECK(most_worker < 2);
    auto failing = pool.submit([](unsigned) { throw std::logic_error("task failed"); });
    CHECK_THROWS_WITH(failing.get(), "task failed");
}

TEST_CASE("a pool without workers runs its tasks on the caller", "[thread_pool]") {
    warp::ThreadPool pool(0);
    int ran = 0;
    pool.submit([&](unsigned worker) {
            CHECK(worker == 0);
            ++ran;
        })
        .get();
    CHECK(ran == 1);
    std::future<void> f;
    CHECK_FALSE(pool.submit_if_idle([](unsigned) {}, f));
}

TEST_CASE("nested parallel_for on one pool and through the free function does not deadlock",
          "[thread_pool]") {
    warp::ThreadPool pool(2);
    std::vector<std::atomic<int>> runs(20 * 20);
    pool.parallel_for(20, [&](std::size_t i, std::size_t) {
        pool.parallel_for(20, [&](std::size_t j, std::size_t) { ++runs[i * 20 + j]; });
    });
    for (auto& r : runs) CHECK(r == 1);
    std::atomic<int> inner{0};
    warp::parallel_for(8, 3, [&](std::size_t, std::size_t) {
        warp::parallel_for(8, 3, [&](std::size_t, std::size_t) { ++inner; });
    });
    CHECK(inner == 64);
}

TEST_CASE("queued tasks run before the pool goes", "[thread_pool]") {
    std::atomic<int> ran{0};
    {
        warp::ThreadPool pool(1);
        for (int k = 0; k < 100; ++k) pool.submit([&](unsigned) { ++ran; });
    }
    CHECK(ran == 100);
}
