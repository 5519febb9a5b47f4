#pragma once
/** @file The feasibility analysis (method.md, "Feasibility"): for each obstacle depth w, the
 * largest obstacle height h_max(w) the robot can step over, with the step length s(w), the
 * obstacle distance x_o(w) and the end-of-Phase-1 waist position of that maximal obstacle, and
 * the table ("database") the planner reads, with its JSON file format.
 *
 * ## Frame and robot
 *
 * Sagittal plane x-z of the world (x forward, z up, floor z = 0, x = 0 the initial ankle x of
 * both feet). The obstacle is the rectangle R = [x_o, x_o + w] x [0, h]. The robot is reduced to
 * its sagittal legs (SagittalRobotModel, built from the URDF and the profile): per leg the three
 * pitch joints (hip pitch, knee, ankle pitch) with the model's joint ranges, the hip at the
 * waist, the profile's outline (thigh segment, shank polygon, foot triangle ankle-toe-heel) and
 * the model's link masses lumped into four rigid bodies (the waist with everything rigid to it,
 * thigh, shank, foot). The waist stays upright; hip yaw/roll and ankle roll stay at 0; the
 * upper body stays in the profile's standing posture. The lead leg (profile right leg) steps
 * first; the other is the rear leg.
 *
 * ## The models (one configuration set per phase; "snapshots")
 *
 * Shared variables (all phases): h (the objective, maximised), the step length s (the front
 * foot lands flat at ankle (s, h_f); both feet start flat at ankle (0, h_f); in Phase 3 the rear
 * foot lands beside the front one, at s), the obstacle's near face x_o, parametrised as
 * x_o = d1 + g + r (s - w - d1 - d2 - 2 g), r in [0, 1], g = clearance + 1 um (the obstacle
 * between the rear toe and the front heel), one waist height z for the whole motion (the planner's
 * constant-height waist), the waist x at the end of Phase 1, x_p4 = a s, and at the start of Phase
 * 3, x_p1' = x_p4 + c (s - x_p4), a, c in [0, 1], and the raise D >= 0 of the waist in the middle
 * of Phase 2 (the planner's p0, method.md step 13): z + D 16 t^2 (1 - t)^2 at progress t. For each
 * swing phase and each crossing offset dx_k (FeasibilityOptions::crossing_offsets), a crossing
 * snapshot with its own variables: the waist x (a fraction b_k of the remaining way along the
 * phase's waist segment, so the waist moves forward monotonically), the swing ankle height z_k and
 * the swing sole angle alpha_k; the swing ankle x is fixed at the obstacle centre plus dx_k, x_o +
 * w/2 + dx_k (by continuity, every swing motion from behind to in front of the obstacle passes that
 * x).
 *
 * Snapshots (waist (x, z); stance feet flat on the floor):
 * - Phase 1, rear-leg stance, the front foot passes over the obstacle:
 *   "phase1_start" waist (0, z), both feet at 0; "phase1_crossing_k" waist between 0 and x_p4,
 *   rear foot at 0, front ankle at (x_o + w/2 + dx_k, z_k), sole angle alpha_k; CoM over the
 *   rear sole.
 * - Phase 2, double support straddling the obstacle, both feet flat on either side:
 *   "phase2_start" (= the end of Phase 1) waist (x_p4, z), CoM still over the rear sole;
 *   "phase2_sample_j" waist x evenly between x_p4 and x_p1', height raised by the D profile, CoM
 *   inside the hull of both soles;
 *   "phase2_end" waist (x_p1', z), CoM over the front sole.
 * - Phase 3, front-leg stance, the rear foot passes over: "phase3_crossing_k" waist between
 *   x_p1' and s, front foot at s, rear ankle at (x_o + w/2 + dx_k, z_k), alpha_k; CoM over the
 *   front sole; "phase3_end" waist (s, z), both feet at s.
 *
 * Joint angles are not free variables: each leg's (hip pitch, knee, ankle pitch) follow from the
 * waist, the ankle and the sole angle by the closed-form planar inverse kinematics (knee-flexed
 * branch), which turns the paper's kinematic equality constraints into eliminations.
 *
 * Constraints of every snapshot, each written g <= 0:
 * - joint ranges: for each leg joint, lower + 1e-6 <= q <= upper - 1e-6 (rad), the knee's lower
 *   bound raised to FeasibilityOptions::min_knee_flexion; reach: the hip-ankle distance within
 *   the leg's range (m);
 * - static balance: the sagittal CoM x (all link masses, exact for the sagittal projection of
 *   the model's mass distribution) inside the supporting sole(s): [x_a - d2, x_a + d1] around
 *   the stance ankle x_a (or the hull [-d2, s + d1] of both soles), shrunk by balance_margin;
 * - collision-free: for each leg part P (thigh segment, the shank polygon split into triangles,
 *   the knee-ankle segment when close_shank_gap, the foot triangle) the separation
 *   sep(P, R) >= clearance, where sep is the separating-axis value
 *   max over the edge normals n of P and R of [min_{q in R} n.q - max_{p in P} n.p]: > 0 exactly
 *   when P and R are disjoint, the true distance or a lower bound of it, minus the penetration
 *   depth when they overlap. Along an edge a->b of P the gap is
 *   min_{q in R} signedArea2(b, a, q) / |b - a| (P counter-clockwise): the paper's signed triangle
 * areas between the leg's outline edges and the obstacle's vertices (and the obstacle's edges and
 * the leg's vertices), normalised to a length so that the constraint is continuous and in metres;
 * - the swing leg stays above the floor (lowest outline point z >= 0).
 *
 * Phase models: Phase 1 = phase1_start, phase1_crossing_k, phase2_start; Phase 2 =
 * phase2_start, phase2_sample_j, phase2_end; Phase 3 = phase2_end, phase3_crossing_k,
 * phase3_end. The integrated model (all snapshots together) gives h_max: it is the paper's
 * "minimum of the phase optima" with the phases sharing the obstacle position, the step length
 * and the waist height, so that the row describes one consistent motion; each phase solved on
 * its own (FeasibilityRow::phase_h_max) is an upper bound of it.
 *
 * ## Solver
 *
 * NLopt, in two stages per model, repeated global_restarts times with different seeds, run k
 * with the waist height confined to the k-th of global_restarts equal bands of its range:
 * - global (default GN_ISRES; GN_CRS2_LM, GN_ESCH, GN_DIRECT_L accepted): h is eliminated and
 *   the configuration variables maximise a **penalty** objective: the height the configuration
 *   clears (the lowest point of the outline within the obstacle's x-slab, over all snapshots)
 *   minus 10 x the sum of the non-collision constraint excesses (rad and m). With ISRES's own
 *   constraint handling instead, one run in three (w = 0.05 m, 10^5 evaluations) found no
 *   feasible point at all -- the feasible set is thin (knees at their bound); the penalty form
 *   reached the same optimum from every seed and algorithm tried at that depth;
 * - local polish (LN_COBYLA) of the global point on the model as written above (h a variable,
 *   every constraint an NLopt inequality constraint).
 * The best certified point of all runs is kept. Certification: the largest h for which the
 * final configuration's outline misses the rectangle is computed exactly from the outline
 * (lowest point of each part within the obstacle's x-slab), h_max is set 1e-7 m below it if the
 * optimiser's h was not already, and the exact predicates (polygonIntersectsRect,
 * segmentIntersectsRect, Arithmetic::Exact) confirm it; every other constraint is re-checked
 * with the real limits (the optimiser works 1e-6 inside them). A depth with no certified
 * configuration is an error.
 *
 * Monotone repair: a solution for depth w stays feasible for any w' < w (the smaller obstacle,
 * centred at the same x, lies inside the larger one; nothing else depends on w), so after all
 * depths are solved independently, from the deepest down, a row whose h_max is below that of the
 * next deeper row is re-polished from the deeper row's (transformed, feasible) solution and the
 * better one kept (FeasibilityRow::repaired). h_max is then non-increasing in w by construction.
 *
 * Results do not depend on the number of threads: each depth uses a seed derived from
 * FeasibilityOptions::seed and the depth's value, NLopt's random state is thread-local, and the
 * repair is sequential.
 *
 * ## File format (JSON, "clearstep-feasibility/1")
 *
 * An object: `schema`; `robot` (URDF robot name); `generator`; `options` (every
 * FeasibilityOptions field but `jobs`, same names); `sagittal_model` (the SagittalRobotModel the
 * table was computed for, for provenance); `rows`: an array of objects with the FeasibilityRow
 * fields (same names, metres and radians; `snapshots` an array of objects with the
 * FeasibilitySnapshot fields; points as [x, z]). Depths strictly increasing. See
 * meshes/hrp2/README-feasibility.md.
 */
