// Tests of the verifier's sampled checks (verify/src/sampled_checks.h): plan-to-model mapping,
// sample times, joint limits, balance (support polygon, CoM, ZMP), stance, kinematic
// consistency and the sagittal 2D/3D cross-validation. Oracles: closed forms (limits pushed by
// a known amount, margins in rectangles, ZMP of a uniformly accelerated body and of a spinning
// wheel, rigid slides), FK itself (tracks), and fake 3D oracles with known answers.
#include "plan_fixtures.h"
#include "sampled_checks.h"

#include <gtest/gtest.h>

#include <clearstep/geometry/kinematics.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace clearstep {
namespace {

using detail::BalanceState;
using detail::PlanModelMap;
using test::deg;
using test::FixturePose;
using test::makeTestBiped;
using test::planFromFunction;
using test::standingPlan;
using test::TestRobot;

const double kPi = std::acos(-1.0);

/** x of both ankles of the test biped at half-sitting (closed form of its leg geometry). */
double standingAnkleX() { return 0.3 * (std::sin(deg(26)) - std::sin(deg(24))); }

template <typename F>
std::string messageOf(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no std::invalid_argument thrown)";
}

/** Every violation's detail, one per line, for failure messages. */
std::string details(const VerificationReport& r) {
  std::string out;
  for (const Violation& v : r.violations) out += v.detail + "\n";
  return out;
}

std::vector<Violation> ofKind(const VerificationReport& r, CheckKind kind) {
  std::vector<Violation> out;
  for (const Violation& v : r.violations)
    if (v.kind == kind) out.push_back(v);
  return out;
}

/** A body on a wheel: BODY (root, 10 kg, CoM (0.02, 0.01, 0.5)), revolute WHEEL about `axis`
 *  at (0, 0, 0.5) carrying WHEEL_LINK (2 kg, CoM on the axis, inertia diag(0.1, 0.3, 0.2)),
 *  and a massless CAMERA on a fixed joint. */
RobotModel makeWheelRobot(const Eigen::Vector3d& axis) {
  std::vector<Link> links(3);
  links[0].name = "BODY";
  links[0].inertial.mass = 10;
  links[0].inertial.p_LCm = Eigen::Vector3d(0.02, 0.01, 0.5);
  links[0].inertial.I_Cm_L = Eigen::Vector3d(0.5, 0.5, 0.5).asDiagonal();
  links[1].name = "WHEEL_LINK";
  links[1].inertial.mass = 2;
  links[1].inertial.I_Cm_L = Eigen::Vector3d(0.1, 0.3, 0.2).asDiagonal();
  links[2].name = "CAMERA";
  std::vector<Joint> joints(2);
  joints[0].name = "WHEEL";
  joints[0].type = JointType::Continuous;
  joints[0].parent_link = 0;
  joints[0].child_link = 1;
  joints[0].X_PJ.translation() = Eigen::Vector3d(0, 0, 0.5);
  joints[0].axis_J = axis;
  joints[1].name = "CAMERA_MOUNT";
  joints[1].type = JointType::Fixed;
  joints[1].parent_link = 0;
  joints[1].child_link = 2;
  return RobotModel("wheel_robot", std::move(links), std::move(joints));
}

Plan twoWaypointPlan(const std::string& robot, const std::vector<std::string>& joints,
                     const Eigen::VectorXd& q) {
  std::vector<PlanWaypoint> w(2);
  w[0].t = 0;
  w[1].t = 1;
  for (PlanWaypoint& p : w) {
    p.q = q;
    p.qdot = Eigen::VectorXd::Constant(q.size(), 0.25);
  }
  return Plan(robot, joints, w, {{0, 1, Support::Double, "stand"}});
}

// ---------------------------------------------------------------------------------------------
// Mapping and sample times

TEST(SampledMapping, MapsPlanJointsAndListsMissingOnes) {
  const TestRobot robot = makeTestBiped();
  const RobotModel& model = robot.model;
  const Plan plan =
      twoWaypointPlan("test_biped", {"LLEG_JOINT3", "RLEG_JOINT2"}, Eigen::Vector2d(0.3, -0.2));
  std::vector<std::string> missing;
  const PlanModelMap map = detail::mapPlanToModel(plan, model, &missing);
  ASSERT_EQ(map.q_of_plan_joint.size(), 2u);
  EXPECT_EQ(map.q_of_plan_joint[0], model.qIndex("LLEG_JOINT3"));
  EXPECT_EQ(map.q_of_plan_joint[1], model.qIndex("RLEG_JOINT2"));
  ASSERT_EQ(map.plan_joint_of_q.size(), static_cast<std::size_t>(model.nq()));
  int mapped = 0;
  for (int qi = 0; qi < model.nq(); ++qi) {
    const int pj = map.plan_joint_of_q[static_cast<std::size_t>(qi)];
    if (pj >= 0) {
      ++mapped;
      EXPECT_EQ(map.q_of_plan_joint[static_cast<std::size_t>(pj)], qi);
    }
  }
  EXPECT_EQ(mapped, 2);
  EXPECT_EQ(missing.size(), static_cast<std::size_t>(model.nq() - 2));
  EXPECT_NE(std::find(missing.begin(), missing.end(), "CHEST_JOINT1"), missing.end());
  EXPECT_EQ(std::find(missing.begin(), missing.end(), "LLEG_JOINT3"), missing.end());

  const PlanState s = plan.state(0.0);
  const Eigen::VectorXd q = detail::modelConfiguration(map, s, model.nq());
  const Eigen::VectorXd v = detail::modelVelocity(map, s, model.nq());
  ASSERT_EQ(q.size(), model.nq());
  for (int qi = 0; qi < model.nq(); ++qi) {
    const int pj = map.plan_joint_of_q[static_cast<std::size_t>(qi)];
    EXPECT_EQ(q[qi], pj < 0 ? 0.0 : s.q[pj]) << qi;
    EXPECT_EQ(v[qi], pj < 0 ? 0.0 : s.qdot[pj]) << qi;
  }
  EXPECT_NEAR(q[model.qIndex("LLEG_JOINT3")], 0.3, 1e-15);
  EXPECT_NEAR(v[model.qIndex("RLEG_JOINT2")], 0.25, 1e-12);
  EXPECT_NE(messageOf([&] {
              detail::modelConfiguration(map, s, model.nq() + 1);
            }).find("modelConfiguration()"),
            std::string::npos);
}

TEST(SampledMapping, RejectsUnknownAndFixedJointsAndAnotherRobot) {
  const RobotModel model = makeWheelRobot(Eigen::Vector3d::UnitY());
  const std::string unknown = messageOf([&] {
    detail::mapPlanToModel(
        twoWaypointPlan("wheel_robot", {"WHEEL", "NO_SUCH_JOINT"}, Eigen::Vector2d(0, 0)), model);
  });
  EXPECT_EQ(unknown.rfind("mapPlanToModel():", 0), 0u) << unknown;
  EXPECT_NE(unknown.find("NO_SUCH_JOINT"), std::string::npos) << unknown;
  const std::string fixed = messageOf([&] {
    detail::mapPlanToModel(
        twoWaypointPlan("wheel_robot", {"CAMERA_MOUNT"}, Eigen::VectorXd::Zero(1)), model);
  });
  EXPECT_EQ(fixed.rfind("mapPlanToModel():", 0), 0u) << fixed;
  EXPECT_NE(fixed.find("CAMERA_MOUNT"), std::string::npos) << fixed;
  const std::string robot = messageOf([&] {
    detail::mapPlanToModel(twoWaypointPlan("hrp2", {"WHEEL"}, Eigen::VectorXd::Zero(1)), model);
  });
  EXPECT_EQ(robot.rfind("mapPlanToModel():", 0), 0u) << robot;
  EXPECT_NE(robot.find("hrp2"), std::string::npos) << robot;
  EXPECT_NE(robot.find("wheel_robot"), std::string::npos) << robot;
}

