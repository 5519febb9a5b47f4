#include <clearstep/planner/step_geometry.h>

#include "format_number.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace clearstep {
namespace {

using detail::num;

constexpr double kHalfPi = 1.57079632679489661923;

void checkFoot(const FootGeometry& foot, const char* fn) {
  const std::pair<const char*, double> fields[] = {{"toe_length d1", foot.toe_length},
                                                   {"heel_length d2", foot.heel_length},
                                                   {"ankle_height h_f", foot.ankle_height}};
  for (const auto& [name, value] : fields) {
    if (!std::isfinite(value) || !(value > 0)) {
      throw std::invalid_argument(std::string(fn) + "(): foot " + name + " = " + num(value) +
                                  " m must be finite and > 0");
    }
  }
}

void checkFinite(const char* fn, const char* name, double value, const char* unit) {
  if (!std::isfinite(value)) {
    throw std::invalid_argument(std::string(fn) + "(): " + name + " = " + num(value) + " " + unit +
                                " is not finite");
  }
}

void checkPositive(const char* fn, const char* name, double value) {
  if (!std::isfinite(value) || !(value > 0)) {
    throw std::invalid_argument(std::string(fn) + "(): " + name + " = " + num(value) +
                                " m must be finite and > 0");
  }
}

void checkObstacle(const Obstacle& o, const char* fn) {
  try {
    validateObstacle(o);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string(fn) + "(): obstacle: " + e.what());
  }
}

void checkOptions(const InteriorPointOptions& opt, const char* fn) {
  const std::pair<const char*, double> fields[] = {
      {"delta_x", opt.delta_x},
      {"delta_z", opt.delta_z},
      {"delta_x_far", opt.delta_x_far},
      {"delta_z_far", opt.delta_z_far},
      {"landing_clamp_margin", opt.landing_clamp_margin}};
  for (const auto& [name, value] : fields) {
    if (!std::isfinite(value) || value < 0) {
      throw std::invalid_argument(std::string(fn) + "(): option " + name + " = " + num(value) +
                                  " m must be finite and >= 0");
    }
  }
}

FootLever lever(double d, double h_f) { return FootLever{std::hypot(d, h_f), std::atan2(h_f, d)}; }

}  // namespace

void validateFootGeometry(const FootGeometry& foot) { checkFoot(foot, "validateFootGeometry"); }

double stepLength(double s_vo1, double s_vo2, double lambda) {
  checkPositive("stepLength", "s_vo1", s_vo1);
  checkPositive("stepLength", "s_vo2", s_vo2);
  if (!(lambda >= 0 && lambda <= 1)) {
    throw std::invalid_argument("stepLength(): lambda = " + num(lambda) + " must be in [0, 1]");
  }
  return s_vo1 + lambda * (s_vo2 - s_vo1);
}

double heightRatio(double h, double h_max) {
  if (!std::isfinite(h) || h < 0) {
    throw std::invalid_argument("heightRatio(): h = " + num(h) + " m must be finite and >= 0");
  }
  checkPositive("heightRatio", "h_max", h_max);
  if (!(h < h_max)) {
    throw std::invalid_argument(
        "heightRatio(): h = " + num(h) + " m is not below h_max = " + num(h_max) +
        " m (r_h = " + num(h / h_max) + " must be in [0, 1); the obstacle is infeasible)");
  }
  return h / h_max;
}

double obstacleDistance(double s_l, double w, double r_h, const FootGeometry& foot) {
  checkFoot(foot, "obstacleDistance");
  checkPositive("obstacleDistance", "s_l", s_l);
  checkPositive("obstacleDistance", "w", w);
  if (!(r_h >= 0 && r_h < 1)) {
    throw std::invalid_argument("obstacleDistance(): r_h = " + num(r_h) + " must be in [0, 1)");
  }
  const double d1 = foot.toe_length;
  const double d2 = foot.heel_length;
  const double gap = s_l - w - d1 - d2;
  if (gap < 0) {
    throw std::invalid_argument("obstacleDistance(): s_l = " + num(s_l) +
                                " m is shorter than w + d1 + d2 = " + num(w + d1 + d2) +
                                " m; the obstacle does not fit between the feet");
  }
  return d1 + gap * (1 + r_h) / 2.0;
}

FootLever toeLever(const FootGeometry& foot) {
  checkFoot(foot, "toeLever");
  return lever(foot.toe_length, foot.ankle_height);
}

