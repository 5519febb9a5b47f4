// The planner's own checks against independent 3D oracles (brute-force triangle distances of the
// model's collision meshes, geometry/mesh_distance.h): the projected-mesh sagittal check is a
// lower bound of the 3D leg-obstacle distance, accepted plans keep the 3D clearance, and the
// upper body keeps its arms clear of the body and the thighs.
#include <clearstep/geometry/kinematics.h>
#include <clearstep/geometry/mesh.h>
#include <clearstep/geometry/mesh_distance.h>
#include <clearstep/planner/step_over_planner.h>

#include "../../planner/src/step_over_planner_internal.h"
#include "step_over_hrp2.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace clearstep {
namespace {

const test::Hrp2Planning& hrp2() {
  static const auto* r = new test::Hrp2Planning(CLEARSTEP_MESHES_DIR);
  return *r;
}

/** A box the planner plans with its default (mesh-checked) options. */
const PlanResult& box130() {
  static const auto* r = new PlanResult(
      planStepOver(Obstacle{0.05, 0.13, 1.0}, hrp2().model, hrp2().profile, hrp2().lookup));
  return *r;
}

std::vector<double> sampleTimes(const Plan& plan, double period) {
  std::vector<double> t;
  for (double s = plan.startTime(); s <= plan.endTime() + 1e-12; s += period) t.push_back(s);
  return t;
}

std::vector<Eigen::Isometry3d> poses(const Plan& plan, double t) {
  const RobotModel& model = hrp2().model;
  const PlanState s = plan.state(t);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nq());
  const auto& names = plan.jointNames();
  for (std::size_t k = 0; k < names.size(); ++k)
    q[model.qIndex(names[k])] = s.q[static_cast<Eigen::Index>(k)];
  return forwardKinematics(model, s.X_WB, q);
}

double linkDistance(int a, const std::vector<Eigen::Isometry3d>& X, const TriangleMesh& other,
                    const Eigen::Isometry3d& X_other) {
  double d = std::numeric_limits<double>::infinity();
  for (const LinkGeometry& g : hrp2().model.links()[static_cast<std::size_t>(a)].collision)
    d = std::min(
        d, meshDistance(*g.mesh, X[static_cast<std::size_t>(a)] * g.X_LG, other, X_other).distance);
  return d;
}

TEST(StepOverConservative, ProjectedMeshCheckBoundsThe3DDistanceAndAcceptedPlansKeepIt) {
  const PlanResult& r = box130();
  ASSERT_TRUE(r.feasible) << r.reason;
  const Plan& plan = *r.plan;
  const Obstacle& o = *plan.obstacle;
  const TriangleMesh box = makeBox(Eigen::Vector3d(o.depth, o.width, o.height));
  Eigen::Isometry3d X_box = Eigen::Isometry3d::Identity();
  X_box.translation() = Eigen::Vector3d(*plan.obstacle_x + 0.5 * o.depth, 0.0, 0.5 * o.height);
  const Rect2 rect = detail::obstacleRect(*plan.obstacle_x, o.depth, o.height);
  const detail::RobotData robot = detail::makeRobotData(hrp2().model, hrp2().profile);
  const double clearance = StepOverOptions{}.sagittal_clearance;
  double min3d = std::numeric_limits<double>::infinity();
  int near = 0;
  for (double t : sampleTimes(plan, 0.02)) {
    const auto X = poses(plan, t);
    for (const detail::LegData* leg : {&robot.right, &robot.left}) {
      std::vector<Eigen::Isometry3d> X_WM;
      detail::poseLegMeshes(*leg, X, X_WM);
      for (std::size_t i = 0; i < leg->meshes.size(); ++i) {
        // One mesh at a time: its projected distance against its brute-force 3D distance.
        detail::LegData one = *leg;
        one.meshes = {leg->meshes[i]};
        const std::vector<Eigen::Isometry3d> X_one = {X_WM[i]};
        const double d2 =
            detail::legMeshRectDistance(one, X_one, rect, std::numeric_limits<double>::infinity());
        if (d2 > 0.05) continue;  // far: the brute force is slow and tells nothing
        const double d3 = linkDistance(leg->meshes[i].link, X, box, X_box);
        ++near;
        EXPECT_GE(d3, d2 - 1e-7) << "t = " << t << " " << leg->name << " " << leg->meshes[i].part;
        min3d = std::min(min3d, d3);
      }
    }
  }
  EXPECT_GT(near, 50) << "the legs came near the obstacle at some samples";
  // The plan was accepted: in 3D every leg mesh keeps the clearance at the samples.
  EXPECT_GE(min3d, clearance - 1e-7);
  EXPECT_GE(r.summary.min_mesh_clearance, clearance);
  // The 1 ms re-check of the finished plan agrees (meshes included).
  const StepOverChecks c = checkStepOverPlan(plan, hrp2().model, hrp2().profile);
  EXPECT_TRUE(c.ok()) << c.failure_count << " failing samples, first "
                      << (c.failures.empty() ? "" : c.failures[0].part);
  EXPECT_GE(c.min_mesh_clearance, clearance - 1e-6);
}

