// Plan-to-model mapping, sample times and violating stretches, shared by the sampled checks.
#include "sampled_checks.h"

#include <clearstep/geometry/kinematics.h>

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace clearstep::detail {

namespace {

std::string num(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

void requireStateSize(const char* fn, const PlanModelMap& map, const PlanState& s,
                      const Eigen::VectorXd& v, int nq) {
  if (static_cast<std::size_t>(v.size()) != map.q_of_plan_joint.size())
    throw std::invalid_argument(std::string(fn) + "(): the state at t = " + num(s.t) + " s has " +
                                std::to_string(v.size()) + " joints; the map has " +
                                std::to_string(map.q_of_plan_joint.size()));
  if (static_cast<std::size_t>(nq) != map.plan_joint_of_q.size())
    throw std::invalid_argument(std::string(fn) + "(): nq = " + std::to_string(nq) +
                                " but the map was built for a model with " +
                                std::to_string(map.plan_joint_of_q.size()) + " moving joints");
}

void scatter(const PlanModelMap& map, const Eigen::VectorXd& v, int nq, Eigen::VectorXd& out) {
  out.setZero(nq);
  for (std::size_t i = 0; i < map.q_of_plan_joint.size(); ++i)
    out[map.q_of_plan_joint[i]] = v[static_cast<Eigen::Index>(i)];
}

}  // namespace

PlanModelMap mapPlanToModel(const Plan& plan, const RobotModel& model,
                            std::vector<std::string>* missing) {
  if (plan.robot() != model.name())
    throw std::invalid_argument("mapPlanToModel(): the plan is for robot '" + plan.robot() +
                                "' but the model is '" + model.name() + "'");
  PlanModelMap map;
  map.plan_joint_of_q.assign(static_cast<std::size_t>(model.nq()), -1);
  const std::vector<std::string>& names = plan.jointNames();
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::optional<int> j = model.findJoint(names[i]);
    if (!j)
      throw std::invalid_argument("mapPlanToModel(): plan joint " + std::to_string(i) + " '" +
                                  names[i] + "' is not a joint of model '" + model.name() + "'");
    const int qi = model.joints()[static_cast<std::size_t>(*j)].q_index;
    if (qi < 0)
      throw std::invalid_argument("mapPlanToModel(): plan joint " + std::to_string(i) + " '" +
                                  names[i] + "' is a fixed joint of model '" + model.name() + "'");
    map.q_of_plan_joint.push_back(qi);
    map.plan_joint_of_q[static_cast<std::size_t>(qi)] = static_cast<int>(i);
  }
  if (missing) {
    missing->clear();
    for (int qi = 0; qi < model.nq(); ++qi)
      if (map.plan_joint_of_q[static_cast<std::size_t>(qi)] < 0)
        missing->push_back(model.joints()[static_cast<std::size_t>(model.jointOfQ(qi))].name);
  }
  return map;
}

Eigen::VectorXd modelConfiguration(const PlanModelMap& map, const PlanState& s, int nq) {
  requireStateSize("modelConfiguration", map, s, s.q, nq);
  Eigen::VectorXd out;
  scatter(map, s.q, nq, out);
  return out;
}

Eigen::VectorXd modelVelocity(const PlanModelMap& map, const PlanState& s, int nq) {
  requireStateSize("modelVelocity", map, s, s.qdot, nq);
  Eigen::VectorXd out;
  scatter(map, s.qdot, nq, out);
  return out;
}

PoseEvaluator::PoseEvaluator(const Plan& plan, const RobotModel& model, const PlanModelMap& map,
                             const std::vector<int>& links)
    : plan_(plan), model_(model), map_(map), all_links_(links.empty()) {
  if (!all_links_) joints_ = jointsPosing(model, links);
}

const std::vector<Eigen::Isometry3d>& PoseEvaluator::at(double t, bool velocities) {
  at(t, velocities, X_WL_);
  return X_WL_;
}

void PoseEvaluator::at(double t, bool velocities, std::vector<Eigen::Isometry3d>& X_WL) {
  plan_.state(t, s_);
  requireStateSize("PoseEvaluator::at", map_, s_, s_.q, model_.nq());
  scatter(map_, s_.q, model_.nq(), q_);
  if (velocities) {
    requireStateSize("PoseEvaluator::at", map_, s_, s_.qdot, model_.nq());
    scatter(map_, s_.qdot, model_.nq(), qdot_);
  }
  if (all_links_)
    forwardKinematics(model_, s_.X_WB, q_, X_WL);
  else
    forwardKinematics(model_, s_.X_WB, q_, X_WL, joints_);
}

void feedSamples(const Plan& plan, const RobotModel& model, const PlanModelMap& map,
                 const std::vector<double>& samples,
                 const std::vector<SampleConsumer*>& consumers) {
  if (consumers.empty()) return;
  std::vector<int> links;
  for (const SampleConsumer* c : consumers)
    links.insert(links.end(), c->links().begin(), c->links().end());
  if (links.empty()) links.push_back(model.rootLink());  // PoseEvaluator: empty means all links
  PoseEvaluator pe(plan, model, map, links);
  for (double t : samples) {
    const std::vector<Eigen::Isometry3d>& X_WL = pe.at(t);
    for (SampleConsumer* c : consumers) c->sample(t, X_WL);
  }
}

std::vector<double> sampleTimes(const Plan& plan, double sample_period_s) {
  if (!std::isfinite(sample_period_s) || !(sample_period_s > 0))
    throw std::invalid_argument("sampleTimes(): sample period " + num(sample_period_s) +
                                " s must be finite and > 0");
  const double t0 = plan.startTime(), t1 = plan.endTime();
  const double count = std::floor((t1 - t0) / sample_period_s);
  if (count > 1e8)
    throw std::invalid_argument("sampleTimes(): sample period " + num(sample_period_s) +
                                " s gives " + num(count) + " samples over [" + num(t0) + ", " +
                                num(t1) + "] s (more than 1e8)");
  std::vector<double> t;
  t.reserve(static_cast<std::size_t>(count) + 2);
  const double close = 1e-9 * sample_period_s;
  for (std::size_t k = 0;; ++k) {
    const double tk = t0 + static_cast<double>(k) * sample_period_s;
    if (tk >= t1 - close) break;
    t.push_back(tk);
  }
  t.push_back(t1);
  return t;
}

std::vector<Stretch> violatingStretches(const std::vector<double>& t,
                                        const std::vector<double>& excess) {
  if (t.size() != excess.size())
    throw std::invalid_argument("violatingStretches(): " + std::to_string(t.size()) +
                                " times but " + std::to_string(excess.size()) + " values");
  std::vector<Stretch> out;
  auto violating = [&](std::size_t i) { return !(excess[i] <= 0); };  // NaN violates
  for (std::size_t i = 0; i < excess.size();) {
    if (!violating(i)) {
      ++i;
      continue;
    }
    Stretch s{i, i, i};
    while (s.last + 1 < excess.size() && violating(s.last + 1)) ++s.last;
    for (std::size_t k = s.first; k <= s.last; ++k) {
      const bool nan_k = std::isnan(excess[k]), nan_w = std::isnan(excess[s.worst]);
      if (nan_w) break;
      if (nan_k || excess[k] > excess[s.worst]) s.worst = k;
    }
    out.push_back(s);
    i = s.last + 1;
  }
  return out;
}

}  // namespace clearstep::detail