TEST(SampledMapping, SampleTimesCoverStartPeriodAndEnd) {
  const RobotModel model = makeWheelRobot(Eigen::Vector3d::UnitY());
  const FixturePose still{Eigen::Isometry3d::Identity(), Eigen::VectorXd::Zero(1)};
  const Plan plan = planFromFunction(model, {0.5, 1.7}, [&](double) { return still; });
  const std::vector<double> t = detail::sampleTimes(plan, 0.25);
  const std::vector<double> expected{0.5, 0.75, 1.0, 1.25, 1.5, 1.7};
  ASSERT_EQ(t.size(), expected.size());
  for (std::size_t i = 0; i < t.size(); ++i) EXPECT_NEAR(t[i], expected[i], 1e-15) << i;
  EXPECT_EQ(t.back(), 1.7);

  // A period that divides the span: the end appears once, exactly.
  const Plan unit = planFromFunction(model, {0.0, 1.0}, [&](double) { return still; });
  const std::vector<double> u = detail::sampleTimes(unit, 0.1);
  ASSERT_EQ(u.size(), 11u);
  EXPECT_EQ(u.front(), 0.0);
  EXPECT_EQ(u.back(), 1.0);
  for (std::size_t i = 1; i < u.size(); ++i) EXPECT_NEAR(u[i] - u[i - 1], 0.1, 1e-12) << i;
  EXPECT_EQ(detail::sampleTimes(unit, 0.001).size(), 1001u);
  EXPECT_EQ(detail::sampleTimes(unit, 5.0).size(), 2u);

  for (double bad : {0.0, -0.001, std::nan("")}) {
    const std::string m = messageOf([&] { detail::sampleTimes(unit, bad); });
    EXPECT_EQ(m.rfind("sampleTimes():", 0), 0u) << m;
  }
}

