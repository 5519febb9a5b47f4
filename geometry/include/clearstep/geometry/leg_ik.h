#pragma once
/** @file Leg inverse kinematics: closed form for the HRP-2 leg structure (hip yaw-roll-pitch
 * with intersecting axes, knee pitch, ankle pitch-roll with intersecting axes) and a
 * damped-least-squares numeric solver for any other serial leg.
 */
#include <clearstep/geometry/profile.h>
#include <clearstep/geometry/robot_model.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>
#include <string>
#include <vector>

namespace clearstep {

/** std::remainder(a, 2 pi): the angle in [-pi, pi] equal to a modulo 2 pi (pi being the double
 *  nearest it), NaN for NaN or infinite a. An angle already in [-pi, pi] is returned as it is
 *  without the library call (remainder() gives a itself there: the quotient rounds to 0), as
 *  most IK angles are. Inline for the IK's hot paths. */
inline double wrapAngle(double a) {
  constexpr double kPi = 3.14159265358979323846;
  if (a >= -kPi && a <= kPi) return a;
  return std::remainder(a, 2 * kPi);
}

/** A leg chain of a model: the moving joints from the waist (base link B) to the foot link F. */
struct LegChain {
  std::string name;
  std::vector<int> joints;  ///< joint indices, base to foot
  std::vector<int> q;       ///< their configuration indices
  int base_link = -1;       ///< B, the waist
  int foot_link = -1;       ///< F
  /** True when the chain has the HRP-2 structure at zero posture and the closed form applies. */
  bool analytic = false;
  /** Why `analytic` is false (empty when true). */
  std::string analytic_reason;
};

/** Builds the chain from a profile leg. @throws std::invalid_argument when the joints do not
 *  form a serial chain from `base_link` to the foot link. */
LegChain makeLegChain(const RobotModel& model, const RobotProfile& profile, const LegProfile& leg);

/** Outcome of a leg IK query. */
struct LegIkResult {
  bool reachable = false;      ///< a solution reaching the target pose exists (ignoring limits)
  bool within_limits = false;  ///< that solution respects every joint's position limits
  std::vector<double> q;       ///< joint positions, chain order, rad (meaningful if reachable)
  /** Per joint: amount (rad) by which q exceeds its limits; 0 inside. */
  std::vector<double> limit_excess;
  double position_error = 0;     ///< |p_target - p_FK|, m, of the returned q
  double orientation_error = 0;  ///< rotation angle between target and FK, rad
  int iterations = 0;            ///< numeric solver iterations (0 for the closed form)
  std::string message;           ///< why it failed, empty on success
  bool ok() const { return reachable && within_limits; }
};

/** Closed-form IK: the foot link pose X_BF (in the base link frame) to reach. Chooses the knee
 *  flexed (q_knee >= its zero-posture value) branch. Never clamps: an out-of-reach target gives
 *  reachable = false with the distance in `message`.
 *  @throws std::invalid_argument when chain.analytic is false. */
LegIkResult solveLegAnalytic(const RobotModel& model, const LegChain& chain,
                             const Eigen::Isometry3d& X_BF);

/** Options for the numeric solver. */
struct NumericIkOptions {
  int max_iterations = 200;
  double damping = 1e-3;                 ///< lambda of damped least squares
  double position_tolerance = 1e-10;     ///< m
  double orientation_tolerance = 1e-10;  ///< rad
};

/** Damped-least-squares IK from the initial guess q0 (chain order). reachable = converged. */
LegIkResult solveLegNumeric(const RobotModel& model, const LegChain& chain,
                            const Eigen::Isometry3d& X_BF, const std::vector<double>& q0,
                            const NumericIkOptions& options = {});

/** The closed form when the chain allows it, else the numeric solver from q0. */
LegIkResult solveLeg(const RobotModel& model, const LegChain& chain, const Eigen::Isometry3d& X_BF,
                     const std::vector<double>& q0);

/** Foot pose X_BF from chain joint positions (chain order). */
Eigen::Isometry3d legForwardKinematics(const RobotModel& model, const LegChain& chain,
                                       const std::vector<double>& q);

}  // namespace clearstep
