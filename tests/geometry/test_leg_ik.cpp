// Leg inverse kinematics. Oracles: forward kinematics (the round trip FK(IK(X)) = X, with FK
// cross-checked against the model's whole-body forwardKinematics), the generating joint vector
// (the solution is unique on the knee-flexed branch inside the limits), closed-form HRP-2
// postures from ../shared/hrp2.md (zero posture, half-sitting waist height 0.648702 m), the
// numeric solver against the closed form (two independent methods) and metamorphic rewrites of
// the same kinematics (extra fixed joints, rotated frames, negated axes).
#include <clearstep/geometry/kinematics.h>
#include <clearstep/geometry/leg_ik.h>
#include <clearstep/geometry/profile.h>
#include <clearstep/geometry/robot_loader.h>

#include "hrp2_leg_fixture.h"
#include "test_support.h"

#include <gtest/gtest.h>

#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace clearstep {
namespace {

using test::degToRad;
using test::Hrp2LegOptions;
using test::makeHrp2Legs;

TEST(WrapAngle, EqualsRemainderByTwoPiBitForBit) {
  // The shortcut inside [-pi, pi] and the library call outside give what std::remainder gives,
  // to the bit (the sign of a zero included), at the edges and on random angles.
  const double pi = 3.14159265358979323846;
  std::vector<double> angles{0.0,
                             -0.0,
                             pi,
                             -pi,
                             std::nextafter(pi, 4.0),
                             std::nextafter(-pi, -4.0),
                             std::nextafter(pi, 0.0),
                             3 * pi,
                             -3 * pi,
                             1e300,
                             -1e-300,
                             std::numeric_limits<double>::infinity()};
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-20, 20);
  for (int i = 0; i < 2000; ++i) angles.push_back(u(rng));
  for (double a : angles) {
    const double want = std::remainder(a, 2 * pi), got = wrapAngle(a);
    if (std::isnan(want)) {
      EXPECT_TRUE(std::isnan(got)) << a;
      continue;
    }
    EXPECT_EQ(std::signbit(got), std::signbit(want)) << a;
    EXPECT_EQ(got, want) << a;
  }
  EXPECT_TRUE(std::isnan(wrapAngle(std::numeric_limits<double>::quiet_NaN())));
}

struct PoseError {
  double position = 0, orientation = 0;
};

PoseError poseError(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  PoseError e;
  e.position = (a.translation() - b.translation()).norm();
  e.orientation = Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
  return e;
}

double maxAbsDiff(const std::vector<double>& a, const std::vector<double>& b) {
  double m = 0;
  for (std::size_t k = 0; k < a.size(); ++k) m = std::max(m, std::abs(a[k] - b[k]));
  return m;
}

/** Uniform joint vector inside the limits with the knee (chain index 3) flexed >= min_knee. */
std::vector<double> randomLegQ(const RobotModel& model, const LegChain& chain, std::mt19937_64& rng,
                               double min_knee = degToRad(5)) {
  std::vector<double> q;
  for (std::size_t k = 0; k < chain.joints.size(); ++k) {
    const JointLimits& lim = model.joints()[static_cast<std::size_t>(chain.joints[k])].limits;
    double lo = lim.has_position_limits ? lim.lower : -3.0;
    const double hi = lim.has_position_limits ? lim.upper : 3.0;
    if (k == 3) lo = std::max(lo, min_knee);
    q.push_back(std::uniform_real_distribution<double>(lo, hi)(rng));
  }
  return q;
}

/** The model configuration with the chain's joints set to q (others zero). */
Eigen::VectorXd fullQ(const RobotModel& model, const LegChain& chain,
                      const std::vector<double>& q) {
  Eigen::VectorXd full = model.zeroConfiguration();
  for (std::size_t k = 0; k < q.size(); ++k) full[chain.q[k]] = q[k];
  return full;
}

/** Whether the hip is above the ankle in the ankle-pitch link frame (relative to its zero
 *  posture): the closed form's preferred ankle-roll branch. From whole-body forward kinematics;
 *  H is the hip pitch joint origin, A the ankle roll joint origin (any points of those axes). */