TEST(SampledMapping, ViolatingStretchesAreMaximalRunsWithTheirWorst) {
  const std::vector<double> t{0, 1, 2, 3, 4, 5, 6, 7};
  const std::vector<double> e{-1, 2, 3, -1, 0, 5, 1, 0.5};
  const std::vector<detail::Stretch> s = detail::violatingStretches(t, e);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].first, 1u);
  EXPECT_EQ(s[0].last, 2u);
  EXPECT_EQ(s[0].worst, 2u);
  EXPECT_EQ(s[1].first, 5u);
  EXPECT_EQ(s[1].last, 7u);
  EXPECT_EQ(s[1].worst, 5u);
  EXPECT_TRUE(detail::violatingStretches(t, std::vector<double>(8, 0.0)).empty());
  EXPECT_THROW(detail::violatingStretches(t, {1.0}), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// Joint limits

/** The biped at half-sitting with waypoints at `times`; joint values overridden per waypoint
 *  (degrees), all velocities zero unless given. */
Plan bipedWaypointPlan(const TestRobot& robot, const std::vector<double>& times,
                       const std::map<std::string, std::vector<double>>& joint_deg) {
  const Eigen::VectorXd stand = standingConfiguration(robot.profile, robot.model);
  std::vector<Eigen::VectorXd> q(times.size(), stand),
      qdot(times.size(), Eigen::VectorXd::Zero(stand.size()));
  for (const auto& [name, values] : joint_deg)
    for (std::size_t k = 0; k < times.size(); ++k)
      q[k][robot.model.qIndex(name)] = deg(values.at(k));
  return test::planThroughWaypoints(robot.model, test::standingBasePose(robot.profile), times, q,
                                    qdot);
}

VerificationReport limitsReport(const TestRobot& robot, const Plan& plan,
                                const VerifyOptions& options = {}) {
  VerificationReport report;
  detail::checkJointLimits(plan, robot.model, detail::mapPlanToModel(plan, robot.model), options,
                           report);
  return report;
}

TEST(SampledJointLimits, PlanInsideTheLimitsGivesNone) {
  const TestRobot robot = makeTestBiped();
  const Eigen::VectorXd stand = standingConfiguration(robot.profile, robot.model);
  const int knee = robot.model.qIndex("RLEG_JOINT3"), chest = robot.model.qIndex("CHEST_JOINT1");
  const Plan plan = planFromFunction(robot.model, test::linspace(0, 3, 13), [&](double t) {
    FixturePose p{test::standingBasePose(robot.profile), stand};
    p.q[knee] = 0.85 + 0.35 * std::sin(2 * t);
    p.q[chest] = 0.4 + 0.3 * std::sin(t);
    return p;
  });
  const VerificationReport r = limitsReport(robot, plan);
  EXPECT_TRUE(r.violations.empty()) << details(r);
  EXPECT_EQ(r.samples, 3001u);
  ASSERT_EQ(r.sampled.size(), 1u);
  EXPECT_NE(r.sampled[0].find("joint limits"), std::string::npos);
}

TEST(SampledJointLimits, OneDegreePastTheLimitForFiveMillisecondsIsFound) {
  const TestRobot robot = makeTestBiped();
  // RLEG_JOINT3 (upper 150°) rises from 150° to 151° and back over [1, 1.005] s: Hermite
  // pieces with zero end velocities are monotone, so it is beyond the limit exactly on
  // (1, 1.005), by 1° at most, at t = 1.0025. Doing so takes 1.5 · 1° / 2.5 ms ≈ 10.5 rad/s at
  // the middle of each piece (zero-velocity Hermite peak speed 1.5 Δ/h), over the 4 rad/s limit:
  // two velocity stretches, separated by the rest at the top.
  const Plan plan = bipedWaypointPlan(robot, {0, 1, 1.0025, 1.005, 2},
                                      {{"RLEG_JOINT3", {100, 150, 151, 150, 100}}});
  for (double period : {0.001, 0.01}) {  // 0.01: no sample inside the violation
    VerifyOptions options;
    options.sample_period_s = period;
    const VerificationReport r = limitsReport(robot, plan, options);
    const std::vector<Violation> position = ofKind(r, CheckKind::JointPosition);
    ASSERT_EQ(position.size(), 1u) << "period " << period << "\n" << details(r);
    const Violation& v = position[0];
    EXPECT_EQ(v.a, "RLEG_JOINT3");
    EXPECT_NEAR(v.amount, deg(1), 1e-12);
    EXPECT_NEAR(v.t, 1.0025, 1e-12);
    EXPECT_NE(v.detail.find("RLEG_JOINT3"), std::string::npos) << v.detail;
    std::vector<Violation> velocity = ofKind(r, CheckKind::JointVelocity);
    ASSERT_EQ(velocity.size(), 2u) << details(r);
    std::sort(velocity.begin(), velocity.end(),
              [](const Violation& a, const Violation& b) { return a.t < b.t; });
    for (std::size_t k = 0; k < 2; ++k) {
      EXPECT_EQ(velocity[k].a, "RLEG_JOINT3");
      EXPECT_NEAR(velocity[k].amount, 1.5 * deg(1) / 0.0025 - 4.0, 1e-9);
      EXPECT_NEAR(velocity[k].t, k == 0 ? 1.00125 : 1.00375, 1e-9);
    }
  }
  // The same plan without the excursion: no violation at all.
  const Plan inside = bipedWaypointPlan(robot, {0, 1, 1.0025, 1.005, 2},
                                        {{"RLEG_JOINT3", {100, 150, 150, 150, 100}}});
  EXPECT_TRUE(limitsReport(robot, inside).violations.empty())
      << details(limitsReport(robot, inside));
}

TEST(SampledJointLimits, ExcursionBetweenSamplesIsFoundAtThePieceExtremum) {
  const TestRobot robot = makeTestBiped();
  // One cubic piece on [1, 1.005] from upper − 0.001 rad (velocity +2 rad/s) back to the same
  // value (velocity −2 rad/s): p(τ) = p0 + 2τ − (2/h)τ², maximum p0 + 2h/4 = upper + 0.0015
  // at τ = h/2, strictly inside the piece and between the 10 ms samples.
  const Eigen::VectorXd stand = standingConfiguration(robot.profile, robot.model);
  const int knee = robot.model.qIndex("RLEG_JOINT3");
  const double upper = deg(150), p0 = upper - 0.001;
  const std::vector<double> times{0, 1, 1.005, 2};
  std::vector<Eigen::VectorXd> q(4, stand), qdot(4, Eigen::VectorXd::Zero(stand.size()));
  q[1][knee] = q[2][knee] = p0;
  qdot[1][knee] = 2;
  qdot[2][knee] = -2;
  const Plan plan = test::planThroughWaypoints(robot.model, test::standingBasePose(robot.profile),
                                               times, q, qdot);
  VerifyOptions options;
  options.sample_period_s = 0.01;
  const VerificationReport r = limitsReport(robot, plan, options);
  const std::vector<Violation> position = ofKind(r, CheckKind::JointPosition);
  ASSERT_EQ(position.size(), 1u);
  EXPECT_EQ(position[0].a, "RLEG_JOINT3");
  EXPECT_NEAR(position[0].amount, 0.0015, 1e-12);
  EXPECT_NEAR(position[0].t, 1.0025, 1e-9);
  EXPECT_TRUE(ofKind(r, CheckKind::JointVelocity).empty());  // 2 rad/s < 4 rad/s
}

TEST(SampledJointLimits, EachJointAndStretchIsOneViolation) {
  const TestRobot robot = makeTestBiped();
  // Right knee: 1° over at 1.0025 s and 1.5° over at 2.0025 s, resting exactly on the limit in
  // between (not a violation); left knee (lower −2°): 1° under at 1.5025 s.
  const Plan plan =
      bipedWaypointPlan(robot, {0, 1, 1.0025, 1.005, 1.5, 1.5025, 1.505, 2, 2.0025, 2.005, 3},
                        {{"RLEG_JOINT3", {50, 150, 151, 150, 150, 150, 150, 150, 151.5, 150, 50}},
                         {"LLEG_JOINT3", {50, 50, 50, 50, -2, -3, -2, 50, 50, 50, 50}}});
  const VerificationReport r = limitsReport(robot, plan);
  const std::vector<Violation> position = ofKind(r, CheckKind::JointPosition);
  ASSERT_EQ(position.size(), 3u) << details(r);
  std::vector<Violation> right, left;
  for (const Violation& v : position) (v.a == "RLEG_JOINT3" ? right : left).push_back(v);
  ASSERT_EQ(right.size(), 2u);
  ASSERT_EQ(left.size(), 1u);
  EXPECT_EQ(left[0].a, "LLEG_JOINT3");
  std::sort(right.begin(), right.end(),
            [](const Violation& a, const Violation& b) { return a.t < b.t; });
  EXPECT_NEAR(right[0].t, 1.0025, 1e-12);
  EXPECT_NEAR(right[0].amount, deg(1), 1e-12);
  EXPECT_NEAR(right[1].t, 2.0025, 1e-12);
  EXPECT_NEAR(right[1].amount, deg(1.5), 1e-12);
  EXPECT_NEAR(left[0].t, 1.5025, 1e-12);
  EXPECT_NEAR(left[0].amount, deg(1), 1e-12);
}

TEST(SampledJointLimits, VelocityBeyondItsLimitIsFoundAndAbsentLimitIsNotChecked) {
  const TestRobot robot = makeTestBiped();
  // Right knee: q = 0.5 + 25 t² on [0, 0.1] (Hermite from v = 0 to v = 5 with the matching
  // displacement 0.25 is exactly this), then the mirror image to 1.0 rad at 0.2 s: speed 5 rad/s
  // at t = 0.1, 1 rad/s over the 4 rad/s limit. The chest (velocity limit 0: none given) moves
  // 0.5 rad in 0.05 s (15 rad/s peak), which is not checked.
  const Eigen::VectorXd stand = standingConfiguration(robot.profile, robot.model);
  const int knee = robot.model.qIndex("RLEG_JOINT3"), chest = robot.model.qIndex("CHEST_JOINT1");
  const std::vector<double> times{0, 0.1, 0.2, 0.5, 0.55, 1};
  std::vector<Eigen::VectorXd> q(times.size(), stand),
      qdot(times.size(), Eigen::VectorXd::Zero(stand.size()));
  const double knee_q[6] = {0.5, 0.75, 1.0, 1.0, 1.0, 1.0};
  const double chest_q[6] = {0, 0, 0, 0, 0.5, 0.5};
  for (std::size_t k = 0; k < times.size(); ++k) {
    q[k][knee] = knee_q[k];
    q[k][chest] = chest_q[k];
  }
  qdot[1][knee] = 5;
  const Plan plan = test::planThroughWaypoints(robot.model, test::standingBasePose(robot.profile),
                                               times, q, qdot);
  EXPECT_GT(plan.maxJointSpeed(static_cast<std::size_t>(chest), 0, 1), 10.0);
  const VerificationReport r = limitsReport(robot, plan);
  ASSERT_EQ(r.violations.size(), 1u) << details(r);
  const Violation& v = r.violations[0];
  EXPECT_EQ(v.kind, CheckKind::JointVelocity);
  EXPECT_EQ(v.a, "RLEG_JOINT3");
  EXPECT_NEAR(v.amount, 1.0, 1e-9);
  EXPECT_NEAR(v.t, 0.1, 1e-9);
}

// ---------------------------------------------------------------------------------------------
// Balance

TEST(SampledBalance, MarginOfAPointInARectangleIsItsClosedForm) {
  // Rectangle [0, 0.24] x [−0.069, 0.069] given with an interior and a collinear extra point.
  std::vector<Eigen::Vector2d> pts{{0, -0.069}, {0.24, -0.069}, {0.24, 0.069}, {0, 0.069},
                                   {0.12, 0.0}, {0.12, 0.069},  {0.24, 0.069}};
  const std::vector<Eigen::Vector2d> hull = detail::convexHull2d(pts);
  ASSERT_EQ(hull.size(), 4u);
  struct Case {
    Eigen::Vector2d p;
    double margin;
  };
  const Case cases[] = {{{0.05, 0.01}, 0.05},
                        {{0.2, 0.06}, 0.009},
                        {{0.12, 0.0}, 0.069},
                        {{0.24, 0.0}, 0.0},
                        {{-0.02, 0.0}, -0.02},
                        {{0.1, -0.1}, -0.031},
                        {{0.3, 0.1}, -std::hypot(0.06, 0.031)}};
  for (const Case& c : cases)
    EXPECT_NEAR(detail::polygonMargin(c.p, hull), c.margin, 1e-15) << c.p.transpose();
  // Metamorphic: a rigid motion of rectangle and point keeps every margin.
  const Eigen::Rotation2Dd R(0.7);
  const Eigen::Vector2d shift(1.3, -0.4);
  for (Eigen::Vector2d& p : pts) p = R * p + shift;
  const std::vector<Eigen::Vector2d> moved = detail::convexHull2d(pts);
  ASSERT_EQ(moved.size(), 4u);
  for (const Case& c : cases)
    EXPECT_NEAR(detail::polygonMargin(R * c.p + shift, moved), c.margin, 1e-14) << c.p.transpose();
  EXPECT_THROW(detail::polygonMargin({0, 0}, {}), std::invalid_argument);
  EXPECT_NEAR(detail::polygonMargin({3, 4}, {{0, 0}}), -5.0, 1e-15);
}

/** Signed distance of a point (in the rectangle's own frame) to the boundary of the rectangle
 *  [x0, x1] x [y0, y1]: an implementation independent of the hull-and-edges one. */
double rectangleMargin(const Eigen::Vector2d& p, double x0, double x1, double y0, double y1) {
  const double dx = std::max({x0 - p.x(), 0.0, p.x() - x1});
  const double dy = std::max({y0 - p.y(), 0.0, p.y() - y1});
  if (dx > 0 || dy > 0) return -std::hypot(dx, dy);
  return std::min({p.x() - x0, x1 - p.x(), p.y() - y0, y1 - p.y()});
}

TEST(SampledBalance, MarginAgreesWithRectangleClosedFormAtRandomPoints) {
  std::mt19937_64 rng(20050802);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    const double x0 = -0.3 * std::abs(u(rng)) - 0.01, x1 = 0.3 * std::abs(u(rng)) + 0.01;
    const double y0 = -0.2 * std::abs(u(rng)) - 0.01, y1 = 0.2 * std::abs(u(rng)) + 0.01;
    const Eigen::Rotation2Dd R(3.0 * u(rng));
    const Eigen::Vector2d shift(u(rng), u(rng));
    std::vector<Eigen::Vector2d> corners{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
    std::shuffle(corners.begin(), corners.end(), rng);
    for (Eigen::Vector2d& c : corners) c = R * c + shift;
    const std::vector<Eigen::Vector2d> hull = detail::convexHull2d(corners);
    ASSERT_EQ(hull.size(), 4u);
    for (int k = 0; k < 40; ++k) {
      const Eigen::Vector2d local(0.5 * u(rng), 0.4 * u(rng));
      EXPECT_NEAR(detail::polygonMargin(R * local + shift, hull),
                  rectangleMargin(local, x0, x1, y0, y1), 1e-12)
          << "trial " << trial << " point " << local.transpose();
    }
  }
}

TEST(SampledBalance, SoleCornersOfTheStandingBipedAreItsClosedForm) {
  const TestRobot robot = makeTestBiped();
  const auto X_WL = forwardKinematics(robot.model, test::standingBasePose(robot.profile),
                                      standingConfiguration(robot.profile, robot.model));
  const double ax = standingAnkleX();
  const std::vector<Eigen::Vector2d> right =
      detail::soleCorners(robot.model, robot.profile, X_WL, Support::Right);
  const std::vector<Eigen::Vector2d> both =
      detail::soleCorners(robot.model, robot.profile, X_WL, Support::Double);
  ASSERT_EQ(right.size(), 4u);
  ASSERT_EQ(both.size(), 8u);
  ASSERT_EQ(detail::soleCorners(robot.model, robot.profile, X_WL, Support::Left).size(), 4u);
  for (const Eigen::Vector2d& c : right) {
    EXPECT_TRUE(std::abs(c.x() - (ax + 0.1356)) < 1e-12 || std::abs(c.x() - (ax - 0.105)) < 1e-12)
        << c.transpose();
    EXPECT_TRUE(std::abs(c.y() - (-0.095 + 0.069)) < 1e-12 ||
                std::abs(c.y() - (-0.095 - 0.069)) < 1e-12)
        << c.transpose();
  }
  const std::vector<Eigen::Vector2d> hull = detail::convexHull2d(both);
  ASSERT_EQ(hull.size(), 4u);
  EXPECT_NEAR(detail::polygonMargin({ax, 0.0}, hull), 0.105, 1e-12);
  EXPECT_NEAR(detail::polygonMargin({ax + 0.1, 0.16}, hull), 0.004, 1e-12);
}

VerificationReport balanceReport(const TestRobot& robot, const Plan& plan,
                                 const VerifyOptions& options = {}) {
  VerificationReport report;
  detail::checkBalance(plan, robot.model, robot.profile, detail::mapPlanToModel(plan, robot.model),
                       options, report);
  return report;
}

TEST(SampledBalance, StandingStillZmpEqualsComProjectionInsideBothFeet) {
  const TestRobot robot = makeTestBiped();
  const Plan plan = standingPlan(robot, 1.0);
  const VerificationReport r = balanceReport(robot, plan);
  EXPECT_TRUE(r.violations.empty()) << details(r);
  ASSERT_EQ(r.balance.size(), 1001u);
  const Eigen::Vector3d com = centerOfMass(
      robot.model, forwardKinematics(robot.model, test::standingBasePose(robot.profile),
                                     standingConfiguration(robot.profile, robot.model)));
  const double ax = standingAnkleX();
  // Double support hull: [ax − d2, ax + d1] x [−0.164, 0.164].
  const double expected =
      std::min({com.x() - (ax - 0.105), ax + 0.1356 - com.x(), 0.164 - com.y(), com.y() + 0.164});
  ASSERT_GT(expected, 0.0);
  for (const BalanceSample& s : r.balance) {
    EXPECT_NEAR((s.zmp_xy - s.com_xy).norm(), 0.0, 1e-6) << s.t;
    EXPECT_NEAR((s.com_xy - com.head<2>()).norm(), 0.0, 1e-12) << s.t;
    EXPECT_NEAR(s.com_margin, expected, 1e-12) << s.t;
  }
  EXPECT_NEAR(r.min_com_margin, expected, 1e-12);
  EXPECT_NEAR(r.min_zmp_margin, expected, 1e-6);
}

TEST(SampledBalance, ComLeavingThePolygonInSingleSupportIsFound) {
  const TestRobot robot = makeTestBiped();
  // Standing between the feet, but only the right foot supports on [1, 2]: the CoM (y ≈ 0) is
  // outside the right sole (y in [−0.164, −0.026]) by 0.026 + y_CoM.
  const Plan plan =
      standingPlan(robot, 2.0, {{0, 1, Support::Double, "stand"}, {1, 2, Support::Right, "lift"}});
  const VerificationReport r = balanceReport(robot, plan);
  const Eigen::Vector3d com = centerOfMass(
      robot.model, forwardKinematics(robot.model, test::standingBasePose(robot.profile),
                                     standingConfiguration(robot.profile, robot.model)));
  ASSERT_EQ(r.violations.size(), 2u);
  std::set<std::string> what;
  for (const Violation& v : r.violations) {
    EXPECT_EQ(v.kind, CheckKind::Balance);
    what.insert(v.a);
    EXPECT_GE(v.t, 1.0);
    EXPECT_LE(v.t, 2.0);
    EXPECT_NEAR(v.amount, 0.026 + com.y(), 1e-9) << v.detail;
    EXPECT_NE(v.detail.find("right"), std::string::npos) << v.detail;
  }
  EXPECT_EQ(what, (std::set<std::string>{"CoM", "ZMP"}));
  for (const BalanceSample& s : r.balance) {
    if (s.t < 1.0) {
      EXPECT_GT(s.com_margin, 0.0) << s.t;
    } else {
      EXPECT_NEAR(s.com_margin, -(0.026 + com.y()), 1e-9) << s.t;
    }
  }
  EXPECT_NEAR(r.min_com_margin, -(0.026 + com.y()), 1e-9);
  // Requiring a margin the double support cannot give makes the whole plan one stretch.
  VerifyOptions strict;
  strict.balance_margin_m = 0.2;
  strict.check_zmp = false;
  const VerificationReport s = balanceReport(robot, plan, strict);
  ASSERT_EQ(s.violations.size(), 1u);
  EXPECT_EQ(s.violations[0].a, "CoM");
  EXPECT_NEAR(s.violations[0].amount, 0.2 + 0.026 + com.y(), 1e-9);
}

TEST(SampledBalance, ZmpOfAUniformlyAcceleratedRobotIsItsClosedForm) {
  const TestRobot robot = makeTestBiped();
  // The whole robot rigidly accelerated: base x = a t²/2, z = z0 + b t²/2. No rotation, so
  // p_zmp,x = x_CoM − a z_CoM / (g + b) and p_zmp,y = y_CoM.
  const double a = 0.8, b = 0.5;
  const Eigen::VectorXd stand = standingConfiguration(robot.profile, robot.model);
  const Plan plan = planFromFunction(robot.model, test::linspace(0, 1, 5), [&](double t) {
    FixturePose p{test::standingBasePose(robot.profile), stand};
    p.X_WB.translation() += Eigen::Vector3d(0.5 * a * t * t, 0, 0.5 * b * t * t);
    return p;
  });
  const PlanModelMap map = detail::mapPlanToModel(plan, robot.model);
  for (double t : {0.0, 0.1, 0.37, 0.5, 0.9995, 1.0}) {
    const BalanceState s = detail::balanceAt(plan, robot.model, map, t, 1e-3);
    const PlanState ps = plan.state(t);
    const Eigen::Vector3d com =
        centerOfMass(robot.model, forwardKinematics(robot.model, ps.X_WB, ps.q));
    EXPECT_NEAR((s.p_WCm - com).norm(), 0.0, 1e-12) << t;
    EXPECT_NEAR(s.zmp_xy.x(), com.x() - a * com.z() / (detail::kGravity + b), 1e-6) << t;
    EXPECT_NEAR(s.zmp_xy.y(), com.y(), 1e-6) << t;
    EXPECT_NEAR(s.vertical_force, robot.model.totalMass() * (detail::kGravity + b),
                1e-6 * robot.model.totalMass())
        << t;
  }
}

TEST(SampledBalance, ZmpOfASpinningWheelIsShiftedByTheAngularMomentumRate) {
  // The wheel's CoM is on its axis, so only L̇ = I α moves the ZMP:
  // about y: p_x = x_CoM − I_yy α / (M g); about x: p_y = y_CoM + I_xx α / (M g).
  const double alpha = 2.0, M = 12.0;
  for (int c = 0; c < 2; ++c) {
    const bool about_y = c == 0;
    const RobotModel model =
        makeWheelRobot(about_y ? Eigen::Vector3d::UnitY() : Eigen::Vector3d::UnitX());
    const Plan plan = planFromFunction(model, test::linspace(0, 1, 4), [&](double t) {
      return FixturePose{Eigen::Isometry3d::Identity(),
                         Eigen::VectorXd::Constant(1, 0.5 * alpha * t * t)};
    });
    const PlanModelMap map = detail::mapPlanToModel(plan, model);
    const Eigen::Vector2d com(10 * 0.02 / M, 10 * 0.01 / M);
    for (double t : {0.2, 0.5, 0.8}) {
      const BalanceState s = detail::balanceAt(plan, model, map, t, 1e-3);
      EXPECT_NEAR((s.p_WCm.head<2>() - com).norm(), 0.0, 1e-12);
      const Eigen::Vector2d expected =
          about_y ? Eigen::Vector2d(com.x() - 0.3 * alpha / (M * detail::kGravity), com.y())
                  : Eigen::Vector2d(com.x(), com.y() + 0.1 * alpha / (M * detail::kGravity));
      EXPECT_NEAR((s.zmp_xy - expected).norm(), 0.0, 1e-7)
          << (about_y ? "y" : "x") << " t = " << t << " zmp " << s.zmp_xy.transpose();
    }
  }
}

TEST(SampledBalance, BalanceAtRejectsABadStep) {
  const RobotModel model = makeWheelRobot(Eigen::Vector3d::UnitY());
  const Plan plan = planFromFunction(model, {0.0, 1.0}, [](double) {
    return FixturePose{Eigen::Isometry3d::Identity(), Eigen::VectorXd::Zero(1)};
  });
  const PlanModelMap map = detail::mapPlanToModel(plan, model);
  for (double h : {0.0, -1e-3, std::nan("")}) {
    const std::string m = messageOf([&] { detail::balanceAt(plan, model, map, 0.5, h); });
    EXPECT_EQ(m.rfind("balanceAt():", 0), 0u) << m;
  }
}

TEST(SampledBalance, ZmpLeavingThePolygonIsFoundOnlyWhenChecked) {
  const TestRobot robot = makeTestBiped();
  // Rigid forward acceleration a = 3 m/s²: the feet and CoM move together, the ZMP falls behind
  // the CoM by a z_CoM / g ≈ 0.25 m, behind the heels (ax − 0.105 relative to the base).
  const double a = 3.0;
  const Eigen::VectorXd stand = standingConfiguration(robot.profile, robot.model);
  const Plan plan = planFromFunction(robot.model, test::linspace(0, 0.2, 3), [&](double t) {
    FixturePose p{test::standingBasePose(robot.profile), stand};
    p.X_WB.translation().x() += 0.5 * a * t * t;
    return p;
  });
  const Eigen::Vector3d com0 = centerOfMass(
      robot.model, forwardKinematics(robot.model, test::standingBasePose(robot.profile), stand));
  const double behind = (standingAnkleX() - 0.105) - (com0.x() - a * com0.z() / detail::kGravity);
  ASSERT_GT(behind, 0.05);
  const VerificationReport r = balanceReport(robot, plan);
  const std::vector<Violation> v = ofKind(r, CheckKind::Balance);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].a, "ZMP");
  EXPECT_NEAR(v[0].amount, behind, 1e-6);
  EXPECT_NEAR(r.min_zmp_margin, -behind, 1e-6);
  EXPECT_GT(r.min_com_margin, 0.0);
  VerifyOptions no_zmp;
  no_zmp.check_zmp = false;
  const VerificationReport q = balanceReport(robot, plan, no_zmp);
  EXPECT_TRUE(q.violations.empty());
  EXPECT_NEAR(q.min_zmp_margin, -behind, 1e-6);  // still computed and reported
}

