// Forward kinematics, CoM and Jacobians: closed forms, finite differences, and the bundled HRP-2.
#include <clearstep/geometry/kinematics.h>
#include <clearstep/geometry/model_summary.h>
#include <clearstep/geometry/profile.h>
#include <clearstep/geometry/robot_loader.h>

#include "test_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

namespace clearstep {
namespace {

Link massLink(const std::string& name, double mass, const Eigen::Vector3d& com) {
  Link l;
  l.name = name;
  l.inertial.mass = mass;
  l.inertial.p_LCm = com;
  return l;
}

Joint joint(const std::string& name, JointType type, int parent, int child,
            const Eigen::Vector3d& xyz, const Eigen::Vector3d& axis) {
  Joint j;
  j.name = name;
  j.type = type;
  j.parent_link = parent;
  j.child_link = child;
  j.X_PJ.translation() = xyz;
  j.axis_J = axis;
  j.limits.has_position_limits = type == JointType::Revolute || type == JointType::Prismatic;
  j.limits.lower = -3;
  j.limits.upper = 3;
  return j;
}

// Base, a planar 2-link arm about y (lengths 0.5 and 0.3, masses at the link tips), a fixed
// tool link and a prismatic slider along x on the base; listed out of order on purpose.
RobotModel testArm() {
  std::vector<Link> links{massLink("tool", 0.5, {0, 0, 0}), massLink("base", 2.0, {0.1, 0, 0}),
                          massLink("upper", 1.0, {0, 0, -0.5}), massLink("fore", 1.5, {0, 0, -0.3}),
                          massLink("slider", 0.7, {0, 0.2, 0})};
  std::vector<Joint> joints{
      joint("fix", JointType::Fixed, 3, 0, {0, 0, -0.3}, Eigen::Vector3d::UnitX()),
      joint("elbow", JointType::Revolute, 2, 3, {0, 0, -0.5}, Eigen::Vector3d::UnitY()),
      joint("shoulder", JointType::Revolute, 1, 2, {0, 0, 0}, Eigen::Vector3d::UnitY()),
      joint("slide", JointType::Prismatic, 1, 4, {0, 0, 0.1}, Eigen::Vector3d::UnitX())};
  return RobotModel("arm", std::move(links), std::move(joints));
}

TEST(RobotModel, TopologicalOrderAndIndices) {
  const RobotModel m = testArm();
  EXPECT_EQ(m.nq(), 3);
  EXPECT_EQ(m.links()[static_cast<std::size_t>(m.rootLink())].name, "base");
  // Every joint comes after the joint of its parent link.
  for (std::size_t k = 0; k < m.joints().size(); ++k) {
    const int pj = m.links()[static_cast<std::size_t>(m.joints()[k].parent_link)].parent_joint;
    EXPECT_LT(pj, static_cast<int>(k));
  }
  EXPECT_TRUE(m.isAncestor(m.linkIndex("upper"), m.linkIndex("tool")));
  EXPECT_FALSE(m.isAncestor(m.linkIndex("slider"), m.linkIndex("tool")));
  EXPECT_THROW(m.linkIndex("nope"), std::out_of_range);
  EXPECT_THROW(m.qIndex("fix"), std::out_of_range);
  EXPECT_NEAR(m.totalMass(), 5.7, 1e-12);
}

TEST(RobotModel, MarksJointsAboutAUnitAxisWithoutJointRotation) {
  // aligned_axis (what forward kinematics' short path relies on) is derived by the model,
  // whatever the joint said: -1 for a tilted axis, a rotated joint frame, or an axis off e_k
  // by one ulp.
  std::vector<Link> links;
  for (const char* n : {"base", "a", "b", "c", "d", "e"})
    links.push_back(massLink(n, 1.0, {0, 0, 0}));
  Joint tilted =
      joint("tilted", JointType::Revolute, 1, 3, {0, 0, 0}, Eigen::Vector3d(0, 0.6, 0.8));
  Joint rotated = joint("rotated", JointType::Revolute, 1, 4, {0, 0, 0}, -Eigen::Vector3d::UnitZ());
  rotated.X_PJ.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()).matrix();
  Joint ulp = joint("ulp", JointType::Revolute, 1, 5, {0, 0, 0},
                    Eigen::Vector3d(0, 1, std::nextafter(0.0, 1.0)));
  ulp.aligned_axis = 1;  // overwritten
  std::vector<Joint> joints{
      joint("x", JointType::Revolute, 0, 1, {0, 0, 0.1}, Eigen::Vector3d::UnitX()),
      joint("minus_y", JointType::Revolute, 1, 2, {0.2, 0, 0}, -Eigen::Vector3d::UnitY()), tilted,
      rotated, ulp};
  const RobotModel m("marks", std::move(links), std::move(joints));
  auto mark = [&](const char* name) {
    return m.joints()[static_cast<std::size_t>(m.jointIndex(name))].aligned_axis;
  };
  EXPECT_EQ(mark("x"), 0);
  EXPECT_EQ(mark("minus_y"), 1);
  EXPECT_EQ(mark("tilted"), -1);
  EXPECT_EQ(mark("rotated"), -1);
  EXPECT_EQ(mark("ulp"), -1);
}

TEST(RobotModel, RejectsBadTrees) {
  auto links = [] {
    return std::vector<Link>{massLink("a", 1, {0, 0, 0}), massLink("b", 1, {0, 0, 0})};
  };
  EXPECT_THROW(RobotModel("r", links(),
                          {joint("ab", JointType::Fixed, 0, 1, {0, 0, 0}, {1, 0, 0}),
                           joint("ba", JointType::Fixed, 1, 0, {0, 0, 0}, {1, 0, 0})}),
               std::invalid_argument);
  EXPECT_THROW(RobotModel("r", links(), {}), std::invalid_argument);  // two roots
  EXPECT_THROW(
      RobotModel("r", links(), {joint("j", JointType::Revolute, 0, 1, {0, 0, 0}, {0, 0, 2})}),
      std::invalid_argument);  // non-unit axis
  Joint nan = joint("j", JointType::Revolute, 0, 1, {0, NAN, 0}, {0, 0, 1});
  EXPECT_THROW(RobotModel("r", links(), {nan}), std::invalid_argument);
  auto neg = links();
  neg[1].inertial.mass = -1;
  EXPECT_THROW(RobotModel("r", neg, {joint("j", JointType::Fixed, 0, 1, {0, 0, 0}, {1, 0, 0})}),
               std::invalid_argument);
}

TEST(Kinematics, PlanarArmClosedForm) {
  const RobotModel m = testArm();
  Eigen::VectorXd q = m.zeroConfiguration();
  const double a = 0.4, b = -0.9, s = 0.25;
  q[m.qIndex("shoulder")] = a;
  q[m.qIndex("elbow")] = b;
  q[m.qIndex("slide")] = s;
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.translation() << 1, 2, 3;
  const auto X = forwardKinematics(m, X_WB, q);
  // Rotation about +y by angle t maps (0,0,-l) to (-l sin t, 0, -l cos t).
  const Eigen::Vector3d tool(1 - 0.5 * std::sin(a) - 0.3 * std::sin(a + b), 2,
                             3 - 0.5 * std::cos(a) - 0.3 * std::cos(a + b));
  EXPECT_LT((X[static_cast<std::size_t>(m.linkIndex("tool"))].translation() - tool).norm(), 1e-14);
  EXPECT_LT((X[static_cast<std::size_t>(m.linkIndex("slider"))].translation() -
             Eigen::Vector3d(1 + s, 2, 3.1))
                .norm(),
            1e-14);
  // CoM: weighted mean of the closed-form mass points.
  const Eigen::Vector3d elbow(1 - 0.5 * std::sin(a), 2, 3 - 0.5 * std::cos(a));
  const Eigen::Vector3d com = (2.0 * Eigen::Vector3d(1.1, 2, 3) + 1.0 * elbow + 1.5 * tool +
                               0.5 * tool + 0.7 * Eigen::Vector3d(1 + s, 2.2, 3.1)) /
                              5.7;
  EXPECT_LT((centerOfMass(m, X) - com).norm(), 1e-14);
}

// Oracle: the textbook composition X_WC = X_WP * X_PJ * motion(q) in Eigen's Isometry3d
// arithmetic, on a random chain of revolute, continuous, prismatic and fixed joints with
// rotated joint frames and oblique axes (forwardKinematics() composes in scalar arithmetic).
TEST(Kinematics, MatchesIsometryCompositionOnRandomChains) {
  std::mt19937 rng(20261217);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto unit = [&] { return Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized(); };
  const JointType types[] = {JointType::Revolute, JointType::Continuous, JointType::Prismatic,
                             JointType::Fixed};
  for (int trial = 0; trial < 40; ++trial) {
    // Odd trials: every axis +-e_x, +-e_y or +-e_z and no joint rotation (as in most URDFs,
    // HRP-2's among them), the case childPose() takes a shorter path for.
    const bool aligned = trial % 2 == 1;
    const int n = 12;
    std::vector<Link> links;
    std::vector<Joint> joints;
    links.push_back(massLink("root", 1.0, {0, 0, 0}));
    for (int k = 1; k <= n; ++k) {
      links.push_back(massLink("l" + std::to_string(k), 1.0, {0, 0, 0}));
      std::uniform_int_distribution<int> parent(0, k - 1);
      const Eigen::Vector3d axis =
          aligned ? Eigen::Vector3d::Unit(k % 3) * (u(rng) < 0 ? -1.0 : 1.0) : unit();
      Joint j = joint("j" + std::to_string(k), types[(k + trial) % 4], parent(rng), k,
                      Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.3, axis);
      if (!aligned) j.X_PJ.linear() = Eigen::AngleAxisd(3.0 * u(rng), unit()).toRotationMatrix();
      joints.push_back(j);
    }
    const RobotModel m("chain", std::move(links), std::move(joints));
    Eigen::VectorXd q(m.nq());
    for (Eigen::Index i = 0; i < q.size(); ++i) q[i] = 3.0 * u(rng);
    Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
    X_WB.linear() = Eigen::AngleAxisd(3.0 * u(rng), unit()).toRotationMatrix();
    X_WB.translation() = Eigen::Vector3d(u(rng), u(rng), u(rng));
    const std::vector<Eigen::Isometry3d> X = forwardKinematics(m, X_WB, q);
    std::vector<Eigen::Isometry3d> ref(m.links().size());
    ref[static_cast<std::size_t>(m.rootLink())] = X_WB;
    for (const Joint& j : m.joints()) {
      Eigen::Isometry3d M = Eigen::Isometry3d::Identity();
      const double qj = j.q_index >= 0 ? q[j.q_index] : 0.0;
      if (j.type == JointType::Revolute || j.type == JointType::Continuous)
        M.linear() = Eigen::AngleAxisd(qj, j.axis_J).toRotationMatrix();
      if (j.type == JointType::Prismatic) M.translation() = j.axis_J * qj;
      ref[static_cast<std::size_t>(j.child_link)] =
          ref[static_cast<std::size_t>(j.parent_link)] * j.X_PJ * M;
    }
    for (std::size_t l = 0; l < X.size(); ++l) {
      EXPECT_LT((X[l].matrix() - ref[l].matrix()).cwiseAbs().maxCoeff(), 1e-13)
          << "trial " << trial << " link " << m.links()[l].name;
      EXPECT_EQ(X[l].matrix().row(3), Eigen::RowVector4d(0, 0, 0, 1));
    }
    // The subset version poses the links asked for exactly as the full one, and only them (and
    // their ancestors): the other entries keep what the buffer held.
    std::uniform_int_distribution<int> pick(0, n);
    const std::vector<int> wanted{pick(rng), pick(rng)};
    const std::vector<int> subset = jointsPosing(m, wanted);
    const Eigen::Isometry3d marker(Eigen::Translation3d(7, 7, 7));
    std::vector<Eigen::Isometry3d> Y(m.links().size(), marker);
    forwardKinematics(m, X_WB, q, Y, subset);
    for (std::size_t l = 0; l < Y.size(); ++l) {
      const bool ancestor = m.isAncestor(static_cast<int>(l), wanted[0]) ||
                            m.isAncestor(static_cast<int>(l), wanted[1]);
      if (ancestor)
        EXPECT_EQ(Y[l].matrix(), X[l].matrix()) << "trial " << trial << " link " << l;
      else
        EXPECT_EQ(Y[l].matrix(), marker.matrix()) << "trial " << trial << " link " << l;
    }
  }
}

TEST(Kinematics, ComposePosesAndTransformPointAreEigensProductsBitForBit) {
  // Oracle: Eigen's own Isometry3d products on random poses (random unit quaternions, and
  // rotations with exact zeros and ones, as URDF joints have).
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  auto pose = [&](int kind) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    if (kind == 0)
      X.linear() = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().matrix();
    else if (kind == 1)
      X.linear() = Eigen::AngleAxisd(u(rng), Eigen::Vector3d::Unit(rng() % 3)).matrix();
    X.translation() = Eigen::Vector3d(u(rng), u(rng), u(rng));
    return X;
  };
  for (int trial = 0; trial < 300; ++trial) {
    const Eigen::Isometry3d A = pose(trial % 3), B = pose((trial / 3) % 3);
    const Eigen::Isometry3d C = composePoses(A, B), E = A * B;
    for (int k = 0; k < 16; ++k)
      EXPECT_EQ(C.data()[k], E.data()[k]) << "trial " << trial << " entry " << k;
    const Eigen::Vector3d p(u(rng), u(rng), u(rng));
    const Eigen::Vector3d q = transformPoint(A, p), e = A * p;
    for (int k = 0; k < 3; ++k) EXPECT_EQ(q[k], e[k]) << "trial " << trial;
  }
}

