// checkStepOverPlan(): the planner's sagittal, floor and balance checks re-run on a finished Plan
// at any sampling period, from the Plan's interpolation and full-model forward kinematics.
#include <clearstep/planner/step_over_planner.h>

#include <clearstep/geometry/kinematics.h>

#include "format_number.h"
#include "step_over_planner_internal.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace clearstep {

namespace {

constexpr std::size_t kMaxFailures = 100;

void record(StepOverChecks& out, double t, const char* check, const std::string& part,
            double amount) {
  ++out.failure_count;
  if (out.failures.size() < kMaxFailures) out.failures.push_back({t, check, part, amount});
}

}  // namespace

StepOverChecks checkStepOverPlan(const Plan& plan, const RobotModel& model,
                                 const RobotProfile& profile, const StepOverCheckOptions& o) {
  using detail::num;
  if (!plan.obstacle || !plan.obstacle_x)
    throw std::invalid_argument("checkStepOverPlan(): the plan records no obstacle or obstacle_x");
  if (!std::isfinite(o.sample_period) || !(o.sample_period > 0))
    throw std::invalid_argument("checkStepOverPlan(): sample_period = " + num(o.sample_period) +
                                " s must be finite and > 0");
  for (const auto& [name, v] :
       {std::pair<const char*, double>{"sagittal_clearance", o.sagittal_clearance},
        {"floor_tolerance", o.floor_tolerance},
        {"balance_margin", o.balance_margin}})
    if (!std::isfinite(v) || v < 0)
      throw std::invalid_argument(std::string("checkStepOverPlan(): ") + name + " = " + num(v) +
                                  " must be finite and >= 0");
  const detail::RobotData robot = detail::makeRobotData(model, profile);
  // Plan joint i -> model configuration index.
  std::vector<int> map;
  for (const std::string& name : plan.jointNames()) {
    const auto j = model.findJoint(name);
    if (!j || model.joints()[static_cast<std::size_t>(*j)].q_index < 0)
      throw std::invalid_argument("checkStepOverPlan(): plan joint '" + name +
                                  "' is not a moving joint of model '" + model.name() + "'");
    map.push_back(model.joints()[static_cast<std::size_t>(*j)].q_index);
  }
  if (static_cast<int>(map.size()) != model.nq())
    throw std::invalid_argument("checkStepOverPlan(): the plan has " + std::to_string(map.size()) +
                                " joints; model '" + model.name() + "' has " +
                                std::to_string(model.nq()));

  const Obstacle& obs = *plan.obstacle;
  const Rect2 bare = detail::obstacleRect(*plan.obstacle_x, obs.depth, obs.height);
  StepOverChecks out;
  out.min_sagittal_clearance = std::numeric_limits<double>::infinity();
  out.min_mesh_clearance = std::numeric_limits<double>::infinity();
  out.min_com_margin = std::numeric_limits<double>::infinity();
  out.min_swing_height = std::numeric_limits<double>::infinity();
  const double t0 = plan.startTime(), t1 = plan.endTime();
  const auto n = static_cast<std::size_t>(std::floor((t1 - t0) / o.sample_period + 1e-9));
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nq());
  std::vector<Eigen::Isometry3d> X_WL;
  detail::PosedLeg posed;
  std::vector<Eigen::Vector2d> corners;
  for (std::size_t i = 0; i <= n + 1; ++i) {
    const double t = i <= n ? t0 + static_cast<double>(i) * o.sample_period : t1;
    if (i == n + 1 && !(t > t0 + static_cast<double>(n) * o.sample_period)) break;
    const PlanState s = plan.state(t);
    for (std::size_t k = 0; k < map.size(); ++k) q[map[k]] = s.q[static_cast<Eigen::Index>(k)];
    forwardKinematics(model, s.X_WB, q, X_WL);
    ++out.samples;
    corners.clear();
    for (const detail::LegData* leg : {&robot.right, &robot.left}) {
      detail::poseLeg(profile, *leg, X_WL, posed);
      const std::string hit =
          detail::legHitsObstacle(posed, bare, o.sagittal_clearance, o.close_shank_gap);
      if (!hit.empty()) record(out, t, "sagittal", leg->name + " " + hit, 0.0);
      if (detail::legBoxRectDistance(posed, bare) < out.min_sagittal_clearance)
        out.min_sagittal_clearance = std::min(
            out.min_sagittal_clearance, detail::legRectDistance(posed, bare, o.close_shank_gap));
      if (o.sagittal_meshes) {
        detail::poseLegMeshes(*leg, X_WL, posed.X_WM);
        std::string mesh_part;
        // Exact below the cutoff: enough for the minimum and for the record below.
        const double d = detail::legMeshRectDistance(
            *leg, posed.X_WM, bare, std::max(out.min_mesh_clearance, o.sagittal_clearance),
            &mesh_part);
        out.min_mesh_clearance = std::min(out.min_mesh_clearance, d);
        if (d < o.sagittal_clearance)
          record(out, t, "sagittal", leg->name + " " + mesh_part + " (mesh)", d);
      }
      const bool stance =
          s.support == Support::Double || (s.support == Support::Right) == (leg == &robot.right);
      if (stance) {
        detail::soleCorners(robot, X_WL[static_cast<std::size_t>(leg->foot_link)] * leg->X_FS,
                            corners);
      } else {
        double low = detail::footLowestZ(posed);
        // Exact where it could lower the smallest swing height so far or be recorded: a value
        // at or above both changes neither.
        if (o.sagittal_meshes)
          low = std::min(
              low, detail::legMeshLowestZ(*leg, posed.X_WM,
                                          std::max(out.min_swing_height, -o.floor_tolerance)));
        out.min_swing_height = std::min(out.min_swing_height, low);
        if (low < -o.floor_tolerance) record(out, t, "floor", leg->name + " foot", -low);
      }
    }
    const Eigen::Vector3d com = centerOfMass(model, X_WL);
    const double margin = detail::polygonMargin(com.head<2>(), detail::convexHull(corners));
    out.min_com_margin = std::min(out.min_com_margin, margin);
    if (margin < o.balance_margin) record(out, t, "balance", toString(s.support), margin);
  }
  return out;
}

}  // namespace clearstep