// ---------------------------------------------------------------------------------------------
// Stance

VerificationReport stanceReport(const TestRobot& robot, const Plan& plan,
                                const VerifyOptions& options = {}) {
  VerificationReport report;
  detail::checkStance(plan, robot.model, robot.profile, detail::mapPlanToModel(plan, robot.model),
                      options, report);
  return report;
}

/** The biped at half-sitting with its base moved rigidly by `motion(u)`, u = smoothstep of t on
 *  [0, 1], then resting until t = 2. */
Plan rigidMotionPlan(const TestRobot& robot, const std::function<Eigen::Isometry3d(double)>& motion,
                     std::vector<SupportInterval> support) {
  const Eigen::VectorXd stand = standingConfiguration(robot.profile, robot.model);
  return planFromFunction(
      robot.model, test::linspace(0, 2, 21),
      [&](double t) {
        const double u = std::clamp(t, 0.0, 1.0);
        return FixturePose{motion(u * u * (3 - 2 * u)) * test::standingBasePose(robot.profile),
                           stand};
      },
      std::move(support));
}

TEST(SampledStance, StandingStillHasNoStanceViolation) {
  const TestRobot robot = makeTestBiped();
  const Plan plan = standingPlan(robot, 2.0,
                                 {{0, 0.5, Support::Double, "a"},
                                  {0.5, 1, Support::Right, "b"},
                                  {1, 1.5, Support::Left, "c"},
                                  {1.5, 2, Support::Double, "d"}});
  const VerificationReport r = stanceReport(robot, plan);
  EXPECT_TRUE(r.violations.empty()) << details(r);
  ASSERT_EQ(r.sampled.size(), 1u);
}