TEST(Kinematics, SubsetRejectsAnUnorderedOrOpenJointList) {
  const RobotModel m = testArm();
  const Eigen::VectorXd q = m.zeroConfiguration();
  std::vector<Eigen::Isometry3d> X;
  const std::vector<int> tool = jointsPosing(m, {m.linkIndex("tool")});
  ASSERT_EQ(tool.size(), 3u);  // shoulder, elbow, fix
  forwardKinematics(m, Eigen::Isometry3d::Identity(), q, X, tool);
  const std::vector<int> reversed(tool.rbegin(), tool.rend());
  EXPECT_THROW(forwardKinematics(m, Eigen::Isometry3d::Identity(), q, X, reversed),
               std::invalid_argument);
  const std::vector<int> open{tool[1], tool[2]};  // the shoulder, posing the upper arm, left out
  EXPECT_THROW(forwardKinematics(m, Eigen::Isometry3d::Identity(), q, X, open),
               std::invalid_argument);
  EXPECT_THROW(jointsPosing(m, {99}), std::out_of_range);
}

TEST(Kinematics, RejectsBadConfiguration) {
  const RobotModel m = testArm();
  EXPECT_THROW(forwardKinematics(m, Eigen::Isometry3d::Identity(), Eigen::VectorXd::Zero(2)),
               std::invalid_argument);
  Eigen::VectorXd q = m.zeroConfiguration();
  q[1] = NAN;
  EXPECT_THROW(forwardKinematics(m, Eigen::Isometry3d::Identity(), q), std::invalid_argument);
}

