#pragma once
/** @file The step-over planner: method.md "Planning a given obstacle", steps 1-15 (Guan, Neo,
 * Yokoi, IROS 2005), from an obstacle, a robot and the feasibility mappings to a whole-body Plan.
 *
 * ## Frames and the motion
 *
 * World W: x forward, y left, z up, floor z = 0; x = 0 is the initial ankle x of both feet. The
 * robot starts standing in the profile's standing posture (standingBasePose(), shifted in x so
 * that the ankles are at x = 0); the obstacle's near face is at x_o (eq. (3)), its far face at
 * x_o + w, centred on y = 0. The waist (base link B) keeps the identity orientation. The motion
 * has five parts, each a support interval of the Plan:
 *
 * | phase      | support          | what moves                                                   |
 * |------------|------------------|--------------------------------------------------------------|
 * | "approach" | double           | waist from standing to p1 (above the rear ankle, at the     |
 * |            |                  | planned height)                                              |
 * | "phase1"   | rear foot        | front (swing) foot f1 -> f4 over the obstacle; waist p1 -> p4 |
 * | "phase2"   | double           | waist p4 -> p'1 in x and y (optionally through a raised p0)  |
 * | "phase3"   | front foot       | rear foot f1 -> f4 over the obstacle; waist p'1 -> p'4       |
 * | "settle"   | double           | waist from p'4 back to the standing pose over the new feet   |
 *
 * The swing foot of Phase 1 (the "front" foot) is the right foot by default
 * (StepOverOptions::swing_foot). Both feet land at x = s_l.
 *
 * ## What the planner computes (method.md step numbers)
 *
 * 1. infeasible when h >= h_max(w) (or w outside the lookup's depth range);
 * 2. VO1 = (w, h_max(w)), VO2 = (w_max(h), h), s_vo1 = s(w), s_vo2 = s(w_max(h));
 * 3. s_l by eq. (2) (lambda); 4. x_o by eq. (3); 5.-8. the control points of each swing foot
 *    with IK-derived sole angles (see StepOverOptions::sole_angle_tolerance); 9. the 4-3-4 foot
 *    trajectories; 10. the waist: p4 from eq. (5), equal-ratio points in Phases 1 and 3; 11. leg
 *    IK at the two Phase 2 end configurations, lowering the waist on failure; 12. sagittal
 *    collision checks at the control points and at every waypoint, shrinking s_l on collision;
 *    13. the p0 raise for Phase 2 shank collisions; 14. leg IK of both legs at every waypoint;
 *    15. upper-body balance by resolved momentum control (upper_body_balance.h).
 *
 * The order of steps 7 and 11 is swapped (decision): the Phase 2 end configurations do not
 * depend on the sole angles, so the waist height is settled first and the sole angles are
 * computed once, with the final waist, instead of being recomputed after every lowering.
 *
 * ## Joint velocities
 *
 * Legs: differentiated analytically, qdot_leg = J_leg(q)^-1 [v_F - v_B; w_F], from the
 * derivatives of the foot and waist polynomials (J_leg the 6 x 6 leg Jacobian at the IK
 * solution; the base does not rotate). Upper body: central differences of the resolved momentum
 * control's positions (one-sided at the ends). The base velocity is the waist polynomial's
 * derivative. The Plan's cubic Hermite interpolation therefore matches the leg motion to fourth
 * order between waypoints.
 *
 * ## Checks ("the plan's own checks", StepOverChecks)
 *
 * At every waypoint and at the control points: both legs' IK reachable and within the joint
 * limits, knee flexion >= min_knee_flexion, joint speeds within their URDF limits, the sagittal
 * outline (profile thigh segment, shank polygon, the knee-ankle segment when close_shank_gap,
 * foot triangle; projected from 3D forward kinematics onto x-z) staying sagittal_clearance away
 * from the obstacle rectangle (Euclidean distance in x-z: the rectangle grown by the clearance
 * in x and upwards is tested with the exact predicates of predicates.h, the two rounded top
 * corners in floating point; clearance 0 is the paper's exact touching test), the swing foot not
 * below the floor, each swing foot's x(t) non-decreasing (exact, from the polynomial's
 * derivative) and the CoM ground projection inside the support polygon by balance_margin.
 * With StepOverOptions::sagittal_meshes (default) the leg links' collision meshes, projected onto
 * x-z, must also keep sagittal_clearance + sagittal_buffer from the obstacle rectangle (a lower
 * bound of the 3D distance) and the swing foot's mesh must stay above the floor.
 * checkStepOverPlan() re-runs the sagittal, floor and balance checks on a finished Plan at any
 * sampling period (tests use 1 ms).
 */
