// The vectorised bond kernel (solver/bond_lanes.h) against the scalar laws it mirrors, bit for
// bit. The laws' own tests (bond_law_test, contact_law_test) check the physics through the
// scalar functions; this test carries their verdicts over to the kernel the solver runs. No
// tolerance: the kernel promises the same operations in the same order, so any difference,
// even one ulp, means it has drifted from the laws.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <random>

#include "solver/bond_lanes.h"
#include "solver/pair_geometry.h"

namespace fragkit {
namespace {

// What the solver's bond kernel computed before it was vectorised: one bond, scalar.
struct Scalar {
    Vec3 f = Vec3::Zero(), ti = Vec3::Zero(), tj = Vec3::Zero();
    double cfn = 0;
    Vec3 cfs = Vec3::Zero();
    ParallelBond::State st{};
    BondState verdict = BondState::Intact;
};

Scalar scalar_bond(const Vec3& xi, const Vec3& xj, const Vec3& vi, const Vec3& vj, const Vec3& wi,
                   const Vec3& wj, double ri, double rj, double dt, bool intact, Vec3 cfs,
                   ParallelBond::State st, const ParallelBond::Params& bp,
                   const LinearContact::Params& cp) {
    Scalar out;
    out.st = st;
    const double reach = ri + rj;
    if (!intact && (xj - xi).squaredNorm() > reach * reach) return out;  // apart: all zero
    const ParallelBond::Section sec = ParallelBond::section(bp, std::min(ri, rj), ri + rj);
    const LinearContact::Stiffness lin = LinearContact::stiffness(cp, std::min(ri, rj), ri + rj);
    const PairGeometry g = ball_pair_geometry(xi, xj, vi, vj, wi, wj, ri, rj, dt);
    const Vec3& n = g.k.n;
    Vec3 f_j = Vec3::Zero();
    if (g.k.gap <= 0.0) {
        const LinearContact::Force lf = LinearContact::compute(g.k, lin, cp.friction, cfs);
        out.cfs = cfs;
        out.cfn = lf.fn;
        f_j = lf.fn * n + cfs;
    }
    Vec3 m_j = Vec3::Zero();
    if (intact) {
        ParallelBond::update(g.k, sec, st);
        out.st = st;
        out.verdict = ParallelBond::check(st, sec, bp, std::tan(bp.friction_angle));
        if (out.verdict == BondState::Intact) {
            f_j += -st.fn * n + st.fs;
            m_j = st.mt * n + st.mb;
        }
    }
    const Vec3 nxf = n.cross(f_j);
    out.f = f_j;
    out.ti = -g.arm_i * nxf - m_j;
    out.tj = -g.arm_j * nxf + m_j;
    return out;
}

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

// Compare two values bit for bit, except that +0 and -0 are the same force (the solver only
// ever adds these values to sums that start at +0).
void expect_same(double lane, double scalar, const char* what, int k) {
    if (lane == 0.0 && scalar == 0.0) return;
    EXPECT_EQ(bits(lane), bits(scalar)) << what << " lane " << k << ": " << lane << " vs " << scalar;
}

struct Regimes {
    int tensile = 0, shear = 0, holding = 0, touching = 0, sliding = 0, apart = 0;
};

// A block of bonds in every regime the kernel has: apart and touching linear contacts,
// sliding, bonds far from and near their strengths (so some fail in tension, some in shear),
// broken bonds apart and overlapping. `mixed` gives the lanes different radii.
void check_block(BondLanesKernel kernel, bool mixed, unsigned seed, Regimes& seen) {
    ParallelBond::Params bp;
    bp.radius_multiplier = 1.6;
    bp.friction_angle = 0.3;
    LinearContact::Params cp;
    cp.stiffness_ratio = 1.5;
    const double dt = 4e-7;
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    auto vec = [&](double scale) -> Vec3 {
        const double a = u(rng), b = u(rng), c = u(rng);  // in this order on every compiler
        return Vec3(a, b, c) * scale;
    };

    BondLanes lanes;
    BondForceBlock forces{};
    BondLoadBlock loads{};
    lanes.state = &forces;
    lanes.load = &loads;
    lanes.count = BondLanes::kWidth;
    lanes.uniform = !mixed;
    const double r0 = 1.5e-3;
    lanes.section = make_lane_section(bp, cp, r0, r0);
    struct Input {
        Vec3 xi, xj, vi, vj, wi, wj, cfs;
        double ri, rj;
        bool intact;
        ParallelBond::State st;
    };
    std::vector<Input> in(BondLanes::kWidth);
    for (int k = 0; k < lanes.count; ++k) {
        Input& b = in[k];
        b.ri = mixed ? r0 * (0.7 + 0.3 * (k % 4)) : r0;
        b.rj = mixed ? r0 * (0.8 + 0.25 * (k % 3)) : r0;
        // Surface gaps from -2 um (overlap) to +2 um; every eighth broken bond well apart.
        const double gap = (k % 8 == 7) ? 5e-5 : 2e-6 * u(rng);
        b.xi = vec(1e-2);
        b.xj = b.xi + (b.ri + b.rj + gap) * vec(1.0).normalized();
        b.vi = vec(0.05), b.vj = vec(0.05), b.wi = vec(20.0), b.wj = vec(20.0);
        b.intact = (k % 4) != 3;
        // Stored forces up to the bond's strength scale (A sigma_c ~ 30 N here), so that some
        // bonds fail this step in tension and some in shear; large stored contact shear slides.
        const double area = kPi * std::pow(bp.radius_multiplier * std::min(b.ri, b.rj), 2);
        const double scale = (k % 5 == 0) ? 1.2 : 0.6;
        b.st = b.intact ? ParallelBond::State{scale * area * bp.tensile_strength * u(rng),
                                              vec(scale * area * bp.cohesion * 0.5),
                                              1e-3 * scale * u(rng), vec(1e-3 * scale)}
                        : ParallelBond::State{0.0, Vec3::Zero(), 0.0, Vec3::Zero()};
        if (b.intact && k % 5 == 1)  // compressed and sheared past c - sigma tan(phi)
            b.st = {-0.5 * area * bp.tensile_strength, vec(1.0).normalized() * 1.5 * area * bp.cohesion,
                    1e-5 * u(rng), vec(1e-5)};
        b.cfs = vec((k % 3 == 0) ? 50.0 : 0.01);
        for (int d = 0; d < 3; ++d) {
            lanes.xi[d][k] = b.xi[d], lanes.xj[d][k] = b.xj[d];
            lanes.vi[d][k] = b.vi[d], lanes.vj[d][k] = b.vj[d];
            lanes.wi[d][k] = b.wi[d], lanes.wj[d][k] = b.wj[d];
            forces.cfs[d][k] = b.cfs[d];
            forces.fs[d][k] = b.st.fs[d], forces.mb[d][k] = b.st.mb[d];
        }
        lanes.ri[k] = b.ri, lanes.rj[k] = b.rj;
        lanes.intact[k] = b.intact ? 1.0 : 0.0;
        forces.fn[k] = b.st.fn, forces.mt[k] = b.st.mt;
        if (mixed) lanes.set_lane_section(k, make_lane_section(bp, cp, b.ri, b.rj));
    }
    const BondLaneConstants c{dt, cp.friction, bp.tensile_strength, bp.cohesion,
                              std::tan(bp.friction_angle)};
    const bool any = kernel(lanes, c);

    int& tensile = seen.tensile;
    int& shear = seen.shear;
    int& holding = seen.holding;
    int& touching = seen.touching;
    int& sliding = seen.sliding;
    int& apart = seen.apart;
    bool any_scalar = false;
    for (int k = 0; k < lanes.count; ++k) {
        const Input& b = in[k];
        const Scalar s = scalar_bond(b.xi, b.xj, b.vi, b.vj, b.wi, b.wj, b.ri, b.rj, dt, b.intact,
                                     b.cfs, b.st, bp, cp);
        for (int d = 0; d < 3; ++d) {
            expect_same(loads.f[d][k], s.f[d], "force", k);
            expect_same(loads.ti[d][k], s.ti[d], "torque i", k);
            expect_same(loads.tj[d][k], s.tj[d], "torque j", k);
            expect_same(forces.cfs[d][k], s.cfs[d], "contact shear", k);
        }
        expect_same(forces.cfn[k], s.cfn, "contact normal", k);
        const double want = s.verdict == BondState::BrokenTensile ? 1.0
                            : s.verdict == BondState::BrokenShear ? 2.0
                                                                   : 0.0;
        EXPECT_EQ(lanes.verdict[k], want) << "verdict lane " << k;
        any_scalar = any_scalar || want != 0.0;
        if (b.intact) {  // the bond's own state, as the caller stores it
            expect_same(forces.fn[k], s.st.fn, "bond normal", k);
            expect_same(forces.mt[k], s.st.mt, "bond twist", k);
            for (int d = 0; d < 3; ++d) {
                expect_same(forces.fs[d][k], s.st.fs[d], "bond shear", k);
                expect_same(forces.mb[d][k], s.st.mb[d], "bond bending", k);
            }
            holding += want == 0.0;
        } else {  // a broken bond's forces are left as they were
            expect_same(forces.fn[k], b.st.fn, "broken bond normal", k);
            expect_same(forces.mt[k], b.st.mt, "broken bond twist", k);
            for (int d = 0; d < 3; ++d) {
                expect_same(forces.fs[d][k], b.st.fs[d], "broken bond shear", k);
                expect_same(forces.mb[d][k], b.st.mb[d], "broken bond bending", k);
            }
            if ((b.xj - b.xi).norm() > b.ri + b.rj) ++apart;
        }
        tensile += want == 1.0;
        shear += want == 2.0;
        touching += s.cfn > 0.0;
        sliding += s.cfn > 0.0 && std::abs(s.cfs.norm() - cp.friction * s.cfn) < 1e-9 * s.cfn;
    }
    EXPECT_EQ(any, any_scalar);
}

// The blocks really covered every regime (else the comparison proves less than it says).
void expect_every_regime(const Regimes& seen) {
    EXPECT_GT(seen.tensile, 0);
    EXPECT_GT(seen.shear, 0);
    EXPECT_GT(seen.holding, 0);
    EXPECT_GT(seen.touching, 0);
    EXPECT_GT(seen.sliding, 0);
    EXPECT_GT(seen.apart, 0);
}

// Every copy of the kernel this CPU can run (isa.h), each on the same twenty blocks.
void check_every_copy(bool mixed) {
    for (Isa isa : available_isas()) {
        SCOPED_TRACE(isa_name(isa));
        const BondLanesKernel kernel = bond_lanes_kernel(isa);
        ASSERT_NE(kernel, nullptr);
        Regimes seen;
        for (unsigned seed = 1; seed <= 20; ++seed) check_block(kernel, mixed, seed, seen);
        expect_every_regime(seen);
    }
}

TEST(BondLanes, EqualBallsGiveBitwiseTheScalarLaws) { check_every_copy(false); }

TEST(BondLanes, MixedRadiiGiveBitwiseTheScalarLaws) { check_every_copy(true); }

}  // namespace
}  // namespace fragkit
