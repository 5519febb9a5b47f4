// Resolved momentum control of the upper body on the linear momentum (see the header).
#include <clearstep/planner/upper_body_balance.h>

#include <clearstep/geometry/kinematics.h>

#include "format_number.h"

#include <Eigen/LU>

#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>

namespace clearstep {

using detail::num;

void validateUpperBodyBalanceOptions(const UpperBodyBalanceOptions& o) {
  auto nonNegative = [](const char* field, double v) {
    if (!std::isfinite(v) || v < 0)
      throw std::invalid_argument(std::string("validateUpperBodyBalanceOptions(): ") + field +
                                  " = " + num(v) + " must be finite and >= 0");
  };
  nonNegative("gain", o.gain);
  nonNegative("damping", o.damping);
  nonNegative("posture_gain", o.posture_gain);
  nonNegative("limit_margin", o.limit_margin);
  if (!std::isfinite(o.max_deviation) || !(o.max_deviation > 0))
    throw std::invalid_argument("validateUpperBodyBalanceOptions(): max_deviation = " +
                                num(o.max_deviation) + " rad must be finite and > 0");
  if (!std::isfinite(o.speed_fraction) || !(o.speed_fraction > 0) || o.speed_fraction > 1)
    throw std::invalid_argument("validateUpperBodyBalanceOptions(): speed_fraction = " +
                                num(o.speed_fraction) + " must be in (0, 1]");
}

UpperBodyBalancer::UpperBodyBalancer(const RobotModel& model,
                                     const std::vector<std::string>& joints,
                                     const UpperBodyBalanceOptions& options)
    : model_(&model), options_(options) {
  validateUpperBodyBalanceOptions(options);
  if (joints.empty())
    throw std::invalid_argument("UpperBodyBalancer(): no upper-body joints given");
  std::set<std::string> seen;
  for (const std::string& name : joints) {
    if (!seen.insert(name).second)
      throw std::invalid_argument("UpperBodyBalancer(): joint '" + name + "' is listed twice");
    const auto j = model.findJoint(name);
    if (!j)
      throw std::invalid_argument("UpperBodyBalancer(): no joint '" + name + "' in model '" +
                                  model.name() + "'");
    const Joint& joint = model.joints()[static_cast<std::size_t>(*j)];
    if (joint.type != JointType::Revolute && joint.type != JointType::Continuous)
      throw std::invalid_argument("UpperBodyBalancer(): joint '" + name + "' is " +
                                  toString(joint.type) + "; the balancer needs revolute joints");
    joint_.push_back(*j);
    q_index_.push_back(joint.q_index);
    subtree_.push_back(subtreeLinks(model, joint.child_link));
    const bool limited = joint.limits.has_position_limits;
    lower_.push_back(limited ? joint.limits.lower : -std::numeric_limits<double>::infinity());
    upper_.push_back(limited ? joint.limits.upper : std::numeric_limits<double>::infinity());
    speed_.push_back(joint.limits.velocity);
  }
  {
    std::vector<int> moved;
    for (const std::vector<int>& links : subtree_)
      moved.insert(moved.end(), links.begin(), links.end());
    posing_ = jointsPosing(model, moved);
  }
  total_mass_ = model.totalMass();
  if (!(total_mass_ > 0))
    throw std::invalid_argument("UpperBodyBalancer(): model '" + model.name() +
                                "' has zero total mass");
  p_Cm_.resize(model.links().size());
}

void UpperBodyBalancer::computePoses(const Eigen::Isometry3d& X_WB, const Eigen::VectorXd& q) {
  if (q.size() != model_->nq() || !q.allFinite())
    throw std::invalid_argument("UpperBodyBalancer: q has " + std::to_string(q.size()) +
                                " entries (model '" + model_->name() + "' has " +
                                std::to_string(model_->nq()) + ") or a non-finite entry");
  forwardKinematics(*model_, X_WB, q, X_WL_);
  updateLinkComs();
}

void UpperBodyBalancer::updateLinkComs() {
  for (std::size_t l = 0; l < p_Cm_.size(); ++l)
    p_Cm_[l] = transformPoint(X_WL_[l], model_->links()[l].inertial.p_LCm);
}

Eigen::Vector3d UpperBodyBalancer::bufferCentreOfMass() const {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (std::size_t l = 0; l < p_Cm_.size(); ++l) c += model_->links()[l].inertial.mass * p_Cm_[l];
  return c / total_mass_;
}

Eigen::Vector3d UpperBodyBalancer::centerOfMass(const Eigen::Isometry3d& X_WB,
                                                const Eigen::VectorXd& q) {
  computePoses(X_WB, q);
  return bufferCentreOfMass();
}

Eigen::MatrixXd UpperBodyBalancer::comJacobian(const Eigen::Isometry3d& X_WB,
                                               const Eigen::VectorXd& q) {
  comJacobianInto(X_WB, q, J3_);
  return J3_;
}

void UpperBodyBalancer::comJacobianInto(const Eigen::Isometry3d& X_WB, const Eigen::VectorXd& q,
                                        Eigen::Matrix3Xd& J) {
  computePoses(X_WB, q);
  J.resize(3, static_cast<Eigen::Index>(joint_.size()));
  for (std::size_t i = 0; i < joint_.size(); ++i) {
    const Joint& j = model_->joints()[static_cast<std::size_t>(joint_[i])];
    const std::size_t c = static_cast<std::size_t>(j.child_link);
    const Eigen::Vector3d axis = X_WL_[c].linear() * j.axis_J;
    Eigen::Vector3d moment = Eigen::Vector3d::Zero();
    for (int l : subtree_[i]) {
      const std::size_t li = static_cast<std::size_t>(l);
      moment += model_->links()[li].inertial.mass * (p_Cm_[li] - X_WL_[c].translation());
    }
    J.col(static_cast<Eigen::Index>(i)) = axis.cross(moment) / total_mass_;
  }
}

UpperBodyStep UpperBodyBalancer::step(const Eigen::Isometry3d& X_WB, Eigen::VectorXd& q,
                                      const Eigen::Vector2d& com_now, const Eigen::Vector2d& target,
                                      double dt, const Eigen::VectorXd& q_rest) {
  if (!std::isfinite(dt) || !(dt > 0))
    throw std::invalid_argument("UpperBodyBalancer::step(): dt = " + num(dt) +
                                " s must be finite and > 0");
  if (q.size() != model_->nq() || q_rest.size() != model_->nq())
    throw std::invalid_argument("UpperBodyBalancer::step(): q has " + std::to_string(q.size()) +
                                " entries and q_rest " + std::to_string(q_rest.size()) +
                                "; model '" + model_->name() + "' has " +
                                std::to_string(model_->nq()));
  if (!com_now.allFinite() || !target.allFinite())
    throw std::invalid_argument("UpperBodyBalancer::step(): the CoM or the target is not finite");
  comJacobianInto(X_WB, q, J3_);  // also fills p_Cm_
  const Eigen::Vector3d c = bufferCentreOfMass();

  UpperBodyStep out;
  out.com_predicted = c.head<2>();
  out.com_desired = target + (com_now - target) * std::exp(-options_.gain * dt);
  const Eigen::Vector2d e = out.com_desired - out.com_predicted;
  J_ = J3_.topRows(2);
  const Eigen::MatrixXd& J = J_;
  const std::size_t n = joint_.size();
  const auto N = static_cast<Eigen::Index>(n);

  // The box each joint's step must stay in: position limits shrunk by the margin, a share of
  // the velocity limit; never forcing a move, never moving further out. (The buffers are
  // members: this runs at every waypoint.)
  lo_.resize(n);
  hi_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double qi = q[q_index_[i]];
    const double rest = q_rest[q_index_[i]];
    lo_[i] = std::max(lower_[i] + options_.limit_margin, rest - options_.max_deviation) - qi;
    hi_[i] = std::min(upper_[i] - options_.limit_margin, rest + options_.max_deviation) - qi;
    if (speed_[i] > 0) {
      const double cap = options_.speed_fraction * speed_[i] * dt;
      lo_[i] = std::max(lo_[i], -cap);
      hi_[i] = std::min(hi_[i], cap);
    }
    lo_[i] = std::min(lo_[i], 0.0);
    hi_[i] = std::max(hi_[i], 0.0);
  }

