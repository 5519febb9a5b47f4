#pragma once
// Private to clearstep::verify: the checks that are done at samples and at the extrema of the
// plan's polynomial pieces (not certified in continuous time): joint limits, balance, stance
// contact, kinematic consistency, and the sagittal 2D cross-validation.
//
// Implemented in sampled_checks.cpp (mapping, sample times, stretches), sampled_limits.cpp,
// sampled_balance.cpp, sampled_stance.cpp (stance and kinematics) and sampled_sagittal.cpp.
// None of these functions looks at the VerifyOptions::check_* switches except check_zmp: the
// caller decides which checks run. Each sampling check sets report.samples to the number of
// sample times and appends one line to report.sampled saying what it checked. Balance, stance
// and the sagittal check look at the same sample times: verify() runs them in one pass (see
// SampleConsumer).
#include <clearstep/geometry/profile.h>
#include <clearstep/geometry/robot_model.h>
#include <clearstep/planner/plan.h>
#include <clearstep/verify/report.h>
#include <clearstep/verify/scene.h>
#include <clearstep/verify/verify.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace clearstep::detail {

/** Standard gravity used by the ZMP, m/s^2. */
inline constexpr double kGravity = 9.80665;

/** Limits are compared with this slack (rad, rad/s): a cubic evaluated at a waypoint that sits
 *  exactly on a limit may exceed it by a few ulps, which is not a violation. */
inline constexpr double kLimitSlack = 1e-9;

/** Plan joint i -> model configuration index, and the inverse. Built by mapPlanToModel(). */
struct PlanModelMap {
  std::vector<int> q_of_plan_joint;  ///< size = plan joints
  std::vector<int> plan_joint_of_q;  ///< size = model nq; -1 when the plan does not move it
};

/** @throws std::invalid_argument naming the joint when a plan joint is not a moving joint of
 *  the model, or the plan's robot name differs from the model's. Model joints absent from the
 *  plan are held at 0 (listed in `missing` when given). */
PlanModelMap mapPlanToModel(const Plan& plan, const RobotModel& model,
                            std::vector<std::string>* missing = nullptr);

/** The model configuration q (size nq) and its velocity at a plan state; joints the plan does
 *  not move are 0. @throws std::invalid_argument when the state's size does not fit the map. */
Eigen::VectorXd modelConfiguration(const PlanModelMap& map, const PlanState& s, int nq);
Eigen::VectorXd modelVelocity(const PlanModelMap& map, const PlanState& s, int nq);

/** The plan's state, the model configuration and velocity, and the link poses at one instant,
 *  with every buffer reused from one call to the next: one per loop (not shared by threads). */
class PoseEvaluator {
 public:
  /** The plan, model and map are referenced, not copied. With `links`, only those links (and
   *  the links on their paths from the root) are posed; empty: all links. */
  PoseEvaluator(const Plan& plan, const RobotModel& model, const PlanModelMap& map,
                const std::vector<int>& links = {});

  /** Evaluates at t (Plan::state(), modelConfiguration(), forwardKinematics()) and returns the
   *  link poses (of the links asked for: the others' entries are not meaningful); they and
   *  state(), q(), qdot() stay valid until the next call. qdot() is filled only when
   *  `velocities` is set. */
  const std::vector<Eigen::Isometry3d>& at(double t, bool velocities = false);

  /** Same, writing the poses into `X_WL` (resized; its storage is reused) instead of poses():
   *  for callers that keep the poses of several instants. */
  void at(double t, bool velocities, std::vector<Eigen::Isometry3d>& X_WL);

  const PlanState& state() const { return s_; }
  const Eigen::VectorXd& q() const { return q_; }
  const Eigen::VectorXd& qdot() const { return qdot_; }
  const std::vector<Eigen::Isometry3d>& poses() const { return X_WL_; }

 private:
  const Plan& plan_;
  const RobotModel& model_;
  const PlanModelMap& map_;
  PlanState s_;
  Eigen::VectorXd q_, qdot_;
  std::vector<Eigen::Isometry3d> X_WL_;
  bool all_links_ = true;
  std::vector<int> joints_;  ///< jointsPosing() of the links asked for
};

/** A check that looks at the link poses at every sample time, fed by one shared pass over the
 *  samples (plan evaluation and FK once per sample for all such checks): by checkBalance(),
 *  which poses every link, or by feedSamples(). */
