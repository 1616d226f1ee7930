// The instruction sets the vectorised loops (bond, contact and integration kernels) are built
// for, and which one runs. Each kernel has one copy per set, compiled from the same source
// with g++'s target attribute, and calls the best one the CPU has: AVX-512 (x86-64-v4), else
// AVX2 (x86-64-v3), else the baseline (SSE2). The copies give the same bits: each lane does
// the same IEEE operations in the same order at any width, with no fused multiply-add
// (-ffp-contract=off) and no approximate reciprocals (no -ffast-math). The tests hold every
// copy this CPU can run to the scalar laws bit for bit. On this project's machine (AMD EPYC,
// Zen 5) the AVX-512 copies made the whole step about 20% faster than the AVX2 ones
// (bench/README.md). Dispatch is by function pointer rather than GCC's target_clones so that
// the tests can call each copy, and sanitizer builds run them too (target_clones' ifunc
// resolvers run before the sanitizer runtime is ready).
#pragma once

#include <vector>

// Copies for AVX-512 and AVX2 where the compiler can make them (g++ on x86-64; clang builds,
// such as the fuzzers, get the baseline only).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define FRAGKIT_ISA_COPIES 1
#define FRAGKIT_TARGET_AVX512 __attribute__((target("arch=x86-64-v4")))
#define FRAGKIT_TARGET_AVX2 __attribute__((target("arch=x86-64-v3")))
#else
#define FRAGKIT_ISA_COPIES 0
#endif

namespace fragkit {

enum class Isa { kAvx512, kAvx2, kBaseline };

const char* isa_name(Isa isa);
/// The sets this build has a copy for and this CPU can run, best first (the baseline always).
std::vector<Isa> available_isas();
/// The first of available_isas(): the one the kernels use.
Isa best_isa();

}  // namespace fragkit