  fixed_.assign(n, 0);
  dq_.setZero(N);
  Eigen::VectorXd& dq = dq_;
  const double lambda2 = options_.damping * options_.damping;
  for (std::size_t round = 0; round <= n; ++round) {
    free_.clear();
    Eigen::Vector2d rhs = e;
    for (std::size_t i = 0; i < n; ++i) {
      const auto ii = static_cast<Eigen::Index>(i);
      if (fixed_[i]) {
        rhs -= J.col(ii) * dq[ii];
      } else {
        free_.push_back(ii);
      }
    }
    if (free_.empty()) break;
    const auto nf = static_cast<Eigen::Index>(free_.size());
    Jf_.resize(2, nf);
    post_.resize(nf);
    for (Eigen::Index col = 0; col < nf; ++col) {
      Jf_.col(col) = J.col(free_[static_cast<std::size_t>(col)]);
      const int qi = q_index_[static_cast<std::size_t>(free_[static_cast<std::size_t>(col)])];
      post_[col] = options_.posture_gain * dt * (q_rest[qi] - q[qi]);
    }
    const Eigen::Matrix2d A = Jf_ * Jf_.transpose() + lambda2 * Eigen::Matrix2d::Identity();
    const Eigen::Matrix2d Ainv = A.inverse();
    // Task by damped least squares, then the posture in the (damped) null space.
    d_.noalias() = Jf_.transpose() * (Ainv * rhs);
    d_ += post_ - Jf_.transpose() * (Ainv * (Jf_ * post_));
    bool violated = false;
    for (Eigen::Index col = 0; col < nf; ++col) {
      const Eigen::Index fi = free_[static_cast<std::size_t>(col)];
      const std::size_t i = static_cast<std::size_t>(fi);
      const double v = d_[col];
      dq[fi] = v;
      if (v < lo_[i] || v > hi_[i]) {
        dq[fi] = v < lo_[i] ? lo_[i] : hi_[i];
        fixed_[i] = 1;
        violated = true;
      }
    }
    if (!violated) break;
  }
  for (std::size_t i = 0; i < n; ++i) {
    q[q_index_[i]] += dq[static_cast<Eigen::Index>(i)];
    if (fixed_[i]) ++out.saturated;
  }
  out.com_linear = out.com_predicted + J * dq;
  // Only the upper body moved: re-pose its links (the same arithmetic as a whole-body pass).
  forwardKinematics(*model_, X_WB, q, X_WL_, posing_);
  updateLinkComs();
  out.com_after = bufferCentreOfMass();
  return out;
}

}  // namespace clearstep
