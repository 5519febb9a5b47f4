#pragma once
// Private to clearstep::verify: continuous-time certification of collision pairs by adaptive
// bisection (Schwarzer, Saha and Latombe), with the exact tie-break.
#include "collision_model.h"
#include "sampled_checks.h"

#include <clearstep/verify/report.h>
#include <clearstep/verify/verify.h>

#include <array>
#include <optional>
#include <utility>
#include <vector>

namespace clearstep::detail {

/** One pair to certify. */
struct PairSpec {
  CheckKind kind = CheckKind::Obstacle;
  int body_a = -1;    ///< index into CollisionModel::links
  int body_b = -1;    ///< links (SelfCollision), obstacles (Obstacle), -1 (Floor)
  double margin = 0;  ///< required distance, m (negative for the floor: allowed contact depth)
  std::vector<std::pair<double, double>> spans;  ///< time spans where the pair is checked
};

/** The pairs verify() checks: every link with geometry against every obstacle and the floor
 *  (a foot's floor pair not during its stance), and every pair of links not excluded by the
 *  profile, as the options select. */
std::vector<PairSpec> collisionPairs(const Plan& plan, const RobotModel& model,
                                     const RobotProfile& profile, const CollisionModel& cm,
                                     const VerifyOptions& options);

/** Where certification spent its time (wall clock, s; filled only when asked for) and how
 *  often each stage ran: for profiling and the benchmark only, never for a decision. */
struct CertifyStats {
  std::size_t nodes = 0;        ///< bisection nodes (one FK and one motion bound each)
  std::size_t pair_visits = 0;  ///< (node, pair) visits
  std::size_t sphere_certified = 0;
  std::size_t hull_queries = 0, hull_certified = 0;  ///< GJK on the hulls
  /** Separating-axis gaps along a pair's last GJK direction (tried before GJK), and how many
   *  of them certified their node. */
  std::size_t hull_warm = 0, hull_warm_certified = 0;
  std::size_t mesh_queries = 0, mesh_certified = 0;
  std::size_t floor_queries = 0, floor_certified = 0;
  std::size_t containment_tests = 0, exact_queries = 0;
  std::size_t futile_skipped = 0;  ///< visits whose queries could not certify (skipped)
  std::size_t hull_measured = 0;   ///< closest-instant measurements from the hulls, no FCL mesh
  double fk_s = 0, motion_s = 0, hull_s = 0, mesh_s = 0, containment_s = 0, exact_s = 0;
  double total_s = 0;
};

/** What certification found. */
struct CertificationResult {
  std::vector<PairResult> pairs;
  std::vector<Violation> violations;
  std::vector<Violation> undecided;
  std::vector<ClearanceSample> clearance;
  ExactCheckStats exact;
  std::size_t nodes = 0;  ///< bisection nodes visited (FK evaluations)
  CertifyStats stats;
  /** Per pair (pair order), for obstacle pairs only (empty for the others): the time intervals
   *  certified clear of the margin, sorted and merged. The sagittal cross-validation reads
   *  them instead of querying the mesh distance at instants inside them. */
  std::vector<std::vector<std::pair<double, double>>> certified;
};

/** Minimum and maximum of a piecewise polynomial over [ta, tb] ∩ [start, end] (held outside,
 *  as PiecewisePolynomial::extrema()), for the motion bounds, which ask it at every bisection
 *  node: each whole piece's extrema and the real roots of each piece's derivative over the
 *  whole piece are computed once; a piece cut by the interval's ends is then bounded by its
 *  values at the cut ends and at those of its critical points that lie between them, with no
 *  root finding per call. (They are the roots of the derivative in the cut range, as
 *  PiecewisePolynomial::extrema() would find them there, up to where inside the rounding of
 *  the root a bisection stops; the value at a critical point is flat to first order, so that
 *  moves it by far less than the certification's guards.) The function is referenced. */
class RangeExtrema {
 public:
  explicit RangeExtrema(const PiecewisePolynomial& f);
  /** With f's critical points given (PieceCriticalPoints(f)). @throws std::invalid_argument
   *  when their piece count is not f's. */
  RangeExtrema(const PiecewisePolynomial& f, PieceCriticalPoints critical);

  /** (min, max) over [ta, tb] ∩ [start, end]; ta <= tb. */
  std::pair<double, double> operator()(double ta, double tb) const;

