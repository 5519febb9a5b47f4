// Geometry pitfalls of issue 6 not covered in test_collision.cpp: non-finite plans never reach
// the verifier, parallel faces 1e-9 m either side of a margin are decided exactly, bodies moved
// between queries need no bounding-volume refresh (poses are arguments, the geometry is
// immutable), the convex-hull (GJK) lower bound is accurate far below our margins, and an
// obstacle completely inside a link's mesh is caught (containment).
#include "certify.h"
#include "collision_model.h"
#include "one_body_fixture.h"

#include <clearstep/planner/plan_io.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace clearstep {
namespace {

using test::oneBodyRobot;
using ::testing::HasSubstr;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<PlanWaypoint> still(double x, double t1) {
  std::vector<PlanWaypoint> w(2);
  for (int k = 0; k < 2; ++k) {
    w[static_cast<std::size_t>(k)].t = k * t1;
    w[static_cast<std::size_t>(k)].q = Eigen::Vector2d(x, 0);
    w[static_cast<std::size_t>(k)].qdot = Eigen::Vector2d::Zero();
  }
  return w;
}

Plan stillPlan(double x) {
  return Plan("one", {"px", "ry"}, still(x, 0.1), {{0, 0.1, Support::Double, "test"}});
}

TEST(Pitfalls, NonFiniteJointValuesNeverReachTheVerifier) {
  // NaN or infinity anywhere in a plan is bad input (std::invalid_argument naming it), so no
  // verdict, least of all CertifiedSafe, can come from it.
  for (double bad : {kNaN, std::numeric_limits<double>::infinity()}) {
    auto w = still(0.2, 0.1);
    w[1].q[1] = bad;
    EXPECT_THAT(
        [&] {
          Plan("one", {"px", "ry"}, w, {{0, 0.1, Support::Double, "t"}});
        },
        ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("joint 'ry'")));
    w = still(0.2, 0.1);
    w[0].qdot[0] = bad;
    EXPECT_THAT(
        [&] {
          Plan("one", {"px", "ry"}, w, {{0, 0.1, Support::Double, "t"}});
        },
        ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("joint 'px'")));
    w = still(0.2, 0.1);
    w[1].p_WB.z() = bad;
    EXPECT_THAT(
        [&] {
          Plan("one", {"px", "ry"}, w, {{0, 0.1, Support::Double, "t"}});
        },
        ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("not finite")));
  }
  // The file formats cannot even carry them: NaN is not JSON, "nan" is not a number.
  std::string text = planToJson(stillPlan(0.2));
  ASSERT_NE(text.find("[0.2,"), std::string::npos);
  text.replace(text.find("[0.2,"), 5, "[NaN,");
  EXPECT_THAT([&] { parsePlanJson(text, "nan"); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("not valid JSON")));
}

detail::CertificationResult certifyStill(const RobotModel& model, double x, const Scene& scene,
                                         double margin) {
  const detail::CollisionModel cm = detail::buildCollisionModel(model, scene);
  VerifyOptions opt;
  opt.obstacle_margin_m = margin;
  const detail::PlanModelMap map = test::oneBodyMap();
  const Plan plan = stillPlan(x);
  std::vector<detail::PairSpec> pairs{{CheckKind::Obstacle, 0, 0, margin, {{0.0, 0.1}}}};
  return detail::certifyCollisions(plan, model, cm, map, pairs, opt);
}

TEST(Pitfalls, ParallelFacesOneNanometreAroundTheMarginAreDecidedExactly) {
  // A 2 cm cube's +x face parallel to a wall's -x face (x = 0.4995), 1e-9 m beyond or inside
  // a 10 mm margin: far below FCL's float-free but rounding-limited distance, and inside the
  // 1e-6 m ambiguity band, so the exact check decides.
  const RobotModel model = oneBodyRobot(makeBox({0.02, 0.02, 0.02}));
  Scene wall;
  wall.obstacles.push_back({"wall", Eigen::Vector3d(0.5, 0, 0), Eigen::Vector3d(0.001, 2, 2)});
  const double margin = 0.01, face = 0.4995;
  const auto outside = certifyStill(model, face - 0.01 - margin - 1e-9, wall, margin);
  ASSERT_EQ(outside.pairs.size(), 1u);
  EXPECT_FALSE(outside.pairs[0].violated);
  EXPECT_TRUE(outside.violations.empty());
  const auto inside = certifyStill(model, face - 0.01 - margin + 1e-9, wall, margin);
  ASSERT_EQ(inside.pairs.size(), 1u);
  EXPECT_TRUE(inside.pairs[0].violated);
  ASSERT_FALSE(inside.violations.empty());
  EXPECT_TRUE(inside.violations.front().decided_exactly);
  EXPECT_GT(inside.exact.queries + outside.exact.queries, 0u);
}

