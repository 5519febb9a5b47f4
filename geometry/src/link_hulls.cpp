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

namespace {

/** Appends the model and link names to `bytes`, with separators, and calls
 *  shape(bytes, geometry) for each collision shape in order: the layout shared by the byte key
 *  and the identity below. */
template <class Shape>
void describeGeometry(const RobotModel& model, std::string& bytes, Shape&& shape) {
  bytes += model.name();
  bytes += '\0';
  for (const Link& link : model.links()) {
    bytes += link.name;
    bytes += '\0';
    for (const LinkGeometry& g : link.collision) shape(bytes, g);
    bytes += '\1';
  }
}

void appendBytes(std::string& key, const void* data, std::size_t n) {
  key.append(static_cast<const char*>(data), n);
}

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
  describeGeometry(model, id.bytes, [&id](std::string& bytes, const LinkGeometry& g) {
    appendBytes(bytes, g.X_LG.matrix().data(), 16 * sizeof(double));
    id.meshes.push_back(g.mesh);
  });
  return id;
}

}  // namespace

std::string collisionGeometryKey(const RobotModel& model) {
  std::string key;
  describeGeometry(model, key, [](std::string& bytes, const LinkGeometry& g) {
    const std::size_t nv = g.mesh->vertices.size(), nt = g.mesh->triangles.size();
    appendBytes(bytes, &nv, sizeof nv);
    appendBytes(bytes, &nt, sizeof nt);
    for (const Eigen::Vector3d& v : g.mesh->vertices)
      appendBytes(bytes, v.data(), 3 * sizeof(double));
    for (const auto& t : g.mesh->triangles) appendBytes(bytes, t.data(), sizeof t);
    appendBytes(bytes, g.X_LG.matrix().data(), 16 * sizeof(double));
  });
  return key;
}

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
