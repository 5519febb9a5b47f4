// Link collision geometry and hulls (link_hulls.h): the cached result equals a fresh build, each
// hull encloses its link's mesh, and the cache never serves one model's geometry for another's.
#include <clearstep/geometry/link_hulls.h>
#include <clearstep/geometry/robot_loader.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>

namespace {

using namespace clearstep;

/** Largest signed distance of a point of `points` outside any face plane of the hull, m. */
double worstOutside(const TriangleMesh& hull, const std::vector<Eigen::Vector3d>& points) {
  double worst = -1;
  for (const auto& t : hull.triangles) {
    const Eigen::Vector3d& a = hull.vertices[static_cast<std::size_t>(t[0])];
    const Eigen::Vector3d n = (hull.vertices[static_cast<std::size_t>(t[1])] - a)
                                  .cross(hull.vertices[static_cast<std::size_t>(t[2])] - a)
                                  .normalized();
    for (const Eigen::Vector3d& p : points) worst = std::max(worst, n.dot(p - a));
  }
  return worst;
}

TEST(LinkCollisionGeometry, Hrp2HullsEncloseTheirMeshesAndTheCacheEqualsAFreshBuild) {
  const RobotModel model = loadRobot(std::string(CLEARSTEP_MESHES_DIR) + "/hrp2/hrp2.urdf");
  const auto cached = linkCollisionGeometry(model);
  EXPECT_EQ(cached, linkCollisionGeometry(model)) << "the second call is served from the cache";
  const std::vector<LinkCollisionGeometry> fresh = buildLinkCollisionGeometry(model);
  ASSERT_EQ(cached->size(), model.links().size());
  std::size_t with_geometry = 0;
  for (std::size_t l = 0; l < fresh.size(); ++l) {
    const std::string& name = model.links()[l].name;
    EXPECT_EQ((*cached)[l].mesh.vertices, fresh[l].mesh.vertices) << name;
    EXPECT_EQ((*cached)[l].hull.vertices, fresh[l].hull.vertices) << name;
    std::size_t shape_vertices = 0;
    for (const LinkGeometry& g : model.links()[l].collision) {
      shape_vertices += g.mesh->vertices.size();
      // The first vertex of each shape, posed by its X_LG, is in the link's mesh.
      if (g.mesh->vertices.empty()) continue;
      const Eigen::Vector3d p = g.X_LG * g.mesh->vertices.front();
      bool found = false;
      for (const Eigen::Vector3d& v : fresh[l].mesh.vertices)
        found = found || (v - p).norm() < 1e-12;
      EXPECT_TRUE(found) << name;
    }
    EXPECT_EQ(fresh[l].mesh.vertices.size(), shape_vertices) << name;
    if (shape_vertices == 0) continue;
    ++with_geometry;
    ASSERT_FALSE(fresh[l].hull.triangles.empty()) << name;
    EXPECT_LE(fresh[l].hull.vertices.size(), fresh[l].mesh.vertices.size()) << name;
    EXPECT_LT(worstOutside(fresh[l].hull, fresh[l].mesh.vertices), 1e-9) << name;
  }
  EXPECT_GT(with_geometry, 20u);
}

/** One link carrying `mesh`: the cache key differs only in the mesh. */
RobotModel oneLink(const TriangleMesh& mesh) {
  Link link;
  link.name = "body";
  link.inertial.mass = 1;
  LinkGeometry g;
  g.mesh = std::make_shared<const TriangleMesh>(mesh);
  g.source = "test";
  link.collision.push_back(g);
  return RobotModel("one", {link}, {});
}

TEST(LinkCollisionGeometry, TheCacheNeverServesAnotherModelsGeometry) {
  // The same names and pose; the meshes differ by 1e-12 m in one vertex, or in size.
  const TriangleMesh small = makeBox({0.02, 0.02, 0.02}), big = makeBox({0.2, 0.2, 0.2});
  TriangleMesh nudged_mesh = small;
  nudged_mesh.vertices[0].x() += 1e-12;
  const TriangleMesh& nudged = nudged_mesh;
  for (int round = 0; round < 2; ++round)  // the second round is served from the cache
    for (const TriangleMesh* m : {&small, &big, &nudged}) {
      const auto g = linkCollisionGeometry(oneLink(*m));
      ASSERT_EQ(g->size(), 1u);
      EXPECT_EQ((*g)[0].mesh.vertices, m->vertices) << "round " << round;
      EXPECT_EQ((*g)[0].hull.vertices.size(), 8u) << "round " << round;
    }
  // More distinct geometries than the cache holds (4): the oldest is rebuilt, equal to before.
  const auto first = linkCollisionGeometry(oneLink(small));
  for (double s : {0.3, 0.4, 0.5, 0.6}) linkCollisionGeometry(oneLink(makeBox({s, s, s})));
  const auto again = linkCollisionGeometry(oneLink(small));
  EXPECT_NE(first, again);
  EXPECT_EQ((*first)[0].hull.vertices, (*again)[0].hull.vertices);
}

TEST(LinkCollisionGeometry, TheSameMeshObjectUnderAnotherPoseIsAnotherGeometry) {
  // A model and its copy share their mesh objects: one geometry. The same mesh object under a
  // shape pose moved by 1e-12 m must not be served the first model's geometry.
  const RobotModel model = oneLink(makeBox({0.05, 0.05, 0.05}));
  const RobotModel copy = model;
  const auto g = linkCollisionGeometry(model);
  EXPECT_EQ(g, linkCollisionGeometry(copy));
  std::vector<Link> links = model.links();
  links[0].collision[0].X_LG.translation().x() += 1e-12;
  ASSERT_EQ(links[0].collision[0].mesh, model.links()[0].collision[0].mesh);
  const RobotModel moved("one", links, {});
  const auto h = linkCollisionGeometry(moved);
  EXPECT_NE(g, h);
  EXPECT_NE((*g)[0].mesh.vertices, (*h)[0].mesh.vertices);
  EXPECT_EQ((*h)[0].mesh.vertices, buildLinkCollisionGeometry(moved)[0].mesh.vertices);
}

TEST(MaxDot, EqualsAPlainScanForEveryCountAndSkipsNaN) {
  // Oracle: a plain scan. Counts 0..13 cover every remainder of the four-way split; the maximum
  // is put at every position once; a NaN point is skipped as the scan's std::max skips it.
  std::mt19937 rng(29);
  std::uniform_real_distribution<double> u(-1, 1);
  for (std::size_t n = 0; n <= 13; ++n)
    for (std::size_t top = 0; top < std::max<std::size_t>(n, 1); ++top) {
      std::vector<Eigen::Vector3d> p(n);
      for (auto& v : p) v = Eigen::Vector3d(u(rng), u(rng), u(rng));
      const Eigen::Vector3d d = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
      if (n > 0) p[top] = 5.0 * d;  // the largest projection, at position `top`
      if (n > 2) p[(top + 1) % n] = Eigen::Vector3d::Constant(std::nan(""));
      double scan = -std::numeric_limits<double>::infinity();
      for (const auto& v : p) scan = std::max(scan, d.dot(v));
      EXPECT_EQ(maxDot(p, d), scan) << n << " " << top;
      if (n > 0) {
        EXPECT_EQ(maxDot(p, d), d.dot(p[top])) << n << " " << top;
      }
    }
}

}  // namespace
