// The step-over planner (method.md steps 1-15) on the bundled HRP-2: the 50 x 150 mm box of the
// paper's experiment, the 200 mm obstacle, a grid of obstacles, and bad input.
//
// Oracles: the planner's formulas recomputed from the lookup (eq. (2), eq. (3), the f2 formula),
// full-model forward kinematics against the planned frames, the plan's own interpolation re-checked
// at 1 ms (sagittal clearance with exact predicates, CoM in the support polygon), the exact
// derivative of the foot polynomials (monotone x), the stance foot staying put between waypoints
// (the velocities must match the positions), finite differences of the waypoint positions.
#include <clearstep/geometry/kinematics.h>
#include <clearstep/planner/step_over_planner.h>

#include "step_over_hrp2.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>

namespace clearstep {
namespace {

constexpr double kPi = 3.14159265358979323846;

const test::Hrp2Planning& hrp2() {
  static const auto* r = new test::Hrp2Planning(CLEARSTEP_MESHES_DIR);
  return *r;
}

/** The paper's method as written (test::paperOptions()); tests/verify/test_verify_planned.cpp
 *  plans and verifies the same box with our defaults. */
using test::paperOptions;

/** The 50 x 150 mm box planned once with paperOptions(). */
const PlanResult& box150() {
  static const auto* r = new PlanResult(planStepOver(
      Obstacle{0.05, 0.15, 1.0}, hrp2().model, hrp2().profile, hrp2().lookup, paperOptions()));
  return *r;
}

std::string describe(const PlanResult& r) {
  std::string s = "reason: " + r.reason + "\nlog:\n";
  for (const PlanAttempt& a : r.log)
    s += "  tried " + a.tried + "\n    -> " + a.outcome + "\n    change: " + a.change + "\n";
  return s;
}

/** Configuration of the model from a plan state (the plan lists the model's joints in order). */
Eigen::VectorXd modelQ(const RobotModel& model, const Plan& plan, const Eigen::VectorXd& q_plan) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nq());
  for (std::size_t i = 0; i < plan.jointNames().size(); ++i)
    q[model.qIndex(plan.jointNames()[i])] = q_plan[static_cast<Eigen::Index>(i)];
  return q;
}

