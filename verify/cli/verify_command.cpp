// `clearstep verify`: certify a plan file (ours, or imported from CSV) and print a summary.
#include "verify_command.h"

#include "robot_options.h"

#include <clearstep/planner/plan_io.h>
#include <clearstep/reports/json_report.h>
#include <clearstep/reports/report_directory.h>
#include <clearstep/verify/verify.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <utility>

namespace clearstep::cli {

namespace {

struct VerifyArgs {
  RobotOptions robot;
  std::string plan;
  bool csv = false;
  std::string obstacle;
  double obstacle_x = std::numeric_limits<double>::quiet_NaN();
  std::string json;
  std::string report_dir;
  VerifyOptions options;
};

}  // namespace

int exitCodeOf(Verdict v) {
  switch (v) {
    case Verdict::CertifiedSafe:
      return kSafe;
    case Verdict::Unsafe:
      return kUnsafe;
    case Verdict::Unknown:
      return kUnknown;
  }
  return kInternalError;
}

namespace {

void printViolation(std::ostream& out, const char* label, const Violation& v) {
  out << "  " << label << ": " << toString(v.kind) << "  " << v.a
      << (v.b.empty() ? "" : " / " + v.b) << "  t = " << std::setprecision(4) << v.t << " s";
  if (v.kind == CheckKind::Obstacle || v.kind == CheckKind::SelfCollision ||
      v.kind == CheckKind::Floor)
    out << "  distance " << std::setprecision(5) << v.signed_distance * 1000 << " mm"
        << (v.decided_exactly ? " (exact)" : "");
  else
    out << "  beyond limit by " << std::setprecision(5) << v.amount;
  if (!v.detail.empty()) out << "  [" << v.detail << "]";
  out << "\n";
}

}  // namespace

void printVerifySummary(const VerificationReport& r, const Plan& plan, double seconds) {
  std::ostream& out = std::cout;
  out << std::fixed;
  out << "verdict: " << toString(r.verdict) << "\n  " << r.summary << "\n";
  out << std::setprecision(3) << "plan: " << plan.robot() << ", " << plan.waypoints().size()
      << " waypoints, " << r.duration << " s; " << r.pairs.size() << " pairs, certified fraction "
      << std::setprecision(6) << r.certified_fraction << "\n";
  if (r.first_violation) printViolation(out, "first", *r.first_violation);
  if (r.worst_violation) printViolation(out, "worst", *r.worst_violation);
  if (!r.undecided.empty()) printViolation(out, "undecided", r.undecided.front());
  std::vector<const PairResult*> closest;
  for (const PairResult& p : r.pairs) closest.push_back(&p);
  // Measured pairs first (closest first), then those with a lower bound only.
  std::sort(closest.begin(), closest.end(), [](const PairResult* a, const PairResult* b) {
    if ((a->queries == 0) != (b->queries == 0)) return a->queries != 0;
    return a->min_distance - a->margin < b->min_distance - b->margin;
  });
  out << "closest pairs (min distance at a queried instant; '>=' a lower bound where no mesh "
         "distance was measured):\n";
  for (std::size_t i = 0; i < std::min<std::size_t>(8, closest.size()); ++i) {
    const PairResult& p = *closest[i];
    out << "  " << std::left << std::setw(15) << toString(p.kind) << std::setw(34)
        << (p.a + " / " + p.b) << std::right << (p.queries == 0 ? ">=" : "  ")
        << std::setprecision(2) << std::setw(7) << p.min_distance * 1000
        << " mm at t = " << std::setprecision(3) << p.t_min << " s  (margin "
        << std::setprecision(1) << p.margin * 1000 << " mm, certified " << std::setprecision(4)
        << p.certified_fraction << ")\n";
  }
  out << "exact tie-break: " << r.exact.queries << " queries, " << r.exact.disagreements
      << " FCL/CGAL disagreements\n";
  if (!r.sagittal.empty()) {
    out << "sagittal 2D vs 3D (safe/safe, unsafe/unsafe, 2D-safe-3D-unsafe, 2D-unsafe-3D-safe):\n";
    for (const SagittalConfusion& s : r.sagittal)
      out << "  " << std::left << std::setw(14) << s.part << std::right << std::setw(8)
          << s.both_safe << std::setw(8) << s.both_unsafe << std::setw(8) << s.safe2d_unsafe3d
          << std::setw(8) << s.unsafe2d_safe3d << "\n";
  }
  out << std::setprecision(1) << "balance: min CoM margin " << r.min_com_margin * 1000
      << " mm, min ZMP margin " << r.min_zmp_margin * 1000 << " mm over " << r.samples
      << " samples\n";
  out << std::setprecision(3) << "verified in " << seconds << " s\n";
}

void addVerifyOptions(CLI::App& cmd, VerifyOptions& o, const std::string& prefix) {
  cmd.add_option("--" + prefix + "margin", o.obstacle_margin_m,
                 "Required link-obstacle clearance, m")
      ->capture_default_str();
  cmd.add_option("--self-margin", o.self_margin_m, "Required link-link clearance, m")
      ->capture_default_str();
  cmd.add_option("--" + prefix + "floor-tolerance", o.floor_tolerance_m,
                 "Allowed contact depth of a non-stance link with the floor, m")
      ->capture_default_str();
  cmd.add_option("--sample-period", o.sample_period_s, "Period of the sampled checks, s")
      ->capture_default_str();
  cmd.add_option("--ambiguity-band", o.ambiguity_band_m,
                 "Distances this close to a margin are re-decided exactly (CGAL), m")
      ->capture_default_str();
  cmd.add_option("--max-depth", o.max_bisection_depth,
                 "Bisection depth limit; deeper intervals are reported unknown")
      ->capture_default_str();
  cmd.add_option("--" + prefix + "balance-margin", o.balance_margin_m,
                 "Required CoM/ZMP margin inside the support polygon, m")
      ->capture_default_str();
  cmd.add_option("--threads", o.threads, "Worker threads")->capture_default_str();
  cmd.add_option("--max-samples", o.max_samples,
                 "Refuse plans needing more samples than this (duration / sample period)")
      ->capture_default_str();
  cmd.add_option("--max-queries", o.max_queries,
                 "Work budget: at most this many distance queries per thread; what is left "
                 "unfinished is undecided (verdict unknown)")
      ->capture_default_str();
  cmd.add_flag("--allow-missing-joints", o.allow_missing_joints,
               "Hold model joints the plan does not list at 0 (default: such a plan is bad input)");
}

void writeVerifyOutputs(const VerificationReport& report, const ReportInput& input,
                        const std::string& json, const std::string& report_dir) {
  if (!json.empty()) {
    writeFileAtomically(json, reportToJson(report));
    std::cout << "report: " << json << "\n";
  }
  if (!report_dir.empty()) {
    writeReportDirectory(report_dir, input);
    std::cout << "report: " << report_dir << "/index.html\n";
  }
}

void addVerifyCommand(CLI::App& app, int* exit_code) {
  auto a = std::make_shared<VerifyArgs>();
  CLI::App* cmd = app.add_subcommand(
      "verify",
      "Certify a plan in continuous time: every link against the obstacle, the floor and the "
      "other links, joint limits, balance, stance contact, kinematic consistency, and the 2D "
      "sagittal cross-check. Exit code 0 certified safe, 1 unsafe, 3 unknown.");
  cmd->add_option("plan", a->plan, "Plan file (JSON from `clearstep plan`, or CSV with --csv)")
      ->required();
  addRobotOptions(*cmd, a->robot);
  cmd->add_flag(
      "--csv", a->csv,
      "The plan is CSV (t, base_x..base_qz, one column per joint; see planner/README.md)");
  cmd->add_option("--obstacle", a->obstacle,
                  "Obstacle JSON file; overrides the one the plan records (required with --csv)");
  CLI::Option* obstacle_x = cmd->add_option(
      "--obstacle-x", a->obstacle_x,
      "x of the obstacle's near face, m (overrides the plan's; required with --csv)");
  addVerifyOptions(*cmd, a->options, "");
  cmd->add_option("--json", a->json, "Write the full report as JSON to this file");
  cmd->add_option("--report", a->report_dir,
                  "Write the safety report into this directory: index.html (self-contained), "
                  "samples.csv, pairs.csv, violations.csv, report.json, junit.xml "
                  "(see reports/README.md)");
  cmd->callback([a, exit_code, obstacle_x] {
    // Given explicitly, a non-finite value is an error, not "use the plan's".
    if (obstacle_x->count() > 0 && !std::isfinite(a->obstacle_x))
      throw std::invalid_argument("verify: --obstacle-x " + obstacle_x->as<std::string>() +
                                  " must be a finite number of metres");
    a->options.validate();
    const LoadedRobot robot = loadSelectedRobot(a->robot);
    if (!robot.profile)
      throw std::runtime_error("verify: the robot has no profile; give --profile FILE.json");
    Plan plan = a->csv ? importPlanCsv(a->plan, robot.model, *robot.profile) : readPlan(a->plan);
    if (!a->obstacle.empty()) plan.obstacle = readObstacle(a->obstacle);
    if (std::isfinite(a->obstacle_x)) plan.obstacle_x = a->obstacle_x;
    const auto start = std::chrono::steady_clock::now();
    // A plan that does not fit the robot (joint names, robot name, duration) or records no
    // obstacle: name the file, since these messages come from past the reader.
    const auto [scene, report] = [&] {
      try {
        Scene s = sceneFromPlan(plan);
        VerificationReport r = verify(plan, robot.model, *robot.profile, s, a->options);
        return std::make_pair(std::move(s), std::move(r));
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument("verify: " + a->plan + ": " + e.what());
      }
    }();
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    printVerifySummary(report, plan, seconds);
    writeVerifyOutputs(report,
                       ReportInput{report, plan, robot.model, *robot.profile, scene,
                                   "clearstep verify " + a->plan},
                       a->json, a->report_dir);
    *exit_code = exitCodeOf(report.verdict);
  });
}

}  // namespace clearstep::cli