bool hipAboveAnkle(const RobotModel& model, const LegChain& chain, const std::vector<double>& q) {
  const auto X = forwardKinematics(model, Eigen::Isometry3d::Identity(), fullQ(model, chain, q));
  const auto X0 =
      forwardKinematics(model, Eigen::Isometry3d::Identity(), model.zeroConfiguration());
  const Joint& roll = model.joints()[static_cast<std::size_t>(chain.joints[5])];
  const Joint& pitch = model.joints()[static_cast<std::size_t>(chain.joints[2])];
  const auto l4 = static_cast<std::size_t>(roll.parent_link);
  const Eigen::Matrix3d R_rel = X[l4].linear() * X0[l4].linear().transpose();
  const Eigen::Vector3d H = X[static_cast<std::size_t>(pitch.child_link)].translation();
  const Eigen::Vector3d A = X[static_cast<std::size_t>(roll.child_link)].translation();
  return (R_rel.transpose() * (A - H)).z() < 0;
}

/** Smallest singular value of the chain's 6 x 6 foot Jacobian at q (whole-body frameJacobian,
 *  independent of the solver's own Jacobian). */
double minSingularValue(const RobotModel& model, const LegChain& chain,
                        const std::vector<double>& q) {
  const Eigen::MatrixXd J =
      frameJacobian(model, Eigen::Isometry3d::Identity(), fullQ(model, chain, q), chain.foot_link);
  Eigen::MatrixXd Jc(6, static_cast<Eigen::Index>(q.size()));
  for (std::size_t k = 0; k < q.size(); ++k)
    Jc.col(static_cast<Eigen::Index>(k)) = J.col(6 + chain.q[k]);
  return Eigen::JacobiSVD<Eigen::MatrixXd>(Jc).singularValues().minCoeff();
}

/** Poses whose Jacobian is this well conditioned are far from the ankle-roll branch merge and
 *  the knee singularity: the numeric solver from a nearby start must find the generating q. */
constexpr double kWellConditioned = 0.02;

struct RoundTripStats {
  int cases = 0;
  double max_position = 0, max_orientation = 0, max_joint = 0;
  int max_iterations = 0;
  int other_branch_cases = 0;     ///< generated on the hip-below ankle-roll branch
  int other_branch_returned = 0;  ///< of those, returned on the hip-above branch (in limits)
};

/** IK round trip over n random reachable poses. Where the generating q is on the closed form's
 *  preferred branch (knee flexed, hip above the ankle in the ankle-pitch frame) the closed form
 *  must return it; otherwise it may return the other solution, which must then be within
 *  limits and on the preferred branch. */
RoundTripStats analyticRoundTrip(const RobotModel& model, const LegChain& chain, int n,
                                 std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  RoundTripStats s;
  for (int i = 0; i < n; ++i) {
    const std::vector<double> q = randomLegQ(model, chain, rng);
    const Eigen::Isometry3d X = legForwardKinematics(model, chain, q);
    const LegIkResult r = solveLegAnalytic(model, chain, X);
    EXPECT_TRUE(r.reachable) << r.message;
    EXPECT_TRUE(r.within_limits) << r.message;
    EXPECT_TRUE(r.ok());
    EXPECT_TRUE(r.message.empty()) << r.message;
    EXPECT_EQ(r.iterations, 0);
    if (!r.reachable) return s;
    const PoseError e = poseError(X, legForwardKinematics(model, chain, r.q));
    s.max_position = std::max(s.max_position, e.position);
    s.max_orientation = std::max(s.max_orientation, e.orientation);
    if (hipAboveAnkle(model, chain, q)) {
      s.max_joint = std::max(s.max_joint, maxAbsDiff(r.q, q));
    } else {
      ++s.other_branch_cases;
      if (maxAbsDiff(r.q, q) > 1e-9) {
        ++s.other_branch_returned;
        EXPECT_TRUE(hipAboveAnkle(model, chain, r.q));
      }
    }
    EXPECT_NEAR(r.position_error, e.position, 1e-15);
    for (double x : r.limit_excess) EXPECT_EQ(x, 0.0);
    ++s.cases;
  }
  return s;
}