TEST(StepOverConservative, ClusteredMeshDistanceEqualsTheOneClusterScan) {
  // Differential: the same leg meshes with all triangles in one cluster (the plain scan of
  // every triangle) give exactly the same distance and part, at random poses, rectangles and
  // cutoffs; below the cutoff the value is exact, so the two must agree bit for bit.
  const detail::RobotData robot = detail::makeRobotData(hrp2().model, hrp2().profile);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int exact = 0;
  for (const detail::LegData* leg : {&robot.right, &robot.left}) {
    detail::LegData flat = *leg;
    for (detail::LegMesh& m : flat.meshes) {
      ASSERT_GT(m.clusters.size(), 1u) << m.part << ": too few triangles to test the clusters";
      detail::LegMesh::Cluster all;
      all.begin = 0;
      all.end = static_cast<int>(m.triangles.size());
      for (int v = 0; v < static_cast<int>(m.p_L.size()); ++v) all.vertices.push_back(v);
      m.clusters = {all};
      m.tree = {{m.box, 0, 1}};
    }
    for (int trial = 0; trial < 300; ++trial) {
      std::vector<Eigen::Isometry3d> X(leg->meshes.size());
      for (Eigen::Isometry3d& x : X) {
        x = Eigen::Isometry3d::Identity();
        x.linear() = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().matrix();
        x.translation() = Eigen::Vector3d(0.3 * u(rng), 0.3 * u(rng), 0.25 + 0.25 * u(rng));
      }
      const double x0 = 0.2 * u(rng), z1 = 0.05 + 0.1 * (1 + u(rng));
      const Rect2 rect = detail::obstacleRect(x0, 0.02 + 0.05 * (1 + u(rng)), z1);
      for (double cutoff : {std::numeric_limits<double>::infinity(), 0.01, 0.05}) {
        std::string part_a, part_b;
        const double a = detail::legMeshRectDistance(*leg, X, rect, cutoff, &part_a);
        const double b = detail::legMeshRectDistance(flat, X, rect, cutoff, &part_b);
        if (a < cutoff || b < cutoff) {
          ++exact;
          EXPECT_EQ(a, b) << "trial " << trial << ", cutoff " << cutoff;
          EXPECT_EQ(part_a, part_b) << "trial " << trial;
        } else {
          EXPECT_GE(std::min(a, b), cutoff);  // both only say "at least the cutoff"
        }
      }
    }
  }
  EXPECT_GT(exact, 200) << "enough trials came within the cutoffs";
}

