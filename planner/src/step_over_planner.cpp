// The step-over planner: method.md steps 1-15, the attempt loop and its log.
#include <clearstep/planner/step_over_planner.h>

#include "format_number.h"
#include "step_over_planner_motion.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace clearstep {

namespace {

using detail::FailKind;
using detail::Failure;
using detail::fmt;

constexpr double kPi = 3.14159265358979323846;
/** Step 10 decision: how much the Phase 3 waist lift comes down per retry when it stretches a
 *  leg (StepOverOptions::phase3_waist_lift), m. */
constexpr double kPhase3LiftStep = 0.02;

[[noreturn]] void bad(const std::string& field, double value, const std::string& rule) {
  throw std::invalid_argument("validateStepOverOptions(): " + field + " = " + detail::num(value) +
                              " " + rule);
}

void positive(const char* field, double v) {
  if (!std::isfinite(v) || !(v > 0)) bad(field, v, "must be finite and > 0");
}

void nonNegative(const char* field, double v) {
  if (!std::isfinite(v) || v < 0) bad(field, v, "must be finite and >= 0");
}

/** Calls a lookup function, turning its exceptions into the planner's. */
template <class R>
R lookupCall(const char* name, const std::function<R(double)>& f, double x) {
  try {
    return f(x);
  } catch (const std::exception& e) {
    throw std::runtime_error(std::string("planStepOver(): the feasibility lookup's ") + name + "(" +
                             detail::num(x) + ") failed: " + e.what());
  }
}

double finiteLookup(const char* name, const std::function<double(double)>& f, double x) {
  const double v = lookupCall(name, f, x);
  if (!std::isfinite(v) || !(v > 0))
    throw std::runtime_error(std::string("planStepOver(): the feasibility lookup's ") + name + "(" +
                             detail::num(x) + ") = " + detail::num(v) + " is not finite and > 0");
  return v;
}

std::string mm(double v) { return fmt(v * 1000, 1) + " mm"; }
std::string deg(double v) { return fmt(v * 180 / kPi, 2) + " deg"; }

}  // namespace

const char* toString(SwingFoot foot) { return foot == SwingFoot::Right ? "right" : "left"; }

const char* toString(P0Policy policy) {
  switch (policy) {
    case P0Policy::WhenWaistMovesLittle:
      return "when-waist-moves-little";
    case P0Policy::Always:
      return "always";
    case P0Policy::Never:
      return "never";
  }
  return "when-waist-moves-little";
}

P0Policy p0PolicyFromString(const std::string& text) {
  for (P0Policy p : {P0Policy::WhenWaistMovesLittle, P0Policy::Always, P0Policy::Never})
    if (text == toString(p)) return p;
  throw std::invalid_argument("p0PolicyFromString(): '" + text +
                              "' is not one of \"when-waist-moves-little\", \"always\", \"never\"");
}

std::string stepOverGeneratorName() {
  return "clearstep-planner 0.1.0 (Guan-Neo-Yokoi IROS 2005 step-over)";
}

