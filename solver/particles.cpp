#include "particles.h"

namespace fragkit {

Particles Particles::make(const std::vector<Vec3>& centres, const std::vector<double>& radii,
                          double density) {
    FRAGKIT_ASSERT(centres.size() == radii.size());
    const int n = static_cast<int>(centres.size());
    Particles p;
    p.x.resize(3, n);
    p.v.setZero(3, n);
    p.w.setZero(3, n);
    p.f.setZero(3, n);
    p.t.setZero(3, n);
    p.radius.resize(n);
    p.mass.resize(n);
    p.inertia.resize(n);
    p.inv_mass.resize(n);
    p.inv_inertia.resize(n);
    p.fixed.assign(n, 0);
    for (int i = 0; i < n; ++i) {
        const double r = radii[i];
        FRAGKIT_ASSERT(r > 0);
        p.x.col(i) = centres[i];
        p.radius[i] = r;
        p.mass[i] = density * 4.0 / 3.0 * kPi * r * r * r;
        p.inertia[i] = 0.4 * p.mass[i] * r * r;  // solid sphere
        p.inv_mass[i] = 1.0 / p.mass[i];
        p.inv_inertia[i] = 1.0 / p.inertia[i];
    }
    return p;
}

void Particles::fix(int i) {
    fixed[i] = 1;
    inv_mass[i] = 0;
    inv_inertia[i] = 0;
}

void Particles::scale_inertia(double factor) {
    for (int i = 0; i < size(); ++i) {
        if (fixed[i]) continue;
        inv_mass[i] = 1.0 / (mass[i] * factor);
        inv_inertia[i] = 1.0 / (inertia[i] * factor);
    }
}

}  // namespace fragkit
