#include "criteria.h"

#include "analysis/fragments.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace fragkit {

double brazilian_stress(double load, double diameter, double length) {
    return 2.0 * load / (kPi * diameter * length);
}

double hondros_factor(double a) {
    // sin 2a = 2a - (2a)^3/6 + (2a)^5/120 - ..., so (sin 2a - a)/a = 1 - 4a^2/3 + 4a^4/15 - ...
    if (a < kHondrosSeriesBelow) return 1.0 - 4.0 * a * a / 3.0;
    return (std::sin(2 * a) - a) / a;
}

double wang_factor(double a) {
    if (a < 1e-8) return 1.0;
    const double c = std::cos(a), s = std::sin(a);
    const double num = 2 * c * c * c + c + s / a;
    return num * num / (8 * (c + s / a)) * a / s;
}

Eigen::Matrix3d average_stress(const std::vector<Vec3>& points, const std::vector<Vec3>& forces,
                               const Vec3& centroid, double volume) {
    Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
    for (std::size_t k = 0; k < points.size(); ++k)
        s -= (points[k] - centroid) * forces[k].transpose();
    s /= volume;
    return 0.5 * (s + s.transpose());
}

TsounguiResult tsoungui(const Eigen::Matrix3d& s, double radius, double length) {
    TsounguiResult t;
    const Eigen::Matrix2d plane = s.topLeftCorner<2, 2>();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(plane);
    t.s1 = eig.eigenvalues()[1];
    t.s2 = eig.eigenvalues()[0];
    t.s1_direction = Vec3(eig.eigenvectors()(0, 1), eig.eigenvectors()(1, 1), 0);
    const double prt = kPi * radius * length;
    // One diametral pair F gives s = 2F/(pi R T), hence F_k = (pi R T / 2) s_k (2.3).
    t.f1 = 0.5 * prt * t.s1;
    t.f2 = 0.5 * prt * t.s2;
    t.sigma_t = (t.f1 - 3 * t.f2) / prt;
    return t;
}

SukumaranResult sukumaran(double d, double sigma_c, double d_over_d, int c, double f_w,
                          int sign) {
    SukumaranResult r;
    r.f_w = f_w;
    r.f_d = std::isinf(d_over_d) ? 1.0 : d_over_d / (d_over_d + 1.0);
    if (c <= 1) {
        r.f_cn = 0;
    } else if (c == 2 || c == 3) {
        r.f_cn = c - 1.0;  // the exponent vanishes at C = 2 and 3 for any D/d (4.3)
    } else if (std::isinf(d_over_d)) {
        r.f_cn = sign > 0 ? std::numeric_limits<double>::infinity() : 0.0;
    } else {
        r.f_cn = (c - 1.0) * std::exp(sign * d_over_d * (c - 2.0) * (c - 3.0) / (4.0 * c));
    }
    r.f_crit = d * sigma_c * r.f_w * r.f_d * r.f_cn;
    return r;
}

WeibullFit weibull_fit(std::vector<double> stresses, bool median_rank) {
    WeibullFit w;
    w.estimator = median_rank ? "median rank (Benard)" : "mean rank";
    std::sort(stresses.begin(), stresses.end());
    const int n = static_cast<int>(stresses.size());
    if (n < 2) return w;
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (int i = 1; i <= n; ++i) {
        const double ps = median_rank ? 1.0 - (i - 0.3) / (n + 0.4) : 1.0 - double(i) / (n + 1);
        const double xv = std::log(stresses[i - 1]), yv = std::log(std::log(1.0 / ps));
        w.stress.push_back(stresses[i - 1]);
        w.survival.push_back(ps);
        sx += xv;
        sy += yv;
        sxx += xv * xv;
        sxy += xv * yv;
    }
    const double a = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    const double b = (sy - a * sx) / n;
    w.modulus = a;
    w.sigma0 = std::exp(-b / a);
    return w;
}

