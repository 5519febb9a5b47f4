#pragma once
#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace clearstep::cli {

/** Registers `clearstep feasibility` (compute the feasibility table and write it, by default
 *  beside the robot model); the callback stores its exit code in *exit_code. */
void addFeasibilityCommand(CLI::App& app, int* exit_code);

/** Parses a depth grid: "FIRST:LAST:STEP" (m; LAST included when it falls on the grid, within
 *  1e-9 m) or a comma-separated list. Values are rounded to whole nanometres, so "0.01:0.3:0.01"
 *  gives exactly the doubles 0.01, 0.02, ... @throws std::invalid_argument naming the text on a
 *  malformed grid, a step <= 0, or more than 10000 values. */
std::vector<double> parseDepthGrid(const std::string& text);

}  // namespace clearstep::cli