void validateStepOverOptions(const StepOverOptions& o) {
  positive("durations.approach", o.durations.approach);
  positive("durations.phase1", o.durations.phase1);
  positive("durations.phase2", o.durations.phase2);
  positive("durations.phase3", o.durations.phase3);
  positive("durations.settle", o.durations.settle);
  positive("waypoint_period", o.waypoint_period);
  if (!std::isfinite(o.lambda) || o.lambda < 0 || o.lambda > 1)
    bad("lambda", o.lambda, "must be in [0, 1]");
  positive("sole_angle_tolerance", o.sole_angle_tolerance);
  if (o.max_sole_angle_iterations < 1)
    bad("max_sole_angle_iterations", o.max_sole_angle_iterations, "must be >= 1");
  nonNegative("ankle_limit_margin", o.ankle_limit_margin);
  if (!std::isfinite(o.max_sole_angle) || !(o.max_sole_angle > 0) || o.max_sole_angle > 0.5 * kPi)
    bad("max_sole_angle", o.max_sole_angle, "must be in (0, pi/2]");
  nonNegative("interior.delta_x", o.interior.delta_x);
  nonNegative("interior.delta_z", o.interior.delta_z);
  nonNegative("interior.delta_x_far", o.interior.delta_x_far);
  nonNegative("interior.delta_z_far", o.interior.delta_z_far);
  nonNegative("interior.landing_clamp_margin", o.interior.landing_clamp_margin);
  if (!std::isfinite(o.waist_travel_scale) || o.waist_travel_scale < 0 || o.waist_travel_scale > 1)
    bad("waist_travel_scale", o.waist_travel_scale, "must be in [0, 1]");
  nonNegative("min_knee_flexion", o.min_knee_flexion);
  positive("waist_lowering_step", o.waist_lowering_step);
  nonNegative("min_waist_height", o.min_waist_height);
  nonNegative("swing_fold_max_raise", o.swing_fold_max_raise);
  nonNegative("shank_collision_max_raise", o.shank_collision_max_raise);
  positive("step_reduction", o.step_reduction);
  nonNegative("sagittal_clearance", o.sagittal_clearance);
  nonNegative("sagittal_buffer", o.sagittal_buffer);
  nonNegative("self_clearance", o.self_clearance);
  nonNegative("swing_raise_step", o.swing_raise_step);
  nonNegative("phase3_waist_lift", o.phase3_waist_lift);
  nonNegative("phase1_waist_lift", o.phase1_waist_lift);
  if (!std::isfinite(o.waist_yaw) || o.waist_yaw < 0 || o.waist_yaw > 0.25 * kPi)
    bad("waist_yaw", o.waist_yaw, "must be in [0, pi/4]");
  nonNegative("swing_max_raise", o.swing_max_raise);
  nonNegative("single_support_com_margin", o.single_support_com_margin);
  nonNegative("floor_tolerance", o.floor_tolerance);
  nonNegative("p0_travel_threshold", o.p0_travel_threshold);
  positive("p0_raise_step", o.p0_raise_step);
  nonNegative("p0_max_raise", o.p0_max_raise);
  if (!std::isfinite(o.p0.p0_time_fraction) || !(o.p0.p0_time_fraction > 0) ||
      !(o.p0.p0_time_fraction < 1))
    bad("p0.p0_time_fraction", o.p0.p0_time_fraction, "must be in (0, 1)");
  nonNegative("balance_margin", o.balance_margin);
  nonNegative("upper_body_smoothing", o.upper_body_smoothing);
  if (o.max_attempts < 1) bad("max_attempts", o.max_attempts, "must be >= 1");
  if (!std::isnan(o.initial_step_length)) positive("initial_step_length", o.initial_step_length);
  if (!std::isnan(o.initial_waist_height)) positive("initial_waist_height", o.initial_waist_height);
  validateUpperBodyBalanceOptions(o.balance);
}

