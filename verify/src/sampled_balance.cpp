// Balance at the samples: CoM ground projection and multibody ZMP against the support polygon.
#include "sampled_checks.h"

#include <clearstep/geometry/kinematics.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace clearstep::detail {

namespace {

std::string num(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

double segmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                       const Eigen::Vector2d& b) {
  const Eigen::Vector2d e = b - a;
  const double len2 = e.squaredNorm();
  const double u = len2 > 0 ? std::clamp((p - a).dot(e) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + u * e)).norm();
}

/** Link poses at t and angular velocities in W (from the plan's base and joint velocities,
 *  accumulated down the tree: ω_C = ω_P + R_WC a_J q̇ for revolute and continuous joints). */
void posesAndSpins(PoseEvaluator& pe, const RobotModel& model, double t,
                   std::vector<Eigen::Isometry3d>& X_WL, std::vector<Eigen::Vector3d>& w_WL) {
  pe.at(t, true, X_WL);
  const PlanState& s = pe.state();
  const Eigen::VectorXd& qdot = pe.qdot();
  w_WL.assign(model.links().size(), Eigen::Vector3d::Zero());
  w_WL[static_cast<std::size_t>(model.rootLink())] = s.w_WB;
  for (const Joint& j : model.joints()) {
    const std::size_t c = static_cast<std::size_t>(j.child_link);
    w_WL[c] = w_WL[static_cast<std::size_t>(j.parent_link)];
    if (j.type == JointType::Revolute || j.type == JointType::Continuous)
      w_WL[c] += X_WL[c].linear() * j.axis_J * qdot[j.q_index];
  }
}

/** Each link's angular momentum about its own CoM, in W: R I R^T ω, kg m^2/s. */
void angularMomenta(const RobotModel& model, const std::vector<Eigen::Isometry3d>& X_WL,
                    const std::vector<Eigen::Vector3d>& w_WL, std::vector<Eigen::Vector3d>& L) {
  // In plain scalars on the pose's storage (Eigen's products on the 4x4's rotation block are
  // out-of-line calls at -O2): u = R^T w, v = I u, L = R v, each a left-to-right sum.
  L.resize(model.links().size());
  for (std::size_t l = 0; l < L.size(); ++l) {
    const double* R = X_WL[l].data();  // column-major 4x4: R(r, c) at [4 c + r]
    const Eigen::Matrix3d& I = model.links()[l].inertial.I_Cm_L;
    const Eigen::Vector3d& w = w_WL[l];
    double u[3], v[3];
    for (int c = 0; c < 3; ++c) u[c] = R[4 * c] * w[0] + R[4 * c + 1] * w[1] + R[4 * c + 2] * w[2];
    for (int r = 0; r < 3; ++r) v[r] = I(r, 0) * u[0] + I(r, 1) * u[1] + I(r, 2) * u[2];
    for (int r = 0; r < 3; ++r) L[l][r] = R[r] * v[0] + R[4 + r] * v[1] + R[8 + r] * v[2];
  }
}

void linkComs(const RobotModel& model, const std::vector<Eigen::Isometry3d>& X_WL,
              std::vector<Eigen::Vector3d>& p) {
  p.resize(model.links().size());
  for (std::size_t l = 0; l < p.size(); ++l)
    p[l] = transformPoint(X_WL[l], model.links()[l].inertial.p_LCm);
}

/** What the ZMP needs of the robot at one instant: link poses, CoMs and angular momenta. */
struct Instant {
  std::vector<Eigen::Isometry3d> X_WL;
  std::vector<Eigen::Vector3d> w_WL, p_com, L;
};

void evaluate(PoseEvaluator& pe, const RobotModel& model, double t, Instant& out) {
  posesAndSpins(pe, model, t, out.X_WL, out.w_WL);
  linkComs(model, out.X_WL, out.p_com);
  angularMomenta(model, out.X_WL, out.w_WL, out.L);
}

/** The multibody ZMP and CoM from link CoMs at t (p_t) and at tc - h_minus, tc, tc + h_plus,
 *  and angular momenta at tc - h_minus and tc + h_plus (three-point differences, exact for
 *  quadratics; the central differences when h_minus = h_plus). */
BalanceState zmpFromStencil(const RobotModel& model, const std::vector<Eigen::Vector3d>& p_t,
                            const Instant& before, const Instant& c, const Instant& after,
                            double h_minus, double h_plus);

