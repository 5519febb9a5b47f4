#pragma once
/** @file The CI gate: a committed suite of scenarios, run and compared with a committed baseline.
 *
 * ## Suite (`clearstep-gate-suite/1`, JSON)
 *
 *     { "schema": "clearstep-gate-suite/1",
 *       "clearance_drop_threshold_m": 0.002,
 *       "repair": false,
 *       "scenarios": [ { "name": "paper_50x150", "depth": 0.05, "height": 0.15,
 *                        "width": 1.0, "why": "the paper's experiment" }, ... ] }
 *
 * `width` is optional (1.0 m), `why` is free text. Names are unique.
 *
 * ## Baseline (`clearstep-gate-baseline/1`, JSON)
 *
 *     { "schema": "clearstep-gate-baseline/1",
 *       "results": [ { "name": ..., "outcome": "certified-safe", "min_clearance_m": 0.0031 } ] }
 *
 * ## What fails the gate (compareWithBaseline)
 *
 * - an outcome worse than the baseline's, in the order certified-safe > infeasible > unknown >
 *   unsafe (an obstacle the planner used to refuse and now plans unsafely is worse; one it used to
 *   plan safely and now refuses is worse too);
 * - a new `unknown` (the baseline's was not unknown);
 * - a minimum clearance (distance - margin) lower than the baseline's by more than
 *   clearance_drop_threshold_m, when both have one;
 * - a suite scenario missing from the baseline (the baseline must be updated deliberately).
 *
 * Improvements and small changes are listed but do not fail.
 */
#include <clearstep/reports/sweep.h>

#include <string>
#include <vector>

namespace clearstep {

/** The suite file. */
struct GateSuite {
  std::vector<Scenario> scenarios;
  std::vector<std::string> why;  ///< per scenario (may be empty strings)
  double clearance_drop_threshold_m = 0.002;
  bool repair = false;
};

/** @throws std::invalid_argument ("readGateSuite(): PATH: ...") naming the field and value on a
 *  missing file, bad JSON, unknown schema, a duplicate or empty name, or an invalid obstacle. */
GateSuite readGateSuite(const std::string& path);

/** One baseline entry. */
struct GateBaselineEntry {
  std::string name;
  Outcome outcome = Outcome::Unknown;
  double min_clearance = 0;  ///< m; NaN when the scenario had no plan
};

/** @throws std::invalid_argument ("readGateBaseline(): PATH: ...") like readGateSuite(). */
std::vector<GateBaselineEntry> readGateBaseline(const std::string& path);

/** The baseline JSON text for these results (what --update-baseline writes). */
std::string gateBaselineJson(const std::vector<ScenarioResult>& results);

/** One scenario against its baseline. */
struct GateFinding {
  std::string name;
  bool fails = false;   ///< this finding fails the gate
  std::string message;  ///< e.g. "outcome certified-safe -> unsafe"; empty when unchanged
};

/** The comparison (file doc): one finding per suite scenario, in suite order. */
std::vector<GateFinding> compareWithBaseline(const std::vector<ScenarioResult>& results,
                                             const std::vector<GateBaselineEntry>& baseline,
                                             double clearance_drop_threshold_m);

/** JUnit XML for CI, mirroring the gate: one test case per scenario (classname
 *  "clearstep.gate"); a finding that fails the gate is a <failure> (an <error> when it is a new
 *  `unknown`) whose message says what got worse; anything else passes, its outcome, clearance
 *  and reason in <system-out> and <properties>. All text is escaped. */
std::string gateJunitXml(const std::vector<ScenarioResult>& results,
                         const std::vector<GateFinding>& findings);

}  // namespace clearstep
