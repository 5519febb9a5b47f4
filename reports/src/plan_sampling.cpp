// Evaluating a plan on the robot model for the report's figures and 3D view.
#include "plan_sampling.h"

#include "text_format.h"

#include <clearstep/geometry/kinematics.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace clearstep::reports_detail {

PlanSampler::PlanSampler(const Plan& plan, const RobotModel& model, const char* fn)
    : plan_(plan), model_(model) {
  if (plan.robot() != model.name())
    throw std::invalid_argument(std::string(fn) + "(): the plan is for robot '" + plan.robot() +
                                "' but the model is '" + model.name() + "'");
  const std::vector<std::string>& names = plan.jointNames();
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::optional<int> j = model.findJoint(names[i]);
    const int qi = j ? model.joints()[static_cast<std::size_t>(*j)].q_index : -1;
    if (qi < 0)
      throw std::invalid_argument(std::string(fn) + "(): plan joint " + std::to_string(i) + " '" +
                                  names[i] + "' is not a moving joint of model '" + model.name() +
                                  "'");
    q_of_plan_joint_.push_back(qi);
  }
}

Eigen::VectorXd PlanSampler::configuration(const PlanState& s) const {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model_.nq());
  for (std::size_t i = 0; i < q_of_plan_joint_.size(); ++i)
    q[q_of_plan_joint_[i]] = s.q[static_cast<Eigen::Index>(i)];
  return q;
}

Eigen::VectorXd PlanSampler::velocity(const PlanState& s) const {
  Eigen::VectorXd v = Eigen::VectorXd::Zero(model_.nq());
  for (std::size_t i = 0; i < q_of_plan_joint_.size(); ++i)
    v[q_of_plan_joint_[i]] = s.qdot[static_cast<Eigen::Index>(i)];
  return v;
}

std::vector<Eigen::Isometry3d> PlanSampler::poses(double t) const {
  const PlanState s = plan_.state(t);
  return forwardKinematics(model_, s.X_WB, configuration(s));
}

std::vector<double> sampleTimes(double t0, double t1, double period, std::size_t max_samples,
                                const char* fn) {
  if (!std::isfinite(period) || !(period > 0))
    throw std::invalid_argument(std::string(fn) + "(): sample period " + formatNumber(period) +
                                " s must be finite and > 0");
  const double span = t1 - t0;
  if (max_samples < 2) max_samples = 2;
  if (span / period > static_cast<double>(max_samples - 1))
    period = span / static_cast<double>(max_samples - 1);
  std::vector<double> t;
  for (std::size_t k = 0;; ++k) {
    const double tk = t0 + static_cast<double>(k) * period;
    if (tk >= t1 - 1e-9 * period || t.size() + 1 >= max_samples) break;
    t.push_back(tk);
  }
  t.push_back(t1);
  return t;
}

namespace {

Eigen::Vector3d origin(const std::vector<Eigen::Isometry3d>& X_WL, int link) {
  if (link < 0) return Eigen::Vector3d::Constant(std::nan(""));
  return X_WL[static_cast<std::size_t>(link)].translation();
}

}  // namespace

int linkOrMinusOne(const RobotModel& model, const std::string& name) {
  const std::optional<int> i = model.findLink(name);
  return i ? *i : -1;
}

LegPoints legPoints(const RobotModel& model, const RobotProfile& profile, const LegProfile& leg,
                    const std::vector<Eigen::Isometry3d>& X_WL) {
  LegPoints p;
  p.hip = origin(X_WL, linkOrMinusOne(model, leg.thigh_link));
  p.knee = origin(X_WL, linkOrMinusOne(model, leg.shank_link));
  const int foot = linkOrMinusOne(model, leg.foot_link);
  p.ankle = origin(X_WL, foot);
  const auto footPoint = [&](std::size_t k, const Eigen::Vector3d& fallback) {
    if (foot < 0) return Eigen::Vector3d(Eigen::Vector3d::Constant(std::nan("")));
    Eigen::Vector3d p_F = fallback;
    if (profile.outline.foot.size() > k)
      p_F = Eigen::Vector3d(profile.outline.foot[k].x(), 0, profile.outline.foot[k].y());
    return Eigen::Vector3d(X_WL[static_cast<std::size_t>(foot)] * p_F);
  };
  p.toe = footPoint(1, Eigen::Vector3d(profile.toe_length, 0, -profile.ankle_height));
  p.heel = footPoint(2, Eigen::Vector3d(-profile.heel_length, 0, -profile.ankle_height));
  return p;
}

std::vector<Eigen::Vector2d> soleCorners(const RobotModel& model, const RobotProfile& profile,
                                         const LegProfile& leg,
                                         const std::vector<Eigen::Isometry3d>& X_WL) {
  const int foot = linkOrMinusOne(model, leg.foot_link);
  if (foot < 0) return {};
  const Eigen::Isometry3d X_WS = X_WL[static_cast<std::size_t>(foot)] * leg.X_FS;
  const double hw = profile.sole_width / 2;
  std::vector<Eigen::Vector2d> c;
  for (const Eigen::Vector2d& p_S :
       {Eigen::Vector2d(profile.toe_length, hw), Eigen::Vector2d(-profile.heel_length, hw),
        Eigen::Vector2d(-profile.heel_length, -hw), Eigen::Vector2d(profile.toe_length, -hw)})
    c.push_back((X_WS * Eigen::Vector3d(p_S.x(), p_S.y(), 0)).head<2>());
  return c;
}

std::vector<Eigen::Vector2d> convexHull(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  const auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a,
                        const Eigen::Vector2d& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  std::vector<Eigen::Vector2d> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, lower = k + 1; i > 0; --i) {
    while (k >= lower && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

std::vector<Eigen::Vector2d> supportPolygon(const RobotModel& model, const RobotProfile& profile,
                                            Support support,
                                            const std::vector<Eigen::Isometry3d>& X_WL) {
  std::vector<Eigen::Vector2d> corners;
  if (support != Support::Left)
    for (const auto& c : soleCorners(model, profile, profile.right_leg, X_WL)) corners.push_back(c);
  if (support != Support::Right)
    for (const auto& c : soleCorners(model, profile, profile.left_leg, X_WL)) corners.push_back(c);
  return convexHull(corners);
}

const LegProfile& firstSwingLeg(const Plan& plan, const RobotProfile& profile) {
  for (const SupportInterval& s : plan.support()) {
    if (s.support == Support::Right) return profile.left_leg;
    if (s.support == Support::Left) return profile.right_leg;
  }
  return profile.right_leg;
}

}  // namespace clearstep::reports_detail
