// One time step as a sequence of named stages over the arrays (style.md, principle 6).
//
// Determinism: every pair kernel writes only its own pair's state and load, and each ball's
// force and torque are summed from zero over its pairs in one fixed order (pair order, or
// reversed: SolverParams::reversed_sums), its leading pairs on the fly by the thread that
// computes them and the rest afterwards from its gather slots (update_direct). No
// floating-point sum depends on how the work is split, so the same case gives bitwise the same
// state for any number of threads. Bond failures found in parallel are sorted by bond index
// before they are emitted.
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cassert>
#include <chrono>
#include <exception>

#include "ball_motion.h"
#include "bond_lanes.h"
#include "contact_lanes.h"
#include "lane_geometry.h"
#include "pair_geometry.h"
#include "simulation.h"
#include "spin_barrier.h"

namespace fragkit {
namespace {

using Clock = std::chrono::steady_clock;


double seconds_since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

double clock_seconds() { return std::chrono::duration<double>(Clock::now().time_since_epoch()).count(); }

// Two parts' results as one (maxima and "all finite" do not depend on the order).
BallMotionResult combine(const BallMotionResult& a, const BallMotionResult& b) {
    return {std::max(a.max_excess, b.max_excess), std::max(a.ke_max, b.ke_max),
            a.finite && b.finite};
}

// add(lo, hi) for each longest run [lo, hi) of indices in 0..n-1 for which in(k) holds, in
// index order (in is not asked again about a run once add has seen it).
template <class In, class Add>
void for_each_run(int n, In in, Add add) {
    for (int lo = 0; lo < n;) {
        if (!in(lo)) {
            ++lo;
            continue;
        }
        int hi = lo + 1;
        while (hi < n && in(hi)) ++hi;
        add(lo, hi);
        lo = hi;
    }
}

// Where the pair passes put a pair's load on one of its balls: added to the ball's sum when
// the pair is in the leading part of the sum that the computing thread forms on the fly (slot
// -1), else written to the ball's gather slot for that pair (added to the sum after every
// thread has arrived, in the same order).
struct LoadSink {
    double* ball_f;
    double* ball_t;
    GatherSlot* gather;
    void add(int ball, int slot, double fx, double fy, double fz, double tx, double ty,
             double tz) const {
        if (slot < 0) {
            double* f = ball_f + 3 * ball;
            double* t = ball_t + 3 * ball;
            f[0] += fx, f[1] += fy, f[2] += fz;
            t[0] += tx, t[1] += ty, t[2] += tz;
        } else {
            GatherSlot& g = gather[slot];
            g.f[0] = fx, g.f[1] = fy, g.f[2] = fz;
            g.t[0] = tx, g.t[1] = ty, g.t[2] = tz;
        }
    }
};

}  // namespace

// The steps run in one parallel region for the whole call, each a sequence of named stages:
//
//   begin_step   (thread 0, a step that begins in full) the neighbour check and rebuild, the
//                time-step check, the split
//   -- barrier (a step that begins in full) --
//   pair_phase   (each thread) which of its ball contacts touch; its share of the bonds,
//                then of the touching contacts, writing each pair's load to a ball summed
//                on the fly or to a gathered ball's slot; it arrives (its slots are
//                written); once every thread has finished the step before, its own balls:
//                wall contacts, resultant, integration
//   -- every thread has arrived --
//   shared_phase (each thread) chunks of the shared balls, gathered and moved, while any are
//                left (chunk_queue.h)
//   -- barrier --
//   look_ahead   (each thread) how the next step begins, and whether the run stops
//   end_step     (thread 0) new shares, the walls' totals, the outlook into the members, the
//                break events
//
// Most steps begin with no rebuild and no new shares: begin_step has nothing to do, and the
// threads do not meet before them. Each thread decides that on its own, from its copy of what
// end_step updates (StepOutlook), so the others start the next step's pair passes while thread
// 0 ends this one. Nothing they do before their own balls touches what end_step reads or
// writes (the walls, the wall contacts, the threads' motion results); a thread moves its own
// balls only once every thread has finished the step before (progress_), and the shared balls
// only once every thread has arrived, which each does after that. (A barrier between a
// step's end and the next step's pairs, with thread 0 ending the step meanwhile, costs 1.7-3.0
// us a step of waiting on the two-thread step bench.) A step that begins in full (the first of a call, a rebuild, new shares, the last,
// which keeps every pair's load) still meets at a barrier after begin_step.
//
// A ball whose bonds and contacts all fall in one thread's shares (pair_split_) is summed on the
// fly by that thread, in the sums' order from zero, without reading the loads back. Such balls
// (and balls with no pairs) are the thread's own, moved in its pair phase: no other thread reads
// them then, since none of their pairs is in another thread's shares. (A few lying among the
// shared balls are moved with them instead, their sums complete once their thread has arrived:
// Simulation::kFillGap.) The shared balls, whose pairs are in two threads' shares (one layer of
// balls at each cut between shares; with one thread there are none), have the leading part of
// their sum formed on the fly by one thread and the rest added from their slots, in the same
// order, by whichever thread takes their chunk. They need only the pair loads, so a thread may
// start on them once every thread has arrived, while a late one still moves its own balls (which
// neither read nor write a shared ball). Every sum is formed in the same order whatever the
// thread count and the shares, so the state is bitwise the same for any number of threads, and
// the shares are free to follow the threads' measured speeds (work_split.h).
std::uint32_t Simulation::advance(long steps) {
    if (steps <= 0) return kStepOk;
    // Equal balls (every packing fragkit makes): one bond section for all, no radii staged.
    // Checked once a call: the radii change only between calls (packing grows them).
    const int n = balls.size();
    uniform_ = n > 0 && balls.radius.minCoeff() == balls.radius.maxCoeff();
    const bool parallel = n > params.parallel_min_balls;
    std::uint32_t status = kStepOk;
    // begin_step and end_step (a rebuild's allocations, the events) may throw; an exception
    // must not leave an OpenMP region, so thread 0 keeps it and the threads stop together:
    // at the next barrier, or, where the others are already on the next step, after that
    // step's last barrier (failed_at: the step whose end_step threw, which a thread still at
    // that step must not act on). It is rethrown after the region.
    std::exception_ptr error;
    std::atomic<long> failed_at{steps};
    constexpr std::uint32_t kStopForError = ~std::uint32_t{0};
    auto guarded = [&](auto stage) {
        try {
            status = stage();
        } catch (...) {
            error = std::current_exception();
            status = kStopForError;
        }
    };
#pragma omp parallel if (parallel)
    {
        const int threads = omp_get_num_threads(), t = omp_get_thread_num();
        if (t == 0) {
            spin_waits_ = threads <= omp_get_num_procs();  // a system call: once a call
            barrier_.reset(threads, spin_waits_);
            queue_.reset(threads, 0, spin_waits_);
            progress_.reset(threads, spin_waits_);
        }
#pragma omp barrier
        StepOutlook outlook;
        bool full = true;  // the call's first step begins in full
        for (long k = 0; k < steps; ++k) {
            if (full) {
                if (t == 0) {
                    // begin_step changes what a thread still looking ahead from the step
                    // before reads (the motion results, the rebuild's references).
                    progress_.wait_all(k);
                    // Only the last step keeps every pair's load, for the diagnostics that
                    // read them.
                    keep_loads_ = k + 1 == steps;
                    if (status == kStepOk)  // else the last step's
                        guarded([&] { return begin_step(threads); });
                    lap_from_ = clock_seconds();
                }
                barrier_.wait();
                if (status != kStepOk) break;  // every thread reads the same status
                sync_outlook(outlook);  // thread 0 changes none of it before this step's end
            } else if (t == 0) {
                queue_.reset_shares(std::max(0, static_cast<int>(chunk_start_.size()) - 1));
            }
            pair_phase(t, k);
            queue_.wait_arrivals(k + 1);
            lap(t, 4);
            shared_phase(t);
            barrier_.wait();
            if (failed_at.load(std::memory_order_relaxed) < k) break;  // the barrier orders it
            bool new_shares, rebuild;
            const std::uint32_t outcome = look_ahead(outlook, new_shares, rebuild);
            // The last step keeps every pair's load, which the threads' passes read: thread 0
            // sets that before a barrier.
            full = new_shares || rebuild || k + 2 == steps;
            if (t == 0) {
                const auto e0 = Clock::now();
                guarded([&] { return end_step(k, outlook, new_shares, outcome); });
                if (error) failed_at.store(k, std::memory_order_relaxed);
                // While thread 0 ends the step the others go on with the next, so its share
                // of that one's pairs pays for the time.
                if (!full) pair_split_.add_busy(0, seconds_since(e0));
                // The outlook's rebuild test is needs_rebuild's (asserted in Debug builds: the
                // sanitize preset).
                assert(error || rebuild == needs_rebuild());
            }
            progress_.finish(t, k + 1);
            lap(t, 5);
            if (outcome != kStepOk) break;  // every thread's outlook says so
        }
    }  // omp parallel
    if (error) std::rethrow_exception(error);
    return status;
}

void Simulation::sync_outlook(StepOutlook& o) const {
    o.wall_displacement.resize(walls.size());
    for (std::size_t w = 0; w < walls.size(); ++w) o.wall_displacement[w] = walls[w].displacement;
    o.max_move_excess = max_move_excess_;
    o.ke_max = ke_max_;
    o.growth_streak = growth_streak_;
    o.balance_steps = balance_steps_;
}

std::uint32_t Simulation::look_ahead(StepOutlook& o, bool& new_shares, bool& rebuild) const {
    // The shares move every kBalanceEvery steps, after the threads' speeds (end_step).
    new_shares = false;
    if (balance_ && motion_parts_.size() > 1 && ++o.balance_steps >= kBalanceEvery) {
        o.balance_steps = 0;
        new_shares = true;
    }
    // Maxima and "all finite" do not depend on the order they are combined in.
    double max_excess = o.max_move_excess, ke_max = 0.0;
    bool finite = true;
    for (const BallMotionResult& r : motion_parts_) {
        max_excess = std::max(max_excess, r.max_excess);
        ke_max = std::max(ke_max, r.ke_max);
        finite = finite && r.finite;
    }
    o.max_move_excess = max_excess;
    if (params.detect_instability) {
        ke_max *= 0.5;
        o.growth_streak =
            (o.ke_max > 0.0 && ke_max > kEnergyGrowthFactor * o.ke_max) ? o.growth_streak + 1 : 0;
        o.ke_max = ke_max;
    }
    for (std::size_t w = 0; w < walls.size(); ++w)
        o.wall_displacement[w] += walls[w].def.velocity * dt_;
    rebuild = needs_rebuild(o.max_move_excess, o.wall_displacement);
    std::uint32_t status = kStepOk;
    if (!finite) status |= kStepNonFinite;
    if (o.growth_streak >= kEnergyGrowthSteps) status |= kStepEnergyGrowth;
    return status;
}

std::uint32_t Simulation::begin_step(int threads) {
    std::uint32_t status = kStepOk;
    const auto t0 = Clock::now();
    if (needs_rebuild()) {
        rebuild_neighbours();
        update_timestep();
    }
    if (params.dt > 0 && params.dt > critical_dt_ && !params.allow_unstable_dt)
        status |= kStepTimestepTooLarge;
    if (status == kStepOk && direct_threads_ != threads) update_direct(threads);
    motion_parts_.assign(threads, BallMotionResult{});
    queue_.reset_shares(std::max(0, static_cast<int>(chunk_start_.size()) - 1));
    motion_ = {balls.x.data(),        balls.v.data(),           balls.w.data(),
               balls.f.data(),        balls.t.data(),           x_at_rebuild_.data(),
               move_limit2_.data(),   balls.inv_mass.data(),    balls.inv_inertia.data(),
               balls.mass.data(),     balls.inertia.data(),     balls.fixed.data()};
    times_.seconds[0] += seconds_since(t0);
    return status;
}

void Simulation::pair_phase(int t, long k) {
    const auto p0 = Clock::now();
    for (int b : sum_zero_[t]) {
        balls.f.col(b).setZero();
        balls.t.col(b).setZero();
    }
    // The ball contacts' scan reads no pair's load and writes none, so it may come first: it
    // is work for the core while the lines of the cut that a bond pass needs at its start
    // come in (prefetch_cut).
    if (cut_reads_[t].at == 0) prefetch_cut(t);
    const int touching = contact_scan(t);
    lap(t, 2);
    bond_pass(t, k);
    lap(t, 1);
    contact_loads(t, touching);
    queue_.arrive();
    lap(t, 2);
    // The walls, the wall contacts and the motion results that the step before's end (and
    // every thread's look ahead) read are written from here on.
    progress_.wait_all(k);
    BallMotionResult moved;
    for (const auto& [lo, hi] : own_[t]) moved = combine(moved, move_balls(lo, hi));
    motion_parts_[t] = moved;
    pair_split_.add_busy(t, seconds_since(p0));
    lap(t, 3);
}

void Simulation::shared_phase(int t) {
    BallMotionResult moved = motion_parts_[t];
    for (int k; (k = queue_.next(t)) >= 0;)
        for (int r = chunk_start_[k]; r < chunk_start_[k + 1]; ++r)
            moved = combine(moved, move_balls(shared_[r].first, shared_[r].second));
    motion_parts_[t] = moved;
}

std::uint32_t Simulation::end_step(long k, const StepOutlook& o, bool new_shares,
                                   std::uint32_t status) {
    // Shares after the threads' speeds; a new pair split changes which balls are direct.
    if (new_shares && pair_split_.rebalance()) direct_threads_ = 0;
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
    // The rest of the step's outcome, as thread 0's look_ahead found it.
    for (std::size_t w = 0; w < walls.size(); ++w) walls[w].displacement = o.wall_displacement[w];
    max_move_excess_ = o.max_move_excess;
    ke_max_ = o.ke_max;
    growth_streak_ = o.growth_streak;
    balance_steps_ = o.balance_steps;
    finite_ = (status & kStepNonFinite) == 0;
    if (std::vector<BondBreakEvent>& broken = broken_[k % 2]; !broken.empty()) {
        // Rare path: emit the events in bond order (the order threads found them in varies).
        std::sort(broken.begin(), broken.end(),
                  [](const BondBreakEvent& a, const BondBreakEvent& b) { return a.bond < b.bond; });
        for (BondBreakEvent& e : broken) e.step = step, e.time = time;
        events.insert(events.end(), broken.begin(), broken.end());
        broken.clear();
    }
    ++step;
    time += dt_;
    return status;
}

void Simulation::lap(int t, int stage) {
    if (t != 0) return;  // thread 0 times its own part of each stage
    const double now = clock_seconds();
    times_.seconds[stage] += now - lap_from_;
    lap_from_ = now;
}

void Simulation::set_work_split(const std::vector<double>& fractions) {
    pair_split_.set(fractions);
    balance_ = false;
    direct_threads_ = 0;
}

void Simulation::update_direct(int threads) {
    const int n = balls.size();
    const int blocks = (bonds.size() + BondLanes::kWidth - 1) / BondLanes::kWidth;
    if (pair_split_.threads() != threads) {
        pair_split_.reset(threads);
        balance_steps_ = 0;
    }
    // The ball contacts (sorted by i) are cut where the bonds are: thread t takes those whose
    // ball i is at or past the i of its first bond. Cut by count instead, the two lists' cuts
    // fall at different balls wherever contacts are denser than bonds (near the walls, in
    // cracks), and every ball between them has pairs with two threads. With no bonds (a grain
    // being packed) the contacts are cut by count.
    contact_cut_.assign(threads + 1, contacts.size());
    for (int t = 0; t < threads; ++t) {
        if (bonds.size() == 0) {
            contact_cut_[t] = pair_split_.share(contacts.size(), t).first;
            continue;
        }
        const int first_bond = std::min(pair_split_.share(blocks, t).first * BondLanes::kWidth,
                                        bonds.size() - 1);
        contact_cut_[t] = t == 0 ? 0
                                 : static_cast<int>(std::lower_bound(contacts.i.begin(),
                                                                     contacts.i.end(),
                                                                     bonds.i[first_bond]) -
                                                    contacts.i.begin());
    }
    auto contact_owner = [&](int c) {
        int t = 0;
        while (t + 1 < threads && contact_cut_[t + 1] <= c) ++t;
        return t;
    };
    // Each ball's force and torque are summed over its pairs in each list in turn, its bonds
    // and then its ball contacts: in pair order, or with reversed sums from the last pair to
    // the first. In pair order a ball's pairs in a list are its j pairs (their i balls are
    // below it), then its i pairs (one run of pair indices, all with one thread but where a
    // cut between the bond shares falls inside it); reversed, the same from the other end.
    // The thread that computes the ball's first pair in that order sums on the fly the
    // leading pairs it also computes, in its passes (which run in the same order); the rest
    // go to slots, in the same order, added after every thread has arrived. Every sum is
    // formed in the same order whatever the thread count and the shares.
    //
    // Along a cut, the balls with pairs in two threads' shares lie on the higher share's side
    // (the j balls of the bonds across it, and the one ball whose i pairs the cut splits). In
    // pair order their first pairs are those across the cut, so every later pair (most of
    // them) needs a slot; reversed, their own thread's pairs come first and only the bonds
    // across the cut, and the contacts after them, do.
    // The two orders round differently, so they give different histories; each is the same
    // for any thread count.
    bond_slot_.assign(bonds.size(), {-1, -1});
    contact_slot_.assign(contacts.size(), {-1, -1});
    has_sum_.assign(n, 0);
    sum_zero_.assign(threads, {});
    touching_.assign(threads, {});
    gather_start_.assign(n + 1, 0);
    gather_contact_.clear();
    std::vector<int> writer;  // per slot, the thread that computes its pair
    std::vector<int*> slot_of;  // per slot, its entry in bond_slot_ or contact_slot_
    gathered_block_.assign(blocks, 0);
    // Per ball: the thread that computes all its pairs and sums it, -1 for none (no pairs),
    // -2 for several. A list's pairs are sorted, each thread's share of them is one range,
    // and a ball's pairs in a list are its j pairs and then its i run, in pair order
    // (Incidence): so the threads of its pairs run from its first pair's to its last's. Only
    // a ball where those differ (a few hundred along a cut, of thousands) needs the walk over
    // its pairs below. Walking every ball, update_direct takes 1.4-1.8 M cycles on the step
    // bench's specimen, this way 0.4-0.7 M (bench/README.md). With several threads
    // it runs after every rebuild and every move of the shares, while the others wait.
    std::vector<int> holder(n, -1);
    // Thread t's bonds: its blocks', [bond_cut[t], bond_cut[t + 1]).
    std::vector<int> bond_cut(threads + 1, bonds.size());
    for (int t = 0; t < threads; ++t)
        bond_cut[t] =
            std::min(bonds.size(), pair_split_.share(blocks, t).first * BondLanes::kWidth);
    auto bond_thread = [&](int p) {
        int t = 0;
        while (t + 1 < threads && bond_cut[t + 1] <= p) ++t;
        return t;
    };
    auto span = [](const Incidence& inc, int b, auto thread_of, int& lo, int& hi) {
        const int j_lo = inc.start_j[b], j_hi = inc.start_j[b + 1];
        const int i_lo = inc.start_i[b], i_hi = inc.start_i[b + 1];
        if (j_lo == j_hi && i_lo == i_hi) return;  // no pairs in this list
        lo = std::min(lo, thread_of(j_lo < j_hi ? inc.as_j[j_lo] : i_lo));
        hi = std::max(hi, thread_of(i_lo < i_hi ? i_hi - 1 : inc.as_j[j_hi - 1]));
    };
    for (int b = 0; b < n; ++b) {
        gather_start_[b] = static_cast<int>(gather_contact_.size());
        int lo = threads, hi = -1;
        span(bond_inc_, b, bond_thread, lo, hi);
        span(contact_inc_, b, contact_owner, lo, hi);
        if (hi < 0) continue;  // no pairs
        if (lo == hi) {        // all in one share: summed on the fly
            holder[b] = lo;
            has_sum_[b] = 1;
            sum_zero_[lo].push_back(b);
            continue;
        }
        holder[b] = -2;
        int lead = -1;
        bool leading = true;
        auto list = [&](std::vector<std::array<int, 2>>& slot, const Incidence& inc, bool contact,
                        auto thread_of) {
            auto one = [&](int p, int side) {
                const int u = thread_of(p);
                if (lead < 0) lead = u;
                leading = leading && u == lead;
                if (leading) return;
                slot[p][side] = static_cast<int>(gather_contact_.size());
                slot_of.push_back(&slot[p][side]);
                if (!contact) gathered_block_[p / BondLanes::kWidth] = 1;
                gather_contact_.push_back(contact ? p : -1);
                writer.push_back(u);
            };
            if (params.reversed_sums) {
                for (int p = inc.start_i[b + 1] - 1; p >= inc.start_i[b]; --p) one(p, 0);
                for (int e = inc.start_j[b + 1] - 1; e >= inc.start_j[b]; --e) one(inc.as_j[e], 1);
            } else {
                for (int e = inc.start_j[b]; e < inc.start_j[b + 1]; ++e) one(inc.as_j[e], 1);
                for (int p = inc.start_i[b]; p < inc.start_i[b + 1]; ++p) one(p, 0);
            }
        };
        list(bond_slot_, bond_inc_, false, bond_thread);
        list(contact_slot_, contact_inc_, true, contact_owner);
        has_sum_[b] = 1;
        sum_zero_[lead].push_back(b);
    }
    gather_start_[n] = static_cast<int>(gather_contact_.size());
    // Where the slots lie: one region per writing thread, each in the gather's order. In the
    // gather's order a ball's slots go from one writer to the other at the cut, and the lines
    // they share were written by both cores at once in the pair phase (false sharing); laid
    // out by writer, a line is written by one thread only. Two-thread step bench, the layouts
    // alternating every 200 steps in one run (one-off, 40 rounds, five runs): 1.2-2.3% less
    // time a step when the step was slow (~300-340 us); none when it was fast (~220 us).
    const int slots = static_cast<int>(gather_contact_.size());
    std::vector<int> next(threads + 1, 0);  // thread t's next slot, from its region's start
    for (int w : writer) ++next[w + 1];
    for (int t = 0; t < threads; ++t) next[t + 1] += next[t];
    gather_pos_.resize(slots);
    for (int k = 0; k < slots; ++k) gather_pos_[k] = next[writer[k]]++;
    for (int* k : slot_of) *k = gather_pos_[*k];
    gather_.resize(slots);
    // Fewer than kFillGap balls between two balls with pairs in several shares are moved with
    // them in the shared phase (filled), rather than by their holder in its pair phase.
    std::vector<std::uint8_t> filled(n, 0);
    for (int b = 0, last = -1; b < n; ++b) {
        if (holder[b] != -2) continue;
        if (last >= 0 && b - last - 1 < kFillGap)
            std::fill(filled.begin() + last + 1, filled.begin() + b, 1);
        last = b;
    }
    // What each thread's bond blocks use that another thread had last (CutReads): the balls
    // moved in the shared phase that they read, and the thread's slots. Asked for
    // kCutPrefetchLead blocks before the first block that reads such a ball, in the pass's
    // order, or at the start of the step when that is sooner. With reversed sums thread 0's
    // blocks that do are its gathered ones, first in its pass; the last thread's have no
    // slots (its slots are ball contacts'), last in its pass.
    cut_reads_.assign(threads, {});
    {
        std::vector<int> listed(n, -1);
        for (int t = 0; t < threads; ++t) {
            CutReads& cut = cut_reads_[t];
            cut.slot_lo = t == 0 ? 0 : next[t - 1];
            cut.slot_hi = next[t];
            const auto [blk_lo, blk_hi] = pair_split_.share(blocks, t);
            for (int q = 0; q < blk_hi - blk_lo; ++q) {
                const int blk = params.reversed_sums ? blk_hi - 1 - q : blk_lo + q;
                const int b_end = std::min(bonds.size(), (blk + 1) * BondLanes::kWidth);
                bool reads = false;
                for (int b = blk * BondLanes::kWidth; b < b_end; ++b)
                    for (const int ball : {bonds.i[b], bonds.j[b]})
                        if (holder[ball] == -2 || filled[ball]) {
                            reads = true;
                            if (listed[ball] != t) {
                                listed[ball] = t;
                                cut.balls.push_back(ball);
                            }
                        }
                if (reads && cut.at < 0) cut.at = std::max(0, q - kCutPrefetchLead);
            }
        }
    }
    // Each thread's own balls: the runs of balls it holds (or that have no pairs, which any
    // thread may take), not filled and not taken by a thread before it. The rest are shared.
    std::vector<std::uint8_t> taken(n, 0);
    own_.assign(threads, {});
    for (int t = 0; t < threads; ++t)
        for_each_run(
            n,
            [&](int k) {
                return !taken[k] && !filled[k] && (holder[k] == t || holder[k] == -1);
            },
            [&](int lo, int hi) {
                std::fill(taken.begin() + lo, taken.begin() + hi, 1);
                own_[t].emplace_back(lo, hi);
            });
    // The shared balls as runs of at most kChunkBalls, grouped into chunks of as many balls.
    shared_.clear();
    chunk_start_.assign(1, 0);
    int in_chunk = 0;
    for_each_run(n, [&](int k) { return !taken[k]; }, [&](int lo, int hi) {
        while (lo < hi) {
            const int len = std::min(hi - lo, kChunkBalls - in_chunk);
            shared_.emplace_back(lo, lo + len);
            lo += len;
            in_chunk += len;
            if (in_chunk == kChunkBalls) {
                chunk_start_.push_back(static_cast<int>(shared_.size()));
                in_chunk = 0;
            }
        }
    });
    if (in_chunk > 0) chunk_start_.push_back(static_cast<int>(shared_.size()));
    direct_threads_ = threads;
}

BallMotionResult Simulation::move_balls(int b_lo, int b_hi) {
    if (b_lo >= b_hi) return {};
    for (int e = wall_inc_start_[b_lo]; e < wall_inc_start_[b_hi]; ++e) wall_contact(wall_inc_[e]);
    finish_balls(b_lo, b_hi);
    return advance_balls(motion_, b_lo, b_hi, dt_, params.damping, params.detect_instability);
}

void Simulation::bond_pass(int t, long step_k) {
    const bool uniform = uniform_;
    const ParallelBond::Params& bp = material.bond;
    const LinearContact::Params& cp = material.contact;
    const double tan_phi = std::tan(bp.friction_angle);
    const BondLaneConstants constants{dt_, cp.friction, bp.tensile_strength, bp.cohesion, tan_phi};
    const int nb = bonds.size();
    const int blocks = (nb + BondLanes::kWidth - 1) / BondLanes::kWidth;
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
    const LoadSink sink{ball_f, ball_t, gather_.data()};
    const auto [blk_lo, blk_hi] = pair_split_.share(blocks, t);
    // A block's loads are kept only on a step whose loads the diagnostics read; otherwise they
    // go to scratch that stays in cache: summed directly or copied to a gathered ball's slot,
    // they are not read again, and storing 9 values per bond to memory cost bandwidth the two
    // cores share.
    BondLoadBlock scratch;
    BondLanes lanes;
    lanes.uniform = uniform;
    if (uniform) lanes.section = make_lane_section(bp, cp, r0, r0);
    BondLaneSection mixed{};  // mixed radii: the last pair's section, often the next one's too
    mixed.ri = mixed.rj = -1.0;
    // Blocks and their lanes in the sums' order (update_direct): from the first pair, or with
    // reversed sums from the last.
    const bool reversed = params.reversed_sums;
    const int prefetch_at = cut_reads_[t].at;
    for (int q = 0; q < blk_hi - blk_lo; ++q) {
        if (q == prefetch_at && q > 0) prefetch_cut(t);  // at 0: pair_phase asked already
        const int blk = reversed ? blk_hi - 1 - q : blk_lo + q;
        const int b0 = blk * BondLanes::kWidth;
        lanes.count = std::min(BondLanes::kWidth, nb - b0);
        lanes.state = &bonds.forces[blk];
        lanes.load = keep_loads_ ? &bond_load_[blk] : &scratch;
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
        // Direct sums: ball i gets -f_j and t_i, j gets f_j and t_j. In a block with no slot
        // (all but a few blocks at each cut) every pair is summed directly on both sides.
        const BondLoadBlock& out = *lanes.load;
        if (!gathered_block_[blk]) {
            for (int r = 0; r < lanes.count; ++r) {
                const int k = reversed ? lanes.count - 1 - r : r;
                const int b = b0 + k, i = bi[b], j = bj[b];
                for (int d = 0; d < 3; ++d) {
                    ball_f[3 * i + d] -= out.f[d][k];
                    ball_t[3 * i + d] += out.ti[d][k];
                }
                for (int d = 0; d < 3; ++d) {
                    ball_f[3 * j + d] += out.f[d][k];
                    ball_t[3 * j + d] += out.tj[d][k];
                }
            }
        } else {
            for (int r = 0; r < lanes.count; ++r) {
                const int k = reversed ? lanes.count - 1 - r : r;
                const int b = b0 + k, i = bi[b], j = bj[b];
                // -f is f's sign flipped, and x + (-f) is x - f bit for bit (IEEE 754).
                sink.add(i, bond_slot_[b][0], -out.f[0][k], -out.f[1][k], -out.f[2][k],
                         out.ti[0][k], out.ti[1][k], out.ti[2][k]);
                sink.add(j, bond_slot_[b][1], out.f[0][k], out.f[1][k], out.f[2][k],
                         out.tj[0][k], out.tj[1][k], out.tj[2][k]);
            }
        }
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
            // Its step and time are end_step's to set: thread 0 may be ending the step before.
            const BondBreakEvent e{0, 0.0, b, i, j, mode, balls.x.col(i) + g.arm_i * g.k.n,
                                   g.k.n, stress.sigma, stress.tau};
#pragma omp critical(fragkit_break_events)
            broken_[step_k % 2].push_back(e);
        }
    }
}

