#pragma once
/** @file The waist trajectory: the position p_WB(t) of the waist (base link B, the origin of
 * the robot's base frame) in the world W, m, with x forward, y left, z up, floor z = 0, x = 0
 * the initial ankle x. Time in s. The waist's orientation is not planned here (it stays
 * upright).
 *
 * Two forms (method.md steps 10 and 13):
 * - single-support phases (1 and 3): the waist moves along the segment p1 -> p4 through p2, p3
 *   placed so that |p1p2| : |p2p3| : |p3p4| = |f1f2| : |f2f3| : |f3f4| of the swing foot, each
 *   coordinate the same quartic-cubic-quartic curve as the foot at the foot's knots;
 * - the p0 variant (Phase 2 with a raised middle point): each coordinate two quartics through
 *   start, p0 and end, C1 and C2 at p0, at rest at both ends.
 */
#include <clearstep/planner/foot_trajectory.h>
#include <clearstep/planner/polynomial.h>

#include <Eigen/Core>

#include <array>
#include <optional>
#include <vector>

namespace clearstep {

/** A waist trajectory p_WB(t). A plain aggregate; build it with makeEqualRatioWaistTrajectory()
 *  or makeP0WaistTrajectory(). */
struct WaistTrajectory {
  std::vector<Eigen::Vector3d> control_points;  ///< p_WB at the knots, m (4 or 3 of them)
  std::vector<double> knots;                    ///< s, one per control point
  PiecewisePolynomial x;                        ///< p_WB x(t), m
  PiecewisePolynomial y;                        ///< p_WB y(t), m
  PiecewisePolynomial z;                        ///< p_WB z(t), m

  double startTime() const { return knots.front(); }
  double endTime() const { return knots.back(); }
  /** The k-th time derivative of p_WB at t (m/s^k; k = 0 the position, m). Held outside the
   *  knots (see PiecewisePolynomial). @throws std::invalid_argument when t is not finite or
   *  k < 0. */
  Eigen::Vector3d at(double t, int k = 0) const {
    return Eigen::Vector3d(x.derivativeValue(t, k), y.derivativeValue(t, k),
                           z.derivativeValue(t, k));
  }
};

/** p1, p2, p3, p4 on the segment p1 -> p4 (p_WB, m) with |p1p2| : |p2p3| : |p3p4| equal to
 *  |f1f2| : |f2f3| : |f3f4| of the foot polyline (x, z), m: p_i = p1 + (L_1i / L) (p4 - p1),
 *  L_1i the polyline length from f1 to f_i, L its total. p1 == p4 is allowed (all four equal).
 *  @throws std::invalid_argument when a point is not finite or two consecutive foot points
 *  coincide. */
std::array<Eigen::Vector3d, 4> equalRatioWaistPoints(const Eigen::Vector3d& p1,
                                                     const Eigen::Vector3d& p4,
                                                     const std::array<Eigen::Vector2d, 4>& foot_xz);

/** The single-support waist trajectory: the equal-ratio points of the foot's control polyline
 *  between p1 and p4, at the foot's knots, each coordinate fitQuarticCubicQuartic().
 *  A coordinate equal at p1 and p4 stays constant (the method's "waist moves in x only").
 *  @throws std::invalid_argument when p1 or p4 is not finite; std::runtime_error when a fit
 *  fails (see fitQuarticCubicQuartic()). */
WaistTrajectory makeEqualRatioWaistTrajectory(const Eigen::Vector3d& p1, const Eigen::Vector3d& p4,
                                              const FootTrajectory& foot);
/** The same with the four points' z raised by `z_lift` (m, one per point, any sign): the
 *  single-support waist that rises while the swing foot rises (StepOverOptions::
 *  phase3_waist_lift). @throws as makeEqualRatioWaistTrajectory(), and std::invalid_argument
 *  when a lift is not finite. */
WaistTrajectory makeEqualRatioWaistTrajectory(const Eigen::Vector3d& p1, const Eigen::Vector3d& p4,
                                              const FootTrajectory& foot,
                                              const std::array<double, 4>& z_lift);

/** **Decision** (StepOverOptions::phase3_lift_follows_foot): the waist height of a single-support
 *  phase whose waist rises by `lift` (m, > 0) as the swing ankle, whose height is `ankle_z`,
 *  leaves the floor. With z_a0 = ankle_z at its first knot t0 and L(t) = z(t) - waist_z0:
 *  - from t0, L follows the ankle's own rise, L = ankle_z(t) - z_a0, until it reaches lift / 2
 *    (on the ankle's first piece);
 *  - then a quintic takes L from that value, velocity and acceleration to lift with zero
 *    velocity and acceleration, over the shortest duration tried (2 (lift / 2) / velocity,
 *    then 10 % longer, 50 tries) that keeps L non-decreasing, at most lift and at most the
 *    ankle's rise (checked at 101 points);
 *  - then L = lift until t_end.
 *  The result is C2. The hip never rises faster than the ankle, so a leg stretched at t0 (the
 *  rear leg at p'1) is not stretched further by the lift. The paper's constant-height waist
 *  and the equal-ratio lift (makeEqualRatioWaistTrajectory() with z_lift) raise the hip later,
 *  when the rear knee has already passed low under it over the obstacle.
 *  @return nothing when the ankle does not rise lift / 2 within its first piece, or no tried
 *  duration fits before t_end.
 *  @throws std::invalid_argument when waist_z0, lift or t_end is not finite, lift <= 0, or
 *  t_end is not after the ankle's first knot. */
std::optional<PiecewisePolynomial> liftFollowingAnkle(const PiecewisePolynomial& ankle_z,
                                                      double waist_z0, double lift, double t_end);

/** One coordinate through three values c0, c_mid, c1 (any unit) at knots t0 < t_mid < t1 (s):
 *  two quartics meeting the 10 conditions -- the value at both ends of each piece (4), C1 and
 *  C2 at t_mid (2), zero first and second derivative at t0 and t1 (4). The 10x10 system is
 *  solved and checked as in fitQuarticCubicQuartic().
 *  @throws std::invalid_argument when a value or knot is not finite or the knots do not
 *  increase strictly; std::runtime_error when the system is singular or ill-posed. */
PiecewisePolynomial fitTwoQuartics(const std::array<double, 3>& values,
                                   const std::array<double, 3>& knots);

/** Options of the p0 waist trajectory. */
struct P0WaistOptions {
  /** **Decision:** p0 is passed at t_start + p0_time_fraction * duration; in (0, 1). The paper
   *  puts p0 at the middle of p4 p'1 in space and says nothing of its time; half-way in time
   *  is the matching choice. */
  double p0_time_fraction = 0.5;
};

/** The p0 waist trajectory (method.md step 13): p_start -> p0 -> p_end (p_WB, m) over
 *  [t_start, t_start + duration], each coordinate fitTwoQuartics().
 *  @throws std::invalid_argument when a point, t_start or duration is not finite, duration <= 0
 *  or p0_time_fraction is not in (0, 1); std::runtime_error when a fit fails. */
WaistTrajectory makeP0WaistTrajectory(const Eigen::Vector3d& p_start, const Eigen::Vector3d& p0,
                                      const Eigen::Vector3d& p_end, double t_start, double duration,
                                      const P0WaistOptions& options = {});

/** The middle of the segment p4 p'1 raised by `raise` in z: the starting p0 of method.md step
 *  13 is raise = 0, then raised in steps. @throws std::invalid_argument when an input is not
 *  finite. */
Eigen::Vector3d raisedMidpoint(const Eigen::Vector3d& p4, const Eigen::Vector3d& p1_prime,
                               double raise);

}  // namespace clearstep
