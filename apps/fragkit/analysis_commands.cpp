// Post-run commands: they read a saved history and nothing else.
//   fragkit fragments RUN.h5 [--at INSTANT] [--min-fraction F] [--json | --csv]
//   fragkit classify RUN.h5|CRACKS.txt [--at INSTANT] [--json] [--save-data DIR/NAME]
//   fragkit criteria RUN.h5 [--strength PA] [--json]
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "analysis/crack_data_io.h"
#include "analysis/crack_modes.h"
#include "analysis/criteria.h"
#include "analysis/fragments.h"
#include "commands.h"
#include "reports.h"

namespace fragkit::cli {
namespace {

using nlohmann::json;

struct Args {
    std::string history, at = "judge";
    double min_fraction = 0.05, strength = 0;
    std::string save_data;
    bool json = false, csv = false;
};

// Load the history and the instant; on a bad file or instant print why and return false.
bool load(const char* cmd, const Args& a, History& h, Instant& at) {
    try {
        h = read_history(a.history);
        at = resolve_instant(h, a.at);
        return true;
    } catch (const HistoryError& e) {
        std::fprintf(stderr, "fragkit %s: %s\n", cmd, e.what());
        set_exit_code(2);
        return false;
    }
}

void fragments_command(const Args& a) {
    History h;
    Instant at;
    if (!load("fragments", a, h, at)) return;
    FragmentParams p;
    p.main_fraction = a.min_fraction;
    const FragmentReport r = fragments(h, at, p);
    if (a.json) {
        std::printf("%s\n", reports::fragments_json(r).dump(2).c_str());
    } else if (a.csv) {
        std::printf("id,balls,mass_kg,mass_fraction,cx_m,cy_m,cz_m,equivalent_diameter_m,"
                    "hull_volume_m3,hull_area_m2,extent1_m,extent2_m,extent3_m\n");
        for (const Fragment& f : r.fragments)
            std::printf("%d,%d,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", f.id,
                        f.balls, f.mass, f.mass_fraction, f.centroid.x(), f.centroid.y(),
                        f.centroid.z(), f.equivalent_diameter, f.hull_volume, f.hull_area,
                        f.extents[0], f.extents[1], f.extents[2]);
    } else {
        std::printf("%s at %s (t = %.6g s): %zu fragments, %d main (>= %.0f%% of the mass)\n",
                    h.case_name.c_str(), r.instant.c_str(), r.time, r.fragments.size(),
                    r.main_fragments, 100 * r.main_fraction);
        std::printf("  counts at 1%% / 5%% / 10%%: %d / %d / %d; largest %.1f%%; single-ball "
                    "debris %d\n",
                    r.count_1pct, r.count_5pct, r.count_10pct, 100 * r.largest_fraction,
                    r.single_ball_debris);
        std::printf("  %4s %7s %9s %11s %12s\n", "id", "balls", "mass %", "d_eq [mm]", "hull [cm3]");
        for (const Fragment& f : r.fragments) {
            if (f.mass_fraction < 0.01 && f.id >= 10) break;
            std::printf("  %4d %7d %9.2f %11.2f %12.3f\n", f.id, f.balls, 100 * f.mass_fraction,
                        1e3 * f.equivalent_diameter, 1e6 * f.hull_volume);
        }
    }
}

// The classifier's input: from a history at --at, or as saved by --save-data (one instant).
bool load_crack_data(const Args& a, CrackData& data) {
    if (is_crack_data_file(a.history)) {
        if (a.at != "judge") {
            std::fprintf(stderr, "fragkit classify: %s is a crack-data file, saved at one instant; "
                                 "--at applies to a history only\n", a.history.c_str());
            set_exit_code(2);
            return false;
        }
        try {
            data = read_crack_data(a.history);
            return true;
        } catch (const CrackDataError& e) {
            std::fprintf(stderr, "fragkit classify: %s\n", e.what());
            set_exit_code(2);
            return false;
        }
    }
    History h;
    Instant at;
    if (!load("classify", a, h, at)) return false;
    data = crack_data(h, at, fragments(h, at, FragmentParams{a.min_fraction, false}));
    return true;
}

void classify_command(const Args& a) {
    CrackData data;
    if (!load_crack_data(a, data)) return;
    const CrackReport c = classify(data);
    if (!a.save_data.empty()) {
        try {
            const std::filesystem::path dir(a.save_data);
            std::fprintf(stderr, "fragkit classify: wrote %s\n",
                         write_crack_data(data, dir.parent_path().string(), dir.filename().string()).c_str());
        } catch (const CrackDataError& e) {
            std::fprintf(stderr, "fragkit classify: %s\n", e.what());
            set_exit_code(1);
            return;
        }
    }
    if (a.json) {
        std::printf("%s\n", reports::crack_json(c).dump(2).c_str());
        return;
    }
    std::printf("%s at %s: %s (margin %+.2f): %s\n", data.case_name.c_str(), data.instant.c_str(),
                full_label(c).c_str(), c.margin, c.rule.c_str());
    if (c.bridged)
        std::printf("  bridged: the crack runs through but the grain is still one main piece "
                    "(%.1f%% of the mass); bridge: %s\n", 100 * c.largest_fraction, c.bridge.c_str());
    auto name = [&](const Trace& t) {
        char b[96];
        if (t.kind == "chord")
            std::snprintf(b, sizeof b, "chord %g -> %g deg", c.contact_angles_deg[t.from], c.contact_angles_deg[t.to]);
        else
            std::snprintf(b, sizeof b, "%s from %g deg", t.kind.c_str(), c.contact_angles_deg[t.from]);
        return std::string(b);
    };
    for (const Trace& t : c.candidates) {
        bool traced = false;
        for (const Trace& k : c.traces) traced |= k.kind == t.kind && k.from == t.from && k.to == t.to;
        std::printf("  %-28s coverage %.2f%s", name(t).c_str(), t.coverage, traced ? "  CRACK" : "");
        if (traced)
            std::printf(" (%.1f mm long, mean offset %.1f mm, %.0f%% of the breaks, opening %.2f)",
                        1e3 * t.length, 1e3 * t.mean_offset, 100 * t.broken_share, t.opening);
        std::printf("\n");
    }
    std::printf("  broken %d (tensile %d, shear %d, mode not recorded %d), ring share %.2f, "
                "contact-zone share %.2f, heavily broken area %.2f, main fragments %d, largest %.1f%%\n",
                c.broken, c.broken_tensile, c.broken_shear, c.broken_unspecified, c.ring_share,
                c.contact_share, c.dark_share, c.main_fragments, 100 * c.largest_fraction);
}

void criteria_command(const Args& a) {
    History h;
    try {
        h = read_history(a.history);
        CriteriaParams p;
        p.grain_strength = a.strength;
        p.strength_source = "given with --strength";
        const CriteriaReport r = evaluate_criteria(h, p);
        if (a.json) {
            std::printf("%s\n", reports::criteria_json(r).dump(2).c_str());
            return;
        }
        std::printf("%s: peak %.4g kN at step %ld; C = %d; observed %s (%.0f%% tensile)\n",
                    h.case_name.c_str(), r.peak_load / 1e3, r.peak_step, r.coordination,
                    r.observed_mode.c_str(), 100 * r.tensile_share);
        std::printf("  outcome: %s\n", r.outcome.text.c_str());
        std::printf("  grain strength sigma_c = %.4g MPa (%s)%s\n", r.grain_strength / 1e6,
                    r.grain_strength_source.c_str(),
                    r.strength_from_this_run ? "; the Brazilian row is the reference" : "");
        std::printf("  %-34s %-13s %13s %14s  %-10s %s\n", "criterion", "status", "value",
                    "predicted [kN]", "verdict", "note");
        for (const CriterionRow& c : r.rows) {
            char value[32] = "", pred[32] = "-";
            if (c.value_unit == "Pa") std::snprintf(value, sizeof value, "%.4g MPa", c.value / 1e6);
            else if (c.value_unit == "N") std::snprintf(value, sizeof value, "%.4g kN", c.value / 1e3);
            if (c.predicted_load) std::snprintf(pred, sizeof pred, "%.4g", *c.predicted_load / 1e3);
            std::printf("  %-34s %-13s %13s %14s  %-10s %s\n", c.criterion.c_str(), c.status.c_str(),
                        value, pred, c.verdict.c_str(), c.note.c_str());
        }
    } catch (const HistoryError& e) {
        std::fprintf(stderr, "fragkit criteria: %s\n", e.what());
        set_exit_code(2);
    }
}

CLI::App* with_history(CLI::App& app, const char* name, const char* what, std::shared_ptr<Args> a) {
    CLI::App* cmd = app.add_subcommand(name, what);
    cmd->add_option("history", a->history, "fracture history (run.h5)")->required();
    return cmd;
}

}  // namespace

void add_analysis(CLI::App& app) {
    {
        auto a = std::make_shared<Args>();
        CLI::App* cmd = with_history(app, "fragments", "count fragments (bond-graph components)", a);
        cmd->add_option("--at", a->at, "judge (the first instant after the peak with the pieces apart; else the end) | peak | end | start | snapshot N | a time in s")->capture_default_str();
        cmd->add_option("--min-fraction", a->min_fraction, "mass fraction of a main fragment")
            ->check(CLI::Range(1e-9, 1.0))->capture_default_str();
        auto* j = cmd->add_flag("--json", a->json, "JSON output");
        cmd->add_flag("--csv", a->csv, "one CSV row per fragment")->excludes(j);
        cmd->callback([a] { fragments_command(*a); });
    }
    {
        auto a = std::make_shared<Args>();
        CLI::App* cmd = app.add_subcommand("classify", "name the crack pattern, with its evidence");
        cmd->add_option("history", a->history,
                        "fracture history (run.h5), or a crack-data file saved by --save-data")
            ->required();
        cmd->add_option("--at", a->at, "judge (the first instant after the peak with the pieces apart; else the end) | peak | end | start | snapshot N | a time in s")->capture_default_str();
        cmd->add_option("--min-fraction", a->min_fraction, "mass fraction of a main fragment")
            ->check(CLI::Range(1e-9, 1.0))->capture_default_str();
        cmd->add_flag("--json", a->json, "JSON output");
        cmd->add_option("--save-data", a->save_data,
                        "also save the classifier's input as DIR/NAME (NAME.txt, and the "
                        "packing's bonds in DIR/packings/; tests/data/modes/)");
        cmd->callback([a] { classify_command(*a); });
    }
    {
        auto a = std::make_shared<Args>();
        CLI::App* cmd = with_history(app, "criteria", "compare the failure with published criteria", a);
        cmd->add_option("--strength", a->strength,
                        "grain diametral strength sigma_c [Pa] (default: from the run if "
                        "diametral, else the 8.4 kN laboratory target)")
            ->check(CLI::PositiveNumber);
        cmd->add_flag("--json", a->json, "JSON output");
        cmd->callback([a] { criteria_command(*a); });
    }
}

}  // namespace fragkit::cli
