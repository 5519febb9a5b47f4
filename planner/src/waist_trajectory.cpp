#include <clearstep/planner/waist_trajectory.h>

#include "format_number.h"
#include "rest_to_rest.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace clearstep {
namespace {

using detail::num;

void checkPoint(const char* fn, const char* name, const Eigen::Vector3d& p) {
  if (!p.allFinite()) {
    throw std::invalid_argument(std::string(fn) + "(): " + name + " (" + num(p.x()) + ", " +
                                num(p.y()) + ", " + num(p.z()) + ") m is not finite");
  }
}

}  // namespace

std::array<Eigen::Vector3d, 4> equalRatioWaistPoints(
    const Eigen::Vector3d& p1, const Eigen::Vector3d& p4,
    const std::array<Eigen::Vector2d, 4>& foot_xz) {
  checkPoint("equalRatioWaistPoints", "p1", p1);
  checkPoint("equalRatioWaistPoints", "p4", p4);
  std::array<double, 3> length{};
  for (std::size_t i = 0; i < 3; ++i) {
    if (!foot_xz[i].allFinite() || !foot_xz[i + 1].allFinite()) {
      throw std::invalid_argument("equalRatioWaistPoints(): foot point f" +
                                  std::to_string(foot_xz[i].allFinite() ? i + 2 : i + 1) +
                                  " is not finite");
    }
    length[i] = (foot_xz[i + 1] - foot_xz[i]).norm();
    if (!(length[i] > 0)) {
      throw std::invalid_argument("equalRatioWaistPoints(): foot points f" + std::to_string(i + 1) +
                                  " and f" + std::to_string(i + 2) + " coincide at (" +
                                  num(foot_xz[i].x()) + ", " + num(foot_xz[i].y()) + ") m");
    }
  }
  const double total = length[0] + length[1] + length[2];
  const Eigen::Vector3d d = p4 - p1;
  return {p1, p1 + (length[0] / total) * d, p1 + ((length[0] + length[1]) / total) * d, p4};
}

WaistTrajectory makeEqualRatioWaistTrajectory(const Eigen::Vector3d& p1, const Eigen::Vector3d& p4,
                                              const FootTrajectory& foot) {
  return makeEqualRatioWaistTrajectory(p1, p4, foot, {0.0, 0.0, 0.0, 0.0});
}

WaistTrajectory makeEqualRatioWaistTrajectory(const Eigen::Vector3d& p1, const Eigen::Vector3d& p4,
                                              const FootTrajectory& foot,
                                              const std::array<double, 4>& z_lift) {
  std::array<Eigen::Vector3d, 4> p =
      equalRatioWaistPoints(p1, p4, controlPolylineXZ(foot.control_points));
  for (std::size_t i = 0; i < 4; ++i) {
    if (!std::isfinite(z_lift[i]))
      throw std::invalid_argument("makeEqualRatioWaistTrajectory(): z_lift[" + std::to_string(i) +
                                  "] = " + num(z_lift[i]) + " m is not finite");
    p[i].z() += z_lift[i];
  }
  WaistTrajectory traj;
  traj.control_points.assign(p.begin(), p.end());
  traj.knots.assign(foot.knots.begin(), foot.knots.end());
  std::array<double, 4> c{};
  for (std::size_t i = 0; i < 4; ++i) c[i] = p[i].x();
  traj.x = fitQuarticCubicQuartic(c, foot.knots);
  for (std::size_t i = 0; i < 4; ++i) c[i] = p[i].y();
  traj.y = fitQuarticCubicQuartic(c, foot.knots);
  for (std::size_t i = 0; i < 4; ++i) c[i] = p[i].z();
  traj.z = fitQuarticCubicQuartic(c, foot.knots);
  return traj;
}

PiecewisePolynomial fitTwoQuartics(const std::array<double, 3>& values,
                                   const std::array<double, 3>& knots) {
  return detail::fitRestToRest("fitTwoQuartics", std::vector<double>(values.begin(), values.end()),
                               std::vector<double>(knots.begin(), knots.end()), {4, 4});
}

