// repair(): plan, verify, shrink or lower, until certified (verify/repair.h).
#include <clearstep/geometry/profile.h>
#include <clearstep/geometry/robot_loader.h>
#include <clearstep/planner/feasibility.h>
#include <clearstep/planner/feasibility_lookup.h>
#include <clearstep/verify/repair.h>
#include <clearstep/verify/scene.h>

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

namespace clearstep {
namespace {

struct Hrp2 {
  RobotModel model;
  RobotProfile profile;
  FeasibilityLookup lookup;
};

const Hrp2& hrp2() {
  static const std::unique_ptr<Hrp2> robot = [] {
    const std::string dir = std::string(CLEARSTEP_MESHES_DIR) + "/hrp2/";
    RobotModel model = loadRobot(dir + "hrp2.urdf");
    RobotProfile profile = loadProfile(dir + "hrp2_profile.json", model);
    FeasibilityLookup lookup = feasibilityLookup(readFeasibilityTable(dir + "feasibility.json"));
    return std::make_unique<Hrp2>(Hrp2{std::move(model), std::move(profile), std::move(lookup)});
  }();
  return *robot;
}

/** Coarse enough for a unit test; the collision check stays certified in continuous time. */
RepairOptions quickOptions() {
  RepairOptions o;
  o.planner.waypoint_period = 0.02;
  o.verify.sample_period_s = 0.01;
  return o;
}

TEST(Repair, OptionsAreValidated) {
  RepairOptions o;
  o.step_reduction_m = 0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = RepairOptions{};
  o.waist_lowering_m = std::nan("");
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = RepairOptions{};
  o.max_attempts = 0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = RepairOptions{};
  o.planner.initial_step_length = -0.1;
  try {
    o.validate();
    FAIL() << "a negative initial step length was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("initial_step_length"), std::string::npos) << e.what();
  }
  o = RepairOptions{};
  o.verify.self_margin_m = -1;
  EXPECT_THROW(o.validate(), std::invalid_argument);
}

TEST(Repair, AnObstacleAboveHMaxEndsAtTheFirstAttemptWithThePlannersReason) {
  const double h_max = hrp2().lookup.h_max(0.05);
  const RepairResult r = repair(Obstacle{0.05, h_max + 0.01, 1.0}, hrp2().model, hrp2().profile,
                                hrp2().lookup, quickOptions());
  EXPECT_FALSE(r.certified);
  EXPECT_FALSE(r.plan.has_value());
  ASSERT_EQ(r.attempts.size(), 1u);
  EXPECT_FALSE(r.attempts[0].planned);
  EXPECT_NE(r.attempts[0].planner_reason.find("h_max"), std::string::npos)
      << r.attempts[0].planner_reason;
  EXPECT_NE(r.reason.find("no change left"), std::string::npos) << r.reason;
}

// The planner's own 2D check is reduced to the paper's touching test, so the plans it accepts come
// within millimetres of the box; the verifier's 10 mm margin rejects them. Shrinking the step
// alone does not help (every shorter step again passes the lenient check at a few mm: measured,
// s_l 464 down to 384 mm all unsafe); repair() also raises the planner's clearance by the 3D
// shortfall, and the planner shrinks the step until its check holds.
TEST(Repair, ATooLongStepIsShrunkUntilCertifiedAndEveryAttemptIsRecorded) {
  RepairOptions o = quickOptions();
  // Deliberately too long: 60 mm beyond eq. (2), and the planner's own 2D check reduced to the
  // paper's touching test, so that the verifier (10 mm obstacle margin) is what rejects it.
  o.planner.sagittal_clearance = 0.0;
  const Obstacle box{0.05, 0.15, 1.0};
  const PlanResult eq2 = planStepOver(box, hrp2().model, hrp2().profile, hrp2().lookup, o.planner);
  ASSERT_TRUE(eq2.feasible) << eq2.reason;
  o.planner.initial_step_length = eq2.summary.step_length_eq2 + 0.06;
  const RepairResult r = repair(box, hrp2().model, hrp2().profile, hrp2().lookup, o);
  std::string log;
  for (const RepairAttempt& a : r.attempts)
    log += std::to_string(a.index) + ": clearance " + std::to_string(a.start_sagittal_clearance) +
           ", s_l " + std::to_string(a.step_length) + ", waist " + std::to_string(a.waist_height) +
           ", " + toString(a.verdict) + ", " + a.deciding_problem + " -> " + a.change + "\n";
  ASSERT_TRUE(r.certified) << r.reason << "\n" << log;
  ASSERT_GE(r.attempts.size(), 2u) << "the too-long step was certified as it was:\n" << log;
  EXPECT_NE(r.attempts.front().verdict, Verdict::CertifiedSafe) << log;
  for (std::size_t i = 0; i + 1 < r.attempts.size(); ++i) {
    const RepairAttempt& a = r.attempts[i];
    const RepairAttempt& next = r.attempts[i + 1];
    EXPECT_TRUE(a.planned) << log;
    EXPECT_FALSE(a.deciding_problem.empty()) << log;
    EXPECT_FALSE(a.change.empty()) << log;
    // Each change makes the next start strictly shorter or lower, never longer; a shorter step
    // starts from eq. (5)'s waist for it (NaN) unless repair has lowered the waist itself.
    const bool shorter = next.start_step_length < a.step_length - 1e-9;
    const bool lower = next.start_waist_height < a.waist_height - 1e-9;
    EXPECT_TRUE(shorter || lower) << log;
    EXPECT_LE(next.start_step_length, a.step_length + 1e-12) << log;
    if (!shorter) {
      EXPECT_TRUE(lower) << log;
    }
    // An obstacle violation raises the planner's clearance; it never comes down.
    EXPECT_GE(next.start_sagittal_clearance, a.start_sagittal_clearance) << log;
    if (a.deciding_problem.rfind("obstacle", 0) == 0) {
      EXPECT_GT(next.start_sagittal_clearance, a.start_sagittal_clearance) << log;
    }
  }
  EXPECT_EQ(r.attempts.back().verdict, Verdict::CertifiedSafe);
  EXPECT_LT(r.attempts.back().step_length, o.planner.initial_step_length);
  // Oracle: verifying the returned plan again, independently, certifies it.
  ASSERT_TRUE(r.plan.has_value());
  const VerificationReport again =
      verify(*r.plan, hrp2().model, hrp2().profile, sceneFromPlan(*r.plan), o.verify);
  EXPECT_EQ(again.verdict, Verdict::CertifiedSafe) << again.summary;
  EXPECT_GE(r.attempts.back().min_clearance, 0.0);
}

}  // namespace
}  // namespace clearstep
