// FRAGKIT_SIMD_CLONES: one copy of a vectorised loop per instruction set, picked when the
// program loads (GCC's function multi-versioning): AVX-512 (x86-64-v4) where the machine has
// it, else AVX2 (x86-64-v3), else SSE2. The copies give the same bits: each lane does the same
// IEEE operations in the same order at any width, with no fused multiply-add
// (-ffp-contract=off) and no approximate reciprocals (no -ffast-math). On this project's
// machine (AMD EPYC, Zen 5) the AVX-512 copies made the whole step about 20% faster than the
// AVX2 ones (bench/README.md). Sanitizer builds take the plain function: ifunc resolvers run
// before the sanitizer runtime is ready; clang has no target_clones for these.
#pragma once

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && \
    !defined(__SANITIZE_ADDRESS__)
#define FRAGKIT_SIMD_CLONES \
    __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define FRAGKIT_SIMD_CLONES
#endif