TEST(SampledStance, StanceFootSlidingOneMillimetreIsFound) {
  const TestRobot robot = makeTestBiped();
  // The robot slides 1 mm forward over [0, 1] in left support, then stands in double support:
  // the left sole slides 1 mm (tolerance 0.1 mm); the right (swing) sole is not checked, and the
  // second interval starts from the new position.
  const Plan plan =
      rigidMotionPlan(robot,
                      [](double u) {
                        Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
                        X.translation().x() = 0.001 * u;
                        return X;
                      },
                      {{0, 1, Support::Left, "slide"}, {1, 2, Support::Double, "stand"}});
  const VerificationReport r = stanceReport(robot, plan);
  ASSERT_EQ(r.violations.size(), 1u);
  const Violation& v = r.violations[0];
  EXPECT_EQ(v.kind, CheckKind::Stance);
  EXPECT_EQ(v.a, "LLEG_LINK5");
  EXPECT_EQ(v.b, "floor");
  EXPECT_NEAR(v.amount, 0.001 - 1e-4, 1e-9);
  EXPECT_NEAR(v.t, 1.0, 1e-12);
  EXPECT_NE(v.detail.find("slide"), std::string::npos) << v.detail;
  // Looser than the slide: nothing.
  VerifyOptions loose;
  loose.stance_slide_tolerance_m = 0.0011;
  EXPECT_TRUE(stanceReport(robot, plan, loose).violations.empty());
}