class SampleConsumer {
 public:
  virtual ~SampleConsumer() = default;
  /** The links whose poses sample() reads. */
  virtual const std::vector<int>& links() const = 0;
  /** Called once per sample time t, in time order; X_WL holds the poses of (at least) links()
   *  at t, forwardKinematics() of the plan's state, valid during the call only. */
  virtual void sample(double t, const std::vector<Eigen::Isometry3d>& X_WL) = 0;
  /** After the last sample: appends the check's results to the report. */
  virtual void finish(VerificationReport& report) = 0;
};

/** Poses the links the consumers ask for (subset FK) at every sample time and hands them to
 *  each consumer, in the order given. Nothing is evaluated when there is no consumer. */
void feedSamples(const Plan& plan, const RobotModel& model, const PlanModelMap& map,
                 const std::vector<double>& samples, const std::vector<SampleConsumer*>& consumers);

/** The sample times: start, start + k sample_period_s (k = 1, 2, ...) strictly before the end,
 *  and the end (a multiple closer than 1e-9 period to the end is replaced by the end).
 *  @throws std::invalid_argument when the period is not finite and positive, or would give
 *  more than 1e8 samples. */
std::vector<double> sampleTimes(const Plan& plan, double sample_period_s);

/** A maximal run of consecutive violating candidates (excess > 0) in a time-sorted list. */
struct Stretch {
  std::size_t first = 0, last = 0;  ///< candidate indices, inclusive
  std::size_t worst = 0;            ///< index of the largest excess in [first, last]
};

/** The stretches of `excess` (> 0 is violating; NaN counts as violating), in order.
 *  @throws std::invalid_argument when the sizes of `t` and `excess` differ. */
std::vector<Stretch> violatingStretches(const std::vector<double>& t,
                                        const std::vector<double>& excess);

/** The critical points of each piece of a piecewise polynomial: the real roots of the piece's
 *  derivative over the whole piece (Polynomial::realRoots() of derivative(1) on [0, t_{i+1} -
 *  t_i]), in the piece's local time, ascending; none for a piece of degree < 2. Found once per
 *  verify() for every plan joint and read by the joint limit check and by the certification's
 *  motion bounds (which would otherwise each solve them again). */
class PieceCriticalPoints {
 public:
  PieceCriticalPoints() = default;
  /** With `of_slope`, the critical points of f' instead (the real roots of each piece's second
   *  derivative, Polynomial::appendSlopeCriticalPoints(): those of f.derivative(1)). */
  explicit PieceCriticalPoints(const PiecewisePolynomial& f, bool of_slope = false);
  std::size_t numPieces() const { return offset_.empty() ? 0 : offset_.size() - 1; }
  /** Piece i's critical points: [begin(i), end(i)). No index check. */
  const double* begin(std::size_t i) const { return roots_.data() + offset_[i]; }
  const double* end(std::size_t i) const { return roots_.data() + offset_[i + 1]; }

 private:
  std::vector<double> roots_;
  std::vector<std::size_t> offset_;
};

/** PieceCriticalPoints of every plan joint, in plan order. */
std::vector<PieceCriticalPoints> jointCriticalPoints(const Plan& plan);

/** Joint position limits (at samples and at every extremum of every joint's cubic pieces) and
 *  velocity limits (joints with limits.velocity > 0 only; at samples and at the extrema of the
 *  quadratic velocity pieces). Appends a Violation per joint and contiguous violating stretch
 *  of the time-sorted candidates: kind JointPosition / JointVelocity, `a` the joint name,
 *  `amount` the worst excess beyond the limit (rad, rad/s), `t` its time, `detail` the value,
 *  the limit and the stretch's time span. Excesses up to kLimitSlack are ignored. */
void checkJointLimits(const Plan& plan, const RobotModel& model, const PlanModelMap& map,
                      const VerifyOptions& options, VerificationReport& report);

/** Same, with the joints' critical points given (jointCriticalPoints() of the plan).
 *  @throws std::invalid_argument when there is not one entry per plan joint. */
void checkJointLimits(const Plan& plan, const RobotModel& model, const PlanModelMap& map,
                      const VerifyOptions& options, VerificationReport& report,
                      const std::vector<PieceCriticalPoints>& joint_critical);

