// One time step as the stages of physics.md, each a function over a range of pairs or balls:
//
//   begin_step      the neighbour check and rebuild (Verlet lists), the time-step check
//   bond_forces     parallel bonds: force-displacement update, strength check, break events
//   contact_forces  linear ball-ball contacts with Coulomb sliding
//   wall_forces     linear ball-wall contacts
//   ball_sums       each ball's resultant: its pairs' loads, gravity, external, walls
//   integrate       velocity-Verlet with local damping (ball_motion.cpp)
//   end_step        the walls' totals and travel, the stability checks, the events in bond order
//
// Each ball's force and torque are summed from zero in one fixed order: its bonds, then its
// ball contacts, each list in pair order. With one thread the pair stages add each load to its
// balls' sums as they go, running over the pairs in that order. With several
// (parallel/team.h, make_plan) each thread computes its share of the pairs and stores their
// loads; once every thread has, each sums its share of the balls from the stored loads, over
// each ball's pairs in the same order (Incidence). No sum depends on the split, so the state is
// bitwise the same for any thread count.
#include <algorithm>
#include <bit>
#include <cmath>

#include "ball_motion.h"
#include "bond_lanes.h"
#include "contact_lanes.h"
#include "lane_geometry.h"
#include "pair_geometry.h"
#include "parallel/team.h"
#include "simulation.h"

namespace fragkit {
namespace {

// as_j(p) for each pair p where ball b is j, then as_i(p) for each where it is i: ball b's
// pairs in pair order, since the pairs are sorted by (i, j).
template <class AsJ, class AsI>
void gather_pairs(const Incidence& inc, int b, AsJ as_j, AsI as_i) {
    for (int e = inc.start_j[b]; e < inc.start_j[b + 1]; ++e) as_j(inc.as_j[e]);
    for (int p = inc.start_i[b]; p < inc.start_i[b + 1]; ++p) as_i(p);
}

// Lane k of a pair kernel's loads (`L` has f, ti, tj [3][width] arrays: BondLoadBlock,
// ContactLanes) as one record, for ball_sums and the diagnostics.
template <class L>
[[gnu::always_inline]] inline void store_load(const L& l, int k, PairLoad& out) {
    for (int d = 0; d < 3; ++d) {
        out.f_j[d] = l.f[d][k];
        out.t_i[d] = l.ti[d][k];
        out.t_j[d] = l.tj[d][k];
    }
}

// Lane k's loads added to the sums of its balls: i gets -f_j and t_i, j gets f_j and t_j (as
// ball_sums adds them from the records).
template <class L>
[[gnu::always_inline]] inline void add_load(const L& l, int k, int i, int j, double* ball_f,
                                            double* ball_t) {
    for (int d = 0; d < 3; ++d) {
        ball_f[3 * i + d] -= l.f[d][k];
        ball_t[3 * i + d] += l.ti[d][k];
    }
    for (int d = 0; d < 3; ++d) {
        ball_f[3 * j + d] += l.f[d][k];
        ball_t[3 * j + d] += l.tj[d][k];
    }
}

// Prefetches, for a list of pairs sorted by (i, j), the motion (x, v, w) and, where the stage
// adds to them, the sums (f, t) of the balls up to the farthest near partner of the pairs
// about to run. In a grain whose balls outgrow the caches, a pair's farther ball is fetched
// from memory the first time a pair reaches it, and the hardware's prefetchers do not see that
// stream coming. Asking ahead made the one-thread step of a 460,800-ball grain 8% faster (and
// a 542,607-ball lattice 6%), where it cost a 57,600-ball grain 3% and the 7,200-ball
// reference grain 5%, hence kBallsAheadFrom (simulation.h; bench/README.md, the scale
// benchmark). "Near" leaves out the few pairs whose partner lies in another column of
// spatial_order (a whole column ahead): following those would fetch a column early. Each
// cache line is asked for once, as the front passes it. Prefetches change no value.
class BallsAhead {
public:
    BallsAhead(const double* x, const double* v, const double* w, double* f, double* t, int first)
        : x_(x), v_(v), w_(w), f_(f), t_(t), front_(first) {}