TEST(SampledStance, LiftedAndTiltedSolesAreFound) {
  const TestRobot robot = makeTestBiped();
  const std::vector<SupportInterval> both{{0, 2, Support::Double, "stand"}};
  // Lifted 0.5 mm: both soles, height 0.5 mm against 0.1 mm.
  const Plan lift = rigidMotionPlan(
      robot,
      [](double u) {
        Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
        X.translation().z() = 0.0005 * u;
        return X;
      },
      both);
  const VerificationReport r = stanceReport(robot, lift);
  ASSERT_EQ(r.violations.size(), 2u);
  std::set<std::string> feet;
  for (const Violation& v : r.violations) {
    feet.insert(v.a);
    EXPECT_NEAR(v.amount, 0.0004, 1e-9);
    EXPECT_GE(v.t, 1.0);  // lifted fully from t = 1 on (the worst is a tie broken by rounding)
    EXPECT_NE(v.detail.find("height"), std::string::npos) << v.detail;
  }
  EXPECT_EQ(feet, (std::set<std::string>{"RLEG_LINK5", "LLEG_LINK5"}));
  // Rolled 2e-3 rad about the x axis through the right sole centre: the right sole tilts in
  // place (no slide, no lift); the left one, 0.19 m away, tilts and rises by 0.19 sin(2e-3)
  // (its x–y drift, 0.19 (1 − cos 2e-3) ≈ 4e-7 m, is within the tolerance).
  const Eigen::Vector3d p_WS(standingAnkleX(), -0.095, 0.0);
  const Plan roll = rigidMotionPlan(
      robot,
      [&](double u) {
        Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
        X.linear() = Eigen::AngleAxisd(2e-3 * u, Eigen::Vector3d::UnitX()).toRotationMatrix();
        X.translation() = p_WS - X.linear() * p_WS;
        return X;
      },
      both);
  const VerificationReport t = stanceReport(robot, roll);
  std::vector<Violation> right;
  for (const Violation& v : t.violations)
    if (v.a == "RLEG_LINK5") right.push_back(v);
  ASSERT_EQ(right.size(), 1u);
  EXPECT_NE(right[0].detail.find("tilt"), std::string::npos) << right[0].detail;
  EXPECT_NEAR(right[0].amount, 2e-3 - 1e-3, 1e-9);
  ASSERT_EQ(t.violations.size(), 3u) << details(t);
  for (const Violation& v : t.violations) {
    if (v.a != "LLEG_LINK5") continue;
    const bool tilt = v.detail.find("tilt") != std::string::npos;
    EXPECT_TRUE(tilt || v.detail.find("height") != std::string::npos) << v.detail;
    EXPECT_NEAR(v.amount, tilt ? 1e-3 : 0.19 * std::sin(2e-3) - 1e-4, 1e-9) << v.detail;
  }
}

// ---------------------------------------------------------------------------------------------
// Kinematic consistency

TEST(SampledKinematics, TrackFromFkPassesAndPerturbedEntriesFail) {
  const TestRobot robot = makeTestBiped();
  const Eigen::VectorXd stand = standingConfiguration(robot.profile, robot.model);
  const int hip = robot.model.qIndex("RLEG_JOINT2"), knee = robot.model.qIndex("RLEG_JOINT3");
  Plan plan = planFromFunction(robot.model, test::linspace(0, 2, 9), [&](double t) {
    FixturePose p{test::standingBasePose(robot.profile), stand};
    p.q[hip] += 0.3 * std::sin(3 * t);
    p.q[knee] += 0.4 * std::sin(3 * t);
    return p;
  });
  const int foot = robot.model.linkIndex("RLEG_LINK5");
  FrameTrack track;
  track.link = "RLEG_LINK5";
  track.X_LF.translation() = Eigen::Vector3d(0.01, 0, -0.105);
  track.X_LF.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  track.t = test::linspace(0, 2, 41);
  for (double t : track.t) {
    const PlanState s = plan.state(t);
    track.X_WF.push_back(
        forwardKinematics(robot.model, s.X_WB, s.q)[static_cast<std::size_t>(foot)] * track.X_LF);
  }
  const PlanModelMap map = detail::mapPlanToModel(plan, robot.model);
  auto run = [&](const FrameTrack& tr) {
    plan.targets = {tr};
    VerificationReport r;
    detail::checkKinematics(plan, robot.model, map, VerifyOptions{}, r);
    return r;
  };
  EXPECT_TRUE(run(track).violations.empty());

  FrameTrack moved = track;
  moved.X_WF[17].translation() += 0.002 * Eigen::Vector3d(0.6, 0.0, 0.8);
  moved.X_WF[30].linear() =
      moved.X_WF[30].linear() *
      Eigen::AngleAxisd(0.01, Eigen::Vector3d(1, 2, 2).normalized()).toRotationMatrix();
  const VerificationReport r = run(moved);
  ASSERT_EQ(r.violations.size(), 2u);
  for (const Violation& v : r.violations) {
    EXPECT_EQ(v.kind, CheckKind::Kinematics);
    EXPECT_EQ(v.a, "RLEG_LINK5");
    if (v.detail.find("position") != std::string::npos) {
      EXPECT_DOUBLE_EQ(v.t, track.t[17]);
      EXPECT_NEAR(v.amount, 0.002 - 1e-4, 1e-9);
    } else {
      EXPECT_NE(v.detail.find("orientation"), std::string::npos) << v.detail;
      EXPECT_DOUBLE_EQ(v.t, track.t[30]);
      EXPECT_NEAR(v.amount, 0.01 - 1e-3, 1e-9);
    }
  }

  // Metamorphic: tracks checked together (two with the same times, which share one FK per
  // time, and one with other times) give exactly what each gives alone, in track order.
  FrameTrack other = moved;
  other.t = test::linspace(0.05, 1.95, 23);
  other.X_WF.clear();
  for (double t : other.t) {
    const PlanState s = plan.state(t);
    other.X_WF.push_back(
        forwardKinematics(robot.model, s.X_WB, s.q)[static_cast<std::size_t>(foot)] * track.X_LF);
  }
  other.X_WF[5].translation().z() += 0.003;
  const std::vector<FrameTrack> tracks{moved, other, track, moved};
  std::vector<Violation> alone;
  for (const FrameTrack& tr : tracks)
    for (const Violation& v : run(tr).violations) alone.push_back(v);
  plan.targets = tracks;
  VerificationReport together;
  detail::checkKinematics(plan, robot.model, map, VerifyOptions{}, together);
  ASSERT_EQ(together.violations.size(), alone.size());
  EXPECT_EQ(alone.size(), 5u);
  for (std::size_t i = 0; i < alone.size(); ++i) {
    EXPECT_EQ(together.violations[i].t, alone[i].t) << i;
    EXPECT_EQ(together.violations[i].amount, alone[i].amount) << i;
    EXPECT_EQ(together.violations[i].detail, alone[i].detail) << i;
  }

  FrameTrack unknown = track;
  unknown.link = "NO_SUCH_LINK";
  const std::string m = messageOf([&] { run(unknown); });
  EXPECT_EQ(m.rfind("checkKinematics():", 0), 0u) << m;
  EXPECT_NE(m.find("NO_SUCH_LINK"), std::string::npos) << m;
  FrameTrack short_track = track;
  short_track.X_WF.pop_back();
  EXPECT_NE(messageOf([&] { run(short_track); }).find("41 times but 40 poses"), std::string::npos);
}

// ---------------------------------------------------------------------------------------------
// Sagittal cross-validation

SceneBox box(double x_near, double depth, double height) {
  SceneBox b;
  b.name = "obstacle";
  b.p_WC = Eigen::Vector3d(x_near + 0.5 * depth, 0, 0.5 * height);
  b.size = Eigen::Vector3d(depth, 1.0, height);
  return b;
}

const SagittalConfusion& part(const VerificationReport& r, const std::string& name) {
  for (const SagittalConfusion& c : r.sagittal)
    if (c.part == name) return c;
  throw std::runtime_error("no part " + name);
}

TEST(SampledSagittal, RectangleOfABoxIsGrownByTheMargin) {
  const Rect2 r = detail::sagittalRect(box(0.3, 0.05, 0.15), 0.01);
  EXPECT_NEAR(r.x_min, 0.29, 1e-15);
  EXPECT_NEAR(r.x_max, 0.36, 1e-15);
  EXPECT_EQ(r.z_min, 0.0);
  EXPECT_NEAR(r.z_max, 0.16, 1e-15);
}

