#include "warp/thread_pool.hpp"

#include <system_error>

namespace warp {

ThreadPool::ThreadPool(unsigned workers) {
    try {
        for (unsigned w = 0; w < workers; ++w) threads_.emplace_back([this, w] { work(w); });
    } catch (const std::system_error&) {
        // No thread to spare: the ones started do the work.
    }
}

ThreadPool::~ThreadPool() {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        stop_ = true;
    }
    wake_.notify_all();
    for (std::thread& t : threads_) t.join();
}

std::future<void> ThreadPool::submit(Task task) {
    std::packaged_task<void(unsigned)> job(std::move(task));
    std::future<void> done = job.get_future();
    if (threads_.empty()) {
        job(0);
        return done;
    }
    {
        std::lock_guard<std::mutex> lock(mutex_);
        queue_.push_back(std::move(job));
    }
    wake_.notify_one();
    return done;
}

bool ThreadPool::submit_if_idle(Task task, std::future<void>& done) {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        if (idle_ <= queue_.size()) return false;
        queue_.emplace_back(std::move(task));
        done = queue_.back().get_future();
    }
    wake_.notify_one();
    return true;
}

void ThreadPool::work(unsigned worker) {
    for (;;) {
        std::packaged_task<void(unsigned)> job;
        {
            std::unique_lock<std::mutex> lock(mutex_);
            ++idle_;
            wake_.wait(lock, [this] { return stop_ || !queue_.empty(); });
            --idle_;
            // Queued work still runs when the pool goes: someone may wait for its future.
            if (queue_.empty()) return;
            job = std::move(queue_.front());
            queue_.pop_front();
        }
        job(worker);
    }
}

}  // namespace warp
