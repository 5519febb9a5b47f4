#pragma once
/** @file Exact brute-force distance queries between triangles and triangle meshes.
 *
 * These are deliberately simple (no bounding-volume hierarchy, only a conservative
 * bounding-box cull that never changes the answer): they are the independent oracle that the
 * FCL-based checks are tested against, and a fallback for small meshes. All points are in one
 * common frame, called W below; distances are in metres.
 *
 * @warning Floating-point arithmetic: a pair that touches or penetrates by less than about
 * 1e-15 of the coordinates' magnitude may be reported as either intersecting (distance 0) or
 * separated by a distance of that order. Distances are otherwise accurate to rounding.
 */
#include <clearstep/geometry/mesh.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstddef>

namespace clearstep {

/** A triangle given by its three corners, m. */
using Triangle3 = std::array<Eigen::Vector3d, 3>;

/** Triangle t of the mesh (its three corners), in the mesh frame. No index check (hot paths). */
inline Triangle3 meshTriangle(const TriangleMesh& m, std::size_t t) {
  const auto& ids = m.triangles[t];
  return {m.vertices[static_cast<std::size_t>(ids[0])],
          m.vertices[static_cast<std::size_t>(ids[1])],
          m.vertices[static_cast<std::size_t>(ids[2])]};
}

/** Triangle t of the mesh posed by X_WM (X_WM * corner), in W. No index check (hot paths). */
inline Triangle3 posedTriangle(const TriangleMesh& m, const Eigen::Isometry3d& X_WM,
                               std::size_t t) {
  const auto& ids = m.triangles[t];
  return {X_WM * m.vertices[static_cast<std::size_t>(ids[0])],
          X_WM * m.vertices[static_cast<std::size_t>(ids[1])],
          X_WM * m.vertices[static_cast<std::size_t>(ids[2])]};
}

/** Closest point of the closed triangle (a, b, c) to point p (a degenerate triangle is treated
 *  as the segment or point it collapses to). m. */
Eigen::Vector3d closestPointOnTriangle(const Eigen::Vector3d& p, const Triangle3& t);

/** Closest points between two closed segments [p0, p1] and [q0, q1]. */
struct SegmentClosestPoints {
  double distance = 0;                          ///< |p - q|, m
  Eigen::Vector3d p = Eigen::Vector3d::Zero();  ///< on [p0, p1], m
  Eigen::Vector3d q = Eigen::Vector3d::Zero();  ///< on [q0, q1], m
  double s = 0;                                 ///< p = p0 + s (p1 - p0), s in [0, 1]
  double t = 0;                                 ///< q = q0 + t (q1 - q0), t in [0, 1]
};

/** Closest points between two segments; handles parallel and zero-length segments. */
SegmentClosestPoints closestPointsOnSegments(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                                             const Eigen::Vector3d& q0, const Eigen::Vector3d& q1);

/** True when the closed triangles share at least one point (touching counts), including the
 *  coplanar case. When `point` is given and the result is true, it receives a common point. */
bool trianglesIntersect(const Triangle3& a, const Triangle3& b, Eigen::Vector3d* point = nullptr);

/** Result of a triangle–triangle distance query. */
struct TriangleDistance {
  double distance = 0;                            ///< m, >= 0; 0 when they intersect
  Eigen::Vector3d p_A = Eigen::Vector3d::Zero();  ///< witness point on triangle A, m
  Eigen::Vector3d p_B =
      Eigen::Vector3d::Zero();  ///< witness point on triangle B, m; |p_B - p_A| = distance
  bool intersecting = false;    ///< the triangles share a point
};

/** Exact distance between two closed triangles: 0 (with a common point as both witnesses) when
 *  they intersect, otherwise the minimum over the six vertex–triangle and nine edge–edge
 *  feature pairs, which contains the minimum for disjoint triangles. */
TriangleDistance triangleDistance(const Triangle3& a, const Triangle3& b);

/** Result of a mesh–mesh distance query; points are in the common frame W. */
struct MeshDistance {
  double distance = 0;                             ///< m, >= 0; 0 when some triangles intersect
  Eigen::Vector3d p_WA = Eigen::Vector3d::Zero();  ///< witness point on mesh A's surface, in W, m
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();  ///< witness point on mesh B's surface, in W, m
  int triangle_a = -1;                             ///< index of the triangle of A holding p_WA
  int triangle_b = -1;                             ///< index of the triangle of B holding p_WB
  bool intersecting = false;                       ///< some triangle pair intersects
};

/** Minimum distance between the surfaces of mesh A posed at X_WA and mesh B posed at X_WB, by
 *  brute force over all triangle pairs (a pair is skipped only when the distance between the
 *  two triangles' bounding boxes already exceeds the best distance found, which cannot change
 *  the result). The surfaces are compared, not the solids: a mesh lying entirely inside the
 *  other without touching its surface gives a positive distance. Cost O(|A| |B|).
 *  @throws std::invalid_argument when a mesh has no triangles or an out-of-range index. */
MeshDistance meshDistance(const TriangleMesh& a, const Eigen::Isometry3d& X_WA,
                          const TriangleMesh& b, const Eigen::Isometry3d& X_WB);

}  // namespace clearstep
