#pragma once
/** @file Forward kinematics of a floating-base tree, centre of mass and Jacobians.
 *
 * Conventions: the base (root link) pose is X_WB; q holds the moving joints in model order.
 * Generalised velocity v = [v_WBo (3, linear velocity of the base origin in W);
 * w_WB (3, angular velocity of the base in W); qdot (nq)]. Jacobians map v to velocities
 * expressed in the world frame W.
 */
#include <clearstep/geometry/robot_model.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <vector>

namespace clearstep {

/** X * p, for hot loops over many points: the same arithmetic as Eigen's Isometry3d * Vector3d
 *  in plain scalars that the compiler inlines (Eigen's product goes through its generic
 *  transform path, an out-of-line call at -O2). */
inline Eigen::Vector3d transformPoint(const Eigen::Isometry3d& X, const Eigen::Vector3d& p) {
  const double* m = X.data();  // the 4x4 matrix, column-major
  return {m[0] * p[0] + m[4] * p[1] + m[8] * p[2] + m[12],
          m[1] * p[0] + m[5] * p[1] + m[9] * p[2] + m[13],
          m[2] * p[0] + m[6] * p[1] + m[10] * p[2] + m[14]};
}

/** A * B, for hot loops: the same value as Eigen's Isometry3d * Isometry3d, bit for bit, in
 *  plain scalars that the compiler inlines (Eigen's product is an out-of-line call at -O2,
 *  about three times slower). Each entry of rows 0 and 1 is the left-to-right sum of its three
 *  products (Eigen 3.4's SSE2 packet of two rows), each entry of row 2 is p0 + (p1 + p2) (its
 *  scalar remainder); the translation adds A's at the end. Tested against Eigen. */
inline Eigen::Isometry3d composePoses(const Eigen::Isometry3d& A, const Eigen::Isometry3d& B) {
  const double* a = A.data();  // column-major 4x4: entry (r, c) at [4 c + r]
  const double* b = B.data();
  Eigen::Isometry3d X;
  double* x = X.data();
  for (int c = 0; c < 4; ++c) {
    const double b0 = b[4 * c], b1 = b[4 * c + 1], b2 = b[4 * c + 2];
    x[4 * c] = a[0] * b0 + a[4] * b1 + a[8] * b2;
    x[4 * c + 1] = a[1] * b0 + a[5] * b1 + a[9] * b2;
    x[4 * c + 2] = a[2] * b0 + (a[6] * b1 + a[10] * b2);
    x[4 * c + 3] = 0.0;
  }
  for (int r = 0; r < 3; ++r) x[12 + r] += a[12 + r];
  x[15] = 1.0;
  return X;
}

/** X_WL for every link, indexed like RobotModel::links().
 *  @throws std::invalid_argument when q has the wrong size or a non-finite entry. */
std::vector<Eigen::Isometry3d> forwardKinematics(const RobotModel& model,
                                                 const Eigen::Isometry3d& X_WB,
                                                 const Eigen::VectorXd& q);

/** Same, writing into `X_WL` (resized), for callers that keep a per-thread buffer. */
void forwardKinematics(const RobotModel& model, const Eigen::Isometry3d& X_WB,
                       const Eigen::VectorXd& q, std::vector<Eigen::Isometry3d>& X_WL);

/** The joints (fixed ones included) on the paths from the root to `links`, in model order: what
 *  the subset forwardKinematics() below needs to pose those links.
 *  @throws std::out_of_range for a link index outside the model. */
std::vector<int> jointsPosing(const RobotModel& model, const std::vector<int>& links);

/** forwardKinematics() of the listed joints only (as jointsPosing() gives them), for callers
 *  that need a few links' poses: the root and the listed joints' child links are posed, the
 *  other entries of X_WL keep their values (X_WL is resized to the link count).
 *  @throws std::invalid_argument as the full version does, and when the list is not in model
 *  order or a listed joint's parent link is posed by no listed joint (nor is the root). */
void forwardKinematics(const RobotModel& model, const Eigen::Isometry3d& X_WB,
                       const Eigen::VectorXd& q, std::vector<Eigen::Isometry3d>& X_WL,
                       const std::vector<int>& joints);

/** Whole-body centre of mass p_WCm (m) from link poses. @throws std::invalid_argument when the
 *  model has zero total mass or the pose count is wrong. */
Eigen::Vector3d centerOfMass(const RobotModel& model, const std::vector<Eigen::Isometry3d>& X_WL);

/** Centre of mass of the links in `links` only (kg-weighted), with their total mass. */
Eigen::Vector3d centerOfMass(const RobotModel& model, const std::vector<Eigen::Isometry3d>& X_WL,
                             const std::vector<int>& links, double* mass = nullptr);

/** Frame Jacobian of point P fixed in `link` (p_LP in the link frame): 6 x (6 + nq), rows
 *  [linear velocity of P in W; angular velocity of the link in W]. */
Eigen::MatrixXd frameJacobian(const RobotModel& model, const Eigen::Isometry3d& X_WB,
                              const Eigen::VectorXd& q, int link,
                              const Eigen::Vector3d& p_LP = Eigen::Vector3d::Zero());

/** Centre-of-mass Jacobian: 3 x (6 + nq), d p_WCm / dt = J v. */
Eigen::MatrixXd comJacobian(const RobotModel& model, const Eigen::Isometry3d& X_WB,
                            const Eigen::VectorXd& q);

/** Links of the subtree rooted at `link` (inclusive), in model order. */
std::vector<int> subtreeLinks(const RobotModel& model, int link);

/** Moving joints on the path from the root to `link`, root first (joint indices). */
std::vector<int> jointPath(const RobotModel& model, int link);

}  // namespace clearstep