void Simulation::prefetch_cut(int t) const {
    // Shared balls moved by another thread last step, and slots that another thread read:
    // asked for all at once, the transfers from the other core overlap, where the pass's own
    // loads would wait for a few at a time. Two-thread step bench, alternating with a pass
    // that loads them one at a time (bench/README.md): the gathered blocks took 50-150 ns less each
    // when lines moved slowly between the cores, and nothing changed when they moved fast.
    const CutReads& cut = cut_reads_[t];
    for (const double* a : {balls.x.data(), balls.v.data(), balls.w.data()})
        for (const int b : cut.balls) {
            // A ball's three doubles may straddle two lines.
            __builtin_prefetch(a + 3 * b, 0, 3);
            __builtin_prefetch(a + 3 * b + 2, 0, 3);
        }
    const char* lo = reinterpret_cast<const char*>(gather_.data() + cut.slot_lo);
    const char* hi = reinterpret_cast<const char*>(gather_.data() + cut.slot_hi);
    for (const char* p = lo; p < hi; p += 64) __builtin_prefetch(p, 1, 3);  // to be written
}

int Simulation::contact_scan(int t) {
    const int* ci = contacts.i.data();
    const int* cj = contacts.j.data();
    const double* radius = balls.radius.data();
    const double* x = balls.x.data();
    double* fs = contacts.fs.data();
    double* fn = contacts.fn.data();
    const int c_lo = contact_cut_[t], c_hi = contact_cut_[t + 1];

    // First the candidates whose balls touch, with no branch on each: while a grain packs,
    // touching or not is a coin toss, and the mispredictions cost more than the test. The test
    // is the scalar kernel's early exit (d.squaredNorm() > reach^2): no force and no shear
    // history, written here; the touching ones' are overwritten in contact_loads. A contact
    // whose fn is 0 has no load (its slot is stale, and every reader skips it), so only the
    // touching write theirs.
    std::vector<int>& touching = touching_[t];
    touching.resize(c_hi - c_lo);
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
    return count;
}

