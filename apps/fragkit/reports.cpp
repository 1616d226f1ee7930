#include "reports.h"

namespace fragkit::reports {
namespace {

using nlohmann::json;

json vec(const Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }

json trace_json(const Trace& t) {
    json path = json::array();
    for (const TracePoint& p : t.path) path.push_back({p.x, p.y});
    auto contact = [](int c) { return c < 0 ? json() : json(c); };
    return {{"kind", t.kind},
            {"from_contact", t.from},
            {"to_contact", t.to < 0 ? json() : json(t.to)},
            {"coverage", t.coverage},
            {"slices", t.slices},
            {"cracked_slices", t.cracked},
            {"start_m", {t.start.x, t.start.y}},
            {"end_m", {t.end.x, t.end.y}},
            {"length_m", t.length},
            {"mean_offset_m", t.mean_offset},
            {"max_offset_m", t.max_offset},
            {"starts_at_contact", contact(t.starts_at)},
            {"ends_at_contact", contact(t.ends_at)},
            {"broken_share", t.broken_share},
            {"opening", t.opening},
            {"longest_gap_m", t.gap},
            {"path_m", path}};
}

}  // namespace

using nlohmann::json;

json fragments_json(const FragmentReport& r) {
    json frags = json::array();
    for (const Fragment& f : r.fragments)
        frags.push_back({{"id", f.id},
                         {"balls", f.balls},
                         {"mass_kg", f.mass},
                         {"mass_fraction", f.mass_fraction},
                         {"centroid_m", vec(f.centroid)},
                         {"equivalent_diameter_m", f.equivalent_diameter},
                         {"hull_volume_m3", f.hull_volume},
                         {"hull_area_m2", f.hull_area},
                         {"principal_extents_m", vec(f.extents)}});
    json passing = json::array();
    for (const auto& [d, frac] : r.passing) passing.push_back({d, frac});
    return {{"instant", r.instant},
            {"time_s", r.time},
            {"fragments_total", r.fragments.size()},
            {"main_fraction", r.main_fraction},
            {"main_fragments", r.main_fragments},
            {"count_at_1pct", r.count_1pct},
            {"count_at_5pct", r.count_5pct},
            {"count_at_10pct", r.count_10pct},
            {"largest_mass_fraction", r.largest_fraction},
            {"single_ball_debris", r.single_ball_debris},
            {"size_distribution_passing", passing},
            {"fragments", frags}};
}

json crack_json(const CrackReport& c) {
    json candidates = json::array(), traces = json::array();
    for (const Trace& t : c.candidates) {
        json j = trace_json(t);
        j.erase("path_m");
        candidates.push_back(j);
    }
    for (const Trace& t : c.traces) traces.push_back(trace_json(t));
    return {{"label", c.label},
            {"secondary", c.secondary},
            {"margin", c.margin},
            {"rule", c.rule},
            {"bridged", c.bridged},
            {"bridge", c.bridged ? json(c.bridge) : json()},
            {"instant", c.instant},
            {"grain_centre_m", {c.centre_x, c.centre_y}},
            {"grain_radius_m", c.radius},
            {"contact_angles_deg", c.contact_angles_deg},
            {"traces", traces},
            {"used_traces", c.used},
            {"candidates", candidates},
            {"ring_share", c.ring_share},
            {"contact_share", c.contact_share},
            {"broken_share_of_bonds", c.broken_share_of_bonds},
            {"dark_share", c.dark_share},
            {"rim_dark_share", c.rim_dark_share},
            {"broken_bonds", c.broken},
            {"broken_tensile", c.broken_tensile},
            {"broken_shear", c.broken_shear},
            {"broken_unspecified", c.broken_unspecified},
            {"orientation_histogram_15deg", c.orientation_histogram},
            {"main_fragments", c.main_fragments},
            {"main_fragment_fractions", c.main_fractions},
            {"largest_mass_fraction", c.largest_fraction}};
}

json criteria_json(const CriteriaReport& r) {
    json walls = json::array(), rows = json::array();
    for (const WallAtPeak& w : r.walls)
        walls.push_back({{"name", w.name},
                         {"kind", w.kind},
                         {"angle_deg", w.angle_deg},
                         {"force_N", vec(w.force)},
                         {"normal_force_N", w.normal_force},
                         {"contact_half_angle_deg", w.half_angle * 180 / kPi},
                         {"contacts", w.contacts}});
    for (const CriterionRow& c : r.rows)
        rows.push_back({{"criterion", c.criterion},
                        {"status", c.status},
                        {"value", c.value},
                        {"unit", c.value_unit},
                        {"predicted_load_N", c.predicted_load ? json(*c.predicted_load) : json(nullptr)},
                        {"predicted_mode", c.predicted_mode},
                        {"verdict", c.verdict},
                        {"basis", c.basis},
                        {"note", c.note}});
    const TsounguiResult& t = r.tsoungui;
    return {{"peak_load_N", r.peak_load},
            {"peak_step", r.peak_step},
            {"grain_radius_m", r.radius},
            {"grain_length_m", r.length},
            {"coordination_number", r.coordination},
            {"walls", walls},
            {"s1_Pa", t.s1},
            {"s2_Pa", t.s2},
            {"s1_direction", vec(t.s1_direction)},
            {"tsoungui_sigma_t_Pa", t.sigma_t},
            {"grain_strength_Pa", r.grain_strength},
            {"grain_strength_source", r.grain_strength_source},
            {"grain_strength_from_this_run", r.strength_from_this_run},
            {"outcome", {{"stop_reason", r.outcome.stop_reason},
                         {"stop_reason_inferred", r.outcome.inferred},
                         {"broke", r.outcome.broke},
                         {"main_fragments_end", r.outcome.main_fragments},
                         {"text", r.outcome.text}}},
            {"observed_mode", r.observed_mode},
            {"tensile_share_to_peak", r.tensile_share},
            {"criteria", rows}};
}

json packing_json(const PackingReport& r) {
    return {{"balls", r.balls},
            {"porosity", r.porosity},
            {"contact_coordination", r.contact_coordination},
            {"mean_overlap_m", r.mean_overlap},
            {"radius_scale", r.radius_scale},
            {"cycles", r.cycles},
            {"seconds", r.seconds}};
}

json summary_json(const RunSummary& s, const std::string& history) {
    json walls = json::array();
    for (const WallSummary& w : s.walls)
        walls.push_back({{"name", w.name},
                         {"kind", w.kind},
                         {"angle_deg", w.angle_deg},
                         {"peak_force_N", w.peak_force},
                         {"force_at_peak_N", w.force_at_peak}});
    json j = {{"case", s.case_name},
                        {"history", history},
                        {"peak_load_N", s.peak_load},
                        {"travel_at_peak_m", s.travel_at_peak},
                        {"broken_bonds_tensile", s.broken_tensile},
                        {"broken_bonds_shear", s.broken_shear},
                        {"balls", s.balls},
                        {"bonds", s.bonds},
                        {"steps", s.steps},
                        {"dt_s", s.dt},
                        {"neighbour_rebuilds", s.neighbour_rebuilds},
                        {"wall_seconds", s.wall_seconds},
                        {"stop_reason", s.stop_reason},
                        {"sum_order", kSumOrder},
                        {"mean_unbalanced_ratio_loading", s.mean_unbalanced_loading},
                        {"max_unbalanced_ratio_loading", s.max_unbalanced_loading},
                        {"drift_at_peak_m", s.drift_at_peak},
                        {"max_drift_before_drop_m", s.max_drift},
                        {"final_drift_m", s.final_drift},
                        {"separated", s.separated},
                        {"travel_at_separation_m", s.separated ? json(s.travel_at_separation) : json()},
                        {"walls", walls},
                        {"packing", packing_json(s.packing)}};
    j["packing"]["settled"] = s.packing_settled;
    if (!s.error.empty()) j["error"] = s.error;
    if (!s.message.empty()) j["message"] = s.message;
    return j;
}

}  // namespace fragkit::reports
