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

namespace {

/** What a model's collision geometry is built from, by identity: the model and link names and
 *  each collision shape's pose, byte for byte, and each shape's mesh object. The meshes are
 *  immutable and held here, so their addresses are not reused while an entry is cached: equal
 *  identities mean equal collisionGeometryKey()s, and comparing them costs a few hundred bytes
 *  instead of every mesh byte (building that key took about 0.6 ms for HRP-2, per call). */
struct GeometryIdentity {
  std::string bytes;
  std::vector<std::shared_ptr<const TriangleMesh>> meshes;
  bool operator==(const GeometryIdentity& o) const {
    return bytes == o.bytes && meshes == o.meshes;
  }
};

GeometryIdentity identityOf(const RobotModel& model) {
  GeometryIdentity id;
  id.bytes = model.name();
  id.bytes += '\0';
  for (const Link& link : model.links()) {
    id.bytes += link.name;
    id.bytes += '\0';
    for (const LinkGeometry& g : link.collision) {
      id.bytes.append(reinterpret_cast<const char*>(g.X_LG.matrix().data()), 16 * sizeof(double));
      id.meshes.push_back(g.mesh);
    }
    id.bytes += '\1';
  }
  return id;
}

}  // namespace

std::shared_ptr<const std::vector<LinkCollisionGeometry>> linkCollisionGeometry(
    const RobotModel& model) {
  using Shared = std::shared_ptr<const std::vector<LinkCollisionGeometry>>;
  // The same mesh objects first (models loaded once and planned many times); else the same
  // bytes (a model loaded again from the same files).
  static detail::RecentCache<GeometryIdentity, Shared> by_identity;
  static detail::RecentCache<std::string, std::vector<LinkCollisionGeometry>> by_bytes;
  return *by_identity.get(identityOf(model), [&model] {
    return by_bytes.get(collisionGeometryKey(model),
                        [&model] { return buildLinkCollisionGeometry(model); });
  });
}

}  // namespace clearstep