#include <clearstep/geometry/predicates.h>
#include <clearstep/geometry/profile.h>
#include <clearstep/geometry/robot_model.h>
#include <clearstep/planner/feasibility_lookup.h>
#include <clearstep/planner/foot_trajectory.h>
#include <clearstep/planner/obstacle.h>
#include <clearstep/planner/plan.h>
#include <clearstep/planner/step_geometry.h>
#include <clearstep/planner/upper_body_balance.h>
#include <clearstep/planner/waist_trajectory.h>

#include <Eigen/Core>

#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace clearstep {

/** Which foot swings first (over the obstacle in Phase 1). */
enum class SwingFoot { Right, Left };

/** "right", "left". */
const char* toString(SwingFoot foot);

/** When the planner tries the raised mid-Phase-2 waist point p0 (method.md step 13). */
enum class P0Policy {
  /** The paper's rule: only when the waist moves little in Phases 1 and 3 (both |p1 p4| and
   *  |p'1 p'4| at most StepOverOptions::p0_travel_threshold) and a shank hits the obstacle in
   *  Phase 2. */
  WhenWaistMovesLittle,
  Always,  ///< whenever a shank hits the obstacle in Phase 2
  Never,   ///< never: Phase 2 collisions shrink the step like any other
};

/** "when-waist-moves-little", "always", "never". */
const char* toString(P0Policy policy);
/** Inverse of toString(P0Policy). @throws std::invalid_argument for any other text. */
P0Policy p0PolicyFromString(const std::string& text);

/** Durations of the five parts of the motion, s. **Decision** (method.md: "Phase durations are
 *  not given in the paper"): a slow, quasi-static motion. */
struct PhaseDurations {
  double approach = 1.5;  ///< initial double support: waist from standing to p1
  double phase1 = 3.0;    ///< single support on the rear foot
  double phase2 = 2.0;    ///< double support, waist p4 -> p'1
  double phase3 = 3.0;    ///< single support on the front foot
  double settle = 1.5;    ///< final double support: waist back to standing
};

/** Every option of the planner; each **Decision** is one of method.md's, with its default. */
struct StepOverOptions {
  SwingFoot swing_foot = SwingFoot::Right;  ///< the foot that steps over first
  PhaseDurations durations;
  /** Period of the Plan's waypoints, s; the sagittal, IK and balance checks run at every
   *  waypoint. Each phase gets ceil(duration / period) equal intervals. */
  double waypoint_period = 0.01;

  /** Step 3, eq. (2): lambda (0.5 gives eq. (1)). **Decision:** 0.1, the paper's for HRP-2. */
  double lambda = kDefaultStepLengthLambda;