/** The supporting soles' rectangles (x in [-heel_length, toe_length], y in ±sole_width/2 of the
 *  sole frame S = foot link pose * X_FS) for a support state, as world (x, y) corners, m:
 *  4 for single support, 8 for double support (right foot first). */
std::vector<Eigen::Vector2d> soleCorners(const RobotModel& model, const RobotProfile& profile,
                                         const std::vector<Eigen::Isometry3d>& X_WL,
                                         Support support);

/** Same, writing into `out` (cleared; its storage is reused). */
void soleCorners(const RobotModel& model, const RobotProfile& profile,
                 const std::vector<Eigen::Isometry3d>& X_WL, Support support,
                 std::vector<Eigen::Vector2d>& out);

/** Same, with the right and left foot links' indices given (the name lookups done once). */
void soleCorners(const RobotProfile& profile, const std::array<int, 2>& foot_links,
                 const std::vector<Eigen::Isometry3d>& X_WL, Support support,
                 std::vector<Eigen::Vector2d>& out);

/** Convex hull of 2D points, counter-clockwise, without repeated or collinear vertices
 *  (Andrew's monotone chain). 0, 1 or 2 vertices for degenerate input. */
std::vector<Eigen::Vector2d> convexHull2d(std::vector<Eigen::Vector2d> points);

/** Same, writing into `hull` (its storage is reused); `points` is sorted and deduplicated in
 *  place. */
void convexHull2d(std::vector<Eigen::Vector2d>& points, std::vector<Eigen::Vector2d>& hull);

/** Signed distance from p to the boundary of a convex CCW polygon (as convexHull2d gives),
 *  m: > 0 inside, 0 on the boundary, < 0 outside (minus the distance to the polygon). A hull
 *  of 1 or 2 vertices has no inside: minus the distance to the point or segment.
 *  @throws std::invalid_argument for an empty polygon. */
double polygonMargin(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& polygon);

/** Centre of mass and multibody ZMP at one instant. */
struct BalanceState {
  Eigen::Vector3d p_WCm = Eigen::Vector3d::Zero();   ///< whole-body CoM in W, m
  Eigen::Vector2d zmp_xy = Eigen::Vector2d::Zero();  ///< ZMP on the floor z = 0, W x–y, m
  /** sum m_i (z̈_i + g): the vertical ground reaction, N; the ZMP is defined only when > 0
   *  (otherwise zmp_xy is NaN). */
  double vertical_force = 0;
};

/** CoM and ZMP of the plan at t. The ZMP uses the links' CoM accelerations (central second
 *  differences of FK at t − h, t, t + h) and the rate of change of each link's angular momentum
 *  about its CoM (central difference of R I R^T ω at t ± h, ω from the plan's joint and base
 *  velocities). When [t − h, t + h] leaves the plan's time span the stencil is moved inside it
 *  (one-sided at the ends); h is halved to fit plans shorter than 2h.
 *  @throws std::invalid_argument when h is not finite and positive. */
BalanceState balanceAt(const Plan& plan, const RobotModel& model, const PlanModelMap& map, double t,
                       double h);

/** CoM ground projection and multibody ZMP (from link masses, inertias and the plan's
 *  accelerations, by finite differences of FK over ±h around each sample, h = min(1e-3 s,
 *  sample period)) inside the support polygon (convex hull of the supporting soles' rectangles
 *  from the profile) with balance_margin_m; fills report.balance (every sample), min margins,
 *  and appends Balance violations: one per quantity ("CoM", "ZMP" in `a`) and contiguous stretch
 *  of samples with margin < balance_margin_m, `amount` = balance_margin_m − worst margin (m).
 *  The ZMP is always computed and reported; it makes violations only when options.check_zmp. */
void checkBalance(const Plan& plan, const RobotModel& model, const RobotProfile& profile,
                  const PlanModelMap& map, const VerifyOptions& options,
                  VerificationReport& report);

/** Same, handing every sample's link poses (all links) to each of `consumers` as it goes, so
 *  that they need no pass of their own. */
void checkBalance(const Plan& plan, const RobotModel& model, const RobotProfile& profile,
                  const PlanModelMap& map, const VerifyOptions& options, VerificationReport& report,
                  const std::vector<SampleConsumer*>& consumers);

