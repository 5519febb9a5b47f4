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