double rotationError(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

TEST(StepOverPlanner, Box50x150IsFeasibleAndReportsTheWaist) {
  const PlanResult& r = box150();
  ASSERT_TRUE(r.feasible) << describe(r);
  ASSERT_TRUE(r.plan);
  EXPECT_TRUE(r.reason.empty());
  ASSERT_FALSE(r.log.empty());
  EXPECT_NE(r.log.back().outcome.find("all checks passed"), std::string::npos);
  ASSERT_TRUE(r.plan->parameters);
  const StepOverParameters& P = *r.plan->parameters;
  const StepOverSummary& S = r.summary;
  std::cout << "[ 50 x 150 ] lookup: " << hrp2().lookup.source
            << (hrp2().committed_table ? "" : " (stand-in)") << "\n"
            << "  h_max(0.05) = " << S.h_max * 1000
            << " mm (paper 242.1 mm), r_h = " << S.height_ratio << "\n"
            << "  s_l = " << P.step_length * 1000 << " mm (eq. (2): " << S.step_length_eq2 * 1000
            << " mm), x_o = " << P.obstacle_distance * 1000 << " mm\n"
            << "  waist height " << P.waist_height * 1000
            << " mm (paper: 590 mm in simulation, about 540 mm in the experiment), eq. (5) "
            << S.waist_height_eq5 * 1000 << " mm, p0 raise " << S.p0_raise * 1000 << " mm\n"
            << "  alpha2 = " << P.alpha2 * 180 / kPi << " deg, alpha3 = " << P.alpha3 * 180 / kPi
            << " deg (front foot); rear foot " << P.rear_foot[1].z() * 180 / kPi << ", "
            << P.rear_foot[2].z() * 180 / kPi << " deg\n"
            << "  min sagittal clearance " << S.min_sagittal_clearance * 1000
            << " mm, min CoM margin " << S.min_com_margin * 1000 << " mm, " << r.log.size()
            << " log entries\n";
  // Eq. (2) and eq. (3) recomputed from the lookup.
  const FeasibilityLookup& L = hrp2().lookup;
  const double h_max = L.h_max(0.05), w_max = L.w_max(0.15);
  EXPECT_DOUBLE_EQ(S.h_max, h_max);
  const double s_eq2 = L.step_length(0.05) + 0.1 * (L.step_length(w_max) - L.step_length(0.05));
  EXPECT_NEAR(S.step_length_eq2, s_eq2, 1e-12);
  const double shrink = (S.step_length_eq2 - P.step_length) / 0.01;
  EXPECT_NEAR(shrink, std::round(shrink), 1e-9) << "s_l shrinks in 10 mm steps";
  const FootGeometry foot{hrp2().profile.toe_length, hrp2().profile.heel_length,
                          hrp2().profile.ankle_height};
  EXPECT_NEAR(P.obstacle_distance,
              foot.toe_length + (P.step_length - 0.05 - foot.toe_length - foot.heel_length) *
                                    (1 + 0.15 / h_max) / 2,
              1e-12);
  EXPECT_DOUBLE_EQ(*r.plan->obstacle_x, P.obstacle_distance);
  // Eq. (5): the waist starts from the mean of the two virtual obstacles' heights and only goes
  // down, in 5 mm steps.
  const double z5 = 0.5 * (L.waist_end_phase1(0.05).y() + L.waist_end_phase1(w_max).y());
  EXPECT_NEAR(S.waist_height_eq5, z5, 1e-12);
  const double lowered = (z5 - P.waist_height) / 0.005;
  EXPECT_GE(lowered, -1e-9);
  EXPECT_NEAR(lowered, std::round(lowered), 1e-9);
  // The f2 formula of step 8 with the planned alpha2.
  const InteriorPoints ip = interiorPoints(P.obstacle_distance, P.step_length,
                                           Obstacle{0.05, 0.15, 1.0}, P.alpha2, 0.0, foot);
  EXPECT_NEAR(P.front_foot[1].x(), ip.f2.x, 1e-12);
  EXPECT_NEAR(P.front_foot[1].y(), ip.f2.z, 1e-12);
  // f3 keeps its heel delta'_x beyond the far face and delta'_z above the top (both feet).
  for (const auto* f : {&P.front_foot, &P.rear_foot}) {
    const SagittalPose f3{(*f)[2].x(), (*f)[2].y(), (*f)[2].z()};
    const Eigen::Vector2d heel = heelPoint(f3, foot);
    EXPECT_GE(heel.x(), P.obstacle_distance + 0.05 + 0.02 - 1e-9);
    EXPECT_NEAR(heel.y(), 0.15 + 0.02, 1e-9);
    EXPECT_LE((*f)[2].x(), P.step_length + 1e-12);
  }
}

TEST(StepOverPlanner, Box50x150PlanShapeAndSupport) {
  const PlanResult& r = box150();
  ASSERT_TRUE(r.feasible) << describe(r);
  const Plan& plan = *r.plan;
  EXPECT_EQ(plan.robot(), hrp2().model.name());
  EXPECT_EQ(static_cast<int>(plan.jointNames().size()), hrp2().model.nq());
  EXPECT_EQ(plan.generator, stepOverGeneratorName());
  ASSERT_EQ(plan.support().size(), 5u);
  const char* phases[] = {"approach", "phase1", "phase2", "phase3", "settle"};
  const Support supports[] = {Support::Double, Support::Left, Support::Double, Support::Right,
                              Support::Double};  // the right foot swings first
  const PhaseDurations d;
  const double durations[] = {d.approach, d.phase1, d.phase2, d.phase3, d.settle};
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(plan.support()[i].phase, phases[i]);
    EXPECT_EQ(plan.support()[i].support, supports[i]);
    EXPECT_NEAR(plan.support()[i].t_end - plan.support()[i].t_begin, durations[i], 1e-12);
  }
  // Waypoints every 10 ms, finite, base upright.
  for (std::size_t k = 0; k < plan.waypoints().size(); ++k) {
    const PlanWaypoint& w = plan.waypoints()[k];
    ASSERT_TRUE(w.q.allFinite() && w.qdot.allFinite() && w.p_WB.allFinite() && w.v_WB.allFinite());
    EXPECT_LT(std::abs(w.R_WB.angularDistance(Eigen::Quaterniond::Identity())), 1e-15);
    if (k > 0) {
      EXPECT_LE(w.t - plan.waypoints()[k - 1].t, 0.01 + 1e-12);
    }
  }
  // The log: every entry says what was tried and what happened.
  for (const PlanAttempt& a : r.log) {
    EXPECT_FALSE(a.tried.empty());
    EXPECT_FALSE(a.outcome.empty());
  }
  EXPECT_EQ(plan.log.size(), r.log.size());
  ASSERT_EQ(plan.targets.size(), 3u);
  ASSERT_TRUE(r.trajectories);
}