#include <clearstep/geometry/predicates.h>
#include <clearstep/geometry/profile.h>
#include <clearstep/geometry/robot_model.h>

#include <Eigen/Core>

#include <array>
#include <functional>
#include <string>
#include <vector>

namespace clearstep {

/** A rigid body of the sagittal leg model: mass and centre of mass in its body frame. */
struct SagittalBody {
  double mass = 0;                ///< kg
  Point2 p_BCm = Point2::Zero();  ///< CoM (x, z) in the body frame (zero-posture axes), m
};

/** One leg reduced to the sagittal plane: three pitch joints, the profile outline in the joint
 *  frames, the masses of the links moved by each joint. Angles: the planar rotation of a body is
 *  sign * q (q the model's joint value); a positive planar angle turns x towards -z (toe down),
 *  so with sign +1 hip pitch < 0 swings the thigh forward, knee > 0 flexes, ankle pitch > 0
 *  points the toe down (hrp2.md). Body frames are the pitch joint frames at zero posture. */
struct SagittalLegModel {
  std::string name;                   ///< profile leg name, "right" or "left"
  std::array<std::string, 3> joints;  ///< hip pitch, knee, ankle pitch joint names
  std::array<double, 3> sign{};       ///< +1 when the joint axis is +y at zero posture, -1 for -y
  std::array<double, 3> lower{};      ///< joint position limits (model q), rad
  std::array<double, 3> upper{};      ///< rad
  Point2 p_WH = Point2::Zero();       ///< hip pitch joint in the waist frame, (x, z), m
  Point2 p_HK = Point2::Zero();       ///< knee joint in the hip body frame, m
  Point2 p_KA = Point2::Zero();       ///< ankle pitch joint in the knee body frame, m
  Point2 p_AS = Point2::Zero();       ///< sole origin (profile sole frame) in the ankle frame, m
  std::vector<Point2> thigh;          ///< profile thigh outline in the hip body frame, m
  std::vector<Point2> shank;          ///< profile shank polygon in the knee body frame, m
  std::vector<Point2> foot;           ///< profile foot triangle in the ankle body frame, m
  SagittalBody thigh_body, shank_body, foot_body;  ///< links moved by hip pitch, knee, ankle
};

/** The robot in the sagittal plane. */
struct SagittalRobotModel {
  std::string robot_name;
  SagittalLegModel lead;    ///< the leg that steps first (front leg), the profile's right leg
  SagittalLegModel rear;    ///< the other leg
  SagittalBody waist_body;  ///< every link rigid to the waist (upper body in standing posture,
                            ///< hip yaw/roll links), CoM in the waist frame, m
  double total_mass = 0;    ///< kg
  double toe_length = 0;    ///< d1, m
  double heel_length = 0;   ///< d2, m
  double ankle_height = 0;  ///< h_f, m
};

/** Builds the sagittal model from a URDF model and its profile: the three joints of each leg
 *  whose axis is +-y at zero posture, their positions and limits, the outline frames and the
 *  link masses (each link joins the body of its nearest ancestor pitch joint, or the waist).
 *  @throws std::invalid_argument naming the leg when it does not have exactly three pitch
 *  joints, a joint has no position limits, an outline frame is rotated off the sagittal plane at
 *  zero posture, or the foot sizes are not positive. */
SagittalRobotModel makeSagittalRobotModel(const RobotModel& model, const RobotProfile& profile);

/** Settings of the analysis; all are written into the table (except `jobs`). */
struct FeasibilityOptions {
  /** Obstacle depths w, m, strictly increasing, each in (0, 1]. Default 0.01 to 0.30 by 0.01. */
  std::vector<double> depths = defaultDepths();
  /** NLopt global algorithm of the penalty stage (name as in NLopt without "NLOPT_"):
   *  GN_ISRES, GN_CRS2_LM, GN_ESCH or GN_DIRECT_L. */
  std::string global_algorithm = "GN_ISRES";
  /** NLopt local algorithm for the polish: LN_COBYLA (derivative-free, inequality
   *  constraints). */
  std::string local_algorithm = "LN_COBYLA";
  int global_evaluations = 20000;  ///< per global run
  /** Global runs per model, seeds mix(seed_w + k); run k searches the k-th of global_restarts
   *  equal bands of the waist height range (the crouched long-step and the upright short-step
   *  optima are separate basins). */
  int global_restarts = 6;
  /** Population of the global method (ISRES, CRS2, ESCH); 0: NLopt's default (20 (n + 1) for
   *  ISRES: too many generations lost for these budgets). */
  int global_population = 60;
  int local_evaluations = 3000;   ///< per local polish (one per global run)
  double local_xtol_rel = 1e-10;  ///< relative x tolerance of the polish
  unsigned seed = 20050802;       ///< base seed; depth w uses seed ^ hash(round(w / 1 um))
  /** **Decision:** required separation of every leg part from the obstacle, m (0: touching is
   *  the limit, as in the paper's model). */
  double clearance = 0.0;
  /** **Decision:** the CoM must be this far inside the supporting sole(s), m. */
  double balance_margin = 0.0;
  /** **Decision:** lower bound of the knee flexion in every snapshot, rad (method.md step 11:
   *  15 deg, off the straight-knee singularity); the joint range's own lower bound if larger. */
  double min_knee_flexion = 15.0 * 3.14159265358979323846 / 180.0;
  /** Waist positions checked inside Phase 2, evenly spaced between its two ends. */
  int phase2_samples = 3;
  /** Swing ankle x offsets of the crossing snapshots from the obstacle's centre x_o + w/2, m,
   *  one snapshot per offset in each swing phase, in increasing order (fixed lengths, not
   *  fractions of w, so that a solution for w maps to one for w' < w). */
  std::vector<double> crossing_offsets = {0.0};
  /** **Decision:** add the knee-ankle segment to the shank outline: the profile's shank polygon
   *  ends about 5 cm above the ankle and the foot triangle starts at it, so the outline alone
   *  would let an obstacle corner through the gap. */
  bool close_shank_gap = true;
  /** Also solve each phase on its own (FeasibilityRow::phase_h_max; 3 more optimisations). */
  bool solve_phases_separately = true;
  /** Threads over depths; 0: std::thread::hardware_concurrency(). Not recorded: results do not
   *  depend on it. */
  int jobs = 0;

