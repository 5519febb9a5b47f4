// `clearstep feasibility`: compute the feasibility table (planner/feasibility.h) and write it.
#include "feasibility_command.h"

#include "robot_options.h"

#include <clearstep/planner/feasibility.h>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>

namespace clearstep::cli {

namespace {

namespace fs = std::filesystem;

/** The paper's only published value: h_max(50 mm) = 242.1 mm (Guan, Neo, Yokoi, IROS 2005). */
constexpr double kPaperDepth = 0.05;
constexpr double kPaperHeight = 0.2421;

struct FeasibilityArgs {
  RobotOptions robot;
  std::string out;
  std::string depths = "0.01:0.30:0.01";
  int budget = 0;
  int jobs = 0;
  long seed = -1;  ///< -1: the default
  double clearance = FeasibilityOptions().clearance;
  double balance_margin = FeasibilityOptions().balance_margin;
  double min_knee_deg = FeasibilityOptions().min_knee_flexion * 180.0 / 3.14159265358979323846;
  int phase2_samples = FeasibilityOptions().phase2_samples;
  bool quiet = false;
};

double roundNano(double v) { return std::round(v * 1e9) / 1e9; }

double parseNumber(const std::string& s, const std::string& whole) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != s.size() || !std::isfinite(v))
    throw std::invalid_argument("parseDepthGrid(): '" + whole + "': '" + s + "' is not a number");
  return v;
}

std::string mm(double metres, int precision = 1) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(precision) << metres * 1000;
  return s.str();
}

/** Progress on stderr: a bar rewritten in place on a terminal, one line per depth otherwise. */
class ProgressBar {
 public:
  explicit ProgressBar(bool quiet) : quiet_(quiet), tty_(::isatty(STDERR_FILENO) != 0) {}

  void update(const FeasibilityProgress& p) {
    if (quiet_) return;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double eta = p.completed > 0 ? elapsed / p.completed * (p.total - p.completed) : 0.0;
    const int width = 30;
    const int filled = p.total > 0 ? width * p.completed / p.total : width;
    std::ostringstream line;
    line << "[" << std::string(static_cast<std::size_t>(filled), '#')
         << std::string(static_cast<std::size_t>(width - filled), ' ') << "] depth " << p.completed
         << "/" << p.total << "  w = " << mm(p.depth, 0) << " mm: h_max " << mm(p.h_max)
         << " mm  elapsed " << static_cast<long>(elapsed) << " s  ETA "
         << static_cast<long>(std::ceil(eta)) << " s";
    if (tty_)
      std::cerr << "\r" << line.str() << "\033[K" << (p.completed == p.total ? "\n" : "")
                << std::flush;
    else
      std::cerr << line.str() << "\n";
  }

