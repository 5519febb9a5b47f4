// `clearstep plan`: plan how the robot steps over a box (method.md steps 1-15) and write the plan.
#include "plan_command.h"

#include "robot_options.h"

#include <clearstep/planner/feasibility.h>
#include <clearstep/planner/plan_io.h>
#include <clearstep/planner/step_over_planner.h>

#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>

namespace clearstep::cli {

namespace {

namespace fs = std::filesystem;

constexpr double kDeg = 3.14159265358979323846 / 180.0;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/** The paper's anchors (Guan, Neo, Yokoi, IROS 2005). */
constexpr double kPaperHMax50 = 0.2421;   // h_max for a 50 mm deep obstacle, m
constexpr double kPaperWaistSim = 0.590;  // constant waist height in simulation, m
constexpr double kPaperWaistExp = 0.540;  // waist in Phases 1 and 3 in the experiment, m

struct PlanArgs {
  RobotOptions robot;
  std::string out;
  PlannerArgs planner;
};

std::string mm(double metres, int precision = 1) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(precision) << metres * 1000 << " mm";
  return s.str();
}

std::string deg(double rad, int precision = 2) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(precision) << rad / kDeg << " deg";
  return s.str();
}

}  // namespace

StepOverOptions plannerOptions(const PlannerArgs& a) {
  StepOverOptions o = a.options;
  if (a.swing == "right") {
    o.swing_foot = SwingFoot::Right;
  } else if (a.swing == "left") {
    o.swing_foot = SwingFoot::Left;
  } else {
    throw std::invalid_argument(a.command + ": --swing-foot must be 'right' or 'left', not '" +
                                a.swing + "'");
  }
  if (a.knots == "chord") {
    o.foot.knot_spacing = KnotSpacing::ChordLength;
  } else if (a.knots == "centripetal") {
    o.foot.knot_spacing = KnotSpacing::Centripetal;
  } else if (a.knots == "uniform") {
    o.foot.knot_spacing = KnotSpacing::Uniform;
  } else {
    throw std::invalid_argument(
        a.command + ": --knots must be chord, centripetal or uniform, not '" + a.knots + "'");
  }
  o.p0_policy = p0PolicyFromString(a.p0);
  if (a.phase3_start != "table" && a.phase3_start != "mirror")
    throw std::invalid_argument(a.command + ": --phase3-start must be 'table' or 'mirror', not '" +
                                a.phase3_start + "'");
  o.phase3_start_from_table = a.phase3_start == "table";
  o.swing_foot_roll = !a.no_foot_roll;
  o.phase3_lift_follows_foot = !a.no_lift_follows_foot;
  o.close_shank_gap = !a.no_shank_gap;
  o.sagittal_meshes = !a.no_sagittal_meshes;
  o.balance_pitch_joints_only = !a.all_balance_joints;
  o.sole_angle_tolerance = a.sole_tolerance_deg * kDeg;
  o.ankle_limit_margin = a.ankle_margin_deg * kDeg;
  o.max_sole_angle = a.max_sole_deg * kDeg;
  o.min_knee_flexion = a.min_knee_deg * kDeg;
  if (!(a.waist_yaw_deg >= 0 && a.waist_yaw_deg <= 45))
    throw std::invalid_argument(a.command + ": --waist-yaw = " + deg(a.waist_yaw_deg * kDeg) +
                                " must be in [0, 45] deg");
  o.waist_yaw = a.waist_yaw_deg * kDeg;
  o.balance.limit_margin = a.limit_margin_deg * kDeg;
  o.balance.max_deviation = a.max_deviation_deg * kDeg;
  if (std::isfinite(a.margin)) {
    o.interior.delta_x = o.interior.delta_z = a.margin;
    o.interior.delta_x_far = o.interior.delta_z_far = a.margin;
  } else if (!std::isnan(a.margin)) {
    throw std::invalid_argument(a.command + ": --margin must be finite");
  }
  validateStepOverOptions(o);
  return o;
}