TEST(SampledSagittal, FakeOracleExercisesAllFourCells) {
  const TestRobot robot = makeTestBiped();
  const Plan plan = standingPlan(robot, 1.0);
  // A low box 5 mm in front of the toes: within the 10 mm margin of both feet (the 2D check
  // ignores y), far below the shanks and thighs. The fake 3D oracle says "unsafe" for t < 0.5.
  Scene scene;
  scene.obstacles.push_back(box(standingAnkleX() + 0.1356 + 0.005, 0.05, 0.02));
  std::set<int> asked;
  const detail::ObstacleProximity oracle = [&](double t, int link,
                                               const std::vector<Eigen::Isometry3d>&) {
    asked.insert(link);
    return t < 0.5;
  };
  VerificationReport r;
  detail::crossValidateSagittal(plan, robot.model, robot.profile, scene,
                                detail::mapPlanToModel(plan, robot.model), VerifyOptions{}, oracle,
                                r);
  const std::vector<double> samples = detail::sampleTimes(plan, 0.001);
  const std::size_t early = static_cast<std::size_t>(
      std::count_if(samples.begin(), samples.end(), [](double t) { return t < 0.5; }));
  ASSERT_EQ(r.sagittal.size(), 6u);
  for (const char* leg : {"right", "left"}) {
    const SagittalConfusion& foot = part(r, std::string(leg) + " foot");
    EXPECT_EQ(foot.both_unsafe, early);
    EXPECT_EQ(foot.unsafe2d_safe3d, samples.size() - early);
    EXPECT_EQ(foot.both_safe + foot.safe2d_unsafe3d, 0u);
    EXPECT_TRUE(foot.miss_times.empty());
    for (const char* p : {" thigh", " shank"}) {
      const SagittalConfusion& c = part(r, std::string(leg) + p);
      EXPECT_EQ(c.safe2d_unsafe3d, early) << c.part;
      EXPECT_EQ(c.both_safe, samples.size() - early) << c.part;
      EXPECT_EQ(c.both_unsafe + c.unsafe2d_safe3d, 0u) << c.part;
      ASSERT_EQ(c.miss_times.size(), 100u) << c.part;
      for (std::size_t i = 0; i < 100; ++i) EXPECT_EQ(c.miss_times[i], samples[i]);
    }
  }
  std::set<int> links;
  for (const LegProfile* l : {&robot.profile.right_leg, &robot.profile.left_leg})
    for (const std::string* n : {&l->thigh_link, &l->shank_link, &l->foot_link})
      links.insert(robot.model.linkIndex(*n));
  EXPECT_EQ(asked, links);
}

TEST(SampledSagittal, LiftedFeetClearTheGrownRectangleAtItsTop) {
  const TestRobot robot = makeTestBiped();
  // A 20 mm box under the feet, grown to z <= 0.03 m: the soles lifted rigidly by 29.9 mm are
  // inside the grown rectangle in 2D, lifted by 30.1 mm they are clear. The 3D oracle always
  // says safe, so the first is a false alarm of both feet, the second all safe.
  Scene scene;
  scene.obstacles.push_back(box(standingAnkleX() - 0.05, 0.1, 0.02));
  const Eigen::VectorXd stand = standingConfiguration(robot.profile, robot.model);
  for (double lift : {0.0299, 0.0301}) {
    const Plan plan = planFromFunction(robot.model, {0.0, 0.1}, [&](double) {
      FixturePose p{test::standingBasePose(robot.profile), stand};
      p.X_WB.translation().z() += lift;
      return p;
    });
    VerificationReport r;
    detail::crossValidateSagittal(
        plan, robot.model, robot.profile, scene, detail::mapPlanToModel(plan, robot.model),
        VerifyOptions{}, [](double, int, const std::vector<Eigen::Isometry3d>&) { return false; },
        r);
    const std::size_t n = detail::sampleTimes(plan, 0.001).size();
    ASSERT_EQ(r.sagittal.size(), 6u);
    for (const SagittalConfusion& c : r.sagittal) {
      const bool foot = c.part.find("foot") != std::string::npos;
      EXPECT_EQ(c.unsafe2d_safe3d, foot && lift < 0.03 ? n : 0u) << c.part << " lift " << lift;
      EXPECT_EQ(c.both_safe, foot && lift < 0.03 ? 0u : n) << c.part << " lift " << lift;
      EXPECT_EQ(c.both_unsafe + c.safe2d_unsafe3d, 0u) << c.part;
    }
  }
}

TEST(SampledSagittal, RobotSlidingThroughABoxMatchesTheClosedForm) {
  const TestRobot robot = makeTestBiped();
  // The robot slides rigidly along x: base x = x0 + v t. A 50 x 20 mm box at x in [0.2, 0.25];
  // grown by 10 mm: [0.19, 0.26] x [0, 0.03]. Only the feet reach that low (the shanks end
  // above 0.1 m); a foot triangle's bottom edge spans [x_a − d2, x_a + d1] at z = 0, so the 2D
  // check is unsafe exactly while that interval meets [0.19, 0.26], x_a = x0 + v t + ax.
  const double x0 = -0.5, v = 0.5, ax = standingAnkleX();
  const Eigen::VectorXd stand = standingConfiguration(robot.profile, robot.model);
  const Plan plan = planFromFunction(robot.model, test::linspace(0, 2, 5), [&](double t) {
    FixturePose p{test::standingBasePose(robot.profile), stand};
    p.X_WB.translation().x() = x0 + v * t;
    return p;
  });
  Scene scene;
  scene.obstacles.push_back(box(0.2, 0.05, 0.02));
  const double t_in = (0.19 - 0.1356 - ax - x0) / v, t_out = (0.26 + 0.105 - ax - x0) / v;
  const std::vector<double> samples = detail::sampleTimes(plan, 0.001);
  for (double t : samples) {
    ASSERT_GT(std::abs(t - t_in), 1e-6);
    ASSERT_GT(std::abs(t - t_out), 1e-6);
  }
  // Fake 3D oracle: the link's FK origin within x in [0.15, 0.30] (its own FK, not the poses
  // the check passes).
  const PlanModelMap map = detail::mapPlanToModel(plan, robot.model);
  const detail::ObstacleProximity oracle = [&](double t, int link,
                                               const std::vector<Eigen::Isometry3d>&) {
    const PlanState s = plan.state(t);
    const double x = forwardKinematics(robot.model, s.X_WB, s.q)[static_cast<std::size_t>(link)]
                         .translation()
                         .x();
    return x >= 0.15 && x <= 0.30;
  };
  VerificationReport r;
  detail::crossValidateSagittal(plan, robot.model, robot.profile, scene, map, VerifyOptions{},
                                oracle, r);
  ASSERT_EQ(r.sagittal.size(), 6u);
  std::size_t total_2d_unsafe = 0;
  for (const LegProfile* leg : {&robot.profile.right_leg, &robot.profile.left_leg}) {
    for (int k = 0; k < 3; ++k) {
      const std::string name = leg->name + (k == 0 ? " thigh" : k == 1 ? " shank" : " foot");
      const int link = robot.model.linkIndex(k == 0   ? leg->thigh_link
                                             : k == 1 ? leg->shank_link
                                                      : leg->foot_link);
      SagittalConfusion expected;
      for (double t : samples) {
        const bool u2 = k == 2 && t > t_in && t < t_out;
        const bool u3 = oracle(t, link, {});
        if (u2 && u3) ++expected.both_unsafe;
        if (u2 && !u3) ++expected.unsafe2d_safe3d;
        if (!u2 && u3) {
          ++expected.safe2d_unsafe3d;
          if (expected.miss_times.size() < 100) expected.miss_times.push_back(t);
        }
        if (!u2 && !u3) ++expected.both_safe;
      }
      const SagittalConfusion& c = part(r, name);
      EXPECT_EQ(c.both_safe, expected.both_safe) << name;
      EXPECT_EQ(c.both_unsafe, expected.both_unsafe) << name;
      EXPECT_EQ(c.unsafe2d_safe3d, expected.unsafe2d_safe3d) << name;
      EXPECT_EQ(c.safe2d_unsafe3d, expected.safe2d_unsafe3d) << name;
      EXPECT_EQ(c.miss_times, expected.miss_times) << name;
      total_2d_unsafe += c.both_unsafe + c.unsafe2d_safe3d;
    }
  }
  // Each foot is unsafe in 2D for about (t_out − t_in) / 1 ms samples.
  EXPECT_NEAR(static_cast<double>(total_2d_unsafe), 2 * (t_out - t_in) / 0.001, 2.0);
  EXPECT_GT(part(r, "right foot").both_unsafe, 0u);
  EXPECT_GT(part(r, "right thigh").safe2d_unsafe3d, 0u);
}

// ---------------------------------------------------------------------------------------------
// One pass over the samples for balance, stance and sagittal (as verify() runs them)

