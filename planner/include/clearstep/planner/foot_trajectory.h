#pragma once
/** @file The swing foot's trajectory of one single-support phase, the paper's eq. (4): for each
 * of x(t), z(t) and alpha(t), three polynomial pieces through the four control points
 * f1, f2, f3, f4 -- a quartic, a cubic (e2 = 0) and a quartic.
 *
 * Frame: the world's sagittal plane (x forward, z up, floor z = 0, x = 0 the initial ankle x);
 * positions are the ankle's, m; alpha is the sole angle, rad, positive toe-down. Time in s.
 *
 * **Decision (method.md step 9).** The paper uses one normalised time t in [0, 1] per phase
 * without saying where the control points fall in it. clearstep places them, by default, at
 * chord-length fractions of the polyline f1-f2-f3-f4 in the (x, z) plane (chordLengthKnots()),
 * the same knots for x, z and alpha, scaled to the phase's [t_start, t_start + duration]
 * (FootTrajectoryOptions::knot_spacing selects another rule). The pieces are stored in local
 * time (see PiecewisePolynomial); the curve is the paper's, whatever the parametrisation of its
 * coefficients.
 *
 * @warning The rest-to-rest 4-3-4 curve bulges beyond its control values: with the HRP-2 step
 * over the 50 x 150 mm box (f2, f3 about 0.26 m high) the ankle z(t) peaks near 0.40 m with
 * chord-length knots (0.35 m centripetal, 0.32 m uniform), and x(t) can overshoot x4 by a few
 * millimetres in the last piece when f3 is close to f4 in x. Use Extrema on the fitted curves
 * where it matters.
 */
#include <clearstep/planner/polynomial.h>
#include <clearstep/planner/sagittal_pose.h>

#include <Eigen/Core>

#include <array>

namespace clearstep {

/** The eq. (4) curve for one coordinate: values c1..c4 (any unit) at knots t1 < t2 < t3 < t4
 *  (s); pieces quartic on [t1, t2], cubic on [t2, t3], quartic on [t3, t4], meeting the 14
 *  conditions: the value at both ends of each piece (6), C1 and C2 continuity at t2 and t3 (4),
 *  zero first and second derivative at t1 and t4 (4).
 *
 *  The 14x14 linear system is built in per-piece normalised time with unit-scaled rows and
 *  solved by full-pivot LU; its residual is checked.
 *  @throws std::invalid_argument when a value or knot is not finite or the knots do not
 *  increase strictly.
 *  @throws std::runtime_error when the system is singular or ill-posed (rank deficient,
 *  reciprocal condition estimate below 1e-13, e.g. for extremely unequal pieces) or the
 *  solution's relative residual exceeds 1e-10. */
PiecewisePolynomial fitQuarticCubicQuartic(const std::array<double, 4>& values,
                                           const std::array<double, 4>& knots);

/** How the knots t1..t4 of a phase follow from the control polyline f1-f2-f3-f4 in (x, z):
 *  piece i lasts in proportion to w_i = |f_i f_{i+1}|^e. */
enum class KnotSpacing {
  ChordLength,  ///< e = 1 (the default decision of method.md step 9)
  Centripetal,  ///< e = 1/2
  Uniform,      ///< e = 0: each piece a third of the phase
};

/** Knots t_i = t_start + duration * (w_1 + ... + w_{i-1}) / (w_1 + w_2 + w_3) for the polyline
 *  of points (x, z), m, with the weights of `spacing`. t1 = t_start and t4 = t_start + duration
 *  exactly. @throws std::invalid_argument when a point, t_start or duration is not finite,
 *  duration <= 0, two consecutive points coincide (whatever the spacing: a foot standing still
 *  between control points is degenerate; this includes all points equal), or the knots do not
 *  increase strictly in floating point. */
std::array<double, 4> polylineKnots(const std::array<Eigen::Vector2d, 4>& points_xz, double t_start,
                                    double duration, KnotSpacing spacing);

/** polylineKnots() with KnotSpacing::ChordLength: t_i at the fraction (length of the polyline
 *  f1..f_i) / (length of f1..f4) of the phase. @throws std::invalid_argument as
 *  polylineKnots(). */
std::array<double, 4> chordLengthKnots(const std::array<Eigen::Vector2d, 4>& points_xz,
                                       double t_start, double duration);

/** Options of makeFootTrajectory(). */
struct FootTrajectoryOptions {
  /** **Decision** (method.md step 9): chord-length knots. */
  KnotSpacing knot_spacing = KnotSpacing::ChordLength;
};

/** The swing foot over one single-support phase: x(t), z(t) and alpha(t) through f1..f4 at the
 *  knots of FootTrajectoryOptions (chord-length by default). A plain aggregate; build it with
 * makeFootTrajectory(). */
struct FootTrajectory {
  std::array<SagittalPose, 4> control_points{};  ///< f1..f4 with alpha1..alpha4
  std::array<double, 4> knots{};                 ///< t1..t4, s
  PiecewisePolynomial x;                         ///< ankle x(t), m, world sagittal plane
  PiecewisePolynomial z;                         ///< ankle z(t), m
  PiecewisePolynomial alpha;                     ///< sole angle alpha(t), rad, toe-down > 0

  double startTime() const { return knots[0]; }
  double endTime() const { return knots[3]; }
  /** The k-th time derivative of the pose at t (k = 0: the pose, m and rad; k >= 1: m/s^k and
   *  rad/s^k). Held outside [t1, t4] (see PiecewisePolynomial). @throws std::invalid_argument
   *  when t is not finite or k < 0. */
  SagittalPose at(double t, int k = 0) const {
    return SagittalPose{x.derivativeValue(t, k), z.derivativeValue(t, k),
                        alpha.derivativeValue(t, k)};
  }
};

/** Builds the foot trajectory of one phase from its control points, over [t_start,
 *  t_start + duration] (s).
 *  @throws std::invalid_argument when a control value is not finite, duration <= 0, or two
 *  consecutive control points coincide in (x, z).
 *  @throws std::runtime_error when a 14x14 system is singular or ill-posed. */
FootTrajectory makeFootTrajectory(const std::array<SagittalPose, 4>& control_points, double t_start,
                                  double duration, const FootTrajectoryOptions& options = {});

/** The polyline f1-f2-f3-f4 of the control points in (x, z), m. */
std::array<Eigen::Vector2d, 4> controlPolylineXZ(const std::array<SagittalPose, 4>& control_points);

}  // namespace clearstep
