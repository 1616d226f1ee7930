// The subcommands of the fragkit program. Each add_* registers one on the app; the command
// runs from its callback and records the process exit code.
#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "solver/run/run.h"

namespace fragkit::cli {

void add_pack(CLI::App& app);
void add_run(CLI::App& app);
void add_calibrate(CLI::App& app);
void add_analysis(CLI::App& app);
void add_render(CLI::App& app);
void add_study(CLI::App& app);
void add_import(CLI::App& app);

/// Exit codes: 0 ok, 1 failure while working, 2 bad input (nothing was done),
/// 130 / 143 interrupted by SIGINT / SIGTERM.
int exit_code();
void set_exit_code(int code);

}  // namespace fragkit::cli
