// Collision engine and certification: FCL against brute force, hull bounds, exact tie-break,
// containment, and continuous-time certification on crafted motions (tunnelling, grazing
// rotation, touching) with closed-form expectations.
#include "certify.h"
#include "collision_model.h"
#include "exact.h"
#include "hull_gjk.h"
#include "one_body_fixture.h"

#include <clearstep/geometry/kinematics.h>
#include <clearstep/geometry/mesh_distance.h>

#include <fcl/narrowphase/distance.h>
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <random>

namespace clearstep {
namespace {

using detail::BodyGeometry;
using detail::CollisionModel;
using test::oneBodyRobot;

Eigen::Isometry3d randomPose(std::mt19937& rng, double spread) {
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(3.0 * u(rng), Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized())
                   .toRotationMatrix();
  X.translation() = spread * Eigen::Vector3d(u(rng), u(rng), u(rng));
  return X;
}

/** A lumpy closed mesh: a sphere with radially perturbed vertices (non-convex). */
TriangleMesh lumpy(double radius, unsigned seed) {
  TriangleMesh m = makeSphere(radius, 10, 16);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.7, 1.2);
  for (Eigen::Vector3d& v : m.vertices) v *= u(rng);
  return m;
}

/** Two one-body collision models of lumpy meshes (radii 0.1 and 0.08 m) with the given seeds. */
struct TwoLumps {
  TwoLumps(unsigned seed_a, unsigned seed_b)
      : ra(oneBodyRobot(lumpy(0.1, seed_a), Eigen::Vector3d::Zero())),
        rb(oneBodyRobot(lumpy(0.08, seed_b), Eigen::Vector3d::Zero())),
        a(detail::buildCollisionModel(ra, Scene{})),
        b(detail::buildCollisionModel(rb, Scene{})) {}
  RobotModel ra, rb;
  CollisionModel a, b;
};

/** A plan moving (px, ry) linearly in time between two states (constant velocity). */
Plan linearPlan(double t1, Eigen::Vector2d q0, Eigen::Vector2d q1, double base_z = 0) {
  std::vector<PlanWaypoint> w(2);
  const Eigen::Vector2d v = (q1 - q0) / t1;
  for (int k = 0; k < 2; ++k) {
    w[static_cast<std::size_t>(k)].t = k * t1;
    w[static_cast<std::size_t>(k)].p_WB = Eigen::Vector3d(0, 0, base_z);
    w[static_cast<std::size_t>(k)].q = k == 0 ? q0 : q1;
    w[static_cast<std::size_t>(k)].qdot = v;
  }
  return Plan("one", {"px", "ry"}, w, {{0, t1, Support::Double, "test"}});
}

detail::CertificationResult certifyObstacle(const Plan& plan, const RobotModel& model,
                                            const Scene& scene, double margin, int depth = 30,
                                            double sample_period = 1e-3) {
  const CollisionModel cm = detail::buildCollisionModel(model, scene);
  VerifyOptions opt;
  opt.obstacle_margin_m = margin;
  opt.sample_period_s = sample_period;  // violations are located to this resolution
  opt.max_bisection_depth = depth;
  std::vector<detail::PairSpec> pairs{
      {CheckKind::Obstacle, 0, 0, margin, {{plan.startTime(), plan.endTime()}}}};
  return detail::certifyCollisions(plan, model, cm, test::oneBodyMap(), pairs, opt);
}

Scene wallScene(double x_center, double thickness) {
  Scene s;
  s.obstacles.push_back(
      {"wall", Eigen::Vector3d(x_center, 0, 0), Eigen::Vector3d(thickness, 2, 2)});
  return s;
}

// ---- distances ------------------------------------------------------------------------------

TEST(CollisionEngine, FclMeshDistanceMatchesBruteForce) {
  std::mt19937 rng(3);
  const TwoLumps two(1, 2);
  const BodyGeometry &A = two.a.links[0], &B = two.b.links[0];
  int separated = 0;
  double worst = 0;
  for (int i = 0; i < 300; ++i) {
    const Eigen::Isometry3d XA = randomPose(rng, 0.2), XB = randomPose(rng, 0.2);
    const detail::BodyDistance f = detail::meshDistanceFcl(A, XA, B, XB);
    const MeshDistance brute = meshDistance(A.mesh, XA, B.mesh, XB);
    if (brute.intersecting) {
      EXPECT_EQ(f.distance, 0.0) << i;
      continue;
    }
    ++separated;
    worst = std::max(worst, std::abs(f.distance - brute.distance));
    EXPECT_NEAR(f.distance, brute.distance, 1e-9) << i;
    // Witness points: on the surfaces, and their distance is the distance.
    EXPECT_NEAR((f.p_WB - f.p_WA).norm(), f.distance, 1e-9) << i;
    // The hull bound is a lower bound of the mesh distance.
    const double h = detail::hullDistanceLowerBound(A, XA, B, XB);
    EXPECT_LE(h, brute.distance + 1e-12) << i;
  }
  EXPECT_GT(separated, 100);
  RecordProperty("max_abs_difference_m", std::to_string(worst));
}

TEST(CollisionEngine, SeededFclMeshDistanceIsTheUnseededDistance) {
  // Oracle: brute force over all triangle pairs (and the unseeded query). Seeds: the closest
  // pair of the previous pose (what the certifier passes), a random pair, out-of-range indices.
  std::mt19937 rng(17);
  const TwoLumps two(4, 5);
  const BodyGeometry &A = two.a.links[0], &B = two.b.links[0];
  const int na = static_cast<int>(A.mesh.triangles.size());
  const int nb = static_cast<int>(B.mesh.triangles.size());
  std::uniform_int_distribution<int> ta(0, na - 1), tb(0, nb - 1);
  std::pair<int, int> previous{-1, -1};
  int separated = 0;
  for (int i = 0; i < 200; ++i) {
    const Eigen::Isometry3d XA = randomPose(rng, 0.2), XB = randomPose(rng, 0.2);
    const detail::BodyDistance cold = detail::meshDistanceFcl(A, XA, B, XB);
    const MeshDistance brute = meshDistance(A.mesh, XA, B.mesh, XB);
    for (const std::pair<int, int>& seed :
         {previous, std::pair<int, int>{ta(rng), tb(rng)}, std::pair<int, int>{na, 0},
          std::pair<int, int>{0, -7}}) {
      const detail::BodyDistance f = detail::meshDistanceFcl(A, XA, B, XB, seed);
      EXPECT_EQ(f.distance, cold.distance) << i << " seed " << seed.first << "," << seed.second;
      if (!brute.intersecting) {
        EXPECT_NEAR(f.distance, brute.distance, 1e-9) << i;
      }
      EXPECT_NEAR((f.p_WB - f.p_WA).norm(), f.distance, 1e-9) << i;
    }
    separated += brute.intersecting ? 0 : 1;
    previous = {cold.triangle_a, cold.triangle_b};
  }
  EXPECT_GT(separated, 60);
}

TEST(CollisionEngine, HullBoundIsTightForConvexBodies) {
  // For convex meshes the hull is the mesh: the bound is within GJK's tolerance of the distance.
  std::mt19937 rng(5);
  Scene empty;
  const RobotModel r = oneBodyRobot(makeBox({0.1, 0.2, 0.05}), Eigen::Vector3d::Zero());
  const CollisionModel cm = detail::buildCollisionModel(r, empty);
  const BodyGeometry& A = cm.links[0];
  for (int i = 0; i < 100; ++i) {
    const Eigen::Isometry3d XA = randomPose(rng, 0.5), XB = randomPose(rng, 0.5);
    const MeshDistance brute = meshDistance(A.mesh, XA, A.mesh, XB);
    const double h = detail::hullDistanceLowerBound(A, XA, A, XB);
    EXPECT_LE(h, brute.distance + 1e-12);
    if (!brute.intersecting) {
      EXPECT_GT(h, brute.distance - 1e-6);
    }
  }
}

TEST(HullGjk, AgreesWithBruteForceOnBoxesAndWithLibccdOnLumpyHulls) {
  // Oracles: for boxes (the hull is the mesh) the brute-force mesh distance; for lumpy bodies
  // FCL's libccd GJK on the same hulls (an independent implementation). The support climbs along
  // the hull's edges must find what a scan of all vertices finds (the same result without the
  // adjacency), the nearest points must be the distance apart, and the separating-axis gap along
  // them (the certifier's bound) must not exceed the brute-force distance.
  std::mt19937 rng(23);
  const RobotModel rbox = oneBodyRobot(makeBox({0.1, 0.2, 0.05}), Eigen::Vector3d::Zero());
  const CollisionModel cbox = detail::buildCollisionModel(rbox, Scene{});
  const TwoLumps two(6, 7);
  auto hull = [](const BodyGeometry& g, bool climb) {
    return detail::GjkHull{&g.hull_vertices, climb ? &g.hull_offsets : nullptr,
                           climb ? &g.hull_neighbours : nullptr};
  };
  int separated_box = 0, overlapping_box = 0, separated_lumpy = 0;
  for (int i = 0; i < 300; ++i) {
    const bool boxes = i % 2 == 0;
    const BodyGeometry& A = boxes ? cbox.links[0] : two.a.links[0];
    const BodyGeometry& B = boxes ? cbox.links[0] : two.b.links[0];
    ASSERT_FALSE(A.hull_neighbours.empty());
    const Eigen::Isometry3d XA = randomPose(rng, 0.3), XB = randomPose(rng, 0.3);
    const Eigen::Vector3d toward =
        i % 3 == 0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d::Random().normalized();
    std::array<int, 2> start{-1, -1};
    const detail::GjkResult g =
        detail::gjkHullDistance(hull(A, true), XA, hull(B, true), XB, toward, 1e-9, &start);
    const detail::GjkResult scan =
        detail::gjkHullDistance(hull(A, false), XA, hull(B, false), XB, toward, 1e-9);
    ASSERT_NE(g.status, detail::GjkResult::Status::Failed) << i;
    EXPECT_EQ(g.status, scan.status) << i;
    EXPECT_GE(start[0], 0);
    const MeshDistance brute = meshDistance(A.mesh, XA, B.mesh, XB);
    if (g.status == detail::GjkResult::Status::Overlapping) {
      if (boxes) {
        EXPECT_TRUE(brute.intersecting) << i;
        ++overlapping_box;
      }
      continue;
    }
    EXPECT_NEAR(g.distance, scan.distance, 1e-9) << i;
    EXPECT_NEAR((g.p_WB - g.p_WA).norm(), g.distance, 1e-12) << i;
    const Eigen::Vector3d u = (g.p_WB - g.p_WA).normalized();
    double max_a = -1e9, min_b = 1e9;
    for (const Eigen::Vector3d& v : A.hull_vertices) max_a = std::max(max_a, u.dot(XA * v));
    for (const Eigen::Vector3d& v : B.hull_vertices) min_b = std::min(min_b, u.dot(XB * v));
    if (!brute.intersecting) {
      EXPECT_LE(min_b - max_a, brute.distance + 1e-12) << i;
    }
    EXPECT_NEAR(min_b - max_a, g.distance, 1e-8) << i;  // converged: the gap is the distance
    if (boxes) {
      EXPECT_FALSE(brute.intersecting) << i;
      EXPECT_NEAR(g.distance, brute.distance, 1e-8) << i;
      ++separated_box;
    } else {
      fcl::DistanceRequestd req(true);
      req.gjk_solver_type = fcl::GST_LIBCCD;
      req.distance_tolerance = 1e-10;
      fcl::DistanceResultd res;
      fcl::Transform3d ta = fcl::Transform3d::Identity(), tb = fcl::Transform3d::Identity();
      ta.linear() = XA.linear();
      ta.translation() = XA.translation();
      tb.linear() = XB.linear();
      tb.translation() = XB.translation();
      fcl::distance(A.hull.get(), ta, B.hull.get(), tb, req, res);
      EXPECT_NEAR(g.distance, res.min_distance, 1e-7) << i;
      ++separated_lumpy;
    }
  }
  EXPECT_GT(separated_box, 40);
  EXPECT_GT(overlapping_box, 10);
  EXPECT_GT(separated_lumpy, 40);
}

TEST(CollisionEngine, MeshDistanceFromHullsIsTheMeshDistanceWhenItAnswers) {
  // Oracle: brute force over all triangle pairs. Non-convex (lumpy) bodies, where the hull
  // witnesses often lie off the mesh and the function must decline, and boxes, where the hull
  // is the mesh and it must answer whenever they are apart.
  std::mt19937 rng(11);
  Scene empty;
  const RobotModel ra = oneBodyRobot(lumpy(0.1, 1), Eigen::Vector3d::Zero());
  const RobotModel rb = oneBodyRobot(makeBox({0.1, 0.2, 0.05}), Eigen::Vector3d::Zero());
  const CollisionModel cma = detail::buildCollisionModel(ra, empty);
  const CollisionModel cmb = detail::buildCollisionModel(rb, empty);
  const BodyGeometry &L = cma.links[0], &B = cmb.links[0];
  int answered_lumpy = 0, declined_lumpy = 0, answered_box = 0, separated_box = 0;
  for (int i = 0; i < 400; ++i) {
    const bool boxes = i % 2 == 1;
    const BodyGeometry& A = boxes ? B : L;
    const Eigen::Isometry3d XA = randomPose(rng, 0.3), XB = randomPose(rng, 0.3);
    const MeshDistance brute = meshDistance(A.mesh, XA, B.mesh, XB);
    const std::optional<detail::BodyDistance> h = detail::meshDistanceFromHulls(A, XA, B, XB);
    if (boxes && !brute.intersecting && brute.distance > 1e-3) {
      ++separated_box;
      answered_box += h.has_value();
    }
    if (!h) {
      declined_lumpy += !boxes;
      continue;
    }
    answered_lumpy += !boxes;
    ASSERT_FALSE(brute.intersecting) << i;
    EXPECT_GE(h->distance, brute.distance - 1e-12) << i;  // two surface points' distance
    EXPECT_LE(h->distance, brute.distance + detail::kHullMeasureTolerance) << i;
    EXPECT_NEAR((h->p_WB - h->p_WA).norm(), h->distance, 1e-12) << i;
    // The witnesses lie on the triangles named.
    auto on = [](const BodyGeometry& g, const Eigen::Isometry3d& X, int t,
                 const Eigen::Vector3d& p) {
      return (closestPointOnTriangle(p, posedTriangle(g.mesh, X, static_cast<std::size_t>(t))) - p)
          .norm();
    };
    EXPECT_LT(on(A, XA, h->triangle_a, h->p_WA), 1e-12) << i;
    EXPECT_LT(on(B, XB, h->triangle_b, h->p_WB), 1e-12) << i;
  }
  EXPECT_GT(answered_lumpy, 0);
  EXPECT_GT(declined_lumpy, 0);
  EXPECT_GT(separated_box, 50);
  EXPECT_EQ(answered_box, separated_box);
}

TEST(CollisionEngine, FloorDistanceIsLowestVertex) {
  std::mt19937 rng(9);
  Scene empty;
  const TriangleMesh m = lumpy(0.1, 4);
  const RobotModel r = oneBodyRobot(m, Eigen::Vector3d::Zero());
  const CollisionModel cm = detail::buildCollisionModel(r, empty);
  for (int i = 0; i < 50; ++i) {
    const Eigen::Isometry3d X = randomPose(rng, 0.3);
    double lowest = 1e9;
    for (const Eigen::Vector3d& v : m.vertices) lowest = std::min(lowest, (X * v).z());
    EXPECT_NEAR(detail::floorDistance(cm.links[0], X), lowest, 1e-15);
  }
}

// ---- exact tie-break ------------------------------------------------------------------------

TEST(ExactCheck, TouchingAndNearTouchingBoxes) {
  const TriangleMesh box = makeBox({1, 1, 1});
  Eigen::Isometry3d XA = Eigen::Isometry3d::Identity(), XB = Eigen::Isometry3d::Identity();
  // Faces exactly touching (x = 0.5 on both).
  XB.translation() = Eigen::Vector3d(1.0, 0.25, 0.125);
  auto d = detail::exactDistanceBelow(box, XA, box, XB, 0.0, 1e-6);
  EXPECT_TRUE(d.intersecting);
  // 1e-9 apart: exactly not touching, but closer than a 1e-9 + 1e-12 margin.
  XB.translation().x() = 1.0 + 1e-9;
  d = detail::exactDistanceBelow(box, XA, box, XB, 0.0, 1e-6);
  EXPECT_FALSE(d.intersecting);
  EXPECT_NEAR(d.distance, 1e-9, 1e-15);
  EXPECT_TRUE(detail::exactDistanceBelow(box, XA, box, XB, 1e-9 + 1e-12, 1e-6).below_margin);
  EXPECT_FALSE(detail::exactDistanceBelow(box, XA, box, XB, 1e-9 - 1e-12, 1e-6).below_margin);
  // Overlapping by 1e-9.
  XB.translation().x() = 1.0 - 1e-9;
  EXPECT_TRUE(detail::exactDistanceBelow(box, XA, box, XB, 0.0, 1e-6).intersecting);
}

TEST(ExactCheck, PointInMesh) {
  const TriangleMesh box = makeBox({1, 1, 1});
  const TriangleMesh ball = makeSphere(0.5, 12, 24);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() << 2, 0, 0;
  EXPECT_TRUE(detail::exactPointInMesh({2.1, 0.2, -0.3}, box, X));
  EXPECT_FALSE(detail::exactPointInMesh({2.6, 0, 0}, box, X));
  EXPECT_TRUE(detail::exactPointInMesh({2.5, 0, 0}, box, X));  // on the surface
  EXPECT_TRUE(detail::exactPointInMesh({2.0, 0.0, 0.0}, ball, X));
  EXPECT_FALSE(detail::exactPointInMesh({2.0, 0.0, 0.51}, ball, X));
}

TEST(ExactCheck, PointInMeshOfTwoDisjointBoxesAgreesWithTheBoxes) {
  // Two boxes in one mesh (a non-convex solid with a gap between its parts), posed by a
  // rotation and a shift: a point is inside iff it is inside either box. Points at least 1e-6
  // from every face plane, drawn from a region larger than the mesh's bounding box, so that
  // both the early "outside the box" answer and the culled ray parity are exercised.
  TriangleMesh mesh = makeBox({0.2, 0.1, 0.1});
  const TriangleMesh second = makeBox({0.1, 0.3, 0.05});
  const Eigen::Vector3d shift_second(0.25, 0.05, 0.02);
  for (const Eigen::Vector3d& v : second.vertices) mesh.vertices.push_back(v + shift_second);
  const int offset = static_cast<int>(makeBox({0.2, 0.1, 0.1}).vertices.size());
  for (auto t : second.triangles)
    mesh.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  X.translation() << 0.3, -0.2, 0.5;
  auto inBox = [](const Eigen::Vector3d& p, const Eigen::Vector3d& centre,
                  const Eigen::Vector3d& half, double& nearest_face) {
    const Eigen::Vector3d d = ((p - centre).cwiseAbs() - half).cwiseAbs();
    nearest_face = std::min(nearest_face, d.minCoeff());
    return ((p - centre).cwiseAbs().array() < half.array()).all();
  };
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ux(-0.2, 0.4), uy(-0.25, 0.3), uz(-0.1, 0.1);
  int inside = 0, outside = 0;
  for (int i = 0; i < 3000; ++i) {
    const Eigen::Vector3d p(ux(rng), uy(rng), uz(rng));  // in the mesh frame
    double face = 1;
    const bool expected = inBox(p, Eigen::Vector3d::Zero(), {0.1, 0.05, 0.05}, face) |
                          inBox(p, shift_second, {0.05, 0.15, 0.025}, face);
    if (face < 1e-6) continue;
    EXPECT_EQ(detail::exactPointInMesh(X * p, mesh, X), expected) << p.transpose();
    (expected ? inside : outside)++;
  }
  EXPECT_GT(inside, 100);
  EXPECT_GT(outside, 1000);
}

TEST(CollisionEngine, TheLinkGeometryCacheNeverServesAnotherModelsGeometry) {
  // Same robot name, same link names, same mesh pose: only the mesh differs (by 1e-12 m in one
  // vertex, then by size). Each build must carry its own model's mesh.
  const TriangleMesh small = makeBox({0.02, 0.02, 0.02}), big = makeBox({0.2, 0.2, 0.2});
  TriangleMesh nudged_mesh = small;
  nudged_mesh.vertices[0].x() += 1e-12;
  const TriangleMesh& nudged = nudged_mesh;
  const Scene empty;
  for (int round = 0; round < 2; ++round)  // the second round is served from the cache
    for (const TriangleMesh* m : {&small, &big, &nudged}) {
      const RobotModel model = oneBodyRobot(*m);
      const CollisionModel cm = detail::buildCollisionModel(model, empty);
      ASSERT_EQ(cm.links.size(), 1u);
      EXPECT_EQ(cm.links[0].mesh.vertices, m->vertices) << "round " << round;
      const CollisionModel fresh = detail::buildCollisionModelUncached(model, empty);
      EXPECT_EQ(cm.links[0].sphere_radius, fresh.links[0].sphere_radius);
      EXPECT_EQ(cm.links[0].hull_vertices, fresh.links[0].hull_vertices);
    }
}

// ---- certification --------------------------------------------------------------------------

TEST(RangeExtrema, AgreesWithThePiecewiseExtremaOnRandomIntervals) {
  // Random cubic and quartic pieces (with sign changes of the derivative inside them) and
  // random intervals, some reaching outside the knots or lying inside one piece: the cached
  // critical points give the extrema that PiecewisePolynomial::extrema() solves for. 12 or 40
  // pieces, so that some intervals span many whole pieces.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> c(-1, 1), len(0.05, 0.4);
  for (int f = 0; f < 20; ++f) {
    std::vector<double> knots{0.3};
    std::vector<Polynomial> pieces;
    for (int i = 0; i < (f < 10 ? 12 : 40); ++i) {
      knots.push_back(knots.back() + len(rng));
      std::vector<double> a(static_cast<std::size_t>(f % 2 == 0 ? 4 : 5));
      for (double& x : a) x = 20 * c(rng);
      pieces.emplace_back(a);
    }
    const PiecewisePolynomial pp(knots, pieces);
    const detail::RangeExtrema range(pp);
    std::uniform_real_distribution<double> t(knots.front() - 0.2, knots.back() + 0.2);
    for (int k = 0; k < 200; ++k) {
      double ta = t(rng), tb = k % 3 == 0 ? ta + 0.01 * len(rng) : t(rng);
      if (ta > tb) std::swap(ta, tb);
      const Extrema e = pp.extrema(ta, tb);
      const auto [mn, mx] = range(ta, tb);
      const double scale = 1 + std::max(std::abs(e.min), std::abs(e.max));
      EXPECT_NEAR(mn, e.min, 1e-12 * scale) << f << " " << ta << " " << tb;
      EXPECT_NEAR(mx, e.max, 1e-12 * scale) << f << " " << ta << " " << tb;
    }
  }
}

TEST(Certification, TunnellingThroughThinWallIsFound) {
  // A 2 cm cube moves 1 m along x in 10 ms; a 1 mm wall at x = 0.5 lies between its start and
  // end. Samples at the plan's ends are both clear; the certified check must find the crossing.
  const RobotModel model = oneBodyRobot(makeBox({0.02, 0.02, 0.02}), Eigen::Vector3d::Zero());
  const Plan plan = linearPlan(0.01, {0.0, 0.0}, {1.0, 0.0});
  const auto r = certifyObstacle(plan, model, wallScene(0.5, 0.001), 0.01, 30, 1e-5);
  ASSERT_EQ(r.pairs.size(), 1u);
  EXPECT_TRUE(r.pairs[0].violated);
  ASSERT_FALSE(r.violations.empty());
  // The cube (half width 0.01) comes within the 1 cm margin of the wall's near face at
  // x = 0.4995 - 0.01 - 0.01 = 0.4795 m, i.e. at t = 4.795 ms.
  EXPECT_NEAR(r.violations.front().t, 0.004795, 2e-5);
}

// The same crossings between two links of one robot: a self pair's motion bound counts only the
// joints between the two links, and must still catch what passes between the samples.
detail::CertificationResult certifySelf(const Plan& plan, const RobotModel& model, double margin,
                                        double sample_period) {
  const CollisionModel cm = detail::buildCollisionModel(model, Scene{});
  VerifyOptions opt;
  opt.self_margin_m = margin;
  opt.sample_period_s = sample_period;
  std::vector<detail::PairSpec> pairs{
      {CheckKind::SelfCollision, 0, 1, margin, {{plan.startTime(), plan.endTime()}}}};
  return detail::certifyCollisions(plan, model, cm, test::oneBodyMap(), pairs, opt);
}

TEST(Certification, SelfCollisionTunnellingAndRotationAreFoundUnderABaseMovingBoth) {
  // The wall of TunnellingThroughThinWallIsFound, now carried by the robot's root link: the
  // cube on the arm crosses it in 10 ms while the base carries both 5 m sideways (a motion
  // that changes no distance between them and that the bound leaves out).
  const TriangleMesh wall = makeBox({0.001, 2, 2});
  const RobotModel model = oneBodyRobot(makeBox({0.02, 0.02, 0.02}), Eigen::Vector3d::Zero(), &wall,
                                        Eigen::Vector3d(0.5, 0, 0));
  Plan plan = linearPlan(0.01, {0.0, 0.0}, {1.0, 0.0});
  {
    std::vector<PlanWaypoint> w = plan.waypoints();
    w[1].p_WB.y() = 5.0;
    for (PlanWaypoint& p : w) p.v_WB = Eigen::Vector3d(0, 500, 0);
    plan = Plan("one", {"px", "ry"}, w, plan.support());
  }
  auto r = certifySelf(plan, model, 0.01, 1e-5);
  ASSERT_EQ(r.pairs.size(), 1u);
  EXPECT_TRUE(r.pairs[0].violated);
  ASSERT_FALSE(r.violations.empty());
  EXPECT_NEAR(r.violations.front().t, 0.004795, 2e-5);
  EXPECT_EQ(r.violations.front().kind, CheckKind::SelfCollision);
  // The rod of RotationDominatedGrazeOfACornerIsFound, the corner box on the root link.
  const double reach = 0.5 - 0.005 + 0.01;
  const TriangleMesh corner = makeBox({0.02, 0.02, 0.02});
  const RobotModel arm =
      oneBodyRobot(makeBox({0.01, 0.01, 0.5}), Eigen::Vector3d(0, 0, -0.25), &corner,
                   Eigen::Vector3d(-reach * std::sin(M_PI / 4), 0, -reach * std::cos(M_PI / 4)));
  r = certifySelf(linearPlan(0.02, {0.0, 0.0}, {0.0, M_PI / 2}), arm, 0.001, 1e-3);
  EXPECT_TRUE(r.pairs[0].violated);
  ASSERT_FALSE(r.violations.empty());
  EXPECT_NEAR(r.violations.front().t, 0.01, 0.004);
  // Clear of the wall, the same pair is certified: the bound is not just pessimistic.
  r = certifySelf(linearPlan(1.0, {0.0, 0.0}, {0.3, 0.5}), model, 0.01, 1e-3);
  EXPECT_FALSE(r.pairs[0].violated);
  EXPECT_DOUBLE_EQ(r.pairs[0].certified_fraction, 1.0);
}

TEST(Certification, ClearMotionIsCertified) {
  const RobotModel model = oneBodyRobot(makeBox({0.02, 0.02, 0.02}), Eigen::Vector3d::Zero());
  const Plan plan = linearPlan(1.0, {0.0, 0.0}, {0.3, 0.5});
  const auto r = certifyObstacle(plan, model, wallScene(0.5, 0.001), 0.01);
  EXPECT_FALSE(r.pairs[0].violated);
  EXPECT_FALSE(r.pairs[0].undecided);
  EXPECT_DOUBLE_EQ(r.pairs[0].certified_fraction, 1.0);
  EXPECT_TRUE(r.violations.empty());
  EXPECT_TRUE(r.undecided.empty());
  // Closest approach: at the end, cube at x = 0.3 rotated 0.5 rad: its corner reaches
  // 0.3 + 0.01 (cos 0.5 + sin 0.5) from the wall face at 0.4995.
  const double closest = 0.4995 - (0.3 + 0.01 * (std::cos(0.5) + std::sin(0.5)));
  EXPECT_GE(r.pairs[0].certified_lower_bound, 0.01);
  EXPECT_LE(r.pairs[0].certified_lower_bound, closest + 1e-9);
  // Without a mesh query min_distance is a lower bound (the hull distance at a queried instant,
  // or the certified bound).
  if (r.pairs[0].queries > 0) {
    EXPECT_GE(r.pairs[0].min_distance, closest - 1e-9);
  }
  EXPECT_GE(r.pairs[0].min_distance, r.pairs[0].certified_lower_bound);
}

TEST(Certification, RotationDominatedGrazeOfACornerIsFound) {
  // A 0.5 m rod on the rotating arm sweeps a quarter turn in 20 ms; a small box sits where the
  // rod's tip passes at 45 degrees. At both ends the rod is far from the box.
  TriangleMesh rod = makeBox({0.01, 0.01, 0.5});
  const RobotModel model = oneBodyRobot(rod, Eigen::Vector3d(0, 0, -0.25));
  const Plan plan = linearPlan(0.02, {0.0, 0.0}, {0.0, M_PI / 2});
  Scene s;
  // Rod tip at angle a: (-0.5 sin a, 0, -0.5 cos a) (rotation about +y). At 45 degrees the tip is
  // at (-0.354, 0, -0.354); put a 2 cm box so that the tip penetrates it by 5 mm.
  const double r = 0.5 - 0.005 + 0.01;
  s.obstacles.push_back({"corner",
                         Eigen::Vector3d(-r * std::sin(M_PI / 4), 0, -r * std::cos(M_PI / 4)),
                         Eigen::Vector3d(0.02, 0.02, 0.02)});
  const auto res = certifyObstacle(plan, model, s, 0.001);
  EXPECT_TRUE(res.pairs[0].violated);
  ASSERT_FALSE(res.violations.empty());
  EXPECT_NEAR(res.violations.front().t, 0.01, 0.004);
}

TEST(Certification, BodyInsideObstacleIsFound) {
  // A small cube entirely inside a big box: the surfaces never meet.
  const RobotModel model = oneBodyRobot(makeBox({0.02, 0.02, 0.02}), Eigen::Vector3d::Zero());
  const Plan plan = linearPlan(1.0, {0.5, 0.0}, {0.52, 0.0});
  Scene s;
  s.obstacles.push_back({"box", Eigen::Vector3d(0.5, 0, 0), Eigen::Vector3d(0.3, 0.3, 0.3)});
  const auto r = certifyObstacle(plan, model, s, 0.01);
  EXPECT_TRUE(r.pairs[0].violated);
  ASSERT_FALSE(r.violations.empty());
  EXPECT_NE(r.violations.front().detail.find("contained"), std::string::npos);
}

TEST(Certification, TouchingIsNeverCertifiedSafe) {
  // A static cube whose face is 0, +1e-9 and -1e-9 m from the wall, margin 0.
  for (double gap : {0.0, 1e-9, -1e-9}) {
    const RobotModel model = oneBodyRobot(makeBox({0.02, 0.02, 0.02}), Eigen::Vector3d::Zero());
    // Wall face at x = 0.4995; cube centred at x = 0.4995 - 0.01 - gap.
    const double x = 0.4995 - 0.01 - gap;
    const Plan plan = linearPlan(1.0, {x, 0.0}, {x, 0.0});
    const auto r = certifyObstacle(plan, model, wallScene(0.5, 0.001), 0.0, 20);
    EXPECT_TRUE(r.pairs[0].violated || r.pairs[0].undecided) << gap;
    EXPECT_LT(r.pairs[0].certified_fraction, 1.0) << gap;
  }
}

// ---- fast paths against their references -------------------------------------------------------

TEST(ExactCheck, FilteredDecisionMatchesBruteForceNearContact) {
  // Lumpy (non-convex) meshes posed at random near contact: the exact decision agrees with the
  // brute-force double distance wherever that is clear of the thresholds by more than 1e-9, and
  // a hint never changes the answer.
  std::mt19937 rng(11);
  const TriangleMesh a = lumpy(0.1, 21), b = lumpy(0.08, 22);
  std::uniform_real_distribution<double> u(-1, 1);
  int intersecting = 0, below = 0, above = 0;
  for (int i = 0; i < 150; ++i) {
    const Eigen::Isometry3d XA = randomPose(rng, 0.05);
    Eigen::Isometry3d XB = randomPose(rng, 0.0);
    XB.translation() = XA.translation() + Eigen::Vector3d(0.17 + 0.05 * u(rng), 0.02 * u(rng), 0);
    const MeshDistance brute = meshDistance(a, XA, b, XB);
    const double margin = 0.01;
    const auto ex = detail::exactDistanceBelow(a, XA, b, XB, margin, 1e-6);
    if (brute.intersecting) {
      EXPECT_TRUE(ex.intersecting) << i;
      EXPECT_TRUE(ex.below_margin) << i;
      ++intersecting;
    } else if (brute.distance < margin - 1e-9) {
      EXPECT_TRUE(ex.below_margin) << i;
      EXPECT_FALSE(ex.intersecting) << i;
      EXPECT_NEAR(ex.distance, brute.distance, 1e-9) << i;
      ++below;
    } else if (brute.distance > margin + 1e-9) {
      EXPECT_FALSE(ex.below_margin) << i;
    }
    if (!brute.intersecting && brute.distance > margin) ++above;
    // A hint (here: every fifth a wrong pair) gives the same answer.
    const int ha = i % 5 == 0 ? 0 : brute.triangle_a, hb = i % 5 == 0 ? 3 : brute.triangle_b;
    const auto hinted = detail::exactDistanceBelow(a, XA, b, XB, margin, 1e-6, ha, hb);
    EXPECT_EQ(hinted.intersecting, ex.intersecting) << i;
    EXPECT_EQ(hinted.below_margin, ex.below_margin) << i;
  }
  EXPECT_GT(intersecting, 10);
  EXPECT_GT(below, 10);
  EXPECT_GT(above, 10);
}

/** Certifies with and without skipping futile queries and checks that every decision agrees:
 *  the skip changes only which instants are queried. */
void expectSameDecisions(const Plan& plan, const RobotModel& model, const Scene& scene,
                         double margin, double sample_period) {
  const CollisionModel cm = detail::buildCollisionModel(model, scene);
  VerifyOptions opt;
  opt.obstacle_margin_m = margin;
  opt.sample_period_s = sample_period;
  std::vector<detail::PairSpec> pairs{
      {CheckKind::Obstacle, 0, 0, margin, {{plan.startTime(), plan.endTime()}}}};
  const auto full =
      detail::certifyCollisions(plan, model, cm, test::oneBodyMap(), pairs, opt, false, false);
  const auto fast =
      detail::certifyCollisions(plan, model, cm, test::oneBodyMap(), pairs, opt, false, true);
  ASSERT_EQ(full.pairs.size(), fast.pairs.size());
  EXPECT_EQ(full.nodes, fast.nodes);  // the same bisection
  for (std::size_t p = 0; p < full.pairs.size(); ++p) {
    const PairResult &a = full.pairs[p], &b = fast.pairs[p];
    EXPECT_EQ(a.violated, b.violated);
    EXPECT_EQ(a.undecided, b.undecided);
    EXPECT_DOUBLE_EQ(a.certified_fraction, b.certified_fraction);
    EXPECT_DOUBLE_EQ(a.certified_lower_bound, b.certified_lower_bound);
    EXPECT_LE(b.queries, a.queries);
    // Fewer queried instants: the fast minimum is over a subset of the full one's instants;
    // with no mesh distance measured it is a lower bound (a hull distance at a queried instant,
    // or the certified lower bound).
    if (b.queries > 0) {
      EXPECT_GE(b.min_distance, a.min_distance - 1e-12);
    } else {
      EXPECT_GE(b.min_distance, b.certified_lower_bound);
    }
    if (a.violated) {
      EXPECT_EQ(a.min_distance, b.min_distance);
    }
  }
  ASSERT_EQ(full.violations.empty(), fast.violations.empty());
  if (!full.violations.empty()) {
    // The first violation is located to the sample period either way.
    EXPECT_NEAR(full.violations.front().t, fast.violations.front().t, 2 * sample_period);
  }
  EXPECT_EQ(full.undecided.size(), fast.undecided.size());
}

TEST(Certification, SkippingFutileQueriesChangesNoDecision) {
  const RobotModel cube = oneBodyRobot(makeBox({0.02, 0.02, 0.02}), Eigen::Vector3d::Zero());
  // Tunnelling, clear motion, a slow approach to within the margin, and touching.
  expectSameDecisions(linearPlan(0.01, {0.0, 0.0}, {1.0, 0.0}), cube, wallScene(0.5, 0.001), 0.01,
                      1e-5);
  expectSameDecisions(linearPlan(1.0, {0.0, 0.0}, {0.3, 0.5}), cube, wallScene(0.5, 0.001), 0.01,
                      1e-3);
  expectSameDecisions(linearPlan(2.0, {0.0, 0.0}, {0.47, 0.2}), cube, wallScene(0.5, 0.001), 0.01,
                      1e-3);
  const double x = 0.4995 - 0.01;
  expectSameDecisions(linearPlan(1.0, {x, 0.0}, {x, 0.0}), cube, wallScene(0.5, 0.001), 0.0, 1e-3);
  TriangleMesh rod = makeBox({0.01, 0.01, 0.5});
  const RobotModel arm = oneBodyRobot(rod, Eigen::Vector3d(0, 0, -0.25));
  Scene s;
  const double r = 0.5 - 0.005 + 0.01;
  s.obstacles.push_back({"corner",
                         Eigen::Vector3d(-r * std::sin(M_PI / 4), 0, -r * std::cos(M_PI / 4)),
                         Eigen::Vector3d(0.02, 0.02, 0.02)});
  expectSameDecisions(linearPlan(0.02, {0.0, 0.0}, {0.0, M_PI / 2}), arm, s, 0.001, 1e-3);
  // A lumpy body swinging past the wall's edge.
  const RobotModel lump = oneBodyRobot(lumpy(0.05, 7), Eigen::Vector3d(0, 0, -0.2));
  expectSameDecisions(linearPlan(1.0, {0.2, -1.0}, {0.3, 1.0}), lump, wallScene(0.5, 0.01), 0.005,
                      1e-3);
}

TEST(Certification, CertifiedBoundHoldsUnderBruteForceSamplingAt0p1ms) {
  // Independent oracle: the mesh distance by brute force over all triangle pairs every 0.1 ms
  // never goes below the certified lower bound (nor the margin) of a certified pair.
  const TriangleMesh mesh = lumpy(0.05, 8);
  const RobotModel model = oneBodyRobot(mesh, Eigen::Vector3d(0, 0, -0.2));
  const Plan plan = linearPlan(0.2, {0.0, -0.6}, {0.25, 0.6});
  const Scene scene = wallScene(0.5, 0.01);
  const auto r = certifyObstacle(plan, model, scene, 0.005);
  ASSERT_EQ(r.pairs.size(), 1u);
  ASSERT_DOUBLE_EQ(r.pairs[0].certified_fraction, 1.0);
  ASSERT_FALSE(r.pairs[0].violated);
  const CollisionModel cm = detail::buildCollisionModel(model, scene);
  const detail::PlanModelMap map = test::oneBodyMap();
  double lowest = 1e9;
  for (int k = 0; k <= 2000; ++k) {
    const PlanState st = plan.state(1e-4 * k);
    const auto X = forwardKinematics(model, st.X_WB, detail::modelConfiguration(map, st, 2));
    const MeshDistance d = meshDistance(cm.links[0].mesh, X[static_cast<std::size_t>(2)],
                                        cm.obstacles[0].mesh, Eigen::Isometry3d::Identity());
    lowest = std::min(lowest, d.distance);
  }
  EXPECT_GE(lowest, r.pairs[0].certified_lower_bound - 1e-12);
  EXPECT_GE(lowest, 0.005);
  RecordProperty("lowest_sampled_m", std::to_string(lowest));
}
}  // namespace
}  // namespace clearstep