void Simulation::contact_loads(int t, int count) {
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
    const LoadSink sink{balls.f.data(), balls.t.data(), gather_.data()};
    const std::vector<int>& touching = touching_[t];

    // The touching ones (contact_scan), a block of lanes at a time, the blocks and their lanes
    // in the sums' order (update_direct): from the first contact, or with reversed sums the last.
    ContactLanes lanes;
    lanes.uniform = uniform;
    if (uniform) {
        lanes.r = radius[0];
        const LinearContact::Stiffness s = LinearContact::stiffness(cp, lanes.r, lanes.r + lanes.r);
        lanes.kn = s.kn, lanes.ks = s.ks;
    }
    const bool keep = keep_loads_;
    const bool reversed = params.reversed_sums;
    const int lane_blocks = (count + ContactLanes::kWidth - 1) / ContactLanes::kWidth;
    for (int q = 0; q < lane_blocks; ++q) {
        const int lo = (reversed ? lane_blocks - 1 - q : q) * ContactLanes::kWidth;
        lanes.count = std::min(ContactLanes::kWidth, count - lo);
        const int* index = touching.data() + lo;
        for (int k = 0; k < lanes.count; ++k) {
            const int c = index[k], i = ci[c], j = cj[c];
            lane::stage_motion(lanes, k, x, v, w, i, j);
            for (int d = 0; d < 3; ++d) lanes.fs[d][k] = fs[3 * c + d];
            lanes.ri[k] = radius[i], lanes.rj[k] = radius[j];
        }
        compute_contact_lanes(lanes, constants);
        for (int r = 0; r < lanes.count; ++r) {
            const int k = reversed ? lanes.count - 1 - r : r;
            const int c = index[k], i = ci[c], j = cj[c];
            for (int d = 0; d < 3; ++d) fs[3 * c + d] = lanes.fs[d][k];
            fn[c] = lanes.fn[k];
            if (keep) {  // the diagnostics' copy; the step itself sums or slots the load below
                PairLoad& out = contact_load_[c];
                for (int d = 0; d < 3; ++d) {
                    out.f_j[d] = lanes.f[d][k];
                    out.t_i[d] = lanes.ti[d][k];
                    out.t_j[d] = lanes.tj[d][k];
                }
            }
            sink.add(i, contact_slot_[c][0], -lanes.f[0][k], -lanes.f[1][k], -lanes.f[2][k],
                     lanes.ti[0][k], lanes.ti[1][k], lanes.ti[2][k]);
            sink.add(j, contact_slot_[c][1], lanes.f[0][k], lanes.f[1][k], lanes.f[2][k],
                     lanes.tj[0][k], lanes.tj[1][k], lanes.tj[2][k]);
        }
    }
}

