#pragma once
#include <CLI/CLI.hpp>

namespace clearstep::cli {

/** Registers `clearstep model`; the callback stores its exit code in *exit_code. */
void addModelCommand(CLI::App& app, int* exit_code);

}  // namespace clearstep::cli
