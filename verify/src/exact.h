#pragma once
// Private to clearstep::verify: exact (CGAL) re-decision of near-contact and contact cases on
// posed triangles. CGAL types stay in exact.cpp.
#include <clearstep/geometry/mesh.h>

#include <Eigen/Geometry>

namespace clearstep::detail {

/** Exact answer to "is the distance between posed meshes A and B below `margin`?". Candidate
 *  triangle pairs are those whose double-precision distance is within `margin + filter` (the
 *  double distance is exact up to rounding far below `filter`; two linear bounding-box culls
 *  and a pairwise one find them). A candidate whose double distance is within 1e-9 m of 0 is
 *  tested for intersection exactly (CGAL Epeck predicates on the posed double coordinates);
 *  one within 1e-9 m of the margin has its squared distance computed exactly and compared
 *  with margin² exactly; any other is decided by its double distance, whose rounding error is
 *  orders of magnitude below 1e-9 m. `distance` is the smallest candidate's double distance. */
struct ExactDistanceDecision {
  bool below_margin = false;  ///< some candidate pair is closer than margin (exactly)
  bool intersecting = false;  ///< some candidate pair intersects (exactly)
  double distance = 0;        ///< the smallest candidate distance (rounded to double), m
  int triangle_a = -1, triangle_b = -1;
  std::size_t candidates = 0;
};

/** `hint_a`, `hint_b` (optional, e.g. FCL's closest triangles): a triangle pair tested for an
 *  exact intersection first; when they intersect the answer is given at once (the answer is
 *  the same as without the hint, only triangle_a/b may name another intersecting pair). */
ExactDistanceDecision exactDistanceBelow(const TriangleMesh& a, const Eigen::Isometry3d& X_WA,
                                         const TriangleMesh& b, const Eigen::Isometry3d& X_WB,
                                         double margin, double filter, int hint_a = -1,
                                         int hint_b = -1);

/** Exact point-in-closed-mesh test (ray parity with exact predicates; rays that graze an edge or
 *  vertex are re-cast in another direction). Points on the surface count as inside. */
bool exactPointInMesh(const Eigen::Vector3d& p_W, const TriangleMesh& mesh,
                      const Eigen::Isometry3d& X_WM);

}  // namespace clearstep::detail
