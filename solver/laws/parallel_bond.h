// The linear parallel bond of Potyondy & Cundall (2004), "A bonded-particle model for rock",
// Int. J. Rock Mech. Min. Sci. 41:1329-1364, eqs. 5-12, in the form of PFC 5's "linearpbond":
//   Rb = lambda min(R1, R2), A = pi Rb^2, I = pi Rb^4 / 4, J = pi Rb^4 / 2,
//   kn_b = E-bar / L, ks_b = kn_b / kappa-bar (stiffness per unit area, L = R1 + R2),
//   Fn += kn_b A dUn (tension positive), Fs -= ks_b A dUs, Mt -= ks_b J dTheta_t,
//   Mb -= kn_b I dTheta_b,
//   sigma = Fn/A + beta |Mb| Rb / I,  tau = |Fs|/A + beta |Mt| Rb / J,
//   tensile failure if sigma >= sigma_c, else shear failure if tau >= c - sigma_n tan(phi),
//   with sigma_n = Fn/A capped at sigma_c.
// The force of the bond on ball 2 is -Fn n + Fs, its moment on ball 2 is Mt n + Mb.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string_view>

#include "kinematics.h"

namespace fragkit {

/// A bond's state. BrokenUnspecified is never produced by fragkit's own law: it marks breaks
/// imported from codes that record no failure mode (LAMMPS BPM, docs/interop.md).
enum class BondState : std::uint8_t {
    Intact = 0,
    BrokenTensile = 1,
    BrokenShear = 2,
    BrokenUnspecified = 3,
};

struct ParallelBond {
    static constexpr std::string_view name = "linearpbond";

    struct Params {
        double effective_modulus = 0.14e9;  ///< E-bar [Pa]
        double stiffness_ratio = 1.0;       ///< kappa-bar = kn_b / ks_b [-]
        double tensile_strength = 1.3e6;    ///< sigma_c [Pa]
        double cohesion = 7.0e6;            ///< c [Pa]
        double friction_angle = 0.0;        ///< phi [rad]
        double radius_multiplier = 1.0;     ///< lambda [-]
        double moment_factor = 1.0;         ///< beta [-]
    };

    /// Geometry and stiffness of one bond's cross-section.
    struct Section {
        double rb;        ///< bond radius [m]
        double area;      ///< A [m^2]
        double inertia;   ///< I [m^4]
        double polar;     ///< J [m^4]
        double kn;        ///< normal stiffness per unit area [Pa/m]
        double ks;        ///< shear stiffness per unit area [Pa/m]
        double inv_area;  ///< 1 / A [1/m^2]
        double inv_rb;    ///< 1 / Rb [1/m]
    };

    /// Two divisions; everything else is products, since the kernel calls this per bond.
    static Section section(const Params& p, double r_min, double length) {
        const double rb = p.radius_multiplier * r_min;
        const double rb2 = rb * rb;
        const double inv_rb = 1.0 / rb;
        const double kn = p.effective_modulus * (1.0 / length);
        const double area = kPi * rb2;
        return {rb,  area, 0.25 * area * rb2, 0.5 * area * rb2, kn, kn / p.stiffness_ratio,
                inv_rb * inv_rb * (1.0 / kPi), inv_rb};
    }

    /// Forces and moments the bond carries, acting on ball 2.
    struct State {
        double fn;  ///< normal force, tension positive [N]
        Vec3 fs;    ///< shear force [N]
        double mt;  ///< twisting moment about n [N m]
        Vec3 mb;    ///< bending moment [N m]
    };

    /// The incremental elastic update over one step (P&C 2004 eqs. 8-9), on plain doubles:
    /// the one source of its arithmetic, run by update() for one bond and by the lane kernel
    /// (solver/bond_lanes.cpp) across bonds, as LinearContact::step is. The shear force and
    /// bending moment are rotated into the contact plane (rotate_into_plane), then every force
    /// and moment advances by the section's stiffness products (kn_b A, ks_b A, ks_b J, kn_b I)
    /// times the step's increments.
    struct Forces {
        double fn, fsx, fsy, fsz, mt, mbx, mby, mbz;
    };
    [[gnu::always_inline]] static Forces step(double nx, double ny, double nz, double dun,
                                              double dusx, double dusy, double dusz, double dtt,
                                              double dtbx, double dtby, double dtbz,
                                              double kn_area, double ks_area, double ks_polar,
                                              double kn_inertia, double fn, double fsx,
                                              double fsy, double fsz, double mt, double mbx,
                                              double mby, double mbz) {
        const double sdot = (fsx * nx + fsy * ny) + fsz * nz;
        const double mdot = (mbx * nx + mby * ny) + mbz * nz;
        return {fn + kn_area * dun,
                (fsx - sdot * nx) - ks_area * dusx,
                (fsy - sdot * ny) - ks_area * dusy,
                (fsz - sdot * nz) - ks_area * dusz,
                mt - ks_polar * dtt,
                (mbx - mdot * nx) - kn_inertia * dtbx,
                (mby - mdot * ny) - kn_inertia * dtby,
                (mbz - mdot * nz) - kn_inertia * dtbz};
    }