 private:
  bool quiet_, tty_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

/** What differs between the table being replaced and the new one. */
void describeChanges(const std::string& path, const FeasibilityTable& now) {
  std::error_code ec;
  if (!fs::exists(path, ec)) {
    std::cout << "writing a new table " << path << "\n";
    return;
  }
  FeasibilityTable old;
  try {
    old = readFeasibilityTable(path);
  } catch (const std::exception& e) {
    std::cout << "replacing " << path << ", which could not be read as a table (" << e.what()
              << ")\n";
    return;
  }
  std::cout << "replacing " << path << ":";
  if (old.robot_name != now.robot_name)
    std::cout << " robot '" << old.robot_name << "' -> '" << now.robot_name << "';";
  const std::string old_options = feasibilityToJson(FeasibilityTable{"", "", old.options, {}, {}});
  const std::string new_options = feasibilityToJson(FeasibilityTable{"", "", now.options, {}, {}});
  std::cout << (old_options == new_options ? " options unchanged;" : " options changed;");
  int compared = 0, changed = 0;
  double worst = 0, worst_depth = 0;
  for (const FeasibilityRow& r : now.rows) {
    auto it = std::find_if(old.rows.begin(), old.rows.end(),
                           [&](const FeasibilityRow& o) { return o.depth == r.depth; });
    if (it == old.rows.end()) continue;
    ++compared;
    const double d = std::abs(it->h_max - r.h_max);
    if (d > 1e-9) ++changed;
    if (d > worst) {
      worst = d;
      worst_depth = r.depth;
    }
  }
  std::cout << " " << compared << " of " << now.rows.size()
            << " depths also in the old table, h_max changed at " << changed;
  if (changed > 0)
    std::cout << " (largest change " << mm(worst, 3) << " mm at w = " << mm(worst_depth, 0)
              << " mm)";
  std::cout << "\n";
}

void printTable(const FeasibilityTable& t) {
  std::ostream& out = std::cout;
  out << "  w[mm]  h_max[mm]  s[mm]  x_o[mm]  waist x,z end of phase 1 [mm]  binding phase"
      << "  phase-alone h_max 1/2/3 [mm]\n";
  for (const FeasibilityRow& r : t.rows) {
    out << std::setw(7) << mm(r.depth, 0) << std::setw(11) << mm(r.h_max) << std::setw(7)
        << mm(r.step_length, 0) << std::setw(9) << mm(r.obstacle_distance, 0) << std::setw(12)
        << mm(r.waist_x_end_phase1, 0) << "," << std::setw(4) << mm(r.waist_z_end_phase1, 0)
        << std::setw(21) << r.binding_phase << (r.repaired ? " (repaired)" : "          ");
    for (double p : r.phase_h_max)
      out << std::setw(7) << (std::isnan(p) ? std::string("-") : mm(p));
    out << "\n";
  }
}

void run(const FeasibilityArgs& args) {
  const LoadedRobot robot = loadSelectedRobot(args.robot);
  if (!robot.profile)
    throw std::runtime_error("feasibility: robot '" + robot.model.name() +
                             "' has no profile (give --profile): the analysis needs its legs, "
                             "feet and outline");
  FeasibilityOptions options;
  options.depths = parseDepthGrid(args.depths);
  if (args.budget > 0) {  // scales both stages from their defaults
    const FeasibilityOptions defaults;
    options.global_evaluations = args.budget;
    options.local_evaluations =
        std::max(1, static_cast<int>(static_cast<long>(args.budget) * defaults.local_evaluations /
                                     defaults.global_evaluations));
  }
  options.jobs = args.jobs;
  options.clearance = args.clearance;
  options.balance_margin = args.balance_margin;
  options.min_knee_flexion = args.min_knee_deg * 3.14159265358979323846 / 180.0;
  options.phase2_samples = args.phase2_samples;
  if (args.seed >= 0) options.seed = static_cast<unsigned>(args.seed);
  validateFeasibilityOptions(options);
  const std::string out_path =
      args.out.empty() ? (fs::path(robot.urdf_path).parent_path() / "feasibility.json").string()
                       : args.out;

  std::cout << "feasibility of " << robot.model.name() << " (" << robot.urdf_path << "), "
            << options.depths.size() << " depths, " << options.global_algorithm << " x "
            << options.global_restarts << " (" << options.global_evaluations << " evaluations) + "
            << options.local_algorithm << " (" << options.local_evaluations << ")\n";
  ProgressBar bar(args.quiet);
  const auto start = std::chrono::steady_clock::now();
  FeasibilityTable table =
      computeFeasibility(robot.model, *robot.profile, options,
                         [&bar](const FeasibilityProgress& p) { bar.update(p); });
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  table.generator = std::string("clearstep feasibility ") + CLEARSTEP_VERSION;

  printTable(table);
  int repaired = 0;
  for (const FeasibilityRow& r : table.rows) repaired += r.repaired ? 1 : 0;
  std::cout << std::fixed << std::setprecision(1) << "computed in " << seconds << " s; " << repaired
            << " row(s) taken from the deeper neighbour by the monotone repair\n";
  const double first = table.rows.front().depth, last = table.rows.back().depth;
  if (kPaperDepth >= first && kPaperDepth <= last) {
    const double h = table.hMax(kPaperDepth);
    std::cout << "h_max(" << mm(kPaperDepth, 0) << " mm) = " << mm(h) << " mm; paper (Guan, Neo, "
              << "Yokoi 2005, HRP-2): " << mm(kPaperHeight) << " mm";
    if (table.robot_name == "HRP2")
      std::cout << " (" << std::showpos << std::setprecision(1)
                << 100 * (h - kPaperHeight) / kPaperHeight << std::noshowpos << " %)";
    std::cout << "\n";
  }
  describeChanges(out_path, table);
  writeFeasibilityTable(table, out_path);
  std::cout << "wrote " << out_path << "\n";
}

}  // namespace

