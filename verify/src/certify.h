#pragma once
// Private to clearstep::verify: continuous-time certification of collision pairs by adaptive
// bisection (Schwarzer, Saha and Latombe), with the exact tie-break.
#include "collision_model.h"
#include "sampled_checks.h"

#include <clearstep/verify/report.h>
#include <clearstep/verify/verify.h>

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

/** What certification found. */
struct CertificationResult {
  std::vector<PairResult> pairs;
  std::vector<Violation> violations;
  std::vector<Violation> undecided;
  std::vector<ClearanceSample> clearance;
  ExactCheckStats exact;
  std::size_t nodes = 0;  ///< bisection nodes visited (FK evaluations)
};

CertificationResult certifyCollisions(const Plan& plan, const RobotModel& model,
                                      const CollisionModel& cm, const PlanModelMap& map,
                                      const std::vector<PairSpec>& pairs,
                                      const VerifyOptions& options);

/** Mesh distance between two bodies at given poses by FCL (BVH), with witness points recomputed
 *  on the closest triangle pair; distance 0 when the surfaces meet. */
struct BodyDistance {
  double distance = 0;
  Eigen::Vector3d p_WA = Eigen::Vector3d::Zero(), p_WB = Eigen::Vector3d::Zero();
  int triangle_a = -1, triangle_b = -1;
};
BodyDistance meshDistanceFcl(const BodyGeometry& a, const Eigen::Isometry3d& X_WA,
                             const BodyGeometry& b, const Eigen::Isometry3d& X_WB);

/** Lower bound of the distance between the bodies' convex hulls by FCL's GJK, with its
 *  tolerance subtracted; 0 when they overlap; -1 when a body has no hull. */
double hullDistanceLowerBound(const BodyGeometry& a, const Eigen::Isometry3d& X_WA,
                              const BodyGeometry& b, const Eigen::Isometry3d& X_WB);

/** Height above the floor of the lowest vertex (exact for the mesh: hull vertices are mesh
 *  vertices), m; negative when below. */
double floorDistance(const BodyGeometry& a, const Eigen::Isometry3d& X_WA, int* vertex = nullptr);

}  // namespace clearstep::detail
