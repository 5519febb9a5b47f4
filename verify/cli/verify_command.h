#pragma once
#include <CLI/CLI.hpp>

namespace clearstep::cli {

/** Registers `clearstep verify`; the callback stores its exit code in *exit_code. */
void addVerifyCommand(CLI::App& app, int* exit_code);

}  // namespace clearstep::cli
