#pragma once
#include <CLI/CLI.hpp>

namespace clearstep::cli {

/** Registers `clearstep repair` (verify/repair.h); the callback stores its exit code in
 *  *exit_code: 0 certified safe, 1 unsafe or no plan, 3 unknown. */
void addRepairCommand(CLI::App& app, int* exit_code);

}  // namespace clearstep::cli
