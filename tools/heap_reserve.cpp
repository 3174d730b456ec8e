#include "heap_reserve.hpp"

#include <algorithm>
#include <cstdlib>
#include <vector>

#ifdef __GLIBC__
#include <malloc.h>
#include <sys/mman.h>
#endif

namespace tfwarp {

void reserve_heap_with_huge_pages(std::size_t bytes) {
#ifdef __GLIBC__
    // Blocks of 32 MiB stay under the mmap threshold main() sets (64 MiB); one malloc of
    // `bytes` would be mapped apart and unmapped again by its free.
    constexpr std::size_t kBlock = std::size_t{32} << 20;
    constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
    constexpr std::size_t kMaxTrim = std::size_t{1} << 30;  // M_TRIM_THRESHOLD is an int
    bytes = std::min(bytes, kMaxTrim);
    if (bytes > (std::size_t{256} << 20))
        mallopt(M_TRIM_THRESHOLD, static_cast<int>(bytes + (std::size_t{64} << 20)));
    std::vector<void*> blocks;
    for (std::size_t got = 0; got < bytes; got += kBlock) {
        void* b = std::malloc(std::min(kBlock, bytes - got));
        if (!b) break;
        blocks.push_back(b);
    }
    // The blocks follow each other on the heap (malloc's chunk headers between them), so the
    // advice goes to runs of adjacent blocks, not block by block (each would lose its edges).
    auto advise = [&](std::uintptr_t first, std::uintptr_t last) {
        const std::uintptr_t begin = (first + kHuge - 1) & ~(kHuge - 1), end = last & ~(kHuge - 1);
        if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
    };
    std::uintptr_t run_begin = 0, run_end = 0;
    for (std::size_t i = 0; i < blocks.size(); ++i) {
        const auto at = reinterpret_cast<std::uintptr_t>(blocks[i]);
        const std::uintptr_t end = at + malloc_usable_size(blocks[i]);
        if (i > 0 && at >= run_end && at - run_end <= 64) {
            run_end = end;
            continue;
        }
        if (i > 0) advise(run_begin, run_end);
        run_begin = at;
        run_end = end;
    }
    if (!blocks.empty()) advise(run_begin, run_end);
    for (void* b : blocks) std::free(b);
#else
    (void)bytes;
#endif
}

void prepare_heap_for_motion(std::uintmax_t file_bytes) {
#ifdef __GLIBC__
    mallopt(M_ARENA_MAX, 1);
#endif
    // The float channels of a BVH take about half its text; the input's channels and curves
    // and an output twice as long (channels and curves) are about 3 times the text.
    const std::uintmax_t want = 3 * file_bytes + (std::uintmax_t{64} << 20);
    reserve_heap_with_huge_pages(
        static_cast<std::size_t>(std::min<std::uintmax_t>(want, std::uintmax_t{1} << 30)));
}

}  // namespace tfwarp
