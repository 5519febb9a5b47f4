// Link collision meshes and their convex hulls, cached per distinct geometry (link_hulls.h).
#include <clearstep/geometry/link_hulls.h>
#include <clearstep/geometry/recent_cache.h>

namespace clearstep {

std::vector<LinkCollisionGeometry> buildLinkCollisionGeometry(const RobotModel& model) {
  std::vector<LinkCollisionGeometry> out(model.links().size());
  for (std::size_t l = 0; l < out.size(); ++l) {
    for (const LinkGeometry& g : model.links()[l].collision)
      append(out[l].mesh, transformed(*g.mesh, g.X_LG));
    if (!out[l].mesh.vertices.empty()) out[l].hull = convexHull(out[l].mesh.vertices);
  }
  return out;
}

std::string collisionGeometryKey(const RobotModel& model) {
  std::string key = model.name();
  auto bytes = [&key](const void* data, std::size_t n) {
    key.append(static_cast<const char*>(data), n);
  };
  key += '\0';
  for (const Link& link : model.links()) {
    key += link.name;
    key += '\0';
    for (const LinkGeometry& g : link.collision) {
      const std::size_t nv = g.mesh->vertices.size(), nt = g.mesh->triangles.size();
      bytes(&nv, sizeof nv);
      bytes(&nt, sizeof nt);
      for (const Eigen::Vector3d& v : g.mesh->vertices) bytes(v.data(), 3 * sizeof(double));
      for (const auto& t : g.mesh->triangles) bytes(t.data(), sizeof t);
      bytes(g.X_LG.matrix().data(), 16 * sizeof(double));
    }
    key += '\1';
  }
  return key;
}

std::shared_ptr<const std::vector<LinkCollisionGeometry>> linkCollisionGeometry(
    const RobotModel& model) {
  static detail::RecentCache<std::string, std::vector<LinkCollisionGeometry>> cache;
  return cache.get(collisionGeometryKey(model),
                   [&model] { return buildLinkCollisionGeometry(model); });
}

}  // namespace clearstep
