// The bonded-particle world: balls, bonds, contacts and walls, advanced by a time loop of
// named stages (step.cpp). Parameters a user sets (Material, SolverParams) are kept apart
// from runtime state.
#pragma once

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "ball_motion.h"
#include "bond_lanes.h"
#include "bonds.h"
#include "chunk_queue.h"
#include "events.h"
#include "material.h"
#include "particles.h"
#include "spin_barrier.h"
#include "walls.h"
#include "work_split.h"

namespace fragkit {

class StateWriter;
class StateReader;

struct SolverParams {
    double damping = 0.7;        ///< local non-viscous damping alpha [-] (physics.md)
    double safety_factor = 0.8;  ///< dt = safety_factor * critical estimate [-]
    double dt = 0.0;             ///< requested time step [s]; 0 = automatic
    double skin = 0.0;           ///< Verlet skin [m]; 0 = 0.1 of the largest ball diameter
    Vec3 gravity{0, 0, 0};       ///< [m/s^2]
    /// Let a requested dt exceed the stability estimate. Only for tests that show the
    /// estimate is not arbitrarily small; a run never sets it.
    bool allow_unstable_dt = false;
    /// Stop on geometric kinetic-energy growth (kStepEnergyGrowth). Packing turns it off: its
    /// random start with large overlaps is violent by design, and its calm cycles tame it.
    bool detect_instability = true;
    /// A specimen of at most this many balls steps on one thread: below it, forking costs more
    /// than it saves, and on a busy machine a waiting partner thread costs far more. Results do
    /// not depend on it (step.cpp); tests set 0 to run small specimens through the threaded path.
    int parallel_min_balls = 2048;
    /// Sum each ball's pair loads from its last pair to its first (the default) rather than in
    /// pair order (step.cpp, update_direct). Faster on several threads: at each cut between the
    /// threads' shares only the loads across it then cross between the cores (bench/README.md). The two orders round differently, so they give different histories, each
    /// the same for any thread count.
    bool reversed_sums = true;
};

/// Problems found during a step (error channel (c) of style.md). Each bit names a remedy.
enum StepStatus : std::uint32_t {
    kStepOk = 0,
    /// A position, velocity or force became NaN or infinite. Usually dt is too large for the
    /// stiffnesses, or the initial overlaps are far too large: lower dt (safety_factor) or
    /// rebuild the packing with smaller overlaps.
    kStepNonFinite = 1u << 0,
    /// The requested dt exceeds the critical time step estimated for the current contacts:
    /// lower `dt`, or leave it 0 for the automatic one.
    kStepTimestepTooLarge = 1u << 1,
    /// The largest kinetic energy of any ball grew kEnergyGrowthFactor-fold on each of
    /// kEnergyGrowthSteps steps in a row: the numerical instability of a time step above the
    /// stability limit, caught in its first steps, before bonds break by the hundred or values
    /// reach infinity. Lower dt (safety_factor); if it persists, a parameter is far off
    /// (moduli, bond_radius_multiplier, density).
    kStepEnergyGrowth = 1u << 2,
};

/// Geometric growth that marks an instability. Physical transients do not triple a ball's
/// energy five steps running: from rest, energy grows as a power of time, t^2 under a
/// suddenly applied force, t^4 when the force itself ramps up as a contact closes, and
/// ((n+1)/n)^4 >= 3 holds only for n <= 3. The unstable mode of central differences grows
/// geometrically (about tenfold a step at 2.5x the estimate on tests/run small specimens).
inline constexpr double kEnergyGrowthFactor = 3.0;
inline constexpr int kEnergyGrowthSteps = 5;

/// Ball-ball contact candidates: every pair within the Verlet skin, sorted by (i, j), with the
/// shear force each keeps between steps.
struct ContactPairs {
    std::vector<int> i, j;
    Eigen::Matrix3Xd fs;     ///< shear force on ball j [N]
    std::vector<double> fn;  ///< normal force at t, compression positive [N]
    int size() const { return static_cast<int>(i.size()); }
};

/// Ball-wall contact candidates, sorted by (wall, ball).
struct WallContacts {
    std::vector<int> wall, ball;
    Eigen::Matrix3Xd fs;     ///< shear force on the ball [N]
    std::vector<double> fn;  ///< normal force at t [N]
    int size() const { return static_cast<int>(ball.size()); }
};

/// Forces a pair puts on its two balls, written by the pair kernels and summed per ball in a
/// fixed order, so the result does not depend on the number of threads.
struct PairLoad {
    Vec3 f_j;  ///< force on ball j; ball i gets -f_j [N]
    Vec3 t_i;  ///< torque on ball i [N m]
    Vec3 t_j;  ///< torque on ball j [N m]
};

/// One pair's load on a ball whose resultant is gathered (step.cpp).
struct GatherSlot {
    double f[3], t[3];  ///< force [N] and torque [N m] on the ball
};

/// For each ball, the pairs it belongs to, in pair order. The pairs are sorted by (i, j), so
/// those where ball b is i are one run of indices [start_i[b], start_i[b + 1]), and every pair
/// where b is j has a smaller i and so comes before that run: b's pairs in order are the list
/// as_j[start_j[b] .. start_j[b + 1]) followed by the run. The gather then needs no per-entry
/// test of which side a ball is on (a mispredicted branch per ball and list).
struct Incidence {
    std::vector<int> start_i, start_j, as_j;
    void build(int n_balls, const std::vector<int>& i, const std::vector<int>& j);
};

struct StageTimes {
    static constexpr int kCount = 6;
    static constexpr std::array<const char*, kCount> names = {
        "neighbours", "bond_forces", "contact_forces", "own_balls", "sync", "shared_balls"};
    std::array<double, kCount> seconds{};
};

class CellGrid;

class Simulation {
public:
    Simulation(Particles balls, Bonds bonds, std::vector<WallDef> walls, Material material,
               SolverParams params);