  /** 0.01, 0.02, ..., 0.30 m. */
  static std::vector<double> defaultDepths();
};

/** @throws std::invalid_argument ("validateFeasibilityOptions(): ...", naming the field and
 *  the value) on an empty or non-increasing depth grid, a depth outside (0, 1], an unknown or
 *  unsuitable NLopt algorithm name, a non-positive budget, a negative margin, an offset
 *  larger than 0.5 m in magnitude or not increasing. */
void validateFeasibilityOptions(const FeasibilityOptions& options);

/** Which foot supports the robot in a snapshot. */
enum class SnapshotSupport { Rear, Front, Both };

/** "rear", "front", "both". */
const char* toString(SnapshotSupport support);

/** One checked configuration of a row's solution. Joint angles are model joint values (rad) of
 *  the SagittalLegModel joints (hip pitch, knee, ankle pitch); everything else at 0 for the legs
 *  and at the standing posture for the upper body. */
struct FeasibilitySnapshot {
  std::string name;  ///< "phase1_start", "phase1_crossing_0", ... (see file doc)
  int phase = 0;     ///< 1, 2 or 3
  SnapshotSupport support = SnapshotSupport::Both;
  Point2 p_W_waist = Point2::Zero();       ///< waist origin (x, z) in the world, m
  std::array<double, 3> q_lead{};          ///< lead (front) leg: hip pitch, knee, ankle pitch, rad
  std::array<double, 3> q_rear{};          ///< rear leg, rad
  Point2 p_W_lead_ankle = Point2::Zero();  ///< lead ankle (x, z), m
  Point2 p_W_rear_ankle = Point2::Zero();  ///< rear ankle (x, z), m
  double lead_sole_angle = 0;              ///< rad, toe-down > 0
  double rear_sole_angle = 0;              ///< rad
  double com_x = 0;                        ///< sagittal CoM x, m, world
  double support_min_x = 0;                ///< support interval [min, max] the CoM must lie in, m
  double support_max_x = 0;                ///< (before balance_margin)
  /** Smallest separation sep(P, R) of any leg part from the obstacle rectangle of height h_max,
   *  m (the separating-axis value: >= 0 means clear). */
  double clearance = 0;
  /** How much higher the obstacle could be for this snapshot alone: the lowest point of its
   *  legs within the obstacle's x-slab (minus clearance) minus h_max, m; +inf (null in the
   *  file) when no part is above the slab. */
  double height_margin = 0;
};

/** The maximal obstacle of one depth and its motion. */
struct FeasibilityRow {
  double depth = 0;                 ///< w, m
  double h_max = 0;                 ///< largest height, m (certified: the snapshots clear it)
  double step_length = 0;           ///< s, m: the front ankle lands at (s, h_f)
  double obstacle_distance = 0;     ///< x_o, m: the obstacle's near face (rear ankle at x = 0)
  double waist_x_end_phase1 = 0;    ///< x_p4, m, world
  double waist_z_end_phase1 = 0;    ///< waist height z (constant over the motion), m
  double waist_x_start_phase3 = 0;  ///< x_p1', m, world
  /** Phase (1..3) owning the snapshot with the smallest height margin: the phase that stops h
   *  from growing. */
  int binding_phase = 0;
  /** Smallest height margin among each phase's own snapshots (phase 1: start and crossings;
   *  phase 2: its start, samples and end; phase 3: crossings and end), m; +inf (null) when none
   *  of them is above the obstacle. */
  std::array<double, 3> phase_height_margin{};
  /** Each phase's model solved on its own, m (upper bounds of h_max; NaN when not computed). */
  std::array<double, 3> phase_h_max{};
  double h_independent = 0;  ///< h_max of this depth's own optimisation, before the repair, m
  bool repaired = false;     ///< h_max comes from the deeper neighbour's solution (see file doc)
  long evaluations = 0;      ///< model evaluations spent on this depth (all stages)
  std::vector<FeasibilitySnapshot> snapshots;
};

/** The feasibility database: rows on the depth grid with piecewise-linear interpolation. */
struct FeasibilityTable {
  std::string robot_name;
  std::string generator;  ///< what produced it ("clearstep feasibility 0.1.0")
  FeasibilityOptions options;
  SagittalRobotModel sagittal_model;
  std::vector<FeasibilityRow> rows;  ///< depths strictly increasing