/** Every stance sole stays flat on the floor (height |z| of the sole frame origin, tilt = angle
 *  between the sole z axis and world z) and does not slide (x–y drift of the sole origin and of
 *  its rectangle's four corners from their positions at the start of its stance interval, so a
 *  twist about the vertical counts too) within the stance_* tolerances, at the interval's start
 *  and end and every sample inside. One Violation (kind Stance, `a` the foot link, `b` "floor")
 *  per interval, foot, quantity and contiguous stretch; `amount` = worst value − tolerance. */
void checkStance(const Plan& plan, const RobotModel& model, const RobotProfile& profile,
                 const PlanModelMap& map, const VerifyOptions& options, VerificationReport& report);

/** checkStance() as a SampleConsumer: make it (the feet are posed at each support interval's
 *  start here), feed it `samples` (the sample times of options.sample_period_s), then finish()
 *  (the interval ends; appends what checkStance() appends). The plan, model, profile and map
 *  are referenced until finish(). @throws std::invalid_argument when a foot link is unknown. */
std::unique_ptr<SampleConsumer> makeStanceCheck(const Plan& plan, const RobotModel& model,
                                                const RobotProfile& profile,
                                                const PlanModelMap& map,
                                                const VerifyOptions& options,
                                                const std::vector<double>& samples);

/** FK of the plan's joints reproduces plan.targets within the kinematic tolerances. One
 *  Violation (kind Kinematics, `a` the link) per track, quantity (position, orientation) and
 *  contiguous stretch of track times; `amount` = worst error − tolerance (m or rad).
 *  @throws std::invalid_argument when a track names an unknown link, its time and pose counts
 *  differ, or a time or pose is not finite. */
void checkKinematics(const Plan& plan, const RobotModel& model, const PlanModelMap& map,
                     const VerifyOptions& options, VerificationReport& report);

/** 3D oracle for the cross-validation: true when `link` is closer than the obstacle margin to
 *  any obstacle at time t (provided by the collision checker); X_WL holds every link's pose at
 *  t (forwardKinematics() of the plan's state), so that the oracle need not compute it again. */
using ObstacleProximity =
    std::function<bool(double t, int link, const std::vector<Eigen::Isometry3d>& X_WL)>;

/** The sagittal rectangle of an obstacle grown by margin m: [x_min − m, x_max + m] ×
 *  [max(0, z_min − m), z_max + m] (for a box on the floor: [0, h + m]). */
Rect2 sagittalRect(const SceneBox& box, double margin);

/** The planner's 2D signed-area check (profile outline: thigh segment in the thigh link frame,
 *  shank polygon in the shank link frame, foot triangle in the ankle frame — the child link of
 *  the leg's last joint, which is the foot link when the sole is not a separate link — each 2D
 *  point (x, z) taken as the 3D point (x, 0, z) of that frame, posed by FK and projected to the
 *  world x–z plane at each sample; obstacle rectangles from sagittalRect() with
 *  obstacle_margin_m; exact predicates) against proximity3d for the part's link (thigh_link,
 *  shank_link, foot_link), per leg part. Appends six entries to report.sagittal: "right thigh",
 *  "right shank", "right foot", "left thigh", "left shank", "left foot". A 2D-safe-3D-unsafe
 *  sample is a dangerous miss (its time listed, first 100). The 2D test ignores y (the
 *  obstacle is taken as wider than the robot). No Violation is appended. */
void crossValidateSagittal(const Plan& plan, const RobotModel& model, const RobotProfile& profile,
                           const Scene& scene, const PlanModelMap& map,
                           const VerifyOptions& options, const ObstacleProximity& proximity3d,
                           VerificationReport& report);

/** crossValidateSagittal() as a SampleConsumer: make it (throws as crossValidateSagittal()
 *  does for a bad profile or a missing oracle), feed it the sample times of
 *  options.sample_period_s, then finish() (appends what crossValidateSagittal() appends; the
 *  sample count is that of the sample() calls). The model and profile are referenced until
 *  finish(). */
std::unique_ptr<SampleConsumer> makeSagittalCheck(const RobotModel& model,
                                                  const RobotProfile& profile, const Scene& scene,
                                                  const VerifyOptions& options,
                                                  ObstacleProximity proximity3d);

}  // namespace clearstep::detail
