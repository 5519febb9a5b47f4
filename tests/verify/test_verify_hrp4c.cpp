// verify() on a robot clearstep did not generate: the HRP-4C model in ../shared/models with the
// profile we derived for it (meshes/hrp4c). Standing clear of a box is certified; the same box
// becomes unsafe when the right arm swings into it (metamorphic pair); a box through a foot and a
// knee past its limit are caught and named; the planner's step over a 50 x 50 mm box is certified,
// and the same plan over a box raised just past the swing foot's clearance is unsafe and names
// the foot and the time.
#include "../geometry/test_support.h"
#include "plan_fixtures.h"

#include <clearstep/geometry/kinematics.h>
#include <clearstep/geometry/model_summary.h>
#include <clearstep/geometry/robot_loader.h>
#include <clearstep/planner/feasibility.h>
#include <clearstep/planner/feasibility_lookup.h>
#include <clearstep/planner/step_over_planner.h>
#include <clearstep/verify/verify.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>

namespace clearstep {
namespace {

const test::TestRobot& hrp4c() {
  static const std::unique_ptr<test::TestRobot> robot = [] {
    RobotLoadOptions o;
    o.packages["hrp4c_description"] = test::hrp4cDir();
    RobotModel model = loadRobot(test::hrp4cDir() + "/urdf/HRP4Cmain.urdf", o);
    RobotProfile profile =
        loadProfile(std::string(CLEARSTEP_MESHES_DIR) + "/hrp4c/hrp4c_profile.json", model);
    return std::make_unique<test::TestRobot>(test::TestRobot{std::move(model), std::move(profile)});
  }();
  return *robot;
}

using test::boxAt;

/** Standing, the right shoulder pitching by `amplitude` and back over [0, 2] s (sin^2 profile). */
Plan armSwing(double amplitude) {
  const RobotModel& m = hrp4c().model;
  const Eigen::Isometry3d X_WB = standingBasePose(m, hrp4c().profile);
  const Eigen::VectorXd stand = standingConfiguration(hrp4c().profile, m);
  const int qi = m.qIndex("R_SHOULDER_P");
  return test::planFromFunction(m, test::linspace(0, 2, 201), [=](double t) {
    Eigen::VectorXd q = stand;
    const double s = std::sin(M_PI * t / 2);
    q[qi] += amplitude * s * s;
    return test::FixturePose{X_WB, q};
  });
}

/** Largest x of the right arm's links (shoulder to hand) at the swing's peak, m. */
double handReach(double amplitude) {
  const RobotModel& m = hrp4c().model;
  Eigen::VectorXd q = standingConfiguration(hrp4c().profile, m);
  q[m.qIndex("R_SHOULDER_P")] += amplitude;
  const auto X = forwardKinematics(m, standingBasePose(m, hrp4c().profile), q);
  double reach = -1;
  for (std::size_t i = 0; i < m.links().size(); ++i) {
    const std::string& name = m.links()[i].name;
    if (name.rfind("R_", 0) != 0 || name.find("LEG") != std::string::npos ||
        name.find("HIP") != std::string::npos || name.find("KNEE") != std::string::npos ||
        name.find("ANKLE") != std::string::npos)
      continue;
    for (const LinkGeometry& g : m.links()[i].collision)
      reach = std::max(reach, boundingBox(*g.mesh, X[i] * g.X_LG).max().x());
  }
  return reach;
}

// Needs the profile's self-collision exclusions (the joint housings that nest by construction, the
// face parts; each with its reason in hrp4c_profile.json) and its standing arm posture (shoulders
// rolled out 10 deg, elbows bent 30 deg), with which the hanging arms clear the body: standing
// is certified with every other link pair checked.
TEST(VerifyHrp4c, StandingAndArmSwingAgainstTheSameBox) {
  CLEARSTEP_REQUIRE_SHARED_MODELS();
  const RobotModel& m = hrp4c().model;
  // The shoulder's forward direction: the sign that moves the hand forward.
  const double lo = handReach(-0.7), hi = handReach(0.7);
  const double amplitude = lo > hi ? -0.7 : 0.7;
  const double reach = std::max(lo, hi), rest = handReach(0.0);
  ASSERT_GT(reach, rest + 0.15) << "a 40 deg shoulder swing should move the hand forward";
  // A tall box between the resting hand (and the toes) and the swinging hand.
  const double x_near = reach - 0.06;
  const Scene box = boxAt(x_near, 0.10, 1.2);

  const VerificationReport still = verify(
      test::planFromFunction(m, test::linspace(0, 2, 5),
                             [&](double) {
                               return test::FixturePose{standingBasePose(m, hrp4c().profile),
                                                        standingConfiguration(hrp4c().profile, m)};
                             }),
      m, hrp4c().profile, box);
  std::string pairs;
  for (const Violation& v : still.violations) pairs += " " + v.a + "/" + v.b;
  EXPECT_EQ(still.verdict, Verdict::CertifiedSafe) << still.summary << ":" << pairs;
  EXPECT_DOUBLE_EQ(still.certified_fraction, 1.0);
  EXPECT_GT(still.pairs.size(), 100u);  // whole body: obstacle, floor and self pairs

  const VerificationReport swing = verify(armSwing(amplitude), m, hrp4c().profile, box);
  ASSERT_EQ(swing.verdict, Verdict::Unsafe) << swing.summary;
  ASSERT_TRUE(swing.first_violation.has_value());
  const Violation& v = *swing.first_violation;
  EXPECT_EQ(v.kind, CheckKind::Obstacle);
  EXPECT_EQ(v.a.rfind("R_", 0), 0u) << v.a;  // a right-arm link
  EXPECT_GT(v.t, 0.2);                       // not before the hand has moved ...
  EXPECT_LT(v.t, 1.0);                       // ... and before the peak at t = 1 s
}

TEST(VerifyHrp4c, ABoxThroughTheFootIsUnsafeAndNamesTheFoot) {
  CLEARSTEP_REQUIRE_SHARED_MODELS();
  const RobotModel& m = hrp4c().model;
  const Plan plan = test::planFromFunction(m, test::linspace(0, 1, 5), [&](double) {
    return test::FixturePose{standingBasePose(m, hrp4c().profile),
                             standingConfiguration(hrp4c().profile, m)};
  });
  const VerificationReport r = verify(plan, m, hrp4c().profile, boxAt(0.05, 0.03, 0.03));
  ASSERT_EQ(r.verdict, Verdict::Unsafe) << r.summary;
  bool foot = false;
  for (const Violation& v : r.violations)
    foot |= v.kind == CheckKind::Obstacle && (v.a == hrp4c().profile.right_leg.foot_link ||
                                              v.a == hrp4c().profile.left_leg.foot_link);
  EXPECT_TRUE(foot);
}

// The head's yaw joint goes 1 deg past its upper limit for 63 ms along a smooth (C2) bump that
// respects its 4.04 rad/s velocity limit (peak 0.77 rad/s) and keeps the head's acceleration low
// (54 rad/s^2; a faster bump swings the head's CoM sideways hard enough to push the ZMP out of
// the feet), so that the limit excursion is the plan's only fault: it must be the only violation,
// named, at the peak, by the right amount.
TEST(VerifyHrp4c, AJointOneDegreePastItsLimitFor63MsIsUnsafeAndNamed) {
  CLEARSTEP_REQUIRE_SHARED_MODELS();
  const RobotModel& m = hrp4c().model;
  const int qi = m.qIndex("NECK_Y");  // head yaw, upper limit 70 deg: nothing else moves
  const JointLimits& limits = m.joints()[static_cast<std::size_t>(m.jointOfQ(qi))].limits;
  const double upper = limits.upper;
  const Eigen::VectorXd stand = standingConfiguration(hrp4c().profile, m);
  const Eigen::Isometry3d X_WB = standingBasePose(m, hrp4c().profile);
  // Held `below` under the limit, q = upper - below + (below + over) (1 - u^2)^3 with
  // u = (t - 0.5) / half for |u| < 1: past the limit while (1 - u^2)^3 > below / (below + over),
  // i.e. |t - 0.5| < 31 ms; |dq/dt| <= 1.72 (below + over) / half, |d2q/dt2| <= 6 (below + over)
  // / half^2.
  const double below = 0.005, over = test::deg(1.0), half = 0.05;
  ASSERT_LT(1.72 * (below + over) / half, 0.25 * limits.velocity);
  const Plan plan = test::planFromFunction(m, test::linspace(0, 1, 401), [&](double t) {
    Eigen::VectorXd q = stand;
    const double u = (t - 0.5) / half, w = std::abs(u) < 1 ? 1 - u * u : 0.0;
    q[qi] = upper - below + (below + over) * w * w * w;
    return test::FixturePose{X_WB, q};
  });
  const VerificationReport r = verify(plan, m, hrp4c().profile, boxAt(0.6, 0.05, 0.1));
  ASSERT_EQ(r.verdict, Verdict::Unsafe) << r.summary;
  bool named = false;
  for (const Violation& v : r.violations) {
    EXPECT_EQ(v.kind, CheckKind::JointPosition) << v.a << " " << v.b << " " << v.detail;
    if (v.kind == CheckKind::JointPosition && v.a == "NECK_Y") {
      named = true;
      EXPECT_NEAR(v.t, 0.5, 0.003);
      EXPECT_NEAR(v.amount, over, test::deg(0.02));
    }
  }
  EXPECT_TRUE(named) << r.summary;
}

/** The planner's step over a 50 x 50 mm box on HRP-4C with the committed feasibility table
 *  (meshes/hrp4c/feasibility.json) and every planner default, planned once. From eq. (5)'s
 *  waist the swing leg leaves its joint limits in Phase 1 (R_HIP_P below -1.3439 rad), and
 *  shrinking the step cannot help (it is already the shortest the margins allow); the planner
 *  starts the waist higher (StepOverOptions::swing_fold_max_raise) until the plan passes. */
const PlanResult& plannedStepOver() {
  static const PlanResult result = [] {
    const FeasibilityLookup lookup = feasibilityLookup(
        readFeasibilityTable(std::string(CLEARSTEP_MESHES_DIR) + "/hrp4c/feasibility.json"));
    return planStepOver(Obstacle{0.05, 0.05, 1.0}, hrp4c().model, hrp4c().profile, lookup);
  }();
  return result;
}

VerificationReport verifyPlanned(const Plan& plan, const Obstacle& box) {
  Scene scene;
  scene.obstacles.push_back(obstacleBox(box, *plan.obstacle_x));
  VerifyOptions o;  // default margins: obstacle 10 mm, self 5 mm
  // Sampled checks at 10 ms as in test_verify_planned.cpp; the collision check is continuous.
  o.sample_period_s = 0.01;
  return verify(plan, hrp4c().model, hrp4c().profile, scene, o);
}

/** The plan's state at t as a model configuration. */
Eigen::VectorXd modelConfiguration(const Plan& plan, const PlanState& s) {
  const RobotModel& m = hrp4c().model;
  Eigen::VectorXd q = m.zeroConfiguration();
  for (std::size_t i = 0; i < plan.jointNames().size(); ++i)
    q[m.qIndex(plan.jointNames()[i])] = s.q[static_cast<Eigen::Index>(i)];
  return q;
}

/** Lowest height of a right-foot mesh vertex while it is above the box (x inside [x_o, x_o + w]),
 *  sampled every 1 ms, and when: an independent measure of the swing foot's vertical clearance
 *  (the plan's interpolation and FK only; no distance code). */
std::pair<double, double> rightFootLowestOverTheBox(const Plan& plan, const Obstacle& box) {
  const RobotModel& m = hrp4c().model;
  const int foot = m.linkIndex(hrp4c().profile.right_leg.foot_link);
  const double x0 = *plan.obstacle_x, x1 = x0 + box.depth;
  double lowest = std::numeric_limits<double>::infinity(), when = -1;
  for (double t = plan.startTime(); t <= plan.endTime(); t += 0.001) {
    const PlanState s = plan.state(t);
    const auto X = forwardKinematics(m, s.X_WB, modelConfiguration(plan, s));
    for (const LinkGeometry& g : m.links()[static_cast<std::size_t>(foot)].collision)
      for (const Eigen::Vector3d& v : g.mesh->vertices) {
        const Eigen::Vector3d p = X[static_cast<std::size_t>(foot)] * g.X_LG * v;
        if (p.x() > x0 && p.x() < x1 && p.z() < lowest) lowest = p.z(), when = t;
      }
  }
  return {lowest, when};
}

TEST(VerifyHrp4c, PlannedStepOverABox50x50IsCertifiedSafe) {
  CLEARSTEP_REQUIRE_SHARED_MODELS();
  const PlanResult& r = plannedStepOver();
  ASSERT_TRUE(r.feasible) << r.reason;
  const Plan& plan = *r.plan;
  ASSERT_TRUE(plan.obstacle.has_value() && plan.obstacle_x.has_value());
  // The waist started higher than eq. (5)'s because the swing leg folded past its limits.
  bool raised = false;
  for (const PlanAttempt& a : r.log)
    raised |= a.change.find("swing leg folds") != std::string::npos;
  EXPECT_TRUE(raised);
  ASSERT_TRUE(plan.parameters.has_value());
  EXPECT_GT(plan.parameters->waist_height, r.summary.waist_height_eq5);
  // It is a step over: both feet start before the near face and end beyond the far face.
  const RobotModel& m = hrp4c().model;
  for (const LegProfile* leg : {&hrp4c().profile.right_leg, &hrp4c().profile.left_leg}) {
    const int foot = m.linkIndex(leg->foot_link);
    const auto ankleX = [&](double t) {
      const PlanState s = plan.state(t);
      return forwardKinematics(m, s.X_WB,
                               modelConfiguration(plan, s))[static_cast<std::size_t>(foot)]
          .translation()
          .x();
    };
    EXPECT_LT(ankleX(plan.startTime()) + hrp4c().profile.toe_length, *plan.obstacle_x) << leg->name;
    EXPECT_GT(ankleX(plan.endTime()) - hrp4c().profile.heel_length,
              *plan.obstacle_x + plan.obstacle->depth)
        << leg->name;
  }
  const VerificationReport v = verifyPlanned(plan, *plan.obstacle);
  std::string found;
  for (const Violation& x : v.violations)
    found += " " + x.a + "/" + x.b + "@" + std::to_string(x.t);
  EXPECT_EQ(v.verdict, Verdict::CertifiedSafe) << v.summary << ":" << found;
  EXPECT_DOUBLE_EQ(v.certified_fraction, 1.0);
  EXPECT_GT(v.pairs.size(), 900u);  // whole body: obstacle, floor and self pairs
  for (const PairResult& p : v.pairs) EXPECT_GE(p.min_distance, p.margin) << p.a << " / " << p.b;
}

// Metamorphic: the same plan over a box raised until a right-foot vertex is 5 mm inside it (by
// the plan's own FK, sampled) must be unsafe, with the swing foot named, during Phase 1, no later
// than the instant of that vertex.
TEST(VerifyHrp4c, PlannedStepOverABoxRaisedPastTheSwingFootIsUnsafeAndNamesTheFoot) {
  CLEARSTEP_REQUIRE_SHARED_MODELS();
  const PlanResult& r = plannedStepOver();
  ASSERT_TRUE(r.feasible) << r.reason;
  const Plan& plan = *r.plan;
  const auto [lowest, when] = rightFootLowestOverTheBox(plan, *plan.obstacle);
  const double clearance = lowest - plan.obstacle->height;
  ASSERT_GT(clearance, 0.01) << "the plan clears the box by its 10 mm margin at least";
  ASSERT_LT(clearance, 0.2);
  const SupportInterval& phase1 = plan.support()[plan.supportIndexAt(when)];
  ASSERT_EQ(phase1.support, Support::Left) << phase1.phase;  // the right foot is swinging

  Obstacle raised = *plan.obstacle;
  raised.height += clearance + 0.005;
  const VerificationReport v = verifyPlanned(plan, raised);
  ASSERT_EQ(v.verdict, Verdict::Unsafe) << v.summary;
  ASSERT_TRUE(v.first_violation.has_value());
  EXPECT_EQ(v.first_violation->kind, CheckKind::Obstacle);
  EXPECT_EQ(v.first_violation->a.rfind("R_", 0), 0u) << v.first_violation->a;  // right leg
  // The stretch that contains the sampled vertex begins (first contact) no later than it, and
  // goes into the box; other stretches of the foot within the 10 mm margin may follow.
  bool foot = false;
  std::string stretches;
  for (const Violation& x : v.violations)
    if (x.kind == CheckKind::Obstacle && x.a == hrp4c().profile.right_leg.foot_link) {
      stretches += " t=" + std::to_string(x.t) + " d=" + std::to_string(x.signed_distance);
      foot |= x.t >= phase1.t_begin && x.t <= when + 1e-9 && x.signed_distance <= 0.0;
    }
  EXPECT_TRUE(foot) << "lowest vertex at t = " << when << " s; foot stretches:" << stretches;
}

}  // namespace
}  // namespace clearstep
