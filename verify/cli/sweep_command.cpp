// `clearstep sweep`, `clearstep merge` and `clearstep gate`: many scenarios at once.
#include "sweep_command.h"

#include "plan_command.h"
#include "robot_options.h"
#include "verify_command.h"

#include <clearstep/geometry/atomic_file.h>
#include <clearstep/reports/gate.h>
#include <clearstep/reports/sweep.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>

namespace clearstep::cli {

namespace {

namespace fs = std::filesystem;

int defaultJobs() { return static_cast<int>(std::max(1u, std::thread::hardware_concurrency())); }

/** "12:03" style duration. */
std::string clock(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  std::ostringstream out;
  if (s >= 3600)
    out << s / 3600 << ":" << std::setw(2) << std::setfill('0') << (s / 60) % 60;
  else
    out << s / 60;
  out << ":" << std::setw(2) << std::setfill('0') << s % 60;
  return out.str();
}

/** Runs the scenarios with a progress bar and an ETA on stderr (one line per scenario when
 *  stderr is not a terminal). */
std::vector<ScenarioResult> runWithProgress(const std::vector<Scenario>& scenarios,
                                            const LoadedRobot& robot,
                                            const FeasibilityLookup& lookup,
                                            ScenarioOptions options, bool quiet) {
  const auto start = std::chrono::steady_clock::now();
  if (!quiet) {
    options.progress = [start](std::size_t done, std::size_t total, const ScenarioResult& r) {
      const double elapsed =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const double eta = elapsed / static_cast<double>(done) * static_cast<double>(total - done);
      const int width = 30;
      const int filled = static_cast<int>(width * done / std::max<std::size_t>(total, 1));
      std::cerr << "[" << std::string(filled, '#') << std::string(width - filled, '.') << "] "
                << done << "/" << total << "  elapsed " << clock(elapsed) << "  ETA " << clock(eta)
                << "  " << r.name << ": " << toString(r.outcome) << "\n";
    };
  }
  return runScenarios(scenarios, robot.model, *robot.profile, lookup, options);
}

std::vector<std::pair<double, double>> boundaryOf(const FeasibilityLookup& lookup) {
  std::vector<std::pair<double, double>> b;
  const int n = 60;
  for (int i = 0; i <= n; ++i) {
    const double w = lookup.min_depth + (lookup.max_depth - lookup.min_depth) * i / n;
    b.emplace_back(w, lookup.h_max(w));
  }
  return b;
}

void writeSweepOutputs(const std::string& dir, const std::vector<ScenarioResult>& results,
                       const std::vector<std::pair<double, double>>& boundary,
                       const std::string& title) {
  fs::create_directories(dir);
  const std::string csv = (fs::path(dir) / "sweep.csv").string();
  const std::string html = (fs::path(dir) / "index.html").string();
  writeFileAtomically(csv, sweepCsv(results));
  writeFileAtomically(html, safetyMapHtml(results, boundary, title));
  std::size_t counts[4] = {0, 0, 0, 0};
  for (const ScenarioResult& r : results) ++counts[static_cast<int>(r.outcome)];
  std::cout << results.size() << " scenarios: " << counts[0] << " certified-safe, " << counts[3]
            << " unsafe, " << counts[2] << " unknown, " << counts[1] << " infeasible\n"
            << "sweep: " << csv << "\nsafety map: " << html << "\n";
}

struct RunArgs {
  RobotOptions robot;
  PlannerArgs planner;
  ScenarioOptions scenario;
  bool no_repair = false;
  bool quiet = false;
};

void addRunOptions(CLI::App& cmd, RunArgs& a) {
  addRobotOptions(cmd, a.robot);
  addPlannerOptions(cmd, a.planner, false);
  addVerifyOptions(cmd, a.scenario.repair.verify, "verify-");
  cmd.add_flag("--no-repair", a.no_repair, "One plan + verify round per scenario, no repair");
  cmd.add_option("--repair-step", a.scenario.repair.step_reduction_m,
                 "Step length shrink per repair attempt, m")
      ->capture_default_str();
  cmd.add_option("--repair-waist", a.scenario.repair.waist_lowering_m,
                 "Waist lowering per repair attempt, m")
      ->capture_default_str();
  cmd.add_option("--repair-attempts", a.scenario.repair.max_attempts,
                 "At most this many plan + verify rounds per scenario")
      ->capture_default_str();
  a.scenario.jobs = defaultJobs();
  cmd.add_option("--jobs", a.scenario.jobs,
                 "Scenarios run in parallel (threads sharing one robot model; default: all cores)")
      ->check(CLI::PositiveNumber);
  cmd.add_flag("--quiet", a.quiet, "No progress output");
}

/** The robot, the lookup and the final scenario options of a run. */
struct Prepared {
  LoadedRobot robot;
  FeasibilityLookup lookup;
  ScenarioOptions options;
};

Prepared prepare(const RunArgs& a, const char* command) {
  ScenarioOptions options = a.scenario;
  options.repair.planner = plannerOptions(a.planner);
  options.repair_enabled = !a.no_repair;
  options.repair.validate();
  LoadedRobot robot = loadSelectedRobot(a.robot);
  if (!robot.profile)
    throw std::runtime_error(std::string(command) +
                             ": the robot has no profile; give --profile FILE.json");
  std::string table;
  FeasibilityLookup lookup = loadFeasibilityLookup(a.planner, robot, &table);
  return {std::move(robot), std::move(lookup), std::move(options)};
}

}  // namespace

void addSweepCommands(CLI::App& app, int* exit_code) {
  {
    struct SweepArgs {
      RunArgs run;
      std::string depths = "0.01:0.30:0.01", heights = "0.02:0.30:0.01", shard, out;
      double width = 1.0;
    };
    auto a = std::make_shared<SweepArgs>();
    a->run.planner.command = "sweep";
    CLI::App* cmd = app.add_subcommand(
        "sweep",
        "Plan, verify and repair every obstacle of a depth x height grid; writes OUT/sweep.csv "
        "(columns in reports/README.md) and OUT/index.html (the safety map with the feasibility "
        "boundary h_max(w)). --shard i/N runs every N-th scenario from the i-th, for splitting a "
        "grid across machines; join the shards with `clearstep merge`. Exit code 0 when it ran "
        "(whatever the verdicts), 2 bad input.");
    cmd->add_option("--depths", a->depths, "Depths w, m: FIRST:LAST:STEP or one value")
        ->capture_default_str();
    cmd->add_option("--heights", a->heights, "Heights h, m: FIRST:LAST:STEP or one value")
        ->capture_default_str();
    cmd->add_option("--width", a->width, "Obstacle width b along y, m")->capture_default_str();
    cmd->add_option("--shard", a->shard, "Run only shard i of N (1 <= i <= N), e.g. 3/8");
    cmd->add_option("-o,--out", a->out, "Output directory")->required();
    addRunOptions(*cmd, a->run);
    cmd->callback([a, exit_code] {
      std::vector<Scenario> grid = obstacleGrid(parseRange(a->depths, "--depths"),
                                                parseRange(a->heights, "--heights"), a->width);
      std::string title = "clearstep sweep";
      if (!a->shard.empty()) {
        const auto [i, n] = parseShard(a->shard);
        grid = shardOf(grid, i, n);
        title += " (shard " + a->shard + ")";
      }
      const Prepared p = prepare(a->run, "sweep");
      std::cerr << "sweep: " << grid.size() << " scenarios on " << p.options.jobs << " threads\n";
      const std::vector<ScenarioResult> results =
          runWithProgress(grid, p.robot, p.lookup, p.options, a->run.quiet);
      writeSweepOutputs(a->out, results, boundaryOf(p.lookup), title);
      *exit_code = kSafe;
    });
  }
  {
    struct MergeArgs {
      RobotOptions robot;
      std::vector<std::string> parts;
      std::string feasibility, out;
    };
    auto a = std::make_shared<MergeArgs>();
    CLI::App* cmd = app.add_subcommand(
        "merge",
        "Join sweep shards (their sweep.csv files) into one sweep: OUT/sweep.csv and "
        "OUT/index.html. Every scenario once; two shards that disagree about one are an error. "
        "Exit code 0 merged, 2 bad input.");
    cmd->add_option("parts", a->parts, "sweep.csv files of the shards")->required();
    cmd->add_option("-o,--out", a->out, "Output directory")->required();
    addRobotOptions(*cmd, a->robot);
    cmd->add_option("--feasibility", a->feasibility,
                    "Feasibility table for the boundary line (default: feasibility.json beside "
                    "the URDF)");
    cmd->callback([a, exit_code] {
      std::vector<std::vector<ScenarioResult>> parts;
      for (const std::string& path : a->parts) parts.push_back(readSweepCsv(path));
      const std::vector<ScenarioResult> merged = mergeSweeps(parts);
      PlannerArgs planner;
      planner.command = "merge";
      planner.feasibility = a->feasibility;
      const LoadedRobot robot = loadSelectedRobot(a->robot);
      std::string table;
      const FeasibilityLookup lookup = loadFeasibilityLookup(planner, robot, &table);
      writeSweepOutputs(a->out, merged, boundaryOf(lookup),
                        "clearstep sweep (" + std::to_string(a->parts.size()) + " shards merged)");
      *exit_code = kSafe;
    });
  }
  {
    struct GateArgs {
      RunArgs run;
      std::string suite, baseline, junit, out;
      bool update = false;
    };
    auto a = std::make_shared<GateArgs>();
    a->run.planner.command = "gate";
    CLI::App* cmd = app.add_subcommand(
        "gate",
        "The CI gate: run the committed suite of scenarios and compare with the committed "
        "baseline; fails (exit code 1) when an outcome gets worse, a new unknown appears, a "
        "minimum clearance drops by more than the suite's threshold, or a scenario is missing "
        "from the baseline (reports/include/clearstep/reports/gate.h). --update-baseline "
        "rewrites the baseline and prints what changed (exit code 0).");
    cmd->add_option("--suite", a->suite, "Suite file (clearstep-gate-suite/1)")->required();
    cmd->add_option("--baseline", a->baseline, "Baseline file (clearstep-gate-baseline/1)")
        ->required();
    cmd->add_option("--junit", a->junit, "Write JUnit XML here (one test case per scenario)");
    cmd->add_option("-o,--out", a->out, "Also write the sweep CSV and safety map here");
    cmd->add_flag("--update-baseline", a->update, "Rewrite the baseline with this run's results");
    addRunOptions(*cmd, a->run);
    cmd->callback([a, exit_code] {
      const GateSuite suite = readGateSuite(a->suite);
      const bool have_baseline = fs::exists(a->baseline);
      if (!have_baseline && !a->update)
        throw std::runtime_error("gate: no baseline at " + a->baseline +
                                 " (create it with --update-baseline)");
      const std::vector<GateBaselineEntry> baseline =
          have_baseline ? readGateBaseline(a->baseline) : std::vector<GateBaselineEntry>{};
      RunArgs run = a->run;
      if (!suite.repair) run.no_repair = true;
      const Prepared p = prepare(run, "gate");
      std::cerr << "gate: " << suite.scenarios.size() << " scenarios on " << p.options.jobs
                << " threads\n";
      const std::vector<ScenarioResult> results =
          runWithProgress(suite.scenarios, p.robot, p.lookup, p.options, run.quiet);
      const std::vector<GateFinding> findings =
          compareWithBaseline(results, baseline, suite.clearance_drop_threshold_m);
      std::size_t failing = 0, changed = 0;
      for (std::size_t i = 0; i < results.size(); ++i) {
        const ScenarioResult& r = results[i];
        const GateFinding& f = findings[i];
        failing += f.fails;
        changed += !f.message.empty();
        const char* label = f.message.empty() ? "ok   "
                            : a->update       ? "new  "
                            : f.fails         ? "FAIL "
                                              : "note ";
        std::cout << label << std::left << std::setw(28) << r.name << std::setw(15)
                  << toString(r.outcome);
        if (std::isfinite(r.min_clearance))
          std::cout << std::right << std::fixed << std::setprecision(2) << std::setw(8)
                    << r.min_clearance * 1000 << " mm";
        if (!f.message.empty()) std::cout << "  " << f.message;
        std::cout << "\n";
      }
      if (!a->junit.empty()) {
        writeFileAtomically(a->junit, gateJunitXml(results, findings));
        std::cout << "junit: " << a->junit << "\n";
      }
      if (!a->out.empty())
        writeSweepOutputs(a->out, results, boundaryOf(p.lookup), "clearstep gate");
      if (a->update) {
        writeFileAtomically(a->baseline, gateBaselineJson(results));
        std::cout << "gate: baseline " << a->baseline << " rewritten (" << changed
                  << " scenarios changed)\n";
        *exit_code = kSafe;
        return;
      }
      std::cout << "gate: " << (failing ? "FAILED" : "passed") << ": " << results.size()
                << " scenarios, " << failing << " failing, " << changed - failing
                << " other changes\n";
      *exit_code = failing ? kUnsafe : kSafe;
    });
  }
}

}  // namespace clearstep::cli