Obstacle selectedObstacle(const PlannerArgs& a) {
  const bool sizes = !std::isnan(a.depth) || !std::isnan(a.height);
  if (!a.obstacle_file.empty()) {
    if (sizes)
      throw std::invalid_argument(a.command +
                                  ": give either --obstacle FILE or --depth/--height, not both");
    return readObstacle(a.obstacle_file);
  }
  if (std::isnan(a.depth) || std::isnan(a.height))
    throw std::invalid_argument(a.command + ": give --depth and --height (m), or --obstacle FILE");
  Obstacle o{a.depth, a.height, a.width};
  validateObstacle(o);
  return o;
}

void printPlanResult(std::ostream& out, const PlanResult& r, const Obstacle& obstacle,
                     const StepOverOptions& o, const std::string& table) {
  const StepOverSummary& S = r.summary;
  out << "obstacle: depth " << mm(obstacle.depth) << ", height " << mm(obstacle.height)
      << ", width " << mm(obstacle.width) << "\n";
  out << "feasibility table: " << table << "\n";
  out << "  h_max(w) = " << mm(S.h_max);
  if (std::abs(obstacle.depth - 0.05) < 1e-12)
    out << "   (paper: " << mm(kPaperHMax50) << " for w = 50 mm)";
  out << "\n  VO1 = (" << mm(obstacle.depth) << ", " << mm(S.h_max) << "), VO2 = (" << mm(S.w_max)
      << ", " << mm(obstacle.height) << "); r_h = " << std::setprecision(4) << S.height_ratio
      << "\n";
  out << "  s_vo1 = " << mm(S.s_vo1) << ", s_vo2 = " << mm(S.s_vo2) << " -> eq. (2) with lambda "
      << o.lambda << " (paper: 0.1): s_l = " << mm(S.step_length_eq2) << "\n";
  out << "  eq. (5) waist height " << mm(S.waist_height_eq5) << "\n";
  if (r.feasible && r.plan && r.plan->parameters) {
    const StepOverParameters& P = *r.plan->parameters;
    out << "plan:\n"
        << "  step length s_l      " << mm(P.step_length) << "\n"
        << "  obstacle near face   x_o = " << mm(P.obstacle_distance) << "\n"
        << "  waist height         " << mm(P.waist_height) << "   (paper: " << mm(kPaperWaistSim, 0)
        << " constant in simulation, about " << mm(kPaperWaistExp, 0)
        << " in Phases 1 and 3 in the experiment)\n";
    if (P.p0)
      out << "  p0 raise             " << mm(S.p0_raise) << " (waist " << mm(P.p0->z())
          << " mid Phase 2)\n";
    out << "  front foot alpha2 " << deg(P.alpha2) << ", alpha3 " << deg(P.alpha3)
        << "  (IK limits " << deg(S.front_alpha2_min) << ", " << deg(S.front_alpha3_max) << ")\n"
        << "  rear foot  alpha2 " << deg(P.rear_foot[1].z()) << ", alpha3 "
        << deg(P.rear_foot[2].z()) << "  (IK limits " << deg(S.rear_alpha2_min) << ", "
        << deg(S.rear_alpha3_max) << ")\n";
    if (S.front_f3_moved || S.rear_f3_moved)
      out << "  f3 clamped / moved back for a monotone x(t):" << (S.front_f3_moved ? " front" : "")
          << (S.rear_f3_moved ? " rear" : "") << "\n";
    out << "  min sagittal clearance " << mm(S.min_sagittal_clearance) << ", min CoM margin "
        << mm(S.min_com_margin) << ", min knee " << deg(S.min_knee_flexion) << ", max joint speed "
        << std::setprecision(3) << S.max_joint_speed_ratio * 100 << " % of its limit\n"
        << "  " << r.plan->waypoints().size() << " waypoints over " << std::setprecision(4)
        << r.plan->endTime() - r.plan->startTime() << " s\n";
  }
  out << "log (" << r.log.size() << " entries):\n";
  for (std::size_t i = 0; i < r.log.size(); ++i) {
    const PlanAttempt& a = r.log[i];
    out << "  " << std::setw(3) << i + 1 << ". " << a.tried << "\n       -> " << a.outcome << "\n";
    if (!a.change.empty()) out << "       change: " << a.change << "\n";
  }
  if (!r.feasible) out << "infeasible: " << r.reason << "\n";
}

