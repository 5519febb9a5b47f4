// The planner's leg IK on its hot path: the closed form of geometry/src/leg_ik.cpp
// (solveLegAnalytic(): same equations, same branch rules) with the zero-posture geometry cached
// per leg and no message text unless a query fails. The planner calls it about two thousand
// times per attempt; solveLegAnalytic() re-derives the chain geometry and formats the rejected
// branch's limit message on every call (about 20 us per call on the bundled HRP-2). Tests
// compare both on random targets (tests/planner/step_over_planner_ik_test.cpp). Chains without
// the HRP-2 structure use solveLeg() itself.
#include "step_over_planner_internal.h"

#include <algorithm>
#include <cmath>

namespace clearstep::detail {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kCosineSlack = 1e-12;  // as leg_ik.cpp: rounding at full stretch, not a clamp

const Joint& jointAt(const RobotModel& model, int j) {
  return model.joints()[static_cast<std::size_t>(j)];
}

Eigen::Matrix3d Rx(double t) { return Eigen::AngleAxisd(t, Eigen::Vector3d::UnitX()).matrix(); }
Eigen::Matrix3d Ry(double t) { return Eigen::AngleAxisd(t, Eigen::Vector3d::UnitY()).matrix(); }

}  // namespace

void prepareFastIk(const RobotModel& model, LegData& leg) {
  FastLegGeometry& g = leg.fast;
  g.ok = false;
  if (!leg.chain.analytic) return;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  std::vector<Eigen::Vector3d> axes, points;
  for (int ji : leg.path) {
    const Joint& j = jointAt(model, ji);
    X = X * j.X_PJ;
    if (j.type == JointType::Fixed) continue;
    axes.push_back(X.linear() * j.axis_J);
    points.push_back(X.translation());
  }
  if (axes.size() != 6) return;
  const int dirs[6] = {2, 0, 1, 1, 1, 0};
  for (std::size_t i = 0; i < 6; ++i)
    g.s[i] = axes[i].dot(Eigen::Vector3d::Unit(dirs[i])) > 0 ? 1.0 : -1.0;
  g.H = Eigen::Vector3d(points[0].x(), points[0].y(), points[1].z());
  const Eigen::Vector3d A(points[4].x(), points[5].y(), points[4].z());
  g.u = points[3] - g.H;
  g.v = A - points[3];
  g.d = g.u.y() + g.v.y();
  const Eigen::Vector2d u2(g.u.x(), g.u.z()), v2(g.v.x(), g.v.z());
  g.lu = u2.norm();
  g.lv = v2.norm();
  g.alpha_u = std::atan2(u2.y(), u2.x());
  g.alpha_v = std::atan2(v2.y(), v2.x());
  g.R_BF0 = X.linear();
  g.c_F = g.R_BF0.transpose() * (X.translation() - A);
  for (std::size_t k = 0; k < 6; ++k) {
    const Joint& j = jointAt(model, leg.chain.joints[k]);
    g.revolute_limited[k] = j.type == JointType::Revolute && j.limits.has_position_limits;
  }
  g.ok = true;
}

bool fastLegIk(const LegData& leg, const Eigen::Isometry3d& X_BF, std::array<double, 6>& q) {
  const FastLegGeometry& g = leg.fast;
  const Eigen::Matrix3d R = X_BF.linear();
  const Eigen::Matrix3d Ra = R * g.R_BF0.transpose();
  const Eigen::Vector3d p_A = X_BF.translation() - R * g.c_F;
  const Eigen::Vector3d r = Ra.transpose() * (g.H - p_A);
  const double rho = std::hypot(r.y(), r.z());
  if (rho < std::abs(g.d)) return false;
  const double phi = std::atan2(r.z(), r.y());
  const double roll_angle = std::acos(std::clamp(-g.d / rho, -1.0, 1.0));
  const double w_x = -r.x();
  const double w_z_abs = std::sqrt(std::max(0.0, rho * rho - g.d * g.d));
  const Eigen::Vector2d u2(g.u.x(), g.u.z()), v2(g.v.x(), g.v.z());
  const double lu = g.lu, lv = g.lv;
  const double L = std::hypot(w_x, w_z_abs);
  const double C = (L * L - lu * lu - lv * lv) / (2 * lu * lv);
  if (C > 1 + kCosineSlack || C < -1 - kCosineSlack) return false;
  const double q4_straight = g.s[3] * (g.alpha_v - g.alpha_u);
  const double q4 = q4_straight + std::acos(std::clamp(C, -1.0, 1.0));
  const double t4 = g.s[3] * q4;
  const Eigen::Vector2d m = Eigen::Rotation2Dd(t4) * u2 + v2;
  double best_excess = 0;
  for (int branch = 0; branch < 2; ++branch) {
    const double t6 = (branch == 0 ? roll_angle : -roll_angle) - phi;
    const double w_z = branch == 0 ? -w_z_abs : w_z_abs;
    const double t5 = std::atan2(m.x() * w_z - m.y() * w_x, m.x() * w_x + m.y() * w_z);
    const Eigen::Matrix3d M = Ra * Rx(-t6) * Ry(-(t4 + t5));
    const double t1 = std::atan2(-M(0, 1), M(1, 1));
    const double t2 = std::atan2(M(2, 1), std::hypot(M(0, 1), M(1, 1)));
    const double t3 = std::atan2(-M(2, 0), M(2, 2));
    const double theta[6] = {t1, t2, t3, t4, t5, t6};
    std::array<double, 6> c{};
    double excess = 0;
    for (std::size_t k = 0; k < 6; ++k) {
      double v = wrapAngle(g.s[k] * theta[k]);
      if (g.revolute_limited[k]) {
        auto over = [&](double x) { return std::max({0.0, leg.lower[k] - x, x - leg.upper[k]}); };
        for (double alt : {v - 2 * kPi, v + 2 * kPi})
          if (over(alt) < over(v)) v = alt;
        excess += over(v);
      }
      c[k] = v;
    }
    if (branch == 0 || excess < best_excess) {
      q = c;
      best_excess = excess;
    }
  }
  return true;
}

}  // namespace clearstep::detail