    /// Incremental elastic update over one step (step()).
    static void update(const PairKinematics& k, const Section& s, State& io) {
        const Forces r = step(k.n.x(), k.n.y(), k.n.z(), k.dun, k.dus.x(), k.dus.y(), k.dus.z(),
                              k.dtheta_t, k.dtheta_b.x(), k.dtheta_b.y(), k.dtheta_b.z(),
                              s.kn * s.area, s.ks * s.area, s.ks * s.polar, s.kn * s.inertia,
                              io.fn, io.fs.x(), io.fs.y(), io.fs.z(), io.mt, io.mb.x(),
                              io.mb.y(), io.mb.z());
        io = {r.fn, Vec3(r.fsx, r.fsy, r.fsz), r.mt, Vec3(r.mbx, r.mby, r.mbz)};
    }

    struct Stress {
        double sigma;           ///< peak normal stress at the bond's edge, tension + [Pa]
        double tau;             ///< peak shear stress at the bond's edge [Pa]
        double shear_strength;  ///< tau_c = c - sigma_n tan(phi) [Pa]
    };

    /// Peak stresses (P&C 2004 eq. 12) and the shear strength they are tested against.
    /// `tan_phi` is tan(friction_angle), precomputed by the caller.
    static Stress stress(const State& st, const Section& s, const Params& p, double tan_phi) {
        const double sigma_n = st.fn / s.area;
        const double sigma = sigma_n + p.moment_factor * st.mb.norm() * s.rb / s.inertia;
        const double tau =
            st.fs.norm() / s.area + p.moment_factor * std::abs(st.mt) * s.rb / s.polar;
        const double sigma_cap = std::min(sigma_n, p.tensile_strength);
        return {sigma, tau, p.cohesion - sigma_cap * tan_phi};
    }

    /// Tension is tested first, then shear (physics.md).
    static BondState failure(const Stress& st, const Params& p) {
        if (st.sigma >= p.tensile_strength) return BondState::BrokenTensile;
        if (st.tau >= st.shear_strength) return BondState::BrokenShear;
        return BondState::Intact;
    }

    /// The same verdict as failure(stress(...)) without its two square roots: with
    /// Rb/I = 4/(A Rb) and Rb/J = 2/(A Rb), "s0 + k |M| >= limit" is decided as
    /// "limit - s0 <= 0 or k^2 |M|^2 >= (limit - s0)^2". The stress itself is only computed
    /// for the rare bond that breaks.
    static BondState check(const State& st, const Section& s, const Params& p, double tan_phi) {
        bool tensile, shear;
        failure_test(st.fn, st.fs.x(), st.fs.y(), st.fs.z(), st.mt, st.mb.x(), st.mb.y(),
                     st.mb.z(), s.inv_area, p.moment_factor * 4.0 * s.inv_area * s.inv_rb,
                     p.moment_factor * 2.0 * s.inv_area * s.inv_rb, p.tensile_strength,
                     p.cohesion, tan_phi, tensile, shear);
        return tensile ? BondState::BrokenTensile
                       : shear ? BondState::BrokenShear : BondState::Intact;  // tension first
    }

    /// check()'s two tests on plain doubles, as the bond lanes call it too (bond_lanes.cpp):
    /// `tensile` and `shear` say whether each limit is reached (both are evaluated; check()
    /// decides tension first). `bend` = beta Rb / I, `twist` = beta Rb / J. Branch-free, squared
    /// norms summed in index order as Eigen's are, and the answers given through references:
    /// GCC 12 vectorises the lanes' loop with this inlined, but with the two answers returned
    /// as a struct it emits no vector code for the loop at all (the step 2.3x slower).
    [[gnu::always_inline]] static void failure_test(double fn, double fsx, double fsy, double fsz,
                                                    double mt, double mbx, double mby,
                                                    double mbz, double inv_area, double bend,
                                                    double twist, double tensile_strength,
                                                    double cohesion, double tan_phi,
                                                    bool& tensile, bool& shear) {
        const double sigma_n = fn * inv_area;
        const double t_margin = tensile_strength - sigma_n;
        const double mb2 = (mbx * mbx + mby * mby) + mbz * mbz;
        tensile = (t_margin <= 0.0) | (bend * bend * mb2 >= t_margin * t_margin);
        const double sigma_cap = tensile_strength < sigma_n ? tensile_strength : sigma_n;
        const double tau_c = cohesion - sigma_cap * tan_phi;
        const double s_margin = tau_c - twist * std::abs(mt);
        const double fs2 = (fsx * fsx + fsy * fsy) + fsz * fsz;
        shear = (s_margin <= 0.0) | (fs2 * inv_area * inv_area >= s_margin * s_margin);
    }

    /// >= 1 means broken (LAMMPS "breaking" convention), for reporting how close a bond is.
    static double failure_ratio(const Stress& st, const Params& p) {
        return std::max(st.sigma / p.tensile_strength, st.tau / st.shear_strength);
    }

    /// Elastic energy stored in the bond [J].
    static double energy(const State& st, const Section& s) {
        return 0.5 * st.fn * st.fn / (s.kn * s.area) +
               0.5 * st.fs.squaredNorm() / (s.ks * s.area) +
               0.5 * st.mt * st.mt / (s.ks * s.polar) +
               0.5 * st.mb.squaredNorm() / (s.kn * s.inertia);
    }
};

}  // namespace fragkit