// ---------------------------------------------------------------------------------------------
TEST(LegFixture, ForwardKinematicsMatchesClosedFormAndWholeBodyFk) {
  const auto legs = makeHrp2Legs();
  const RobotModel& model = legs.model;
  const LegChain right = makeLegChain(model, legs.profile, legs.profile.right_leg);
  const LegChain left = makeLegChain(model, legs.profile, legs.profile.left_leg);
  // Zero posture: sole at (0, -+0.095, -0.705), flat.
  const Eigen::Isometry3d X0 = legForwardKinematics(model, right, std::vector<double>(6, 0.0));
  EXPECT_LT((X0.translation() - Eigen::Vector3d(0, -0.095, -0.705)).norm(), 1e-15);
  EXPECT_LT((X0.linear() - Eigen::Matrix3d::Identity()).norm(), 1e-15);
  const Eigen::Isometry3d X0l = legForwardKinematics(model, left, std::vector<double>(6, 0.0));
  EXPECT_LT((X0l.translation() - Eigen::Vector3d(0, 0.095, -0.705)).norm(), 1e-15);
  // Half-sitting (0, 0, -26, 50, -24, 0) deg: sole flat, 0.648702 m below the hip (stated [SOT]),
  // x = 0.3 sin 26 - 0.3 sin 24 (thigh forward, shank back).
  const std::vector<double> hs{0, 0, degToRad(-26), degToRad(50), degToRad(-24), 0};
  const Eigen::Isometry3d Xh = legForwardKinematics(model, right, hs);
  EXPECT_NEAR(Xh.translation().z(), -0.648702, 1e-6);
  EXPECT_NEAR(Xh.translation().x(), 0.3 * std::sin(degToRad(26)) - 0.3 * std::sin(degToRad(24)),
              1e-15);
  EXPECT_NEAR(Xh.translation().y(), -0.095, 1e-15);
  EXPECT_LT((Xh.linear() - Eigen::Matrix3d::Identity()).norm(), 1e-15);
  // Independent implementation: the model's whole-body forward kinematics.
  std::mt19937_64 rng(1);
  double worst = 0;
  for (int i = 0; i < 200; ++i) {
    for (const LegChain* chain : {&right, &left}) {
      const std::vector<double> q = randomLegQ(model, *chain, rng);
      const auto X_WL =
          forwardKinematics(model, Eigen::Isometry3d::Identity(), fullQ(model, *chain, q));
      const PoseError e = poseError(legForwardKinematics(model, *chain, q),
                                    X_WL[static_cast<std::size_t>(chain->foot_link)]);
      worst = std::max({worst, e.position, e.orientation});
    }
  }
  EXPECT_LT(worst, 1e-14);
}

TEST(LegFixture, RewrittenModelsHaveTheSameKinematics) {
  const auto plain = makeHrp2Legs();
  Hrp2LegOptions mount_opt;
  mount_opt.thigh_mount = true;
  Hrp2LegOptions alt_opt;
  alt_opt.alternative_frames = true;
  alt_opt.thigh_mount = true;
  const auto mount = makeHrp2Legs(mount_opt);
  const auto alt = makeHrp2Legs(alt_opt);
  const LegChain c0 = makeLegChain(plain.model, plain.profile, plain.profile.right_leg);
  const LegChain c1 = makeLegChain(mount.model, mount.profile, mount.profile.right_leg);
  const LegChain c2 = makeLegChain(alt.model, alt.profile, alt.profile.right_leg);
  std::mt19937_64 rng(2);
  double worst = 0;
  for (int i = 0; i < 500; ++i) {
    const std::vector<double> q = randomLegQ(plain.model, c0, rng);
    std::vector<double> q_alt = q;
    q_alt[0] = -q[0];
    q_alt[5] = -q[5];
    const Eigen::Isometry3d X = legForwardKinematics(plain.model, c0, q);
    const PoseError e1 = poseError(X, legForwardKinematics(mount.model, c1, q));
    const PoseError e2 = poseError(X, legForwardKinematics(alt.model, c2, q_alt));
    worst = std::max({worst, e1.position, e1.orientation, e2.position, e2.orientation});
  }
  EXPECT_LT(worst, 1e-14);
}