// Moves the base by a world-frame twist (dv, dw) and the joints by dq, scaled by h.
void step(Eigen::Isometry3d& X_WB, Eigen::VectorXd& q, const Eigen::VectorXd& v, double h) {
  const Eigen::Vector3d dw = v.segment<3>(3) * h;
  X_WB.translation() += v.head<3>() * h;
  if (dw.norm() > 0)
    X_WB.linear() =
        Eigen::AngleAxisd(dw.norm(), dw.normalized()).toRotationMatrix() * X_WB.linear();
  q += v.tail(q.size()) * h;
}

void expectJacobiansMatchFiniteDifferences(const RobotModel& m, std::mt19937& rng, int trials) {
  std::uniform_real_distribution<double> u(-1, 1);
  for (int t = 0; t < trials; ++t) {
    Eigen::VectorXd q(m.nq());
    for (int i = 0; i < m.nq(); ++i) q[i] = u(rng);
    Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
    X_WB.linear() =
        Eigen::AngleAxisd(2 * u(rng), Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized())
            .toRotationMatrix();
    X_WB.translation() << u(rng), u(rng), u(rng);
    Eigen::VectorXd v(6 + m.nq());
    for (Eigen::Index i = 0; i < v.size(); ++i) v[i] = u(rng);
    const double h = 1e-6;
    auto fk_at = [&](double s) {
      Eigen::Isometry3d X = X_WB;
      Eigen::VectorXd qq = q;
      step(X, qq, v, s);
      return std::make_pair(forwardKinematics(m, X, qq),
                            centerOfMass(m, forwardKinematics(m, X, qq)));
    };
    const auto plus = fk_at(h), minus = fk_at(-h);
    for (std::size_t l = 0; l < m.links().size(); ++l) {
      const Eigen::Vector3d p_LP(0.05, -0.02, 0.03);
      const Eigen::MatrixXd J = frameJacobian(m, X_WB, q, static_cast<int>(l), p_LP);
      const Eigen::Vector3d v_fd = (plus.first[l] * p_LP - minus.first[l] * p_LP) / (2 * h);
      const Eigen::Matrix3d dR = plus.first[l].linear() * minus.first[l].linear().transpose();
      const Eigen::AngleAxisd aa(dR);
      const Eigen::Vector3d w_fd = aa.axis() * aa.angle() / (2 * h);
      const Eigen::VectorXd Jv = J * v;
      EXPECT_LT((Jv.head<3>() - v_fd).norm(), 1e-7) << m.links()[l].name;
      EXPECT_LT((Jv.tail<3>() - w_fd).norm(), 1e-7) << m.links()[l].name;
    }
    const Eigen::Vector3d com_fd = (plus.second - minus.second) / (2 * h);
    EXPECT_LT((comJacobian(m, X_WB, q) * v - com_fd).norm(), 1e-7);
  }
}

