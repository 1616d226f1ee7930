// fragkit run CASE.toml -o OUT/ [--json] [--threads N]
// fragkit pack CASE.toml -o PACKING.txt [--json]
// fragkit pack --import LIST [--axis y] [--gap G] [-o PACKING.txt] [--export-axis y] [--json]
#include <omp.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "reports.h"
#include "solver/run/calibrate.h"
#include "solver/bonds.h"
#include "solver/checkpoint.h"
#include "solver/neighbors.h"
#include "solver/run/run.h"

namespace fragkit::cli {
namespace {

int g_exit = 0;
std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};

extern "C" void on_signal(int sig) {
    g_signal = sig;
    g_stop = true;
}

}  // namespace

namespace {

void print_summary(const RunSummary& s, const std::string& history) {
    std::printf("case %s: %d balls, %d bonds, %ld steps of %.3g s, %.1f s wall time\n",
                s.case_name.c_str(), s.balls, s.bonds, s.steps, s.dt, s.wall_seconds);
    std::printf("  peak load %.4g kN at %.4g mm of top-wall travel (stop: %s)\n",
                s.peak_load / 1e3, s.travel_at_peak * 1e3, s.stop_reason.c_str());
    std::printf("  broken bonds: %d tensile, %d shear\n", s.broken_tensile, s.broken_shear);
    if (!s.packing_settled)
        std::printf("  packing NOT settled: it stopped at its limit of %ld cycles with mean overlap %.3g m "
                    "and unbalanced ratio %.3g; raise [grain] packing_cycles (docs/case-format.md)\n",
                    s.packing.cycles, s.packing.mean_overlap, s.packing.unbalanced_ratio);
    if (s.separated)
        std::printf("  the pieces came apart at %.4g mm of travel (snapshot \"separated\")\n",
                    s.travel_at_separation * 1e3);
    else
        std::printf("  the pieces had not come apart by the end (no \"separated\" snapshot)\n");
    std::printf("  grain centroid drift: %.3f mm at the peak, %.3f mm at most before the drop, "
                "%.3f mm at the end\n",
                s.drift_at_peak * 1e3, s.max_drift * 1e3, s.final_drift * 1e3);
    std::printf("  unbalanced force ratio while loading: mean %.2e, max %.2e\n",
                s.mean_unbalanced_loading, s.max_unbalanced_loading);
    for (const WallSummary& w : s.walls)
        std::printf("  %-24s peak %.4g kN, at the load peak %.4g kN\n", w.name.c_str(),
                    w.peak_force / 1e3, w.force_at_peak / 1e3);
    std::printf("  history: %s\n", history.c_str());
}

// A progress bar on a terminal, plain periodic lines otherwise (logs, CI, pipes).
struct ProgressDisplay {
    bool tty = isatty(fileno(stderr));
    double last_line = -1e9;