// ---------------------------------------------------------------------------------------------
TEST(MakeLegChain, Hrp2StructureIsAnalyticInEveryWriting) {
  for (int variant = 0; variant < 4; ++variant) {
    Hrp2LegOptions o;
    o.sole_links = variant != 1;
    o.thigh_mount = variant >= 2;
    o.alternative_frames = variant == 3;
    const auto legs = makeHrp2Legs(o);
    for (const LegProfile* leg : {&legs.profile.right_leg, &legs.profile.left_leg}) {
      const LegChain c = makeLegChain(legs.model, legs.profile, *leg);
      EXPECT_TRUE(c.analytic) << "variant " << variant << ": " << c.analytic_reason;
      EXPECT_TRUE(c.analytic_reason.empty());
      EXPECT_EQ(c.name, leg->name);
      EXPECT_EQ(c.base_link, legs.model.linkIndex("WAIST"));
      EXPECT_EQ(c.foot_link, legs.model.linkIndex(leg->foot_link));
      ASSERT_EQ(c.joints.size(), 6u);
      ASSERT_EQ(c.q.size(), 6u);
      for (std::size_t k = 0; k < 6; ++k) {
        EXPECT_EQ(legs.model.joints()[static_cast<std::size_t>(c.joints[k])].name, leg->joints[k]);
        EXPECT_EQ(c.q[k], legs.model.qIndex(leg->joints[k]));
      }
    }
  }
}

TEST(MakeLegChain, RejectsJointsThatAreNotTheSerialChain) {
  const auto legs = makeHrp2Legs();
  auto expectReject = [&](LegProfile leg, const std::string& fragment,
                          const std::string& waist = "WAIST") {
    RobotProfile p = legs.profile;
    p.waist_link = waist;
    try {
      makeLegChain(legs.model, p, leg);
      ADD_FAILURE() << "accepted: " << fragment;
    } catch (const std::invalid_argument& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.rfind("makeLegChain(): leg '", 0), 0u) << msg;
      EXPECT_NE(msg.find(fragment), std::string::npos) << msg;
    }
  };
  const LegProfile right = legs.profile.right_leg;
  LegProfile swapped = right;
  std::swap(swapped.joints[1], swapped.joints[2]);
  expectReject(swapped, "not the serial chain");
  LegProfile other = right;
  other.joints[3] = "LLEG_JOINT3";
  expectReject(other, "LLEG_JOINT3");
  LegProfile missing = right;
  missing.joints.pop_back();
  expectReject(missing, "not the serial chain");
  LegProfile unknown = right;
  unknown.joints[0] = "NO_SUCH_JOINT";
  expectReject(unknown, "NO_SUCH_JOINT");
  LegProfile fixed = right;
  fixed.joints.push_back("RLEG_SOLE_FIXED");
  expectReject(fixed, "is fixed");
  LegProfile no_foot = right;
  no_foot.foot_link = "NO_SUCH_LINK";
  expectReject(no_foot, "NO_SUCH_LINK");
  LegProfile other_foot = right;
  other_foot.foot_link = "LLEG_SOLE";
  expectReject(other_foot, "not the serial chain");
  expectReject(right, "not below waist link", "LLEG_LINK0");
  expectReject(right, "NO_WAIST", "NO_WAIST");
}

// ---------------------------------------------------------------------------------------------
TEST(SolveLegAnalytic, RoundTripOnRandomReachablePosesEveryWriting) {
  RoundTripStats total;
  int cases = 0;
  for (int variant = 0; variant < 4; ++variant) {
    Hrp2LegOptions o;
    o.sole_links = variant != 1;
    o.thigh_mount = variant >= 2;
    o.alternative_frames = variant == 3;
    const auto legs = makeHrp2Legs(o);
    for (const LegProfile* leg : {&legs.profile.right_leg, &legs.profile.left_leg}) {
      const LegChain c = makeLegChain(legs.model, legs.profile, *leg);
      ASSERT_TRUE(c.analytic) << c.analytic_reason;
      const int n = variant == 0 ? 5000 : 1000;
      const RoundTripStats s =
          analyticRoundTrip(legs.model, c, n, 100 + static_cast<std::uint64_t>(variant));
      EXPECT_EQ(s.cases, n);
      cases += s.cases;
      total.max_position = std::max(total.max_position, s.max_position);
      total.max_orientation = std::max(total.max_orientation, s.max_orientation);
      total.max_joint = std::max(total.max_joint, s.max_joint);
      total.other_branch_cases += s.other_branch_cases;
      total.other_branch_returned += s.other_branch_returned;
    }
  }
  EXPECT_LT(total.max_position, 1e-9);
  EXPECT_LT(total.max_orientation, 1e-9);
  EXPECT_LT(total.max_joint, 1e-9);
  RecordProperty("max_position_error_m", std::to_string(total.max_position));
  RecordProperty("max_orientation_error_rad", std::to_string(total.max_orientation));
  RecordProperty("max_joint_error_rad", std::to_string(total.max_joint));
  std::printf(
      "closed-form IK round trip, %d poses (HRP-2 legs, 4 writings): max position error "
      "%.3g m, max orientation error %.3g rad, max joint difference %.3g rad on the "
      "preferred branch; %d poses generated hip-below-ankle, %d of them solved on the "
      "other (hip-above, within limits) branch\n",
      cases, total.max_position, total.max_orientation, total.max_joint, total.other_branch_cases,
      total.other_branch_returned);
}

