#include "run.h"

#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <utility>

#include "solver/checkpoint.h"
#include "solver/components.h"
#include "solver/neighbors.h"
#include "solver/rigid_motion.h"

namespace fragkit {
namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

// A loading wall at angle theta touching the outermost ball: a plate tangent to the packing,
// or a cylinder of radius Rw whose axis sits at the smallest distance d from the centre along
// u = (cos theta, sin theta) at which no ball overlaps it. For a ball at p with a = p.u and
// b = |p_xy - a u|, touching means (d - a)^2 + b^2 = (Rw + r)^2, so d = a + sqrt((Rw+r)^2 - b^2).
WallDef place_wall(const LoadingWall& lw, const Particles& balls, int index) {
    const double th = lw.angle_deg * kPi / 180.0;
    const Vec3 u(std::cos(th), std::sin(th), 0.0);
    WallDef w;
    w.name = "wall" + std::to_string(index) + "_" + to_string(lw.kind) + "_" +
             std::to_string(static_cast<int>(std::lround(lw.angle_deg)));
    w.normal = -u;
    w.velocity = -lw.speed * u;
    w.friction = lw.friction;
    double d = -std::numeric_limits<double>::infinity();
    for (int b = 0; b < balls.size(); ++b) {
        const Vec3 p(balls.x(0, b), balls.x(1, b), 0.0);
        const double a = p.dot(u), r = balls.radius[b];
        if (lw.kind == ContactKind::Plate) {
            d = std::max(d, a + r);
        } else {
            const double reach = lw.radius + r;
            const double b2 = (p - a * u).squaredNorm();
            if (b2 < reach * reach) d = std::max(d, a + std::sqrt(reach * reach - b2));
        }
    }
    if (lw.kind == ContactKind::Plate) {
        w.kind = WallKind::Plane;
        w.point = d * u;
        if (lw.width > 0) {  // a strip of the given width, unbounded along the grain's axis
            w.kind = WallKind::Rectangle;
            w.u_axis = Vec3(-u[1], u[0], 0.0);
            w.half_u = 0.5 * lw.width;
            w.half_v = std::numeric_limits<double>::infinity();
        }
    } else {
        w.kind = WallKind::Cylinder;
        w.radius = lw.radius;
        w.point = d * u;
    }
    return w;
}

std::vector<std::uint8_t> intact_flags(const Simulation& sim) {
    std::vector<std::uint8_t> f(sim.bonds.size());
    for (int b = 0; b < sim.bonds.size(); ++b) f[b] = sim.bonds.state[b] == BondState::Intact;
    return f;
}

Snapshot take_snapshot(const Simulation& sim, const char* label, int top) {
    Snapshot s;
    s.label = label;
    s.step = sim.step;
    s.time = sim.time;
    s.load = sim.walls[top].normal_force();
    s.travel = sim.walls[top].travel();
    s.x = sim.balls.x;
    s.intact = intact_flags(sim);
    s.wall_points.resize(3, sim.walls.size());
    for (std::size_t w = 0; w < sim.walls.size(); ++w) s.wall_points.col(w) = sim.walls[w].point();
    std::vector<Vec3> pts, forces;
    for (int c = 0; c < sim.wall_contacts.size(); ++c) {
        if (sim.wall_contacts.fn[c] == 0.0) continue;
        const int w = sim.wall_contacts.wall[c], b = sim.wall_contacts.ball[c];
        const WallProximity prox = wall_proximity(sim.walls[w], sim.balls.x.col(b));
        const double gap = prox.distance - sim.balls.radius[b];
        s.contact_wall.push_back(w);
        s.contact_ball.push_back(b);
        pts.push_back(sim.balls.x.col(b) - (sim.balls.radius[b] + 0.5 * gap) * prox.n);
        forces.push_back(sim.wall_contacts.fn[c] * prox.n + sim.wall_contacts.fs.col(c));
    }
    s.contact_point.resize(3, pts.size());
    s.contact_force.resize(3, pts.size());
    for (std::size_t k = 0; k < pts.size(); ++k) {
        s.contact_point.col(k) = pts[k];
        s.contact_force.col(k) = forces[k];
    }
    return s;
}

SeriesRow sample(const Simulation& sim, const std::vector<MeasureSphere>& spheres,
                 const History& h) {
    SeriesRow r;
    // The grain's motion is its largest piece's: the debris a knife edge throws off at ~10 m/s
    // would move the centroid of all the balls by millimetres while the grain stays put.
    const std::vector<double> piece = largest_piece_masses(sim.bonds.i, sim.bonds.j, intact_flags(sim), h.mass);
    const RigidMotion rm = rigid_motion(h.x0, sim.balls.x, Eigen::Map<const Eigen::VectorXd>(piece.data(), piece.size()));
    r.drift_x = rm.dx;
    r.drift_y = rm.dy;
    r.rotation = rm.rotation;
    r.step = sim.step;
    r.time = sim.time;
    for (const Wall& w : sim.walls) {
        r.travel.push_back(w.travel());
        r.force.push_back(w.normal_force());
        r.force_vector.push_back(w.force);
    }
    for (const BondBreakEvent& e : sim.events)
        (e.mode == BondState::BrokenTensile ? r.broken_tensile : r.broken_shear)++;
    r.kinetic_energy = sim.kinetic_energy();
    r.unbalanced_ratio = sim.unbalanced_force_ratio();
    for (const MeasureSphere& m : spheres) {
        const Eigen::Matrix3d s = sim.average_stress(m.centre, m.radius);
        r.stress.push_back({s(0, 0), s(1, 1), s(2, 2), 0.5 * (s(0, 1) + s(1, 0)),
                            0.5 * (s(1, 2) + s(2, 1)), 0.5 * (s(2, 0) + s(0, 2))});
    }
    return r;
}

}  // namespace

