// verify() end to end on the bundled HRP-2 with crafted plans: standing clear of a box is
// certified; a box through a foot, a joint past its limit and bad options are caught.
#include "plan_fixtures.h"

#include <clearstep/geometry/model_summary.h>
#include <clearstep/verify/verify.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace clearstep {
namespace {

using ::testing::HasSubstr;

class VerifyHrp2 : public ::testing::Test {
 protected:
  void SetUp() override {
    robot_ = test::loadBundledHrp2();
    if (!robot_) FAIL() << "bundled HRP-2 missing";
  }
  std::optional<test::TestRobot> robot_;
};

using test::boxAt;

TEST_F(VerifyHrp2, StandingClearOfABoxIsCertifiedSafe) {
  const Plan plan = test::standingPlan(*robot_, 2.0);
  const VerificationReport r = verify(plan, robot_->model, robot_->profile, boxAt(0.4, 0.05, 0.15));
  EXPECT_EQ(r.verdict, Verdict::CertifiedSafe) << r.summary;
  EXPECT_DOUBLE_EQ(r.certified_fraction, 1.0);
  EXPECT_TRUE(r.violations.empty());
  // Every link with geometry vs the obstacle and the floor, and every non-excluded link pair.
  std::size_t links = 0;
  for (const Link& l : robot_->model.links()) links += l.collision.empty() ? 0 : 1;
  std::size_t self = 0;
  for (std::size_t i = 0; i < robot_->model.links().size(); ++i)
    for (std::size_t k = i + 1; k < robot_->model.links().size(); ++k)
      if (!isExcludedPair(robot_->profile, robot_->model.links()[i].name,
                          robot_->model.links()[k].name))
        ++self;
  // Both soles are in stance the whole time: their floor pairs are not checked.
  EXPECT_EQ(r.pairs.size(), links + (links - 2) + self);
  for (const PairResult& p : r.pairs) EXPECT_GE(p.min_distance, p.margin) << p.a << "/" << p.b;
}

TEST_F(VerifyHrp2, BoxThroughTheFootIsUnsafeAndNamesTheFoot) {
  const Plan plan = test::standingPlan(*robot_, 1.0);
  // A 2 cm box under the right toe region: the right foot link penetrates it.
  const VerificationReport r =
      verify(plan, robot_->model, robot_->profile, boxAt(0.10, 0.02, 0.03));
  ASSERT_EQ(r.verdict, Verdict::Unsafe) << r.summary;
  ASSERT_TRUE(r.first_violation.has_value());
  bool foot = false;
  for (const Violation& v : r.violations)
    foot |= v.kind == CheckKind::Obstacle && (v.a == robot_->profile.right_leg.foot_link ||
                                              v.a == robot_->profile.left_leg.foot_link);
  EXPECT_TRUE(foot);
}

TEST_F(VerifyHrp2, BoxWithinTheMarginIsUnsafe) {
  // Box 5 mm in front of the toes (toe at x = d1 + sole offset), margin 10 mm.
  const Plan plan = test::standingPlan(*robot_, 1.0);
  const auto X = forwardKinematics(robot_->model, test::standingBasePose(robot_->profile),
                                   standingConfiguration(robot_->profile, robot_->model));
  const int foot = robot_->model.linkIndex(robot_->profile.right_leg.foot_link);
  double toe = -1;
  for (const LinkGeometry& g : robot_->model.links()[static_cast<std::size_t>(foot)].collision)
    toe = std::max(toe, boundingBox(*g.mesh, X[static_cast<std::size_t>(foot)] * g.X_LG).max().x());
  ASSERT_GT(toe, 0.1);
  const VerificationReport near =
      verify(plan, robot_->model, robot_->profile, boxAt(toe + 0.005, 0.05, 0.15));
  EXPECT_EQ(near.verdict, Verdict::Unsafe) << near.summary;
  VerifyOptions loose;
  loose.obstacle_margin_m = 0.002;
  const VerificationReport ok =
      verify(plan, robot_->model, robot_->profile, boxAt(toe + 0.005, 0.05, 0.15), loose);
  EXPECT_EQ(ok.verdict, Verdict::CertifiedSafe) << ok.summary;
}

TEST_F(VerifyHrp2, JointOneDegreePastItsLimitForFiveMsIsUnsafe) {
  const RobotModel& m = robot_->model;
  const int qi = m.qIndex("RARM_JOINT3");  // elbow, upper limit 2 deg
  const double upper = m.joints()[static_cast<std::size_t>(m.jointOfQ(qi))].limits.upper;
  const Eigen::VectorXd stand = standingConfiguration(robot_->profile, m);
  const Eigen::Isometry3d X_WB = test::standingBasePose(robot_->profile);
  // The elbow rests 0.05 rad below its upper limit, rises along a parabola to 1 deg past it and
  // is back below the limit 5 ms later.
  const double peak = upper + test::deg(1.0), t_peak = 0.5, half = 0.0025;
  const double a = test::deg(1.0) / (half * half);
  const Plan plan = test::planFromFunction(m, test::linspace(0, 1, 401), [&](double t) {
    Eigen::VectorXd q = stand;
    q[qi] = std::max(upper - 0.05, peak - a * (t - t_peak) * (t - t_peak));
    return test::FixturePose{X_WB, q};
  });
  const VerificationReport r = verify(plan, m, robot_->profile, boxAt(0.4, 0.05, 0.15));
  ASSERT_EQ(r.verdict, Verdict::Unsafe) << r.summary;
  bool found = false;
  for (const Violation& v : r.violations)
    if (v.kind == CheckKind::JointPosition && v.a == "RARM_JOINT3") {
      found = true;
      EXPECT_NEAR(v.t, t_peak, 0.003);
      EXPECT_GT(v.amount, test::deg(0.5));
    }
  EXPECT_TRUE(found);
}

TEST_F(VerifyHrp2, ThreadsGiveTheSamePairResultsAsOneThread) {
  // The elbow motion of the limit test, against a box the right foot penetrates: violations,
  // certified pairs and bisection all occur.
  const RobotModel& m = robot_->model;
  const int qi = m.qIndex("RARM_JOINT3");
  const Eigen::VectorXd stand = standingConfiguration(robot_->profile, m);
  const Plan plan = test::planFromFunction(m, test::linspace(0, 1, 51), [&](double t) {
    Eigen::VectorXd q = stand;
    q[qi] -= 0.6 * t * t;
    return test::FixturePose{test::standingBasePose(robot_->profile), q};
  });
  const Scene scene = boxAt(0.10, 0.02, 0.03);
  const VerificationReport one = verify(plan, m, robot_->profile, scene);
  VerifyOptions three;
  three.threads = 3;
  const VerificationReport par = verify(plan, m, robot_->profile, scene, three);
  EXPECT_EQ(one.verdict, par.verdict);
  EXPECT_EQ(one.verdict, Verdict::Unsafe);
  ASSERT_EQ(one.pairs.size(), par.pairs.size());
  for (std::size_t i = 0; i < one.pairs.size(); ++i) {
    const PairResult &a = one.pairs[i], &b = par.pairs[i];
    EXPECT_EQ(a.a + "/" + a.b, b.a + "/" + b.b);
    EXPECT_EQ(a.min_distance, b.min_distance) << a.a << "/" << a.b;
    EXPECT_EQ(a.t_min, b.t_min) << a.a << "/" << a.b;
    EXPECT_EQ(a.certified_fraction, b.certified_fraction) << a.a << "/" << a.b;
    EXPECT_EQ(a.certified_lower_bound, b.certified_lower_bound) << a.a << "/" << a.b;
    EXPECT_EQ(a.queries, b.queries) << a.a << "/" << a.b;
    EXPECT_EQ(a.violated, b.violated) << a.a << "/" << a.b;
  }
  ASSERT_EQ(one.violations.size(), par.violations.size());
  for (std::size_t i = 0; i < one.violations.size(); ++i) {
    EXPECT_EQ(one.violations[i].t, par.violations[i].t);
    EXPECT_EQ(one.violations[i].a + one.violations[i].b, par.violations[i].a + par.violations[i].b);
  }
  EXPECT_EQ(one.exact.queries, par.exact.queries);
}

TEST_F(VerifyHrp2, APlanMissingAModelJointIsBadInputUnlessAllowed) {
  const Plan full = test::standingPlan(*robot_, 1.0);
  // The same plan without its last joint (a wrist: holding it at 0 keeps the robot clear).
  std::vector<std::string> names = full.jointNames();
  const std::string dropped = names.back();
  names.pop_back();
  std::vector<PlanWaypoint> waypoints = full.waypoints();
  for (PlanWaypoint& w : waypoints) {
    w.q.conservativeResize(w.q.size() - 1);
    w.qdot.conservativeResize(w.qdot.size() - 1);
  }
  const Plan partial(full.robot(), names, waypoints, full.support());
  const Scene scene = boxAt(0.4, 0.05, 0.15);
  try {
    verify(partial, robot_->model, robot_->profile, scene);
    FAIL() << "a plan without " << dropped << " was verified";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("'" + robot_->model.name() + "'"));
    EXPECT_THAT(e.what(), HasSubstr(dropped));
    EXPECT_THAT(e.what(), HasSubstr("allow_missing_joints"));
  }
  VerifyOptions o;
  o.allow_missing_joints = true;
  const VerificationReport r = verify(partial, robot_->model, robot_->profile, scene, o);
  bool noted = false;
  for (const std::string& line : r.sampled)
    noted |= line.find("'" + dropped + "'") != std::string::npos;
  EXPECT_TRUE(noted) << "the held joint is not listed in the report";
}

TEST_F(VerifyHrp2, InvalidOptionsAreRejectedWithTheirName) {
  const Plan plan = test::standingPlan(*robot_, 1.0);
  VerifyOptions o;
  o.obstacle_margin_m = -0.01;
  EXPECT_THAT([&] { verify(plan, robot_->model, robot_->profile, boxAt(0.4, 0.05, 0.15), o); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("obstacle_margin_m")));
  o = VerifyOptions{};
  o.sample_period_s = 0;
  EXPECT_THAT([&] { o.validate(); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("sample_period_s")));
}

}  // namespace
}  // namespace clearstep