FootLever heelLever(const FootGeometry& foot) {
  checkFoot(foot, "heelLever");
  return lever(foot.heel_length, foot.ankle_height);
}

Eigen::Vector2d toePoint(const SagittalPose& ankle, const FootGeometry& foot) {
  checkFoot(foot, "toePoint");
  const FootLever l = lever(foot.toe_length, foot.ankle_height);
  return Eigen::Vector2d(ankle.x + l.length * std::cos(l.angle + ankle.alpha),
                         ankle.z - l.length * std::sin(l.angle + ankle.alpha));
}

Eigen::Vector2d heelPoint(const SagittalPose& ankle, const FootGeometry& foot) {
  checkFoot(foot, "heelPoint");
  const FootLever l = lever(foot.heel_length, foot.ankle_height);
  return Eigen::Vector2d(ankle.x - l.length * std::cos(l.angle - ankle.alpha),
                         ankle.z - l.length * std::sin(l.angle - ankle.alpha));
}

SagittalPose liftOffPoint(const FootGeometry& foot) {
  checkFoot(foot, "liftOffPoint");
  return SagittalPose{0.0, foot.ankle_height, 0.0};
}

SagittalPose touchDownPoint(double s_l, const FootGeometry& foot) {
  checkFoot(foot, "touchDownPoint");
  checkPositive("touchDownPoint", "s_l", s_l);
  return SagittalPose{s_l, foot.ankle_height, 0.0};
}

InteriorPoints startInteriorPoints(double x_o, const Obstacle& obstacle, const FootGeometry& foot) {
  checkFoot(foot, "startInteriorPoints");
  checkObstacle(obstacle, "startInteriorPoints");
  checkFinite("startInteriorPoints", "x_o", x_o, "m");
  InteriorPoints p;
  p.f2 = SagittalPose{x_o - foot.toe_length, obstacle.height + foot.ankle_height, 0.0};
  p.f3 = SagittalPose{x_o + obstacle.depth + foot.heel_length, obstacle.height + foot.ankle_height,
                      0.0};
  p.x3_unclamped = p.f3.x;
  return p;
}

InteriorPoints interiorPoints(double x_o, double s_l, const Obstacle& obstacle, double alpha2,
                              double alpha3, const FootGeometry& foot,
                              const InteriorPointOptions& options) {
  const char* fn = "interiorPoints";
  checkFoot(foot, fn);
  checkObstacle(obstacle, fn);
  checkOptions(options, fn);
  checkFinite(fn, "x_o", x_o, "m");
  checkPositive(fn, "s_l", s_l);
  if (!(std::abs(alpha2) < kHalfPi) || !(std::abs(alpha3) < kHalfPi)) {
    throw std::invalid_argument("interiorPoints(): alpha2 = " + num(alpha2) + " rad, alpha3 = " +
                                num(alpha3) + " rad; both must be finite with |alpha| < pi/2");
  }
  const FootLever toe = lever(foot.toe_length, foot.ankle_height);
  const FootLever heel = lever(foot.heel_length, foot.ankle_height);
  const double h = obstacle.height;
  const double w = obstacle.depth;
  InteriorPoints p;
  p.f2.x = x_o - toe.length * std::cos(toe.angle + alpha2) - options.delta_x;
  p.f2.z = h + toe.length * std::sin(toe.angle + alpha2) + options.delta_z;
  p.f2.alpha = alpha2;
  p.f3.x = x_o + w + heel.length * std::cos(heel.angle - alpha3) + options.delta_x_far;
  p.f3.z = h + heel.length * std::sin(heel.angle - alpha3) + options.delta_z_far;
  p.f3.alpha = alpha3;
  p.x3_unclamped = p.f3.x;
  const double x3_max = s_l - options.landing_clamp_margin;
  if (p.f3.x > x3_max) {
    p.f3.x = x3_max;
    p.f3_clamped = true;
  }
  return p;
}

double minimumStepLength(double w, const FootGeometry& foot, const InteriorPointOptions& options) {
  checkFoot(foot, "minimumStepLength");
  checkPositive("minimumStepLength", "w", w);
  checkOptions(options, "minimumStepLength");
  return w + foot.toe_length + foot.heel_length + options.delta_x + options.delta_x_far;
}

}  // namespace clearstep
