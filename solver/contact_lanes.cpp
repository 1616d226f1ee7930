// See contact_lanes.h. The geometry, the stiffness and the law are the scalar forms' own
// arithmetic (pair_values, LinearContact::stiffness and LinearContact::step); the torques are
// written as the scalar pair assembly associates.
#include "contact_lanes.h"

#include <cmath>

#include "lane_geometry.h"
#include "isa.h"

namespace fragkit {
namespace {

template <bool kUniform>
[[gnu::always_inline]] inline void lanes(ContactLanes& l, const ContactLaneConstants& c) {
    const double dt = c.dt, friction = c.params.friction;
    const double modulus = c.params.effective_modulus, ratio = c.params.stiffness_ratio;
    const double u_kn = l.kn, u_ks = l.ks, u_r = l.r;
#pragma omp simd
    for (int k = 0; k < l.count; ++k) {
        const double ri = kUniform ? u_r : l.ri[k], rj = kUniform ? u_r : l.rj[k];
        const LinearContact::Stiffness mixed =
            LinearContact::stiffness(modulus, ratio, ri < rj ? ri : rj, ri + rj);
        const double kn = kUniform ? u_kn : mixed.kn;
        const double ks = kUniform ? u_ks : mixed.ks;

        // The pair's geometry (pair_values, pair_geometry.h; the rotation increments go unused).
        const PairValues g = lane::geometry(l, k, ri, rj, dt);
        const double nx = g.nx, ny = g.ny, nz = g.nz, gap = g.gap;
        const double arm_i = g.arm_i, arm_j = g.arm_j;
        const double dusx = g.dusx, dusy = g.dusy, dusz = g.dusz;

        // The law: LinearContact::step, the scalar law's own arithmetic. A gap (rounding can
        // leave one after the caller's distance test) clears the contact.
        const LinearContact::Step law = LinearContact::step(
            nx, ny, nz, gap, dusx, dusy, dusz, kn, ks, friction, l.fs[0][k], l.fs[1][k], l.fs[2][k]);
        const double fsx = law.fsx, fsy = law.fsy, fsz = law.fsz, fn = law.fn;

        // contact_loads: f_j = fn n + fs, t_i = -arm_i n x f_j, t_j = -arm_j n x f_j.
        const double fx = fn * nx + fsx, fy = fn * ny + fsy, fz = fn * nz + fsz;
        const double nfx = ny * fz - nz * fy, nfy = nz * fx - nx * fz, nfz = nx * fy - ny * fx;
        l.fs[0][k] = fsx, l.fs[1][k] = fsy, l.fs[2][k] = fsz;
        l.fn[k] = fn;
        l.f[0][k] = fx, l.f[1][k] = fy, l.f[2][k] = fz;
        l.ti[0][k] = -arm_i * nfx, l.ti[1][k] = -arm_i * nfy, l.ti[2][k] = -arm_i * nfz;
        l.tj[0][k] = -arm_j * nfx, l.tj[1][k] = -arm_j * nfy, l.tj[2][k] = -arm_j * nfz;
    }
}

}  // namespace

// One copy per instruction set, all giving the same bits (isa.h).
namespace {
[[gnu::always_inline]] inline void either(ContactLanes& l, const ContactLaneConstants& c) {
    if (l.uniform)
        lanes<true>(l, c);
    else
        lanes<false>(l, c);
}
#if FRAGKIT_ISA_COPIES
FRAGKIT_TARGET_AVX512 void avx512(ContactLanes& l, const ContactLaneConstants& c) { either(l, c); }
FRAGKIT_TARGET_AVX2 void avx2(ContactLanes& l, const ContactLaneConstants& c) { either(l, c); }
#endif
void baseline(ContactLanes& l, const ContactLaneConstants& c) { either(l, c); }
}  // namespace

ContactLanesKernel contact_lanes_kernel(Isa isa) {
#if FRAGKIT_ISA_COPIES
    if (isa == Isa::kAvx512) return avx512;
    if (isa == Isa::kAvx2) return avx2;
#endif
    return isa == Isa::kBaseline ? baseline : nullptr;
}

void compute_contact_lanes(ContactLanes& l, const ContactLaneConstants& c) {
    static const ContactLanesKernel best = contact_lanes_kernel(best_isa());
    best(l, c);
}

}  // namespace fragkit
