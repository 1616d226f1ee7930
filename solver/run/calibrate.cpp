#include "calibrate.h"

#include <cmath>
#include <cstdio>
#include <filesystem>

namespace fragkit {
namespace {

CalibrationStep run_once(const CaseSpec& c, int iteration, const std::string& work_dir) {
    RunOptions opt;
    char name[32];
    std::snprintf(name, sizeof name, "iter%02d.h5", iteration);
    opt.history_path = (std::filesystem::path(work_dir) / name).string();
    const RunSummary s = run_case(c, opt);
    CalibrationStep step;
    step.iteration = iteration;
    step.radius_multiplier = c.material.bond.radius_multiplier;
    step.modulus = c.material.bond.effective_modulus;
    step.tensile_strength = c.material.bond.tensile_strength;
    step.peak_load = s.peak_load;
    step.travel_at_peak = s.travel_at_peak;
    step.wall_seconds = s.wall_seconds;
    return step;
}

}  // namespace

CalibrationResult calibrate(const CaseSpec& c0, const CalibrationTarget& t,
                            const std::string& mode, const std::string& work_dir,
                            const std::function<void(const CalibrationStep&)>& on_step) {
    std::filesystem::create_directories(work_dir);
    CalibrationResult r;
    r.mode = mode;
    CaseSpec c = c0;
    auto record = [&](const CalibrationStep& s) {
        r.steps.push_back(s);
        if (on_step) on_step(s);
    };
    auto close = [&](const CalibrationStep& s) {
        return std::abs(s.peak_load - t.peak_load) <= t.tolerance * t.peak_load;
    };
    if (mode == "radius") {
        // Bond strength and stiffness grow as lambda^2 (A = pi (lambda R)^2), so the peak is
        // close to a power of lambda: secant steps on ln(peak) against ln(lambda), starting
        // from the lambda^2 guess.
        double lam = c.material.bond.radius_multiplier;
        CalibrationStep prev = run_once(c, 0, work_dir);
        record(prev);
        if (close(prev)) { r.converged = true; r.calibrated = c; return r; }
        double next = lam * std::sqrt(t.peak_load / prev.peak_load);
        for (int it = 1; it < t.max_iterations; ++it) {
            c.material.bond.radius_multiplier = next;
            const CalibrationStep cur = run_once(c, it, work_dir);
            record(cur);
            if (close(cur)) { r.converged = true; break; }
            const double slope = (std::log(cur.peak_load) - std::log(prev.peak_load)) /
                                 (std::log(cur.radius_multiplier) - std::log(prev.radius_multiplier));
            const double exponent = std::isfinite(slope) && slope > 0.5 ? slope : 2.0;
            next = cur.radius_multiplier * std::pow(t.peak_load / cur.peak_load, 1.0 / exponent);
            prev = cur;
        }
    } else if (mode == "moduli") {
        // Fixed-point iteration: the secant slope P/u scales with the moduli (kept equal for
        // particles, walls and bonds), the peak with the tensile strength (cohesion kept at the
        // same multiple of it, so both modes of failure stay possible).
        const double target_slope = t.peak_load / t.travel_at_peak;
        const double cohesion_ratio = c.material.bond.cohesion / c.material.bond.tensile_strength;
        for (int it = 0; it < t.max_iterations; ++it) {
            const CalibrationStep cur = run_once(c, it, work_dir);
            record(cur);
            const double slope = cur.peak_load / cur.travel_at_peak;
            if (close(cur) && std::abs(slope - target_slope) <= t.tolerance * target_slope) {
                r.converged = true;
                break;
            }
            const double e = c.material.bond.effective_modulus * target_slope / slope;
            c.material.bond.effective_modulus = e;
            c.material.contact.effective_modulus = e;
            c.material.wall_contact.effective_modulus = e;
            c.material.bond.tensile_strength *= t.peak_load / cur.peak_load;
            c.material.bond.cohesion = cohesion_ratio * c.material.bond.tensile_strength;
        }
    } else {
        throw InputError("calibration mode must be radius or moduli, got '" + mode + "'");
    }
    r.calibrated = c;
    return r;
}

std::string calibrated_case_text(const CalibrationResult& r, const std::string& original_path,
                                 const std::string& out_path) {
    namespace fs = std::filesystem;
    const fs::path rel = fs::relative(fs::absolute(original_path), fs::absolute(out_path).parent_path());
    const Material& m = r.calibrated.material;
    char buf[1024];
    std::string s = "# Written by fragkit calibrate (mode " + r.mode + ", " +
                    (r.converged ? "converged" : "NOT converged") + ") from " + original_path + "\n";
    for (const CalibrationStep& st : r.steps) {
        std::snprintf(buf, sizeof buf,
                      "#   iteration %d: lambda %.5f, E %.5g Pa, sigma_c %.5g Pa -> peak %.1f N at "
                      "%.4f mm\n",
                      st.iteration, st.radius_multiplier, st.modulus, st.tensile_strength,
                      st.peak_load, st.travel_at_peak * 1e3);
        s += buf;
    }
    s += "base = \"" + rel.string() + "\"\nname = \"" + r.calibrated.name + "\"\n\n[material]\n";
    if (r.mode == "radius") {
        std::snprintf(buf, sizeof buf, "bond_radius_multiplier = %.6g\n", m.bond.radius_multiplier);
        s += buf;
    } else {
        std::snprintf(buf, sizeof buf,
                      "contact_modulus = %.6g\nbond_modulus = %.6g\nwall_modulus = %.6g\n"
                      "bond_tensile_strength = %.6g\nbond_cohesion = %.6g\n",
                      m.contact.effective_modulus, m.bond.effective_modulus,
                      m.wall_contact.effective_modulus, m.bond.tensile_strength, m.bond.cohesion);
        s += buf;
    }
    return s;
}

}  // namespace fragkit