void addPlannerOptions(CLI::App& cmd, PlannerArgs& a, bool with_obstacle) {
  StepOverOptions& o = a.options;
  a.sole_tolerance_deg = o.sole_angle_tolerance / kDeg;
  a.ankle_margin_deg = o.ankle_limit_margin / kDeg;
  a.max_sole_deg = o.max_sole_angle / kDeg;
  a.min_knee_deg = o.min_knee_flexion / kDeg;
  a.waist_yaw_deg = o.waist_yaw / kDeg;
  a.limit_margin_deg = o.balance.limit_margin / kDeg;
  a.max_deviation_deg = o.balance.max_deviation / kDeg;
  if (with_obstacle) {
    cmd.add_option("--obstacle", a.obstacle_file, "Obstacle JSON file (clearstep-obstacle/1)");
    cmd.add_option("--depth", a.depth, "Obstacle depth w along x, m");
    cmd.add_option("--height", a.height, "Obstacle height h, m");
    cmd.add_option("--width", a.width, "Obstacle width b along y, m")->capture_default_str();
  }
  cmd.add_option("--feasibility", a.feasibility,
                 "Feasibility table (default: feasibility.json beside the URDF)");
  cmd.add_option("--margin", a.margin,
                 "Set the four margins delta_x, delta_z, delta'_x, delta'_z at once, m");
  cmd.add_option("--swing-foot", a.swing, "Foot that steps over first: right or left")
      ->capture_default_str();
  PhaseDurations& d = o.durations;
  cmd.add_option("--approach", d.approach, "Initial double support, s")->capture_default_str();
  cmd.add_option("--phase1", d.phase1, "Phase 1 (rear-foot support), s")->capture_default_str();
  cmd.add_option("--phase2", d.phase2, "Phase 2 (double support), s")->capture_default_str();
  cmd.add_option("--phase3", d.phase3, "Phase 3 (front-foot support), s")->capture_default_str();
  cmd.add_option("--settle", d.settle, "Final double support, s")->capture_default_str();
  cmd.add_option("--period", o.waypoint_period, "Waypoint (and check) period, s")
      ->capture_default_str();
  cmd.add_option("--lambda", o.lambda, "Eq. (2) lambda (0.5 is eq. (1))")->capture_default_str();
  cmd.add_option("--sole-angle-tolerance", a.sole_tolerance_deg,
                 "Step 7: iterate the sole angles until they change by less than this, deg")
      ->capture_default_str();
  cmd.add_option("--max-sole-iterations", o.max_sole_angle_iterations,
                 "Step 7: give up after this many iterations")
      ->capture_default_str();
  cmd.add_option("--ankle-margin", a.ankle_margin_deg,
                 "Step 7: alpha2_min / alpha3_max this far inside the ankle pitch limits, deg")
      ->capture_default_str();
  cmd.add_option("--max-sole-angle", a.max_sole_deg, "Step 7: cap of |alpha2|, |alpha3|, deg")
      ->capture_default_str();
  cmd.add_flag("--no-foot-roll", a.no_foot_roll,
               "Keep the swing sole level instead of rolling it with the leg");
  InteriorPointOptions& ip = o.interior;
  cmd.add_option("--delta-x", ip.delta_x, "Step 8: toe margin before the near face, m")
      ->capture_default_str();
  cmd.add_option("--delta-z", ip.delta_z, "Step 8: toe margin above the top at f2, m")
      ->capture_default_str();
  cmd.add_option("--delta-x-far", ip.delta_x_far, "Step 8: heel margin beyond the far face, m")
      ->capture_default_str();
  cmd.add_option("--delta-z-far", ip.delta_z_far, "Step 8: heel margin above the top at f3, m")
      ->capture_default_str();
  cmd.add_option("--landing-clamp", ip.landing_clamp_margin, "Step 8: clamp x3 to x4 minus this, m")
      ->capture_default_str();
  cmd.add_option("--knots", a.knots, "Step 9: knot spacing: chord, centripetal or uniform")
      ->capture_default_str();
  cmd.add_option("--step-length", o.initial_step_length,
                 "Steps 3/12: start from this step length instead of eq. (2)'s, m (still shrunk "
                 "when a check fails)")
      ->check(CLI::PositiveNumber);
  cmd.add_option("--waist-height", o.initial_waist_height,
                 "Steps 10/11: start from this waist height instead of eq. (5)'s, m (still "
                 "lowered when a leg cannot reach)")
      ->check(CLI::PositiveNumber);
  cmd.add_option("--phase1-waist-lift", o.phase1_waist_lift,
                 "Step 10: the waist starts Phase 1 this much higher and comes down to the waist "
                 "line at p4 (p1..p3 above it), m")
      ->capture_default_str();
  cmd.add_option("--phase3-waist-lift", o.phase3_waist_lift,
                 "Step 10: the waist rises this much in Phase 3 as the rear foot lifts (p'2..p'4 "
                 "above the waist line), m")
      ->capture_default_str();
  cmd.add_flag("--no-lift-follows-foot", a.no_lift_follows_foot,
               "Step 10: raise the Phase-3 waist along the spline through p'1..p'4 instead of "
               "with the rear ankle as it leaves the floor (the default: the hip no faster than "
               "the ankle)");
  cmd.add_option("--waist-yaw", a.waist_yaw_deg,
                 "Step 10 (ours, not the paper's): the pelvis turns about the vertical by this "
                 "angle in Phase 1 so that the swing leg's hip leads, holds it in Phase 2 and "
                 "turns back in Phase 3, deg (0..45; 0: off)")
      ->capture_default_str();
  cmd.add_option("--waist-travel", o.waist_travel_scale,
                 "Step 10: share of eq. (5)'s waist travel in Phases 1 and 3 (0..1)")
      ->capture_default_str();
  cmd.add_option("--phase3-start", a.phase3_start,
                 "Step 10: waist at the start of Phase 3 from the table or the mirror of Phase 1")
      ->capture_default_str();
  cmd.add_option("--min-knee", a.min_knee_deg, "Step 11: minimum knee flexion, deg")
      ->capture_default_str();
  cmd.add_option("--waist-step", o.waist_lowering_step, "Step 11: waist lowering per try, m")
      ->capture_default_str();
  cmd.add_option("--min-waist", o.min_waist_height, "Step 11: lowest waist height, m")
      ->capture_default_str();
  cmd.add_option("--swing-fold-raise", o.swing_fold_max_raise,
                 "Step 11: a swing leg past its joint limits starts the waist up to this much "
                 "higher (waist-step at a time) before the step shrinks, m (0: off)")
      ->capture_default_str();
  cmd.add_option("--shank-raise", o.shank_collision_max_raise,
                 "Step 12: the rear shank near the obstacle starts the waist up to this much "
                 "higher (waist-step at a time) before the step shrinks, m (0: off)")
      ->capture_default_str();
  cmd.add_option("--step-reduction", o.step_reduction, "Step 12: step shrinking per try, m")
      ->capture_default_str();
  cmd.add_option("--clearance", o.sagittal_clearance,
                 "Step 12: sagittal leg-obstacle clearance, m (0: touching test)")
      ->capture_default_str();
  cmd.add_option("--sagittal-buffer", o.sagittal_buffer,
                 "Step 12: extra distance the projected leg meshes keep beyond --clearance, m")
      ->capture_default_str();
  cmd.add_option("--self-clearance", o.self_clearance,
                 "Step 15: upper-body self clearance (lower bound) at every waypoint, m (0: off)")
      ->capture_default_str();
  cmd.add_option("--single-support-com-margin", o.single_support_com_margin,
                 "Step 10: the waist y in single support puts the CoM this far inside the stance "
                 "sole's edge on the swing side, m (0: the waist above the sole centre)")
      ->capture_default_str();
  cmd.add_flag("--no-sagittal-meshes", a.no_sagittal_meshes,
               "Step 12: check the profile's planar outline only, not the projected leg meshes");
  cmd.add_flag("--all-balance-joints", a.all_balance_joints,
               "Step 15: let the balance control move every upper-body joint, not only the pitch "
               "joints");
  cmd.add_flag("--no-shank-gap", a.no_shank_gap,
               "Step 12: do not close the shank outline with the knee-ankle segment");
  cmd.add_option("--floor-tolerance", o.floor_tolerance,
                 "Step 12: how far a swing foot may dip below the floor, m")
      ->capture_default_str();
  cmd.add_option("--p0", a.p0, "Step 13: when-waist-moves-little, always or never")
      ->capture_default_str();
  cmd.add_option("--p0-threshold", o.p0_travel_threshold,
                 "Step 13: 'the waist moves little' below this travel, m")
      ->capture_default_str();
  cmd.add_option("--p0-step", o.p0_raise_step, "Step 13: p0 raise per try, m")
      ->capture_default_str();
  cmd.add_option("--p0-max", o.p0_max_raise, "Step 13: largest p0 raise, m")->capture_default_str();
  cmd.add_option("--p0-time", o.p0.p0_time_fraction, "Step 13: when p0 is passed, share of Phase 2")
      ->capture_default_str();
  cmd.add_option("--gain", o.balance.gain, "Step 15: resolved momentum gain k, 1/s")
      ->capture_default_str();
  cmd.add_option("--damping", o.balance.damping, "Step 15: damped least squares lambda, m")
      ->capture_default_str();
  cmd.add_option("--posture-gain", o.balance.posture_gain,
                 "Step 15: null-space pull to the standing posture, 1/s")
      ->capture_default_str();
  cmd.add_option("--limit-margin", a.limit_margin_deg,
                 "Step 15: upper-body joints stay this far inside their limits, deg")
      ->capture_default_str();
  cmd.add_option("--speed-fraction", o.balance.speed_fraction,
                 "Step 15: share of the velocity limits the upper body may use")
      ->capture_default_str();
  cmd.add_option("--smoothing", o.upper_body_smoothing,
                 "Step 15: moving-average width for the upper-body motion, s (applied twice)")
      ->capture_default_str();
  cmd.add_option("--max-deviation", a.max_deviation_deg,
                 "Step 15: upper-body joints stay within this of the standing posture, deg")
      ->capture_default_str();
  cmd.add_option("--balance-margin", o.balance_margin,
                 "Step 15: CoM margin inside the support polygon at every waypoint, m")
      ->capture_default_str();
  cmd.add_option("--max-attempts", o.max_attempts, "Safety bound on the planner's attempts")
      ->capture_default_str();
}

