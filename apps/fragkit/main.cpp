// fragkit: one command, with a subcommand per job (README.md, "Commands").
#include <CLI/CLI.hpp>

#include "commands.h"

int main(int argc, char** argv) {
    CLI::App app{"fragkit: bonded-particle DEM for crushable grains, and post-run analysis of "
                 "fracture histories"};
    app.require_subcommand(1);
    app.set_version_flag("--version", fragkit::kFragkitVersion);
    fragkit::cli::add_pack(app);
    fragkit::cli::add_run(app);
    fragkit::cli::add_calibrate(app);
    fragkit::cli::add_analysis(app);
    fragkit::cli::add_render(app);
    fragkit::cli::add_study(app);
    fragkit::cli::add_import(app);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        // CLI11 prints the message (or the help); any command-line mistake is bad input: 2.
        return app.exit(e) == 0 ? 0 : 2;
    }
    return fragkit::cli::exit_code();
}