std::vector<double> parseDepthGrid(const std::string& text) {
  std::vector<double> out;
  if (text.find(':') != std::string::npos) {
    std::vector<std::string> parts;
    std::stringstream ss(text);
    for (std::string p; std::getline(ss, p, ':');) parts.push_back(p);
    if (parts.size() != 3)
      throw std::invalid_argument("parseDepthGrid(): '" + text + "' must be FIRST:LAST:STEP");
    const double first = parseNumber(parts[0], text), last = parseNumber(parts[1], text),
                 step = parseNumber(parts[2], text);
    if (!(step > 0))
      throw std::invalid_argument("parseDepthGrid(): '" + text + "': step must be > 0");
    if (last < first)
      throw std::invalid_argument("parseDepthGrid(): '" + text + "': LAST is below FIRST");
    const double count = std::floor((last - first) / step + 1e-9 / step) + 1;
    if (count > 10000)
      throw std::invalid_argument("parseDepthGrid(): '" + text + "' gives more than 10000 depths");
    for (long i = 0; i < static_cast<long>(count); ++i)
      out.push_back(roundNano(first + static_cast<double>(i) * step));
  } else {
    std::stringstream ss(text);
    for (std::string p; std::getline(ss, p, ',');) out.push_back(roundNano(parseNumber(p, text)));
    if (out.size() > 10000)
      throw std::invalid_argument("parseDepthGrid(): '" + text + "' gives more than 10000 depths");
  }
  if (out.empty()) throw std::invalid_argument("parseDepthGrid(): '" + text + "' is empty");
  return out;
}

void addFeasibilityCommand(CLI::App& app, int* exit_code) {
  auto args = std::make_shared<FeasibilityArgs>();
  CLI::App* cmd = app.add_subcommand(
      "feasibility",
      "Compute the feasibility table: for each obstacle depth, the largest height the robot can "
      "step over, with its step length, obstacle distance and end-of-Phase-1 waist position "
      "(NLopt global search and local polish per depth). Writes it beside the robot model "
      "(meshes/hrp2/feasibility.json for the bundled HRP-2) unless --out is given, replacing the "
      "old table atomically and saying what changed. Without --robot: the bundled HRP-2.");
  addRobotOptions(*cmd, args->robot);
  cmd->add_option("--out", args->out,
                  "Table file to write (default: feasibility.json beside the URDF)");
  cmd->add_option("--depths", args->depths,
                  "Depth grid, m: FIRST:LAST:STEP or a comma-separated list")
      ->capture_default_str();
  cmd->add_option("--budget", args->budget,
                  "Evaluations per global run (default 20000; the local polish is scaled alike, "
                  "default 3000)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--jobs", args->jobs,
                  "Threads over depths (default: all cores); results do not "
                  "depend on it")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--seed", args->seed, "Base random seed (default 20050802)")
      ->check(CLI::Range(0L, 4294967295L));
  cmd->add_option("--clearance", args->clearance,
                  "Separation every sagittal leg part keeps from the obstacle, m (0: touching is "
                  "the limit, as in the paper's model)")
      ->capture_default_str();
  cmd->add_option("--balance-margin", args->balance_margin,
                  "The CoM stays this far inside the supporting sole(s), m")
      ->capture_default_str();
  cmd->add_option("--min-knee", args->min_knee_deg,
                  "Lower bound of the knee flexion in every snapshot, deg")
      ->capture_default_str();
  cmd->add_option("--phase2-samples", args->phase2_samples,
                  "Double-support snapshots inside Phase 2, evenly spaced along the waist's "
                  "travel (0..100)")
      ->capture_default_str();
  cmd->add_flag("--quiet", args->quiet, "No progress bar");
  cmd->callback([args, exit_code] {
    run(*args);
    *exit_code = kSafe;
  });
}

}  // namespace clearstep::cli
