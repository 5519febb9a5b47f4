// The step-over planner's building blocks against independent implementations: its cached
// closed-form leg IK against solveLegAnalytic(), its leg forward kinematics and Jacobian against
// forwardKinematics() / frameJacobian(), the sagittal clearance test against a distance
// computation, the swing-foot roll against finite differences, and the resolved momentum
// controller's CoM and CoM Jacobian against centerOfMass() / comJacobian().
#include <clearstep/geometry/kinematics.h>
#include <clearstep/geometry/leg_ik.h>
#include <clearstep/planner/upper_body_balance.h>

#include "../../planner/src/step_over_planner_internal.h"
#include "step_over_hrp2.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace clearstep {
namespace {

const test::Hrp2Planning& hrp2() {
  static const auto* r = new test::Hrp2Planning(CLEARSTEP_MESHES_DIR);
  return *r;
}

const detail::RobotData& robot() {
  static const auto* r = new detail::RobotData(detail::makeRobotData(hrp2().model, hrp2().profile));
  return *r;
}

std::array<double, 6> randomLegQ(const detail::LegData& leg, std::mt19937& rng) {
  std::array<double, 6> q{};
  for (std::size_t k = 0; k < 6; ++k) {
    std::uniform_real_distribution<double> u(leg.lower[k], leg.upper[k]);
    q[k] = u(rng);
  }
  q[detail::kKnee] = std::max(q[detail::kKnee], 0.05);  // the flexed branch
  return q;
}

TEST(StepOverPlannerParts, CachedClosedFormIkAgreesWithSolveLegAnalytic) {
  const RobotModel& model = hrp2().model;
  std::mt19937 rng(7);
  int compared = 0, unreachable = 0;
  for (const detail::LegData* leg : {&robot().right, &robot().left}) {
    ASSERT_TRUE(leg->fast.ok) << leg->chain.analytic_reason;
    for (int i = 0; i < 2000; ++i) {
      const std::array<double, 6> q = randomLegQ(*leg, rng);
      Eigen::Isometry3d X_BF = legForwardKinematics(model, leg->chain, {q.begin(), q.end()});
      if (i % 10 == 0) X_BF.translation() *= 1.6;  // some targets out of reach
      std::array<double, 6> mine{};
      const bool ok = detail::fastLegIk(*leg, X_BF, mine);
      const LegIkResult ref = solveLegAnalytic(model, leg->chain, X_BF);
      ASSERT_EQ(ok, ref.reachable) << "leg " << leg->name << " sample " << i << ": " << ref.message;
      if (!ok) {
        ++unreachable;
        continue;
      }
      for (std::size_t k = 0; k < 6; ++k)
        ASSERT_NEAR(mine[k], ref.q[k], 1e-9)
            << "leg " << leg->name << " sample " << i << " joint " << k;
      ++compared;
    }
  }
  EXPECT_GT(compared, 3000);
  EXPECT_GT(unreachable, 100);
}

TEST(StepOverPlannerParts, LegFramesAndJacobianMatchTheModel) {
  const RobotModel& model = hrp2().model;
  std::mt19937 rng(11);
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.translation() = Eigen::Vector3d(0.1, -0.05, 0.6);
  for (const detail::LegData* leg : {&robot().right, &robot().left}) {
    for (int i = 0; i < 50; ++i) {
      const std::array<double, 6> q = randomLegQ(*leg, rng);
      Eigen::VectorXd Q = robot().q_stand;
      for (std::size_t k = 0; k < 6; ++k) Q[leg->chain.q[k]] = q[k];
      const auto X_WL = forwardKinematics(model, X_WB, Q);
      detail::LegFrames f;
      detail::legFrames(model, *leg, X_WB, q, f);
      auto same = [&](const Eigen::Isometry3d& a, int link) {
        EXPECT_LT((a.matrix() - X_WL[static_cast<std::size_t>(link)].matrix()).norm(), 1e-12);
      };
      same(f.X_WThigh, leg->thigh_link);
      same(f.X_WShank, leg->shank_link);
      same(f.X_WAnkle, leg->ankle_link);
      same(f.X_WFoot, leg->foot_link);
      const Eigen::MatrixXd J = frameJacobian(model, X_WB, Q, leg->foot_link);
      for (std::size_t k = 0; k < 6; ++k)
        EXPECT_LT((f.J.col(static_cast<Eigen::Index>(k)) - J.col(6 + leg->chain.q[k])).norm(),
                  1e-12);
    }
  }
}

TEST(StepOverPlannerParts, SoleFramesAndTheFollowingRoll) {
  const detail::LegData& leg = robot().right;
  const double h_f = robot().ankle_height;
  // The sole frame is h_f below the ankle along the sole normal; the foot link is at the ankle.
  const Eigen::Isometry3d S = detail::solePose(h_f, 0.2, -0.095, 0.3, 0.3, -0.1);
  EXPECT_LT((S * Eigen::Vector3d(0, 0, h_f) - Eigen::Vector3d(0.2, -0.095, 0.3)).norm(), 1e-15);
  const Eigen::Isometry3d F = detail::footLinkPose(leg, h_f, 0.2, -0.095, 0.3, 0.3, -0.1);
  EXPECT_LT(((F * leg.X_FS).matrix() - S.matrix()).norm(), 1e-14);
  // The roll is zero on the floor and its rate matches finite differences, for a base that
  // translates and (second case) turns about the vertical.
  const Eigen::Vector3d p(0.1, 0.095, 0.59), v(0.05, 0.02, -0.01);
  const double z = 0.3, zdot = 0.2, dt = 1e-6;
  double beta = 1, rate = 1;
  for (const double yaw_rate : {0.0, 0.4}) {
    const double yaw = yaw_rate == 0 ? 0.0 : 0.3;
    auto X = [&](double s) {
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      T.translation() = p + v * s;
      T.linear() = Eigen::AngleAxisd(yaw + yaw_rate * s, Eigen::Vector3d::UnitZ()).matrix();
      return T;
    };
    const Eigen::Vector3d w(0, 0, yaw_rate);
    detail::followingRoll(leg, h_f, X(0), v, w, -0.095, h_f, 0.0, beta, rate);
    EXPECT_EQ(beta, 0.0);
    detail::followingRoll(leg, h_f, X(0), v, w, -0.095, z, zdot, beta, rate);
    double b1 = 0, b2 = 0, unused = 0;
    detail::followingRoll(leg, h_f, X(dt), v, w, -0.095, z + zdot * dt, zdot, b1, unused);
    detail::followingRoll(leg, h_f, X(-dt), v, w, -0.095, z - zdot * dt, zdot, b2, unused);
    EXPECT_NEAR(rate, (b1 - b2) / (2 * dt), 1e-7) << "yaw rate " << yaw_rate;
  }
  EXPECT_LT(beta, 0.0) << "the right foot rolls outwards as it rises";
}

TEST(StepOverPlannerParts, ClearanceTestIsTheDistanceToTheRectangle) {
  // Random single-segment "legs" (every part the same segment) above the floor around a box:
  // legHitsObstacle()
  // with clearance c must agree with legRectDistance() < c wherever the two are not within
  // rounding of each other.
  const Rect2 rect{0.2, 0.0, 0.25, 0.15};
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(0.05, 0.4), uz(0.0, 0.3);
  int hits = 0, misses = 0, corner_cases = 0;
  for (int i = 0; i < 20000; ++i) {
    const Point2 a(ux(rng), uz(rng));
    const Point2 b = a + 0.03 * Point2(std::cos(i * 0.7), std::sin(i * 0.7));
    if (b.y() < 0) continue;  // legs stay above the floor: the region ends at z = 0
    detail::PosedLeg leg;
    leg.thigh = {a, b};
    leg.shank = {a, b, a};
    leg.gap = {a, b};
    leg.foot = {a, b, a};
    const double c = 0.01;
    const double d = detail::legRectDistance(leg, rect, true);
    if (std::abs(d - c) < 1e-9) continue;
    const bool hit = !detail::legHitsObstacle(leg, rect, c, true).empty();
    ASSERT_EQ(hit, d < c) << "segment (" << a.transpose() << ") - (" << b.transpose()
                          << "), distance " << d;
    (hit ? hits : misses)++;
    const bool near_corner =
        (a.y() > rect.z_max || b.y() > rect.z_max) &&
        (std::min(a.x(), b.x()) > rect.x_max || std::max(a.x(), b.x()) < rect.x_min);
    if (near_corner && hit) ++corner_cases;
  }
  EXPECT_GT(hits, 500);
  EXPECT_GT(misses, 500);
  EXPECT_GT(corner_cases, 5) << "the rounded corners were exercised";
  // Clearance 0 is the exact touching test.
  detail::PosedLeg touch;
  touch.thigh = {Point2(0.1, 0.15), Point2(0.2, 0.15)};  // ends on the top-left corner
  touch.shank = {Point2(0.0, 0.5), Point2(0.01, 0.5), Point2(0.0, 0.51)};
  touch.gap = {Point2(0.0, 0.5), Point2(0.01, 0.5)};
  touch.foot = {Point2(0.0, 0.5), Point2(0.01, 0.5), Point2(0.0, 0.51)};
  EXPECT_EQ(detail::legHitsObstacle(touch, rect, 0.0, true), "thigh");
  touch.thigh[1] = Point2(0.2 - 1e-12, 0.15);
  EXPECT_EQ(detail::legHitsObstacle(touch, rect, 0.0, true), "");
}

TEST(UpperBodyBalancer, ComAndJacobianMatchTheKinematics) {
  const RobotModel& model = hrp2().model;
  UpperBodyBalancer b(model, hrp2().profile.upper_body_joints);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  for (int i = 0; i < 20; ++i) {
    Eigen::VectorXd q = robot().q_stand;
    for (int k = 0; k < model.nq(); ++k) q[k] += u(rng);
    Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
    X_WB.translation() = Eigen::Vector3d(u(rng), u(rng), 0.6);
    X_WB.linear() = Eigen::AngleAxisd(u(rng), Eigen::Vector3d(0.3, 0.5, 0.8).normalized()).matrix();
    const Eigen::Vector3d c = centerOfMass(model, forwardKinematics(model, X_WB, q));
    EXPECT_LT((b.centerOfMass(X_WB, q) - c).norm(), 1e-12);
    const Eigen::MatrixXd J = comJacobian(model, X_WB, q);
    const Eigen::MatrixXd Ju = b.comJacobian(X_WB, q);
    ASSERT_EQ(Ju.cols(), static_cast<Eigen::Index>(b.qIndices().size()));
    for (std::size_t k = 0; k < b.qIndices().size(); ++k)
      EXPECT_LT((Ju.col(static_cast<Eigen::Index>(k)) - J.col(6 + b.qIndices()[k])).norm(), 1e-12);
  }
}

TEST(UpperBodyBalancer, ComAfterAStepIsTheWholeBodyCom) {
  // Independent implementation: step() re-poses only the upper body; its com_after and link
  // poses must be those of whole-body forward kinematics at the updated q (bit for bit against
  // a second balancer, which runs the same whole-body pass), along a sequence of steps with
  // random leg motion in between, as the planner's control loop does.
  const RobotModel& model = hrp2().model;
  UpperBodyBalancer b(model, hrp2().profile.upper_body_joints);
  UpperBodyBalancer fresh(model, hrp2().profile.upper_body_joints);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  Eigen::VectorXd q = robot().q_stand;
  Eigen::Vector2d com = b.centerOfMass(robot().X_WB_stand, q).head<2>();
  for (int i = 0; i < 30; ++i) {
    for (int k = 0; k < model.nq(); ++k)
      if (std::find(b.qIndices().begin(), b.qIndices().end(), k) == b.qIndices().end())
        q[k] = robot().q_stand[k] + u(rng);  // the lower body moves between steps
    Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
    X_WB.translation() = Eigen::Vector3d(u(rng), u(rng), 0.6);
    X_WB.linear() = Eigen::AngleAxisd(u(rng), Eigen::Vector3d(0.2, 0.9, 0.1).normalized()).matrix();
    const Eigen::VectorXd q_before = q;
    const UpperBodyStep s =
        b.step(X_WB, q, com, com + Eigen::Vector2d(u(rng), u(rng)) * 0.05, 0.01, robot().q_stand);
    ASSERT_NE(q, q_before) << "step " << i << " moved nothing: the test would not test";
    const Eigen::Vector3d whole = fresh.centerOfMass(X_WB, q);
    for (int c = 0; c < 3; ++c) EXPECT_EQ(s.com_after[c], whole[c]) << "step " << i;
    EXPECT_LT((s.com_after - centerOfMass(model, forwardKinematics(model, X_WB, q))).norm(), 1e-12);
    const auto X_WL = forwardKinematics(model, X_WB, q);
    ASSERT_EQ(b.linkPoses().size(), X_WL.size());
    for (std::size_t l = 0; l < X_WL.size(); ++l)
      EXPECT_TRUE(b.linkPoses()[l].matrix() == fresh.linkPoses()[l].matrix())
          << "step " << i << " link " << model.links()[l].name;
    com = s.com_after.head<2>();
  }
}

TEST(UpperBodyBalancer, StepMovesTheComAlongTheLawAndRespectsLimits) {
  const RobotModel& model = hrp2().model;
  UpperBodyBalanceOptions o;
  o.posture_gain = 0;
  UpperBodyBalancer b(model, hrp2().profile.upper_body_joints, o);
  Eigen::VectorXd q = robot().q_stand;
  const Eigen::Isometry3d X_WB = robot().X_WB_stand;
  const Eigen::Vector3d c0 = b.centerOfMass(X_WB, q);
  const Eigen::Vector2d target = c0.head<2>() + Eigen::Vector2d(-0.004, 0.003);
  const double dt = 0.01;
  const UpperBodyStep s = b.step(X_WB, q, c0.head<2>(), target, dt, robot().q_stand);
  // The exact solution of dr/dt = k (r~ - r) over dt, and the first-order CoM after the step.
  const Eigen::Vector2d expected = target + (c0.head<2>() - target) * std::exp(-o.gain * dt);
  EXPECT_LT((s.com_desired - expected).norm(), 1e-15);
  EXPECT_LT((s.com_predicted - c0.head<2>()).norm(), 1e-12);
  EXPECT_LT((s.com_linear - s.com_desired).norm(), 2e-4) << "damped least squares";
  const Eigen::Vector3d c1 = b.centerOfMass(X_WB, q);
  EXPECT_LT((c1.head<2>() - s.com_linear).norm(), 5e-5) << "first order";
  EXPECT_LT((c1.head<2>() - target).norm(), (c0.head<2>() - target).norm());
  // A demand far beyond reach: the joints stop at their limits (less the margin) and speeds.
  Eigen::VectorXd q2 = robot().q_stand;
  for (int i = 0; i < 300; ++i)
    b.step(X_WB, q2, b.centerOfMass(X_WB, q2).head<2>(), Eigen::Vector2d(-1.0, 1.0), dt,
           robot().q_stand);
  for (std::size_t k = 0; k < b.qIndices().size(); ++k) {
    const int qi = b.qIndices()[k];
    const JointLimits& lim = model.joints()[static_cast<std::size_t>(model.jointOfQ(qi))].limits;
    EXPECT_GE(q2[qi], lim.lower + o.limit_margin - 1e-12);
    EXPECT_LE(q2[qi], lim.upper - o.limit_margin + 1e-12);
  }
  Eigen::VectorXd q3 = robot().q_stand;
  const Eigen::VectorXd before = q3;
  b.step(X_WB, q3, b.centerOfMass(X_WB, q3).head<2>(), Eigen::Vector2d(-1.0, 1.0), dt,
         robot().q_stand);
  for (std::size_t k = 0; k < b.qIndices().size(); ++k) {
    const int qi = b.qIndices()[k];
    const double v = model.joints()[static_cast<std::size_t>(model.jointOfQ(qi))].limits.velocity;
    if (v > 0) {
      EXPECT_LE(std::abs(q3[qi] - before[qi]), o.speed_fraction * v * dt + 1e-12);
    }
  }
  // Bad input.
  EXPECT_THROW(UpperBodyBalancer(model, {"NO_SUCH_JOINT"}), std::invalid_argument);
  EXPECT_THROW(UpperBodyBalancer(model, {}), std::invalid_argument);
  EXPECT_THROW(b.step(X_WB, q3, c0.head<2>(), target, 0.0, robot().q_stand), std::invalid_argument);
}

}  // namespace
}  // namespace clearstep