/** Everything the three checks put in a report, as text: equal texts, equal reports. */
std::string sampledText(const VerificationReport& r) {
  std::ostringstream s;
  s.precision(17);
  s << r.samples << " " << r.min_com_margin << " " << r.min_zmp_margin << "\n";
  for (const std::string& line : r.sampled) s << line << "\n";
  for (const Violation& v : r.violations)
    s << toString(v.kind) << " " << v.a << " " << v.b << " " << v.t << " " << v.amount << " "
      << v.p_WA.transpose() << " " << v.detail << "\n";
  for (const BalanceSample& b : r.balance)
    s << b.t << " " << b.com_xy.transpose() << " " << b.zmp_xy.transpose() << " " << b.com_margin
      << " " << b.zmp_margin << "\n";
  for (const SagittalConfusion& c : r.sagittal) {
    s << c.part << " " << c.both_safe << " " << c.both_unsafe << " " << c.safe2d_unsafe3d << " "
      << c.unsafe2d_safe3d;
    for (double t : c.miss_times) s << " " << t;
    s << "\n";
  }
  return s.str();
}

TEST(SampledSharedPass, GivesWhatEachCheckGivesInAPassOfItsOwn) {
  const TestRobot robot = makeTestBiped();
  // Sliding, rising and rolling in left support, then standing in double support: stance
  // violations in both intervals, a moving CoM; a box within the margin of the feet, and an
  // oracle that calls some samples unsafe in 3D.
  const Plan plan = rigidMotionPlan(
      robot,
      [](double u) {
        Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
        X.linear() = Eigen::AngleAxisd(3e-3 * u, Eigen::Vector3d::UnitX()).toRotationMatrix();
        X.translation() = Eigen::Vector3d(0.002 * u, 0.0, 0.0005 * u);
        return X;
      },
      {{0, 0.7, Support::Left, "move"}, {0.7, 2, Support::Double, "stand"}});
  const PlanModelMap map = detail::mapPlanToModel(plan, robot.model);
  Scene scene;
  scene.obstacles.push_back(box(standingAnkleX() + 0.1356 + 0.005, 0.05, 0.02));
  const detail::ObstacleProximity oracle = [](double t, int link,
                                              const std::vector<Eigen::Isometry3d>& X_WL) {
    return X_WL.at(static_cast<std::size_t>(link)).translation().z() > 0.3 || t < 0.25;
  };
  // 1 ms (the samples are each other's balance stencils) and 2.3 ms (balance evaluates its
  // own stencil around each sample).
  for (const double period : {0.001, 0.0023}) {
    VerifyOptions options;
    options.sample_period_s = period;
    options.balance_margin_m = 0.06;
    VerificationReport separate;
    detail::checkBalance(plan, robot.model, robot.profile, map, options, separate);
    detail::checkStance(plan, robot.model, robot.profile, map, options, separate);
    detail::crossValidateSagittal(plan, robot.model, robot.profile, scene, map, options, oracle,
                                  separate);
    ASSERT_FALSE(ofKind(separate, CheckKind::Stance).empty()) << details(separate);
    ASSERT_FALSE(ofKind(separate, CheckKind::Balance).empty()) << details(separate);

    const std::vector<double> samples = detail::sampleTimes(plan, period);
    for (const bool balance_drives : {true, false}) {
      const std::unique_ptr<detail::SampleConsumer> stance =
          detail::makeStanceCheck(plan, robot.model, robot.profile, map, options, samples);
      const std::unique_ptr<detail::SampleConsumer> sagittal =
          detail::makeSagittalCheck(robot.model, robot.profile, scene, options, oracle);
      VerificationReport shared;
      if (balance_drives) {
        detail::checkBalance(plan, robot.model, robot.profile, map, options, shared,
                             {stance.get(), sagittal.get()});
      } else {  // balance switched off: the others' links only are posed
        detail::feedSamples(plan, robot.model, map, samples, {stance.get(), sagittal.get()});
        detail::checkBalance(plan, robot.model, robot.profile, map, options, shared);
      }
      stance->finish(shared);
      sagittal->finish(shared);
      EXPECT_EQ(sampledText(shared), sampledText(separate))
          << "period " << period << (balance_drives ? ", balance drives" : ", fed");
    }
  }
}

// ---------------------------------------------------------------------------------------------
// The bundled HRP-2 (generated by another tool; skipped while absent)

TEST(SampledBundledHrp2, StandingPlanPassesEverySampledCheck) {
  const std::optional<TestRobot> robot = test::loadBundledHrp2();
  if (!robot)
    GTEST_SKIP() << "SKIPPED: the bundled HRP-2 (" << CLEARSTEP_MESHES_DIR
                 << "/hrp2/hrp2.urdf + hrp2_profile.json) is not generated yet";
  Plan plan = standingPlan(*robot, 1.0);
  const PlanModelMap map = detail::mapPlanToModel(plan, robot->model);
  const int foot = robot->model.linkIndex(robot->profile.right_leg.foot_link);
  FrameTrack track;
  track.link = robot->profile.right_leg.foot_link;
  for (double t : test::linspace(0, 1, 11)) {
    const PlanState s = plan.state(t);
    track.t.push_back(t);
    track.X_WF.push_back(
        forwardKinematics(robot->model, s.X_WB, s.q)[static_cast<std::size_t>(foot)]);
  }
  plan.targets = {track};
  VerificationReport r;
  const VerifyOptions options;
  detail::checkJointLimits(plan, robot->model, map, options, r);
  detail::checkBalance(plan, robot->model, robot->profile, map, options, r);
  detail::checkStance(plan, robot->model, robot->profile, map, options, r);
  detail::checkKinematics(plan, robot->model, map, options, r);
  for (const Violation& v : r.violations) ADD_FAILURE() << v.detail;
  ASSERT_FALSE(r.balance.empty());
  for (const BalanceSample& s : r.balance)
    EXPECT_NEAR((s.zmp_xy - s.com_xy).norm(), 0.0, 1e-6) << s.t;
  EXPECT_GT(r.min_com_margin, 0.0);
}

TEST(SampledBundledHrp2, ComOutsideTheRightSoleInRightSupportIsFound) {
  const std::optional<TestRobot> robot = test::loadBundledHrp2();
  if (!robot)
    GTEST_SKIP() << "SKIPPED: the bundled HRP-2 (" << CLEARSTEP_MESHES_DIR
                 << "/hrp2/hrp2.urdf + hrp2_profile.json) is not generated yet";
  // Standing at half-sitting, but declared in right support on [0.5, 1]: the CoM (between the
  // feet) is outside the right sole by its distance to the sole rectangle, computed here in the
  // sole frame by clamping.
  const Plan plan = standingPlan(
      *robot, 1.0, {{0, 0.5, Support::Double, "stand"}, {0.5, 1, Support::Right, "lift"}});
  const PlanState s = plan.state(0.75);
  const auto X_WL = forwardKinematics(robot->model, s.X_WB, s.q);
  const Eigen::Vector3d com = centerOfMass(robot->model, X_WL);
  const RobotProfile& p = robot->profile;
  const Eigen::Isometry3d X_WS =
      X_WL[static_cast<std::size_t>(robot->model.linkIndex(p.right_leg.foot_link))] *
      p.right_leg.X_FS;
  ASSERT_LT(std::abs(X_WS.translation().z()), 1e-4) << "the right sole is not on the floor";
  ASSERT_NEAR(X_WS.linear()(2, 2), 1.0, 1e-9) << "the right sole is not flat";
  const Eigen::Vector2d local = (X_WS.inverse() * Eigen::Vector3d(com.x(), com.y(), 0)).head<2>();
  const double expected =
      rectangleMargin(local, -p.heel_length, p.toe_length, -0.5 * p.sole_width, 0.5 * p.sole_width);
  ASSERT_LT(expected, -0.01);
  VerificationReport r;
  detail::checkBalance(plan, robot->model, p, detail::mapPlanToModel(plan, robot->model),
                       VerifyOptions{}, r);
  const std::vector<Violation> v = ofKind(r, CheckKind::Balance);
  ASSERT_EQ(v.size(), 2u) << details(r);  // CoM and ZMP (static: the same point)
  for (const Violation& x : v) {
    EXPECT_GE(x.t, 0.5);
    EXPECT_NEAR(x.amount, -expected, 1e-9) << x.detail;
  }
  EXPECT_NEAR(r.min_com_margin, expected, 1e-9);
}

}  // namespace
}  // namespace clearstep