  /** Step 7 **decision**: the sole angles are computed with the sole flat first, then f2/f3 are
   *  recomputed from them, repeated until both angles change by less than this, rad (0.1 deg). */
  double sole_angle_tolerance = 0.1 * 3.14159265358979323846 / 180.0;
  int max_sole_angle_iterations = 30;  ///< step 7 gives up (attempt fails) after this many
  /** Step 7 **decision**: alpha2_min and alpha3_max are the sole angles at which the ankle pitch
   *  is this far inside its lower / upper limit, rad (30 deg). They come from the shank's pitch
   *  at f2 / f3 (alpha_lim = shank pitch + ankle limit, the sagittal relation "foot pitch = shank
   *  pitch + ankle pitch"). The margin is large because the 4-3-4 sole angle does not follow the
   *  shank between the control points: in Phase 3 the rear shank keeps turning back (to about
   *  95 deg) after f2 while the foot rises, and with a 2 deg margin the rear ankle passes its
   *  -75 deg limit just after f2 on the bundled HRP-2 for the 50 x 150 mm box. When
   *  alpha2_min > 0 (the ankle cannot pitch the toe up at f2, which the paper reports for the rear
   *  foot) alpha2 = alpha2_min instead of r_h alpha2_min, which would break the limit; likewise
   *  alpha3 = alpha3_max when alpha3_max < 0. With phase3_lift_follows_foot, the rear ankle
   *  is the next limit at the higher boxes (passing -75 deg between f2 and f3, where the foot
   *  rises above both): 30 deg, against 20 before, gives the highest boxes on the bundled HRP-2
   *  at every depth (meshes/hrp2/README-feasibility.md, "What the planner reaches"). */
  double ankle_limit_margin = 30.0 * 3.14159265358979323846 / 180.0;

  /** Step 7 **decision** (ours): the sole angles alpha2, alpha3 are capped to +-this, rad
   *  (45 deg). HRP-2's wide toe-down ankle range (42 deg relative to a steep shank) can give
   *  r_h alpha3_max above 55 deg at f3, which with the heel delta'_z above the top face puts the
   *  toe under the floor and makes the 4-3-4 sole angle overshoot far beyond it in the short last
   *  piece. pi/2 leaves the method's rule untouched. */
  double max_sole_angle = 45.0 * 3.14159265358979323846 / 180.0;
  /** **Decision** (ours): the swing sole rolls with the leg: R = Rx(beta) Ry(alpha) with beta
   *  the change of the hip-ankle line's roll in the y-z plane since the ankle left the floor
   *  (0 on the floor, smooth, zero rate at lift-off and touch-down). The waist is above the
   *  stance foot in single support, so the swing leg is spread sideways; a level swing sole then
   *  needs more ankle roll than HRP-2's 35 deg near the top of the swing. false keeps the sole
   *  level (the paper's planar foot). */
  bool swing_foot_roll = true;

  /** Step 8: the margins delta_x, delta_z, delta'_x, delta'_z (**decision**: 0.02 m each) and
   *  the landing clamp. **Decision** (method.md step 8, "clamp so that x(t) is monotone"): when
   *  the fitted x(t) is not monotone, x3 is moved back (scan in 2 mm steps, then bisection) to
   *  the largest x3 for which it is. When x3 is clamped or moved back, f3 keeps the paper's
   *  meaning -- the heel delta'_x beyond the far face and delta'_z above the top -- by lowering
   *  alpha3 to the largest angle that allows it (z3 from the same formula); this can make alpha3
   *  negative (toe up) when eq. (3) leaves less than delta'_x plus the 4-3-4 curve's forward
   *  creep between the far face and the landing heel. Both are recorded in the summary. */
  InteriorPointOptions interior;
  /** Step 9 **decision**: chord-length knots. */
  FootTrajectoryOptions foot;

