#pragma once
// Private to clearstep::reports: evaluating a plan on the robot model for the figures and the
// 3D view (FK of plan.state, leg points, support polygons).
#include <clearstep/geometry/profile.h>
#include <clearstep/geometry/robot_model.h>
#include <clearstep/planner/plan.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <string>
#include <vector>

namespace clearstep::reports_detail {

/** Maps plan states to model configurations (model joints the plan does not move are held at
 *  0, as verify() does) and evaluates FK. */
class PlanSampler {
 public:
  /** @throws std::invalid_argument ("<fn>(): ...") when the plan's robot name is not the
   *  model's or a plan joint is not a moving joint of the model. */
  PlanSampler(const Plan& plan, const RobotModel& model, const char* fn);

  /** Model configuration (size nq) at a plan state. */
  Eigen::VectorXd configuration(const PlanState& s) const;
  /** Model velocity (size nq) at a plan state. */
  Eigen::VectorXd velocity(const PlanState& s) const;
  /** X_WL of every link at time t. */
  std::vector<Eigen::Isometry3d> poses(double t) const;

  const Plan& plan() const { return plan_; }
  const RobotModel& model() const { return model_; }

 private:
  const Plan& plan_;
  const RobotModel& model_;
  std::vector<int> q_of_plan_joint_;
};

/** t0, t0 + period, ... and t1 (at least 2 samples, period raised so that there are at most
 *  max_samples). @throws std::invalid_argument when period is not finite and > 0. */
std::vector<double> sampleTimes(double t0, double t1, double period, std::size_t max_samples,
                                const char* fn);

/** The leg points of the sagittal figure, world frame, m. */
struct LegPoints {
  Eigen::Vector3d hip, knee, ankle, toe, heel;
};
/** hip = thigh link origin, knee = shank link origin, ankle = foot link origin, toe and heel =
 *  the profile's foot outline points 1 and 2 (x, z of the ankle frame, y = 0). */
LegPoints legPoints(const RobotModel& model, const RobotProfile& profile, const LegProfile& leg,
                    const std::vector<Eigen::Isometry3d>& X_WL);

/** The corners (world x, y) of a sole rectangle: x in [-heel_length, toe_length], y within
 *  +-sole_width/2 of the sole frame S = X_WF * X_FS. */
std::vector<Eigen::Vector2d> soleCorners(const RobotModel& model, const RobotProfile& profile,
                                         const LegProfile& leg,
                                         const std::vector<Eigen::Isometry3d>& X_WL);

/** Convex hull (counter-clockwise, no repeated first point) of 2D points (Andrew's chain). */
std::vector<Eigen::Vector2d> convexHull(std::vector<Eigen::Vector2d> points);

/** The support polygon of a support state: hull of the supporting soles' corners. */
std::vector<Eigen::Vector2d> supportPolygon(const RobotModel& model, const RobotProfile& profile,
                                            Support support,
                                            const std::vector<Eigen::Isometry3d>& X_WL);

/** The leg that swings first: the swing leg of the first single-support interval (right when
 *  the plan has none). */
const LegProfile& firstSwingLeg(const Plan& plan, const RobotProfile& profile);

/** Index of a link by name, or -1. */
int linkOrMinusOne(const RobotModel& model, const std::string& name);

}  // namespace clearstep::reports_detail
