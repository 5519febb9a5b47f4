// verify() on a robot clearstep did not generate: the HRP-4C model in ../shared/models with the
// profile we derived for it (meshes/hrp4c). Standing clear of a box is certified; the same box
// becomes unsafe when the right arm swings into it (metamorphic pair); a box through a foot and a
// knee past its limit are caught and named.
#include "../geometry/test_support.h"
#include "plan_fixtures.h"

#include <clearstep/geometry/model_summary.h>
#include <clearstep/geometry/robot_loader.h>
#include <clearstep/verify/verify.h>

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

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

}  // namespace
}  // namespace clearstep
