// The linear contact model of PFC (Itasca, contact model "linear"), used for the unbonded
// part of every ball-ball contact and for every ball-wall contact (physics.md):
//   kn = A E* / L, ks = kn / kappa*, A = pi r^2,
//   r = min(R1, R2), L = R1 + R2 (ball-ball);  r = R1, L = R1 (ball-wall);
//   Fn = kn (-g) >= 0 when g <= 0 (compression positive, no tension);
//   Fs <- rotate(Fs) - ks dUs, then |Fs| <= mu Fn (Coulomb slip).
#pragma once

#include <algorithm>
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
        const double kn = kPi * r * r * p.effective_modulus / length;
        return {kn, kn / p.stiffness_ratio};
    }

    struct Force {
        double fn;     ///< normal force, compression positive [N]
        bool sliding;  ///< the shear force sits on the Coulomb limit
    };

    /// Advance the contact over one step. `io_fs` is the stored shear force on body 2 [N]; on
    /// return it holds the new one. The force on body 2 is fn n + io_fs.
    static Force compute(const PairKinematics& k, const Stiffness& s, double friction,
                         Vec3& io_fs) {
        if (k.gap > 0.0) {
            io_fs.setZero();  // contact lost: the shear history goes with it
            return {0.0, false};
        }
        rotate_into_plane(k.n, io_fs);
        io_fs -= s.ks * k.dus;
        const double fn = -s.kn * k.gap;
        const double limit = friction * fn;
        const double fs2 = io_fs.squaredNorm();
        if (fs2 > limit * limit) {
            io_fs *= limit / std::sqrt(fs2);
            return {fn, true};
        }
        return {fn, false};
    }

    /// Elastic energy stored in the contact [J].
    static double energy(double fn, const Vec3& fs, const Stiffness& s) {
        return 0.5 * fn * fn / s.kn + 0.5 * fs.squaredNorm() / s.ks;
    }
};

}  // namespace fragkit