void Simulation::wall_contact(int c) {
    const double dt = dt_;
    const LinearContact::Params& cp = material.wall_contact;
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
    if (lf.fn == 0.0) return;  // no load: finish_balls and the totals skip it
    const Vec3 f = lf.fn * k.n + fs;
    wall_load_[c] = {f, -arm * k.n.cross(f)};
}

void Simulation::finish_balls(int b_lo, int b_hi) {
    const Vec3 g = params.gravity;
    const bool gravity = !g.isZero();
    const bool external = balls.f_ext.cols() == balls.size();
    for (int b = b_lo; b < b_hi; ++b) {
        // The sum begun by the pair passes' direct sums (where the ball has pairs) and ended
        // with its slots in the sums' order (bonds, then ball contacts). A contact with fn = 0
        // has a stale slot and no load: apart, or at exactly zero gap, where the Coulomb limit
        // mu fn = 0 clears the shear force too. Its components would be +0 or -0, and adding
        // those leaves a sum begun at +0 as it is.
        if (gather_start_[b] < gather_start_[b + 1] || !has_sum_[b]) {
            Vec3 f = Vec3::Zero(), t = Vec3::Zero();
            if (has_sum_[b]) f = balls.f.col(b), t = balls.t.col(b);
            for (int s = gather_start_[b]; s < gather_start_[b + 1]; ++s) {
                const int c = gather_contact_[s];
                if (c >= 0 && contacts.fn[c] == 0.0) continue;
                const GatherSlot& slot = gather_[gather_pos_[s]];
                f += Vec3(slot.f[0], slot.f[1], slot.f[2]);
                t += Vec3(slot.t[0], slot.t[1], slot.t[2]);
            }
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

}  // namespace fragkit
