#pragma once
/** @file The Plan: a time-parametrised whole-body motion, evaluable at any t.
 *
 * A plan is a list of waypoints (time, base pose and velocity, joint positions and velocities)
 * joined by cubic Hermite interpolation — for each joint and each base coordinate, the cubic that
 * matches the position and velocity at both ends of the interval — and, for the base
 * orientation, spherical linear interpolation (constant angular velocity on each interval). The
 * plan is therefore C1 in position; its joint velocities on every interval are quadratics, so
 * their extrema (and the joint positions' extrema) are exact, which the verifier uses for its
 * continuous-time bounds and limit checks.
 *
 * Time in s, positions in m and rad, velocities in m/s and rad/s, all in the world frame W
 * (x forward, y left, z up, floor at z = 0). B is the base (waist) link.
 */
#include <clearstep/planner/obstacle.h>
#include <clearstep/planner/polynomial.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace clearstep {

/** Which feet carry the robot. */
enum class Support { Double, Right, Left };

/** "double", "right", "left". */
const char* toString(Support support);
/** Inverse of toString(). @throws std::invalid_argument for any other text. */
Support supportFromString(const std::string& text);

/** A time interval with one support state, labelled with the planner's phase name
 *  ("approach", "phase1", "phase2", "phase3", "settle", ...). */
struct SupportInterval {
  double t_begin = 0;  ///< s
  double t_end = 0;    ///< s
  Support support = Support::Double;
  std::string phase;
};

/** One waypoint of the motion. */
struct PlanWaypoint {
  double t = 0;                                              ///< s
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();            ///< base origin in W, m
  Eigen::Quaterniond R_WB = Eigen::Quaterniond::Identity();  ///< base orientation (unit)
  Eigen::Vector3d v_WB = Eigen::Vector3d::Zero();            ///< base origin velocity in W, m/s
  Eigen::VectorXd q;     ///< joint positions, rad, in Plan::jointNames() order
  Eigen::VectorXd qdot;  ///< joint velocities, rad/s, same order
};

/** The state of the plan at one instant. */
struct PlanState {
  double t = 0;                                            ///< s
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();  ///< base pose
  Eigen::Vector3d v_WB = Eigen::Vector3d::Zero();          ///< base origin velocity in W, m/s
  Eigen::Vector3d w_WB = Eigen::Vector3d::Zero();          ///< base angular velocity in W, rad/s
  Eigen::VectorXd q, qdot;                                 ///< rad, rad/s, plan joint order
  Support support = Support::Double;
  std::string phase;
};

/** Parameters of the step-over method that produced a plan (all m / rad, sagittal plane x–z,
 *  x = 0 the initial ankle x; angles positive toe-down). Absent for imported plans. */
struct StepOverParameters {
  double step_length = 0;                     ///< s_l, m
  double obstacle_distance = 0;               ///< x_o: the obstacle's near face, m
  double alpha2 = 0, alpha3 = 0;              ///< sole angles at f2 and f3, rad
  std::vector<Eigen::Vector3d> front_foot;    ///< f1..f4 of Phase 1 as (x, z, alpha)
  std::vector<Eigen::Vector3d> rear_foot;     ///< f1..f4 of Phase 3 as (x, z, alpha)
  std::vector<Eigen::Vector3d> waist_phase1;  ///< p1..p4 (x, y, z), m
  std::vector<Eigen::Vector3d> waist_phase3;  ///< p'1..p'4 (x, y, z), m
  std::optional<Eigen::Vector3d> p0;          ///< the raised mid-Phase-2 waist point, if used
  double waist_height = 0;                    ///< constant waist height, m
};

/** One entry of the planner's log: what was tried, what failed, what was changed. */
struct PlanAttempt {
  std::string tried;    ///< e.g. "s_l = 0.412 m, waist 0.590 m"
  std::string outcome;  ///< e.g. "sagittal collision: right shank vs obstacle at t = 3.41 s"
  std::string change;   ///< e.g. "s_l -= 0.010 m"
};

/** Poses the planner meant a link to have, sampled over time (for the verifier's kinematic
 *  consistency check: FK of the plan's joints must reproduce them). */
struct FrameTrack {
  std::string link;                                        ///< link name in the robot model
  Eigen::Isometry3d X_LF = Eigen::Isometry3d::Identity();  ///< tracked frame F in the link
  std::vector<double> t;                                   ///< s
  std::vector<Eigen::Isometry3d> X_WF;                     ///< planned pose of F at each t
};