TEST(StepOverConservative, LowestFootZIsExactBelowItsThresholdAndABoundAbove) {
  // Oracle: the lowest posed foot vertex by brute force. Below `above` the value must be that
  // exactly; at or above it, a lower bound that is itself at least `above`.
  const detail::RobotData robot = detail::makeRobotData(hrp2().model, hrp2().profile);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int exact = 0, bounded = 0;
  for (const detail::LegData* leg : {&robot.right, &robot.left}) {
    for (int trial = 0; trial < 400; ++trial) {
      std::vector<Eigen::Isometry3d> X(leg->meshes.size());
      for (Eigen::Isometry3d& x : X) {
        x = Eigen::Isometry3d::Identity();
        x.linear() =
            Eigen::AngleAxisd(0.4 * u(rng), Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized())
                .toRotationMatrix();
        x.translation() = Eigen::Vector3d(0.1 * u(rng), 0.1 * u(rng), 0.12 + 0.12 * u(rng));
      }
      double brute = std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < leg->meshes.size(); ++i)
        if (leg->meshes[i].link == leg->foot_link)
          for (const Eigen::Vector3d& v : leg->meshes[i].p_L)
            brute = std::min(brute, transformPoint(X[i], v).z());
      ASSERT_TRUE(std::isfinite(brute));
      EXPECT_EQ(detail::legMeshLowestZ(*leg, X), brute) << trial;
      const double above = 0.1 * u(rng);
      const double z = detail::legMeshLowestZ(*leg, X, above);
      if (z < above) {
        ++exact;
        EXPECT_EQ(z, brute) << trial;
      } else {
        ++bounded;
        EXPECT_LE(z, brute + 1e-12) << trial;
      }
    }
  }
  EXPECT_GT(exact, 100);
  EXPECT_GT(bounded, 100);
}

TEST(StepOverConservative, OutlineOnlyPlanIsCaughtByTheMeshRecheck) {
  // Metamorphic: the paper's method as written (outline-only check, the waist above the stance
  // sole and at constant height) accepts the 50 x 150 mm box with a rear shank whose mesh comes
  // closer than the clearance (1.74 mm in 3D at t = 7.16 s); the mesh re-check must say so.
  const StepOverOptions o = test::paperOptions();
  const PlanResult r =
      planStepOver(Obstacle{0.05, 0.15, 1.0}, hrp2().model, hrp2().profile, hrp2().lookup, o);
  if (!r.feasible) GTEST_SKIP() << "outline-only planning is infeasible here: " << r.reason;
  StepOverCheckOptions c;
  c.sample_period = 0.01;
  c.sagittal_meshes = false;
  const StepOverChecks outline = checkStepOverPlan(*r.plan, hrp2().model, hrp2().profile, c);
  c.sagittal_meshes = true;
  const StepOverChecks meshes = checkStepOverPlan(*r.plan, hrp2().model, hrp2().profile, c);
  EXPECT_TRUE(outline.ok());
  EXPECT_LT(meshes.min_mesh_clearance, o.sagittal_clearance);
  EXPECT_FALSE(meshes.ok());
}