  /** h_max(w), m, linear between grid depths (exact at them).
   *  @throws std::invalid_argument when w is not finite or outside [first, last] depth, or the
   *  table is empty. */
  double hMax(double w) const;
  /** s(w), m; same rules. */
  double stepLength(double w) const;
  /** x_o(w), m; same rules. */
  double obstacleDistance(double w) const;
  /** The waist (x, z) at the end of Phase 1, m; same rules. */
  Eigen::Vector2d waistEndPhase1(double w) const;
  /** w_max(h), m: the largest depth whose interpolated h_max is >= h (the monotone inverse of
   *  hMax; on a plateau, its deep end). Returns the last depth when h <= h_max(last depth): the
   *  table knows nothing deeper (see coversHeight()).
   *  @throws std::invalid_argument when h is not finite, h <= 0, or h > h_max(first depth)
   *  (no depth of the table allows it), or the table is empty. */
  double wMax(double h) const;
  /** True when h > h_max(last depth), i.e. wMax(h) is an interior value, not the clamp. */
  bool coversHeight(double h) const;
};

/** Progress of computeFeasibility(). */
struct FeasibilityProgress {
  int completed = 0;  ///< depths finished (first pass)
  int total = 0;      ///< depths to do
  double depth = 0;   ///< the depth just finished, m
  double h_max = 0;   ///< its (first-pass) h_max, m
};

/** Called after each depth, under a lock, from a worker thread. */
using FeasibilityProgressCallback = std::function<void(const FeasibilityProgress&)>;

/** Runs the analysis (file doc) over options.depths.
 *  @throws std::invalid_argument on invalid options or a robot that makeSagittalRobotModel()
 *  refuses; std::runtime_error ("computeFeasibility(): depth 0.3 m: no configuration ...") when
 *  no certified configuration is found for a depth. */
FeasibilityTable computeFeasibility(const RobotModel& model, const RobotProfile& profile,
                                    const FeasibilityOptions& options = {},
                                    const FeasibilityProgressCallback& progress = {});

/** The table as JSON text (format in the file doc; doubles in shortest round-trip form, so
 *  parseFeasibilityJson(feasibilityToJson(t)) reproduces every number). */
std::string feasibilityToJson(const FeasibilityTable& table);

/** Parses table JSON; `label` names the source in messages.
 *  @throws std::invalid_argument ("parseFeasibilityJson(): LABEL: field 'rows[3].h_max' ...",
 *  naming the field and the value): not JSON, wrong schema, missing or mistyped field,
 *  non-finite number, non-increasing depths, h_max <= 0, invalid options. */
FeasibilityTable parseFeasibilityJson(const std::string& text, const std::string& label);

/** Reads a table file. @throws std::runtime_error ("readFeasibilityTable(): PATH: ...") when it
 *  cannot be read; std::invalid_argument as parseFeasibilityJson(), the message starting with
 *  "readFeasibilityTable(): PATH: ". */
FeasibilityTable readFeasibilityTable(const std::string& path);

/** Writes a table file atomically (writeFileAtomically()). @throws std::runtime_error naming
 *  the path. */
void writeFeasibilityTable(const FeasibilityTable& table, const std::string& path);

}  // namespace clearstep