    /// The pairs [lo, hi) of (pi, pj) are next.
    void reach(const int* pi, const int* pj, int lo, int hi) {
        constexpr int kNear = 8192;  // balls; a column's layer is at most ~1,900 (kMaxTileCells)
        int top = front_;
#pragma omp simd reduction(max : top)
        for (int p = lo; p < hi; ++p) top = std::max(top, pj[p] - pi[p] < kNear ? pj[p] : 0);
        // Lines of the 3-vector arrays (24 bytes a ball) from the front's to top's.
        const long first = 24L * (front_ + 1) / 64, last = (24L * (top + 1) + 63) / 64;
        for (long l = first; l < last; ++l) {
            const long o = 8 * l;  // doubles
            __builtin_prefetch(x_ + o, 0);
            __builtin_prefetch(v_ + o, 0);
            __builtin_prefetch(w_ + o, 0);
            if (f_) {
                __builtin_prefetch(f_ + o, 1);
                __builtin_prefetch(t_ + o, 1);
            }
        }
        front_ = top;
    }

private:
    const double *x_, *v_, *w_;
    double *f_, *t_;
    int front_;
};

}  // namespace

std::uint32_t Simulation::advance(long steps) {
    const int n = balls.size();
    // Equal balls (every packing fragkit makes): one bond section for all, no radii staged.
    // Checked once a call: the radii change only between calls (packing grows them).
    uniform_ = n > 0 && balls.radius.minCoeff() == balls.radius.maxCoeff();
    const int threads = parallel::step_threads(n, params.parallel_min_balls);
    const int blocks = static_cast<int>(bonds.forces.size());
    for (long k = 0; k < steps; ++k) {
        // Only the last step keeps every pair's load, for the diagnostics that read them.
        keep_loads_ = k + 1 == steps;
        if (const std::uint32_t status = begin_step(threads); status != kStepOk) return status;
        if (threads == 1) {
            balls.f.setZero();
            balls.t.setZero();
            bond_forces(0, blocks, true, broken_[0]);
            contact_forces(0, contacts.size(), true, touching_[0]);
            wall_forces(0, n);
            ball_sums(0, n, false);
            motion_parts_[0] = integrate(0, n);
        } else {
            parallel::run_two_phases(
                threads,
                [&](int t) {
                    const parallel::Range bl = plan_.bond_blocks[t], cs = plan_.contacts[t];
                    bond_forces(bl.lo, bl.hi, false, broken_[t]);
                    contact_forces(cs.lo, cs.hi, false, touching_[t]);
                },
                [&](int t) {
                    const parallel::Range r = plan_.balls[t];
                    wall_forces(r.lo, r.hi);
                    ball_sums(r.lo, r.hi, true);
                    motion_parts_[t] = integrate(r.lo, r.hi);
                });
        }
        if (const std::uint32_t status = end_step(); status != kStepOk) return status;
    }
    return kStepOk;
}

std::uint32_t Simulation::begin_step(int threads) {
    if (needs_rebuild()) {
        rebuild_neighbours();
        update_timestep();
    }
    if (params.dt > 0 && params.dt > critical_dt_ && !params.allow_unstable_dt)
        return kStepTimestepTooLarge;
    // The plan is stale after a rebuild (rebuild_neighbours clears it) or a change of threads.
    if (threads > 1 && plan_.threads != threads) make_plan(threads);
    motion_parts_.assign(threads, BallMotionResult{});
    broken_.resize(threads);
    touching_.resize(threads);
    motion_ = {balls.x.data(),      balls.v.data(),        balls.w.data(),
               balls.f.data(),      balls.t.data(),        x_at_rebuild_.data(),
               move_limit2_.data(), balls.inv_mass.data(), balls.inv_inertia.data(),
               balls.mass.data(),   balls.inertia.data(),  balls.fixed.data()};
    return kStepOk;
}

std::uint32_t Simulation::end_step() {
    // The walls' totals, in wall-contact order.
    for (Wall& w : walls) {
        w.force.setZero();
        w.contacts = 0;
    }
    for (int c = 0; c < wall_contacts.size(); ++c) {
        if (wall_contacts.fn[c] == 0.0) continue;
        Wall& w = walls[wall_contacts.wall[c]];
        w.force += wall_load_[c].f;
        ++w.contacts;
    }
    for (Wall& w : walls) w.displacement += w.def.velocity * dt_;
    // Maxima and "all finite" do not depend on the order the threads' parts are combined in.
    double ke = 0.0;
    bool finite = true;
    for (const BallMotionResult& r : motion_parts_) {
        max_move_excess_ = std::max(max_move_excess_, r.max_excess);
        ke = std::max(ke, r.ke_max);
        finite = finite && r.finite;
    }
    std::uint32_t status = kStepOk;
    if (params.detect_instability) {
        ke *= 0.5;
        growth_streak_ =
            (ke_max_ > 0.0 && ke > kEnergyGrowthFactor * ke_max_) ? growth_streak_ + 1 : 0;
        ke_max_ = ke;
        if (growth_streak_ >= kEnergyGrowthSteps) status |= kStepEnergyGrowth;
    }
    finite_ = finite;
    if (!finite) status |= kStepNonFinite;
    // The threads' breaks, emitted in bond order.
    const std::size_t first = events.size();
    for (std::vector<BondBreakEvent>& broken : broken_) {
        for (BondBreakEvent& e : broken) {
            e.step = step, e.time = time;
            events.push_back(e);
        }
        broken.clear();
    }
    std::sort(events.begin() + static_cast<std::ptrdiff_t>(first), events.end(),
              [](const BondBreakEvent& a, const BondBreakEvent& b) { return a.bond < b.bond; });
    ++step;
    time += dt_;
    return status;
}

void Simulation::make_plan(int threads) {
    // Equal shares of each list, the balls' in multiples of 8 so that no cache line of a ball
    // array (24 bytes a ball) is written by two threads.
    auto cut = [threads](int count, int t, int align) {
        if (t >= threads) return count;
        return std::min(count, static_cast<int>(1LL * count * t / threads / align * align));
    };
    const int blocks = static_cast<int>(bonds.forces.size());
    parallel::Plan& p = plan_;
    p.threads = threads;
    p.bond_blocks.assign(threads, {});
    p.contacts.assign(threads, {});
    p.balls.assign(threads, {});
    for (int t = 0; t < threads; ++t) {
        p.bond_blocks[t] = {cut(blocks, t, 1), cut(blocks, t + 1, 1)};
        p.contacts[t] = {cut(contacts.size(), t, 1), cut(contacts.size(), t + 1, 1)};
        p.balls[t] = {cut(balls.size(), t, 8), cut(balls.size(), t + 1, 8)};
    }
}

void Simulation::bond_forces(int blk_lo, int blk_hi, bool sum,
                             std::vector<BondBreakEvent>& broken) {
    const bool uniform = uniform_;
    const ParallelBond::Params& bp = material.bond;
    const LinearContact::Params& cp = material.contact;
    const double tan_phi = std::tan(bp.friction_angle);
    const BondLaneConstants constants{dt_, cp.friction, bp.tensile_strength, bp.cohesion, tan_phi};
    const int nb = bonds.size();
    const double r0 = balls.size() > 0 ? balls.radius[0] : 0.0;
    // Raw pointers: stores through doubles could otherwise alias the containers' own pointers,
    // and the compiler would reload them for every bond.
    const int* bi = bonds.i.data();
    const int* bj = bonds.j.data();
    const double* radius = balls.radius.data();
    const double* x = balls.x.data();
    const double* v = balls.v.data();
    const double* w = balls.w.data();
    const BondState* state = bonds.state.data();
    double* ball_f = balls.f.data();
    double* ball_t = balls.t.data();
    // The lanes write a block's loads to scratch that stays in cache; they are copied out, one
    // record a bond, where they are stored (threaded, or on a step whose loads the diagnostics
    // read).
    BondLoadBlock scratch;
    const bool store = !sum || keep_loads_;
    PairLoad* stored = bond_load_.data();
    BondLanes lanes;
    lanes.uniform = uniform;
    if (uniform) lanes.section = make_lane_section(bp, cp, r0, r0);
    BondLaneSection mixed{};  // mixed radii: the last pair's section, often the next one's too
    mixed.ri = mixed.rj = -1.0;
    BallsAhead balls_ahead(x, v, w, sum ? ball_f : nullptr, sum ? ball_t : nullptr,
                           blk_lo < blk_hi ? bi[blk_lo * BondLanes::kWidth] : 0);
    BallsAhead* ahead = balls.size() >= kBallsAheadFrom ? &balls_ahead : nullptr;
    // Blocks and lanes run in pair order, the sums' order.
    for (int blk = blk_lo; blk < blk_hi; ++blk) {
        const int b0 = blk * BondLanes::kWidth;
        lanes.count = std::min(BondLanes::kWidth, nb - b0);
        lanes.state = &bonds.forces[blk];
        lanes.load = &scratch;
        // Fetch the next block's forces while this one computes. A block is 12 arrays of 32 lanes
        // (3 KB), read and written in place; once the bonds outgrow the caches, the hardware's
        // prefetchers leave the kernel waiting on them: asking ahead made the step of a
        // 65,579-ball lattice 1.38x as fast and changed nothing at 7,673 balls (bench/README.md,
        // the scale benchmark). Prefetches change no value.
        if (blk + 1 < blk_hi) {
            const char* p = reinterpret_cast<const char*>(&bonds.forces[blk + 1]);
            for (std::size_t o = 0; o < sizeof(BondForceBlock); o += 64) __builtin_prefetch(p + o, 1);
            if (ahead) ahead->reach(bi, bj, (blk + 1) * BondLanes::kWidth,
                                    std::min(nb, (blk + 2) * BondLanes::kWidth));
        }
        // Stage the balls' motion lane by lane; the bonds' forces are used where they lie.
        for (int k = 0; k < lanes.count; ++k) {
            const int b = b0 + k, i = bi[b], j = bj[b];
            lane::stage_motion(lanes, k, x, v, w, i, j);
            lanes.intact[k] = state[b] == BondState::Intact ? 1.0 : 0.0;
            if (!uniform) {
                const double ri = radius[i], rj = radius[j];
                if (ri != mixed.ri || rj != mixed.rj) mixed = make_lane_section(bp, cp, ri, rj);
                lanes.ri[k] = ri, lanes.rj[k] = rj;
                lanes.set_lane_section(k, mixed);
            }
        }
        const bool any_fails = compute_bond_lanes(lanes, constants);
        if (store)
            for (int k = 0; k < lanes.count; ++k) store_load(scratch, k, stored[b0 + k]);
        if (sum)
            for (int k = 0; k < lanes.count; ++k)
                add_load(scratch, k, bi[b0 + k], bj[b0 + k], ball_f, ball_t);
        if (!any_fails) continue;
        for (int k = 0; k < lanes.count; ++k) {
            if (lanes.verdict[k] == 0.0) continue;
            // Gone for good: force, moments and stiffness vanish at once (physics.md). The
            // geometry is recomputed, bitwise what the lanes had (the balls have not moved).
            const int b = b0 + k, i = bonds.i[b], j = bonds.j[b];
            const double ri = balls.radius[i], rj = balls.radius[j];
            const PairGeometry g =
                ball_pair_geometry(balls.x.col(i), balls.x.col(j), balls.v.col(i), balls.v.col(j),
                                   balls.w.col(i), balls.w.col(j), ri, rj, dt_);
            const ParallelBond::Section sec = ParallelBond::section(bp, std::min(ri, rj), ri + rj);
            const ParallelBond::Stress stress = ParallelBond::stress(bonds.load(b), sec, bp, tan_phi);
            const BondState mode =
                lanes.verdict[k] == 1.0 ? BondState::BrokenTensile : BondState::BrokenShear;
            bonds.state[b] = mode;
            bonds.clear_forces(b);
            // Its step and time are end_step's to set.
            broken.push_back({0, 0.0, b, i, j, mode, balls.x.col(i) + g.arm_i * g.k.n, g.k.n,
                              stress.sigma, stress.tau});
        }
    }
}

void Simulation::contact_forces(int c_lo, int c_hi, bool sum, std::vector<int>& touching) {
    const bool uniform = uniform_;
    const LinearContact::Params& cp = material.contact;
    const ContactLaneConstants constants{dt_, cp};
    const int* ci = contacts.i.data();
    const int* cj = contacts.j.data();
    const double* radius = balls.radius.data();
    const double* x = balls.x.data();
    const double* v = balls.v.data();
    const double* w = balls.w.data();
    double* fs = contacts.fs.data();
    double* fn = contacts.fn.data();
    double* ball_f = balls.f.data();
    double* ball_t = balls.t.data();

    // First the candidates whose balls touch, with no branch on each: while a grain packs,
    // touching or not is a coin toss, and the mispredictions cost more than the test. The test
    // is the scalar kernel's early exit (d.squaredNorm() > reach^2): no force and no shear
    // history, written here; the touching ones' are overwritten below. A contact whose fn is 0
    // has no load (its stored load is stale, and every reader skips it), so only the touching
    // write theirs.
    touching.resize(std::max(0, c_hi - c_lo));
    int count = 0;
    for (int c = c_lo; c < c_hi; ++c) {
        const int i = ci[c], j = cj[c];
        const double dx = x[3 * j] - x[3 * i], dy = x[3 * j + 1] - x[3 * i + 1],
                     dz = x[3 * j + 2] - x[3 * i + 2];
        const double reach = radius[i] + radius[j];
        const bool near = ((dx * dx + dy * dy) + dz * dz) <= reach * reach;
        touching[count] = c;
        count += near;
        // fs = near ? fs : +0 by masking the bits; as a select, g++ emits the branch again.
        const std::uint64_t keep = -static_cast<std::uint64_t>(near);
        for (int d = 0; d < 3; ++d)
            fs[3 * c + d] = std::bit_cast<double>(std::bit_cast<std::uint64_t>(fs[3 * c + d]) & keep);
        fn[c] = 0.0;
    }

    // The touching ones, a block of lanes at a time.
    ContactLanes lanes;
    lanes.uniform = uniform;
    if (uniform) {
        lanes.r = radius[0];
        const LinearContact::Stiffness s = LinearContact::stiffness(cp, lanes.r, lanes.r + lanes.r);
        lanes.kn = s.kn, lanes.ks = s.ks;
    }
    const bool store = !sum || keep_loads_;
    // Blocks and lanes run in pair order, the sums' order.
    for (int lo = 0; lo < count; lo += ContactLanes::kWidth) {
        lanes.count = std::min(ContactLanes::kWidth, count - lo);
        const int* index = touching.data() + lo;
        for (int k = 0; k < lanes.count; ++k) {
            const int c = index[k], i = ci[c], j = cj[c];
            lane::stage_motion(lanes, k, x, v, w, i, j);
            for (int d = 0; d < 3; ++d) lanes.fs[d][k] = fs[3 * c + d];
            lanes.ri[k] = radius[i], lanes.rj[k] = radius[j];
        }
        compute_contact_lanes(lanes, constants);
        for (int k = 0; k < lanes.count; ++k) {
            const int c = index[k], i = ci[c], j = cj[c];
            for (int d = 0; d < 3; ++d) fs[3 * c + d] = lanes.fs[d][k];
            fn[c] = lanes.fn[k];
            if (store) store_load(lanes, k, contact_load_[c]);
            if (sum) add_load(lanes, k, i, j, ball_f, ball_t);
        }
    }
}

void Simulation::wall_forces(int b_lo, int b_hi) {
    const double dt = dt_;
    const LinearContact::Params& cp = material.wall_contact;
    for (int e = wall_inc_start_[b_lo]; e < wall_inc_start_[b_hi]; ++e) {
        const int c = wall_inc_[e];
        const int b = wall_contacts.ball[c];
        const Wall& w = walls[wall_contacts.wall[c]];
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
        // Stiffness from the wall law; friction is each wall's own (a case may mix them).
        const LinearContact::Force lf = LinearContact::compute(k, s, w.def.friction, fs);
        wall_contacts.fs.col(c) = fs;
        wall_contacts.fn[c] = lf.fn;
        if (lf.fn == 0.0) continue;  // no load: ball_sums and the totals skip it
        const Vec3 f = lf.fn * k.n + fs;
        wall_load_[c] = {f, -arm * k.n.cross(f)};
    }
}

void Simulation::ball_sums(int b_lo, int b_hi, bool gather) {
    const Vec3 g = params.gravity;
    const bool gravity = !g.isZero();
    const bool external = balls.f_ext.cols() == balls.size();
    for (int b = b_lo; b < b_hi; ++b) {
        if (gather) {
            // The stored loads of the ball's pairs in the sums' order, as the one-thread pass
            // adds them: its bonds, then its ball contacts; in pair order, each list's j pairs
            // and then its i pairs (Incidence). A contact with fn = 0 has a stale load and none
            // added there: apart, or at exactly zero gap, where the Coulomb limit mu fn = 0
            // clears the shear force too, so its components would be +0 or -0, which leave a
            // sum begun at +0 as it is.
            Vec3 f = Vec3::Zero(), t = Vec3::Zero();
            auto bond_j = [&](int p) {
                f += bond_load_[p].f_j;
                t += bond_load_[p].t_j;
            };
            auto bond_i = [&](int p) {
                f -= bond_load_[p].f_j;
                t += bond_load_[p].t_i;
            };
            auto contact_j = [&](int c) {
                if (contacts.fn[c] == 0.0) return;
                f += contact_load_[c].f_j;
                t += contact_load_[c].t_j;
            };
            auto contact_i = [&](int c) {
                if (contacts.fn[c] == 0.0) return;
                f -= contact_load_[c].f_j;
                t += contact_load_[c].t_i;
            };
            gather_pairs(bond_inc_, b, bond_j, bond_i);
            gather_pairs(contact_inc_, b, contact_j, contact_i);
            balls.f.col(b) = f;
            balls.t.col(b) = t;
        }
        if (gravity) balls.f.col(b) += balls.mass[b] * g;
        if (external) balls.f.col(b) += balls.f_ext.col(b);
        for (int e = wall_inc_start_[b]; e < wall_inc_start_[b + 1]; ++e) {
            const int c = wall_inc_[e];
            if (wall_contacts.fn[c] == 0.0) continue;
            balls.f.col(b) += wall_load_[c].f;
            balls.t.col(b) += wall_load_[c].t;
        }
    }
}

BallMotionResult Simulation::integrate(int b_lo, int b_hi) {
    if (b_lo >= b_hi) return {};
    return advance_balls(motion_, b_lo, b_hi, dt_, params.damping, params.detect_instability);
}

}  // namespace fragkit