  /** Step 10 **decision** (ours), replacing "the waist above the stance ankle": in each
   *  single-support phase the waist y is placed so that the whole-body CoM (standing upper body,
   *  legs at the Phase 2 end configuration p4 or p'1) lies this far inside the stance sole's edge
   *  on the swing-foot side, m (30 mm: 39 mm from the sole centre for HRP-2's 138 mm sole); the
   *  single-support balance reference r~ takes the same y. With the waist above the sole centre
   *  the swing leg is spread sideways by the whole foot spacing: for the 50 x 200 mm box the front
   *  leg's hip-ankle distance at p4 was 0.604 m, beyond its 0.6 m reach with the knee at 15 deg,
   *  and in Phase 3 the rear leg rolled by 11.3 deg swung its shank's lateral faces 10.8 mm
   *  below the sagittal outline (the 1.74 mm 3D clearance of the 50 x 150 mm plan). Moving the
   *  waist towards the swing foot reduces both. 0: the waist above the stance sole's centre. */
  double single_support_com_margin = 0.03;
  /** Step 10 **decision**: how far the waist moves in x in the single-support phases, as a share
   *  of eq. (5)'s: p4.x = s * x_p4 and p'1.x = s_l - s * (s_l - x_p'1). 1 is the paper's
   *  simulation; smaller values give its experiment ("the waist moves little"), which is where
   *  step 13's p0 raise applies. In [0, 1]. */
  double waist_travel_scale = 1.0;
  /** Step 10 **decision**: the waist x at the start of Phase 3 (p'1), which the paper does not
   *  give. true: like eq. (5), s_l minus the mean of the two virtual obstacles' waist distances
   *  behind the front ankle, s_vo - x_p'1(vo) (when the lookup provides x_p'1); false (or no
   *  lookup function): the mirror image of Phase 1, s_l - x_p4. */
  bool phase3_start_from_table = true;

  /** Step 11 **decision**: the knee must be flexed at least this much, rad (15 deg, off the
   *  straight-knee singularity). Applied at the Phase 2 end configurations (step 11) and, so that
   *  the leg Jacobians stay well conditioned, at every waypoint. */
  double min_knee_flexion = 15.0 * 3.14159265358979323846 / 180.0;
  /** Step 11 **decision**: the waist is lowered by this much per failed IK check, m. */
  double waist_lowering_step = 0.005;
  /** Step 11: lowering stops (infeasible) below this waist height, m, or as soon as a knee
   *  would exceed its upper limit ("the height the knee bound allows"). */
  double min_waist_height = 0.30;
  /** Step 11 **decision** (ours): when the swing leg of Phase 1 or 3 leaves its joint limits
   *  (it folds too far: the hip flexes or the knee bends past its range), the waist starts
   *  waist_lowering_step higher, up to this much above eq. (5)'s (or initial_waist_height),
   *  before the step is shrunk: a higher waist unfolds the swing leg. 0 turns it off, m. */
  double swing_fold_max_raise = 0.05;
  /** Step 12 **decision** (ours): when the rear leg's shank comes too close to the obstacle —
   *  the stance leg of the approach, Phase 1 and Phase 2 (after step 13's p0 raise, for Phase 2)
   *  or the swing leg lifting off in Phase 3 — the waist starts waist_lowering_step higher, up to
   *  this much above eq. (5)'s (or initial_waist_height), before the step is shrunk: a higher
   *  waist straightens that knee and stands the shank up, away from the near face, where a
   *  shorter step (with eq. (3)) moves the obstacle toward the rear foot. Not once step 11 has
   *  lowered the waist below its start. 0 turns it off, m. */
  double shank_collision_max_raise = 0.03;

