#pragma once
/** @file The step's geometry in the sagittal plane (method.md steps 3-8): step length (eq. (2)),
 * obstacle distance (eq. (3)), the foot's end points f1, f4, the start interior points f2^0,
 * f3^0 and the final interior points f2, f3.
 *
 * Frame: the world's sagittal plane, x forward, z up, floor z = 0, x = 0 the initial ankle x of
 * both feet. Foot positions are ankle positions (m); sole angles alpha are rad, positive
 * toe-down. The obstacle's near face is at x_o, its far face at x_o + w, its top at z = h.
 *
 * These are pure formulas: they validate their inputs and throw on nonsense, but decisions
 * that are results (an infeasible obstacle, a step too short to fit the obstacle) are the
 * planner's to check first, with heightRatio()'s and minimumStepLength()'s help.
 */
#include <clearstep/planner/obstacle.h>
#include <clearstep/planner/sagittal_pose.h>

#include <Eigen/Core>

namespace clearstep {

/** The foot's sagittal outline: the triangle ankle-toe-heel, toe and heel on the sole.
 *  Robot data, no defaults (HRP-2: d1 = 0.1356, d2 = 0.105, h_f = 0.105 m, see hrp2.md); a
 *  value left at 0 is rejected by validateFootGeometry(). */
struct FootGeometry {
  double toe_length = 0;    ///< d1: ankle to toe along the sole, m
  double heel_length = 0;   ///< d2: ankle to heel along the sole, m
  double ankle_height = 0;  ///< h_f: ankle above the sole, m
};

/** @throws std::invalid_argument when a length is not finite or not > 0. */
void validateFootGeometry(const FootGeometry& foot);

/** **Decision** (method.md step 3): the paper's lambda for HRP-2. */
inline constexpr double kDefaultStepLengthLambda = 0.1;

/** Eq. (2): s_l = s_vo1 + lambda (s_vo2 - s_vo1), m, from the feasible step lengths of the
 *  virtual obstacles VO1 = (w, h_max(w)) and VO2 = (w_max(h), h). lambda = 0.5 is eq. (1).
 *  @throws std::invalid_argument when s_vo1 or s_vo2 is not finite and > 0, or lambda is not
 *  in [0, 1] (the paper says (0, 1); the ends give s_vo1 and s_vo2 themselves). */
double stepLength(double s_vo1, double s_vo2, double lambda = kDefaultStepLengthLambda);

/** r_h = h / h_max, in [0, 1). @throws std::invalid_argument when h is not finite and >= 0,
 *  h_max not finite and > 0, or h >= h_max (an obstacle at or above the maximal height is
 *  infeasible: method.md step 1 rejects it before this is called). */
double heightRatio(double h, double h_max);

/** Eq. (3), the obstacle's near-face x: x_o = d1 + (s_l - w - d1 - d2)(1 + r_h) / 2, m. At
 *  r_h = 0 the obstacle is centred in the free gap between the rear toe (x = d1) and the front
 *  heel (x = s_l - d2); as r_h -> 1 its far face approaches the front heel.
 *  @throws std::invalid_argument when an input is not finite, w <= 0, r_h is not in [0, 1),
 *  the foot geometry is invalid, or s_l < w + d1 + d2 (the obstacle does not fit between the
 *  feet). */
double obstacleDistance(double s_l, double w, double r_h, const FootGeometry& foot);

/** A lever from the ankle to the toe or the heel: its length and its angle below the sole's
 *  direction when the sole is flat. */
struct FootLever {
  double length = 0;  ///< l1 = sqrt(d1^2 + h_f^2) or l2 = sqrt(d2^2 + h_f^2), m
  double angle = 0;   ///< phi1 = atan(h_f / d1) or phi2 = atan(h_f / d2), rad, in (0, pi/2)
};
/** l1, phi1. @throws std::invalid_argument on an invalid foot geometry. */
FootLever toeLever(const FootGeometry& foot);
/** l2, phi2. @throws std::invalid_argument on an invalid foot geometry. */
FootLever heelLever(const FootGeometry& foot);

/** The toe (x, z), m, of a foot whose ankle and sole angle are `ankle`: ankle +
 *  l1 (cos(phi1 + alpha), -sin(phi1 + alpha)). @throws std::invalid_argument on an invalid foot
 *  geometry. */
Eigen::Vector2d toePoint(const SagittalPose& ankle, const FootGeometry& foot);
/** The heel (x, z), m: ankle + l2 (-cos(phi2 - alpha), -sin(phi2 - alpha)). @throws
 *  std::invalid_argument on an invalid foot geometry. */
Eigen::Vector2d heelPoint(const SagittalPose& ankle, const FootGeometry& foot);

/** f1 = (0, h_f), alpha1 = 0: the swing foot's start, flat on the floor (method.md step 5).
 *  @throws std::invalid_argument on an invalid foot geometry. */
SagittalPose liftOffPoint(const FootGeometry& foot);
/** f4 = (s_l, h_f), alpha4 = 0: the swing foot's end, flat on the floor. @throws
 *  std::invalid_argument when s_l is not finite and > 0 or the foot geometry is invalid. */
SagittalPose touchDownPoint(double s_l, const FootGeometry& foot);

/** Margins and the landing clamp of the final interior points (method.md step 8). */
struct InteriorPointOptions {
  /** **Decision:** delta_x, m: the toe at f2 is this far before the near face. */
  double delta_x = 0.02;
  /** **Decision:** delta_z, m: the toe at f2 is this far above the top face. */
  double delta_z = 0.02;
  /** **Decision:** delta'_x, m: the heel at f3 is this far beyond the far face. */
  double delta_x_far = 0.02;
  /** **Decision:** delta'_z, m: the heel at f3 is this far above the top face. */
  double delta_z_far = 0.02;
  /** **Decision:** x3 is clamped to x4 - landing_clamp_margin when it lies beyond that
   *  (m, >= 0; default 0: x3 <= x4, so the control values x1..x4 are non-decreasing). */
  double landing_clamp_margin = 0.0;
};

/** The two interior control points of a swing foot, and whether f3 was clamped. */
struct InteriorPoints {
  SagittalPose f2;  ///< ankle pose over the near edge, m and rad, world sagittal plane
  SagittalPose f3;  ///< ankle pose over the far edge (after the clamp, if any)
  /** True when x3 was moved back to x4 - landing_clamp_margin (its formula value was larger;
   *  happens as r_h -> 1, when eq. (3) puts the landing heel at the far face). */
  bool f3_clamped = false;
  double x3_unclamped = 0;  ///< x3 from the formula, m (equals f3.x when not clamped)
};

/** f2^0 = (x_o - d1, h + h_f), f3^0 = (x_o + w + d2, h + h_f), both with alpha = 0: the start
 *  points of method.md step 6, used for the leg IK that gives alpha2_min and alpha3_max. Never
 *  clamped. @throws std::invalid_argument when x_o is not finite, the obstacle or the foot
 *  geometry is invalid. */
InteriorPoints startInteriorPoints(double x_o, const Obstacle& obstacle, const FootGeometry& foot);

/** The final interior points of method.md step 8 (the paper's f2, f3 formulas):
 *  x2 = x_o - l1 cos(phi1 + alpha2) - delta_x,    z2 = h + l1 sin(phi1 + alpha2) + delta_z,
 *  x3 = x_o + w + l2 cos(phi2 - alpha3) + delta'_x, z3 = h + l2 sin(phi2 - alpha3) + delta'_z,
 *  i.e. the toe at f2 sits at (x_o - delta_x, h + delta_z) and the heel at f3 at
 *  (x_o + w + delta'_x, h + delta'_z). Then x3 is clamped to x4 - landing_clamp_margin, x4 = s_l.
 *
 *  @warning The clamp makes the control values non-decreasing; it does not make the fitted
 *  x(t) of eq. (4) monotone: the 4-3-4 curve can overshoot x4 in its last piece whenever f3 is
 *  close to f4 in x (whether or not it was clamped). Check x'(t) >= 0 on the fitted trajectory
 *  where monotonicity matters.
 *  @throws std::invalid_argument when x_o or s_l is not finite (s_l > 0), |alpha2| or |alpha3|
 *  is not below pi/2, a margin is negative or not finite, the obstacle or the foot geometry is
 *  invalid. */
InteriorPoints interiorPoints(double x_o, double s_l, const Obstacle& obstacle, double alpha2,
                              double alpha3, const FootGeometry& foot,
                              const InteriorPointOptions& options = {});

/** The shortest step that leaves the margins around the obstacle: w + d1 + d2 + delta_x +
 *  delta'_x, m (method.md step 12 stops as infeasible below it). @throws
 *  std::invalid_argument on invalid inputs. */
double minimumStepLength(double w, const FootGeometry& foot,
                         const InteriorPointOptions& options = {});

}  // namespace clearstep