TEST(SolveLegAnalytic, HalfSittingSolePoseGivesTheHalfSittingJoints) {
  const auto legs = makeHrp2Legs();
  const LegChain c = makeLegChain(legs.model, legs.profile, legs.profile.right_leg);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() =
      Eigen::Vector3d(0.3 * std::sin(degToRad(26)) - 0.3 * std::sin(degToRad(24)), -0.095,
                      -(0.3 * std::cos(degToRad(26)) + 0.3 * std::cos(degToRad(24)) + 0.105));
  const LegIkResult r = solveLegAnalytic(legs.model, c, X);
  ASSERT_TRUE(r.ok()) << r.message;
  const std::vector<double> expected{0, 0, degToRad(-26), degToRad(50), degToRad(-24), 0};
  EXPECT_LT(maxAbsDiff(r.q, expected), 1e-12);
  // Fully stretched (singular, knee 0) is reachable and exact; one nanometre further is not.
  X.translation() = Eigen::Vector3d(0, -0.095, -0.705);
  const LegIkResult straight = solveLegAnalytic(legs.model, c, X);
  ASSERT_TRUE(straight.reachable) << straight.message;
  EXPECT_LT(maxAbsDiff(straight.q, std::vector<double>(6, 0.0)), 1e-7);
  EXPECT_LT(straight.position_error, 1e-12);
  X.translation().z() -= 1e-9;
  EXPECT_FALSE(solveLegAnalytic(legs.model, c, X).reachable);
}

TEST(SolveLegAnalytic, BeyondFullLegLengthIsUnreachableNeverClamped) {
  const auto legs = makeHrp2Legs();
  const LegChain c = makeLegChain(legs.model, legs.profile, legs.profile.right_leg);
  // |H - A|^2 = L^2 + d^2 with L <= 0.6 m (thigh + shank) and d = 0.035 m: any ankle farther
  // than sqrt(0.6^2 + 0.035^2) from the hip centre H = (0, -0.06, 0) cannot be reached.
  const Eigen::Vector3d H(0, -0.060, 0);
  const double reach = std::hypot(0.6, 0.035);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> extra(1e-6, 0.3);
  int checked = 0;
  for (int i = 0; i < 2000; ++i) {
    Eigen::Vector3d dir(g(rng), g(rng), -std::abs(g(rng)));
    dir.normalize();
    const Eigen::Quaterniond rot = Eigen::Quaterniond::UnitRandom();
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = rot.toRotationMatrix();
    const Eigen::Vector3d p_A = H + (reach + extra(rng)) * dir;
    X.translation() = p_A + X.linear() * Eigen::Vector3d(0, 0, -0.105);  // sole below the ankle
    const LegIkResult r = solveLegAnalytic(legs.model, c, X);
    ASSERT_FALSE(r.reachable) << "ankle at " << (p_A - H).norm() << " m from the hip";
    EXPECT_FALSE(r.ok());
    EXPECT_FALSE(r.message.empty());
    EXPECT_NE(r.message.find("unreachable"), std::string::npos) << r.message;
    ++checked;
  }
  EXPECT_EQ(checked, 2000);
  // Straight below, 0.1 m too far: the message gives the distances.
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0, -0.095, -0.805);
  const LegIkResult r = solveLegAnalytic(legs.model, c, X);
  EXPECT_FALSE(r.reachable);
  EXPECT_NE(r.message.find("exceeds the full leg length 0.6 m by 0.1"), std::string::npos)
      << r.message;
  // The numeric solver does not converge there either, from a flexed start.
  const LegIkResult n = solveLegNumeric(legs.model, c, X, {0, 0, -0.3, 0.6, -0.3, 0});
  EXPECT_FALSE(n.reachable);
  EXPECT_FALSE(n.message.empty());
  // The hip closer to the ankle roll axis than the lateral offset 0.035 m: unreachable.
  X.translation() = Eigen::Vector3d(0, -0.070, -0.105);  // ankle 0.01 m beside the hip
  const LegIkResult lateral = solveLegAnalytic(legs.model, c, X);
  EXPECT_FALSE(lateral.reachable);
  EXPECT_NE(lateral.message.find("lateral leg offset |d| = 0.035"), std::string::npos)
      << lateral.message;
}