WaistTrajectory makeP0WaistTrajectory(const Eigen::Vector3d& p_start, const Eigen::Vector3d& p0,
                                      const Eigen::Vector3d& p_end, double t_start, double duration,
                                      const P0WaistOptions& options) {
  const char* fn = "makeP0WaistTrajectory";
  checkPoint(fn, "p_start", p_start);
  checkPoint(fn, "p0", p0);
  checkPoint(fn, "p_end", p_end);
  if (!std::isfinite(t_start) || !std::isfinite(duration) || !(duration > 0)) {
    throw std::invalid_argument("makeP0WaistTrajectory(): t_start " + num(t_start) +
                                " s, duration " + num(duration) +
                                " s; need finite values and duration > 0");
  }
  const double f = options.p0_time_fraction;
  if (!(f > 0 && f < 1)) {
    throw std::invalid_argument("makeP0WaistTrajectory(): p0_time_fraction " + num(f) +
                                " must be in (0, 1)");
  }
  const std::array<double, 3> knots{t_start, t_start + f * duration, t_start + duration};
  WaistTrajectory traj;
  traj.control_points = {p_start, p0, p_end};
  traj.knots.assign(knots.begin(), knots.end());
  traj.x = fitTwoQuartics({p_start.x(), p0.x(), p_end.x()}, knots);
  traj.y = fitTwoQuartics({p_start.y(), p0.y(), p_end.y()}, knots);
  traj.z = fitTwoQuartics({p_start.z(), p0.z(), p_end.z()}, knots);
  return traj;
}

std::optional<PiecewisePolynomial> liftFollowingAnkle(const PiecewisePolynomial& ankle_z,
                                                      double waist_z0, double lift, double t_end) {
  const double t0 = ankle_z.knots().front();
  if (!std::isfinite(waist_z0) || !std::isfinite(lift) || !(lift > 0) || !std::isfinite(t_end) ||
      !(t_end > t0))
    throw std::invalid_argument("liftFollowingAnkle(): waist_z0 " + num(waist_z0) + " m, lift " +
                                num(lift) + " m, t_end " + num(t_end) + " s (first knot " +
                                num(t0) + " s); need finite values, lift > 0, t_end > t0");
  const Polynomial& first = ankle_z.pieces().front();  // local time tau = t - t0
  const double z_a0 = first.value(0.0);
  const double first_end = ankle_z.knots()[1] - t0;
  auto rise = [&](double tau) { return ankle_z.value(t0 + tau) - z_a0; };
  const double half = 0.5 * lift;
  if (!(first.value(first_end) - z_a0 > half)) return std::nullopt;
  // The first time the ankle has risen lift / 2 (the rise starts at rest and first increases;
  // bisection on the first piece finds a crossing, and the blend below is checked anyway).
  double lo = 0.0, hi = first_end;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (first.value(mid) - z_a0 < half ? lo : hi) = mid;
  }
  const double tc = hi;
  const double p0 = first.value(tc) - z_a0, v0 = first.derivativeValue(tc, 1),
               a0 = first.derivativeValue(tc, 2);
  if (!(v0 > 0)) return std::nullopt;
  std::vector<double> follow = first.coefficients();
  follow[0] += waist_z0 - z_a0;
  const double h = lift - p0;
  double D = 2.0 * h / v0;
  for (int attempt = 0; attempt < 50; ++attempt, D *= 1.1) {
    if (!(tc + D < t_end - t0)) return std::nullopt;
    // The quintic p(u), u in [0, D]: p, p', p'' = p0, v0, a0 at 0 and lift, 0, 0 at D.
    const double D2 = D * D, D3 = D2 * D;
    const double c3 = (20 * h - 12 * v0 * D - 3 * a0 * D2) / (2 * D3);
    const double c4 = (-30 * h + 16 * v0 * D + 3 * a0 * D2) / (2 * D3 * D);
    const double c5 = (12 * h - 6 * v0 * D - a0 * D2) / (2 * D3 * D2);
    const Polynomial blend({waist_z0 + p0, v0, 0.5 * a0, c3, c4, c5});
    bool fits = true;
    for (int k = 0; k <= 100 && fits; ++k) {
      const double u = D * k / 100.0, L = blend.value(u) - waist_z0;
      fits =
          blend.derivativeValue(u, 1) >= -1e-12 && L <= lift + 1e-12 && L <= rise(tc + u) + 1e-12;
    }
    if (!fits) continue;
    return PiecewisePolynomial({t0, t0 + tc, t0 + tc + D, t_end},
                               {Polynomial(follow), blend, Polynomial({waist_z0 + lift})});
  }
  return std::nullopt;
}

Eigen::Vector3d raisedMidpoint(const Eigen::Vector3d& p4, const Eigen::Vector3d& p1_prime,
                               double raise) {
  checkPoint("raisedMidpoint", "p4", p4);
  checkPoint("raisedMidpoint", "p1_prime", p1_prime);
  if (!std::isfinite(raise)) {
    throw std::invalid_argument("raisedMidpoint(): raise " + num(raise) + " m is not finite");
  }
  Eigen::Vector3d m = 0.5 * (p4 + p1_prime);
  m.z() += raise;
  return m;
}

}  // namespace clearstep