    /// Advance up to `steps` steps; stops early on a problem and returns it. The diagnostics
    /// below that read the pairs' loads (unbalanced_force_ratio, average_stress) read those of
    /// the last step taken; after a call that stopped early on a problem, a pair's may be
    /// older.
    std::uint32_t advance(long steps);

    // State (read freely; change only between steps).
    Particles balls;
    Bonds bonds;
    std::vector<Wall> walls;
    ContactPairs contacts;
    WallContacts wall_contacts;
    Material material;
    SolverParams params;
    long step = 0;
    double time = 0.0;
    std::vector<BondBreakEvent> events;  ///< every break so far, in (step, bond) order

    double dt() const { return dt_; }
    double critical_dt() const { return critical_dt_; }
    int neighbour_rebuilds() const { return rebuilds_; }
    const StageTimes& stage_times() const { return times_; }
    /// Fix the threads' shares of each step's work (thread t takes fractions[t]; one entry per
    /// thread the steps will run with) instead of following their measured speeds. The state
    /// does not depend on the split: tests use this to show it.
    void set_work_split(const std::vector<double>& fractions);
    /// The threads' current shares of the bonds (the ball contacts are cut at the same balls;
    /// the balls shared between threads go to whichever thread is free, step.cpp).
    const WorkSplit& pair_split() const { return pair_split_; }

    // Diagnostics, computed on demand (not in the step).
    double kinetic_energy() const;  ///< translational + rotational [J]
    double elastic_energy() const;  ///< bonds + contacts + walls [J]
    /// Mean |net force on a ball| / mean |contact force| (physics.md, quasi-static control).
    double unbalanced_force_ratio() const;
    int active_contacts() const;
    /// Average stress tensor in a measurement sphere [Pa], tension positive:
    /// sigma = (1/V) sum over balls p with centres inside, over their contacts c (bonds, ball
    /// and wall contacts), of (x_c - x_p) (x) F_c, V the sphere's volume (the ball-based
    /// average of PFC's measurement sphere, Potyondy & Cundall 2004 eq. 15, without the
    /// porosity correction and with the opposite sign convention). Bond moments are not
    /// included. Uses the forces of the last step.
    Eigen::Matrix3d average_stress(const Vec3& centre, double radius) const;
    /// FNV-1a over the bytes of positions, velocities, spins and bond forces.
    std::uint64_t state_hash() const;

    /// Recompute the neighbour lists and the time step now (after changing state by hand).
    void refresh();