  /** Step 12 **decision**: the step shrinks by this much per failed check, m. */
  double step_reduction = 0.01;
  /** Step 12 **decision**: every leg part must stay this far from the obstacle rectangle in the
   *  sagittal plane (Euclidean; see the file doc), m: the verifier's default obstacle margin, so
   *  that accepted plans are meant to be certifiable in 3D; 0 gives the paper's touching test. */
  double sagittal_clearance = 0.01;
  /** Step 12 **decision** (ours): besides the profile's planar outline, the check poses every
   *  leg link's collision mesh (the model's, the verifier's geometry) with the 3D forward
   *  kinematics, projects it onto the world x-z plane and requires the projection to stay
   *  sagittal_clearance + sagittal_buffer away from the obstacle rectangle. The planar outline
   *  alone is not conservative for the 3D robot: measured on the bundled HRP-2's default
   *  50 x 150 mm plan, the thigh mesh is a 0.05-0.055 m stadium around the outline's hip-knee
   *  segment, the ankle-roll link (a 0.035 m cylinder) and the foot plate's top corners and ankle
   *  housing lie outside the foot triangle, and a leg rolled by beta about x (swing_foot_roll,
   *  the waist above the stance foot) lowers the shank's lateral faces (half-width 0.055 m) by
   *  0.055 sin(beta) below the outline; the left shank came within 1.74 mm of the box in 3D at
   *  t = 7.16 s where the outline claimed >= 10 mm. The projection is a lower bound of the 3D
   *  distance to a box that is wider than the robot (file doc of step_over_planner_meshes.cpp),
   *  so a plan that passes is clear of the obstacle in 3D at its waypoints. false: the outline
   *  only (the paper's test). */
  bool sagittal_meshes = true;
  /** Step 12 **decision** (ours): the mesh check's extra distance, m (0.5 mm): the waypoint check
   *  must leave room for the motion between waypoints, which the verifier's continuous-time
   *  certificate (distance > margin + motion bound) has to cover. */
  double sagittal_buffer = 0.0005;
  /** Step 12 **decision** (ours): a sagittal collision of the swing leg of Phase 1 (front) or
   *  Phase 3 (rear) first raises that foot's delta_z and delta'_z by this much, m, and retries
   *  the same step length; the step shrinks (and the raises reset) only when the raise reaches
   *  swing_max_raise. Shrinking the step mainly moves the obstacle relative to the feet (eq. (3));
   *  a swing shank sweeping the near top corner needs the foot higher. Every raise is logged.
   *  0 switches it off. */
  double swing_raise_step = 0.005;
  double swing_max_raise = 0.02;  ///< m, see swing_raise_step
  /** Step 10 **decision**: in Phase 3 the waist rises by this much while the rear foot lifts --
   *  p'2, p'3 and p'4 this far above the waist line, p'1 on it -- and the final double support
   *  starts from there. Lifting the hip lifts the rear knee, which otherwise sweeps low over the
   *  obstacle's near top edge as the rear foot leaves the floor behind the waist. m, 0: the
   *  constant-height waist of the method. The default: on the bundled HRP-2 the 50 x 150 mm box
   *  plans and certifies with 0.05 to 0.08 (0.02 leaves the rear shank 6.8 mm from the box in
   *  3D, 0.10 finds no plan); 0.06 is inside that range. */
  double phase3_waist_lift = 0.06;
  /** Step 10 **decision**: the Phase-3 waist lift rises with the rear ankle as it leaves the
   *  floor (liftFollowingAnkle(): the hip no faster than the ankle, the full lift soon after
   *  half of it) instead of along the equal-ratio spline through p'1..p'4, which reaches the
   *  lift only at p'2. The rear knee passes under the hip just after lift-off, over the
   *  obstacle, and its height there is the hip's height less about the thigh length; the
   *  spline's hip is still near the waist line at that moment. Falls back to the spline when
   *  liftFollowingAnkle() finds no fit. false: the spline. */
  bool phase3_lift_follows_foot = true;
  /** Step 10 extension, **our decision** (the paper's waist keeps its orientation): the pelvis
   *  turns about the vertical by this angle during Phase 1, so that the swing leg's hip leads
   *  and the stance leg's hip trails (rest-to-rest quintic from 0 at p1 to the full angle at
   *  p4), holds it through Phase 2 and turns back over Phase 3 (full angle at p'1, 0 at p'4).
   *  The hip yaw joints keep the feet pointing along x. With the hips 2a apart it moves each
   *  hip a sin(yaw) along x: the front foot comes within reach of a higher waist at p4 and the
   *  stance knee stays further behind the obstacle. rad, in [0, pi/4]; 0: off (the paper's).
   *  The default 15 deg: on the bundled HRP-2 the highest box planned (and certified) at each
   *  depth is the same or higher than with 0 (10 mm deep: 140 -> 150 mm, 20 mm deep: 165 ->
   *  185 mm); 20 deg loses 5 mm at 100 mm depth; on HRP-4C 50 x 70 and 50 x 80 mm plan. */
  double waist_yaw = 15.0 * 3.14159265358979323846 / 180.0;
  /** The mirror for Phase 1, **decision**: p1, p2 and p3 this far above the waist line, p4 on
   *  it (the initial double support ends there). A higher waist straightens the stance (rear)
   *  leg, whose knee otherwise leans over the obstacle's near top edge. m, 0: off. */
  double phase1_waist_lift = 0.0;
  /** Step 12 **decision**: add the knee-ankle segment to the shank outline (the profile's shank
   *  polygon ends above the ankle and would let an obstacle corner through the gap). */
  bool close_shank_gap = true;
  /** Step 12 **decision**: the swing foot's outline may dip this far below the floor, m (rounding
   *  only: it rests on the floor at lift-off and touch-down). */
  double floor_tolerance = 1e-6;