BalanceState balanceImpl(const Plan& plan, const RobotModel& model, PoseEvaluator& pe, double t,
                         double h, std::vector<Eigen::Isometry3d>& X_WL) {
  if (!std::isfinite(h) || !(h > 0))
    throw std::invalid_argument("balanceAt(): difference step h = " + num(h) +
                                " s must be finite and > 0");
  if (!std::isfinite(t)) throw std::invalid_argument("balanceAt(): t is not finite");
  const double t0 = plan.startTime(), t1 = plan.endTime();
  h = std::min(h, 0.5 * (t1 - t0));
  const double tc = std::clamp(t, t0 + h, t1 - h);  // stencil centre, inside the plan

  Instant at_t, m, c, p;
  evaluate(pe, model, t, at_t);
  evaluate(pe, model, tc - h, m);
  evaluate(pe, model, tc + h, p);
  if (tc != t) evaluate(pe, model, tc, c);
  X_WL = at_t.X_WL;
  return zmpFromStencil(model, at_t.p_com, m, tc == t ? at_t : c, p, h, h);
}

BalanceState zmpFromStencil(const RobotModel& model, const std::vector<Eigen::Vector3d>& p_t,
                            const Instant& before, const Instant& c, const Instant& after,
                            double h_minus, double h_plus) {
  // Multibody ZMP (Kajita, Hirukawa, Harada, Yokoi, "Introduction to Humanoid Robotics",
  // Springer 2014, ch. 3, the ZMP of a multibody system; also Vukobratović and Borovac 2004):
  //   p_x = (Σ m_i (z̈_i + g) x_i − Σ m_i z_i ẍ_i − Σ L̇_iy) / Σ m_i (z̈_i + g)
  //   p_y = (Σ m_i (z̈_i + g) y_i − Σ m_i z_i ÿ_i + Σ L̇_ix) / Σ m_i (z̈_i + g)
  // with (x_i, y_i, z_i) link i's CoM in W, L_i its angular momentum about that CoM, the floor
  // at z = 0. Derivation: the ground reaction acting at p has no horizontal moment about p, so
  // Σ (r_i − p) × m_i (a_i − g_W) + Σ L̇_i has zero x and y components, g_W = (0, 0, −g).
  // a_i = w_plus (after_i - c_i) - w_minus (c_i - before_i): the weights once, no division per
  // link; the L̇_i enter only summed, so Σ L̇_i = (Σ L_i(after) - Σ L_i(before)) / (h- + h+).
  const double span = h_minus + h_plus;
  const double w_plus = 2.0 / (h_plus * span), w_minus = 2.0 / (h_minus * span);
  BalanceState b;
  double sx = 0, sy = 0, mass = 0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero(), L_after = com, L_before = com;
  for (std::size_t l = 0; l < model.links().size(); ++l) {
    const double m = model.links()[l].inertial.mass;
    const Eigen::Vector3d a =
        w_plus * (after.p_com[l] - c.p_com[l]) - w_minus * (c.p_com[l] - before.p_com[l]);
    const Eigen::Vector3d& r = p_t[l];
    const double fz = m * (a.z() + kGravity);
    b.vertical_force += fz;
    sx += fz * r.x() - m * r.z() * a.x();
    sy += fz * r.y() - m * r.z() * a.y();
    L_after += after.L[l];
    L_before += before.L[l];
    mass += m;
    com += m * r;
  }
  const Eigen::Vector3d dL = (L_after - L_before) / span;
  sx -= dL.y();
  sy += dL.x();
  if (!(mass > 0))
    throw std::invalid_argument("balanceAt(): model '" + model.name() + "' has zero total mass");
  b.p_WCm = com / mass;
  if (b.vertical_force > 0) {
    b.zmp_xy = Eigen::Vector2d(sx, sy) / b.vertical_force;
  } else {
    b.zmp_xy.setConstant(std::numeric_limits<double>::quiet_NaN());
  }
  return b;
}

void appendBalanceViolations(const std::vector<BalanceSample>& samples,
                             const std::vector<Support>& support, bool zmp, double required,
                             VerificationReport& report) {
  std::vector<double> t(samples.size()), excess(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) {
    t[i] = samples[i].t;
    excess[i] = required - (zmp ? samples[i].zmp_margin : samples[i].com_margin);
  }
  const std::string what = zmp ? "ZMP" : "CoM";
  for (const Stretch& s : violatingStretches(t, excess)) {
    const BalanceSample& w = samples[s.worst];
    const Eigen::Vector2d p = zmp ? w.zmp_xy : w.com_xy;
    const double margin = zmp ? w.zmp_margin : w.com_margin;
    Violation v;
    v.kind = CheckKind::Balance;
    v.t = w.t;
    v.a = what;
    v.b = "support polygon";
    v.amount = excess[s.worst];
    v.p_WA = Eigen::Vector3d(p.x(), p.y(), 0.0);
    v.detail = (zmp ? std::string("ZMP (") : std::string("CoM ground projection (")) + num(p.x()) +
               ", " + num(p.y()) + ") m at t = " + num(w.t) + " s has margin " + num(margin) +
               " m in the " + toString(support[s.worst]) + " support polygon (required " +
               num(required) + " m); from t = " + num(samples[s.first].t) + " to " +
               num(samples[s.last].t) + " s";
    report.violations.push_back(std::move(v));
  }
}

}  // namespace

