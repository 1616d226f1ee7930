// See bond_lanes.h. The pair's geometry, its linear contact, the bond's update and its failure
// test are the scalar forms' own arithmetic (pair_values, LinearContact::step,
// ParallelBond::step, ParallelBond::failure_test); the pair's assembly is written as the scalar
// one associates, since bitwise agreement depends on the order of operations. Branch-free: | and
// & rather than || and &&, and selects rather than ifs, or the loop would not vectorise (the
// values are the same).
#include "bond_lanes.h"

#include <algorithm>
#include <cmath>

#include "lane_geometry.h"
#include "isa.h"

namespace fragkit {
namespace {

template <bool kUniform>
[[gnu::always_inline]] inline bool lanes(BondLanes& l, const BondLaneConstants& c) {
    const double dt = c.dt;
    const BondLaneSection u = l.section;
    BondForceBlock& st = *l.state;
    BondLoadBlock& out = *l.load;
    int failed = 0;
#pragma omp simd reduction(| : failed)
    for (int k = 0; k < l.count; ++k) {
        const double kn_area = kUniform ? u.kn_area : l.kn_area[k];
        const double ks_area = kUniform ? u.ks_area : l.ks_area[k];
        const double ks_polar = kUniform ? u.ks_polar : l.ks_polar[k];
        const double kn_inertia = kUniform ? u.kn_inertia : l.kn_inertia[k];
        const double inv_area = kUniform ? u.inv_area : l.inv_area[k];
        const double bend = kUniform ? u.bend : l.bend[k];
        const double twist = kUniform ? u.twist : l.twist[k];
        const double lin_kn = kUniform ? u.lin_kn : l.lin_kn[k];
        const double lin_ks = kUniform ? u.lin_ks : l.lin_ks[k];

        // The pair's geometry (pair_values, pair_geometry.h).
        const double ri = kUniform ? u.ri : l.ri[k], rj = kUniform ? u.rj : l.rj[k];
        const PairValues g = lane::geometry(l, k, ri, rj, dt);
        const double d2 = g.d2, nx = g.nx, ny = g.ny, nz = g.nz, gap = g.gap;
        const double arm_i = g.arm_i, arm_j = g.arm_j, dun = g.dun;
        const double dusx = g.dusx, dusy = g.dusy, dusz = g.dusz;
        const double dtt = g.dtt, dtbx = g.dtbx, dtby = g.dtby, dtbz = g.dtbz;

        // The pair's linear contact (LinearContact::step), which acts only when the balls touch
        // (gap <= 0).
        const bool touching = gap <= 0.0;
        const LinearContact::Step lin =
            LinearContact::step(nx, ny, nz, gap, dusx, dusy, dusz, lin_kn, lin_ks, c.friction,
                                st.cfs[0][k], st.cfs[1][k], st.cfs[2][k]);
        const double cfn = lin.fn, cfx = lin.fsx, cfy = lin.fsy, cfz = lin.fsz;
        double fx = touching ? cfn * nx + cfx : 0.0;  // f_j = fn n + fs
        double fy = touching ? cfn * ny + cfy : 0.0;
        double fz = touching ? cfn * nz + cfz : 0.0;

        // The bond's update (ParallelBond::step).
        const double fn0 = st.fn[k], mt0 = st.mt[k];
        const double fsx0 = st.fs[0][k], fsy0 = st.fs[1][k], fsz0 = st.fs[2][k];
        const double mbx0 = st.mb[0][k], mby0 = st.mb[1][k], mbz0 = st.mb[2][k];
        const ParallelBond::Forces b =
            ParallelBond::step(nx, ny, nz, dun, dusx, dusy, dusz, dtt, dtbx, dtby, dtbz, kn_area,
                               ks_area, ks_polar, kn_inertia, fn0, fsx0, fsy0, fsz0, mt0, mbx0,
                               mby0, mbz0);
        const double fn = b.fn, mt = b.mt;
        const double fsx = b.fsx, fsy = b.fsy, fsz = b.fsz, mbx = b.mbx, mby = b.mby, mbz = b.mbz;

        // The failure test (ParallelBond::failure_test).
        bool tensile, shear;
        ParallelBond::failure_test(fn, fsx, fsy, fsz, mt, mbx, mby, mbz, inv_area, bend, twist,
                                   c.tensile_strength, c.cohesion, c.tan_phi, tensile, shear);
        const bool intact = l.intact[k] != 0.0;
        const bool holds = intact & !tensile & !shear;

        // f_j += -Fn n + Fs and m_j = Mt n + Mb for a bond that holds.
        fx = holds ? fx + (-fn * nx + fsx) : fx;
        fy = holds ? fy + (-fn * ny + fsy) : fy;
        fz = holds ? fz + (-fn * nz + fsz) : fz;
        const double mx = holds ? mt * nx + mbx : 0.0;
        const double my = holds ? mt * ny + mby : 0.0;
        const double mz = holds ? mt * nz + mbz : 0.0;
        const double nfx = ny * fz - nz * fy, nfy = nz * fx - nx * fz, nfz = nx * fy - ny * fx;

        // A broken bond whose balls are apart: nothing at all (the scalar kernel's early exit).
        const bool apart = !intact & (d2 > (ri + rj) * (ri + rj));
        st.cfn[k] = (touching & !apart) ? cfn : 0.0;
        st.cfs[0][k] = apart ? 0.0 : cfx;
        st.cfs[1][k] = apart ? 0.0 : cfy;
        st.cfs[2][k] = apart ? 0.0 : cfz;
        out.f[0][k] = apart ? 0.0 : fx;
        out.f[1][k] = apart ? 0.0 : fy;
        out.f[2][k] = apart ? 0.0 : fz;
        out.ti[0][k] = apart ? 0.0 : -arm_i * nfx - mx;  // (x_c - x_i) x (-f_j) - m_j
        out.ti[1][k] = apart ? 0.0 : -arm_i * nfy - my;
        out.ti[2][k] = apart ? 0.0 : -arm_i * nfz - mz;
        out.tj[0][k] = apart ? 0.0 : -arm_j * nfx + mx;  // (x_c - x_j) x f_j + m_j
        out.tj[1][k] = apart ? 0.0 : -arm_j * nfy + my;
        out.tj[2][k] = apart ? 0.0 : -arm_j * nfz + mz;
        // A broken bond's forces stay as they are (cleared when it broke).
        st.fn[k] = intact ? fn : fn0;
        st.fs[0][k] = intact ? fsx : fsx0, st.fs[1][k] = intact ? fsy : fsy0;
        st.fs[2][k] = intact ? fsz : fsz0;
        st.mt[k] = intact ? mt : mt0;
        st.mb[0][k] = intact ? mbx : mbx0, st.mb[1][k] = intact ? mby : mby0;
        st.mb[2][k] = intact ? mbz : mbz0;
        const bool fails = intact & (tensile | shear);
        l.verdict[k] = !fails ? 0.0 : tensile ? 1.0 : 2.0;
        failed |= fails;
    }
    return failed != 0;
}

}  // namespace

BondLaneSection make_lane_section(const ParallelBond::Params& bp, const LinearContact::Params& cp,
                                  double ri, double rj) {
    const ParallelBond::Section sec = ParallelBond::section(bp, std::min(ri, rj), ri + rj);
    const LinearContact::Stiffness lin = LinearContact::stiffness(cp, std::min(ri, rj), ri + rj);
    return {sec.kn * sec.area,        // ParallelBond::update's products
            sec.ks * sec.area,
            sec.ks * sec.polar,
            sec.kn * sec.inertia,
            sec.inv_area,             // ParallelBond::check's
            bp.moment_factor * 4.0 * sec.inv_area * sec.inv_rb,
            bp.moment_factor * 2.0 * sec.inv_area * sec.inv_rb,
            lin.kn,
            lin.ks,
            ri,
            rj};
}

// One copy per instruction set, all giving the same bits (isa.h).
namespace {
[[gnu::always_inline]] inline bool either(BondLanes& l, const BondLaneConstants& c) {
    return l.uniform ? lanes<true>(l, c) : lanes<false>(l, c);
}
#if FRAGKIT_ISA_COPIES
FRAGKIT_TARGET_AVX512 bool avx512(BondLanes& l, const BondLaneConstants& c) { return either(l, c); }
FRAGKIT_TARGET_AVX2 bool avx2(BondLanes& l, const BondLaneConstants& c) { return either(l, c); }
#endif
bool baseline(BondLanes& l, const BondLaneConstants& c) { return either(l, c); }
}  // namespace

BondLanesKernel bond_lanes_kernel(Isa isa) {
#if FRAGKIT_ISA_COPIES
    if (isa == Isa::kAvx512) return avx512;
    if (isa == Isa::kAvx2) return avx2;
#endif
    return isa == Isa::kBaseline ? baseline : nullptr;
}

bool compute_bond_lanes(BondLanes& l, const BondLaneConstants& c) {
    static const BondLanesKernel best = bond_lanes_kernel(best_isa());
    return best(l, c);
}

}  // namespace fragkit