TEST(Kinematics, JacobiansMatchFiniteDifferencesOnTestArm) {
  std::mt19937 rng(7);
  expectJacobiansMatchFiniteDifferences(testArm(), rng, 50);
}

// ---- the bundled HRP-2 -------------------------------------------------------------------

class Hrp2 : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(test::hrp2Urdf()))
      FAIL() << "bundled model missing: " << test::hrp2Urdf();
    model_ = std::make_unique<RobotModel>(loadRobot(test::hrp2Urdf()));
    profile_ = std::make_unique<RobotProfile>(loadProfile(test::hrp2Profile(), *model_));
  }
  std::unique_ptr<RobotModel> model_;
  std::unique_ptr<RobotProfile> profile_;
};

TEST_F(Hrp2, HalfSittingSolesFlatOnTheFloor) {
  const RobotModel& m = *model_;
  EXPECT_EQ(m.nq(), 30);
  // The stated half-sitting waist height is 0.648702 m [SOT], rounded to the micrometre:
  // 0.3 cos 26° + 0.3 cos 24° + 0.105 = 0.6487021...
  EXPECT_NEAR(profile_->standing_waist_height, 0.648702, 1e-12);
  const Eigen::Isometry3d X_WB = standingBasePose(m, *profile_);
  EXPECT_NEAR(X_WB.translation().z(), 0.648702, 1e-6);
  const auto X = forwardKinematics(m, X_WB, standingConfiguration(*profile_, m));
  for (const LegProfile* leg : {&profile_->right_leg, &profile_->left_leg}) {
    const Eigen::Isometry3d X_WS =
        X[static_cast<std::size_t>(m.linkIndex(leg->foot_link))] * leg->X_FS;
    EXPECT_NEAR(X_WS.translation().z(), 0.0, 1e-9) << leg->name;
    // Ahead of the hip by 0.3 sin 26° − 0.3 sin 24° (the thigh leans more than the shank).
    EXPECT_NEAR(X_WS.translation().x(),
                0.3 * std::sin(26 * M_PI / 180) - 0.3 * std::sin(24 * M_PI / 180), 1e-12)
        << leg->name;
    EXPECT_NEAR(std::abs(X_WS.translation().y()), 0.095, 1e-9) << leg->name;
    EXPECT_EQ(X_WS.translation().y() < 0, leg->name == "right") << leg->name;
    // Flat: the sole's z axis is the world's.
    EXPECT_NEAR(X_WS.linear().col(2).z(), 1.0, 1e-12) << leg->name;
  }
  // Nothing of the robot is below the floor at half-sitting.
  EXPECT_GT(collisionBoundingBox(m, X).min().z(), -1e-9);
}

TEST_F(Hrp2, MassAndUpperBodyShareMatchHrp2md) {
  const ModelSummary s = summarize(*model_, profile_.get());
  EXPECT_NEAR(s.total_mass, 56.87, 0.1);
  ASSERT_TRUE(s.share_outside_legs.has_value());
  EXPECT_NEAR(*s.share_outside_legs, 0.713, 0.01);
  EXPECT_NEAR(*s.leg_mass, 2 * 8.15747, 1e-4);
}

TEST_F(Hrp2, JacobiansMatchFiniteDifferences) {
  std::mt19937 rng(11);
  expectJacobiansMatchFiniteDifferences(*model_, rng, 3);
}

TEST_F(Hrp2, ZeroPostureHeightMatchesStatedHeight) {
  const auto X =
      forwardKinematics(*model_, Eigen::Isometry3d::Identity(), model_->zeroConfiguration());
  const Eigen::AlignedBox3d box = collisionBoundingBox(*model_, X);
  // 1539 mm tall [K04]; our shapes are approximations, allow 3 %.
  EXPECT_NEAR(box.sizes().z(), 1.539, 0.046);
}

}  // namespace
}  // namespace clearstep