 private:
  const PiecewisePolynomial* f_;
  PieceCriticalPoints critical_;
  std::vector<std::pair<double, double>> whole_;  ///< per piece: (min, max) over all of it
};

/** Certifies the pairs; `time_stages` fills the wall times of CertificationResult::stats (the
 *  counts are always filled). Per node and pair the lower bounds are tried cheapest first:
 *  bounding spheres; the hulls' separating-axis gap along the direction of the pair's last GJK
 *  query (a bound for any direction); GJK on the hulls and the gap along its direction; the
 *  FCL mesh distance. `joint_critical`, when given, is jointCriticalPoints() of the plan (else
 *  it is found here, once per thread). `skip_futile_queries` (verify()'s default) skips, at a node
 * wider than the sample period, the hull and mesh queries when they cannot certify it (an upper
 *  bound of the mesh distance, two posed mesh vertices, is within the requirement), and the
 *  mesh query alone when it most likely would not (the pair's largest mesh-minus-hull gap so
 *  far leaves the hull distance short, or the pair has had no mesh query yet). A skipped node
 *  is bisected, and nodes of sample-period width are always queried: the skips defer queries
 *  to narrower nodes, and what is certified, violated or undecided is what the full path
 *  (false) decides, up to the work budget (which counts queries). The queried instants are
 *  fewer, so min_distance (the certified lower bound when no instant was queried), t_min, the
 *  clearance profile, query counts and violation instants come from fewer instants (a
 *  violation stretch is still found by the nodes of sample-period width that cover it). */
CertificationResult certifyCollisions(
    const Plan& plan, const RobotModel& model, const CollisionModel& cm, const PlanModelMap& map,
    const std::vector<PairSpec>& pairs, const VerifyOptions& options, bool time_stages = false,
    bool skip_futile_queries = true,
    const std::vector<PieceCriticalPoints>* joint_critical = nullptr);

/** Mesh distance between two bodies at given poses by FCL (BVH), with witness points recomputed
 *  on the closest triangle pair; distance 0 when the surfaces meet. `seed` (a triangle of a, a
 *  triangle of b; ignored when out of range), typically the closest pair of the pair's previous
 *  query, is where FCL's search starts: a close seed lets it prune more. The distance is the
 *  same minimum; between equally close triangle pairs the one reported may differ. */
struct BodyDistance {
  double distance = 0;
  Eigen::Vector3d p_WA = Eigen::Vector3d::Zero(), p_WB = Eigen::Vector3d::Zero();
  int triangle_a = -1, triangle_b = -1;
};
BodyDistance meshDistanceFcl(const BodyGeometry& a, const Eigen::Isometry3d& X_WA,
                             const BodyGeometry& b, const Eigen::Isometry3d& X_WB,
                             std::pair<int, int> seed = {-1, -1});

/** Lower bound of the distance between the bodies' convex hulls: the separating-axis gap of
 *  their hull vertices along the direction between the nearest points that GJK finds (ours,
 *  hull_gjk.h; FCL's libccd GJK when ours does not converge), less a rounding allowance; 0 when
 *  they overlap or GJK fails; -1 when a body has no hull. */
double hullDistanceLowerBound(const BodyGeometry& a, const Eigen::Isometry3d& X_WA,
                              const BodyGeometry& b, const Eigen::Isometry3d& X_WB);

/** The mesh distance from the convex hulls, without FCL's BVH traversal, when it can be had so:
 *  when the nearest points of the hulls that GJK finds lie (to 1e-9 m) on the mesh surfaces.
 *  Then the mesh distance lies between the hull lower bound (hullDistanceLowerBound(), the
 *  meshes being inside their hulls) and the distance of the two mesh points nearest to those
 *  witnesses, which is returned (with its triangles) when the two are within
 *  kHullMeasureTolerance. Otherwise, and for bodies without hulls, std::nullopt. Brute force
 *  over the triangles: a few hundred microseconds less than FCL on coplanar-faced pairs. */
inline constexpr double kHullMeasureTolerance = 1e-6;  // m
std::optional<BodyDistance> meshDistanceFromHulls(const BodyGeometry& a,
                                                  const Eigen::Isometry3d& X_WA,
                                                  const BodyGeometry& b,
                                                  const Eigen::Isometry3d& X_WB);

/** The 3D oracle of the sagittal cross-validation: true when the link's mesh is closer than
 *  options.obstacle_margin_m to an obstacle's at t (FCL mesh distance at the link pose the
 *  caller passes). With `certified` (the certification of `pairs`), an instant inside an
 *  interval certified for the link and an obstacle is clear of that obstacle without a query
 *  (certification proved the distance above the margin over the whole interval); the collision
 *  model and the certification are referenced, not copied. */
ObstacleProximity obstacleProximity(const CollisionModel& cm, const VerifyOptions& options,
                                    const std::vector<PairSpec>* pairs = nullptr,
                                    const CertificationResult* certified = nullptr);

/** An upper bound of the mesh distance of two posed bodies: the distance between the hull
 *  vertex of each (hull vertices are mesh vertices) farthest toward the other's bounding-sphere
 *  centre (found by hullSupport(): a climb from `start` when given, in and out); infinite when
 *  a body has no hull. */
double facingVertexDistance(const BodyGeometry& a, const Eigen::Isometry3d& X_WA,
                            const BodyGeometry& b, const Eigen::Isometry3d& X_WB,
                            std::array<int, 2>* start = nullptr);

/** Height above the floor of the lowest vertex (exact for the mesh: hull vertices are mesh
 *  vertices), m; negative when below. */
double floorDistance(const BodyGeometry& a, const Eigen::Isometry3d& X_WA, int* vertex = nullptr);

}  // namespace clearstep::detail
