#include "run.h"

#include <chrono>

#include "solver/neighbors.h"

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
    } else {
        w.kind = WallKind::Cylinder;
        w.radius = lw.radius;
        w.point = d * u;
    }
    return w;
}

Snapshot take_snapshot(const Simulation& sim, const char* label, int top) {
    Snapshot s;
    s.label = label;
    s.step = sim.step;
    s.time = sim.time;
    s.load = sim.walls[top].normal_force();
    s.travel = sim.walls[top].travel();
    s.x = sim.balls.x;
    s.intact.resize(sim.bonds.size());
    for (int b = 0; b < sim.bonds.size(); ++b)
        s.intact[b] = sim.bonds.state[b] == BondState::Intact;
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

SeriesRow sample(const Simulation& sim) {
    SeriesRow r;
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
    Packing p;
    p.report = raw.report;
    for (int k : spatial_order(raw.centres, 2 * raw.radii[0])) {
        p.centres.push_back(raw.centres[k]);
        p.radii.push_back(raw.radii[k]);
    }
    // 2. Centred on the z axis (the loading walls are placed about it); 3. rotated about z.
    Vec3 mean = Vec3::Zero();
    for (const Vec3& x : p.centres) mean += x;
    mean /= static_cast<double>(p.centres.size());
    const double th = c.rotation_deg * kPi / 180.0;
    const Eigen::Matrix3d rot = Eigen::AngleAxisd(th, Vec3::UnitZ()).toRotationMatrix();
    for (Vec3& x : p.centres) x = rot * (x - mean);
    return p;
}

RunSummary run_case(const CaseSpec& c, const RunOptions& opt) {
    const auto t0 = Clock::now();
    auto stage = [&](const char* s) {
        if (opt.on_stage) opt.on_stage(s);
    };
    RunSummary sum;
    sum.case_name = c.name;

    stage("packing");
    Packing packing = grain_packing(c);
    sum.packing = packing.report;
    Particles balls = Particles::make(packing.centres, packing.radii, c.packing.density);

    stage("bonding and settling");
    // Bonds on every pair within the installation gap, with zero force; the vessel is gone
    // and contact histories start from zero (the study's reset), then the grain settles.
    Bonds bonds = install_bonds(balls, c.installation_gap);
    SolverParams sp;
    sp.damping = c.damping;
    sp.safety_factor = c.run.safety_factor;
    sp.dt = c.run.dt;
    Simulation sim(std::move(balls), std::move(bonds), {}, c.material, sp);
    std::uint32_t status = sim.advance(c.run.settle_steps);
    sim.balls.v.setZero();
    sim.balls.w.setZero();
    sum.balls = sim.balls.size();
    sum.bonds = sim.bonds.size();

    // Loading walls, touching the settled grain.
    std::vector<WallRecord> records;
    for (std::size_t k = 0; k < c.walls.size(); ++k) {
        WallDef d = place_wall(c.walls[k], sim.balls, static_cast<int>(k));
        WallRecord r{d.name, to_string(c.walls[k].kind), c.walls[k].angle_deg, d.normal, d.point,
                     d.radius, d.velocity};
        records.push_back(r);
        sim.walls.push_back(Wall{d});
    }
    // Per-wall friction: each wall may set its own; the solver has one wall law, so a case
    // with mixed frictions uses the first wall's (all study cases use one value).
    sim.material.wall_contact.friction = c.walls.front().friction;
    // Steps and times count on from bond installation, so any bond that broke while settling
    // keeps its event; loading starts at the "start" snapshot.
    sim.refresh();

    History h;
    h.case_name = c.name;
    h.case_text = c.text;
    h.seed = c.packing.seed;
    h.top_wall = c.top_wall();
    h.material = sim.material;
    h.installation_gap = c.installation_gap;
    h.damping = c.damping;
    h.walls = records;
    h.radius = sim.balls.radius;
    h.mass = sim.balls.mass;
    h.x0 = sim.balls.x;
    h.bond_i = sim.bonds.i;
    h.bond_j = sim.bonds.j;
    HistoryWriter writer(opt.history_path, std::move(h));
    History& hist = writer.history();
    const int top = hist.top_wall;
    hist.snapshots.push_back(take_snapshot(sim, "start", top));
    writer.flush();

    stage("loading");
    double peak = 0, travel_at_peak = 0, next_snap = c.output.snapshot_every_travel;
    std::vector<double> planned = c.output.snapshot_travels;
    std::sort(planned.begin(), planned.end());
    std::size_t next_planned = 0;
    Snapshot peak_snapshot;
    bool have_peak = false;
    auto last_flush = Clock::now(), last_progress = Clock::now();
    double ubf_sum = 0;
    long ubf_n = 0;
    sum.stop_reason = "max_travel";
    while (true) {
        status = sim.advance(c.run.sample_every);
        SeriesRow row = sample(sim);
        const double load = row.force[top], travel = row.travel[top];
        if (load > peak) {
            peak = load;
            travel_at_peak = travel;
            peak_snapshot = take_snapshot(sim, "peak", top);
            have_peak = true;
        }
        if (peak > 0 && load > 0.05 * peak) {  // the loading branch, for quasi-static evidence
            ubf_sum += row.unbalanced_ratio;
            ++ubf_n;
            sum.max_unbalanced_loading = std::max(sum.max_unbalanced_loading, row.unbalanced_ratio);
        }
        hist.series.push_back(std::move(row));
        while (next_planned < planned.size() && travel >= planned[next_planned]) {
            hist.snapshots.push_back(take_snapshot(sim, "interval", top));
            ++next_planned;
        }
        if (next_snap > 0 && travel >= next_snap) {
            hist.snapshots.push_back(take_snapshot(sim, "interval", top));
            next_snap += c.output.snapshot_every_travel;
        }
        bool done = false;
        if (status != kStepOk) {
            sum.stop_reason = "error";
            sum.error = (status & kStepNonFinite)
                            ? "non-finite state: the time step is too large for the stiffnesses "
                              "or the initial overlaps are too large (lower run.safety_factor "
                              "or run.dt)"
                            : "the requested run.dt exceeds the stability estimate (lower it or "
                              "set it to 0 for the automatic step)";
            done = true;
        } else if (peak >= c.run.min_peak_load && load < c.run.stop_load_fraction * peak) {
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
            p.peak_load = peak;
            p.broken = static_cast<int>(sim.events.size());
            p.elapsed = since(t0);
            p.unbalanced = hist.series.back().unbalanced_ratio;
            p.fraction_done = std::clamp(travel / c.run.max_travel, 0.0, 1.0);
            if (peak >= c.run.min_peak_load && load < peak)  // past the peak: heading for the drop
                p.fraction_done = std::max(
                    p.fraction_done, 0.5 + 0.5 * (peak - load) / ((1 - c.run.stop_load_fraction) * peak));
            opt.on_progress(p);
        }
        hist.events.insert(hist.events.end(), sim.events.begin() + hist.events.size(),
                           sim.events.end());  // only the new ones
        if (done) break;
        if (since(last_flush) >= opt.flush_every_seconds) {
            if (have_peak) {
                // Keep the best peak so far in the file, so a killed run still has one.
                hist.snapshots.push_back(peak_snapshot);
                writer.flush();
                hist.snapshots.pop_back();
            } else {
                writer.flush();
            }
            last_flush = Clock::now();
        }
    }
    if (have_peak) hist.snapshots.push_back(peak_snapshot);
    hist.snapshots.push_back(take_snapshot(sim, "end", top));
    writer.flush();

    sum.peak_load = peak;
    sum.travel_at_peak = travel_at_peak;
    for (const BondBreakEvent& e : sim.events)
        (e.mode == BondState::BrokenTensile ? sum.broken_tensile : sum.broken_shear)++;
    sum.steps = sim.step;
    sum.dt = sim.dt();
    sum.mean_unbalanced_loading = ubf_n ? ubf_sum / ubf_n : 0;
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
