#pragma once
// Private to clearstep::verify: the immutable collision geometry of a robot and a scene, built
// once and shared by all threads (FCL geometry objects are only read by queries), plus the
// per-link lever arms used to bound link motion.
#include <clearstep/geometry/mesh.h>
#include <clearstep/geometry/robot_model.h>
#include <clearstep/verify/scene.h>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/math/bv/OBBRSS.h>

#include <memory>
#include <string>
#include <vector>

namespace clearstep::detail {

using BvhModel = fcl::BVHModel<fcl::OBBRSSd>;

/** The FCL BVH (OBBRSS) of a mesh, in the mesh frame. */
std::shared_ptr<BvhModel> makeBvh(const TriangleMesh& mesh);

/** The collision geometry of one body (a link in its link frame, or an obstacle in W). */
struct BodyGeometry {
  std::string name;
  int link = -1;                       ///< model link index, -1 for an obstacle
  TriangleMesh mesh;                   ///< all collision meshes of the link, in the link frame
  std::shared_ptr<BvhModel> bvh;       ///< FCL BVH of `mesh`
  std::shared_ptr<fcl::Convexd> hull;  ///< FCL convex hull of `mesh` (null if degenerate)
  std::vector<Eigen::Vector3d> hull_vertices;  ///< hull vertices (subset of mesh vertices)
  /** The hull's vertex adjacency (hullAdjacency(), CSR) for GJK's support queries; empty
   *  without a hull. */
  std::vector<int> hull_offsets, hull_neighbours;
  Eigen::Vector3d sphere_center = Eigen::Vector3d::Zero();  ///< bounding sphere, body frame
  double sphere_radius = 0;
  double radius = 0;  ///< max |p| over vertices: distance bound from the frame origin, m
};

/** Collision geometry for the model's links that have collision meshes and for the scene's
 *  obstacle boxes (as 12-triangle meshes in W). */
struct CollisionModel {
  std::vector<BodyGeometry> links;      ///< only links with geometry
  std::vector<int> body_of_link;        ///< model link -> index in links, or -1
  std::vector<BodyGeometry> obstacles;  ///< posed in W (identity transform)
  /** lever[l][j]: upper bound on the distance from joint j's axis point (its child frame
   *  origin) to any point of link l, for any configuration; 0 when j is not on l's path.
   *  lever_base[l]: same from the base origin. m. */
  std::vector<std::vector<double>> lever;
  std::vector<double> lever_base;
};

/** @throws std::invalid_argument when the model has no collision geometry.
 *  The link bodies (BVHs, hulls: most of the cost) are kept for the last few models built in
 *  this process (keyed by the model's name, link names and the bytes of every collision mesh
 *  and its pose, so a changed or different model never gets another's geometry) and shared,
 *  read-only, by later calls; the obstacles and lever arms are built each time. */
CollisionModel buildCollisionModel(const RobotModel& model, const Scene& scene);

/** buildCollisionModel() without the cache (for the benchmark's cold figure). */
CollisionModel buildCollisionModelUncached(const RobotModel& model, const Scene& scene);

}  // namespace clearstep::detail
