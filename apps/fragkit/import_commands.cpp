// fragkit import yade BALLS.txt CRACKS.txt -o RUN.h5 [--axis y] [--interaction-factor F | --gap G]
// fragkit import lammps DATA DUMP -o RUN.h5 [--axis y] [--columns id1,id2,...] [--dt S]
// Other codes' fracture data as fragkit histories (docs/interop.md).
#include <cstdio>
#include <sstream>

#include "commands.h"
#include "solver/interop/interop.h"

namespace fragkit::cli {
namespace {

struct ImportArgs {
    std::string first, second, out, axis = "z", columns, contact_kind = "plate";
    std::vector<double> contacts;
    double interaction_factor = 1.0, gap = -1, density = 2400, dt = 0, match_radius = 1.0;
    bool json = false;
};

std::vector<std::string> split(const std::string& s) {
    std::vector<std::string> out;
    std::stringstream in(s);
    std::string item;
    while (std::getline(in, item, ',')) out.push_back(item);
    return out;
}

void report(const char* code, const ImportArgs& a, const ImportReport& r) {
    nlohmann::json j = {{"source", code},          {"history", a.out},
                        {"balls", r.balls},        {"bonds", r.bonds},
                        {"breaks", r.breaks},      {"broken_tensile", r.tensile},
                        {"broken_shear", r.shear}, {"broken_unspecified", r.unspecified}};
    if (std::string(code) == "yade") {
        j["max_match_distance_m"] = r.max_match_distance;
        j["mean_match_distance_m"] = r.mean_match_distance;
    }
    if (a.json) {
        std::printf("%s\n", j.dump(2).c_str());
        return;
    }
    std::printf("%s import: %d balls, %d bonds, %d breaks (tensile %d, shear %d, mode not recorded %d)\n",
                code, r.balls, r.bonds, r.breaks, r.tensile, r.shear, r.unspecified);
    if (std::string(code) == "yade")
        std::printf("  cracks matched to bonds within %.3g m (mean %.3g m)\n", r.max_match_distance,
                    r.mean_match_distance);
    std::printf("  wrote %s (no wall forces: `criteria` and `plot` do not apply)\n", a.out.c_str());
}

void import_command(const char* code, const ImportArgs& a) {
    try {
        ImportedContacts contacts{a.contacts, a.contact_kind};
        ImportReport r;
        History h;
        if (std::string(code) == "yade") {
            YadeImportOptions o;
            o.axes = parse_axis(a.axis);
            o.interaction_factor = a.interaction_factor;
            o.gap = a.gap;
            o.density = a.density;
            o.match_radius = a.match_radius;
            o.contacts = contacts;
            h = import_yade(a.first, a.second, o, &r);
        } else {
            LammpsImportOptions o;
            o.axes = parse_axis(a.axis);
            if (!a.columns.empty()) o.columns = split(a.columns);
            o.dt = a.dt;
            o.contacts = contacts;
            h = import_lammps(a.first, a.second, o, &r);
        }
        write_history(h, a.out);
        report(code, a, r);
    } catch (const InputError& e) {
        std::fprintf(stderr, "fragkit import %s: %s\n", code, e.what());
        set_exit_code(2);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "fragkit import %s: %s\n", code, e.what());
        set_exit_code(1);
    }
}

void common(CLI::App* cmd, ImportArgs& a) {
    cmd->add_option("-o,--out", a.out, "history to write (HDF5)")->required();
    cmd->add_option("--axis", a.axis, "the source's grain axis (fragkit's is z)")
        ->check(CLI::IsMember({"x", "y", "z"}))
        ->capture_default_str();
    cmd->add_option("--contacts", a.contacts,
                    "angles of the loading contacts in fragkit's x-y plane [deg], for `classify` "
                    "(for example --contacts 90,270)")
        ->delimiter(',');
    cmd->add_option("--contact-kind", a.contact_kind, "kind of those contacts")
        ->check(CLI::IsMember({"plate", "cylinder", "linear"}))
        ->capture_default_str();
    cmd->add_flag("--json", a.json, "print the import report as JSON");
}

}  // namespace

void add_import(CLI::App& app) {
    CLI::App* imp = app.add_subcommand("import", "read another DEM code's fracture data into a history");
    imp->require_subcommand(1);
    {
        auto a = std::make_shared<ImportArgs>();
        CLI::App* cmd = imp->add_subcommand("yade", "YADE JCFpm: a ball list and a recordCracks file");
        cmd->add_option("balls", a->first, "initial ball list (export.text: x y z r)")
            ->required()
            ->check(CLI::ExistingFile);
        cmd->add_option("cracks", a->second, "JCFpm crack file (recordCracks)")->required()->check(CLI::ExistingFile);
        common(cmd, *a);
        cmd->add_option("--interaction-factor", a->interaction_factor,
                        "YADE's bond rule: bonds where distance <= F (r1 + r2) "
                        "(the run's interactionDetectionFactor)")
            ->check(CLI::PositiveNumber)->capture_default_str();
        cmd->add_option("--gap", a->gap, "use fragkit's bond rule instead: surface gap <= G [m]")
            ->check(CLI::NonNegativeNumber);
        cmd->add_option("--density", a->density, "ball density for masses [kg/m^3]")
            ->check(CLI::PositiveNumber)->capture_default_str();
        cmd->add_option("--match-radius", a->match_radius,
                        "a crack matches a bond within this many mean radii of it")
            ->check(CLI::PositiveNumber)->capture_default_str();
        cmd->callback([a] { import_command("yade", *a); });
    }
    {
        auto a = std::make_shared<ImportArgs>();
        CLI::App* cmd = imp->add_subcommand("lammps", "LAMMPS BPM: a data file and a dump local of broken bonds");
        cmd->add_option("data", a->first, "data file (Atoms: sphere or bpm/sphere; Bonds)")
            ->required()
            ->check(CLI::ExistingFile);
        cmd->add_option("dump", a->second, "dump local of fix store/local's broken bonds")
            ->required()
            ->check(CLI::ExistingFile);
        common(cmd, *a);
        cmd->add_option("--columns", a->columns,
                        "the dump's columns as fix store/local keywords, comma-separated "
                        "(default: the ITEM: ENTRIES header's names)");
        cmd->add_option("--dt", a->dt, "time step [s] for break times when the dump has no time column")
            ->check(CLI::PositiveNumber);
        cmd->callback([a] { import_command("lammps", *a); });
    }
}

}  // namespace fragkit::cli
