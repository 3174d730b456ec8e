#pragma once
// warp::parallel_for(count, threads, fn), the engine's way to split work into independent
// items, runs on the thread pool (warp/thread_pool.hpp).
#include "warp/thread_pool.hpp"
