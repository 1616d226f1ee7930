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
#include "events.h"
#include "material.h"
#include "parallel/team.h"
#include "particles.h"
#include "walls.h"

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
};

/// From this many balls on, the bond stage prefetches the balls its next block of bonds reaches
/// first (step.cpp, BallsAhead). Prefetches change no value.
inline constexpr int kBallsAheadFrom = 100'000;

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

/// For each ball, the pairs it belongs to, in pair order. The pairs are sorted by (i, j), so
/// those where ball b is i are one run of indices [start_i[b], start_i[b + 1]), and every pair
/// where b is j has a smaller i and so comes before that run: b's pairs in order are the list
/// as_j[start_j[b] .. start_j[b + 1]) followed by the run. The gather then needs no per-entry
/// test of which side a ball is on (a mispredicted branch per ball and list).
struct Incidence {
    std::vector<int> start_i, start_j, as_j;
    void build(int n_balls, const std::vector<int>& i, const std::vector<int>& j);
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

    // Stages of one step (step.cpp), each over a range of pairs or balls.
    /// The neighbour check and rebuild, the time-step check and the threads' plan; returns a
    /// problem that stops the run before the step.
    std::uint32_t begin_step(int threads);
    /// The threads' shares of the pairs and the balls (parallel/team.h).
    void make_plan(int threads);
    /// Bond blocks [blk_lo, blk_hi): their forces, breaks (appended to `broken`) and loads,
    /// added to the balls' sums as they go (`sum`, one thread) or stored in bond_load_.
    void bond_forces(int blk_lo, int blk_hi, bool sum, std::vector<BondBreakEvent>& broken);
    /// Ball contacts [c_lo, c_hi): which touch (listed in `touching`), then their laws and
    /// loads, summed as they go or stored in contact_load_.
    void contact_forces(int c_lo, int c_hi, bool sum, std::vector<int>& touching);
    /// The wall contacts of balls [b_lo, b_hi): force, shear history and load on the ball.
    void wall_forces(int b_lo, int b_hi);
    /// Balls [b_lo, b_hi): the resultant, from the stored pair loads where `gather` (else the
    /// pair stages summed them), then gravity, external and wall forces.
    void ball_sums(int b_lo, int b_hi, bool gather);
    /// Balls [b_lo, b_hi) moved by dt (ball_motion.h).
    BallMotionResult integrate(int b_lo, int b_hi);
    /// The walls' totals and travel, the stability checks, the events; returns a problem that
    /// stops the run after the step.
    std::uint32_t end_step();
    BallMotion motion_{};     ///< the balls' arrays as the integration takes them, this step
    bool uniform_ = true;     ///< every ball has the same radius (checked once a call)
    bool keep_loads_ = true;  ///< this step keeps every pair's load for the diagnostics
    /// Which thread owns which pairs and balls (parallel/team.h); threads = 0: stale.
    parallel::Plan plan_;
    /// Per thread, this step: the bonds it found broken, its touching ball contacts, and its
    /// balls' motion results.
    std::vector<std::vector<BondBreakEvent>> broken_{1};
    std::vector<std::vector<int>> touching_{1};
    std::vector<BallMotionResult> motion_parts_;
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
    /// Per bond, stored by the threaded step and at the last step of an advance() call: one
    /// record a pair, so that a ball's gather reads one or two lines for each of its pairs.
    std::vector<PairLoad> bond_load_;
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
};

/// The critical time step estimate of physics.md (before the safety factor) [s]:
/// min over balls of sqrt(m / k_tran) and sqrt(I / k_rot).
double estimate_critical_dt(const Particles& balls, const Bonds& bonds,
                            const ContactPairs& contacts, const WallContacts& wall_contacts,
                            const Material& material);

}  // namespace fragkit
