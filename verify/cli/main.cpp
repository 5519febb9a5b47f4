// clearstep: plan and certify humanoid step-over motions. Exit codes (DESIGN.md): 0 certified
// safe / success, 1 unsafe, 2 usage or input error, 3 unknown, 4 internal error.
#include "feasibility_command.h"
#include "model_command.h"
#include "plan_command.h"
#include "repair_command.h"
#include "robot_options.h"
#include "sweep_command.h"
#include "verify_command.h"

#include <CLI/CLI.hpp>

#include <iostream>
#include <stdexcept>

int main(int argc, char** argv) {
  using namespace clearstep::cli;
  CLI::App app{"clearstep " CLEARSTEP_VERSION
               " - plan how a humanoid steps over a box and certify the plan in 3D.\n"
               "Exit codes: 0 safe/success, 1 unsafe, 2 usage or input error, 3 unknown "
               "(could not certify), 4 internal error."};
  app.require_subcommand(1);
  app.set_version_flag("--version", CLEARSTEP_VERSION);
  int exit_code = kInternalError;
  addModelCommand(app, &exit_code);
  addPlanCommand(app, &exit_code);
  addFeasibilityCommand(app, &exit_code);
  addVerifyCommand(app, &exit_code);
  addRepairCommand(app, &exit_code);
  addSweepCommands(app, &exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : kInputError;
  } catch (const std::invalid_argument& e) {
    std::cerr << "clearstep: error: " << e.what() << "\n";
    return kInputError;
  } catch (const std::out_of_range& e) {
    std::cerr << "clearstep: error: " << e.what() << "\n";
    return kInputError;
  } catch (const std::runtime_error& e) {
    std::cerr << "clearstep: error: " << e.what() << "\n";
    return kInputError;
  } catch (const std::exception& e) {
    std::cerr << "clearstep: internal error: " << e.what() << "\n";
    return kInternalError;
  }
  return exit_code;
}