std::vector<Eigen::Vector2d> soleCorners(const RobotModel& model, const RobotProfile& profile,
                                         const std::vector<Eigen::Isometry3d>& X_WL,
                                         Support support) {
  std::vector<Eigen::Vector2d> out;
  soleCorners(model, profile, X_WL, support, out);
  return out;
}

void soleCorners(const RobotModel& model, const RobotProfile& profile,
                 const std::vector<Eigen::Isometry3d>& X_WL, Support support,
                 std::vector<Eigen::Vector2d>& out) {
  soleCorners(
      profile,
      {model.linkIndex(profile.right_leg.foot_link), model.linkIndex(profile.left_leg.foot_link)},
      X_WL, support, out);
}

void soleCorners(const RobotProfile& profile, const std::array<int, 2>& foot_links,
                 const std::vector<Eigen::Isometry3d>& X_WL, Support support,
                 std::vector<Eigen::Vector2d>& out) {
  out.clear();
  auto add = [&](const LegProfile& leg, int foot_link) {
    const Eigen::Isometry3d X_WS =
        composePoses(X_WL.at(static_cast<std::size_t>(foot_link)), leg.X_FS);
    const double w = 0.5 * profile.sole_width;
    for (const Eigen::Vector3d& c :
         {Eigen::Vector3d(profile.toe_length, w, 0), Eigen::Vector3d(profile.toe_length, -w, 0),
          Eigen::Vector3d(-profile.heel_length, -w, 0),
          Eigen::Vector3d(-profile.heel_length, w, 0)}) {
      const Eigen::Vector3d p = X_WS * c;
      out.emplace_back(p.x(), p.y());
    }
  };
  if (support != Support::Left) add(profile.right_leg, foot_links[0]);
  if (support != Support::Right) add(profile.left_leg, foot_links[1]);
}

std::vector<Eigen::Vector2d> convexHull2d(std::vector<Eigen::Vector2d> points) {
  std::vector<Eigen::Vector2d> hull;
  convexHull2d(points, hull);
  return hull;
}

void convexHull2d(std::vector<Eigen::Vector2d>& points, std::vector<Eigen::Vector2d>& hull) {
  std::sort(points.begin(), points.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  points.erase(std::unique(points.begin(), points.end()), points.end());
  if (points.size() < 3) {
    hull.assign(points.begin(), points.end());
    return;
  }
  hull.resize(2 * points.size());  // every entry read below is written first
  std::size_t k = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {  // lower chain
    while (k >= 2 && cross2(hull[k - 1] - hull[k - 2], points[i] - hull[k - 2]) <= 0) --k;
    hull[k++] = points[i];
  }
  for (std::size_t i = points.size() - 1, lower = k + 1; i-- > 0;) {  // upper chain
    while (k >= lower && cross2(hull[k - 1] - hull[k - 2], points[i] - hull[k - 2]) <= 0) --k;
    hull[k++] = points[i];
  }
  hull.resize(k - 1);  // the last point repeats the first
}

double polygonMargin(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& polygon) {
  const std::size_t n = polygon.size();
  if (n == 0) throw std::invalid_argument("polygonMargin(): the polygon has 0 vertices");
  if (n == 1) return -(p - polygon[0]).norm();
  if (n == 2) return -segmentDistance(p, polygon[0], polygon[1]);
  bool inside = true;
  double line = std::numeric_limits<double>::infinity();
  double outside = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[(i + 1) % n];
    const double d = cross2(b - a, p - a) / (b - a).norm();  // > 0: left of a->b (inside)
    if (d < 0) inside = false;
    line = std::min(line, d);
    outside = std::min(outside, segmentDistance(p, a, b));
  }
  return inside ? line : -outside;
}

BalanceState balanceAt(const Plan& plan, const RobotModel& model, const PlanModelMap& map, double t,
                       double h) {
  std::vector<Eigen::Isometry3d> X_WL;
  PoseEvaluator pe(plan, model, map);
  return balanceImpl(plan, model, pe, t, h, X_WL);
}