Packing grain_packing(const CaseSpec& c, const PackingProgress& progress) {
    // The raw packing (made here, or the ball list a case names, which `fragkit pack` and
    // `fragkit study` write raw), then the same three steps either way, so a case run from a
    // saved packing gives bitwise the history it gives when it packs for itself.
    Packing raw;
    if (c.packing_file.empty()) {
        raw = make_packing(c.packing, c.material.contact, progress);
    } else {
        const BallList list = read_ball_list(c.packing_file, c.packing_axes);
        raw.centres = list.centres;
        raw.radii = list.radii;
        raw.report.balls = static_cast<int>(raw.centres.size());
    }
    // 1. Neighbours together in memory.
    Packing p = raw;
    sort_spatially(p.centres, p.radii, 2 * raw.radii[0]);
    // 2. Centred on the z axis (the loading walls are placed about it); 3. rotated about z.
    Vec3 mean = Vec3::Zero();
    for (const Vec3& x : p.centres) mean += x;
    mean /= static_cast<double>(p.centres.size());
    const double th = c.rotation_deg * kPi / 180.0;
    const Eigen::Matrix3d rot = Eigen::AngleAxisd(th, Vec3::UnitZ()).toRotationMatrix();
    for (Vec3& x : p.centres) x = rot * (x - mean);
    return p;
}