FeasibilityLookup loadFeasibilityLookup(const PlannerArgs& a, const LoadedRobot& robot,
                                        std::string* table_path) {
  const std::string path =
      a.feasibility.empty()
          ? (fs::path(robot.urdf_path).parent_path() / "feasibility.json").string()
          : a.feasibility;
  if (!fs::is_regular_file(path))
    throw std::runtime_error(a.command + ": no feasibility table at " + path +
                             " (compute one with `clearstep feasibility`, or give "
                             "--feasibility FILE)");
  if (table_path) *table_path = path;
  return feasibilityLookup(readFeasibilityTable(path));
}

void addPlanCommand(CLI::App& app, int* exit_code) {
  auto a = std::make_shared<PlanArgs>();
  CLI::App* cmd = app.add_subcommand(
      "plan",
      "Plan how the robot steps over a box (Guan, Neo, Yokoi, IROS 2005; method.md steps 1-15) "
      "and write the plan. Exit code 0 planned, 1 infeasible, 2 bad input.");
  addRobotOptions(*cmd, a->robot);
  cmd->add_option("-o,--out", a->out, "Plan file to write (clearstep-plan/1 JSON)");
  addPlannerOptions(*cmd, a->planner, true);
  cmd->callback([a, exit_code] {
    const StepOverOptions options = plannerOptions(a->planner);
    const Obstacle obstacle = selectedObstacle(a->planner);
    const LoadedRobot robot = loadSelectedRobot(a->robot);
    if (!robot.profile)
      throw std::runtime_error("plan: the robot has no profile; give --profile FILE.json");
    std::string table_path;
    const FeasibilityLookup lookup = loadFeasibilityLookup(a->planner, robot, &table_path);
    const PlanResult r = planStepOver(obstacle, robot.model, *robot.profile, lookup, options);
    printPlanResult(std::cout, r, obstacle, options, table_path);
    if (!r.feasible) {
      *exit_code = kUnsafe;  // 1: infeasible
      return;
    }
    if (!a->out.empty()) {
      writePlan(*r.plan, a->out);
      std::cout << "plan: " << a->out << "\n";
    }
    *exit_code = kSafe;
  });
}

}  // namespace clearstep::cli