  /** Step 13 **decision**: when to try the p0 raise. */
  P0Policy p0_policy = P0Policy::WhenWaistMovesLittle;
  /** Step 13 **decision**: "the waist moves little" means both |p1 p4| and |p'1 p'4| are at most
   *  this, m. */
  double p0_travel_threshold = 0.10;
  double p0_raise_step = 0.005;  ///< Step 13 **decision**: p0 is raised in steps of this, m
  double p0_max_raise = 0.15;    ///< Step 13: give up the raise above this, m
  P0WaistOptions p0;             ///< Step 13: when p0 is passed (half-way by default)

  /** Step 15: the resolved momentum control (gain k = 10 1/s by default). The reference r~ is
   *  the centre of the current support polygon: the stance sole's centre in single support; in
   *  a double-support part it moves (rest-to-rest) from the centre of the previous support to the
   *  next one: approach from the initial CoM to the rear sole, Phase 2 from the rear sole to the
   *  front sole, settle from the front sole to the middle of both soles (**decision**). */
  UpperBodyBalanceOptions balance;
  /** Step 15 **decision** (ours): the resolved momentum control moves only the profile's
   *  upper-body joints whose axis is the waist's y axis in the model's zero configuration (the
   *  pitch joints: chest pitch, shoulder pitch, elbow, wrist pitch); roll and yaw joints keep the
   *  standing posture. Measured on the bundled HRP-2's default 50 x 150 mm plan with all joints
   *  free, the controller, chasing the sole centre, drove the right shoulder roll to its
   *  adduction limit (+9 deg from -10 deg) and the chest yaw and pitch to their 30 deg deviation
   *  bounds: the right hand and wrist touched the lifting right thigh (RARM_LINK5/6 vs RLEG_LINK2,
   *  distance 0 from t = 1.65 s) and the right forearm and elbow the waist (RARM_LINK3/4 vs BODY,
   *  distance 0 over t = 6.0-7.5 s). Pitch joints move the arms in planes parallel to the body's
   *  sides, so they do not swing an arm across the torso or a thigh; the lateral CoM shift comes
   *  from the waist. The planner checks the upper body's clearance at every waypoint
   *  (self_clearance). false: every joint of the profile's list. */
  bool balance_pitch_joints_only = true;
  /** Step 15 **decision** (ours): every pair of links of which at least one is moved by the
   *  upper-body joints (and that the profile does not exclude) must keep this distance at every
   *  waypoint, measured as a lower bound (separating axis of the links' collision mesh vertex
   *  hulls), m: the verifier's default self margin 5 mm plus 3 mm for the motion between
   *  waypoints. A violation fails the attempt. 0 switches the check off. */
  double self_clearance = 0.008;
  /** Step 15 **decision**: the upper-body joint trajectories from the resolved momentum control
   *  are smoothed by a moving average of this width, s, applied twice (a triangular window twice
   *  as wide; 0 switches it off). The controller's steps change speed abruptly when joints reach
   *  their boxes, and the multibody ZMP follows the accelerations; the CoM check runs on the
   *  smoothed motion. */
  double upper_body_smoothing = 0.2;
  /** The CoM ground projection must stay this far inside the support polygon at every waypoint,
   *  m (**decision**: 5 mm, a buffer for the motion between waypoints). */
  double balance_margin = 0.005;

