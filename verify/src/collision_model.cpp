#include "collision_model.h"
#include "hull_gjk.h"

#include <clearstep/geometry/link_hulls.h>
#include <clearstep/geometry/recent_cache.h>

#include <algorithm>
#include <cstdio>
#include <stdexcept>

namespace clearstep::detail {

std::shared_ptr<BvhModel> makeBvh(const TriangleMesh& mesh) {
  auto bvh = std::make_shared<BvhModel>();
  std::vector<fcl::Vector3d> v(mesh.vertices.begin(), mesh.vertices.end());
  std::vector<fcl::Triangle> t;
  t.reserve(mesh.triangles.size());
  for (const auto& tri : mesh.triangles)
    t.emplace_back(static_cast<std::size_t>(tri[0]), static_cast<std::size_t>(tri[1]),
                   static_cast<std::size_t>(tri[2]));
  bvh->beginModel(static_cast<int>(t.size()), static_cast<int>(v.size()));
  bvh->addSubModel(v, t);
  bvh->endModel();
  return bvh;
}

namespace {

BodyGeometry makeBody(std::string name, int link, TriangleMesh mesh, const TriangleMesh& hull) {
  BodyGeometry b;
  b.name = std::move(name);
  b.link = link;
  b.mesh = std::move(mesh);
  b.bvh = makeBvh(b.mesh);
  if (!hull.triangles.empty()) {
    b.hull_vertices = hull.vertices;
    hullAdjacency(hull.triangles, hull.vertices.size(), b.hull_offsets, b.hull_neighbours);
    auto verts =
        std::make_shared<std::vector<fcl::Vector3d>>(hull.vertices.begin(), hull.vertices.end());
    auto faces = std::make_shared<std::vector<int>>();
    for (const auto& tri : hull.triangles) faces->insert(faces->end(), {3, tri[0], tri[1], tri[2]});
    b.hull = std::make_shared<fcl::Convexd>(verts, static_cast<int>(hull.triangles.size()), faces);
  } else {
    b.hull_vertices = b.mesh.vertices;
  }
  const Eigen::AlignedBox3d box = boundingBox(b.mesh);
  b.sphere_center = box.center();
  for (const Eigen::Vector3d& p : b.mesh.vertices) {
    b.sphere_radius = std::max(b.sphere_radius, (p - b.sphere_center).norm());
    b.radius = std::max(b.radius, p.norm());
  }
  return b;
}

/** The link bodies of a model and which link each belongs to. */
struct LinkBodies {
  std::vector<BodyGeometry> links;
  std::vector<int> body_of_link;
};

LinkBodies buildLinkBodies(const RobotModel& model,
                           const std::vector<LinkCollisionGeometry>& geometry) {
  LinkBodies out;
  const std::size_t n_links = model.links().size();
  out.body_of_link.assign(n_links, -1);
  for (std::size_t l = 0; l < n_links; ++l) {
    if (model.links()[l].collision.empty()) continue;
    out.body_of_link[l] = static_cast<int>(out.links.size());
    out.links.push_back(
        makeBody(model.links()[l].name, static_cast<int>(l), geometry[l].mesh, geometry[l].hull));
  }
  return out;
}

/** The link bodies (with their FCL BVHs and hulls) of the model's collision geometry, keyed by
 *  the shared geometry itself: an entry holds it, so its address is not reused while cached. */
std::shared_ptr<const LinkBodies> cachedLinkBodies(const RobotModel& model) {
  using Geometry = std::shared_ptr<const std::vector<LinkCollisionGeometry>>;
  static RecentCache<Geometry, LinkBodies> cache;
  const Geometry geometry = linkCollisionGeometry(model);
  return cache.get(geometry, [&] { return buildLinkBodies(model, *geometry); });
}

CollisionModel finishCollisionModel(const RobotModel& model, const Scene& scene,
                                    const LinkBodies& bodies) {
  CollisionModel cm;
  const std::size_t n_links = model.links().size();
  cm.links = bodies.links;
  cm.body_of_link = bodies.body_of_link;
  if (cm.links.empty())
    throw std::invalid_argument("buildCollisionModel(): model '" + model.name() +
                                "' has no collision geometry");
  for (const SceneBox& box : scene.obstacles) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = box.p_WC;
    TriangleMesh mesh = transformed(makeBox(box.size), X);
    const TriangleMesh hull = convexHull(mesh.vertices);
    cm.obstacles.push_back(makeBody(box.name, -1, std::move(mesh), hull));
  }
  // Lever arms: the distance from joint j's frame origin to link l's frame origin is at most the
  // sum of the joint offsets after j on the path (plus prismatic travel); add the link radius.
  const std::size_t n_joints = model.joints().size();
  cm.lever.assign(n_links, std::vector<double>(n_joints, 0.0));
  cm.lever_base.assign(n_links, 0.0);
  for (std::size_t l = 0; l < n_links; ++l) {
    const int body = cm.body_of_link[l];
    const double r = body >= 0 ? cm.links[static_cast<std::size_t>(body)].radius : 0.0;
    double chain = 0;  // offsets from the current joint's frame to link l's frame
    for (int li = static_cast<int>(l); li >= 0;) {
      const int ji = model.links()[static_cast<std::size_t>(li)].parent_joint;
      if (ji < 0) break;
      const Joint& j = model.joints()[static_cast<std::size_t>(ji)];
      cm.lever[l][static_cast<std::size_t>(ji)] = chain + r;
      chain += j.X_PJ.translation().norm();
      if (j.type == JointType::Prismatic)
        chain += std::max(std::abs(j.limits.lower), std::abs(j.limits.upper));
      li = j.parent_link;
    }
    cm.lever_base[l] = chain + r;
  }
  return cm;
}

}  // namespace

CollisionModel buildCollisionModel(const RobotModel& model, const Scene& scene) {
  return finishCollisionModel(model, scene, *cachedLinkBodies(model));
}

CollisionModel buildCollisionModelUncached(const RobotModel& model, const Scene& scene) {
  return finishCollisionModel(model, scene,
                              buildLinkBodies(model, buildLinkCollisionGeometry(model)));
}

}  // namespace clearstep::detail
