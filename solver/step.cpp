// One time step as a sequence of named stages over the arrays (style.md, principle 6).
//
// Determinism: every pair kernel writes only its own PairLoad slot, and each ball then sums
// the loads of its pairs in a fixed (pair index) order. No floating-point sum depends on how
// OpenMP splits the loops, so the same case gives bitwise the same state for any number of
// threads. Bond failures found in parallel are sorted by bond index before they are emitted.
#include <algorithm>
#include <chrono>

#include "pair_geometry.h"
#include "simulation.h"

namespace fragkit {
namespace {

using Clock = std::chrono::steady_clock;

// Below this many items a loop runs on one thread: forking costs more than it saves, and on a
// busy machine a spinning partner thread costs far more.
constexpr int kParallelMin = 2048;

double seconds_since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

std::uint32_t Simulation::advance(long steps) {
    for (long s = 0; s < steps; ++s) {
        const std::uint32_t status = step_once();
        if (status != kStepOk) return status;
    }
    return kStepOk;
}

std::uint32_t Simulation::step_once() {
    std::uint32_t status = kStepOk;
    auto t0 = Clock::now();
    if (needs_rebuild()) {
        rebuild_neighbours();
        update_timestep();
    }
    if (params.dt > 0 && params.dt > critical_dt_ && !params.allow_unstable_dt)
        status |= kStepTimestepTooLarge;
    times_.seconds[0] += seconds_since(t0);
    if (status != kStepOk) return status;

    t0 = Clock::now();
    compute_bond_forces();
    times_.seconds[1] += seconds_since(t0);
    t0 = Clock::now();
    compute_contact_forces();
    times_.seconds[2] += seconds_since(t0);
    t0 = Clock::now();
    gather_forces();
    times_.seconds[3] += seconds_since(t0);
    t0 = Clock::now();
    compute_wall_forces();  // after the gather: it adds onto the gathered ball forces
    times_.seconds[4] += seconds_since(t0);
    t0 = Clock::now();
    integrate();
    times_.seconds[5] += seconds_since(t0);

    ++step;
    time += dt_;
    if (!finite_) status |= kStepNonFinite;
    if (growth_streak_ >= kEnergyGrowthSteps) status |= kStepEnergyGrowth;
    return status;
}

void Simulation::compute_bond_forces() {
    const double dt = dt_;
    const ParallelBond::Params& bp = material.bond;
    const LinearContact::Params& cp = material.contact;
    const double tan_phi = std::tan(bp.friction_angle);
    const int nb = bonds.size();
    std::vector<BondBreakEvent> broken;
#pragma omp parallel if (nb > kParallelMin)
    {
    // Section and stiffness depend only on the two radii: remember the last pair's, which in a
    // packing of equal balls is every pair's (it saves three divisions a bond).
    double memo_ri = -1.0, memo_rj = -1.0;
    ParallelBond::Section sec{};
    LinearContact::Stiffness lin{};
#pragma omp for schedule(static)
    for (int b = 0; b < nb; ++b) {
        const int i = bonds.i[b], j = bonds.j[b];
        const double ri = balls.radius[i], rj = balls.radius[j];
        if (ri != memo_ri || rj != memo_rj) {
            sec = ParallelBond::section(bp, std::min(ri, rj), ri + rj);
            lin = LinearContact::stiffness(cp, std::min(ri, rj), ri + rj);
            memo_ri = ri;
            memo_rj = rj;
        }
        const bool intact = bonds.state[b] == BondState::Intact;
        PairLoad& out = bond_load_[b];
        if (!intact) {
            // A broken bond's pair is an ordinary contact from now on; apart, it costs this.
            const double reach = ri + rj;
            if ((balls.x.col(j) - balls.x.col(i)).squaredNorm() > reach * reach) {
                bonds.contact_fn[b] = 0.0;
                bonds.contact_fs.col(b).setZero();
                out = {Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
                continue;
            }
        }
        const PairGeometry g = ball_pair_geometry(balls.x.col(i), balls.x.col(j), balls.v.col(i),
                                                  balls.v.col(j), balls.w.col(i), balls.w.col(j),
                                                  ri, rj, dt);
        const Vec3& n = g.k.n;
        // Linear part (physics.md: total force on the pair = linear part + bond part).
        Vec3 f_j = Vec3::Zero();
        if (g.k.gap <= 0.0) {
            Vec3 fs = bonds.contact_fs.col(b);
            const LinearContact::Force lf = LinearContact::compute(g.k, lin, cp.friction, fs);
            bonds.contact_fs.col(b) = fs;
            bonds.contact_fn[b] = lf.fn;
            f_j = lf.fn * n + fs;
        } else {
            bonds.contact_fn[b] = 0.0;
            bonds.contact_fs.col(b).setZero();
        }
        Vec3 m_j = Vec3::Zero();
        if (intact) {
            ParallelBond::State st = bonds.load(b);
            ParallelBond::update(g.k, sec, st);
            const BondState mode = ParallelBond::check(st, sec, bp, tan_phi);
            if (mode == BondState::Intact) {
                bonds.store(b, st);
                f_j += -st.fn * n + st.fs;
                m_j = st.mt * n + st.mb;
            } else {
                // Gone for good: force, moments and stiffness vanish at once (physics.md).
                const ParallelBond::Stress stress = ParallelBond::stress(st, sec, bp, tan_phi);
                bonds.state[b] = mode;
                bonds.clear_forces(b);
                const BondBreakEvent e{step, time, b, i, j, mode, balls.x.col(i) + g.arm_i * n,
                                       n, stress.sigma, stress.tau};
#pragma omp critical(fragkit_break_events)
                broken.push_back(e);
            }
        }
        const Vec3 nxf = n.cross(f_j);
        out.f_j = f_j;
        out.t_i = -g.arm_i * nxf - m_j;  // (x_c - x_i) x (-f_j) - m_j
        out.t_j = -g.arm_j * nxf + m_j;  // (x_c - x_j) x f_j + m_j
    }
    }  // omp parallel
    if (broken.empty()) return;
    // Rare path: emit the events in bond order (the order threads found them in varies).
    std::sort(broken.begin(), broken.end(),
              [](const BondBreakEvent& a, const BondBreakEvent& b) { return a.bond < b.bond; });
    events.insert(events.end(), broken.begin(), broken.end());
}

void Simulation::compute_contact_forces() {
    const double dt = dt_;
    const LinearContact::Params& cp = material.contact;
    const int nc = contacts.size();
#pragma omp parallel for schedule(static) if (nc > kParallelMin)
    for (int c = 0; c < nc; ++c) {
        const int i = contacts.i[c], j = contacts.j[c];
        const double ri = balls.radius[i], rj = balls.radius[j];
        PairLoad& out = contact_load_[c];
        const Vec3 d = balls.x.col(j) - balls.x.col(i);
        const double reach = ri + rj;
        if (d.squaredNorm() > reach * reach) {  // not touching: skip the full kinematics
            contacts.fs.col(c).setZero();
            contacts.fn[c] = 0.0;
            out = {Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
            continue;
        }
        const PairGeometry g = ball_pair_geometry(balls.x.col(i), balls.x.col(j), balls.v.col(i),
                                                  balls.v.col(j), balls.w.col(i), balls.w.col(j),
                                                  ri, rj, dt);
        const LinearContact::Stiffness s = LinearContact::stiffness(cp, std::min(ri, rj), reach);
        Vec3 fs = contacts.fs.col(c);
        const LinearContact::Force lf = LinearContact::compute(g.k, s, cp.friction, fs);
        contacts.fs.col(c) = fs;
        contacts.fn[c] = lf.fn;
        const Vec3 f_j = lf.fn * g.k.n + fs;
        const Vec3 nxf = g.k.n.cross(f_j);
        out.f_j = f_j;
        out.t_i = -g.arm_i * nxf;
        out.t_j = -g.arm_j * nxf;
    }
}

void Simulation::compute_wall_forces() {
    const double dt = dt_;
    const LinearContact::Params& cp = material.wall_contact;
    for (Wall& w : walls) {
        w.force.setZero();
        w.contacts = 0;
    }
    // Serial: a few hundred contacts at most, summed in a fixed order into the wall totals.
    const int nc = wall_contacts.size();
    for (int c = 0; c < nc; ++c) {
        const int b = wall_contacts.ball[c];
        Wall& w = walls[wall_contacts.wall[c]];
        const double r = balls.radius[b];
        const WallProximity prox = wall_proximity(w, balls.x.col(b));
        PairKinematics k;
        k.n = prox.n;
        k.gap = prox.distance - r;
        const double arm = r + 0.5 * k.gap;  // centre to contact point, along -n
        const Vec3 v_rel = balls.v.col(b) - arm * balls.w.col(b).cross(k.n) - w.def.velocity;
        const Vec3 du = v_rel * dt;
        k.dun = du.dot(k.n);
        k.dus = du - k.dun * k.n;
        k.dtheta_t = 0;
        k.dtheta_b.setZero();
        const LinearContact::Stiffness s = LinearContact::stiffness(cp, r, r);
        Vec3 fs = wall_contacts.fs.col(c);
        const LinearContact::Force lf = LinearContact::compute(k, s, cp.friction, fs);
        wall_contacts.fs.col(c) = fs;
        wall_contacts.fn[c] = lf.fn;
        if (lf.fn == 0.0) continue;
        const Vec3 f = lf.fn * k.n + fs;
        balls.f.col(b) += f;
        balls.t.col(b) -= arm * k.n.cross(f);
        w.force += f;
        ++w.contacts;
    }
}

void Simulation::gather_forces() {
    const int n = balls.size();
    const Vec3 g = params.gravity;
    const bool gravity = !g.isZero();
    const bool external = balls.f_ext.cols() == n;
#pragma omp parallel for schedule(static) if (n > kParallelMin)
    for (int b = 0; b < n; ++b) {
        Vec3 f = Vec3::Zero(), t = Vec3::Zero();
        for (const Incidence* inc : {&bond_inc_, &contact_inc_}) {
            const std::vector<PairLoad>& load = inc == &bond_inc_ ? bond_load_ : contact_load_;
            for (int e = inc->start[b]; e < inc->start[b + 1]; ++e) {
                const int code = inc->entry[e];
                const PairLoad& l = load[code >> 1];
                if (code & 1) {
                    f += l.f_j;
                    t += l.t_j;
                } else {
                    f -= l.f_j;
                    t += l.t_i;
                }
            }
        }
        if (gravity) f += balls.mass[b] * g;
        if (external) f += balls.f_ext.col(b);
        balls.f.col(b) = f;
        balls.t.col(b) = t;
    }
}

void Simulation::integrate() {
    // Two loops, so that a run without the instability check pays nothing for it.
    if (params.detect_instability) integrate_impl<true>();
    else integrate_impl<false>();
}

template <bool kTrackEnergy>
void Simulation::integrate_impl() {
    const double dt = dt_;
    const double alpha = params.damping;
    const int n = balls.size();
    // Local non-viscous damping per degree of freedom: F_i - alpha |F_i| sign(v_i)
    // (Potyondy & Cundall 2004 eq. 4; Cundall 1987).
    auto damped = [alpha](double force, double vel) {
        const double s = (vel > 0.0) - (vel < 0.0);
        return force - alpha * std::abs(force) * s;
    };
    double max_move2 = max_ball_move2_;
    bool finite = true;  // NaN or infinity anywhere in a ball's force or position
    // The largest energy of one ball: a max reduction, so the instability test gives the same
    // answer for any thread count (a sum's rounding would depend on it).
    double ke_max = 0.0;
#pragma omp parallel for schedule(static) reduction(max : max_move2, ke_max) reduction(&& : finite) \
    if (n > kParallelMin)
    for (int b = 0; b < n; ++b) {
        finite = finite && std::isfinite(balls.f.col(b).sum() + balls.t.col(b).sum());
        if (!balls.fixed[b]) {
            const double im = balls.inv_mass[b], ii = balls.inv_inertia[b];
            for (int d = 0; d < 3; ++d) {
                balls.v(d, b) += damped(balls.f(d, b), balls.v(d, b)) * im * dt;
                balls.w(d, b) += damped(balls.t(d, b), balls.w(d, b)) * ii * dt;
            }
        }
        balls.x.col(b) += balls.v.col(b) * dt;
        if constexpr (kTrackEnergy)
            ke_max = std::max(ke_max, balls.mass[b] * balls.v.col(b).squaredNorm() +
                                          balls.inertia[b] * balls.w.col(b).squaredNorm());
        const double move2 = (balls.x.col(b) - x_at_rebuild_.col(b)).squaredNorm();
        finite = finite && std::isfinite(move2);
        max_move2 = std::max(max_move2, move2);
    }
    max_ball_move2_ = max_move2;
    finite_ = finite;
    if constexpr (kTrackEnergy) {
        ke_max *= 0.5;
        growth_streak_ = (ke_max_ > 0.0 && ke_max > kEnergyGrowthFactor * ke_max_) ? growth_streak_ + 1 : 0;
        ke_max_ = ke_max;
    }
    for (Wall& w : walls) w.displacement += w.def.velocity * dt;
}

}  // namespace fragkit
