#pragma once
#include <CLI/CLI.hpp>

namespace clearstep::cli {

/** Registers `clearstep plan`: plan the step over a box (planner/step_over_planner.h), write the
 *  plan with writePlan() and print the key parameters next to the paper's anchors and the
 *  planner's log. Exit code 0 planned, 1 infeasible (the reason is printed), 2 bad input. The
 *  callback stores its exit code in *exit_code. */
void addPlanCommand(CLI::App& app, int* exit_code);

}  // namespace clearstep::cli