TEST(StepOverPlanner, Box50x150ForwardKinematicsReproducesThePlannedFrames) {
  const PlanResult& r = box150();
  ASSERT_TRUE(r.feasible) << describe(r);
  const Plan& plan = *r.plan;
  const RobotModel& model = hrp2().model;
  double worst_p = 0, worst_R = 0;
  for (const FrameTrack& track : plan.targets) {
    ASSERT_EQ(track.t.size(), plan.waypoints().size());
    const int link = model.linkIndex(track.link);
    for (std::size_t k = 0; k < track.t.size(); ++k) {
      const PlanWaypoint& w = plan.waypoints()[k];
      ASSERT_DOUBLE_EQ(track.t[k], w.t);
      Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
      X_WB.translation() = w.p_WB;
      X_WB.linear() = w.R_WB.toRotationMatrix();
      const auto X_WL = forwardKinematics(model, X_WB, modelQ(model, plan, w.q));
      const Eigen::Isometry3d X_WF = X_WL[static_cast<std::size_t>(link)] * track.X_LF;
      worst_p = std::max(worst_p, (X_WF.translation() - track.X_WF[k].translation()).norm());
      worst_R = std::max(worst_R, rotationError(X_WF.linear(), track.X_WF[k].linear()));
    }
  }
  EXPECT_LT(worst_p, 1e-6);
  EXPECT_LT(worst_R, 1e-6);
  // The sole tracks follow the planned sagittal trajectories: y constant, (x, z) the ankle's
  // polynomial minus the sole offset along the sole normal.
  const StepOverTrajectories& tr = *r.trajectories;
  const double h_f = hrp2().profile.ankle_height;
  for (const auto& [track, foot, y] : {std::tuple<const FrameTrack*, const FootTrajectory*, double>{
                                           &plan.targets[0], &tr.front_foot, tr.front_foot_y},
                                       {&plan.targets[1], &tr.rear_foot, tr.rear_foot_y}}) {
    for (std::size_t k = 0; k < track->t.size(); ++k) {
      const SagittalPose a = foot->at(track->t[k]);
      const Eigen::Vector3d ankle =
          track->X_WF[k].translation() + track->X_WF[k].linear() * Eigen::Vector3d(0, 0, h_f);
      ASSERT_NEAR(ankle.x(), a.x, 1e-12);
      ASSERT_NEAR(ankle.z(), a.z, 1e-12);
      ASSERT_NEAR(ankle.y(), y, 1e-12);
    }
  }
}

TEST(StepOverPlanner, Box50x150PassesItsOwnChecksAtEveryMillisecond) {
  const PlanResult& r = box150();
  ASSERT_TRUE(r.feasible) << describe(r);
  StepOverCheckOptions o;     // 1 ms, the planner's default clearance, balance margin 0
  o.sagittal_meshes = false;  // the check the paper's method plans with (paperOptions())
  const StepOverChecks c = checkStepOverPlan(*r.plan, hrp2().model, hrp2().profile, o);
  EXPECT_GE(c.samples, 11000u);
  std::string first;
  for (std::size_t i = 0; i < std::min<std::size_t>(5, c.failures.size()); ++i)
    first += " [" + c.failures[i].check + " " + c.failures[i].part +
             " at t = " + std::to_string(c.failures[i].t) + "]";
  EXPECT_TRUE(c.ok()) << c.failure_count << " failing samples:" << first;
  EXPECT_GE(c.min_sagittal_clearance, StepOverOptions{}.sagittal_clearance - 1e-9);
  EXPECT_GT(c.min_com_margin, 0.0) << "the CoM ground projection leaves the support polygon";
  EXPECT_GE(c.min_swing_height, -1e-6);
}

TEST(StepOverPlanner, Box50x150FeetMoveForwardOnly) {
  const PlanResult& r = box150();
  ASSERT_TRUE(r.feasible) << describe(r);
  const StepOverTrajectories& tr = *r.trajectories;
  for (const FootTrajectory* f : {&tr.front_foot, &tr.rear_foot}) {
    const Extrema e = f->x.derivative().extrema(f->startTime(), f->endTime());
    EXPECT_GE(e.min, -1e-9) << "x'(t) = " << e.min << " m/s at t = " << e.t_min << " s";
  }
  // From the plan itself: both sole frames' x never decreases at 1 ms (tolerance for the
  // waypoint interpolation).
  const Plan& plan = *r.plan;
  const RobotModel& model = hrp2().model;
  const int feet[] = {model.linkIndex(hrp2().profile.right_leg.foot_link),
                      model.linkIndex(hrp2().profile.left_leg.foot_link)};
  double last[2] = {-1e9, -1e9}, worst = 0;
  for (double t = plan.startTime(); t <= plan.endTime(); t += 0.001) {
    const PlanState s = plan.state(t);
    const auto X_WL = forwardKinematics(model, s.X_WB, modelQ(model, plan, s.q));
    for (int i = 0; i < 2; ++i) {
      const double x = X_WL[static_cast<std::size_t>(feet[i])].translation().x();
      worst = std::max(worst, last[i] - x);
      last[i] = x;
    }
  }
  EXPECT_LT(worst, 1e-7) << "a foot moved back by " << worst << " m";
}