    void operator()(const RunProgress& p) {
        const double left = p.fraction_done > 0.01 ? p.elapsed * (1 - p.fraction_done) / p.fraction_done : 0;
        if (tty) {
            const int width = 30, filled = static_cast<int>(p.fraction_done * width);
            std::fprintf(stderr, "\r[%.*s%*s] travel %.3f mm  load %.3f kN (peak %.3f)  broken %d  ~%.0f s left ",
                         filled, "##############################", width - filled, "",
                         p.travel * 1e3, p.load / 1e3, p.peak_load / 1e3, p.broken, left);
            std::fflush(stderr);
        } else if (p.elapsed - last_line >= 10.0) {
            last_line = p.elapsed;
            std::fprintf(stderr,
                         "fragkit: step %ld  travel %.4f mm  load %.4f kN  peak %.4f kN  broken %d"
                         "  unbalanced %.1e  %.0f s\n",
                         p.step, p.travel * 1e3, p.load / 1e3, p.peak_load / 1e3, p.broken,
                         p.unbalanced, p.elapsed);
        }
    }
    void finish() {
        if (tty) std::fprintf(stderr, "\n");
    }
};

// Read a case file; on a mistake print it (FILE:LINE:COLUMN ...) and set exit code 2.
bool load_case(const char* cmd, const std::string& path, CaseSpec& out) {
    try {
        out = read_case(path);
        return true;
    } catch (const InputError& e) {
        std::fprintf(stderr, "fragkit %s: %s\n", cmd, e.what());
        set_exit_code(2);
        return false;
    }
}

struct RunArgs {
    std::string case_path, out_dir, resume;
    bool json = false;
    int threads = 0;
};

// The case a checkpoint was written for: its path is the first line of OUT/case_path.txt.
std::string resumed_case_path(const std::string& out_dir) {
    std::ifstream in(std::filesystem::path(out_dir) / "case_path.txt");
    std::string path;
    std::getline(in, path);
    return path;
}

void run_command(RunArgs a) {
    namespace fs = std::filesystem;
    if (!a.resume.empty()) {
        if (!a.out_dir.empty() && fs::path(a.out_dir) != fs::path(a.resume)) {
            std::fprintf(stderr, "fragkit run: --resume names the output directory; -o is not needed\n");
            set_exit_code(2);
            return;
        }
        a.out_dir = a.resume;
        const std::string recorded = resumed_case_path(a.out_dir);
        if (a.case_path.empty()) a.case_path = recorded;
        if (a.case_path.empty()) {
            std::fprintf(stderr, "fragkit run: %s holds no run to resume (no case_path.txt)\n",
                         a.out_dir.c_str());
            set_exit_code(2);
            return;
        }
    } else if (a.case_path.empty() || a.out_dir.empty()) {
        std::fprintf(stderr, "fragkit run: give a case file and -o OUT/, or --resume OUT/\n");
        set_exit_code(2);
        return;
    }
    CaseSpec c;
    if (!load_case("run", a.case_path, c)) return;
    if (a.threads > 0) omp_set_num_threads(a.threads);
    std::error_code ec;
    const bool created = !fs::exists(a.out_dir);
    fs::create_directories(a.out_dir, ec);
    if (ec) {
        std::fprintf(stderr, "fragkit run: cannot create %s: %s\n", a.out_dir.c_str(),
                     ec.message().c_str());
        set_exit_code(2);
        return;
    }
    const std::string history = (fs::path(a.out_dir) / "run.h5").string();
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    ProgressDisplay display;
    RunOptions opt;
    opt.history_path = history;
    opt.checkpoint_path = (fs::path(a.out_dir) / "checkpoint.bin").string();
    opt.resume = !a.resume.empty();
    if (!opt.resume)  // so that --resume finds the case again
        std::ofstream(fs::path(a.out_dir) / "case_path.txt") << fs::absolute(a.case_path).string() << "\n";
    opt.stop = &g_stop;
    opt.on_stage = [](const char* s) { std::fprintf(stderr, "fragkit: %s\n", s); };
    opt.on_progress = [&display](const RunProgress& p) { display(p); };
    RunSummary s;
    try {
        s = run_case(c, opt);
    } catch (const InputError& e) {
        display.finish();
        std::fprintf(stderr, "fragkit run: %s\n", e.what());
        set_exit_code(2);
        // Nothing of this run may stay behind: the error came before its first output.
        if (created && !opt.resume) fs::remove_all(a.out_dir, ec);
        return;
    } catch (const CheckpointError& e) {
        display.finish();
        std::fprintf(stderr, "fragkit run: cannot resume: %s\n", e.what());
        set_exit_code(2);
        return;
    } catch (const HistoryError& e) {
        display.finish();
        std::fprintf(stderr, "fragkit run: cannot resume: %s\n", e.what());
        set_exit_code(2);
        return;
    } catch (const std::exception& e) {
        display.finish();
        std::fprintf(stderr, "fragkit run: %s\n", e.what());
        set_exit_code(1);
        return;
    }
    display.finish();
    const nlohmann::json j = reports::summary_json(s, history);
    std::ofstream(fs::path(a.out_dir) / "summary.json") << j.dump(2) << "\n";
    if (a.json) std::printf("%s\n", j.dump(2).c_str());
    else print_summary(s, history);
    if (s.interrupted) {
        const int sig = g_signal.load();
        std::fprintf(stderr, "fragkit run: interrupted by %s; the history holds everything up to "
                             "the stop; continue with: fragkit run --resume %s\n",
                     sig == SIGTERM ? "SIGTERM" : "SIGINT", a.out_dir.c_str());
        set_exit_code(128 + (sig ? sig : SIGINT));
    } else if (!s.error.empty()) {
        std::fprintf(stderr, "fragkit run: stopped: %s; the history is kept\n", s.error.c_str());
        set_exit_code(1);
    } else if (!s.message.empty()) {
        // An escape is a result (the history says how the run ended), not a failure to run.
        std::fprintf(stderr, "fragkit run: stopped: %s; the history is kept\n", s.message.c_str());
    }
}

struct PackArgs {
    std::string case_path, out, import, axis = "z", export_axis = "z";
    double gap = 2e-6;
    bool json = false;
};

// An imported ball list: bonds by fragkit's gap rule, as a run would install them, and the
// list written back in fragkit's text format.
void pack_import(const PackArgs& a) {
    try {
        const BallList list = read_ball_list(a.import, parse_axis(a.axis));
        const Particles balls = Particles::make(list.centres, list.radii, 2400.0);
        const Bonds bonds = install_bonds(balls, a.gap);
        std::vector<std::pair<int, int>> touching;
        find_pairs(balls, 0.0, touching);
        double overlap = 0;
        for (const auto& [i, j] : touching)
            overlap += balls.radius[i] + balls.radius[j] - (balls.x.col(j) - balls.x.col(i)).norm();
        const Eigen::Vector3d lo = balls.x.rowwise().minCoeff(), hi = balls.x.rowwise().maxCoeff();
        const int n = balls.size();
        nlohmann::json j = {{"file", a.import},
                            {"axis", a.axis},
                            {"balls", n},
                            {"bonds", bonds.size()},
                            {"installation_gap_m", a.gap},
                            {"bond_coordination", 2.0 * bonds.size() / n},
                            {"contact_coordination", 2.0 * touching.size() / n},
                            {"mean_overlap_m", touching.empty() ? 0.0 : overlap / touching.size()},
                            {"min_radius_m", balls.radius.minCoeff()},
                            {"max_radius_m", balls.radius.maxCoeff()},
                            {"centre_extent_m", {hi.x() - lo.x(), hi.y() - lo.y(), hi.z() - lo.z()}}};
        char header[512];
        std::snprintf(header, sizeof header,
                      "fragkit %s export of %s (source grain axis %s)\nballs %d, bonds %d at gap %.3g m",
                      kFragkitVersion, a.import.c_str(), a.axis.c_str(), n, bonds.size(), a.gap);
        if (!a.out.empty()) {
            write_ball_list(a.out, list, header, parse_axis(a.export_axis));
            j["exported"] = a.out;
            j["export_axis"] = a.export_axis;
        }
        if (a.json) {
            std::printf("%s\n", j.dump(2).c_str());
        } else {
            std::printf("%s: %d balls, %d bonds at gap %.3g m (bond coordination %.3f), contact "
                        "coordination %.3f, mean overlap %.3e m\n",
                        a.import.c_str(), n, bonds.size(), a.gap, 2.0 * bonds.size() / n,
                        2.0 * touching.size() / n, j["mean_overlap_m"].get<double>());
            if (!a.out.empty()) std::printf("wrote %s\n", a.out.c_str());
        }
    } catch (const InputError& e) {
        std::fprintf(stderr, "fragkit pack: %s\n", e.what());
        set_exit_code(2);
    }
}

void pack_command(const PackArgs& a) {
    if (!a.import.empty()) {
        if (!a.case_path.empty()) {
            std::fprintf(stderr, "fragkit pack: give a case file or --import, not both\n");
            set_exit_code(2);
            return;
        }
        pack_import(a);
        return;
    }
    if (a.case_path.empty() || a.out.empty()) {
        std::fprintf(stderr, "fragkit pack: give a case file and -o PACKING.txt, or --import LIST\n");
        set_exit_code(2);
        return;
    }
    CaseSpec c;
    if (!load_case("pack", a.case_path, c)) return;
    const bool tty = isatty(fileno(stderr));
    Packing p;
    try {
        // The raw packing, as `run` makes it before ordering and centring: a case that names
        // this file then runs bitwise as it would have packing for itself.
        p = make_packing(c.packing, c.material.contact, [tty](long cycle, const char* phase, double overlap) {
            if (tty)
                std::fprintf(stderr, "\rfragkit pack: cycle %ld  %s  mean overlap %.3e m   ", cycle,
                             phase, overlap);
        });
        if (tty) std::fprintf(stderr, "\n");
        BallList list{p.centres, p.radii};
        const PackingReport& r = p.report;
        char header[512];
        std::snprintf(header, sizeof header,
                      "fragkit %s packing for case %s (seed %llu)\nballs %d, porosity %.4f, "
                      "contact coordination %.3f, mean overlap %.3e m, radius scale %.6f",
                      kFragkitVersion, c.name.c_str(),
                      static_cast<unsigned long long>(c.packing.seed), r.balls, r.porosity,
                      r.contact_coordination, r.mean_overlap, r.radius_scale);
        write_ball_list(a.out, list, header, parse_axis(a.export_axis));
        nlohmann::json j = reports::packing_json(r);
        j["file"] = a.out;
        j["settled"] = packing_settled(r, c.packing);
        if (!j["settled"].get<bool>())
            std::fprintf(stderr, "fragkit pack: the packing did NOT settle: it stopped at its limit of %ld cycles "
                                 "with mean overlap %.3g m and unbalanced ratio %.3g; raise [grain] packing_cycles\n",
                         r.cycles, r.mean_overlap, r.unbalanced_ratio);
        if (a.json) std::printf("%s\n", j.dump(2).c_str());
        else std::printf("%s\nwrote %s\n", header, a.out.c_str());
    } catch (const InputError& e) {
        std::fprintf(stderr, "fragkit pack: %s\n", e.what());
        set_exit_code(2);
    }
}

struct CalibrateArgs {
    std::string case_path, out, mode = "radius", work_dir;
    CalibrationTarget target;
    bool json = false;
    int threads = 0;
};

void calibrate_command(const CalibrateArgs& a) {
    CaseSpec c;
    if (!load_case("calibrate", a.case_path, c)) return;
    if (a.threads > 0) omp_set_num_threads(a.threads);
    const std::string work = a.work_dir.empty() ? a.out + ".runs" : a.work_dir;
    std::fprintf(stderr, "fragkit calibrate: mode %s, target %.4g kN at %.4g mm; runs in %s\n",
                 a.mode.c_str(), a.target.peak_load / 1e3, a.target.travel_at_peak * 1e3,
                 work.c_str());
    CalibrationResult r;
    try {
        r = calibrate(c, a.target, a.mode, work, [](const CalibrationStep& s) {
            std::fprintf(stderr,
                         "  iteration %d: lambda %.5f  E %.5g Pa  sigma_c %.5g Pa  ->  peak %.4g kN "
                         "at %.4g mm  (%.0f s)\n",
                         s.iteration, s.radius_multiplier, s.modulus, s.tensile_strength,
                         s.peak_load / 1e3, s.travel_at_peak * 1e3, s.wall_seconds);
        });
    } catch (const std::exception& e) {
        std::fprintf(stderr, "fragkit calibrate: %s\n", e.what());
        set_exit_code(1);
        return;
    }
    std::ofstream(a.out) << calibrated_case_text(r, a.case_path, a.out);
    nlohmann::json steps = nlohmann::json::array();
    for (const CalibrationStep& s : r.steps)
        steps.push_back({{"iteration", s.iteration},
                         {"radius_multiplier", s.radius_multiplier},
                         {"modulus_Pa", s.modulus},
                         {"tensile_strength_Pa", s.tensile_strength},
                         {"peak_load_N", s.peak_load},
                         {"travel_at_peak_m", s.travel_at_peak}});
    const nlohmann::json j = {{"mode", r.mode}, {"converged", r.converged}, {"case", a.out},
                              {"iterations", steps}};
    if (a.json) std::printf("%s\n", j.dump(2).c_str());
    else std::printf("%s; wrote %s\n", r.converged ? "converged" : "NOT converged", a.out.c_str());
    if (!r.converged) set_exit_code(1);
}

}  // namespace