  int max_attempts = 500;  ///< safety bound on step-length / waist / p0 iterations

  /** Start from this step length instead of eq. (2)'s, m (NaN: eq. (2)); the planner still
   *  shrinks it when its own checks fail. Used by repair() (verify/repair.h) and for studies. */
  double initial_step_length = std::numeric_limits<double>::quiet_NaN();
  /** Start from this waist height instead of eq. (5)'s, m (NaN: eq. (5)); step 11 still lowers
   *  it when a leg cannot reach. */
  double initial_waist_height = std::numeric_limits<double>::quiet_NaN();
};

/** @throws std::invalid_argument ("validateStepOverOptions(): ...", naming the field and the
 *  value) on a non-finite, non-positive duration or period, lambda outside [0, 1], a negative
 *  margin, step, tolerance or threshold, waist_travel_scale outside [0, 1], a non-positive
 *  attempt bound, or invalid balance options. */
void validateStepOverOptions(const StepOverOptions& options);

/** Start and end times of the five parts, s. */
struct PhaseTimes {
  double approach_start = 0, phase1_start = 0, phase2_start = 0, phase3_start = 0, settle_start = 0,
         end = 0;
};

/** The planned trajectories (sagittal foot curves, waist curves), for inspection and tests.
 *  Times in s, positions in m (world), angles rad. */
struct StepOverTrajectories {
  PhaseTimes times;
  FootTrajectory front_foot;  ///< Phase 1 swing foot (the ankle in x-z; y stays at foot_y[0])
  FootTrajectory rear_foot;   ///< Phase 3 swing foot
  /** y of the front and rear feet (sole frame origin), m, constant. */
  double front_foot_y = 0, rear_foot_y = 0;
  WaistTrajectory approach, phase1, phase2, phase3, settle;  ///< p_WB(t) per part
};

/** The numbers the planner derived, for the report (m, rad). */
struct StepOverSummary {
  double h_max = 0;  ///< h_max(w) from the lookup
  double w_max = 0;  ///< w_max(h) from the lookup (VO2's depth)
  double s_vo1 = 0, s_vo2 = 0;
  double step_length_eq2 = 0;                           ///< s_l of eq. (2), before any shrinking
  double height_ratio = 0;                              ///< r_h = h / h_max
  Eigen::Vector2d waist_vo1 = Eigen::Vector2d::Zero();  ///< (x, z) end of Phase 1, VO1
  Eigen::Vector2d waist_vo2 = Eigen::Vector2d::Zero();  ///< (x, z) end of Phase 1, VO2
  double waist_height_eq5 = 0;                          ///< z_p4 of eq. (5)
  double waist_height = 0;  ///< the planned waist height (after step 11's lowering)
  double p0_raise = 0;      ///< how far p0 was raised above the waist line (0: no p0)
  bool p0_used = false;
  /** Front (Phase 1) and rear (Phase 3) foot: sole-angle limits from the IK (step 7). */
  double front_alpha2_min = 0, front_alpha3_max = 0, rear_alpha2_min = 0, rear_alpha3_max = 0;
  int front_sole_iterations = 0, rear_sole_iterations = 0;
  bool front_f3_moved = false, rear_f3_moved = false;  ///< clamped or moved back (step 8)
  int attempts = 0;                                    ///< log entries
  // Over the final plan's waypoints:
  double min_sagittal_clearance = 0;  ///< smallest leg-obstacle distance in x-z (unenlarged), m
  /** smallest x-z distance of the projected leg collision meshes from the obstacle, m (inf when
   *  sagittal_meshes is off) */
  double min_mesh_clearance = 0;
  double min_com_margin = 0;  ///< smallest CoM margin inside the support polygon, m
  /** smallest lower bound of the upper-body self clearance (self_clearance), m (inf when off);
   *  the bounds are refined only up to self_clearance, so a value >= self_clearance means "at
   *  least this" */
  double min_self_clearance = 0;
  double min_knee_flexion = 0;       ///< smallest knee angle of either leg, rad
  double max_joint_speed_ratio = 0;  ///< largest |qdot| / velocity limit over joints with one
};

