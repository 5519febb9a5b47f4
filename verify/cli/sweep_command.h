#pragma once
#include <CLI/CLI.hpp>

namespace clearstep::cli {

/** Registers `clearstep sweep`, `clearstep merge` and `clearstep gate`
 *  (reports/sweep.h, reports/gate.h); the callbacks store their exit code in *exit_code. */
void addSweepCommands(CLI::App& app, int* exit_code);

}  // namespace clearstep::cli