double characteristic_stress(double force, double d) { return force / (d * d); }
double hiramatsu_oka(double force, double d) { return 2.8 * force / (kPi * d * d); }

RunOutcome run_outcome(const History& h) {
    RunOutcome o;
    o.stop_reason = h.stop_reason;
    bool dropped = false;
    double running_peak = 0;
    for (const SeriesRow& row : h.series) {  // the drift the escape guard watched
        running_peak = std::max(running_peak, row.force[h.top_wall]);
        if (row.force[h.top_wall] < kLoadDropShare * running_peak) break;
        o.max_drift = std::max(o.max_drift, std::hypot(row.drift_x, row.drift_y));
    }
    if (!h.series.empty()) {
        const int pr = h.peak_row();
        const double peak = h.series[pr].force[h.top_wall];
        for (std::size_t k = pr; k < h.series.size(); ++k)
            dropped = dropped || h.series[k].force[h.top_wall] < kLoadDropShare * peak;
        if (o.stop_reason.empty()) {
            // Format 2 recorded no stop reason: a last load under half the peak is a drop
            // (every stop_load_fraction the shipped cases used is at most 0.5), else the cap.
            o.stop_reason = h.series.back().force[h.top_wall] < kLoadDropShare * peak
                                ? "load_drop"
                                : "max_travel";
            o.inferred = true;
        }
    }
    // A run that reached its travel cap after such a drop broke as well: its pieces still
    // carried some load.
    o.broke = o.stop_reason == "load_drop" || (o.stop_reason == "max_travel" && dropped);
    if (h.snapshot("end"))
        o.main_fragments = fragments(h, resolve_instant(h, "end"), FragmentParams{0.05, false}).main_fragments;
    const std::string frags = std::to_string(o.main_fragments) + " main fragment" +
                              (o.main_fragments == 1 ? "" : "s") + " at the end";
    if (o.stop_reason == "load_drop") o.text = "broke: the load dropped after the peak; " + frags;
    else if (o.broke) o.text = "broke: the load fell below half its peak before the travel cap; " + frags;
    else if (o.stop_reason == "escaped") o.text = "did not break: the grain escaped from between the walls";
    else if (o.stop_reason == "max_travel") o.text = "did not break: the travel cap came before any load drop; " + frags;
    else o.text = "did not break: the run stopped (" + o.stop_reason + ") before any load drop";
    if (o.inferred) o.text += " (inferred from the load series: this history records no stop reason)";
    return o;
}

