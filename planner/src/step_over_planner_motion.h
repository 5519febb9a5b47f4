#pragma once
// Private to the step-over planner: the planned motion (foot and waist trajectories by part), its
// evaluation with leg IK at one instant, the checks of method.md steps 11, 12 and 14, the swing
// foot's control points (steps 5-9), the resolved momentum control pass (step 15) and the
// assembly of the Plan.
#include "step_over_planner_internal.h"

#include <clearstep/planner/step_over_planner.h>

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace clearstep::detail {

/** The five parts of the motion, in time order. */
enum Part { kApproach = 0, kPhase1 = 1, kPhase2 = 2, kPhase3 = 3, kSettle = 4 };
inline constexpr int kParts = 5;
/** "approach", "phase1", ... */
const char* partName(int part);

/** The planned lower-body motion. */
struct Motion {
  PhaseTimes times;
  FootTrajectory front, rear;                 ///< swing feet of Phases 1 and 3 (held outside)
  std::array<WaistTrajectory, kParts> waist;  ///< p_WB(t) of each part
  double front_y = 0, rear_y = 0;             ///< m
  /** CoM y the waist placement aims at in Phases 1 (rear stance) and 3 (front stance), m: the
   *  balance reference's y in single support. */
  double rear_com_y = 0, front_com_y = 0;
  const LegData* front_leg = nullptr;
  const LegData* rear_leg = nullptr;
  /** Signed pelvis yaw of Phases 1-3 (StepOverOptions::waist_yaw, positive about +z), rad. */
  double yaw = 0;
  /** The part containing t (the later one at a boundary). */
  int partAt(double t) const;
  /** The pelvis yaw at t (derivative 0) or its first or second time derivative: 0 in the
   *  approach and the settle, `yaw` in Phase 2, rest-to-rest quintics in Phases 1 and 3. */
  double yawAt(double t, int derivative = 0) const;
};

/** The base pose with its origin at p and turned by `yaw` about +z. */
Eigen::Isometry3d basePose(const Eigen::Vector3d& p, double yaw);

/** One leg at one instant: joint positions and velocities (chain order) and link frames. */
struct LegState {
  std::array<double, 6> q{}, qdot{};
  double beta = 0;  ///< sole roll (StepOverOptions::swing_foot_roll), rad
  LegFrames frames;
  PosedLeg posed;
};

/** The whole lower body at one instant. */
struct Sample {
  double t = 0;
  int part = 0;
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero(), v_WB = Eigen::Vector3d::Zero();
  double yaw = 0, yaw_rate = 0;        ///< pelvis yaw about +z, rad, rad/s
  SagittalPose front_pose, rear_pose;  ///< ankle (x, z, alpha) of each foot
  LegState front, rear;
};

/** Why a check failed. */
enum class FailKind {
  None,
  Ik,
  Knee,
  KneeUpper,
  Speed,
  Collision,
  Floor,
  Balance,
  SelfCollision,
  Geometry
};

struct Failure {
  FailKind kind = FailKind::None;
  double t = 0;
  int part = 0;
  std::string where;           ///< "right shank", "left leg", ...
  std::string message;         ///< full description for the log
  bool beyond_limits = false;  ///< a leg joint outside its limits (IK solved, out of range)
  explicit operator bool() const { return kind != FailKind::None; }
};

/** What the checks need besides the motion. */
struct CheckContext {
  const RobotData* robot = nullptr;
  const StepOverOptions* options = nullptr;
  Rect2 rect;           ///< the obstacle's rectangle (x-z)
  double min_knee = 0;  ///< rad
  /** balancePass()'s self-clearance bodies and pairs for `self_clearance_joints`, built on its
   *  first use in this plan() (qhull of every link: the same for every attempt). */
  mutable std::shared_ptr<const SelfClearance> self_clearance;
  mutable std::vector<int> self_clearance_joints;
};

/** Evaluates the motion at t: waist, feet, IK of both legs, joint velocities, and the checks of
 *  steps 11/12/14 at that instant (limits, knee bound, speeds, sagittal collision, floor). */
Failure evaluateSample(const CheckContext& ctx, const Motion& motion, double t, Sample& out);

/** The whole-body CoM (standing upper body) with the waist at p (turned by Motion::yaw, as it
 *  is at p4 and p'1) and the feet flat on the floor at rear_x and front_x; false when a leg
 *  cannot reach. */
bool comAtPhase2End(const CheckContext& ctx, const Motion& m, const Eigen::Vector3d& p,
                    double rear_x, double front_x, Eigen::Vector3d& com);

/** Leg IK with the feet flat on the floor at rear x = 0 and front x = s_l and the waist at p
 *  (step 11). */
Failure phase2EndCheck(const CheckContext& ctx, const Motion& motion, const Eigen::Vector3d& p,
                       double s_l, const char* label, double t, int part);

/** Evaluates and checks the waypoints [from, to) (storing them in samples[i]), then the extra
 *  instants `control_times` (control points; not stored) that fall in [times[from],
 *  times[to - 1]]. The first failure, or none. */
Failure checkMotion(const CheckContext& ctx, const Motion& motion, const std::vector<double>& times,
                    std::size_t from, std::size_t to, const std::vector<double>& control_times,
                    std::vector<Sample>& samples);

/** The swing foot of one single-support phase (steps 5-9, with the waist of step 10). */
struct SwingPlan {
  bool ok = false;
  std::string message;                        ///< why not, when !ok
  double alpha2_limit = 0, alpha3_limit = 0;  ///< alpha2_min, alpha3_max of step 7, rad
  int iterations = 0;
  bool f3_clamped = false;     ///< x3 clamped to x4 - landing_clamp_margin (step 8)
  bool f3_moved_back = false;  ///< x3 moved further back so that x(t) is monotone
  double x3_formula = 0;       ///< x3 of the formula, m
  FootTrajectory foot;
  WaistTrajectory waist;
};

struct SwingInputs {
  const LegData* leg = nullptr;
  double foot_y = 0;                       ///< m
  Eigen::Vector3d waist_start, waist_end;  ///< p1 and p4 (or p'1 and p'4), m
  double t_start = 0, duration = 0;        ///< s
  double x_o = 0, s_l = 0, r_h = 0;
  InteriorPointOptions interior;       ///< step 8 margins of this foot (options + any swing raise)
  std::array<double, 4> waist_lift{};  ///< m, added to the z of the waist's four points
  /** waist_lift[1..3] (equal, waist_lift[0] = 0) is reached by liftFollowingAnkle() instead
   *  of the spline (StepOverOptions::phase3_lift_follows_foot) */
  bool lift_follows_foot = false;
  /** Pelvis yaw at the phase's start and end (Motion::yawAt()), rad; step 7 uses it at the
   *  chord-length fractions of f2 and f3. */
  double yaw_start = 0, yaw_end = 0;
};

SwingPlan planSwing(const CheckContext& ctx, const Obstacle& obstacle, const SwingInputs& in);

/** The resolved-momentum pass over the waypoints (step 15) and its balance check. */
struct BalancePass {
  Failure failure;  ///< kind SelfCollision or Balance (the first self-clearance failure wins)
  std::vector<Eigen::VectorXd> q;    ///< full configuration per waypoint
  std::vector<Eigen::Vector3d> com;  ///< p_WCm per waypoint, m
  double min_margin = 0;             ///< m
  double min_self_clearance = 0;     ///< lower bound over the waypoints, m (inf when off)
};

BalancePass balancePass(const CheckContext& ctx, const Motion& motion,
                        const std::vector<Sample>& samples, double s_l);

/** Builds the Plan from the checked samples and the balance pass. */
Plan assemblePlan(const CheckContext& ctx, const Motion& motion, const std::vector<Sample>& samples,
                  const BalancePass& balance);

/** The time grid: each part split into ceil(duration / period) equal intervals. */
std::vector<double> timeGrid(const PhaseTimes& times, double period);

/** The part durations turned into start times. */
PhaseTimes phaseTimes(const PhaseDurations& d);

}  // namespace clearstep::detail
