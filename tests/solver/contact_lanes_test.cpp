// The vectorised ball-contact kernel (solver/contact_lanes.h) against the scalar geometry and
// contact law it mirrors, bit for bit, as bond_lanes_test does for bonds. No tolerance: the
// kernel promises the same operations in the same order.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <random>

#include "solver/contact_lanes.h"
#include "solver/pair_geometry.h"

namespace fragkit {
namespace {

// What the contact pass (Simulation::contact_pass, now contact_loads) computed for a touching
// candidate before it was vectorised.
struct Scalar {
    Vec3 f, ti, tj, fs;
    double fn;
};

Scalar scalar_contact(const Vec3& xi, const Vec3& xj, const Vec3& vi, const Vec3& vj,
                      const Vec3& wi, const Vec3& wj, double ri, double rj, double dt, Vec3 fs,
                      const LinearContact::Params& cp) {
    const PairGeometry g = ball_pair_geometry(xi, xj, vi, vj, wi, wj, ri, rj, dt);
    const LinearContact::Stiffness s = LinearContact::stiffness(cp, std::min(ri, rj), ri + rj);
    const LinearContact::Force lf = LinearContact::compute(g.k, s, cp.friction, fs);
    const Vec3 f_j = lf.fn * g.k.n + fs;
    const Vec3 nxf = g.k.n.cross(f_j);
    return {f_j, -g.arm_i * nxf, -g.arm_j * nxf, fs, lf.fn};
}

std::uint64_t bits(double v) { return std::bit_cast<std::uint64_t>(v); }

void expect_same(double lane, double scalar, const char* what, int k) {
    EXPECT_EQ(bits(lane), bits(scalar)) << what << " lane " << k << ": " << lane << " vs " << scalar;
}

struct Regimes {
    int sticking = 0, sliding = 0, gap = 0;
};

// A block of contacts: overlapping and sticking, overlapping and sliding (a large stored shear
// force), and with a small gap (staged only when rounding puts a pair on the caller's side of
// the distance test, but the lanes must clear it). `mixed` gives the lanes different radii.
void check_block(ContactLanesKernel kernel, bool mixed, unsigned seed, Regimes& seen) {
    LinearContact::Params cp;
    cp.stiffness_ratio = 1.5;
    cp.friction = 0.4;
    const double dt = 4e-7, r0 = 1.5e-3;
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    auto vec = [&](double scale) -> Vec3 {
        const double a = u(rng), b = u(rng), c = u(rng);  // in this order on every compiler
        return Vec3(a, b, c) * scale;
    };
    ContactLanes lanes;
    lanes.count = ContactLanes::kWidth;
    lanes.uniform = !mixed;
    lanes.r = r0;
    const LinearContact::Stiffness s0 = LinearContact::stiffness(cp, r0, r0 + r0);
    lanes.kn = s0.kn, lanes.ks = s0.ks;
    struct Input {
        Vec3 xi, xj, vi, vj, wi, wj, fs;
        double ri, rj;
    };
    std::vector<Input> in(ContactLanes::kWidth);
    for (int k = 0; k < lanes.count; ++k) {
        Input& c = in[k];
        c.ri = mixed ? r0 * (0.7 + 0.3 * (k % 4)) : r0;
        c.rj = mixed ? r0 * (0.8 + 0.25 * (k % 3)) : r0;
        // Overlaps up to 2 um; every eighth lane 1 um apart.
        const double gap = (k % 8 == 7) ? 1e-6 : -2e-6 * (0.05 + 0.95 * std::abs(u(rng)));
        c.xi = vec(1e-2);
        c.xj = c.xi + (c.ri + c.rj + gap) * vec(1.0).normalized();
        c.vi = vec(0.05), c.vj = vec(0.05), c.wi = vec(20.0), c.wj = vec(20.0);
        c.fs = vec((k % 3 == 0) ? 50.0 : 0.01);  // 50 N is past mu Fn: slides
        for (int d = 0; d < 3; ++d) {
            lanes.xi[d][k] = c.xi[d], lanes.xj[d][k] = c.xj[d];
            lanes.vi[d][k] = c.vi[d], lanes.vj[d][k] = c.vj[d];
            lanes.wi[d][k] = c.wi[d], lanes.wj[d][k] = c.wj[d];
            lanes.fs[d][k] = c.fs[d];
        }
        lanes.ri[k] = c.ri, lanes.rj[k] = c.rj;
    }
    kernel(lanes, {dt, cp});
    for (int k = 0; k < lanes.count; ++k) {
        const Input& c = in[k];
        const Scalar s =
            scalar_contact(c.xi, c.xj, c.vi, c.vj, c.wi, c.wj, c.ri, c.rj, dt, c.fs, cp);
        for (int d = 0; d < 3; ++d) {
            expect_same(lanes.f[d][k], s.f[d], "force", k);
            expect_same(lanes.ti[d][k], s.ti[d], "torque i", k);
            expect_same(lanes.tj[d][k], s.tj[d], "torque j", k);
            expect_same(lanes.fs[d][k], s.fs[d], "shear force", k);
        }
        expect_same(lanes.fn[k], s.fn, "normal force", k);
        seen.gap += s.fn == 0.0;
        const bool at_limit = std::abs(s.fs.norm() - cp.friction * s.fn) < 1e-9 * s.fn;
        seen.sliding += s.fn > 0.0 && at_limit;
        seen.sticking += s.fn > 0.0 && !at_limit;
    }
}

// Twenty blocks, and every regime met in them (else the comparison proves less than it says),
// for every copy of the kernel this CPU can run (isa.h).
void check_blocks(bool mixed) {
    for (Isa isa : available_isas()) {
        SCOPED_TRACE(isa_name(isa));
        const ContactLanesKernel kernel = contact_lanes_kernel(isa);
        ASSERT_NE(kernel, nullptr);
        Regimes seen;
        for (unsigned seed = 1; seed <= 20; ++seed) check_block(kernel, mixed, seed, seen);
        EXPECT_GT(seen.sticking, 0);
        EXPECT_GT(seen.sliding, 0);
        EXPECT_GT(seen.gap, 0);
    }
}

TEST(ContactLanes, UniformRadiiMatchTheScalarLawBitForBit) { check_blocks(false); }

TEST(ContactLanes, MixedRadiiMatchTheScalarLawBitForBit) { check_blocks(true); }

}  // namespace
}  // namespace fragkit
