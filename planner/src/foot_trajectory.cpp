#include <clearstep/planner/foot_trajectory.h>

#include "format_number.h"
#include "rest_to_rest.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace clearstep {

using detail::num;

PiecewisePolynomial fitQuarticCubicQuartic(const std::array<double, 4>& values,
                                           const std::array<double, 4>& knots) {
  return detail::fitRestToRest("fitQuarticCubicQuartic",
                               std::vector<double>(values.begin(), values.end()),
                               std::vector<double>(knots.begin(), knots.end()), {4, 3, 4});
}

std::array<double, 4> polylineKnots(const std::array<Eigen::Vector2d, 4>& points_xz, double t_start,
                                    double duration, KnotSpacing spacing) {
  if (!std::isfinite(t_start) || !std::isfinite(duration) || !(duration > 0)) {
    throw std::invalid_argument("polylineKnots(): t_start " + num(t_start) + " s, duration " +
                                num(duration) + " s; need finite values and duration > 0");
  }
  for (std::size_t i = 0; i < 4; ++i) {
    if (!points_xz[i].allFinite()) {
      throw std::invalid_argument("polylineKnots(): point f" + std::to_string(i + 1) + " (" +
                                  num(points_xz[i].x()) + ", " + num(points_xz[i].y()) +
                                  ") is not finite");
    }
  }
  std::array<double, 3> length{};
  for (std::size_t i = 0; i < 3; ++i) {
    length[i] = (points_xz[i + 1] - points_xz[i]).norm();
    if (!(length[i] > 0)) {
      throw std::invalid_argument("polylineKnots(): f" + std::to_string(i + 1) + " and f" +
                                  std::to_string(i + 2) + " coincide at (" + num(points_xz[i].x()) +
                                  ", " + num(points_xz[i].y()) +
                                  "); a piece would have zero duration");
    }
    if (spacing == KnotSpacing::Centripetal) length[i] = std::sqrt(length[i]);
    if (spacing == KnotSpacing::Uniform) length[i] = 1.0;
  }
  const double total = length[0] + length[1] + length[2];
  std::array<double, 4> knots{};
  knots[0] = t_start;
  knots[1] = t_start + duration * (length[0] / total);
  knots[2] = t_start + duration * ((length[0] + length[1]) / total);
  knots[3] = t_start + duration;
  if (!(knots[1] > knots[0] && knots[2] > knots[1] && knots[3] > knots[2])) {
    throw std::invalid_argument(
        "polylineKnots(): a chord is too short for the time scale: "
        "knots " +
        num(knots[0]) + ", " + num(knots[1]) + ", " + num(knots[2]) + ", " + num(knots[3]) +
        " s do not increase strictly");
  }
  return knots;
}

std::array<double, 4> chordLengthKnots(const std::array<Eigen::Vector2d, 4>& points_xz,
                                       double t_start, double duration) {
  return polylineKnots(points_xz, t_start, duration, KnotSpacing::ChordLength);
}

std::array<Eigen::Vector2d, 4> controlPolylineXZ(
    const std::array<SagittalPose, 4>& control_points) {
  std::array<Eigen::Vector2d, 4> p;
  for (std::size_t i = 0; i < 4; ++i)
    p[i] = Eigen::Vector2d(control_points[i].x, control_points[i].z);
  return p;
}

FootTrajectory makeFootTrajectory(const std::array<SagittalPose, 4>& control_points, double t_start,
                                  double duration, const FootTrajectoryOptions& options) {
  for (std::size_t i = 0; i < 4; ++i) {
    const SagittalPose& f = control_points[i];
    if (!std::isfinite(f.x) || !std::isfinite(f.z) || !std::isfinite(f.alpha)) {
      throw std::invalid_argument("makeFootTrajectory(): control point f" + std::to_string(i + 1) +
                                  " (x " + num(f.x) + " m, z " + num(f.z) + " m, alpha " +
                                  num(f.alpha) + " rad) is not finite");
    }
  }
  FootTrajectory traj;
  traj.control_points = control_points;
  traj.knots =
      polylineKnots(controlPolylineXZ(control_points), t_start, duration, options.knot_spacing);
  std::array<double, 4> xs{}, zs{}, alphas{};
  for (std::size_t i = 0; i < 4; ++i) {
    xs[i] = control_points[i].x;
    zs[i] = control_points[i].z;
    alphas[i] = control_points[i].alpha;
  }
  traj.x = fitQuarticCubicQuartic(xs, traj.knots);
  traj.z = fitQuarticCubicQuartic(zs, traj.knots);
  traj.alpha = fitQuarticCubicQuartic(alphas, traj.knots);
  return traj;
}

}  // namespace clearstep