/** The planner's answer: a plan, or why there is none. Infeasibility is a result, not an
 *  exception. */
struct PlanResult {
  bool feasible = false;
  std::string reason;            ///< why infeasible (empty when feasible)
  std::optional<Plan> plan;      ///< set when feasible
  std::vector<PlanAttempt> log;  ///< every attempt: what was tried, what failed, what changed
  StepOverSummary summary;       ///< as far as the planner got
  std::optional<StepOverTrajectories> trajectories;  ///< the final attempt's, when feasible
};

/** Plans the step over `obstacle` (method.md steps 1-15; file doc).
 *  @throws std::invalid_argument on an invalid obstacle, options or lookup, or a profile whose
 *  legs the planner cannot use (not six joints: hip yaw, roll, pitch, knee, ankle pitch, roll);
 *  std::runtime_error when a lookup function throws for an input inside its declared range (a
 *  broken table). An infeasible obstacle is not an error: the result says why. */
PlanResult planStepOver(const Obstacle& obstacle, const RobotModel& model,
                        const RobotProfile& profile, const FeasibilityLookup& lookup,
                        const StepOverOptions& options = {});

/** The planner's generator string ("clearstep-planner 0.1.0 (Guan-Neo-Yokoi step-over)"). */
std::string stepOverGeneratorName();

/** Options of checkStepOverPlan(). */
struct StepOverCheckOptions {
  double sample_period = 0.001;      ///< s
  double sagittal_clearance = 0.01;  ///< m, as StepOverOptions::sagittal_clearance
  bool close_shank_gap = true;       ///< as StepOverOptions::close_shank_gap
  /** as StepOverOptions::sagittal_meshes: the projected collision meshes must also stay
   *  sagittal_clearance away (no buffer here: this is the measurement), and the swing foot
   *  mesh above the floor */
  bool sagittal_meshes = true;
  double floor_tolerance = 1e-6;  ///< m
  double balance_margin = 0.0;    ///< m
};

/** One sample where a check failed. */
struct StepOverCheckFailure {
  double t = 0;       ///< s
  std::string check;  ///< "sagittal", "floor", "balance"
  std::string part;   ///< "right shank", ... or the support ("left")
  double amount = 0;  ///< floor: depth below the floor; balance: margin (negative); sagittal: the
                      ///< mesh distance (0 for the outline), m
};

/** Result of checkStepOverPlan(). */
struct StepOverChecks {
  std::size_t samples = 0;
  std::vector<StepOverCheckFailure> failures;  ///< at most 100, in time order
  std::size_t failure_count = 0;               ///< all of them
  double min_sagittal_clearance = 0;  ///< smallest leg-obstacle distance in x-z, m (unenlarged)
  double min_mesh_clearance = 0;      ///< the same for the projected leg meshes, m (inf when off)
  double min_com_margin = 0;          ///< smallest CoM margin in the support polygon, m
  double min_swing_height = 0;        ///< lowest point of a non-stance foot outline, m
  bool ok() const { return failure_count == 0; }
};

/** Re-runs the planner's sagittal, floor and balance checks on a plan (a product of
 *  planStepOver() or any plan recording its obstacle and obstacle_x) at `sample_period`, from
 *  the Plan's own interpolation and full-model forward kinematics. Support (which feet are on the
 *  floor, and so which may touch it) is the plan's support intervals.
 *  @throws std::invalid_argument when the plan records no obstacle or obstacle_x, its joints
 *  are not the model's, or the options are invalid. */
StepOverChecks checkStepOverPlan(const Plan& plan, const RobotModel& model,
                                 const RobotProfile& profile,
                                 const StepOverCheckOptions& options = {});

}  // namespace clearstep