void add_calibrate(CLI::App& app) {
    auto args = std::make_shared<CalibrateArgs>();
    CLI::App* cmd = app.add_subcommand(
        "calibrate", "fit a Brazilian case to a laboratory peak by runs (mission.md)");
    cmd->add_option("case", args->case_path, "Brazilian case file")->required()->check(CLI::ExistingFile);
    cmd->add_option("-o,--out", args->out, "calibrated case file to write")->required();
    cmd->add_option("--mode", args->mode, "radius (the bond radius multiplier alone) | moduli "
                                          "(moduli and tensile strength)")
        ->check(CLI::IsMember({"radius", "moduli"}))
        ->capture_default_str();
    cmd->add_option("--peak", args->target.peak_load, "target peak load [N]")->check(CLI::PositiveNumber)->capture_default_str();
    cmd->add_option("--travel", args->target.travel_at_peak, "target travel at peak per platen [m]")
        ->check(CLI::PositiveNumber)->capture_default_str();
    cmd->add_option("--tolerance", args->target.tolerance, "relative tolerance")->check(CLI::Range(1e-6, 1.0))->capture_default_str();
    cmd->add_option("--max-iterations", args->target.max_iterations, "run limit")->check(CLI::Range(1, 1000))->capture_default_str();
    cmd->add_option("--work-dir", args->work_dir, "where the runs' histories go (default OUT.runs)");
    cmd->add_option("--threads", args->threads, "OpenMP threads")->check(CLI::Range(1, 4096));
    cmd->add_flag("--json", args->json, "print the iterations as JSON");
    cmd->callback([args] { calibrate_command(*args); });
}

