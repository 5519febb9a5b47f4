// GJK distance between the convex hulls of two posed vertex sets (internal to clearstep_verify).
#pragma once

#include <Eigen/Geometry>

#include <array>
#include <vector>

namespace clearstep::detail {

/** A convex hull for GJK: its vertices (body frame) and, optionally, its vertex adjacency
 *  (the hull's edges, CSR: the neighbours of vertex i are neighbours[offsets[i]..offsets[i+1]))
 *  for hill-climbing support queries. Without adjacency every support query scans all
 *  vertices. */
struct GjkHull {
  const std::vector<Eigen::Vector3d>* vertices = nullptr;
  const std::vector<int>* offsets = nullptr;
  const std::vector<int>* neighbours = nullptr;
};

/** The vertex adjacency (CSR, as GjkHull reads it) of a triangulated hull over `vertex_count`
 *  vertices; vertices in no triangle have no neighbours. */
void hullAdjacency(const std::vector<std::array<int, 3>>& triangles, std::size_t vertex_count,
                   std::vector<int>& offsets, std::vector<int>& neighbours);

/** The index of a vertex of h farthest along the world direction d_W with h posed by X: a
 *  climb along the hull's edges from `start` when it is a vertex index and h has adjacency,
 *  else a scan of all vertices. On a convex hull a climb ends at a farthest vertex; in floating
 *  point it may end one rounding step short, so callers that need a bound take the vertex as a
 *  point of the body only (it is one), never as the exact support. */
int hullSupport(const GjkHull& h, const Eigen::Isometry3d& X, const Eigen::Vector3d& d_W,
                int start = -1);

struct GjkResult {
  enum class Status {
    Separated,    ///< distance, nearest points valid
    Overlapping,  ///< the hulls meet (or are within rounding of meeting)
    Failed        ///< no convergence within the iteration limit, or bad input
  };
  Status status = Status::Failed;
  double distance = 0;  ///< |p_WB - p_WA| when Separated
  Eigen::Vector3d p_WA = Eigen::Vector3d::Zero(), p_WB = Eigen::Vector3d::Zero();
  int iterations = 0;
};

/** The distance between the convex hulls of a's vertices posed by X_WA and b's posed by X_WB,
 *  and nearest points on them, by GJK (van den Bergen's loop; the closest point of the simplex
 *  by an exact search over its faces). `toward` (unit, from a to b; zero for none) seeds the
 *  first support query, typically the pair's direction at its previous query. Stops when the
 *  distance is known to `tolerance` (m): |v| - v.w/|v| <= tolerance, where v is the current
 *  closest point of the Minkowski difference and w its support point along -v.
 *  `start` (optional, in and out): the vertices of a and b the support climbs start from
 *  (-1: scan), set to where they ended, for the pair's next query.
 *  The result is a direction and an estimate, not a bound: callers that need a lower bound
 *  evaluate one (a separating-axis gap) along p_WB - p_WA. */
GjkResult gjkHullDistance(const GjkHull& a, const Eigen::Isometry3d& X_WA, const GjkHull& b,
                          const Eigen::Isometry3d& X_WB, const Eigen::Vector3d& toward,
                          double tolerance, std::array<int, 2>* start = nullptr);

}  // namespace clearstep::detail
