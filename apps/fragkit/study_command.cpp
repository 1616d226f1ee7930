// fragkit study DIR -o REPORT/ [--jobs N] [--seeds K] [--json] (study.h), and under
// `mpirun -n N` the same over N processes (ranks.h, docs/cluster.md).
#include <cstdio>

#include "commands.h"
#include "solver/packing_io.h"
#include "study.h"

namespace fragkit::cli {
namespace {

void study_command(const study::StudyArgs& a) {
    try {
        const nlohmann::json report = study::run_study(a);
        if (report.contains("rank")) return;  // another rank of an MPI study: rank 0 reports
        if (a.json) std::printf("%s\n", report.dump(2).c_str());
        else
            std::printf("study: %d runs (%d reused, %d failed); report %s/index.html\n", report["runs"].get<int>(),
                        report["skipped"].get<int>(), report["failed"].get<int>(), a.out.c_str());
        if (report["failed"].get<int>() > 0) set_exit_code(1);
    } catch (const InputError& e) {
        std::fprintf(stderr, "fragkit study: %s\n", e.what());
        set_exit_code(2);
    }
}

}  // namespace

void add_study(CLI::App& app) {
    auto a = std::make_shared<study::StudyArgs>();
    CLI::App* cmd = app.add_subcommand("study", "run every case in a directory and write a report");
    cmd->add_option("dir", a->dir, "directory of case files (cases/study)")->required();
    cmd->add_option("-o,--out", a->out, "report directory")->required();
    cmd->add_option("--jobs", a->jobs, "cases run at once (default: cores, or cases if fewer)")
        ->check(CLI::Range(1, 4096));
    cmd->add_option("--seeds", a->seeds, "packings per case, seeds S, S+1, ... from the case's [grain] seed (statistics, Weibull fits); a case with a packing file runs once")
        ->check(CLI::Range(1, 1000))->capture_default_str();
    cmd->add_flag("--json", a->json, "print the results as JSON");
    cmd->callback([a] { study_command(*a); });
}

}  // namespace fragkit::cli