TEST(StepOverPlanner, Box50x150RearSoleStaysToeDownWhileLifting) {
  // The paper: the rear foot's sole angle stays positive because of the ankle pitch limit in the
  // negative direction. Here alpha2_min > 0 at the rear foot's f2 (the ankle limit binds), and the
  // sole angle is >= 0 from lift-off through f2 and until the foot is over the obstacle.
  const PlanResult& r = box150();
  ASSERT_TRUE(r.feasible) << describe(r);
  const FootTrajectory& rear = r.trajectories->rear_foot;
  EXPECT_GT(r.summary.rear_alpha2_min, 0.0) << "the ankle pitch limit should bind at f2";
  EXPECT_GE(rear.control_points[1].alpha, r.summary.rear_alpha2_min - 1e-12);
  const double x_far = r.plan->parameters->obstacle_distance + 0.05;
  // Until the ankle passes above the far face:
  double t_over = rear.endTime();
  for (double t = rear.startTime(); t <= rear.endTime(); t += 1e-3)
    if (rear.at(t).x >= x_far) {
      t_over = t;
      break;
    }
  const Extrema lifting = rear.alpha.extrema(rear.startTime(), t_over);
  EXPECT_GE(lifting.min, -1e-12) << "alpha = " << lifting.min * 180 / kPi
                                 << " deg at t = " << lifting.t_min << " s";
  const Extrema whole = rear.alpha.extrema(rear.startTime(), rear.endTime());
  std::cout << "[ 50 x 150 ] rear sole angle over Phase 3: min " << whole.min * 180 / kPi
            << " deg at t = " << whole.t_min
            << " s (alpha3 = " << rear.control_points[2].alpha * 180 / kPi << " deg), max "
            << whole.max * 180 / kPi << " deg; until the ankle is over the far face (t = " << t_over
            << " s): min " << lifting.min * 180 / kPi << " deg\n";
}

