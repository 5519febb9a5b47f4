#pragma once
#include "robot_options.h"

#include <clearstep/planner/feasibility_lookup.h>
#include <clearstep/planner/obstacle.h>
#include <clearstep/planner/step_over_planner.h>

#include <CLI/CLI.hpp>

#include <iosfwd>
#include <limits>
#include <string>

namespace clearstep::cli {

/** The obstacle and every planner option, as given on a command line (`plan`, `repair`). */
struct PlannerArgs {
  std::string command = "plan";  ///< names the command in error messages
  std::string obstacle_file;
  double depth = std::numeric_limits<double>::quiet_NaN();
  double height = std::numeric_limits<double>::quiet_NaN();
  double width = 1.0;
  std::string feasibility;
  double margin = std::numeric_limits<double>::quiet_NaN();
  std::string swing = "right";
  std::string knots = "chord";
  std::string p0 = toString(P0Policy::WhenWaistMovesLittle);
  std::string phase3_start = "table";
  bool no_foot_roll = false;
  bool no_lift_follows_foot = false;
  bool no_shank_gap = false;
  bool no_sagittal_meshes = false;
  bool all_balance_joints = false;
  // Angles on the command line in degrees.
  double sole_tolerance_deg = 0, ankle_margin_deg = 0, max_sole_deg = 0, min_knee_deg = 0,
         waist_yaw_deg = 0, limit_margin_deg = 0, max_deviation_deg = 0;
  StepOverOptions options;
};

/** Registers --feasibility and every StepOverOptions field, each with its default in --help,
 *  and, when `with_obstacle`, the obstacle options (--obstacle, --depth, --height, --width). */
void addPlannerOptions(CLI::App& cmd, PlannerArgs& args, bool with_obstacle);
/** The planner options the command line gave. @throws std::invalid_argument on bad values. */
StepOverOptions plannerOptions(const PlannerArgs& args);
/** The obstacle the command line gave (a file or --depth/--height). @throws on bad input. */
Obstacle selectedObstacle(const PlannerArgs& args);
/** Reads the feasibility table (--feasibility, else feasibility.json beside the URDF) and stores
 *  its path in *table_path. @throws std::runtime_error when there is none. */
FeasibilityLookup loadFeasibilityLookup(const PlannerArgs& args, const LoadedRobot& robot,
                                        std::string* table_path);
/** Prints the planner's numbers next to the paper's anchors, and its log. */
void printPlanResult(std::ostream& out, const PlanResult& r, const Obstacle& obstacle,
                     const StepOverOptions& o, const std::string& table);

/** Registers `clearstep plan`: plan the step over a box (planner/step_over_planner.h), write the
 *  plan with writePlan() and print the key parameters next to the paper's anchors and the
 *  planner's log. Exit code 0 planned, 1 infeasible (the reason is printed), 2 bad input. The
 *  callback stores its exit code in *exit_code. */
void addPlanCommand(CLI::App& app, int* exit_code);

}  // namespace clearstep::cli
