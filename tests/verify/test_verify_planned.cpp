// End to end: plans made by the step-over planner with its default options are certified by
// verify() with its default margins (the planner's checks are conservative for the 3D robot).
#include <clearstep/planner/step_over_planner.h>
#include <clearstep/verify/verify.h>

#include "../planner/step_over_hrp2.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

namespace clearstep {
namespace {

const test::Hrp2Planning& hrp2() {
  static const auto* r = new test::Hrp2Planning(CLEARSTEP_MESHES_DIR);
  return *r;
}

VerificationReport verifyPlanned(const Plan& plan,
                                 double obstacle_margin = VerifyOptions{}.obstacle_margin_m) {
  Scene scene;
  scene.obstacles.push_back(obstacleBox(*plan.obstacle, *plan.obstacle_x));
  VerifyOptions o;  // default margins: obstacle 10 mm, self 5 mm
  o.obstacle_margin_m = obstacle_margin;
  // The sampled checks (limits, balance, stance, sagittal table) at 10 ms instead of 1 ms to
  // keep the test short; the certified collision check is continuous-time either way.
  o.sample_period_s = 0.01;
  return verify(plan, hrp2().model, hrp2().profile, scene, o);
}

/** Plans the box with every default and expects verify() to certify the plan. A box the planner
 *  rejects fails the test when it must plan, and skips it otherwise. */
void expectCertified(const Obstacle& box, bool must_plan = false) {
  const PlanResult r = planStepOver(box, hrp2().model, hrp2().profile, hrp2().lookup);
  if (must_plan) {
    ASSERT_TRUE(r.feasible) << r.reason;
  } else if (!r.feasible) {
    GTEST_SKIP() << "the planner rejects this box: " << r.reason;
  }
  const VerificationReport v = verifyPlanned(*r.plan);
  EXPECT_EQ(v.verdict, Verdict::CertifiedSafe) << v.summary;
  EXPECT_DOUBLE_EQ(v.certified_fraction, 1.0);
  EXPECT_TRUE(v.violations.empty());
  for (const PairResult& p : v.pairs) EXPECT_GE(p.min_distance, p.margin) << p.a << " / " << p.b;
}

TEST(VerifyPlanned, Box50x130PlannedWithDefaultsIsCertifiedSafe) {
  expectCertified(Obstacle{0.05, 0.13, 1.0}, true);
}

// The paper's experiment, planned and verified with every default (the verifier's sampled checks
// at its default 1 ms too): certified safe, and the report lists every pair's clearance.
TEST(VerifyPlanned, DefaultBox50x150IsPlannedAndCertifiedSafeWithPerPairClearances) {
  const PlanResult r =
      planStepOver(Obstacle{0.05, 0.15, 1.0}, hrp2().model, hrp2().profile, hrp2().lookup);
  ASSERT_TRUE(r.feasible) << r.reason;
  Scene scene;
  scene.obstacles.push_back(obstacleBox(*r.plan->obstacle, *r.plan->obstacle_x));
  const VerificationReport v = verify(*r.plan, hrp2().model, hrp2().profile, scene);
  EXPECT_EQ(v.verdict, Verdict::CertifiedSafe) << v.summary;
  EXPECT_DOUBLE_EQ(v.certified_fraction, 1.0);
  EXPECT_TRUE(v.violations.empty());
  ASSERT_FALSE(v.pairs.empty());
  bool obstacle_pair = false;
  for (const PairResult& p : v.pairs) {
    EXPECT_GE(p.min_distance, p.margin) << p.a << " / " << p.b;
    EXPECT_TRUE(std::isfinite(p.min_distance)) << p.a << " / " << p.b;
    EXPECT_DOUBLE_EQ(p.certified_fraction, 1.0) << p.a << " / " << p.b;
    obstacle_pair = obstacle_pair || p.b == "obstacle" || p.a == "obstacle";
  }
  EXPECT_TRUE(obstacle_pair);
  std::cout << "[ 50 x 150 defaults ] s_l " << r.plan->parameters->step_length * 1000
            << " mm, waist " << r.summary.waist_height * 1000 << " mm: " << toString(v.verdict)
            << "\n";
}

// The highest 50 mm deep box the defaults plan (the Phase-3 lift follows the rear foot,
// StepOverOptions::phase3_lift_follows_foot): certified like the others.
TEST(VerifyPlanned, Box50x170HighestDefaultBoxIsCertifiedSafe) {
  expectCertified(Obstacle{0.05, 0.17, 1.0}, true);
}

// The highest 20 mm deep box the defaults plan, with the pelvis turned 15 deg
// (StepOverOptions::waist_yaw; 165 mm without the turn): certified like the others.
TEST(VerifyPlanned, Box20x185HighestDefaultBoxAt20mmIsCertifiedSafe) {
  expectCertified(Obstacle{0.02, 0.185, 1.0}, true);
}

// The paper's Fig. 8 box, planned with the turned waist and a 5 mm clearance
// (test::fig8Options()): certified safe at a 5 mm obstacle margin, and not at the default
// 10 mm, which eq. (3)'s landing heel (5.9 mm from the far face) cannot meet.
TEST(VerifyPlanned, Box50x200WithTheTurnedWaistIsCertifiedSafeAt5mm) {
  const StepOverOptions o = test::fig8Options();
  const PlanResult r =
      planStepOver(Obstacle{0.05, 0.20, 1.0}, hrp2().model, hrp2().profile, hrp2().lookup, o);
  ASSERT_TRUE(r.feasible) << r.reason;
  const VerificationReport v = verifyPlanned(*r.plan, o.sagittal_clearance);
  EXPECT_EQ(v.verdict, Verdict::CertifiedSafe) << v.summary;
  EXPECT_DOUBLE_EQ(v.certified_fraction, 1.0);
  EXPECT_TRUE(v.violations.empty());
  double closest = 1;
  for (const PairResult& p : v.pairs) {
    EXPECT_GE(p.min_distance, p.margin) << p.a << " / " << p.b;
    if (p.a == "obstacle" || p.b == "obstacle") closest = std::min(closest, p.min_distance);
  }
  EXPECT_LT(closest, 0.01);
  EXPECT_EQ(verifyPlanned(*r.plan).verdict, Verdict::Unsafe);
  std::cout << "[ 50 x 200, waist yaw 20 deg ] closest link-obstacle " << closest * 1000
            << " mm: " << toString(v.verdict) << " at a 5 mm margin\n";
}

}  // namespace
}  // namespace clearstep
