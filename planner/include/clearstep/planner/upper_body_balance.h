#pragma once
/** @file Upper-body balance by resolved momentum control on the linear momentum (method.md step
 * 15; Kajita et al., IROS 2003): the lower body (base and legs) follows its planned motion and the
 * upper-body joints (chest, arms; the head stays fixed) move so that the centre of mass r follows
 * a reference r~ on the ground:
 *
 *     P = k m (r~ - r),   P = m dr/dt,   so   dr/dt = k (r~ - r)   (x and y only).
 *
 * **Discretisation (decision).** Over one planner period dt, from t_k to t_{k+1}, with r~ held at
 * r~_k, the law has the exact solution r_des = r~_k + (r_k - r~_k) exp(-k dt) (stable for every
 * dt). The lower body is moved to its planned configuration at t_{k+1} with the upper body still
 * at q_u,k, which gives the CoM r_pred; the upper body then realises the remaining displacement
 * e = r_des - r_pred through the CoM Jacobian restricted to the upper-body joints, J_u (2 x n_u,
 * rows x and y), by damped least squares, Delta q_u = J_u^T (J_u J_u^T + lambda^2 I)^-1 e, plus
 * an optional pull towards a rest posture in J_u's null space. Joint position limits (shrunk by
 * a margin), a bound on the deviation from the rest posture and a share of the velocity limits
 * are respected by an active set: a joint whose step would leave its box is fixed at the box and
 * the rest re-solved. The vertical CoM is not
 * controlled (the ground projection is what balance needs).
 *
 * Frames: world W (x forward, y left, z up); CoM positions in W, m; joint values rad.
 */
#include <clearstep/geometry/robot_model.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <string>
#include <vector>

namespace clearstep {

/** Settings of the resolved momentum control. */
struct UpperBodyBalanceOptions {
  /** **Decision** (method.md step 15): the gain k of P = k m (r~ - r), 1/s. */
  double gain = 10.0;
  /** Damping lambda of the least squares, m (J_u maps rad to m of CoM motion). */
  double damping = 0.01;
  /** **Decision:** gain of the pull towards the rest posture in the null space of J_u, 1/s
   *  (0 switches it off); it keeps the redundant arms from drifting and brings the upper body
   *  back to the standing posture when balance allows. */
  double posture_gain = 1.0;
  /** **Decision:** the joints stay within this of the rest posture, rad (30 deg): the CoM
   *  reference is often out of the upper body's reach (the swing leg alone moves the CoM about
   *  3 cm), and without a bound the controller drives arms and chest to their joint limits (an
   *  arm raised overhead, the chest twisted 45 deg) for the last millimetres. The bounded
   *  controller leaves the rest of the error to the lower body's plan, which the feasibility
   *  analysis made balanced; the planner checks the CoM margin at every waypoint. */
  double max_deviation = 30.0 * 3.14159265358979323846 / 180.0;
  /** **Decision:** the joints stay this far inside their position limits, rad (1 deg). */
  double limit_margin = 1.0 * 3.14159265358979323846 / 180.0;
  /** **Decision:** each joint's step is at most this share of its URDF velocity limit times dt
   *  (joints without a velocity limit are not speed-limited). In (0, 1]. */
  double speed_fraction = 0.5;
};

/** @throws std::invalid_argument ("validateUpperBodyBalanceOptions(): ...") on a gain, damping,
 *  posture gain or margin that is negative or not finite, or speed_fraction outside (0, 1]. */
void validateUpperBodyBalanceOptions(const UpperBodyBalanceOptions& options);

/** What one control step did. */
struct UpperBodyStep {
  Eigen::Vector2d com_desired = Eigen::Vector2d::Zero();    ///< r_des (x, y), W, m
  Eigen::Vector2d com_predicted = Eigen::Vector2d::Zero();  ///< r_pred before the step, m
  Eigen::Vector2d com_linear = Eigen::Vector2d::Zero();     ///< r_pred + J_u dq (first order), m
  /** The whole-body CoM p_WCm after the step (3D, m): centerOfMass() of the base pose and the
   *  updated q, from forward kinematics of the upper body only (the rest did not move). */
  Eigen::Vector3d com_after = Eigen::Vector3d::Zero();
  int saturated = 0;  ///< joints held at their position or speed box in this step
};

/** The resolved momentum controller of one robot: cached joint indices, subtree masses and
 *  per-call buffers (not thread-safe: one balancer per thread). The model must outlive it. */
class UpperBodyBalancer {
 public:
  /** @param joints the upper-body joints to use, by name (RobotProfile::upper_body_joints).
   *  @throws std::invalid_argument naming the joint when one is unknown, fixed, prismatic, or
   *  listed twice, when the list is empty, or on invalid options. */
  UpperBodyBalancer(const RobotModel& model, const std::vector<std::string>& joints,
                    const UpperBodyBalanceOptions& options = {});

