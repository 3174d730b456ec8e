#pragma once
// WARP_AVX2_MULTIVERSION before a function compiles it twice, for plain x86-64 (SSE2) and for AVX2,
// and picks one at load time (an ifunc). AVX2 without FMA: a loop the compiler vectorises does the
// same float operations in the same order on wider registers, so both clones give the same bits
// (FMA would round a multiply-add once and change them; it is not enabled). Not under
// ThreadSanitizer: the ifunc resolvers run while the loader relocates, before its runtime is
// up, and crash there.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__) && \
    !defined(__SANITIZE_THREAD__)
#define WARP_AVX2_MULTIVERSION __attribute__((target_clones("avx2", "default")))
#else
#define WARP_AVX2_MULTIVERSION
#endif