PlanResult planStepOver(const Obstacle& obstacle, const RobotModel& model,
                        const RobotProfile& profile, const FeasibilityLookup& lookup,
                        const StepOverOptions& options) {
  validateObstacle(obstacle);
  validateStepOverOptions(options);
  validateFeasibilityLookup(lookup);
  const detail::RobotData robot = detail::makeRobotData(model, profile);
  const StepOverOptions& o = options;
  const bool right_first = o.swing_foot == SwingFoot::Right;
  const detail::LegData& front_leg = right_first ? robot.right : robot.left;
  const detail::LegData& rear_leg = right_first ? robot.left : robot.right;
  const FootGeometry foot{robot.toe, robot.heel, robot.ankle_height};

  PlanResult result;
  StepOverSummary& S = result.summary;
  std::vector<PlanAttempt>& log = result.log;
  auto infeasible = [&](const std::string& reason) {
    result.feasible = false;
    result.reason = reason;
    result.plan.reset();
    S.attempts = static_cast<int>(log.size());
    return result;
  };
  const double w = obstacle.depth, h = obstacle.height;

  // Step 1: the obstacle must be below h_max(w).
  if (w < lookup.min_depth || w > lookup.max_depth)
    return infeasible("step 1: depth w = " + detail::num(w) +
                      " m is outside the feasibility mappings' depths [" +
                      detail::num(lookup.min_depth) + ", " + detail::num(lookup.max_depth) +
                      "] m (" + lookup.source + ")");
  S.h_max = finiteLookup("h_max", lookup.h_max, w);
  if (!(h < S.h_max))
    return infeasible("step 1: height h = " + detail::num(h) + " m >= h_max(" + detail::num(w) +
                      " m) = " + detail::num(S.h_max) + " m: the robot cannot step over it");

  // Step 2: the virtual obstacles VO1 = (w, h_max(w)) and VO2 = (w_max(h), h).
  S.w_max = finiteLookup("w_max", lookup.w_max, h);
  if (S.w_max < w - 1e-9)
    throw std::runtime_error("planStepOver(): the feasibility lookup is inconsistent: w_max(" +
                             detail::num(h) + ") = " + detail::num(S.w_max) +
                             " m < w = " + detail::num(w) + " m although h < h_max(w)");
  S.w_max = std::clamp(S.w_max, w, lookup.max_depth);
  S.s_vo1 = finiteLookup("step_length", lookup.step_length, w);
  S.s_vo2 = finiteLookup("step_length", lookup.step_length, S.w_max);
  S.waist_vo1 = lookupCall("waist_end_phase1", lookup.waist_end_phase1, w);
  S.waist_vo2 = lookupCall("waist_end_phase1", lookup.waist_end_phase1, S.w_max);
  if (!S.waist_vo1.allFinite() || !S.waist_vo2.allFinite() || !(S.waist_vo1.y() > 0) ||
      !(S.waist_vo2.y() > 0))
    throw std::runtime_error("planStepOver(): the feasibility lookup's waist_end_phase1 gave (" +
                             detail::num(S.waist_vo1.x()) + ", " + detail::num(S.waist_vo1.y()) +
                             ") and (" + detail::num(S.waist_vo2.x()) + ", " +
                             detail::num(S.waist_vo2.y()) + ") m");

  // Step 3: eq. (2).
  S.step_length_eq2 = stepLength(S.s_vo1, S.s_vo2, o.lambda);
  S.height_ratio = heightRatio(h, S.h_max);
  const double r_h = S.height_ratio;

  // Step 10: eq. (5), and the Phase 3 start (decision, see StepOverOptions).
  const double x_p4 = 0.5 * (S.waist_vo1.x() + S.waist_vo2.x());
  S.waist_height_eq5 = 0.5 * (S.waist_vo1.y() + S.waist_vo2.y());
  double back = x_p4;  // waist distance behind the front ankle at p'1
  std::string phase3_rule = "mirror of Phase 1 (s_l - x_p4)";
  if (o.phase3_start_from_table && lookup.waist_x_start_phase3) {
    const double x1 = lookupCall("waist_x_start_phase3", lookup.waist_x_start_phase3, w);
    const double x2 = lookupCall("waist_x_start_phase3", lookup.waist_x_start_phase3, S.w_max);
    if (!std::isfinite(x1) || !std::isfinite(x2))
      throw std::runtime_error(
          "planStepOver(): the feasibility lookup's waist_x_start_phase3 is "
          "not finite");
    back = 0.5 * ((S.s_vo1 - x1) + (S.s_vo2 - x2));
    phase3_rule = "mean of the virtual obstacles' s - x_p'1";
  }
  const double s_min = minimumStepLength(w, foot, o.interior);

  detail::Motion motion;
  motion.times = detail::phaseTimes(o.durations);
  motion.front_leg = &front_leg;
  motion.rear_leg = &rear_leg;
  motion.front_y = front_leg.foot_y;
  motion.rear_y = rear_leg.foot_y;
  // Positive yaw (about +z) moves the hip at -y forward: the right foot's hip when it swings.
  motion.yaw = motion.front_y < motion.rear_y ? o.waist_yaw : -o.waist_yaw;
  const PhaseTimes& T = motion.times;
  const std::vector<double> grid = detail::timeGrid(T, o.waypoint_period);
  std::size_t phase2_index = 0, phase3_index = 0;
  while (grid[phase2_index] < T.phase2_start) ++phase2_index;
  while (grid[phase3_index] < T.phase3_start) ++phase3_index;

  detail::CheckContext ctx;
  ctx.robot = &robot;
  ctx.options = &o;
  ctx.min_knee = std::max(o.min_knee_flexion, front_leg.lower[detail::kKnee]);
  std::vector<detail::Sample> samples(grid.size());
  for (detail::Sample& s : samples) {
    for (std::size_t k = 0; k < 6; ++k) {
      s.front.q[k] = robot.q_stand[front_leg.chain.q[k]];
      s.rear.q[k] = robot.q_stand[rear_leg.chain.q[k]];
    }
  }

  const Eigen::Vector3d p_stand = robot.X_WB_stand.translation();
  double s_l = std::isnan(o.initial_step_length) ? S.step_length_eq2 : o.initial_step_length;
  // Decision: the table's step lengths are for feet that may touch the obstacle (no delta
  // margins), so eq. (2) can give less than the shortest step with the margins; start there.
  if (std::isnan(o.initial_step_length) && s_l < s_min) {
    log.push_back({"s_l = " + fmt(s_l) + " m (eq. (2))",
                   "below the shortest step with the margins, w + d1 + d2 + delta_x + delta'_x = " +
                       fmt(s_min) + " m",
                   "s_l = " + fmt(s_min) + " m"});
    s_l = s_min;
  }
  std::array<double, 2> swing_raise = {0.0, 0.0};  // front, rear (swing_raise_step)
  // StepOverOptions::phase3_waist_lift, lowered in steps when it stretches a Phase 3 leg.
  double lift3 = o.phase3_waist_lift;
  // StepOverOptions::swing_fold_max_raise and shank_collision_max_raise: how much higher than
  // its start the waist now starts, for each reason.
  double fold_raise = 0, shank_raise = 0;
  double raise_s_l = s_l;  // the step length the raises belong to
  std::string last_failure;
  for (;;) {
    if (s_l != raise_s_l) {
      swing_raise = {0.0, 0.0};
      raise_s_l = s_l;
    }
    if (static_cast<int>(log.size()) >= o.max_attempts)
      return infeasible("gave up after " + std::to_string(log.size()) +
                        " attempts (max_attempts); last failure: " + last_failure);
    if (s_l < s_min - 1e-12)
      return infeasible("step 12: the step length s_l = " + fmt(s_l) +
                        " m is below the minimum w + d1 + d2 + delta_x + delta'_x = " + fmt(s_min) +
                        " m; last failure: " + last_failure);
    const double x_o = obstacleDistance(s_l, w, r_h, foot);
    ctx.rect = detail::obstacleRect(x_o, w, h);
    const std::string step_text = "s_l = " + fmt(s_l) + " m, x_o = " + fmt(x_o) + " m";

    // Step 11: IK at the two Phase 2 end configurations; lower the waist on failure.
    const double z_start =
        (std::isnan(o.initial_waist_height) ? S.waist_height_eq5 : o.initial_waist_height) +
        fold_raise + shank_raise;
    double z = z_start;
    Eigen::Vector3d p1, p4, p1p, p4p;
    for (;;) {
      p1 = Eigen::Vector3d(0.0, motion.rear_y, z);
      p4 = Eigen::Vector3d(o.waist_travel_scale * x_p4, motion.rear_y, z);
      p1p = Eigen::Vector3d(s_l - o.waist_travel_scale * back, motion.front_y, z);
      p4p = Eigen::Vector3d(s_l, motion.front_y, z);
      motion.rear_com_y = motion.rear_y;
      motion.front_com_y = motion.front_y;
      if (o.single_support_com_margin > 0) {
        // Step 10 decision: the waist y of each single-support phase puts the CoM (standing
        // upper body, at the Phase 2 end configuration) single_support_com_margin inside the
        // stance sole's edge on the swing side; secant steps on the waist y.
        const double half = 0.5 * robot.sole_width - o.single_support_com_margin;
        const double toward = motion.front_y > motion.rear_y ? 1.0 : -1.0;
        auto place = [&](Eigen::Vector3d& pa, Eigen::Vector3d& pb, double stance_y, double dir,
                         double rear_x, double front_x, double& com_y) {
          const double target = stance_y + dir * half;
          double y = target;  // first guess: the waist where the CoM should be
          for (int it = 0; it < 6; ++it) {
            Eigen::Vector3d c;
            Eigen::Vector3d trial = pa;
            trial.y() = y;
            if (!detail::comAtPhase2End(ctx, motion, trial, rear_x, front_x, c)) break;
            const double err = target - c.y();
            if (std::abs(err) < 1e-5) break;
            y += err;  // the CoM follows the waist y with a gain a little under 1
          }
          pa.y() = pb.y() = y;
          com_y = target;
        };
        place(p4, p1, motion.rear_y, toward, 0.0, s_l, motion.rear_com_y);
        place(p1p, p4p, motion.front_y, -toward, 0.0, s_l, motion.front_com_y);
      }
      Failure f =
          detail::phase2EndCheck(ctx, motion, p4, s_l, "p4", T.phase2_start, detail::kPhase2);
      if (!f)
        f = detail::phase2EndCheck(ctx, motion, p1p, s_l, "p'1", T.phase3_start, detail::kPhase3);
      if (!f) break;
      last_failure = f.message;
      const std::string tried = step_text + ", waist z = " + fmt(z) + " m";
      if (f.kind == FailKind::KneeUpper) {
        log.push_back({tried, f.message, "none: the knee is at its upper limit"});
        return infeasible(
            "step 11: the waist cannot be lowered further (the knee would pass its "
            "upper limit); " +
            f.message);
      }
      if (z - o.waist_lowering_step < o.min_waist_height) {
        log.push_back({tried, f.message, "none: min_waist_height reached"});
        return infeasible("step 11: the waist would drop below min_waist_height = " +
                          fmt(o.min_waist_height) + " m; " + f.message);
      }
      log.push_back({tried, f.message, "waist z -= " + fmt(o.waist_lowering_step) + " m"});
      z -= o.waist_lowering_step;
    }
    S.waist_height = z;
    const std::string tried = step_text + ", waist z = " + fmt(z) + " m";

    // Steps 5-10: the swing feet and the waist of the single-support phases.
    detail::SwingInputs in1{
        &front_leg, motion.front_y, p1, p4, T.phase1_start, o.durations.phase1, x_o, s_l,
        r_h,        o.interior};
    detail::SwingInputs in3{&rear_leg,          motion.rear_y, p1p, p4p, T.phase3_start,
                            o.durations.phase3, x_o,           s_l, r_h, o.interior};
    in1.interior.delta_z += swing_raise[0];
    in1.interior.delta_z_far += swing_raise[0];
    in3.interior.delta_z += swing_raise[1];
    in3.interior.delta_z_far += swing_raise[1];
    in1.waist_lift = {o.phase1_waist_lift, o.phase1_waist_lift, o.phase1_waist_lift, 0.0};
    in3.waist_lift = {0.0, lift3, lift3, lift3};
    in3.lift_follows_foot = o.phase3_lift_follows_foot;
    in1.yaw_end = in3.yaw_start = motion.yaw;
    const std::string raise_text = swing_raise[0] > 0 || swing_raise[1] > 0
                                       ? ", swing raise front " + fmt(swing_raise[0]) +
                                             " m, rear " + fmt(swing_raise[1]) + " m"
                                       : "";
    const detail::SwingPlan front = detail::planSwing(ctx, obstacle, in1);
    const detail::SwingPlan rear = front.ok ? detail::planSwing(ctx, obstacle, in3) : front;
    if (!front.ok || !rear.ok) {
      last_failure = (front.ok ? "Phase 3 (" + rear_leg.name + " foot): " + rear.message
                               : "Phase 1 (" + front_leg.name + " foot): " + front.message);
      log.push_back({tried, last_failure, "s_l -= " + fmt(o.step_reduction) + " m"});
      s_l -= o.step_reduction;
      continue;
    }
    motion.front = front.foot;
    motion.rear = rear.foot;
    const Eigen::Vector3d p1_lifted = p1 + Eigen::Vector3d(0.0, 0.0, o.phase1_waist_lift);
    motion.waist[detail::kApproach] =
        makeP0WaistTrajectory(p_stand, raisedMidpoint(p_stand, p1_lifted, 0.0), p1_lifted,
                              T.approach_start, o.durations.approach);
    motion.waist[detail::kPhase1] = front.waist;
    motion.waist[detail::kPhase2] = makeP0WaistTrajectory(p4, raisedMidpoint(p4, p1p, 0.0), p1p,
                                                          T.phase2_start, o.durations.phase2, o.p0);
    motion.waist[detail::kPhase3] = rear.waist;
    const Eigen::Vector3d p_end = p_stand + Eigen::Vector3d(s_l, 0.0, 0.0);
    const Eigen::Vector3d p4p_lifted = p4p + Eigen::Vector3d(0.0, 0.0, lift3);
    motion.waist[detail::kSettle] =
        makeP0WaistTrajectory(p4p_lifted, raisedMidpoint(p4p_lifted, p_end, 0.0), p_end,
                              T.settle_start, o.durations.settle);
    std::vector<double> control_times = {front.foot.knots[1], front.foot.knots[2],
                                         rear.foot.knots[1], rear.foot.knots[2]};

    // Steps 12 and 14: IK of both legs and the checks at every waypoint and control point.
    Failure f = detail::checkMotion(ctx, motion, grid, 0, grid.size(), control_times, samples);
    S.p0_used = false;
    S.p0_raise = 0;
    double raise = 0;
    // Step 13: the p0 raise for shank collisions in Phase 2.
    const double travel = std::max((p4 - p1).norm(), (p4p - p1p).norm());
    auto p0Applies = [&](const Failure& fail) {
      if (fail.kind != FailKind::Collision || fail.part != detail::kPhase2 ||
          fail.where.find("shank") == std::string::npos)
        return false;
      return o.p0_policy == P0Policy::Always ||
             (o.p0_policy == P0Policy::WhenWaistMovesLittle && travel <= o.p0_travel_threshold);
    };
    if (f && p0Applies(f)) {
      const double t_p0 = T.phase2_start + o.p0.p0_time_fraction * o.durations.phase2;
      control_times.push_back(t_p0);
      while (f && p0Applies(f)) {
        const std::string before = f.message;
        if (raise + o.p0_raise_step > o.p0_max_raise + 1e-12) {
          log.push_back({tried + ", p0 raised " + fmt(raise) + " m", before,
                         "none: p0_max_raise = " + fmt(o.p0_max_raise) + " m reached"});
          break;
        }
        raise += o.p0_raise_step;
        const Eigen::Vector3d p0 = raisedMidpoint(p4, p1p, raise);
        motion.waist[detail::kPhase2] =
            makeP0WaistTrajectory(p4, p0, p1p, T.phase2_start, o.durations.phase2, o.p0);
        log.push_back({tried + ", p0 raised " + fmt(raise - o.p0_raise_step) + " m", before,
                       "step 13: p0 raised to " + fmt(raise) + " m above the waist line"});
        // Phase 2 first (only it changed), then the rest once Phase 2 passes.
        f = detail::checkMotion(ctx, motion, grid, phase2_index, phase3_index + 1, control_times,
                                samples);
        if (!f)
          f = detail::checkMotion(ctx, motion, grid, phase3_index, grid.size(), control_times,
                                  samples);
      }
      if (!f) {
        S.p0_used = true;
        S.p0_raise = raise;
      }
    }
    if (f) {
      last_failure = f.message;
      const std::string tried_raised =
          tried + raise_text + (raise > 0 ? ", p0 raised " + fmt(raise) + " m" : "");
      // Step 10 decision (StepOverOptions::phase3_waist_lift): a leg that cannot reach or whose
      // knee straightens past the bound in Phase 3 or the final double support takes a smaller
      // lift first (kPhase3LiftStep at a time, down to none) before the step is shrunk.
      if ((f.kind == FailKind::Knee || f.kind == FailKind::Ik) && lift3 > 0 &&
          (f.part == detail::kPhase3 || f.part == detail::kSettle)) {
        const double lower = std::max(0.0, lift3 - kPhase3LiftStep);
        log.push_back({tried + raise_text + ", Phase 3 waist lift " + fmt(lift3) + " m", f.message,
                       "step 10: Phase 3 waist lift " + fmt(lift3) + " -> " + fmt(lower) + " m"});
        lift3 = lower;
        continue;
      }
      // The waist starts waist_lowering_step higher for this reason, within its budget. Not once
      // step 11 has lowered the waist below its start: that is as high as the Phase 2 end
      // configurations allow, and a higher start would come down to it again.
      auto raiseWaistStart = [&](bool applies, double& raised, double max_raise,
                                 const std::string& why) {
        if (!applies || !(z >= z_start) || !(raised + o.waist_lowering_step <= max_raise + 1e-12))
          return false;
        raised += o.waist_lowering_step;
        log.push_back(
            {tried_raised, f.message, why + ": the waist starts " + fmt(raised) + " m higher"});
        return true;
      };
      // Step 11 decision (StepOverOptions::swing_fold_max_raise): the swing leg of Phase 1 or 3
      // past a joint limit starts the waist higher before the step is shrunk.
      const bool swing_leg = (f.part == detail::kPhase1 && f.where == front_leg.name + " leg") ||
                             (f.part == detail::kPhase3 && f.where == rear_leg.name + " leg");
      if (raiseWaistStart(f.beyond_limits && swing_leg, fold_raise, o.swing_fold_max_raise,
                          "step 11: the swing leg folds past its limits"))
        continue;
      // Step 12 decision (StepOverOptions::shank_collision_max_raise): the rear leg's shank near
      // the obstacle (stance in the approach and Phases 1-2, lifting off in Phase 3) starts the
      // waist higher, before the swing foot is raised (which does not move that shank away) and
      // before the step is shrunk.
      const bool rear_shank = f.kind == FailKind::Collision &&
                              f.where.rfind(rear_leg.name + " shank", 0) == 0 &&
                              f.part != detail::kSettle;
      if (raiseWaistStart(rear_shank, shank_raise, o.shank_collision_max_raise,
                          "step 12: the " + rear_leg.name + " shank is near the obstacle"))
        continue;
      // Step 12 decision (StepOverOptions::swing_raise_step): a collision of the swing leg of
      // Phase 1 or 3 raises that foot's delta_z and delta'_z before the step is shrunk.
      const bool front_swing = f.part == detail::kPhase1 && f.where.rfind(front_leg.name, 0) == 0;
      const bool rear_swing = f.part == detail::kPhase3 && f.where.rfind(rear_leg.name, 0) == 0;
      const int which = front_swing ? 0 : rear_swing ? 1 : -1;
      if (f.kind == FailKind::Collision && which >= 0 && o.swing_raise_step > 0 &&
          swing_raise[which] + o.swing_raise_step <= o.swing_max_raise + 1e-12) {
        swing_raise[which] += o.swing_raise_step;
        log.push_back({tried_raised, f.message,
                       std::string("step 8/12: the ") + (which == 0 ? "front" : "rear") +
                           " foot's delta_z and delta'_z raised by " + fmt(swing_raise[which]) +
                           " m in all"});
        continue;
      }
      log.push_back({tried_raised, f.message, "s_l -= " + fmt(o.step_reduction) + " m"});
      s_l -= o.step_reduction;
      continue;
    }

    // Step 15: upper-body balance by resolved momentum control.
    const detail::BalancePass balance = detail::balancePass(ctx, motion, samples, s_l);
    if (balance.failure) {
      last_failure = balance.failure.message;
      log.push_back({tried, balance.failure.message, "s_l -= " + fmt(o.step_reduction) + " m"});
      s_l -= o.step_reduction;
      continue;
    }

    // Success.
    S.front_alpha2_min = front.alpha2_limit;
    S.front_alpha3_max = front.alpha3_limit;
    S.rear_alpha2_min = rear.alpha2_limit;
    S.rear_alpha3_max = rear.alpha3_limit;
    S.front_sole_iterations = front.iterations;
    S.rear_sole_iterations = rear.iterations;
    S.front_f3_moved = front.f3_clamped || front.f3_moved_back;
    S.rear_f3_moved = rear.f3_clamped || rear.f3_moved_back;
    S.min_com_margin = balance.min_margin;
    S.min_self_clearance = balance.min_self_clearance;
    const Rect2 bare = detail::obstacleRect(x_o, w, h);
    S.min_sagittal_clearance = std::numeric_limits<double>::infinity();
    S.min_mesh_clearance = std::numeric_limits<double>::infinity();
    S.min_knee_flexion = std::numeric_limits<double>::infinity();
    S.max_joint_speed_ratio = 0;
    // (sample leg, its meshes' box lower bound) for the mesh minimum below.
    struct Bounded {
      double bound;
      const detail::LegData* leg;
      const detail::LegState* state;
    };
    std::vector<Bounded> by_bound;
    for (const detail::Sample& s : samples) {
      for (const auto& [leg, st] :
           {std::pair<const detail::LegData*, const detail::LegState*>{&front_leg, &s.front},
            {&rear_leg, &s.rear}}) {
        // Minima: a sample whose lower bound is no smaller than the current minimum cannot
        // change it.
        if (detail::legBoxRectDistance(st->posed, bare) < S.min_sagittal_clearance)
          S.min_sagittal_clearance =
              std::min(S.min_sagittal_clearance,
                       detail::legRectDistance(st->posed, bare, o.close_shank_gap));
        if (o.sagittal_meshes)
          by_bound.push_back({detail::legMeshRectLowerBound(*leg, st->posed.X_WM, bare), leg, st});
        S.min_knee_flexion = std::min(S.min_knee_flexion, st->q[detail::kKnee]);
        for (std::size_t k = 0; k < 6; ++k)
          if (leg->speed[k] > 0)
            S.max_joint_speed_ratio =
                std::max(S.max_joint_speed_ratio, std::abs(st->qdot[k]) / leg->speed[k]);
      }
    }
    // The mesh minimum, exactly as a pass in sample order with the running minimum as cutoff
    // would find it, with the samples taken closest bound first: once a bound reaches the
    // minimum, no later sample can go below it (legMeshRectDistance() would skip all its meshes).
    std::sort(by_bound.begin(), by_bound.end(),
              [](const Bounded& a, const Bounded& b) { return a.bound < b.bound; });
    for (const Bounded& b : by_bound) {
      if (b.bound >= S.min_mesh_clearance) break;
      S.min_mesh_clearance = std::min(
          S.min_mesh_clearance,
          detail::legMeshRectDistance(*b.leg, b.state->posed.X_WM, bare, S.min_mesh_clearance));
    }
    std::string notes;
    if (S.front_f3_moved || S.rear_f3_moved)
      notes += "; f3 moved back to keep x(t) monotone / clamped at x4 (" +
               std::string(S.front_f3_moved ? "front" : "") +
               (S.front_f3_moved && S.rear_f3_moved ? ", " : "") + (S.rear_f3_moved ? "rear" : "") +
               ")";
    log.push_back(
        {tried + (S.p0_used ? ", p0 raised " + fmt(S.p0_raise) + " m" : ""),
         "all checks passed: min sagittal clearance " + mm(S.min_sagittal_clearance) +
             (o.sagittal_meshes ? " (outline), " + mm(S.min_mesh_clearance) + " (meshes)" : "") +
             ", min CoM margin " + mm(S.min_com_margin) +
             (o.self_clearance > 0
                  ? ", min upper-body self clearance (lower bound) " +
                        std::string(S.min_self_clearance >= o.self_clearance ? ">= " : "") +
                        mm(std::min(S.min_self_clearance, o.self_clearance))
                  : "") +
             ", min knee " + deg(S.min_knee_flexion) + ", alpha2 " +
             deg(front.foot.control_points[1].alpha) + ", alpha3 " +
             deg(front.foot.control_points[2].alpha) + ", p'1 rule: " + phase3_rule + notes,
         ""});
    S.attempts = static_cast<int>(log.size());

    Plan plan = detail::assemblePlan(ctx, motion, samples, balance);
    plan.obstacle = obstacle;
    plan.obstacle_x = x_o;
    StepOverParameters P;
    P.step_length = s_l;
    P.obstacle_distance = x_o;
    P.alpha2 = front.foot.control_points[1].alpha;
    P.alpha3 = front.foot.control_points[2].alpha;
    for (const SagittalPose& c : front.foot.control_points)
      P.front_foot.emplace_back(c.x, c.z, c.alpha);
    for (const SagittalPose& c : rear.foot.control_points)
      P.rear_foot.emplace_back(c.x, c.z, c.alpha);
    P.waist_phase1 = front.waist.control_points;
    P.waist_phase3 = rear.waist.control_points;
    if (S.p0_used) P.p0 = raisedMidpoint(p4, p1p, S.p0_raise);
    P.waist_height = z;
    plan.parameters = P;
    plan.log = log;
    plan.generator = stepOverGeneratorName();

    StepOverTrajectories tr;
    tr.times = T;
    tr.front_foot = motion.front;
    tr.rear_foot = motion.rear;
    tr.front_foot_y = motion.front_y;
    tr.rear_foot_y = motion.rear_y;
    tr.approach = motion.waist[detail::kApproach];
    tr.phase1 = motion.waist[detail::kPhase1];
    tr.phase2 = motion.waist[detail::kPhase2];
    tr.phase3 = motion.waist[detail::kPhase3];
    tr.settle = motion.waist[detail::kSettle];
    result.trajectories = std::move(tr);
    result.plan = std::move(plan);
    result.feasible = true;
    result.reason.clear();
    return result;
  }
}

}  // namespace clearstep
