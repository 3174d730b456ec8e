#pragma once
// The one set of worker threads every threaded part of tfwarp runs on: audio sections, motion
// joints and channels, BVH text both ways, batch jobs. A pool is a fixed set of workers made
// for one piece of work and joined when it goes (no detached threads, nothing global); tasks
// hand their exceptions back to whoever waits for them.
#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace warp {

class ThreadPool {
public:
    // A task is given the index of the worker that runs it (0 .. size() - 1), for scratch that
    // one worker keeps from task to task.
    using Task = std::function<void(unsigned worker)>;

    // `workers` threads, or as many as the system will start (perhaps none).
    explicit ThreadPool(unsigned workers);
    // Runs the tasks still queued, then joins the workers.
    ~ThreadPool();
    ThreadPool(const ThreadPool&) = delete;
    ThreadPool& operator=(const ThreadPool&) = delete;

    unsigned size() const { return static_cast<unsigned>(threads_.size()); }

    // Queues `task`; the future is ready when it has run and rethrows what it threw. With no
    // workers the task runs here, now.
    std::future<void> submit(Task task);
    // Queues `task` only when a worker is waiting for work (so it starts at once); returns
    // false, and queues nothing, when every worker is busy.
    bool submit_if_idle(Task task, std::future<void>& done);

    // fn(i, w) for i in [0, count): this thread and the workers each take the next item not
    // yet taken (on a busy machine a fixed split waits for the thread that was descheduled).
    // w, 0 .. size(), names the thread for scratch it reuses. Returns when every item has run;
    // rethrows the first exception by item. A task of this pool may call it (nested): the
    // caller takes items itself, so it never waits for a worker that is waiting for it.
    template <class Fn>
    void parallel_for(std::size_t count, const Fn& fn);

private:
    void work(unsigned worker);
    // The state of one parallel_for, shared with helper tasks that may start after it ended.
    struct Loop {
        std::atomic<std::size_t> next{0};
        std::atomic<unsigned> threads{1};  // the caller is thread 0
        std::vector<std::exception_ptr> errors;
        std::mutex mutex;
        std::condition_variable all_done;
        std::size_t finished = 0;  // under mutex
    };
    template <class Fn>
    static void take_items(Loop& loop, std::size_t count, const Fn& fn, unsigned w);

    std::mutex mutex_;
    std::condition_variable wake_;
    std::deque<std::packaged_task<void(unsigned)>> queue_;
    std::size_t idle_ = 0;
    bool stop_ = false;
    std::vector<std::thread> threads_;
};

template <class Fn>
void ThreadPool::take_items(Loop& loop, std::size_t count, const Fn& fn, unsigned w) {
    for (std::size_t i = loop.next++; i < count; i = loop.next++) {
        try {
            fn(i, static_cast<std::size_t>(w));
        } catch (...) {
            loop.errors[i] = std::current_exception();
        }
        bool last = false;
        {
            std::lock_guard<std::mutex> lock(loop.mutex);
            last = ++loop.finished == count;
        }
        if (last) loop.all_done.notify_all();
    }
}

template <class Fn>
void ThreadPool::parallel_for(std::size_t count, const Fn& fn) {
    if (count == 0) return;
    auto loop = std::make_shared<Loop>();
    loop->errors.resize(count);
    // Helpers that start after the last item was taken find nothing to do; they keep `loop`
    // alive and never touch `fn` then.
    const std::size_t helpers = std::min<std::size_t>(size(), count - 1);
    for (std::size_t h = 0; h < helpers; ++h)
        submit([loop, count, &fn](unsigned) { take_items(*loop, count, fn, loop->threads++); });
    take_items(*loop, count, fn, 0);
    {
        std::unique_lock<std::mutex> lock(loop->mutex);
        loop->all_done.wait(lock, [&] { return loop->finished == count; });
    }
    std::exception_ptr first;
    for (std::exception_ptr& e : loop->errors)
        if (e && !first) first = std::move(e);
    // The errors go here, not with `loop` on whichever thread lets go of it last.
    loop->errors.clear();
    if (first) std::rethrow_exception(first);
}

// fn(i, w) for i in [0, count) on up to `threads` threads (this one and a pool made for the
// call), for work split into independent items (a motion's joints, a track's channels). Each
// fn writes only its own item's data, so the result does not depend on who ran which item;
// w is the thread, 0 .. threads - 1. The first exception (by item) is rethrown.
template <class Fn>
void parallel_for(std::size_t count, unsigned threads, const Fn& fn) {
    const std::size_t workers = std::min<std::size_t>(std::max(1u, threads), count);
    if (workers <= 1) {
        for (std::size_t i = 0; i < count; ++i) fn(i, 0);
        return;
    }
    ThreadPool pool(static_cast<unsigned>(workers - 1));
    pool.parallel_for(count, fn);
}

}  // namespace warp
