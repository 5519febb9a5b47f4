#pragma once
/** @file
 * Each link's collision geometry as one mesh and its convex hull, computed once per distinct
 * geometry in a process: the planner's self-clearance bound and the verifier's first distance
 * bounds both start from these hulls, and qhull is too slow to run on every plan() call.
 */
#include <clearstep/geometry/mesh.h>
#include <clearstep/geometry/robot_model.h>

#include <algorithm>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace clearstep {

/** One link's collision geometry in its link frame. */
struct LinkCollisionGeometry {
  TriangleMesh mesh;  ///< all the link's collision shapes, each posed by its X_LG, appended
  TriangleMesh hull;  ///< convexHull(mesh.vertices): empty when degenerate (see convexHull())
};

/** Index = link index; links without collision geometry get empty meshes. The result is shared
 *  from a process-wide cache of the 4 most recently used geometries, keyed by
 *  collisionGeometryKey() (equal keys mean equal geometry: no hash that could collide), and
 *  found first by the identity of the model's (immutable, shared) mesh objects, names and
 *  shape poses, which the cache holds so that no other mesh can take their addresses.
 *  Thread-safe. */
std::shared_ptr<const std::vector<LinkCollisionGeometry>> linkCollisionGeometry(
    const RobotModel& model);

/** The same, built now without the cache (for tests that compare the two). */
std::vector<LinkCollisionGeometry> buildLinkCollisionGeometry(const RobotModel& model);

/** Everything linkCollisionGeometry() depends on, byte for byte: the model and link names, and
 *  each collision mesh's vertices, triangles and pose. */
std::string collisionGeometryKey(const RobotModel& model);

/** max over the points p of d.p (the support value of their hull along d), -infinity for no
 *  points. Four running maxima, so that the comparisons do not wait on each other; max is
 *  exact, so the result is that of a plain scan. A NaN product is skipped. */
inline double maxDot(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& d) {
  constexpr double kLow = -std::numeric_limits<double>::infinity();
  double m[4] = {kLow, kLow, kLow, kLow};
  std::size_t i = 0;
  for (; i + 4 <= points.size(); i += 4)
    for (std::size_t k = 0; k < 4; ++k) m[k] = std::max(m[k], d.dot(points[i + k]));
  for (; i < points.size(); ++i) m[0] = std::max(m[0], d.dot(points[i]));
  return std::max(std::max(m[0], m[1]), std::max(m[2], m[3]));
}

}  // namespace clearstep
