// See ball_motion.h. The loop is branch-free (a fixed ball's velocity is selected, not
// skipped) so that it vectorises across balls.
#include "ball_motion.h"

#include <algorithm>
#include <cmath>

#include "isa.h"

namespace fragkit {
namespace {

template <bool kTrackEnergy>
[[gnu::always_inline]] inline BallMotionResult advance(const BallMotion& m, int lo, int hi,
                                                       double dt, double alpha) {
    // Local non-viscous damping per degree of freedom: F_i - alpha |F_i| sign(v_i)
    // (Potyondy & Cundall 2004 eq. 4; Cundall 1987).
    auto damped = [alpha](double force, double vel) {
        const double s = (vel > 0.0) - (vel < 0.0);
        return force - alpha * std::abs(force) * s;
    };
    double* x = m.x;
    double* v = m.v;
    double* w = m.w;
    const double* f = m.f;
    const double* t = m.t;
    double max_excess = 0.0, ke_max = 0.0;
    int bad = 0;  // s - s is 0 for any finite s, NaN otherwise
    // The fixed flags as doubles, a chunk at a time: g++ does not vectorise the loop below
    // with a byte load in it (it then ran scalar, 14% of a bonded step).
    constexpr int kChunk = 256;
    alignas(64) double free_flag[kChunk];
    for (int c0 = lo; c0 < hi; c0 += kChunk) {
        const int c1 = std::min(hi, c0 + kChunk);
        for (int b = c0; b < c1; ++b) free_flag[b - c0] = m.fixed[b] == 0 ? 1.0 : 0.0;
#pragma omp simd reduction(max : max_excess, ke_max) reduction(| : bad)
        for (int b = c0; b < c1; ++b) {
            const double load = ((f[3 * b] + f[3 * b + 1]) + f[3 * b + 2]) +
                                ((t[3 * b] + t[3 * b + 1]) + t[3 * b + 2]);  // f.sum() + t.sum()
            bad |= !(load - load == 0.0);
            const double im = m.inv_mass[b], ii = m.inv_inertia[b];
            const bool free = free_flag[b - c0] != 0.0;
            double move2 = 0.0, v2 = 0.0, w2 = 0.0;
            for (int d = 0; d < 3; ++d) {
                const int q = 3 * b + d;
                const double vq = free ? v[q] + damped(f[q], v[q]) * im * dt : v[q];
                const double wq = free ? w[q] + damped(t[q], w[q]) * ii * dt : w[q];
                v[q] = vq;
                w[q] = wq;
                x[q] = x[q] + vq * dt;
                const double moved = x[q] - m.x0[q];
                // Eigen's squaredNorm order, (a0^2 + a1^2) + a2^2.
                move2 = d == 0 ? moved * moved : move2 + moved * moved;
                v2 = d == 0 ? vq * vq : v2 + vq * vq;
                w2 = d == 0 ? wq * wq : w2 + wq * wq;
            }
            if constexpr (kTrackEnergy) ke_max = std::max(ke_max, m.mass[b] * v2 + m.inertia[b] * w2);
            bad |= !(move2 - move2 == 0.0);
            // move2 > limit exactly when move2 - limit > 0 (IEEE subtraction keeps the sign).
            max_excess = std::max(max_excess, move2 - m.move_limit2[b]);
        }
    }
    return {max_excess, ke_max, bad == 0};
}

}  // namespace

// One copy per instruction set, all giving the same bits (isa.h).
namespace {
[[gnu::always_inline]] inline BallMotionResult either(const BallMotion& m, int lo, int hi,
                                                      double dt, double alpha, bool energy) {
    return energy ? advance<true>(m, lo, hi, dt, alpha) : advance<false>(m, lo, hi, dt, alpha);
}
#if FRAGKIT_ISA_COPIES
FRAGKIT_TARGET_AVX512 BallMotionResult avx512(const BallMotion& m, int lo, int hi, double dt,
                                              double alpha, bool energy) {
    return either(m, lo, hi, dt, alpha, energy);
}
FRAGKIT_TARGET_AVX2 BallMotionResult avx2(const BallMotion& m, int lo, int hi, double dt,
                                          double alpha, bool energy) {
    return either(m, lo, hi, dt, alpha, energy);
}
#endif
BallMotionResult baseline(const BallMotion& m, int lo, int hi, double dt, double alpha,
                          bool energy) {
    return either(m, lo, hi, dt, alpha, energy);
}
}  // namespace

AdvanceBallsKernel advance_balls_kernel(Isa isa) {
#if FRAGKIT_ISA_COPIES
    if (isa == Isa::kAvx512) return avx512;
    if (isa == Isa::kAvx2) return avx2;
#endif
    return isa == Isa::kBaseline ? baseline : nullptr;
}

BallMotionResult advance_balls(const BallMotion& m, int lo, int hi, double dt, double alpha,
                               bool track_energy) {
    static const AdvanceBallsKernel best = advance_balls_kernel(best_isa());
    // A short run goes to the baseline copy (the same bits): below ~20 balls the wide copies'
    // set-up and remainder cost more than their lanes save. build/release/bench/
    // fragkit_bench_motion: runs of 6 balls, AVX-512 copy 16.0 ns a ball, baseline 13.6; one
    // run of 7200, 8.0 and 13.0 (bench/README.md). Two threads move the balls at
    // the cut between them in runs of a few balls.
    constexpr int kShortRun = 20;
    return (hi - lo < kShortRun ? baseline : best)(m, lo, hi, dt, alpha, track_energy);
}

}  // namespace fragkit
