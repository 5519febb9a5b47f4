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

  // Cubic Hermite pieces on [0, h] (local time): value p0, slope v0 at 0 and p1, v1 at h.
  const std::size_t splines = n + 3;
  interval_coefficients_.resize((waypoints_.size() - 1) * splines * 4);
  for (std::size_t k = 0; k + 1 < waypoints_.size(); ++k) {
    const PlanWaypoint &a = waypoints_[k], &b = waypoints_[k + 1];
    const double h = b.t - a.t;
    double* c = interval_coefficients_.data() + k * splines * 4;
    auto hermite = [h, &c](double p0, double v0, double p1, double v1) {
      const double d = (p1 - p0) / h;
      c[0] = p0;
      c[1] = v0;
      c[2] = (3 * d - 2 * v0 - v1) / h;
      c[3] = (v0 + v1 - 2 * d) / (h * h);
      c += 4;
    };
    for (Eigen::Index i = 0; i < static_cast<Eigen::Index>(n); ++i)
      hermite(a.q[i], a.qdot[i], b.q[i], b.qdot[i]);
    for (Eigen::Index d = 0; d < 3; ++d) hermite(a.p_WB[d], a.v_WB[d], b.p_WB[d], b.v_WB[d]);
    if (!std::all_of(c - splines * 4, c, [](double v) { return std::isfinite(v); }))
      fail("the interpolation between waypoints " + std::to_string(k) + " and " +
           std::to_string(k + 1) + " (t = " + num(a.t) + " and " + num(b.t) +
           " s) is not finite: the waypoints are too close in time for their values");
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

const Plan::Splines& Plan::splines() const {
  if (!splines_) throw std::logic_error("Plan: used after it was moved from");
  std::call_once(splines_->built, [this] {
    const std::size_t n = joint_names_.size(), count = n + 3, intervals = waypoints_.size() - 1;
    std::vector<double> knots(waypoints_.size());
    for (std::size_t k = 0; k < knots.size(); ++k) knots[k] = waypoints_[k].t;
    for (std::size_t s = 0; s < count; ++s) {
      std::vector<Polynomial> pieces;
      pieces.reserve(intervals);
      for (std::size_t k = 0; k < intervals; ++k) {
        const double* c = interval_coefficients_.data() + (k * count + s) * 4;
        pieces.emplace_back(std::vector<double>(c, c + 4));  // trims the zero leading terms
      }
      (s < n ? splines_->joints : splines_->base).emplace_back(knots, std::move(pieces));
    }
  });
  return *splines_;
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
  // on the trimmed coefficients (a leading zero contributes 0 * t + 0 = 0 exactly, x >= 0).
  // Outside the plan the value is held as PiecewisePolynomial::value() holds it: the first
  // piece's value at 0 or the last piece's at its end (k is then the first or last interval).
  const double* c = interval_coefficients_.data() + k * (n + 3) * 4;
  const double x = inside ? t - a.t : t < startTime() ? 0.0 : b.t - a.t;
  auto value = [x](const double* p) { return ((p[3] * x + p[2]) * x + p[1]) * x + p[0]; };
  auto slope = [x, inside](const double* p) {
    return inside ? (p[3] * 3.0 * x + p[2] * 2.0) * x + p[1] : 0.0;
  };
  for (std::size_t i = 0; i < n; ++i, c += 4) {
    const auto e = static_cast<Eigen::Index>(i);
    s.q[e] = value(c);
    s.qdot[e] = slope(c);
  }
  Eigen::Vector3d p;  // the base splines have the waypoint times as knots too
  for (std::size_t d = 0; d < 3; ++d, c += 4) {
    const auto e = static_cast<Eigen::Index>(d);
    p[e] = value(c);
    s.v_WB[e] = slope(c);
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
  return maxAbsSlope(joint(i), ta, tb);
}

double Plan::maxBaseSpeed(double ta, double tb) const {
  double sq = 0;
  for (const PiecewisePolynomial& c : splines().base) sq += std::pow(maxAbsSlope(c, ta, tb), 2);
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
