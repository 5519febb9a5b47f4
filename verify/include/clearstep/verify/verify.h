#pragma once
/** @file verify(): certified continuous-time verification of a plan.
 *
 * What "certified safe" means (DESIGN.md): for every non-allowed pair (link vs obstacle, link vs
 * non-adjacent link, link vs floor except a stance sole during its stance interval) and every
 * instant of the plan's continuous time, the distance is at least the pair's margin. At an
 * instant a lower bound of the distance (FCL on the links' convex hulls, then on the meshes) is
 * compared with an upper bound of how far any point of either body can move over the interval
 * around it (the plan's exact joint and base speed maxima times each link's lever arms); an
 * interval is certified when the distance exceeds the motion plus the margin, otherwise it is
 * bisected, up to a depth limit (then Unknown). Joint limits and balance are checked at the
 * samples and at the extrema of the plan's polynomial pieces.
 *
 * @warning Mesh vertices are loaded in single precision by assimp (about 6e-8 m relative); the
 * certificate is about the loaded meshes.
 */
#include <clearstep/geometry/profile.h>
#include <clearstep/geometry/robot_model.h>
#include <clearstep/planner/plan.h>
#include <clearstep/verify/report.h>
#include <clearstep/verify/scene.h>

#include <cstddef>

namespace clearstep {

/** Options of verify(); units in the names. */
struct VerifyOptions {
  double obstacle_margin_m = 0.01;  ///< required clearance link–obstacle
  double self_margin_m = 0.005;     ///< required clearance link–link
  /** A link may come this close to the floor (or touch it, or sink this deep: the margin of a
   *  floor pair is −floor_tolerance_m). Covers lift-off and touch-down of the swing sole. */
  double floor_tolerance_m = 1e-3;
  double sample_period_s = 0.001;  ///< period of the sampled checks
  /** Distances within this band of a pair's margin are re-decided exactly (CGAL). */
  double ambiguity_band_m = 1e-6;
  int max_bisection_depth = 30;             ///< deeper intervals are reported Unknown
  double stance_height_tolerance_m = 1e-4;  ///< stance sole lifted or sunk by more is a violation
  double stance_tilt_tolerance_rad = 1e-3;  ///< stance sole tilted by more is a violation
  double stance_slide_tolerance_m = 1e-4;   ///< stance sole moved in x–y by more is a violation
  double kinematic_tolerance_m = 1e-4;      ///< FK vs planned frame position
  double kinematic_tolerance_rad = 1e-3;    ///< FK vs planned frame orientation
  double balance_margin_m = 0.0;            ///< required CoM/ZMP margin inside the polygon
  bool check_obstacles = true, check_self = true, check_floor = true;
  bool check_sagittal = true, check_stance = true, check_limits = true;
  bool check_balance = true, check_kinematics = true;
  bool check_zmp = true;  ///< ZMP (dynamic) in addition to the CoM projection (quasi-static)
  /** Worker threads for the collision certification: the pairs are shared out among them;
   *  every pair's result is the same as with one thread (the clearance profile then holds one
   *  sample per worker and queried instant). */
  int threads = 1;
  /** Refuse a plan whose duration / sample_period_s exceeds this many samples (a 1e7 s plan,
   *  or a 1e-9 s period, would otherwise run for days): hitting it is bad input. */
  std::size_t max_samples = 2'000'000;
  /** Work budget of the collision certification: at most this many distance queries (floor,
   *  hull and mesh) per worker thread. A plan that needs more (violent motion everywhere)
   *  ends with its unfinished intervals undecided, so the verdict is Unknown, instead of
   *  running for hours; the default 50 x 150 mm plan needs about 6100. */
  std::size_t max_queries = 2'000'000;
  /** A plan that does not list every movable joint of the model is bad input (a joint it does
   *  not command has no known position). When true, such joints are held at 0 instead and the
   *  report lists each one in `sampled` as a note. */
  bool allow_missing_joints = false;

  /** @throws std::invalid_argument naming the option and its value when inconsistent:
   *  negative margins, non-positive periods, depth outside [1, 60], threads < 1,
   *  max_samples < 2, ... */
  void validate() const;
};

/** Verifies a plan for a robot (model + profile) in a scene.
 *  @throws std::invalid_argument when the plan does not fit the model (unknown joint names,
 *  robot name mismatch, model joints the plan does not list unless allow_missing_joints),
 *  the options are invalid, or the plan needs more than
 *  options.max_samples samples; a collision, limit or balance problem is a
 *  verdict, not an exception. */
VerificationReport verify(const Plan& plan, const RobotModel& model, const RobotProfile& profile,
                          const Scene& scene, const VerifyOptions& options = {});

}  // namespace clearstep