    /// Everything the following steps depend on (checkpoint.h): balls, bonds, contacts with
    /// their shear history, walls, step, time, events, and the neighbour-list and stability
    /// bookkeeping. load_state expects a Simulation built from the same specimen, walls,
    /// material and parameters, and replaces its runtime state wholesale, so the next steps
    /// are bitwise those the saved run would have taken.
    void save_state(StateWriter& w) const;
    void load_state(StateReader& r);

private:
    void rebuild_neighbours();
    void update_timestep();
    bool needs_rebuild() const;
    /// The same test for a move excess and walls' travel other than the members' (a thread's
    /// StepOutlook, step.cpp).
    bool needs_rebuild(double max_move_excess, const std::vector<Vec3>& wall_displacement) const;

    // Stages of one step (step.cpp), run by advance in one parallel region for all its steps.
    /// Thread 0, before a step that begins in full: the neighbour check and rebuild, the
    /// time-step check, the threads' split; returns a problem that stops the run before it.
    std::uint32_t begin_step(int threads);
    /// Thread t, step k of the call: its shares of the pairs, then its own balls moved.
    void pair_phase(int t, long k);
    /// Thread t, after every pair phase: its share of the shared balls, gathered and moved.
    void shared_phase(int t);
    /// What a thread needs of the step's outcome to decide, without waiting for thread 0, how
    /// the next step begins: its own copy of the members that end_step updates, moved on by
    /// look_ahead on every thread alike (so every copy is bitwise the others), and written
    /// back to the members by end_step from thread 0's.
    struct StepOutlook {
        std::vector<Vec3> wall_displacement;
        double max_move_excess = 0.0, ke_max = 0.0;
        int growth_streak = 0, balance_steps = 0;
    };
    /// The outlook from the members (while thread 0 changes none of them).
    void sync_outlook(StepOutlook& o) const;
    /// Each thread, after every part of a step: moves the outlook on by the step's results,
    /// says whether the shares are due to move and whether the neighbours need a rebuild
    /// (then the next step begins in full), and returns the problem that stops the run.
    std::uint32_t look_ahead(StepOutlook& o, bool& new_shares, bool& rebuild) const;
    /// Thread 0, after step k's look_ahead: the new shares, the walls' totals, the outlook
    /// into the members, the break events; returns `status`.
    std::uint32_t end_step(long k, const StepOutlook& o, bool new_shares, std::uint32_t status);
    /// Per thread, the steps it has finished after the step's last barrier (step.cpp).
    StepProgress progress_;
    /// Thread 0's stage times: add the time since the last lap to `stage` (others: nothing).
    void lap(int t, int stage);
    double lap_from_ = 0.0;  ///< [s], steady clock
    SpinBarrier barrier_;     ///< the region's barrier (spin_barrier.h)
    BallMotion motion_{};     ///< the balls' arrays as the integration takes them, this step
    bool uniform_ = true;     ///< every ball has the same radius (checked once a call)
    /// Bonds broken at step k of the call, in the order found, in broken_[k % 2]: a thread may
    /// find the next step's while thread 0 still emits this one's. Their step and time are
    /// set when end_step emits them.
    std::array<std::vector<BondBreakEvent>, 2> broken_;
    void bond_pass(int t, long step_k);  // thread t's share of the bonds, step step_k (step.cpp)
    /// Thread t's share of the ball contacts in two parts: which touch (returns how many;
    /// they are listed in touching_[t]), then their laws and loads.
    int contact_scan(int t);
    void contact_loads(int t, int touching);
    /// Thread t asks for the lines of the cut that its bond pass reads and writes (cut_reads_).
    void prefetch_cut(int t) const;
    /// Wall contact c: its force, shear history and load on its ball.
    void wall_contact(int c);
    /// Balls [b_lo, b_hi): the resultant of the ones not summed directly, then gravity,
    /// external and wall forces.
    void finish_balls(int b_lo, int b_hi);
    /// Balls [b_lo, b_hi) through the rest of the step: their wall contacts, finish_balls and
    /// the integration.
    BallMotionResult move_balls(int b_lo, int b_hi);
    /// How the pair passes' items are split among the threads (work_split.h), rebalanced
    /// every kBalanceEvery steps unless set_work_split fixed them.
    WorkSplit pair_split_;
    bool balance_ = true;
    int balance_steps_ = 0;
    static constexpr int kBalanceEvery = 200;
    /// Which balls the pair passes sum directly with this many threads (step.cpp).
    void update_direct(int threads);
    /// wall_inc_ and wall_load_ for the current wall_contacts.
    void index_wall_contacts();
    /// move_limit2_ for the lists just built from `grid` (simulation.cpp).
    void set_move_limits(const CellGrid& grid);