TEST(StepOverConservative, SelfClearanceMemoStaysABoundAlongAMotion) {
  // Two boxes, one turning and sliding toward the other through and past `enough`; oracle: the
  // brute-force mesh distance at every pose. A bound carried forward from an earlier pose must
  // be lowered by the motion since: claiming `enough` means the boxes are that far apart. The
  // second run carries both boxes along a common rigid motion as well (a turn about an axis
  // 0.4 m away and a slide, as the waist carries the upper body): the memo's relative-motion
  // bound must see only the relative motion, and its sphere-travel skip all of the spheres'.
  const TriangleMesh a = makeBox({0.10, 0.06, 0.04}), b = makeBox({0.05, 0.08, 0.12});
  detail::SelfClearance sc;
  for (int l = 0; l < 2; ++l) {
    detail::SelfClearance::Body body;
    body.link = l;
    body.p_L = (l == 0 ? a : b).vertices;
    for (const Eigen::Vector3d& p : body.p_L) body.radius = std::max(body.radius, p.norm());
    sc.bodies.push_back(body);
  }
  sc.pairs = {{0, 1}};
  constexpr double kEnough = 0.05;
  for (const bool carried : {false, true}) {
    detail::SelfClearanceMemo memo;
    int settled = 0, unsettled = 0;
    for (int k = 0; k <= 400; ++k) {
      const double s = k / 400.0;
      std::vector<Eigen::Isometry3d> X(2, Eigen::Isometry3d::Identity());
      X[1].translation() = Eigen::Vector3d(0.35 - 0.3 * s, 0.02 * std::sin(9 * s), 0.01);
      X[1].linear() =
          Eigen::AngleAxisd(2.0 * s, Eigen::Vector3d(0.3, 1, 0.2).normalized()).toRotationMatrix();
      if (carried) {
        Eigen::Isometry3d C = Eigen::Isometry3d::Identity();
        C.translation() = Eigen::Vector3d(0.5 * s, 0.1 * s, 0.0);
        C.rotate(Eigen::AngleAxisd(1.5 * s, Eigen::Vector3d::UnitZ()));
        C.translate(Eigen::Vector3d(0.4, 0.0, 0.0));
        X[0] = C * X[0];
        X[1] = C * X[1];
      }
      const double exact = meshDistance(a, X[0], b, X[1]).distance;
      const double d = detail::selfClearance(hrp2().model, sc, X, kEnough, nullptr, &memo);
      EXPECT_LE(std::min(d, kEnough), exact + 1e-12) << carried << " " << k;
      if (d >= kEnough) {
        EXPECT_GE(exact, kEnough) << carried << " " << k;
        ++settled;
      } else {
        ++unsettled;
      }
    }
    EXPECT_GT(settled, 100) << carried;
    EXPECT_GT(unsettled, 50) << carried;
  }
}

TEST(StepOverConservative, UpperBodyKeepsTheArmsClearOfBodyAndThighs) {
  const PlanResult& r = box130();
  ASSERT_TRUE(r.feasible) << r.reason;
  const RobotModel& model = hrp2().model;
  const double self_margin = 0.005;  // the verifier's default
  std::vector<std::pair<int, int>> pairs;
  for (const char* side : {"RARM_LINK", "LARM_LINK"})
    for (int i = 2; i <= 6; ++i)
      for (const char* other : {"BODY", "RLEG_LINK2", "LLEG_LINK2", "CHEST_LINK0"})
        pairs.push_back({model.linkIndex(side + std::to_string(i)), model.linkIndex(other)});
  // The planner's lower bound, with its pairs, must not exceed the brute-force distance.
  std::vector<int> joints;
  for (const std::string& j : hrp2().profile.upper_body_joints)
    joints.push_back(model.jointIndex(j));
  const detail::SelfClearance sc = detail::makeSelfClearance(model, hrp2().profile, joints);
  double min_pair = std::numeric_limits<double>::infinity();
  for (double t : sampleTimes(*r.plan, 0.1)) {
    const auto X = poses(*r.plan, t);
    double brute_min = std::numeric_limits<double>::infinity();
    for (const auto& [a, b] : pairs) {
      const LinkGeometry& gb = model.links()[static_cast<std::size_t>(b)].collision.at(0);
      const double d = linkDistance(a, X, *gb.mesh, X[static_cast<std::size_t>(b)] * gb.X_LG);
      EXPECT_GE(d, self_margin) << "t = " << t << " " << model.links()[a].name << " / "
                                << model.links()[b].name;
      brute_min = std::min(brute_min, d);
    }
    min_pair = std::min(min_pair, brute_min);
    const double bound = detail::selfClearance(model, sc, X, 1.0);
    EXPECT_LE(bound, brute_min + 1e-7) << "t = " << t;
  }
  EXPECT_GE(r.summary.min_self_clearance, StepOverOptions{}.self_clearance);
  std::cout << "[ arms ] smallest arm-body/thigh distance " << min_pair * 1000 << " mm\n";
}

}  // namespace
}  // namespace clearstep
