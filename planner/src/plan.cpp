#include <clearstep/planner/plan.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

namespace clearstep {

const char* toString(Support support) {
  switch (support) {
    case Support::Double:
      return "double";
    case Support::Right:
      return "right";
    case Support::Left:
      return "left";
  }
  return "double";
}

Support supportFromString(const std::string& text) {
  if (text == "double") return Support::Double;
  if (text == "right") return Support::Right;
  if (text == "left") return Support::Left;
  throw std::invalid_argument("supportFromString(): '" + text +
                              "' is not one of \"double\", \"right\", \"left\"");
}

namespace {

[[noreturn]] void fail(const std::string& what) { throw std::invalid_argument("Plan(): " + what); }

/** The cubic on [0, h] with value p0, slope v0 at 0 and p1, v1 at h (local time). */
Polynomial hermite(double p0, double v0, double p1, double v1, double h) {
  const double d = (p1 - p0) / h;
  return Polynomial({p0, v0, (3 * d - 2 * v0 - v1) / h, (v0 + v1 - 2 * d) / (h * h)});
}

PiecewisePolynomial hermiteSpline(const std::vector<PlanWaypoint>& w,
                                  double (*pos)(const PlanWaypoint&, std::size_t),
                                  double (*vel)(const PlanWaypoint&, std::size_t), std::size_t i) {
  std::vector<double> knots;
  std::vector<Polynomial> pieces;
  knots.reserve(w.size());
  pieces.reserve(w.size());
  for (std::size_t k = 0; k < w.size(); ++k) {
    knots.push_back(w[k].t);
    if (k + 1 < w.size())
      pieces.push_back(hermite(pos(w[k], i), vel(w[k], i), pos(w[k + 1], i), vel(w[k + 1], i),
                               w[k + 1].t - w[k].t));
  }
  return PiecewisePolynomial(std::move(knots), std::move(pieces));
}

/** max |f'| over [ta, tb] (the exact extrema of the derivative's pieces). */
double maxAbsSlope(const PiecewisePolynomial& f, double ta, double tb) {
  const Extrema e = f.derivative(1).extrema(ta, tb);
  return std::max(std::abs(e.min), std::abs(e.max));
}

std::string num(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

}  // namespace

Plan::Plan(std::string robot, std::vector<std::string> joint_names,
           std::vector<PlanWaypoint> waypoints, std::vector<SupportInterval> support)
    : robot_(std::move(robot)),
      joint_names_(std::move(joint_names)),
      waypoints_(std::move(waypoints)),
      support_(std::move(support)) {
  const std::size_t n = joint_names_.size();
  std::set<std::string> names;
  for (const std::string& j : joint_names_) {
    if (j.empty()) fail("a joint name is empty");
    if (!names.insert(j).second) fail("joint '" + j + "' is listed twice");
  }
  if (waypoints_.size() < 2)
    fail("a plan needs at least 2 waypoints, got " + std::to_string(waypoints_.size()));
  for (std::size_t k = 0; k < waypoints_.size(); ++k) {
    const PlanWaypoint& w = waypoints_[k];
    auto at = [&] { return "waypoint " + std::to_string(k) + " (t = " + num(w.t) + " s)"; };
    if (!std::isfinite(w.t)) fail("waypoint " + std::to_string(k) + " has a non-finite time");
    if (k > 0 && !(w.t > waypoints_[k - 1].t))
      fail(at() + " is not after waypoint " + std::to_string(k - 1) +
           " (t = " + num(waypoints_[k - 1].t) + " s): times must increase strictly");
    if (static_cast<std::size_t>(w.q.size()) != n || static_cast<std::size_t>(w.qdot.size()) != n)
      fail(at() + " has " + std::to_string(w.q.size()) + " joint positions and " +
           std::to_string(w.qdot.size()) + " velocities; plan has " + std::to_string(n) +
           " joints");
    if (!w.q.allFinite() || !w.qdot.allFinite()) {
      for (std::size_t i = 0; i < n; ++i)
        if (!std::isfinite(w.q[static_cast<Eigen::Index>(i)]) ||
            !std::isfinite(w.qdot[static_cast<Eigen::Index>(i)]))
          fail(at() + ": joint '" + joint_names_[i] + "' is not finite");
    }
    if (!w.p_WB.allFinite() || !w.v_WB.allFinite() || !w.R_WB.coeffs().allFinite())
      fail(at() + ": the base pose or velocity is not finite");
    if (std::abs(w.R_WB.norm() - 1.0) > 1e-9)
      fail(at() + ": the base orientation quaternion has norm " + num(w.R_WB.norm()) + ", not 1");
  }
  if (support_.empty()) fail("no support intervals");
  const double t0 = startTime(), t1 = endTime(), eps = 1e-9;
  for (std::size_t s = 0; s < support_.size(); ++s) {
    const SupportInterval& iv = support_[s];
    if (!std::isfinite(iv.t_begin) || !std::isfinite(iv.t_end) || !(iv.t_end > iv.t_begin))
      fail("support interval " + std::to_string(s) + " [" + num(iv.t_begin) + ", " + num(iv.t_end) +
           "] s is empty or not finite");
    if (s > 0 && std::abs(iv.t_begin - support_[s - 1].t_end) > eps)
      fail("support interval " + std::to_string(s) + " begins at " + num(iv.t_begin) +
           " s but the previous one ends at " + num(support_[s - 1].t_end) + " s");
  }
  if (support_.front().t_begin > t0 + eps || support_.back().t_end < t1 - eps)
    fail("support intervals cover [" + num(support_.front().t_begin) + ", " +
         num(support_.back().t_end) + "] s, not the plan's [" + num(t0) + ", " + num(t1) + "] s");

  for (std::size_t i = 0; i < n; ++i)
    joints_.push_back(hermiteSpline(
        waypoints_,
        [](const PlanWaypoint& w, std::size_t j) { return w.q[static_cast<Eigen::Index>(j)]; },
        [](const PlanWaypoint& w, std::size_t j) { return w.qdot[static_cast<Eigen::Index>(j)]; },
        i));
  for (std::size_t c = 0; c < 3; ++c)
    base_.push_back(hermiteSpline(
        waypoints_,
        [](const PlanWaypoint& w, std::size_t j) { return w.p_WB[static_cast<Eigen::Index>(j)]; },
        [](const PlanWaypoint& w, std::size_t j) { return w.v_WB[static_cast<Eigen::Index>(j)]; },
        c));
  const std::size_t splines = n + 3;
  interval_coefficients_.assign((waypoints_.size() - 1) * splines * 4, 0.0);
  for (std::size_t s = 0; s < splines; ++s) {
    const std::vector<Polynomial>& pieces = s < n ? joints_[s].pieces() : base_[s - n].pieces();
    for (std::size_t k = 0; k < pieces.size(); ++k) {
      const std::vector<double>& c = pieces[k].coefficients();
      if (c.size() > 4) throw std::logic_error("Plan(): a Hermite piece of degree > 3");
      std::copy(c.begin(), c.end(), interval_coefficients_.begin() + (k * splines + s) * 4);
    }
  }
  for (std::size_t k = 0; k + 1 < waypoints_.size(); ++k) {
    const PlanWaypoint &a = waypoints_[k], &b = waypoints_[k + 1];
    const double angle = a.R_WB.angularDistance(b.R_WB);
    angular_speed_.push_back(angle / (b.t - a.t));
    Eigen::Quaterniond d = a.R_WB.conjugate() * b.R_WB;  // body-frame step
    if (d.w() < 0) d.coeffs() = -d.coeffs();
    const Eigen::AngleAxisd aa(d);
    angular_velocity_.push_back(a.R_WB.toRotationMatrix() * (aa.axis() * aa.angle() / (b.t - a.t)));
  }
}

std::size_t Plan::intervalIndex(double t) const {
  const auto it = std::upper_bound(waypoints_.begin(), waypoints_.end(), t,
                                   [](double v, const PlanWaypoint& w) { return v < w.t; });
  const std::size_t k = static_cast<std::size_t>(it - waypoints_.begin());
  return std::min(k == 0 ? 0 : k - 1, waypoints_.size() - 2);
}

std::size_t Plan::supportIndexAt(double t) const {
  for (std::size_t s = support_.size(); s-- > 0;)
    if (t >= support_[s].t_begin) return s;
  return 0;
}

PlanState Plan::state(double t) const {
  PlanState s;
  state(t, s);
  return s;
}

void Plan::state(double t, PlanState& s) const {
  if (!std::isfinite(t)) throw std::invalid_argument("Plan::state(): t is not finite");
  s.t = t;
  const std::size_t n = joint_names_.size();
  s.q.resize(static_cast<Eigen::Index>(n));
  s.qdot.resize(static_cast<Eigen::Index>(n));
  // Every joint spline has the waypoint times as knots: find the interval once.
  const std::size_t k = intervalIndex(t);
  const PlanWaypoint &a = waypoints_[k], &b = waypoints_[k + 1];
  const bool inside = t >= startTime() && t <= endTime();
  // Horner's rule on the padded cubic: the same operations as Polynomial::value() and slope()
  // on the trimmed coefficients (a leading zero contributes 0 * t + 0 = 0 exactly, t - a.t >= 0).
  const double* c = interval_coefficients_.data() + k * (n + 3) * 4;
  const double x = t - a.t;
  auto value = [x](const double* p) { return ((p[3] * x + p[2]) * x + p[1]) * x + p[0]; };
  auto slope = [x](const double* p) { return (p[3] * 3.0 * x + p[2] * 2.0) * x + p[1]; };
  for (std::size_t i = 0; i < n; ++i, c += 4) {
    const auto e = static_cast<Eigen::Index>(i);
    if (inside) {
      s.q[e] = value(c);
      s.qdot[e] = slope(c);
    } else {
      s.q[e] = joints_[i].value(t);  // held at the end value
      s.qdot[e] = 0.0;
    }
  }
  Eigen::Vector3d p;
  for (std::size_t d = 0; d < 3; ++d, c += 4) {
    const auto e = static_cast<Eigen::Index>(d);
    if (inside) {  // the base splines have the waypoint times as knots too
      p[e] = value(c);
      s.v_WB[e] = slope(c);
    } else {
      p[e] = base_[d].value(t);
      s.v_WB[e] = 0.0;
    }
  }
  const double u = std::clamp((t - a.t) / (b.t - a.t), 0.0, 1.0);
  const Eigen::Quaterniond R = a.R_WB.slerp(u, b.R_WB).normalized();
  s.X_WB = Eigen::Isometry3d::Identity();
  s.X_WB.linear() = R.toRotationMatrix();
  s.X_WB.translation() = p;
  if (inside)
    s.w_WB = angular_velocity_[k];
  else
    s.w_WB.setZero();
  const SupportInterval& iv = support_[supportIndexAt(t)];
  s.support = iv.support;
  s.phase = iv.phase;
}

double Plan::maxJointSpeed(std::size_t i, double ta, double tb) const {
  return maxAbsSlope(joints_.at(i), ta, tb);
}

double Plan::maxBaseSpeed(double ta, double tb) const {
  double sq = 0;
  for (const PiecewisePolynomial& c : base_) sq += std::pow(maxAbsSlope(c, ta, tb), 2);
  return std::sqrt(sq);
}

double Plan::maxBaseAngularSpeed(double ta, double tb) const {
  double m = 0;
  const std::size_t k0 = intervalIndex(std::max(ta, startTime()));
  const std::size_t k1 = intervalIndex(std::min(tb, endTime()));
  for (std::size_t k = k0; k <= k1; ++k) m = std::max(m, angular_speed_[k]);
  return m;
}

}  // namespace clearstep