TEST(StepOverPlanner, Box50x150VelocitiesMatchPositions) {
  const PlanResult& r = box150();
  ASSERT_TRUE(r.feasible) << describe(r);
  const Plan& plan = *r.plan;
  const auto& w = plan.waypoints();
  // Central differences of the positions agree with the velocities (second order, 10 ms).
  double worst = 0;
  for (std::size_t k = 1; k + 1 < w.size(); ++k) {
    const Eigen::VectorXd fd = (w[k + 1].q - w[k - 1].q) / (w[k + 1].t - w[k - 1].t);
    worst = std::max(worst, (fd - w[k].qdot).cwiseAbs().maxCoeff());
    const Eigen::Vector3d vfd = (w[k + 1].p_WB - w[k - 1].p_WB) / (w[k + 1].t - w[k - 1].t);
    worst = std::max(worst, (vfd - w[k].v_WB).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 5e-3) << "rad/s or m/s";
  // Between waypoints the interpolated stance foot stays on its spot (the verifier's stance
  // slide tolerance is 0.1 mm): this holds only when the velocities match the positions.
  const RobotModel& model = hrp2().model;
  const int rear_foot = model.linkIndex(hrp2().profile.left_leg.foot_link);
  const int front_foot = model.linkIndex(hrp2().profile.right_leg.foot_link);
  double slide = 0;
  for (std::size_t k = 0; k + 1 < w.size(); ++k) {
    const double t = 0.5 * (w[k].t + w[k + 1].t);
    const PlanState s = plan.state(t);
    const auto X_WL = forwardKinematics(model, s.X_WB, modelQ(model, plan, s.q));
    const bool rear_down = s.phase == "approach" || s.phase == "phase1" || s.phase == "phase2";
    const bool front_down = s.phase == "phase2" || s.phase == "phase3" || s.phase == "settle";
    if (rear_down) {  // the rear (left) foot stands at x = 0
      const Eigen::Vector3d p = X_WL[static_cast<std::size_t>(rear_foot)].translation();
      slide = std::max(slide, std::abs(p.x()));
    }
    if (front_down) {  // the front (right) foot stands at x = s_l
      const Eigen::Vector3d p = X_WL[static_cast<std::size_t>(front_foot)].translation();
      slide = std::max(slide, std::abs(p.x() - plan.parameters->step_length));
    }
  }
  EXPECT_LT(slide, 1e-4) << "m";
}

TEST(StepOverPlanner, Box50x150JointsWithinLimits) {
  const PlanResult& r = box150();
  ASSERT_TRUE(r.feasible) << describe(r);
  const Plan& plan = *r.plan;
  const RobotModel& model = hrp2().model;
  for (std::size_t i = 0; i < plan.jointNames().size(); ++i) {
    const JointLimits& lim =
        model.joints()[static_cast<std::size_t>(model.jointIndex(plan.jointNames()[i]))].limits;
    const Extrema e = plan.joint(i).extrema(plan.startTime(), plan.endTime());
    if (lim.has_position_limits) {
      EXPECT_GE(e.min, lim.lower - 1e-6) << plan.jointNames()[i];
      EXPECT_LE(e.max, lim.upper + 1e-6) << plan.jointNames()[i];
    }
    if (lim.velocity > 0) {
      EXPECT_LE(plan.maxJointSpeed(i, plan.startTime(), plan.endTime()), lim.velocity * 1.0001)
          << plan.jointNames()[i];
    }
  }
  // The head stays at its standing posture (the balance uses chest and arms only).
  for (const char* head : {"HEAD_JOINT0", "HEAD_JOINT1"}) {
    const auto it = std::find(plan.jointNames().begin(), plan.jointNames().end(), head);
    ASSERT_NE(it, plan.jointNames().end());
    const std::size_t i = static_cast<std::size_t>(it - plan.jointNames().begin());
    const Extrema e = plan.joint(i).extrema(plan.startTime(), plan.endTime());
    EXPECT_EQ(e.min, e.max) << head;
  }
}

TEST(StepOverPlanner, Box50x150P0RaiseWhenTheWaistMovesLittle) {
  const PlanResult& r = box150();
  ASSERT_TRUE(r.feasible) << describe(r);
  const StepOverSummary& S = r.summary;
  const StepOverParameters& P = *r.plan->parameters;
  if (!S.p0_used) {
    EXPECT_FALSE(P.p0);
    GTEST_SKIP() << "this plan needed no p0 raise";
  }
  ASSERT_TRUE(P.p0);
  // p0 is the middle of p4 p'1 raised by the reported amount, in 5 mm steps, and the Phase 2
  // waist passes it half-way through Phase 2.
  const Eigen::Vector3d mid = 0.5 * (P.waist_phase1.back() + P.waist_phase3.front());
  EXPECT_NEAR((*P.p0 - mid).head<2>().norm(), 0.0, 1e-12);
  EXPECT_NEAR(P.p0->z() - mid.z(), S.p0_raise, 1e-12);
  EXPECT_NEAR(S.p0_raise / 0.005, std::round(S.p0_raise / 0.005), 1e-9);
  const PhaseTimes& T = r.trajectories->times;
  EXPECT_NEAR(r.trajectories->phase2.at(0.5 * (T.phase2_start + T.phase3_start)).z(), P.p0->z(),
              1e-9);
  bool logged = false;
  for (const PlanAttempt& a : r.log) logged |= a.change.find("step 13") != std::string::npos;
  EXPECT_TRUE(logged);
  // With the raise forbidden the same obstacle is not planned this way.
  StepOverOptions never = paperOptions();
  never.p0_policy = P0Policy::Never;
  never.waypoint_period = 0.05;
  const PlanResult n =
      planStepOver(Obstacle{0.05, 0.15, 1.0}, hrp2().model, hrp2().profile, hrp2().lookup, never);
  for (const PlanAttempt& a : n.log) EXPECT_EQ(a.change.find("step 13"), std::string::npos);
  if (n.feasible) {
    EXPECT_FALSE(n.plan->parameters->p0);
  }
}

// StepOverOptions::shank_collision_max_raise: on the 20 x 150 mm box the rear shank comes within
// the clearance with eq. (5)'s waist at every step length (the p0 raise and the swing-foot raise
// do not move it away, and a shorter step brings the obstacle closer to the rear foot); with the
// raise turned off the box is infeasible. The planner starts the waist higher instead, and the
// plan passes its own checks at every 1 ms. (It was the 50 x 160 mm box before the Phase-3 lift
// followed the rear foot, StepOverOptions::phase3_lift_follows_foot; that box now plans without.)
TEST(StepOverPlanner, Box20x150RearShankRaisesTheWaistInsteadOfShrinkingTheStep) {
  // With the waist not turned (StepOverOptions::waist_yaw = 0): turned 15 deg, the box plans
  // without the raise.
  const Obstacle box{0.02, 0.15, 1.0};
  StepOverOptions on;
  on.waist_yaw = 0;
  StepOverOptions off = on;
  off.shank_collision_max_raise = 0.0;
  const PlanResult without = planStepOver(box, hrp2().model, hrp2().profile, hrp2().lookup, off);
  EXPECT_FALSE(without.feasible) << "plans without the raise: the test no longer shows it";
  const PlanResult r = planStepOver(box, hrp2().model, hrp2().profile, hrp2().lookup, on);
  ASSERT_TRUE(r.feasible) << describe(r);
  bool raised = false;
  for (const PlanAttempt& a : r.log)
    raised |= a.change.find("shank is near the obstacle: the waist starts") != std::string::npos;
  EXPECT_TRUE(raised) << describe(r);
  EXPECT_GT(r.summary.waist_height, r.summary.waist_height_eq5 + 1e-9);
  EXPECT_LE(r.summary.waist_height,
            r.summary.waist_height_eq5 + StepOverOptions{}.shank_collision_max_raise + 1e-9);
  const StepOverChecks c = checkStepOverPlan(*r.plan, hrp2().model, hrp2().profile);
  EXPECT_TRUE(c.ok()) << c.failure_count << " failing samples";
  EXPECT_GE(c.min_sagittal_clearance, StepOverOptions{}.sagittal_clearance - 1e-9);
}

// StepOverOptions::phase3_lift_follows_foot: on the 50 x 170 mm box the rear knee, passing under
// the hip just after the rear foot lifts, sweeps within the clearance of the obstacle when the
// Phase-3 lift follows the equal-ratio spline; with the lift rising with the rear ankle the box
// plans. The plan's Phase-3 hip never rises faster than the rear ankle, and half a second into
// Phase 3 it is higher than the spline's.
TEST(StepOverPlanner, Box50x170NeedsTheLiftThatFollowsTheRearFoot) {
  const Obstacle box{0.05, 0.17, 1.0};
  StepOverOptions spline;
  spline.phase3_lift_follows_foot = false;
  const PlanResult without = planStepOver(box, hrp2().model, hrp2().profile, hrp2().lookup, spline);
  EXPECT_FALSE(without.feasible) << "plans with the spline lift: the test no longer shows it";
  const PlanResult r = planStepOver(box, hrp2().model, hrp2().profile, hrp2().lookup);
  ASSERT_TRUE(r.feasible) << describe(r);
  const StepOverChecks c = checkStepOverPlan(*r.plan, hrp2().model, hrp2().profile);
  EXPECT_TRUE(c.ok()) << c.failure_count << " failing samples";
  const StepOverTrajectories& tr = *r.trajectories;
  const double t0 = tr.times.phase3_start, z0 = tr.phase3.at(t0).z();
  const double ankle0 = tr.rear_foot.at(t0).z;
  const double lift = StepOverOptions{}.phase3_waist_lift;
  double top = 0;
  for (double t = t0; t <= tr.times.settle_start; t += 0.001) {
    const double rise = tr.phase3.at(t).z() - z0;
    if (top < lift - 1e-12) {  // while the hip rises: no faster than the ankle
      EXPECT_LE(rise, tr.rear_foot.at(t).z - ankle0 + 1e-9) << t;
    }
    EXPECT_LE(rise, lift + 1e-12) << t;
    top = std::max(top, rise);
  }
  EXPECT_NEAR(top, lift, 1e-9);
  // The spline through the same points (the plan's Phase-3 waist control points, lifted).
  const auto& p = tr.phase3.control_points;
  const WaistTrajectory equal_ratio = makeEqualRatioWaistTrajectory(
      Eigen::Vector3d(p[0].x(), p[0].y(), z0), Eigen::Vector3d(p[3].x(), p[3].y(), z0),
      tr.rear_foot, {0.0, top, top, top});
  EXPECT_GT(tr.phase3.at(t0 + 0.5).z(), equal_ratio.at(t0 + 0.5).z() + 0.005);
}

// The paper's Fig. 8 box, r_h = 0.90 of our h_max(50 mm) = 221.9 mm. With the defaults it has no
// plan: the stance (rear) knee comes within 10 mm of the near top edge in Phase 1 at every
// waist height that leaves the front foot in reach at p4 (meshes/hrp2/README-feasibility.md,
// "Where the planner loses to the model"). Turning the pelvis (StepOverOptions::waist_yaw)
// moves the front hip forward and the stance hip back by 60 mm sin(yaw) each, which removes
// that bind; test::fig8Options() gives the rest.
TEST(StepOverPlanner, Box50x200PlansWithTheTurnedWaist) {
  const Obstacle box{0.05, 0.20, 1.0};
  const StepOverOptions o = test::fig8Options();
  const PlanResult r = planStepOver(box, hrp2().model, hrp2().profile, hrp2().lookup, o);
  ASSERT_TRUE(r.feasible) << describe(r);
  StepOverCheckOptions c;
  c.sagittal_clearance = o.sagittal_clearance;
  const StepOverChecks checks = checkStepOverPlan(*r.plan, hrp2().model, hrp2().profile, c);
  EXPECT_TRUE(checks.ok()) << checks.failure_count << " failing samples";
  // Eq. (3) leaves the landing heel (s_l - w - d1 - d2)(1 - r_h)/2 before the far face: the
  // reason the default 10 mm clearance cannot hold here.
  const StepOverParameters& P = *r.plan->parameters;
  const double d1 = hrp2().profile.toe_length, d2 = hrp2().profile.heel_length;
  const double gap = P.step_length - d2 - (P.obstacle_distance + box.depth);
  EXPECT_NEAR(gap, (P.step_length - box.depth - d1 - d2) * (1 - r.summary.height_ratio) / 2, 1e-12);
  EXPECT_LT(gap, 0.01);
  EXPECT_GT(gap, o.sagittal_clearance);
  std::cout << "[ 50 x 200, waist yaw 20 deg ] s_l " << P.step_length * 1000 << " mm, waist "
            << r.summary.waist_height * 1000 << " mm (paper: 590 mm), landing heel " << gap * 1000
            << " mm from the far face\n";
  // Without the turn the same options find no plan.
  StepOverOptions straight = o;
  straight.waist_yaw = 0;
  EXPECT_FALSE(planStepOver(box, hrp2().model, hrp2().profile, hrp2().lookup, straight).feasible);
}

// StepOverOptions::waist_yaw: the base turns by Rz(yaw(t)), 0 before Phase 1 and after Phase 3,
// the full angle through Phase 2, monotone in between; each hip moves a sin(yaw) along x (a the
// hip's lateral offset); the sign follows the swing foot.
TEST(StepOverPlanner, WaistYawTurnsThePelvisAndMovesEachHipBySinYaw) {
  const double yaw = 20 * kPi / 180;
  for (const SwingFoot swing : {SwingFoot::Right, SwingFoot::Left}) {
    StepOverOptions o;
    o.waist_yaw = yaw;
    o.swing_foot = swing;
    o.waypoint_period = 0.05;
    const PlanResult r =
        planStepOver(Obstacle{0.05, 0.15, 1.0}, hrp2().model, hrp2().profile, hrp2().lookup, o);
    ASSERT_TRUE(r.feasible) << describe(r);
    const double sign = swing == SwingFoot::Right ? 1.0 : -1.0;
    const auto& sup = r.plan->support();
    ASSERT_EQ(sup.size(), 5u);
    double last = 0;
    for (const PlanWaypoint& w : r.plan->waypoints()) {
      const Eigen::AngleAxisd aa(w.R_WB);
      const double angle = aa.angle() < 1e-15 ? 0.0 : aa.angle() * aa.axis().z();
      EXPECT_LT((aa.angle() * aa.axis() - angle * Eigen::Vector3d::UnitZ()).norm(), 1e-12);
      if (w.t <= sup[1].t_begin || w.t >= sup[3].t_end) {
        EXPECT_NEAR(angle, 0.0, 1e-12) << "t = " << w.t;
      } else if (w.t >= sup[2].t_begin && w.t <= sup[2].t_end) {
        EXPECT_NEAR(angle, sign * yaw, 1e-12) << "t = " << w.t;
      } else if (w.t < sup[2].t_begin) {
        EXPECT_GE(sign * angle, sign * last - 1e-12) << "t = " << w.t;
      } else {
        EXPECT_LE(sign * angle, sign * last + 1e-12) << "t = " << w.t;
      }
      last = angle;
    }
    const PlanState s = r.plan->state(0.5 * (sup[2].t_begin + sup[2].t_end));
    const RobotModel& model = hrp2().model;
    const auto X = forwardKinematics(model, s.X_WB, modelQ(model, *r.plan, s.q));
    auto hipX = [&](const char* link) {
      return X[static_cast<std::size_t>(model.linkIndex(link))].translation().x() -
             s.X_WB.translation().x();
    };
    // a: the hip's lateral offset from the waist origin, from the model at zero posture.
    const auto X0 =
        forwardKinematics(model, Eigen::Isometry3d::Identity(), Eigen::VectorXd::Zero(model.nq()));
    const double a =
        std::abs(X0[static_cast<std::size_t>(model.linkIndex("RLEG_LINK0"))].translation().y());
    ASSERT_GT(a, 0.01);
    EXPECT_NEAR(hipX("RLEG_LINK0"), sign * a * std::sin(yaw), 1e-9);
    EXPECT_NEAR(hipX("LLEG_LINK0"), -sign * a * std::sin(yaw), 1e-9);
  }
}

TEST(StepOverPlanner, LeftFootFirstMirrorsTheSupport) {
  StepOverOptions o;
  o.swing_foot = SwingFoot::Left;
  o.waypoint_period = 0.05;
  const PlanResult r =
      planStepOver(Obstacle{0.05, 0.15, 1.0}, hrp2().model, hrp2().profile, hrp2().lookup, o);
  if (!r.feasible) {
    EXPECT_FALSE(r.reason.empty());
    GTEST_SKIP() << "left foot first is infeasible here: " << r.reason;
  }
  ASSERT_EQ(r.plan->support().size(), 5u);
  EXPECT_EQ(r.plan->support()[1].support, Support::Right);
  EXPECT_EQ(r.plan->support()[3].support, Support::Left);
  EXPECT_GT(r.trajectories->front_foot_y, 0.0);  // the left foot swings first
  StepOverCheckOptions c;
  c.sample_period = 0.05;
  EXPECT_TRUE(checkStepOverPlan(*r.plan, hrp2().model, hrp2().profile, c).ok());
}

TEST(StepOverPlanner, ObstacleGridGivesAPlanOrAReason) {
  // 20 depths x 10 heights, up to and past h_max; coarse waypoints to keep the run short.
  StepOverOptions o;
  o.waypoint_period = 0.05;
  StepOverCheckOptions c;
  c.sample_period = 0.05;
  const FeasibilityLookup& L = hrp2().lookup;
  int planned = 0, rejected_step1 = 0, total = 0;
  for (int i = 0; i < 20; ++i) {
    const double w = 0.01 + (0.30 - 0.01) * i / 19.0;
    const double h_max = L.h_max(w);
    for (int j = 0; j < 10; ++j) {
      const double h = 0.02 + (1.15 * h_max - 0.02) * j / 9.0;
      const Obstacle obstacle{w, h, 1.0};
      ++total;
      PlanResult r;
      ASSERT_NO_THROW(r = planStepOver(obstacle, hrp2().model, hrp2().profile, L, o))
          << "w = " << w << ", h = " << h;
      if (h >= h_max) {
        EXPECT_FALSE(r.feasible) << "w = " << w << ", h = " << h;
        EXPECT_NE(r.reason.find("step 1"), std::string::npos) << r.reason;
        ++rejected_step1;
      }
      if (!r.feasible) {
        EXPECT_FALSE(r.reason.empty()) << "w = " << w << ", h = " << h;
        EXPECT_FALSE(r.plan);
        continue;
      }
      ++planned;
      ASSERT_TRUE(r.plan);
      for (const PlanWaypoint& wp : r.plan->waypoints())
        ASSERT_TRUE(wp.q.allFinite() && wp.qdot.allFinite() && wp.p_WB.allFinite())
            << "w = " << w << ", h = " << h;
      const StepOverChecks checks = checkStepOverPlan(*r.plan, hrp2().model, hrp2().profile, c);
      EXPECT_TRUE(checks.ok()) << "w = " << w << ", h = " << h << ": " << checks.failure_count
                               << " failing samples";
      EXPECT_TRUE(std::isfinite(r.summary.min_com_margin));
    }
  }
  std::cout << "[ grid ] " << total << " obstacles: " << planned << " planned, " << rejected_step1
            << " rejected by step 1 (h >= h_max), " << total - planned - rejected_step1
            << " infeasible later\n";
  EXPECT_GE(total, 200);
  EXPECT_GT(planned, 0);
}

TEST(StepOverPlanner, InfeasibleObstaclesAreResults) {
  const test::Hrp2Planning& R = hrp2();
  const double h_max = R.lookup.h_max(0.05);
  const PlanResult tall = planStepOver(Obstacle{0.05, h_max, 1.0}, R.model, R.profile, R.lookup);
  EXPECT_FALSE(tall.feasible);
  EXPECT_FALSE(tall.plan);
  EXPECT_NE(tall.reason.find("step 1"), std::string::npos) << tall.reason;
  EXPECT_NE(tall.reason.find("h_max"), std::string::npos) << tall.reason;
  const PlanResult deep =
      planStepOver(Obstacle{R.lookup.max_depth + 0.1, 0.05, 1.0}, R.model, R.profile, R.lookup);
  EXPECT_FALSE(deep.feasible);
  EXPECT_NE(deep.reason.find("outside"), std::string::npos) << deep.reason;
}

TEST(StepOverPlanner, BadInputThrows) {
  const test::Hrp2Planning& R = hrp2();
  EXPECT_THROW(planStepOver(Obstacle{-0.05, 0.15, 1.0}, R.model, R.profile, R.lookup),
               std::invalid_argument);
  StepOverOptions o;
  o.waypoint_period = 0;
  try {
    planStepOver(Obstacle{0.05, 0.15, 1.0}, R.model, R.profile, R.lookup, o);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("validateStepOverOptions(): waypoint_period = 0"),
              std::string::npos)
        << e.what();
  }
  o = StepOverOptions{};
  o.lambda = 1.5;
  EXPECT_THROW(planStepOver(Obstacle{0.05, 0.15, 1.0}, R.model, R.profile, R.lookup, o),
               std::invalid_argument);
  FeasibilityLookup broken = R.lookup;
  broken.w_max = nullptr;
  EXPECT_THROW(planStepOver(Obstacle{0.05, 0.15, 1.0}, R.model, R.profile, broken),
               std::invalid_argument);
  FeasibilityLookup nan_table = R.lookup;
  nan_table.step_length = [](double) { return std::nan(""); };
  EXPECT_THROW(planStepOver(Obstacle{0.05, 0.15, 1.0}, R.model, R.profile, nan_table),
               std::runtime_error);
  for (const double yaw : {-0.1, 0.9, std::nan("")}) {
    o = StepOverOptions{};
    o.waist_yaw = yaw;
    EXPECT_THROW(planStepOver(Obstacle{0.05, 0.15, 1.0}, R.model, R.profile, R.lookup, o),
                 std::invalid_argument)
        << yaw;
  }
  EXPECT_EQ(p0PolicyFromString("always"), P0Policy::Always);
  EXPECT_THROW(p0PolicyFromString("sometimes"), std::invalid_argument);
}

TEST(StepOverPlanner, CheckFindsACollisionItWasNotToldAbout) {
  // Metamorphic: move the recorded obstacle under the swing foot's path; the 1 ms check must
  // report sagittal failures, and the clearance it measures must drop.
  const PlanResult& r = box150();
  ASSERT_TRUE(r.feasible) << describe(r);
  Plan moved = *r.plan;
  moved.obstacle_x = *r.plan->obstacle_x + 0.15;  // under the landing front foot
  StepOverCheckOptions o;
  o.sample_period = 0.01;
  const StepOverChecks c = checkStepOverPlan(moved, hrp2().model, hrp2().profile, o);
  EXPECT_FALSE(c.ok());
  EXPECT_GT(c.failure_count, 0u);
  EXPECT_EQ(c.failures.front().check, "sagittal");
  EXPECT_EQ(c.min_sagittal_clearance, 0.0);
  Plan none = *r.plan;
  none.obstacle.reset();
  EXPECT_THROW(checkStepOverPlan(none, hrp2().model, hrp2().profile), std::invalid_argument);
}

}  // namespace
}  // namespace clearstep
