// Failure criteria for a grain, in the forms and sign conventions of shared/docs/criteria.md
// (section numbers below refer to it). Each carries its verification status from that page.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "analysis/instant.h"

namespace fragkit {

// ---- pure formulas ---------------------------------------------------------------------

/// 1.1 (CONFIRMED): indirect tensile strength 2P / (pi D T) [Pa].
double brazilian_stress(double load, double diameter, double length);
/// 1.3 (DERIVED): Hondros factor k_H = (sin 2a - a) / a for a contact half-angle a [rad].
double hondros_factor(double half_angle);
/// Below this half-angle hondros_factor uses its series 1 - 4a^2/3 (the next term, 4a^4/15,
/// is under 3e-17 there), which is exact at a = 0 where the closed form divides by zero.
inline constexpr double kHondrosSeriesBelow = 1e-4;
/// 1.4 (UNCONFIRMED): Wang et al. (2004) flattened-disc factor, as commonly quoted.
double wang_factor(double half_angle);

/// 0.4: compression-positive average stress -(1/V) sum x^c (x) f^c, symmetrised. Points are
/// measured from the grain centroid; forces act on the grain [Pa].
Eigen::Matrix3d average_stress(const std::vector<Vec3>& points, const std::vector<Vec3>& forces,
                               const Vec3& centroid, double volume);

struct TsounguiResult {
    double s1 = 0, s2 = 0;    ///< in-plane principal stresses, compression +, s1 >= s2 [Pa]
    Vec3 s1_direction{0, 1, 0};
    double f1 = 0, f2 = 0;    ///< equivalent diametral forces (pi R T / 2) s_k [N]
    double sigma_t = 0;       ///< (F1 - 3 F2) / (pi R T), tension + [Pa]
};
/// 2.3 (DERIVED): Tsoungui et al. (1999), mode I, from the in-plane (x, y) block.
TsounguiResult tsoungui(const Eigen::Matrix3d& s, double radius, double length);

struct SukumaranResult {
    double f_d = 1, f_cn = 1, f_w = 1;
    double f_crit = 0;  ///< d sigma_c f_w f_D f_CN, per unit thickness [N/m]
};
/// 4.2 (UNCONFIRMED form): D_over_d = infinity for a plate; exponent_sign = +1 as written.
SukumaranResult sukumaran(double d, double sigma_c, double d_over_d, int coordination,
                          double f_w = 1.0, int exponent_sign = +1);

struct WeibullFit {
    double modulus = 0;       ///< m [-]
    double sigma0 = 0;        ///< 37% survival stress [Pa]
    std::string estimator;    ///< "median rank (Benard)" or "mean rank"
    std::vector<double> stress, survival;  ///< sorted data and their rank survival
};
/// 5.3: least-squares fit of ln ln(1/Ps) against ln sigma.
WeibullFit weibull_fit(std::vector<double> stresses, bool median_rank = true);

/// 6.1 Jaeger's F / d^2 and 6.2 Hiramatsu & Oka's 2.8 F / (pi d^2) [Pa].
double characteristic_stress(double force, double d);
double hiramatsu_oka(double force, double d);

// ---- evaluation on a run ---------------------------------------------------------------

struct WallAtPeak {
    std::string name, kind;
    double angle_deg = 0;
    Vec3 force{0, 0, 0};     ///< resultant on the grain [N]
    double normal_force = 0; ///< compression + [N]
    /// Contact half-angle alpha_k [rad]: asin(w / D), w/2 the largest distance of one of the
    /// wall's contacts from its load line (through the wall's point at the peak, along its
    /// normal), in the wall's own frame, so a grain that has moved does not bias it (1.3).
    double half_angle = 0;
    int contacts = 0;
};

/// How the run ended, which decides whether a criterion can be scored against it: only a
/// grain that broke (its load dropped after the peak) has a failure load to compare with.
struct RunOutcome {
    std::string stop_reason;  ///< the history's; for format 2 files inferred from the series
    bool inferred = false;    ///< stop_reason was inferred (a format 2 file)
    /// The grain failed: the run stopped on its load drop, or reached its travel cap after the
    /// load had fallen below half the peak.
    bool broke = false;
    int main_fragments = 0;   ///< at the end, >= 5% of the mass each
    /// The grain centroid's largest drift before the load first fell below kLoadDropShare of
    /// its peak so far: what the escape guard watched [m] (0 in format 2 files).
    double max_drift = 0;
    std::string text;         ///< one line for a reader
};
RunOutcome run_outcome(const History& h);

struct CriterionRow {
    std::string criterion, status;  ///< status: CONFIRMED | DERIVED | UNCONFIRMED | not evaluated
    double value = 0;               ///< its stress (or force) at the observed peak
    std::string value_unit;
    std::optional<double> predicted_load;  ///< failure load it predicts [N], if any
    std::string predicted_mode;
    /// agrees | disagrees (a prediction set against the run's outcome), reference (the row
    /// that supplied sigma_c: it equals the observation by construction), not scored (the grain
    /// did not break), n/a (no prediction)
    std::string verdict;
    std::string basis;  ///< the strength it used and where from, for rows with a prediction
    std::string note;
};

struct CriteriaReport {
    double peak_load = 0;       ///< top-wall normal force at the peak [N]
    long peak_step = 0;
    double radius = 0, length = 0, diameter = 0;
    int coordination = 0;       ///< walls carrying > 1% of the largest wall force
    std::vector<WallAtPeak> walls;
    TsounguiResult tsoungui;
    double grain_strength = 0;  ///< sigma_c used [Pa]
    std::string grain_strength_source;
    bool strength_from_this_run = false;  ///< sigma_c is this run's own 2P/(pi D T)
    RunOutcome outcome;
    std::string observed_mode;  ///< mode I (tensile) or mode II (shear) by broken bonds to peak
    double tensile_share = 0;
    std::vector<CriterionRow> rows;
};

struct CriteriaParams {
    /// The grain's diametral strength sigma_c [Pa]; 0 = from this run if it is diametral,
    /// else the laboratory target 8.4 kN on the study's grain.
    double grain_strength = 0;
    std::string strength_source = "given";  ///< where a given grain_strength came from
    double agree_within = 0.25;  ///< a predicted load within this fraction of the peak agrees
    int sukumaran_sign = +1;
};

CriteriaReport evaluate_criteria(const History& h, const CriteriaParams& p = {});

}  // namespace fragkit
