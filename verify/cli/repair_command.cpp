// `clearstep repair`: plan, verify, shrink the step or lower the waist, until certified.
#include "repair_command.h"

#include "plan_command.h"
#include "robot_options.h"
#include "verify_command.h"

#include <clearstep/geometry/atomic_file.h>
#include <clearstep/planner/plan_io.h>
#include <clearstep/verify/repair.h>
#include <clearstep/verify/scene.h>

#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>

namespace clearstep::cli {

namespace {

struct RepairArgs {
  RobotOptions robot;
  PlannerArgs planner;
  std::string out, json, report_dir;
  RepairOptions options;
};

std::string mm(double metres) {
  if (std::isnan(metres)) return "planner default";
  std::ostringstream s;
  s << std::fixed << std::setprecision(1) << metres * 1000 << " mm";
  return s.str();
}

void printAttempt(std::ostream& out, const RepairAttempt& a) {
  out << "attempt " << a.index << ": start s_l " << mm(a.start_step_length) << ", waist "
      << mm(a.start_waist_height) << ", 2D clearance " << mm(a.start_sagittal_clearance) << "\n";
  if (!a.planned) {
    out << "  planner: no plan (" << a.planner_reason << ")\n";
  } else {
    out << "  planned s_l " << mm(a.step_length) << ", waist " << mm(a.waist_height) << " -> "
        << toString(a.verdict) << ", min clearance " << mm(a.min_clearance)
        << " beyond the margins\n";
    if (!a.deciding_problem.empty()) out << "  deciding problem: " << a.deciding_problem << "\n";
  }
  out << "  change: " << a.change << std::endl;
}

}  // namespace

void addRepairCommand(CLI::App& app, int* exit_code) {
  auto a = std::make_shared<RepairArgs>();
  a->planner.command = "repair";
  CLI::App* cmd = app.add_subcommand(
      "repair",
      "Plan the step over a box, verify it, and while it is not certified shrink the step length "
      "(obstacle contacts, undecided cases; a link closer to the box than the margin also raises "
      "the "
      "planner's 2D clearance by the shortfall) or lower the waist (self-collision, floor, limits, "
      "balance) and plan again, until certified safe or no change is left (verify/repair.h). "
      "Writes the last plan and its reports. Exit code 0 certified safe, 1 unsafe or no plan, "
      "3 unknown, 2 bad input.");
  addRobotOptions(*cmd, a->robot);
  cmd->add_option("-o,--out", a->out, "Plan file to write (the last plan, clearstep-plan/1 JSON)");
  addPlannerOptions(*cmd, a->planner, true);
  addVerifyOptions(*cmd, a->options.verify, "verify-");
  cmd->add_option("--repair-step", a->options.step_reduction_m,
                  "Step length shrink per repair attempt, m")
      ->capture_default_str();
  cmd->add_option("--repair-waist", a->options.waist_lowering_m,
                  "Waist lowering per repair attempt, m")
      ->capture_default_str();
  cmd->add_option("--repair-clearance-slack", a->options.clearance_slack_m,
                  "An obstacle violation raises the planner's 2D clearance by the shortfall plus "
                  "this, m")
      ->capture_default_str();
  cmd->add_option("--repair-max-clearance", a->options.max_sagittal_clearance_m,
                  "Never raise the planner's 2D clearance above this, m")
      ->capture_default_str();
  cmd->add_option("--repair-attempts", a->options.max_attempts,
                  "At most this many plan + verify rounds")
      ->capture_default_str();
  cmd->add_option("--json", a->json, "Write the last plan's full report as JSON to this file");
  cmd->add_option(
      "--report", a->report_dir,
      "Write the last plan's safety report into this directory (see reports/README.md)");
  cmd->callback([a, exit_code] {
    RepairOptions options = a->options;
    options.planner = plannerOptions(a->planner);
    options.validate();
    const Obstacle obstacle = selectedObstacle(a->planner);
    const LoadedRobot robot = loadSelectedRobot(a->robot);
    if (!robot.profile)
      throw std::runtime_error("repair: the robot has no profile; give --profile FILE.json");
    std::string table_path;
    const FeasibilityLookup lookup = loadFeasibilityLookup(a->planner, robot, &table_path);
    options.on_attempt = [](const RepairAttempt& attempt) { printAttempt(std::cout, attempt); };
    const auto start = std::chrono::steady_clock::now();
    const RepairResult r = repair(obstacle, robot.model, *robot.profile, lookup, options);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::cout << "repair: " << r.reason << " (" << std::fixed << std::setprecision(1) << seconds
              << " s)\n";
    if (!r.plan) {
      *exit_code = kUnsafe;  // no plan at all
      return;
    }
    if (r.planner_result)
      printPlanResult(std::cout, *r.planner_result, obstacle, options.planner, table_path);
    printVerifySummary(*r.report, *r.plan, seconds);
    if (!a->out.empty()) {
      writePlan(*r.plan, a->out);
      std::cout << "plan: " << a->out << "\n";
    }
    const Scene scene = sceneFromPlan(*r.plan);
    writeVerifyOutputs(
        *r.report,
        ReportInput{*r.report, *r.plan, robot.model, *robot.profile, scene, "clearstep repair"},
        a->json, a->report_dir);
    *exit_code = exitCodeOf(r.report->verdict);
  });
}

}  // namespace clearstep::cli
