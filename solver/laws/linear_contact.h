// The linear contact model of PFC (Itasca, contact model "linear"), used for the unbonded
// part of every ball-ball contact and for every ball-wall contact (physics.md):
//   kn = A E* / L, ks = kn / kappa*, A = pi r^2,
//   r = min(R1, R2), L = R1 + R2 (ball-ball);  r = R1, L = R1 (ball-wall);
//   Fn = kn (-g) >= 0 when g <= 0 (compression positive, no tension);
//   Fs <- rotate(Fs) - ks dUs, then |Fs| <= mu Fn (Coulomb slip).
#pragma once

#include <algorithm>
#include <cmath>
#include <string_view>

#include "kinematics.h"

namespace fragkit {

struct LinearContact {
    static constexpr std::string_view name = "linear";

    struct Params {
        double effective_modulus = 0.14e9;  ///< E* [Pa]
        double stiffness_ratio = 1.0;       ///< kappa* = kn / ks [-]
        double friction = 0.5;              ///< mu [-]
    };

    struct Stiffness {
        double kn;  ///< normal stiffness [N/m]
        double ks;  ///< shear stiffness [N/m]
    };

    /// Stiffness of a contact whose cross-section radius is r [m] and length L [m].
    static Stiffness stiffness(const Params& p, double r, double length) {
        return stiffness(p.effective_modulus, p.stiffness_ratio, r, length);
    }

    /// The same on plain doubles, as the contact lanes call it (contact_lanes.cpp).
    [[gnu::always_inline]] static Stiffness stiffness(double effective_modulus,
                                                      double stiffness_ratio, double r,
                                                      double length) {
        const double kn = kPi * r * r * effective_modulus / length;
        return {kn, kn / stiffness_ratio};
    }

    struct Force {
        double fn;     ///< normal force, compression positive [N]
        bool sliding;  ///< the shear force sits on the Coulomb limit
    };

    /// One step of the law, on plain doubles: the one source of its arithmetic, run by
    /// compute() for one contact and by the lane kernels (solver/contact_lanes.cpp,
    /// bond_lanes.cpp) across contacts in a vectorised loop, where only flat records of
    /// doubles vectorise. n and gap the contact's normal and gap, dus its shear displacement
    /// increment, fs the stored shear force on body 2: rotated into the contact plane (as
    /// rotate_into_plane), updated and held to the Coulomb limit; apart (gap > 0) the force and
    /// the shear history are cleared. Each product and sum associates as Eigen's on a Vec3,
    /// and selects stand for branches, so both callers get the same bits.
    struct Step {
        double fsx, fsy, fsz;  ///< the new shear force on body 2 [N]
        double fn;             ///< normal force, compression positive [N]
        double slides;         ///< 1: the shear force sits on the Coulomb limit, else 0
    };
    [[gnu::always_inline]] static Step step(double nx, double ny, double nz, double gap,
                                            double dusx, double dusy, double dusz, double kn,
                                            double ks, double friction, double fsx, double fsy,
                                            double fsz) {
        const bool touching = gap <= 0.0;
        const double sdot = (fsx * nx + fsy * ny) + fsz * nz;
        fsx = (fsx - sdot * nx) - ks * dusx;
        fsy = (fsy - sdot * ny) - ks * dusy;
        fsz = (fsz - sdot * nz) - ks * dusz;
        const double fn = -kn * gap;
        const double limit = friction * fn;
        const double fs2 = (fsx * fsx + fsy * fsy) + fsz * fsz;
        const bool slides = fs2 > limit * limit;
        const double slip = limit / std::sqrt(fs2);  // used only where it slides
        return {!touching ? 0.0 : slides ? fsx * slip : fsx,
                !touching ? 0.0 : slides ? fsy * slip : fsy,
                !touching ? 0.0 : slides ? fsz * slip : fsz, touching ? fn : 0.0,
                !touching ? 0.0 : slides ? 1.0 : 0.0};
    }

    /// Advance the contact over one step. `io_fs` is the stored shear force on body 2 [N]; on
    /// return it holds the new one. The force on body 2 is fn n + io_fs.
    static Force compute(const PairKinematics& k, const Stiffness& s, double friction,
                         Vec3& io_fs) {
        const Step r = step(k.n.x(), k.n.y(), k.n.z(), k.gap, k.dus.x(), k.dus.y(), k.dus.z(),
                            s.kn, s.ks, friction, io_fs.x(), io_fs.y(), io_fs.z());
        io_fs = Vec3(r.fsx, r.fsy, r.fsz);
        return {r.fn, r.slides != 0.0};
    }

    /// Elastic energy stored in the contact [J].
    static double energy(double fn, const Vec3& fs, const Stiffness& s) {
        return 0.5 * fn * fn / s.kn + 0.5 * fs.squaredNorm() / s.ks;
    }
};

}  // namespace fragkit