/** A time-parametrised motion of a robot, immutable after construction. */
class Plan {
 public:
  /** Validates and builds the interpolants.
   *  @throws std::invalid_argument ("Plan(): waypoint 17 has 29 joints; plan has 30") when: fewer
   *  than 2 waypoints; times not finite or not strictly increasing; a vector of the wrong size
   *  or with a non-finite entry; a base orientation that is not a unit quaternion (|1 - |q|| >
   *  1e-9); duplicate or empty joint names; support intervals that do not cover the waypoint
   *  time span contiguously. */
  Plan(std::string robot, std::vector<std::string> joint_names, std::vector<PlanWaypoint> waypoints,
       std::vector<SupportInterval> support);

  const std::string& robot() const { return robot_; }
  const std::vector<std::string>& jointNames() const { return joint_names_; }
  const std::vector<PlanWaypoint>& waypoints() const { return waypoints_; }
  const std::vector<SupportInterval>& support() const { return support_; }
  double startTime() const { return waypoints_.front().t; }
  double endTime() const { return waypoints_.back().t; }

  /** The state at t, held constant (zero velocity) outside [startTime(), endTime()].
   *  @throws std::invalid_argument when t is not finite. */
  PlanState state(double t) const;

  /** Same, writing into `out` (its joint vectors keep their storage), for callers that
   *  evaluate many instants. */
  void state(double t, PlanState& out) const;

  /** Support interval index containing t (the later one at a boundary). */
  std::size_t supportIndexAt(double t) const;

  /** Joint i's position as a piecewise cubic (knots = waypoint times). The spline objects are
   *  built on the first call of joint(), basePosition(), maxJointSpeed() or maxBaseSpeed() (once,
   *  thread-safe, shared by copies of the plan): a plan that is only evaluated by state() or
   *  written to a file never needs them. */
  const PiecewisePolynomial& joint(std::size_t i) const { return splines().joints.at(i); }
  /** Base position coordinate c (0 = x, 1 = y, 2 = z) as a piecewise cubic. */
  const PiecewisePolynomial& basePosition(int c) const {
    return splines().base.at(static_cast<std::size_t>(c));
  }

  /** Upper bound of |qdot_i| over [ta, tb] (exact maximum of the quadratic pieces; it
   *  differentiates the whole spline on each call: O(waypoints)). */
  double maxJointSpeed(std::size_t i, double ta, double tb) const;
  /** Upper bound of the base origin's speed |v_WB| over [ta, tb] (the root of the summed
   *  squares of the per-axis maxima; it differentiates the base splines on each call:
   *  O(waypoints)). */
  double maxBaseSpeed(double ta, double tb) const;
  /** Upper bound of the base angular speed |w_WB| over [ta, tb] (max over the intervals). */
  double maxBaseAngularSpeed(double ta, double tb) const;

  // Metadata, carried through files.
  std::optional<Obstacle> obstacle;  ///< the obstacle the plan steps over
  std::optional<double> obstacle_x;  ///< x of the obstacle's near face, m
  std::optional<StepOverParameters> parameters;
  std::vector<PlanAttempt> log;
  std::vector<FrameTrack> targets;  ///< planned foot / waist poses (empty for imported plans)
  std::string generator;  ///< what made it: "clearstep-planner 0.1.0", "csv import: FILE", ...

 private:
  std::string robot_;
  std::vector<std::string> joint_names_;
  std::vector<PlanWaypoint> waypoints_;
  std::vector<SupportInterval> support_;
  /** The joint and base splines as PiecewisePolynomial objects, made from
   *  interval_coefficients_ when first asked for. */
  struct Splines {
    std::once_flag built;
    std::vector<PiecewisePolynomial> joints, base;
  };
  std::shared_ptr<Splines> splines_ = std::make_shared<Splines>();
  const Splines& splines() const;
  std::vector<double> angular_speed_;  ///< per waypoint interval, rad/s
  /** Per waypoint interval: the base's angular velocity in W, rad/s (what state() reports
   *  inside it; constant over the interval, the slerp's). */
  std::vector<Eigen::Vector3d> angular_velocity_;
  /** The coefficients of every joint and base spline's piece, interval by interval: interval
   *  k, spline s (joints, then base x, y, z) at [(k * splines + s) * 4], ascending, padded with
   *  zeros (the Hermite pieces are cubic at most). What state() reads: the 33 pieces of one
   *  interval are adjacent instead of in 33 separately allocated polynomials. */
  std::vector<double> interval_coefficients_;
  std::size_t intervalIndex(double t) const;
};

}  // namespace clearstep