void checkBalance(const Plan& plan, const RobotModel& model, const RobotProfile& profile,
                  const PlanModelMap& map, const VerifyOptions& options,
                  VerificationReport& report) {
  checkBalance(plan, model, profile, map, options, report, {});
}

void checkBalance(const Plan& plan, const RobotModel& model, const RobotProfile& profile,
                  const PlanModelMap& map, const VerifyOptions& options, VerificationReport& report,
                  const std::vector<SampleConsumer*>& consumers) {
  const std::vector<double> samples = sampleTimes(plan, options.sample_period_s);
  const double h = std::min(1e-3, options.sample_period_s);
  report.samples = samples.size();
  std::vector<BalanceSample> out;
  std::vector<Support> support;
  out.reserve(samples.size());
  support.reserve(samples.size());
  std::vector<Eigen::Isometry3d> X_WL;  // the poses at a sample balanceImpl() evaluates
  std::vector<Eigen::Vector2d> corners, hull;
  // When a sample's neighbours lie h before and after it (to 1e-9 h: the sample times are
  // t0 + k * period, rounded), their instants are its stencil, with the three-point formulas
  // for the spacings as they are: each instant is evaluated once, not three times. The others
  // (the first and last samples, a shorter last period) are evaluated as balanceAt() does.
  const double t0 = plan.startTime(), t1 = plan.endTime();
  const double h_used = std::min(h, 0.5 * (t1 - t0));
  auto spaced = [h_used](double a, double b) {
    return std::abs((b - a) - h_used) <= 1e-9 * h_used;
  };
  const std::array<int, 2> feet{model.linkIndex(profile.right_leg.foot_link),
                                model.linkIndex(profile.left_leg.foot_link)};
  PoseEvaluator pe(plan, model, map);
  Instant prev, cur, next;
  bool rolling = false;  // the previous sample used its stencil: prev, cur, next are at t_k-1..k+1
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const double t = samples[k];
    const bool stencil =
        k > 0 && k + 1 < samples.size() && spaced(samples[k - 1], t) && spaced(t, samples[k + 1]);
    BalanceState b;
    const std::vector<Eigen::Isometry3d>* X_WL_t = &X_WL;  // the link poses at t
    if (stencil) {
      if (rolling) {  // the previous sample's centre and right instants are this one's left, centre
        std::swap(prev, cur);
        std::swap(cur, next);
      } else {
        evaluate(pe, model, samples[k - 1], prev);
        evaluate(pe, model, t, cur);
      }
      evaluate(pe, model, samples[k + 1], next);
      rolling = true;
      b = zmpFromStencil(model, cur.p_com, prev, cur, next, t - samples[k - 1], samples[k + 1] - t);
      X_WL_t = &cur.X_WL;
    } else {
      b = balanceImpl(plan, model, pe, t, h, X_WL);
      rolling = false;
    }
    for (SampleConsumer* c : consumers) c->sample(t, *X_WL_t);
    const Support sup = plan.support()[plan.supportIndexAt(t)].support;
    soleCorners(profile, feet, *X_WL_t, sup, corners);
    convexHull2d(corners, hull);
    BalanceSample s;
    s.t = t;
    s.com_xy = b.p_WCm.head<2>();
    s.zmp_xy = b.zmp_xy;
    s.com_margin = polygonMargin(s.com_xy, hull);
    s.zmp_margin = b.vertical_force > 0 ? polygonMargin(s.zmp_xy, hull)
                                        : -std::numeric_limits<double>::infinity();
    out.push_back(s);
    support.push_back(sup);
  }
  double min_com = std::numeric_limits<double>::infinity(), min_zmp = min_com;
  for (const BalanceSample& s : out) {
    min_com = std::min(min_com, s.com_margin);
    min_zmp = std::min(min_zmp, s.zmp_margin);
  }
  report.min_com_margin = min_com;
  report.min_zmp_margin = min_zmp;
  appendBalanceViolations(out, support, false, options.balance_margin_m, report);
  if (options.check_zmp)
    appendBalanceViolations(out, support, true, options.balance_margin_m, report);
  report.balance.insert(report.balance.end(), out.begin(), out.end());
  report.sampled.push_back(
      "balance: CoM ground projection" +
      std::string(options.check_zmp ? " and multibody ZMP" : " (ZMP computed, not checked)") +
      " at " + std::to_string(samples.size()) + " samples inside the support polygon with margin " +
      num(options.balance_margin_m) +
      " m (accelerations by central differences of FK, h = " + num(h) + " s)");
}

}  // namespace clearstep::detail