TEST(SolveLegAnalytic, TargetBeyondAJointLimitReportsThatJointAndAmount) {
  const auto legs = makeHrp2Legs();
  std::mt19937_64 rng(4);
  int checked = 0;
  for (const LegProfile* leg : {&legs.profile.right_leg, &legs.profile.left_leg}) {
    const LegChain c = makeLegChain(legs.model, legs.profile, *leg);
    for (std::size_t k = 0; k < 6; ++k) {
      const JointLimits& lim = legs.model.joints()[static_cast<std::size_t>(c.joints[k])].limits;
      for (int side = 0; side < 2; ++side) {
        if (k == 3 && side == 0) continue;  // below the knee's lower limit is the other branch
        for (double excess : {1e-6, 0.01, 0.05}) {
          std::vector<double> q = randomLegQ(legs.model, c, rng, degToRad(20));
          q[k] = side == 0 ? lim.lower - excess : lim.upper + excess;
          const LegIkResult r =
              solveLegAnalytic(legs.model, c, legForwardKinematics(legs.model, c, q));
          ASSERT_TRUE(r.reachable) << r.message;
          EXPECT_FALSE(r.within_limits);
          EXPECT_FALSE(r.ok());
          EXPECT_LT(maxAbsDiff(r.q, q), 1e-9);
          for (std::size_t m = 0; m < 6; ++m) {
            EXPECT_NEAR(r.limit_excess[m], m == k ? excess : 0.0, 1e-9)
                << leg->joints[k] << " side " << side << " joint " << m;
          }
          EXPECT_NE(r.message.find("'" + leg->joints[k] + "'"), std::string::npos) << r.message;
          EXPECT_NE(r.message.find(side == 0 ? "below" : "above"), std::string::npos) << r.message;
          ++checked;
        }
      }
    }
  }
  EXPECT_EQ(checked, 2 * 11 * 3);
}

