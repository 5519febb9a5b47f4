#pragma once
/** @file Scenarios, sweeps over obstacle grids, shards and their merge, and the safety map.
 *
 * A scenario is one obstacle. Running it means repair() (verify/repair.h): plan, verify, and,
 * unless repair is off, shrink the step or lower the waist until certified or no change is left.
 * Its outcome is the final verdict, or `infeasible` when the planner found no plan at all.
 *
 * ## Sweep CSV (`clearstep-sweep/1`)
 *
 * The first line is `# clearstep-sweep/1`, the second the header, then one row per scenario in
 * grid order (depth-major):
 *
 * | column              | meaning                                                            |
 * |---------------------|--------------------------------------------------------------------|
 * | name                | scenario name, e.g. `w050_h150` (depth and height in mm)           |
 * | depth_m, height_m, width_m | the obstacle                                                |
 * | outcome             | certified-safe, unsafe, unknown or infeasible                      |
 * | step_length_m       | the final plan's s_l (empty when infeasible)                       |
 * | waist_height_m      | the final plan's waist height (empty when infeasible)              |
 * | obstacle_x_m        | the obstacle's near face (empty when infeasible)                   |
 * | min_clearance_m     | smallest (distance - margin), queried obstacle/self pairs (empty: no
 * plan)| | certified_fraction  | the final report's (empty: no plan) | | attempts            | plan
 * + verify rounds                                               | | seconds             | wall time
 * of the scenario                                          | | reason              | the planner's
 * reason (infeasible) or the verifier's summary        |
 *
 * Numbers are written in their shortest round-trip form with '.' whatever the locale, so a file
 * read back gives the same doubles.
 */
#include <clearstep/geometry/profile.h>
#include <clearstep/geometry/robot_model.h>
#include <clearstep/planner/feasibility_lookup.h>
#include <clearstep/planner/obstacle.h>
#include <clearstep/verify/repair.h>

#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace clearstep {

/** One obstacle to plan, verify and repair. */
struct Scenario {
  std::string name;
  Obstacle obstacle;
};

/** A scenario's outcome, best first. */
enum class Outcome { CertifiedSafe, Infeasible, Unknown, Unsafe };
/** "certified-safe", "infeasible", "unknown", "unsafe". */
const char* toString(Outcome outcome);
/** Inverse of toString(Outcome). @throws std::invalid_argument naming the text otherwise. */
Outcome outcomeFromString(const std::string& text);

/** What a scenario gave (plain data; what the sweep CSV holds). */
struct ScenarioResult {
  std::string name;
  Obstacle obstacle;
  Outcome outcome = Outcome::Unknown;
  double step_length = std::numeric_limits<double>::quiet_NaN();    ///< m
  double waist_height = std::numeric_limits<double>::quiet_NaN();   ///< m
  double obstacle_x = std::numeric_limits<double>::quiet_NaN();     ///< m
  double min_clearance = std::numeric_limits<double>::quiet_NaN();  ///< min (distance - margin), m
  double certified_fraction = std::numeric_limits<double>::quiet_NaN();
  int attempts = 0;
  double seconds = 0;
  std::string reason;
};

/** Options of runScenarios(). */
struct ScenarioOptions {
  RepairOptions repair;        ///< planner and verifier options, repair steps
  bool repair_enabled = true;  ///< false: one plan + verify round, no repair
  int jobs = 1;                ///< worker threads over scenarios (one shared robot model)
  /** Called after each scenario, from the worker that ran it, serialised by a mutex: the number
   *  done so far, the total, and the result. May be empty. */
  std::function<void(std::size_t done, std::size_t total, const ScenarioResult&)> progress;
};

/** Runs one scenario. @throws std::invalid_argument on bad input (see repair()). */
ScenarioResult runScenario(const Scenario& scenario, const RobotModel& model,
                           const RobotProfile& profile, const FeasibilityLookup& lookup,
                           const ScenarioOptions& options);

/** Runs the scenarios on options.jobs threads; results in the scenarios' order.
 *  @throws the first exception a scenario threw (after the workers stopped). */
std::vector<ScenarioResult> runScenarios(const std::vector<Scenario>& scenarios,
                                         const RobotModel& model, const RobotProfile& profile,
                                         const FeasibilityLookup& lookup,
                                         const ScenarioOptions& options);

/** Values FIRST, FIRST + STEP, ... up to LAST (inclusive within STEP * 1e-9) from
 *  "FIRST:LAST:STEP", or a single value "V". `option` names the option in errors.
 *  @throws std::invalid_argument naming the option and the text on a malformed range,
 *  a non-positive step, LAST < FIRST, a non-finite value or more than 100000 values. */
std::vector<double> parseRange(const std::string& text, const std::string& option);

/** The depth x height grid, depth-major, named "wDDD_hHHH" (mm, rounded). Width b = `width`. */
std::vector<Scenario> obstacleGrid(const std::vector<double>& depths,
                                   const std::vector<double>& heights, double width = 1.0);

/** Parses "i/N" (1 <= i <= N). @throws std::invalid_argument otherwise. */
std::pair<int, int> parseShard(const std::string& text);

/** Shard i of N (1-based): every N-th scenario starting at i-1, so shards are balanced over the
 *  grid and their union, in any order, is the whole grid exactly once. */
std::vector<Scenario> shardOf(const std::vector<Scenario>& scenarios, int index, int count);

/** The sweep CSV text (file doc). */
std::string sweepCsv(const std::vector<ScenarioResult>& results);

/** Parses sweep CSV text; `label` names the source in errors.
 *  @throws std::invalid_argument naming the label, the line and the column on a missing or
 *  unknown schema line, a wrong header, a ragged row, a bad number or outcome. */
std::vector<ScenarioResult> parseSweepCsv(const std::string& text, const std::string& label);

/** Reads a sweep CSV file. @throws std::runtime_error when it cannot be read; as
 *  parseSweepCsv() otherwise. */
std::vector<ScenarioResult> readSweepCsv(const std::string& path);

/** Joins shards: every scenario once, sorted by (depth, height). A scenario in two parts with
 *  the same result is kept once.
 *  @throws std::invalid_argument naming the scenario when two parts disagree about it. */
std::vector<ScenarioResult> mergeSweeps(const std::vector<std::vector<ScenarioResult>>& parts);

/** A self-contained HTML page: the safety map over depth x height (one cell per scenario,
 *  coloured by outcome, the minimum clearance as text), the feasibility boundary h_max(w)
 *  drawn over it (from `boundary`, (depth, h_max) pairs; may be empty), and a table of every
 *  row. Every input-derived string is escaped. */
std::string safetyMapHtml(const std::vector<ScenarioResult>& results,
                          const std::vector<std::pair<double, double>>& boundary,
                          const std::string& title);

}  // namespace clearstep