TEST(Pitfalls, BodyCompletelyInsideARobotLinkMeshIsCaught) {
  // A 2 cm obstacle cube entirely inside the arm's closed 30 cm box mesh: the surfaces are
  // 14 cm apart and the hulls overlap, so only the containment test (an obstacle vertex inside
  // the link's mesh, exactly) can find it. (The reverse, a link inside an obstacle, is in
  // test_collision.cpp.) Moved just outside the margin, the same obstacle is certified clear.
  const RobotModel model = oneBodyRobot(makeBox({0.3, 0.3, 0.3}));
  Scene inside;
  inside.obstacles.push_back(
      {"pebble", Eigen::Vector3d(0.5, 0, 0), Eigen::Vector3d(0.02, 0.02, 0.02)});
  const double margin = 0.01;
  const auto r = certifyStill(model, 0.5, inside, margin);
  ASSERT_EQ(r.pairs.size(), 1u);
  EXPECT_TRUE(r.pairs[0].violated);
  EXPECT_LT(r.pairs[0].certified_fraction, 1.0);
  ASSERT_FALSE(r.violations.empty());
  EXPECT_THAT(r.violations.front().detail, HasSubstr("contained"));
  EXPECT_TRUE(r.violations.front().decided_exactly);
  EXPECT_EQ(r.violations.front().signed_distance, 0.0);
  // Arm face at 0.5 + 0.15; the pebble's near face beyond it by the margin and 1 mm.
  Scene outside;
  outside.obstacles.push_back({"pebble", Eigen::Vector3d(0.65 + margin + 0.001 + 0.01, 0, 0),
                               Eigen::Vector3d(0.02, 0.02, 0.02)});
  const auto clear = certifyStill(model, 0.5, outside, margin);
  EXPECT_FALSE(clear.pairs[0].violated);
  EXPECT_TRUE(clear.violations.empty());
  EXPECT_DOUBLE_EQ(clear.pairs[0].certified_fraction, 1.0);
}

TEST(Pitfalls, MovedBodiesNeedNoBoundingVolumeRefresh) {
  // The collision geometry is built once and immutable; a pose is an argument of every query.
  // Moving a body away and back gives the same distance as before, and each distance is the
  // closed form for its pose: no stale bounding volume can be used.
  const RobotModel model = oneBodyRobot(makeBox({0.02, 0.02, 0.02}));
  Scene box;
  box.obstacles.push_back({"box", Eigen::Vector3d(0.5, 0, 0), Eigen::Vector3d(0.1, 0.1, 0.1)});
  const detail::CollisionModel cm = detail::buildCollisionModel(model, box);
  const detail::BodyGeometry& A = cm.links.at(0);
  const detail::BodyGeometry& O = cm.obstacles.at(0);
  auto at = [](double x) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation().x() = x;
    return X;
  };
  const double d1 = detail::meshDistanceFcl(A, at(0.3), O, Eigen::Isometry3d::Identity()).distance;
  EXPECT_NEAR(d1, 0.45 - 0.31, 1e-12);
  const double d2 = detail::meshDistanceFcl(A, at(-2.0), O, Eigen::Isometry3d::Identity()).distance;
  EXPECT_NEAR(d2, 0.45 + 1.99, 1e-12);
  // Straddling the box's face: the surfaces meet. (Completely inside, the surfaces are 4 cm
  // apart: containment is the certifier's separate check, tested in test_collision.cpp.)
  EXPECT_EQ(detail::meshDistanceFcl(A, at(0.45), O, Eigen::Isometry3d::Identity()).distance, 0.0);
  EXPECT_EQ(detail::meshDistanceFcl(A, at(0.3), O, Eigen::Isometry3d::Identity()).distance, d1);
}

TEST(Pitfalls, HullLowerBoundIsBelowAndWithinMicrometresOfTheTrueDistance) {
  // GJK on the convex hulls (hullDistanceLowerBound, tolerance subtracted) against the
  // closed-form face distance at our margins (1, 5 and 10 mm) and at rotated poses against the
  // BVH mesh distance: never above it, and within 1e-5 m (a hundredth of the smallest margin).
  const RobotModel model = oneBodyRobot(makeBox({0.02, 0.02, 0.02}));
  Scene box;
  box.obstacles.push_back({"box", Eigen::Vector3d(0.5, 0, 0), Eigen::Vector3d(0.1, 0.1, 0.1)});
  const detail::CollisionModel cm = detail::buildCollisionModel(model, box);
  const detail::BodyGeometry& A = cm.links.at(0);
  const detail::BodyGeometry& O = cm.obstacles.at(0);
  const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
  for (double gap : {0.001, 0.005, 0.01, 0.1}) {
    Eigen::Isometry3d X = I;
    X.translation().x() = 0.45 - 0.01 - gap;
    const double bound = detail::hullDistanceLowerBound(A, X, O, I);
    EXPECT_LE(bound, gap) << gap;
    EXPECT_GE(bound, gap - 1e-5) << gap;
  }
  for (double angle : {0.1, 0.7, 1.3}) {
    Eigen::Isometry3d X = I;
    X.linear() = Eigen::AngleAxisd(angle, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    X.translation() = Eigen::Vector3d(0.41, 0.03, -0.02);
    const double exact = detail::meshDistanceFcl(A, X, O, I).distance;
    ASSERT_GT(exact, 0.0);
    const double bound = detail::hullDistanceLowerBound(A, X, O, I);
    EXPECT_LE(bound, exact + 1e-12) << angle;
    EXPECT_GE(bound, exact - 1e-5) << angle;
  }
}

}  // namespace
}  // namespace clearstep