    double dt_ = 0.0, critical_dt_ = 0.0;
    double skin_ = 0.0;
    int rebuilds_ = 0;
    Eigen::Matrix3Xd x_at_rebuild_;
    std::vector<Vec3> wall_disp_at_rebuild_;
    /// Per ball, the squared move since the rebuild that calls for the next one [m^2]: (skin/2)^2,
    /// or infinity for a member of a group watched as a whole (set_move_limits).
    std::vector<double> move_limit2_;
    struct MoveGroup {
        int first, count;       ///< its members: group_members_[first .. first + count)
        double half_clearance;  ///< half its clearance at the rebuild [m]
        int first_plane, planes;  ///< its flat walls: group_planes_[first_plane ..]
    };
    struct PlaneMargin {
        int wall;
        double margin;  ///< how far the group may close on it [m]
    };
    std::vector<MoveGroup> groups_;
    std::vector<int> group_members_;
    std::vector<PlaneMargin> group_planes_;
    bool groups_need_rebuild() const;
    bool groups_ok() const {  // a loaded checkpoint's groups name real balls
        for (const MoveGroup& g : groups_)
            if (g.first < 0 || g.count < 1 ||
                g.first + g.count > static_cast<int>(group_members_.size()) ||
                g.first_plane < 0 || g.planes < 0 ||
                g.first_plane + g.planes > static_cast<int>(group_planes_.size()))
                return false;
        for (const PlaneMargin& p : group_planes_)
            if (p.wall < 0 || p.wall >= static_cast<int>(walls.size())) return false;
        for (int b : group_members_)
            if (b < 0 || b >= balls.size()) return false;
        return true;
    }
    double max_move_excess_ = 0.0;  ///< largest squared move less the ball's limit, or 0 (integration)
    bool finite_ = true;           ///< the last step's forces and positions were all finite
    double ke_max_ = 0.0;          ///< largest kinetic energy of one ball after the last step [J]
    int growth_streak_ = 0;        ///< steps in a row on which ke_max_ more than doubled
    std::vector<BondLoadBlock> bond_load_;  ///< per block of bonds (bond_lanes.h)
    /// Per ball contact, at the last step of an advance() call; valid where its fn is not 0.
    std::vector<PairLoad> contact_load_;
    Vec3 bond_force_on_j(int k) const;  ///< bond k's load on its ball j at the last step [N]
    Incidence bond_inc_, contact_inc_;
    struct WallLoad {
        Vec3 f, t;  ///< force and torque on the ball [N], [N m]
    };
    std::vector<WallLoad> wall_load_;  ///< per wall contact; valid where its fn is not 0
    /// Each ball's wall contacts, in wall-contact order: wall_inc_[wall_inc_start_[b] ..
    /// wall_inc_start_[b + 1]).
    std::vector<int> wall_inc_start_, wall_inc_;
    std::vector<BallMotionResult> motion_parts_;  ///< per thread, from the integration
    /// Per ball: it has pairs, and the pair passes begin its sum on the fly (step.cpp).
    std::vector<std::uint8_t> has_sum_;
    /// Per thread: the balls whose sums it begins, zeroed before its passes.
    std::vector<std::vector<int>> sum_zero_;
    std::vector<std::vector<int>> touching_;     ///< per thread: its touching ball contacts
    /// Per thread, its own balls as runs [first, second), moved in its pair phase (step.cpp).
    std::vector<std::vector<std::pair<int, int>>> own_;
    /// The other balls (with pairs in several threads' shares, and the few between them that
    /// kFillGap adds), as runs [first, second) of at most kChunkBalls, in ball order; chunk k
    /// of the shared phase is runs chunk_start_[k] .. chunk_start_[k + 1] (kChunkBalls balls,
    /// the last one fewer), taken from queue_.
    std::vector<std::pair<int, int>> shared_;
    std::vector<int> chunk_start_;
    ChunkQueue queue_;
    /// Two-thread step bench, chunks of 64 balls against the shared balls split in fixed
    /// shares after a barrier, alternating every 200 steps in one run (one-off, 58 rounds, five
    /// runs): 1.3-2.5% less time a step. Chunks of 8-40 balls gained 0.6-1.8% (bench/README.md).
    static constexpr int kChunkBalls = 64;
    /// Along a cut the balls with pairs in two shares come a few at a time, 1-3 balls of one
    /// thread's own between them (the step bench's specimen: 318-332 in 53-59 runs). Those
    /// few lie on cache lines that hold shared balls too (24 bytes a ball in each array), and
    /// as own balls they made the integration run over some 50 runs of a few balls on each
    /// side. Gaps of fewer than kFillGap balls are moved in the shared phase with the balls
    /// around them: two-thread step bench, alternating with no filling, ahead in 6 of 6
    /// pairs, 0.887 to 0.903 of the halves (bench/README.md).
    static constexpr int kFillGap = 4;
    bool spin_waits_ = true;  ///< each thread has a core (a waiter spins before it yields)
    std::vector<int> contact_cut_;  ///< thread t's ball contacts: [cut[t], cut[t + 1])
    /// Per bond block: a bond of it has a slot on one side.
    std::vector<std::uint8_t> gathered_block_;
    /// The pair loads that a ball's sums take after the pair passes, one slot per pair, the
    /// ball's own side of the load (-f_j for its i pairs), written by whichever thread
    /// computes the pair. In the order finish_balls adds them, ball b's are slots
    /// gather_start_[b] .. gather_start_[b + 1] (none for most balls), and slot k lies at
    /// gather_[gather_pos_[k]]. The slots, rather than the pair blocks' lane arrays: the
    /// gather would read those line by line, several lines a pair, written by the other core.
    std::vector<GatherSlot> gather_;
    std::vector<int> gather_start_;
    /// Where slot k lies: the slots are laid out by the thread that writes them (the one that
    /// computes the pair), thread 0's first, each thread's in the order above.
    std::vector<int> gather_pos_;
    /// Per slot, its ball contact (whose fn = 0 means no load and a stale slot), or -1 (a bond).
    std::vector<int> gather_contact_;
    /// Per bond and per ball contact: where the slots of its ball i and ball j lie in gather_,
    /// -1 where the pair pass adds the load to the ball's sum directly.
    std::vector<std::array<int, 2>> bond_slot_, contact_slot_;
    /// Per thread, what its bond blocks use that another thread had last: the balls of the
    /// shared phase they read (moved by whichever thread took their chunk) and the thread's
    /// own region of gather_, [slot_lo, slot_hi) (read by whichever thread gathered it), asked
    /// for at its bond pass's position `at` (step.cpp, prefetch_cut); -1: no block reads one.
    /// Two-thread step bench, alternating with only the gathered blocks' (which left the last
    /// thread none): ahead in 5 of 7 pairs, 0.898 to 0.905 of the halves (bench/README.md).
    struct CutReads {
        std::vector<int> balls;
        int slot_lo = 0, slot_hi = 0;
        int at = -1;
    };
    std::vector<CutReads> cut_reads_;
    /// How many bond blocks ahead of the first that reads a ball of the shared phase prefetch_cut
    /// asks (a block takes about 0.6-1 us on the bench's machine: several microseconds' warning).
    static constexpr int kCutPrefetchLead = 8;
    bool keep_loads_ = true;  ///< this step keeps every pair's load for the diagnostics (advance)
    int direct_threads_ = 0;  ///< the thread count the sums' tables are for; 0 = stale
    StageTimes times_;
};

/// The critical time step estimate of physics.md (before the safety factor) [s]:
/// min over balls of sqrt(m / k_tran) and sqrt(I / k_rot).
double estimate_critical_dt(const Particles& balls, const Bonds& bonds,
                            const ContactPairs& contacts, const WallContacts& wall_contacts,
                            const Material& material);

}  // namespace fragkit