int exit_code() { return g_exit; }
void set_exit_code(int code) { g_exit = code; }

void add_run(CLI::App& app) {
    auto args = std::make_shared<RunArgs>();
    CLI::App* cmd = app.add_subcommand("run", "run a case file and write its fracture history");
    cmd->add_option("case", args->case_path, "case file (TOML)")->check(CLI::ExistingFile);
    cmd->add_option("-o,--out", args->out_dir,
                    "output directory (run.h5, summary.json, checkpoint.bin while running)");
    cmd->add_option("--resume", args->resume,
                    "continue the killed or interrupted run in this output directory from its "
                    "last checkpoint; the result is bitwise the uninterrupted run's")
        ->check(CLI::ExistingDirectory);
    cmd->add_flag("--json", args->json, "print the summary as JSON");
    cmd->add_option("--threads", args->threads, "OpenMP threads (default: all cores)")->check(CLI::Range(1, 4096));
    cmd->callback([args] { run_command(*args); });
}

void add_pack(CLI::App& app) {
    auto args = std::make_shared<PackArgs>();
    CLI::App* cmd = app.add_subcommand(
        "pack", "build a case's packing, or import a ball list, and write it as a ball list");
    cmd->add_option("case", args->case_path, "case file (TOML); its [grain] table is used")
        ->check(CLI::ExistingFile);
    cmd->add_option("-o,--out,--export", args->out,
                    "ball list to write (x y z r per line, 17 digits: reads back bit for bit)");
    cmd->add_option("--import", args->import,
                    "read this ball list instead (x y z r or id x y z r lines, or a LAMMPS data "
                    "file) and report the bonds fragkit's gap rule installs on it")
        ->check(CLI::ExistingFile);
    cmd->add_option("--axis", args->axis, "the imported list's grain axis (fragkit's is z)")
        ->check(CLI::IsMember({"x", "y", "z"}))
        ->capture_default_str();
    cmd->add_option("--gap", args->gap, "bond installation gap for --import [m]")->check(CLI::NonNegativeNumber)->capture_default_str();
    cmd->add_option("--export-axis", args->export_axis, "grain axis of the written list")
        ->check(CLI::IsMember({"x", "y", "z"}))
        ->capture_default_str();
    cmd->add_flag("--json", args->json, "print the packing report as JSON");
    cmd->callback([args] { pack_command(*args); });
}

}  // namespace fragkit::cli
