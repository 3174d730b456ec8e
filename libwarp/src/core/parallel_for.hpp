#pragma once
// fn(i, w) for i in [0, count) on up to `threads` threads, for work split into independent items
// (a motion's joints, a track's channels). Each thread takes the next item not yet taken (on a
// busy machine a fixed split waits for the thread that was descheduled); w is the thread,
// 0 .. threads - 1, for scratch one thread reuses. Each fn writes only its own item's data, so
// the result does not depend on who ran which item; the first exception (by item) is rethrown.
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace warp {

template <class Fn>
void parallel_for(std::size_t count, unsigned threads, const Fn& fn) {
    const std::size_t workers = std::min<std::size_t>(std::max(1u, threads), count);
    if (workers <= 1) {
        for (std::size_t i = 0; i < count; ++i) fn(i, 0);
        return;
    }
    std::vector<std::exception_ptr> errors(count);
    std::atomic<std::size_t> next{0};
    auto run = [&](std::size_t w) {
        for (std::size_t i = next++; i < count; i = next++) {
            try {
                fn(i, w);
            } catch (...) {
                errors[i] = std::current_exception();
            }
        }
    };
    std::vector<std::thread> pool;
    for (std::size_t w = 1; w < workers; ++w) pool.emplace_back(run, w);
    run(0);
    for (std::thread& t : pool) t.join();
    for (const std::exception_ptr& e : errors)
        if (e) std::rethrow_exception(e);
}

}  // namespace warp