namespace {

// The loop's own state between samples: with the simulation's, all a resumed run needs.
struct LoopState {
    double peak = 0, travel_at_peak = 0, next_snap = 0;
    std::uint64_t next_planned = 0;
    bool have_peak = false;
    double ubf_sum = 0, max_ubf = 0;
    std::int64_t ubf_n = 0;
    // The escape guard's record: the largest centroid drift while it watched, the drift at
    // the peak, and whether the load has dropped (after which the pieces of a split grain may
    // move apart and the guard no longer applies).
    double max_drift = 0, drift_at_peak = 0;
    bool dropped = false;
    // Past the peak the run waits for the pieces to come apart (kSeparatedShare): below the
    // stop load it goes on until they have, or for run.separation_travel more.
    bool separated = false, below_stop = false;
    double travel_at_separation = 0, travel_at_stop_load = 0;
    std::uint64_t events_checked = 0;  // break events already counted in the last check
    // History sizes at the checkpoint (the peak snapshot is kept apart until the end).
    std::uint64_t series = 0, events = 0, snapshots = 0;
    std::int64_t next_checkpoint = 0;
};

void save_snapshot(StateWriter& w, const Snapshot& s) {
    w.str(s.label);
    w.pod<std::int64_t>(s.step);
    w.pod(s.time), w.pod(s.load), w.pod(s.travel);
    w.mat(s.x), w.vec(s.intact), w.mat(s.wall_points);
    w.vec(s.contact_wall), w.vec(s.contact_ball), w.mat(s.contact_point), w.mat(s.contact_force);
}

Snapshot load_snapshot(StateReader& r) {
    Snapshot s;
    s.label = r.str();
    s.step = r.pod<std::int64_t>();
    s.time = r.pod<double>(), s.load = r.pod<double>(), s.travel = r.pod<double>();
    r.mat(s.x), r.vec(s.intact), r.mat(s.wall_points);
    r.vec(s.contact_wall), r.vec(s.contact_ball), r.mat(s.contact_point), r.mat(s.contact_force);
    return s;
}

void save_wall_def(StateWriter& w, const WallDef& d) {
    w.str(d.name);
    w.pod(d.kind);
    for (const Vec3* v : {&d.point, &d.normal, &d.u_axis, &d.velocity})
        for (int k = 0; k < 3; ++k) w.pod((*v)[k]);
    w.pod(d.half_u), w.pod(d.half_v), w.pod(d.radius), w.pod(d.friction);
}

WallDef load_wall_def(StateReader& r) {
    WallDef d;
    d.name = r.str();
    d.kind = r.pod<WallKind>();
    for (Vec3* v : {&d.point, &d.normal, &d.u_axis, &d.velocity})
        for (int k = 0; k < 3; ++k) (*v)[k] = r.pod<double>();
    d.half_u = r.pod<double>(), d.half_v = r.pod<double>(), d.radius = r.pod<double>();
    d.friction = r.pod<double>();
    return d;
}

SolverParams solver_params(const CaseSpec& c) {
    SolverParams sp;
    sp.damping = c.damping;
    sp.safety_factor = c.run.safety_factor;
    sp.dt = c.run.dt;
    return sp;
}

void write_checkpoint(const std::string& path, const CaseSpec& c, const PackingReport& packing,
                      const LoopState& loop, const Snapshot& peak, const Simulation& sim) {
    StateWriter w;
    w.str(c.text);
    w.pod(packing);
    w.pod(loop);
    if (loop.have_peak) save_snapshot(w, peak);
    w.pod<std::uint64_t>(sim.walls.size());
    for (const Wall& wall : sim.walls) save_wall_def(w, wall.def);
    sim.save_state(w);
    w.save(path);
}

std::string step_error(std::uint32_t status) {
    if (status & kStepNonFinite)
        return "non-finite state: the time step is too large for the stiffnesses or the initial "
               "overlaps are too large (lower run.safety_factor or run.dt)";
    if (status & kStepEnergyGrowth)
        return "unstable: the kinetic energy grew without bound (a ball's energy grew " +
               std::to_string(static_cast<int>(kEnergyGrowthFactor)) + "-fold on each of " +
               std::to_string(kEnergyGrowthSteps) +
               " steps in a row): the time step is above the stability limit (lower "
               "run.safety_factor or run.dt); if it persists, a parameter is far off (moduli, "
               "bond_radius_multiplier, density)";
    return "the requested run.dt exceeds the stability estimate (lower it or set it to 0 for "
           "the automatic step)";
}

// Where the loading loop starts from: a fresh specimen, or a checkpoint.
struct RunStart {
    std::unique_ptr<Simulation> sim;
    std::unique_ptr<HistoryWriter> writer;
    std::vector<WallRecord> records;
    LoopState loop;
    Snapshot peak_snapshot;
    PackingReport packing;
    std::uint32_t settle_status = kStepOk;  // a settling problem stops the run at its first sample
};

// mission.md's procedure: pack, bond, settle, place the walls, write the start snapshot.
RunStart start_fresh(const CaseSpec& c, const RunOptions& opt, long every,
                     const std::function<void(const char*)>& stage) {
    RunStart st;
    stage("packing");
    Packing packing = grain_packing(c);
    st.packing = packing.report;
    Particles balls = Particles::make(packing.centres, packing.radii, c.packing.density);

    stage("bonding and settling");
    // Bonds on every pair within the installation gap, with zero force; the vessel is gone
    // and contact histories start from zero (the study's reset), then the grain settles.
    Bonds bonds = install_bonds(balls, c.installation_gap);
    st.sim = std::make_unique<Simulation>(std::move(balls), std::move(bonds), std::vector<WallDef>{},
                                          c.material, solver_params(c));
    Simulation& sim = *st.sim;
    if (c.run.dt > 0 && c.run.dt > sim.critical_dt()) {
        char msg[256];
        std::snprintf(msg, sizeof msg,
                      ": key 'run.dt': %.4g s is above this specimen's stability estimate "
                      "%.4g s; lower it, or leave it 0 for %.2g x the estimate",
                      c.run.dt, sim.critical_dt(), c.run.safety_factor);
        throw InputError((c.run.dt_location.empty() ? c.path : c.run.dt_location) + msg);
    }
    st.settle_status = sim.advance(c.run.settle_steps);
    sim.balls.v.setZero();
    sim.balls.w.setZero();

    // Loading walls, touching the settled grain.
    for (std::size_t k = 0; k < c.walls.size(); ++k) {
        WallDef d = place_wall(c.walls[k], sim.balls, static_cast<int>(k));
        st.records.push_back(WallRecord{d.name, to_string(c.walls[k].kind), c.walls[k].angle_deg,
                                        d.normal, d.point, d.radius, d.velocity, d.friction,
                                        c.walls[k].width});
        sim.walls.push_back(Wall{d});
    }
    // Steps and times count on from bond installation, so any bond that broke while
    // settling keeps its event; loading starts at the "start" snapshot.
    sim.refresh();

    History h;
    h.case_name = c.name;
    h.case_text = c.text;
    h.sum_order = kSumOrder;
    h.seed = c.packing.seed;
    h.top_wall = c.top_wall();
    h.material = sim.material;
    h.installation_gap = c.installation_gap;
    h.damping = c.damping;
    h.walls = st.records;
    for (const MeasureSphere& m : c.measures) h.measures.push_back({m.name, m.centre, m.radius});
    h.radius = sim.balls.radius;
    h.mass = sim.balls.mass;
    h.x0 = sim.balls.x;
    h.bond_i = sim.bonds.i;
    h.bond_j = sim.bonds.j;
    st.writer = std::make_unique<HistoryWriter>(opt.history_path, std::move(h));
    st.writer->history().snapshots.push_back(take_snapshot(sim, "start", st.writer->history().top_wall));
    st.writer->flush();
    st.loop.next_snap = c.output.snapshot_spacing(c.run.max_travel);
    st.loop.next_checkpoint = sim.step + every;
    return st;
}

// The checkpoint's state, and the history cut back to what the checkpoint holds.
RunStart resume_from_checkpoint(const CaseSpec& c, const RunOptions& opt,
                                const std::function<void(const char*)>& stage) {
    RunStart st;
    stage("resuming from the checkpoint");
    StateReader r(opt.checkpoint_path);
    if (r.str() != c.text)
        throw InputError(c.path + ": the case file (or a base it names) changed since the run "
                                  "started; resume needs the very same case");
    st.packing = r.pod<PackingReport>();
    st.loop = r.pod<LoopState>();
    if (st.loop.have_peak) st.peak_snapshot = load_snapshot(r);
    std::vector<WallDef> defs(r.pod<std::uint64_t>());
    if (defs.size() > 1000) r.fail("an impossible wall count");
    for (WallDef& d : defs) d = load_wall_def(r);
    History h = read_history(opt.history_path);
    const LoopState& loop = st.loop;
    if (h.series.size() < loop.series || h.events.size() < loop.events ||
        h.snapshots.size() < loop.snapshots)
        throw CheckpointError(opt.checkpoint_path + ": the history " + opt.history_path +
                              " holds less than the checkpoint (it is not this run's)");
    // Rows after the checkpoint (a later flush, the end snapshot of an interrupted run) are
    // rewritten by the resumed steps exactly as the first run wrote them.
    h.series.resize(loop.series);
    h.events.resize(loop.events);
    h.snapshots.resize(loop.snapshots);
    std::vector<Vec3> centres;
    std::vector<double> radii;
    for (int b = 0; b < h.balls(); ++b) centres.push_back(h.x0.col(b)), radii.push_back(h.radius[b]);
    // The installed pairs, with zero forces: load_state then sets every array.
    Bonds bonds = make_bonds(h.bond_i, h.bond_j);
    st.sim = std::make_unique<Simulation>(Particles::make(centres, radii, c.packing.density),
                                          std::move(bonds), defs, c.material, solver_params(c));
    st.sim->load_state(r);
    if (!r.at_end()) r.fail("unread data at the end");
    st.records = h.walls;
    st.writer = std::make_unique<HistoryWriter>(opt.history_path, std::move(h));
    return st;
}

}  // namespace