TEST(SolveLegAnalytic, RejectsBadInput) {
  const auto legs = makeHrp2Legs();
  const LegChain c = makeLegChain(legs.model, legs.profile, legs.profile.right_leg);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0, -0.095, -0.6);
  Eigen::Isometry3d bad = X;
  bad.translation().x() = std::nan("");
  EXPECT_THROW(solveLegAnalytic(legs.model, c, bad), std::invalid_argument);
  Eigen::Isometry3d skew = X;
  skew.linear()(0, 1) = 0.1;
  EXPECT_THROW(solveLegAnalytic(legs.model, c, skew), std::invalid_argument);
  EXPECT_THROW(solveLegNumeric(legs.model, c, X, {0, 0, 0}), std::invalid_argument);
  EXPECT_THROW(legForwardKinematics(legs.model, c, {0, 0}), std::invalid_argument);
  // A chain of another model.
  Hrp2LegOptions o;
  o.sole_links = false;
  const auto other = makeHrp2Legs(o);
  const LegChain foreign = makeLegChain(other.model, other.profile, other.profile.left_leg);
  EXPECT_THROW(solveLegAnalytic(legs.model, foreign, X), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
TEST(SolveLegNumeric, ConvergesFromNearbyStartAndAgreesWithClosedForm) {
  const auto legs = makeHrp2Legs();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> perturb(-0.1, 0.1);
  RoundTripStats s;
  double max_vs_analytic = 0, max_vs_generating = 0;
  int compared = 0, ill_conditioned = 0, ill_other_solution = 0;
  for (const LegProfile* leg : {&legs.profile.right_leg, &legs.profile.left_leg}) {
    const LegChain c = makeLegChain(legs.model, legs.profile, *leg);
    for (int i = 0; i < 2500; ++i) {
      const std::vector<double> q = randomLegQ(legs.model, c, rng);
      const Eigen::Isometry3d X = legForwardKinematics(legs.model, c, q);
      std::vector<double> q0 = q;
      for (double& x : q0) x += perturb(rng);
      const LegIkResult r = solveLegNumeric(legs.model, c, X, q0);
      // Converges on every pose, ill-conditioned ones included.
      ASSERT_TRUE(r.reachable) << r.message;
      EXPECT_GT(r.iterations, 0);
      const PoseError e = poseError(X, legForwardKinematics(legs.model, c, r.q));
      ASSERT_LT(e.position, 1e-9);
      ASSERT_LT(e.orientation, 1e-9);
      EXPECT_EQ(r.position_error, e.position);
      s.max_position = std::max(s.max_position, e.position);
      s.max_orientation = std::max(s.max_orientation, e.orientation);
      s.max_iterations = std::max(s.max_iterations, r.iterations);
      ++s.cases;
      if (minSingularValue(legs.model, c, q) < kWellConditioned) {
        // Near the ankle-roll branch merge another solution may lie within 0.1 rad of q0.
        ++ill_conditioned;
        ill_other_solution += maxAbsDiff(r.q, q) > 1e-8;
        continue;
      }
      EXPECT_TRUE(r.within_limits) << r.message;
      max_vs_generating = std::max(max_vs_generating, maxAbsDiff(r.q, q));
      if (hipAboveAnkle(legs.model, c, q)) {
        const LegIkResult a = solveLegAnalytic(legs.model, c, X);
        max_vs_analytic = std::max(max_vs_analytic, maxAbsDiff(r.q, a.q));
        ++compared;
      }
    }
  }
  EXPECT_LT(max_vs_generating, 1e-8);
  EXPECT_LT(max_vs_analytic, 1e-8);
  EXPECT_GT(compared, 4000);
  std::printf(
      "numeric IK, %d poses from starts within 0.1 rad: all converged, max position "
      "error %.3g m, max orientation error %.3g rad, max %d iterations; on %d "
      "well-conditioned preferred-branch poses max |q_numeric - q_closed_form| = %.3g rad; "
      "%d ill-conditioned poses (sigma_min < %.2g), %d of them solved on another "
      "solution\n",
      s.cases, s.max_position, s.max_orientation, s.max_iterations, compared, max_vs_analytic,
      ill_conditioned, kWellConditioned, ill_other_solution);
}

TEST(SolveLegNumeric, RotatedHipAxisIsNotAnalyticAndTheNumericSolverSolvesIt) {
  Hrp2LegOptions o;
  o.hip_yaw_tilt = 0.2;
  const auto legs = makeHrp2Legs(o);
  const LegChain c = makeLegChain(legs.model, legs.profile, legs.profile.right_leg);
  EXPECT_FALSE(c.analytic);
  EXPECT_NE(c.analytic_reason.find("hip yaw joint 'RLEG_JOINT0'"), std::string::npos)
      << c.analytic_reason;
  EXPECT_THROW(solveLegAnalytic(legs.model, c, Eigen::Isometry3d::Identity()),
               std::invalid_argument);
  std::mt19937_64 rng(6);
  std::uniform_real_distribution<double> perturb(-0.1, 0.1);
  double worst = 0, worst_q = 0;
  int well_conditioned = 0;
  for (int i = 0; i < 1000; ++i) {
    const std::vector<double> q = randomLegQ(legs.model, c, rng);
    const Eigen::Isometry3d X = legForwardKinematics(legs.model, c, q);
    std::vector<double> q0 = q;
    for (double& x : q0) x += perturb(rng);
    const LegIkResult r = solveLeg(legs.model, c, X, q0);  // falls back to the numeric solver
    ASSERT_TRUE(r.reachable) << r.message;
    EXPECT_GT(r.iterations, 0);
    const PoseError e = poseError(X, legForwardKinematics(legs.model, c, r.q));
    worst = std::max({worst, e.position, e.orientation});
    if (minSingularValue(legs.model, c, q) >= kWellConditioned) {
      worst_q = std::max(worst_q, maxAbsDiff(r.q, q));  // locally unique: the generating q
      ++well_conditioned;
    }
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_LT(worst_q, 1e-8);
  EXPECT_GT(well_conditioned, 900);
  std::printf(
      "tilted hip yaw (not analytic), 1000 poses: max pose error %.3g, max joint "
      "difference %.3g rad on %d well-conditioned poses\n",
      worst, worst_q, well_conditioned);
}

// ---------------------------------------------------------------------------------------------
TEST(LegIkModels, BundledHrp2UrdfLegsAreAnalyticAndRoundTrip) {
  if (!std::filesystem::exists(test::hrp2Urdf()) || !std::filesystem::exists(test::hrp2Profile())) {
    GTEST_SKIP() << "SKIPPED: bundled HRP-2 model not found (" << test::hrp2Urdf() << ", "
                 << test::hrp2Profile() << ")";
  }
  RobotLoadOptions opt;
  opt.load_visual = false;
  const RobotModel model = loadRobot(test::hrp2Urdf(), opt);
  const RobotProfile profile = loadProfile(test::hrp2Profile(), model);
  for (const LegProfile* leg : {&profile.right_leg, &profile.left_leg}) {
    const LegChain c = makeLegChain(model, profile, *leg);
    ASSERT_TRUE(c.analytic) << leg->name << ": " << c.analytic_reason;
    const RoundTripStats s = analyticRoundTrip(model, c, 2000, 7);
    EXPECT_EQ(s.cases, 2000);
    EXPECT_LT(s.max_position, 1e-9);
    EXPECT_LT(s.max_orientation, 1e-9);
    EXPECT_LT(s.max_joint, 1e-9);
    std::printf("bundled HRP-2 %s leg: closed form, max errors %.3g m, %.3g rad, joints %.3g rad\n",
                leg->name.c_str(), s.max_position, s.max_orientation, s.max_joint);
  }
}

TEST(LegIkModels, Hrp4cLegsFromTheThirdPartyUrdf) {
  CLEARSTEP_REQUIRE_SHARED_MODELS();
  RobotLoadOptions opt;
  opt.packages["hrp4c_description"] = test::hrp4cDir();
  opt.load_visual = false;
  const RobotModel model = loadRobot(test::hrp4cDir() + "/urdf/HRP4Cmain.urdf", opt);
  RobotProfile profile;
  profile.robot_name = model.name();
  profile.waist_link = model.links()[static_cast<std::size_t>(model.rootLink())].name;
  for (const char* side : {"R", "L"}) {
    LegProfile leg;
    leg.name = side;
    for (const char* j : {"_HIP_Y", "_HIP_R", "_HIP_P", "_KNEE_P", "_ANKLE_P", "_ANKLE_R"})
      leg.joints.push_back(std::string(side) + j);
    leg.foot_link = std::string(side) + "_ANKLE_R_LINK";
    const LegChain c = makeLegChain(model, profile, leg);
    std::printf("HRP-4C %s leg (waist '%s', foot '%s'): analytic = %s%s%s\n", side,
                profile.waist_link.c_str(), leg.foot_link.c_str(), c.analytic ? "yes" : "no",
                c.analytic ? "" : ": ", c.analytic_reason.c_str());
    // Its URDF has HRP-2's structure with other offsets (knee 0.01905 m inward, shank 0.341 m).
    EXPECT_TRUE(c.analytic) << c.analytic_reason;
    std::mt19937_64 rng(8);
    std::uniform_real_distribution<double> perturb(-0.05, 0.05);
    double worst = 0, worst_q = 0, worst_numeric = 0;
    for (int i = 0; i < 1000; ++i) {
      const std::vector<double> q = randomLegQ(model, c, rng);
      const Eigen::Isometry3d X = legForwardKinematics(model, c, q);
      std::vector<double> q0 = q;
      for (double& x : q0) x += perturb(rng);
      const LegIkResult r = solveLeg(model, c, X, q0);
      ASSERT_TRUE(r.reachable) << r.message;
      const PoseError e = poseError(X, legForwardKinematics(model, c, r.q));
      worst = std::max({worst, e.position, e.orientation});
      const LegIkResult n = solveLegNumeric(model, c, X, q0);
      ASSERT_TRUE(n.reachable) << n.message;
      if (hipAboveAnkle(model, c, q)) worst_q = std::max(worst_q, maxAbsDiff(r.q, q));
      if (minSingularValue(model, c, q) >= kWellConditioned)
        worst_numeric = std::max(worst_numeric, maxAbsDiff(n.q, q));
    }
    EXPECT_LT(worst, 1e-9);
    EXPECT_LT(worst_q, 1e-8);
    EXPECT_LT(worst_numeric, 1e-8);
    std::printf(
        "HRP-4C %s leg, 1000 poses: max pose error %.3g, max joint difference %.3g rad "
        "(preferred branch), numeric vs generating q %.3g rad (well conditioned)\n",
        side, worst, worst_q, worst_numeric);
  }
}

}  // namespace
}  // namespace clearstep