CriteriaReport evaluate_criteria(const History& h, const CriteriaParams& p) {
    CriteriaReport r;
    if (!h.from_run())
        throw HistoryError(h.path + ": this history is a " + h.source +
                           ": it has no wall forces, and the criteria need the contact forces at "
                           "the peak (docs/interop.md)");
    const Snapshot* peak = h.snapshot("peak");
    if (!peak) throw HistoryError(h.path + ": no peak snapshot: the criteria need the contact "
                                           "forces at the peak (was the run killed?)");
    if (h.walls.empty())
        throw HistoryError(h.path + ": no walls in the history: the criteria need wall forces");
    r.peak_load = peak->load;
    r.peak_step = peak->step;
    // Grain geometry from the specimen at installation (0.3): R from the bounding cylinder.
    const GrainExtent g = grain_extent(h);
    r.radius = g.radius;
    r.length = g.z_hi - g.z_lo;
    r.diameter = 2 * r.radius;
    const Vec3 centroid = peak->x.rowwise().mean();  // unweighted: the balls are equal (0.3)

    // Per wall: resultant, normal force and the contact half-angle alpha_k (1.3): the largest
    // distance of a load-carrying contact from the wall's load line is w/2, alpha = asin(w / D).
    std::vector<Vec3> points, forces;
    r.outcome = run_outcome(h);
    for (std::size_t w = 0; w < h.walls.size(); ++w) {
        WallAtPeak wp;
        wp.name = h.walls[w].name;
        wp.kind = h.walls[w].kind;
        wp.angle_deg = h.walls[w].angle_deg;
        const Vec3 inward = h.walls[w].normal;  // from the wall toward the grain
        const Vec3 tangent(-inward.y(), inward.x(), 0);
        // The load line passes through the wall's point at the peak (a plate's centre line, a
        // cylinder's axis) along its normal.
        const Vec3 line_point = peak->wall_points.col(static_cast<Eigen::Index>(w));
        double half = 0;
        for (std::size_t k = 0; k < peak->contact_ball.size(); ++k) {
            if (peak->contact_wall[k] != static_cast<int>(w)) continue;
            const Vec3 f = peak->contact_force.col(k);
            wp.force += f;
            ++wp.contacts;
            points.push_back(peak->contact_point.col(k));
            forces.push_back(f);
            half = std::max(half, std::abs((peak->contact_point.col(k) - line_point).dot(tangent)));
        }
        wp.normal_force = wp.force.dot(inward);
        wp.half_angle = std::asin(std::min(1.0, 2 * half / r.diameter));
        r.walls.push_back(wp);
    }
    double fmax = 0;
    for (const WallAtPeak& w : r.walls) fmax = std::max(fmax, w.normal_force);
    for (const WallAtPeak& w : r.walls) r.coordination += w.normal_force > 0.01 * fmax;

    const double volume = kPi * r.radius * r.radius * r.length;
    r.tsoungui = tsoungui(average_stress(points, forces, centroid, volume), r.radius, r.length);

    // Observed mode: the broken bonds up to the peak.
    int tens = 0, total = 0;
    for (const BondBreakEvent& e : h.events) {
        if (e.step > peak->step) continue;
        ++total;
        tens += e.mode == BondState::BrokenTensile;
    }
    r.tensile_share = total ? double(tens) / total : 0;
    r.observed_mode = total == 0 ? "none" : (r.tensile_share >= 0.5 ? "mode I (tensile)" : "mode II (shear)");

    const double prt = kPi * r.radius * r.length;
    const double brazil = brazilian_stress(r.peak_load, r.diameter, r.length);
    if (p.grain_strength > 0) {
        r.grain_strength = p.grain_strength;
        r.grain_strength_source = p.strength_source;
    } else if (r.coordination == 2 && r.outcome.broke) {
        r.grain_strength = brazil;
        r.grain_strength_source = "this run (diametral): 2P/(pi D T) at its peak";
        r.strength_from_this_run = true;
    } else {
        r.grain_strength = brazilian_stress(8400.0, 0.06, 0.06);
        r.grain_strength_source = "laboratory Brazilian target, 8.4 kN on the 60 x 60 mm grain";
    }
    const double sc = r.grain_strength;
    char basis[256];
    std::snprintf(basis, sizeof basis, "sigma_c = %.4g MPa (%s)", sc / 1e6, r.grain_strength_source.c_str());
    // A predicted failure load is set against what happened: scored only where the grain broke.
    auto score = [&](CriterionRow& row) {
        row.basis = basis;
        if (r.strength_from_this_run) {
            // Every prediction here scales this run's own peak stress: none is a test of it.
            row.verdict = "not scored";
            row.note += (row.note.empty() ? "" : "; ") +
                        std::string("sigma_c is this run's own strength: no independent test");
            return;
        }
        if (!r.outcome.broke) {
            row.verdict = "not scored";
            row.note += (row.note.empty() ? "" : "; ") + std::string("the grain did not break (") +
                        r.outcome.stop_reason + "): no failure load to compare with";
            return;
        }
        row.verdict = std::abs(*row.predicted_load - r.peak_load) <= p.agree_within * r.peak_load
                          ? "agrees" : "disagrees";
    };
    const int top = h.top_wall;
    {
        CriterionRow row{"Brazilian 2P/(pi D T)", "CONFIRMED", brazil, "Pa", {}, "mode I", "n/a",
                         "", "indirect tensile strength of the grain at the observed peak"};
        if (r.strength_from_this_run) {
            // sigma_c is this very number: a prediction from it equals the peak by construction.
            row.verdict = "reference";
            row.note = "sigma_c for the other rows comes from this row: no verdict";
        } else if (r.coordination == 2) {
            row.predicted_load = sc * prt;
            score(row);
        }
        r.rows.push_back(row);
        const double kh = hondros_factor(r.walls[top].half_angle);
        CriterionRow hond{"Brazilian with Hondros k_H", "DERIVED", kh * brazil, "Pa", {}, "mode I", "n/a",
                          "", "k_H = " + std::to_string(kh) + " at alpha = " +
                              std::to_string(r.walls[top].half_angle * 180 / kPi) + " deg"};
        r.rows.push_back(hond);
    }
    {
        const TsounguiResult& t = r.tsoungui;
        CriterionRow row{"Tsoungui et al. (1999) mode I", "DERIVED", t.sigma_t, "Pa", {}, "mode I", "", "", ""};
        if (t.sigma_t > 0) {
            // sigma_t is linear in the load for a fixed force pattern.
            row.predicted_load = r.peak_load * sc / t.sigma_t;
            row.note = "sigma_t / sigma_c = " + std::to_string(t.sigma_t / sc);
            score(row);
        } else {
            // No failure predicted: right if the grain held, wrong if it broke.
            row.predicted_mode = "no failure";
            row.basis = basis;
            row.note = "sigma_t <= 0: the criterion predicts no mode I failure for this force pattern";
            if (r.outcome.broke) {
                row.verdict = "disagrees";
                row.note += "; the grain broke (" + r.outcome.text + ")";
            } else {
                row.verdict = "not scored";
                row.note += "; the grain did not break (" + r.outcome.stop_reason +
                            "), but not because of its strength";
            }
        }
        r.rows.push_back(row);
    }
    r.rows.push_back({"Ben-Nun & Einav (2010) mode II", "not evaluated", 0, "", {}, "mode II", "n/a",
                      "", "formula not yet verified (criteria.md 3.2)"});
    {
        const WallAtPeak& tw = r.walls[top];
        const WallRecord& rec = h.walls[top];
        const double d_over_d = rec.kind == "plate" ? std::numeric_limits<double>::infinity()
                                                    : rec.radius / r.diameter;
        const double f_w = 1.0;  // the grain is its own reference size (d = d0)
        // sigma_c here is F_c / (d T) from a diametral wall test (4.3): F_c = sigma_c pi R T.
        const double sigma_char = sc * prt / (r.diameter * r.length);
        const SukumaranResult s = sukumaran(r.diameter, sigma_char, d_over_d, r.coordination, f_w,
                                            p.sukumaran_sign);
        CriterionRow row{"Sukumaran et al. F_crit", "UNCONFIRMED", s.f_crit * r.length, "N", {}, "", "",
                         "", "unverified form; f_D = " + std::to_string(s.f_d) +
                             ", f_CN = " + std::to_string(s.f_cn) + ", C = " +
                             std::to_string(r.coordination) + ", wall " + tw.kind};
        if (std::isfinite(s.f_crit) && s.f_crit > 0) {
            row.predicted_load = s.f_crit * r.length;
            score(row);
        } else {
            row.predicted_mode = "no finite crushing force";
            row.verdict = "n/a";
        }
        r.rows.push_back(row);
    }
    r.rows.push_back({"Jaeger F/d^2", "CONFIRMED", characteristic_stress(r.peak_load, r.diameter),
                      "Pa", {}, "", "n/a", "", "characteristic stress (for Weibull statistics)"});
    r.rows.push_back({"Hiramatsu & Oka 2.8F/(pi d^2)", "UNCONFIRMED",
                      hiramatsu_oka(r.peak_load, r.diameter), "Pa", {}, "", "n/a", "",
                      "for point loads on spheres; a comparison number only"});
    return r;
}

}  // namespace fragkit