RunSummary run_case(const CaseSpec& c, const RunOptions& opt) {
    const auto t0 = Clock::now();
    const std::function<void(const char*)> stage = [&](const char* s) {
        if (opt.on_stage) opt.on_stage(s);
    };
    RunSummary sum;
    sum.case_name = c.name;
    const long every = opt.checkpoint_path.empty() ? 0 : c.output.checkpoint_every;
    RunStart st = opt.resume ? resume_from_checkpoint(c, opt, stage) : start_fresh(c, opt, every, stage);
    std::unique_ptr<Simulation>& simp = st.sim;
    std::unique_ptr<HistoryWriter>& writer = st.writer;
    const std::vector<WallRecord>& records = st.records;
    LoopState& loop = st.loop;
    Snapshot& peak_snapshot = st.peak_snapshot;
    std::uint32_t& settle_status = st.settle_status;
    sum.packing = st.packing;
    sum.packing_settled = !c.packing_file.empty() || packing_settled(sum.packing, c.packing);
    Simulation& sim = *simp;
    History& hist = writer->history();
    sum.balls = sim.balls.size();
    sum.bonds = sim.bonds.size();
    const int top = hist.top_wall;

    stage("loading");
    std::vector<double> planned = c.output.snapshot_travels;
    std::sort(planned.begin(), planned.end());
    auto last_flush = Clock::now(), last_progress = Clock::now();
    double flush_seconds = 0;  // how long the last flush took
    // A flush writes the best peak so far too, so that a killed run still has one.
    auto flush = [&] {
        const auto started = Clock::now();
        writer->flush(loop.have_peak ? &peak_snapshot : nullptr);
        flush_seconds = since(started);
        last_flush = Clock::now();
    };
    sum.stop_reason = "max_travel";
    while (true) {
        if (opt.threads) {
            const int t = opt.threads();
            if (t > 0 && t != omp_get_max_threads()) omp_set_num_threads(t);
        }
        const std::uint32_t status =
            settle_status != kStepOk ? std::exchange(settle_status, kStepOk) : sim.advance(c.run.sample_every);
        SeriesRow row = sample(sim, c.measures, hist);
        const double load = row.force[top], travel = row.travel[top];
        const double drift = std::hypot(row.drift_x, row.drift_y);
        if (load > loop.peak) {
            loop.peak = load;
            loop.travel_at_peak = travel;
            loop.drift_at_peak = drift;
            peak_snapshot = take_snapshot(sim, "peak", top);
            loop.have_peak = true;
        }
        if (loop.peak > 0 && load > 0.05 * loop.peak) {  // the loading branch, for quasi-static evidence
            loop.ubf_sum += row.unbalanced_ratio;
            ++loop.ubf_n;
            loop.max_ubf = std::max(loop.max_ubf, row.unbalanced_ratio);
        }
        hist.series.push_back(std::move(row));
        while (loop.next_planned < planned.size() && travel >= planned[loop.next_planned]) {
            hist.snapshots.push_back(take_snapshot(sim, "interval", top));
            ++loop.next_planned;
        }
        if (loop.next_snap > 0 && travel >= loop.next_snap) {
            hist.snapshots.push_back(take_snapshot(sim, "interval", top));
            loop.next_snap += c.output.snapshot_spacing(c.run.max_travel);
        }
        // The guard watches until the load has fallen to half its peak: before that a grain
        // that moves as a whole is sliding out, not breaking (frictionless convex walls leave
        // it in unstable equilibrium sideways, mission.md).
        if (loop.peak >= c.run.min_peak_load && load < kLoadDropShare * loop.peak) loop.dropped = true;
        if (!loop.dropped) loop.max_drift = std::max(loop.max_drift, drift);
        const bool past_peak = loop.peak >= c.run.min_peak_load && load < loop.peak;
        if (past_peak && !loop.separated && sim.events.size() > loop.events_checked) {
            loop.events_checked = sim.events.size();
            if (second_piece_share(sim.bonds.i, sim.bonds.j, intact_flags(sim), sim.balls.mass) >=
                kSeparatedShare) {
                loop.separated = true;
                loop.travel_at_separation = travel;
                hist.snapshots.push_back(take_snapshot(sim, "separated", top));
            }
        }
        const bool below_stop = loop.peak >= c.run.min_peak_load && load < c.run.stop_load_fraction * loop.peak;
        if (below_stop && !loop.below_stop) {
            loop.below_stop = true;
            loop.travel_at_stop_load = travel;
        }
        const double drift_limit = c.run.escape_drift_fraction * c.packing.diameter;
        bool done = false;
        if (status != kStepOk) {
            sum.stop_reason = "error";
            sum.error = step_error(status);
            done = true;
        } else if (!loop.dropped && drift_limit > 0 && drift > drift_limit) {
            sum.stop_reason = "escaped";
            char msg[512];
            std::snprintf(msg, sizeof msg,
                          "%s: the grain escaped: its centroid moved %.2f mm in the loading plane "
                          "(over run.escape_drift_fraction = %.3g x the %.1f mm diameter) at "
                          "%.3f mm of travel, %.2f kN, with %zu bonds broken; the load is not "
                          "a strength. Give the walls friction ([[walls]] friction, default "
                          "material.friction) or support the grain symmetrically",
                          c.name.c_str(), drift * 1e3, c.run.escape_drift_fraction,
                          c.packing.diameter * 1e3, travel * 1e3, load / 1e3, sim.events.size());
            sum.message = msg;
            done = true;
        } else if (below_stop && (loop.separated || travel - loop.travel_at_stop_load >=
                                                          c.run.separation_travel)) {
            sum.stop_reason = "load_drop";
            done = true;
        } else if (travel >= c.run.max_travel) {
            done = true;
        } else if (opt.stop && opt.stop->load()) {
            sum.stop_reason = "interrupted";
            sum.interrupted = true;
            done = true;
        }
        if (opt.on_progress && (done || since(last_progress) >= 1.0)) {
            last_progress = Clock::now();
            RunProgress p;
            p.step = sim.step;
            p.travel = travel;
            p.load = load;
            p.peak_load = loop.peak;
            p.broken = static_cast<int>(sim.events.size());
            p.elapsed = since(t0);
            p.unbalanced = hist.series.back().unbalanced_ratio;
            p.fraction_done = std::clamp(travel / c.run.max_travel, 0.0, 1.0);
            if (loop.peak >= c.run.min_peak_load && load < loop.peak)  // past the peak: heading for the drop
                p.fraction_done = std::max(
                    p.fraction_done,
                    0.5 + 0.5 * (loop.peak - load) / ((1 - c.run.stop_load_fraction) * loop.peak));
            opt.on_progress(p);
        }
        hist.events.insert(hist.events.end(), sim.events.begin() + hist.events.size(),
                           sim.events.end());  // only the new ones
        if (done) break;
        if (every > 0 && sim.step >= loop.next_checkpoint) {
            // History first: the file on disk then always holds at least what the checkpoint
            // says it does, and resuming cuts it back to exactly that.
            while (loop.next_checkpoint <= sim.step) loop.next_checkpoint += every;
            loop.series = hist.series.size();
            loop.events = hist.events.size();
            loop.snapshots = hist.snapshots.size();
            flush();
            write_checkpoint(opt.checkpoint_path, c, sum.packing, loop, peak_snapshot, sim);
            if (opt.on_checkpoint) opt.on_checkpoint(sim.step);
        } else if (since(last_flush) >= flush_wait(opt.flush_every_seconds, flush_seconds)) {
            flush();
        }
    }
    if (loop.have_peak) hist.snapshots.push_back(peak_snapshot);
    hist.snapshots.push_back(take_snapshot(sim, "end", top));
    hist.stop_reason = sum.stop_reason;
    writer->flush();
    // A finished run needs no checkpoint; an interrupted one keeps it for --resume.
    if (every > 0 && !sum.interrupted) std::filesystem::remove(opt.checkpoint_path);

    sum.peak_load = loop.peak;
    sum.travel_at_peak = loop.travel_at_peak;
    for (const BondBreakEvent& e : sim.events)
        (e.mode == BondState::BrokenTensile ? sum.broken_tensile : sum.broken_shear)++;
    sum.steps = sim.step;
    sum.neighbour_rebuilds = sim.neighbour_rebuilds();
    sum.dt = sim.dt();
    sum.mean_unbalanced_loading = loop.ubf_n ? loop.ubf_sum / loop.ubf_n : 0;
    sum.max_unbalanced_loading = loop.max_ubf;
    sum.drift_at_peak = loop.drift_at_peak;
    sum.separated = loop.separated;
    sum.travel_at_separation = loop.travel_at_separation;
    sum.max_drift = loop.max_drift;
    if (!hist.series.empty())
        sum.final_drift = std::hypot(hist.series.back().drift_x, hist.series.back().drift_y);
    const int peak_row = hist.peak_row();
    for (std::size_t w = 0; w < sim.walls.size(); ++w) {
        WallSummary ws{records[w].name, records[w].kind, records[w].angle_deg, 0, 0};
        for (const SeriesRow& r : hist.series) ws.peak_force = std::max(ws.peak_force, r.force[w]);
        if (peak_row >= 0) ws.force_at_peak = hist.series[peak_row].force[w];
        sum.walls.push_back(ws);
    }
    sum.wall_seconds = since(t0);
    return sum;
}

}  // namespace fragkit