  /** The whole-body CoM p_WCm, m, at base pose X_WB (orientation and position) and q (model
   *  order). @throws std::invalid_argument on a q of the wrong size or non-finite. */
  Eigen::Vector3d centerOfMass(const Eigen::Isometry3d& X_WB, const Eigen::VectorXd& q);

  /** d p_WCm / d q_u for the upper-body joints, 3 x n_u (rows x, y, z), at the configuration;
   *  the columns of comJacobian() for these joints, computed from subtree masses. */
  Eigen::MatrixXd comJacobian(const Eigen::Isometry3d& X_WB, const Eigen::VectorXd& q);

  /** One control step (file doc): `q` holds the lower body at t_{k+1} and the upper body at
   *  q_u,k; on return its upper-body entries are q_u,k+1. `com_now` is r_k (x, y), `target` is
   *  r~_k (x, y), `q_rest` the rest posture (model order; only upper-body entries are read).
   *  @throws std::invalid_argument when dt is not finite and > 0 or a vector has the wrong size. */
  UpperBodyStep step(const Eigen::Isometry3d& X_WB, Eigen::VectorXd& q,
                     const Eigen::Vector2d& com_now, const Eigen::Vector2d& target, double dt,
                     const Eigen::VectorXd& q_rest);

  /** The link poses in W (index = link index), forwardKinematics() of the configuration of the
   *  last centerOfMass() or comJacobian() call, or of the updated q of the last step(). */
  const std::vector<Eigen::Isometry3d>& linkPoses() const { return X_WL_; }
  /** Configuration indices of the upper-body joints, in the order given. */
  const std::vector<int>& qIndices() const { return q_index_; }
  const UpperBodyBalanceOptions& options() const { return options_; }

 private:
  /** Link poses (rotation, origin) and CoMs in W into the buffers: a forward pass over the
   *  joints with 3 x 3 rotations (the same kinematics as forwardKinematics(), faster). */
  void computePoses(const Eigen::Isometry3d& X_WB, const Eigen::VectorXd& q);
  /** comJacobian() into J (resized to 3 x n_u). */
  void comJacobianInto(const Eigen::Isometry3d& X_WB, const Eigen::VectorXd& q,
                       Eigen::Matrix3Xd& J);
  /** p_Cm_ from X_WL_. */
  void updateLinkComs();
  /** The buffers' CoM, m. */
  Eigen::Vector3d bufferCentreOfMass() const;
  const RobotModel* model_;
  UpperBodyBalanceOptions options_;
  std::vector<int> joint_;                 ///< joint indices
  std::vector<int> q_index_;               ///< configuration indices
  std::vector<std::vector<int>> subtree_;  ///< links moved by each joint
  std::vector<int> posing_;  ///< the joints posing those links (jointsPosing()), model order
  std::vector<double> lower_, upper_, speed_;  ///< rad, rad, rad/s (0: none)
  double total_mass_ = 0;
  std::vector<Eigen::Isometry3d> X_WL_;  ///< buffer: link poses in W
  std::vector<Eigen::Vector3d> p_Cm_;    ///< buffer: link CoMs in W, m
  // step()'s buffers, kept between calls.
  Eigen::Matrix3Xd J3_;
  Eigen::MatrixXd J_, Jf_;
  Eigen::VectorXd dq_, post_, d_;
  std::vector<double> lo_, hi_;
  std::vector<char> fixed_;
  std::vector<Eigen::Index> free_;
};

}  // namespace clearstep
