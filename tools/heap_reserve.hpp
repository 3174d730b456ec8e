#pragma once
// Heap memory made ready for big buffers: grown once, marked for transparent huge pages and kept
// after it is freed, so the buffers allocated later fault in 2 MiB at a time (not 4 KiB, each
// fault a costly trap on a virtual machine) and reuse what earlier stages freed.
#include <cstddef>
#include <cstdint>

namespace tfwarp {

// Grows the heap by about `bytes` (blocks below the mmap threshold, so from the main heap) and
// asks for transparent huge pages on it; the trim threshold is raised so that freeing it does
// not hand it back. Nothing is touched here (the resident size grows only as buffers are
// written); a kernel without THP ignores the advice, a C library other than glibc all of it.
void reserve_heap_with_huge_pages(std::size_t bytes);

// For a motion command reading a file of `file_bytes`: every thread allocates from the main heap
// (worker threads would otherwise get arenas of their own, outside the reserve, faulted in 4 KiB
// at a time and trimmed as they free), and the reserve covers the channels of the input, its
// curves and an output of a few times its length (100k-frame x 60-joint BVH stretched x2: 119k
// -> 9k page faults, CPU 3.3 -> 1.8 s).
void prepare_heap_for_motion(std::uintmax_t file_bytes);

}  // namespace tfwarp
