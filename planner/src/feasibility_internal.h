#pragma once
// Private to the feasibility analysis: planar leg kinematics, the leg outline as convex pieces,
// the separating-axis measure, and the optimisation model (variables, snapshots, constraints).
#include <clearstep/planner/feasibility.h>

#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace clearstep::detail {

/** Planar rotation of a body by theta (rad): x towards -z for theta > 0 (rotation about +y). */
inline Point2 rotate(double theta, const Point2& p) {
  const double c = std::cos(theta), s = std::sin(theta);
  return {p.x() * c + p.y() * s, -p.x() * s + p.y() * c};
}

/** Inner margins of the optimiser's joint, balance, reach and floor constraints (rad or m), so
 *  that its accepted points satisfy the real limits strictly. */
inline constexpr double kInnerMargin = 1e-6;

/** The certified h_max sits this far below the exact limit of its configuration, m. */
inline constexpr double kCertifyMargin = 1e-7;

/** The obstacle stays this far (plus clearance) from the stance feet's toe and heel, m: the
 *  exact predicates count touching as a collision. */
inline constexpr double kFootGap = 1e-6;

/** A leg configuration from the planar inverse kinematics. */
struct PlanarLegPose {
  Point2 hip = Point2::Zero(), knee = Point2::Zero(), ankle = Point2::Zero();
  std::array<double, 3> theta{};  ///< planar body angles of thigh, shank, foot, rad
  std::array<double, 3> cos_theta{}, sin_theta{};  ///< their cosines and sines
  std::array<double, 3> q{};                       ///< model joint values, rad
  double joint_violation = 0;  ///< max over joints of the excess beyond the (tightened) range
  double reach_violation = 0;  ///< m beyond the reachable hip-ankle distance, else <= 0
};

/** Closed-form planar IK: hip at waist + p_WH, ankle at `ankle`, foot body angle `alpha`;
 *  knee-forward branch. Violations are continuous (the cosines are clamped, the reach excess
 *  reported). `knee_min` is the minimum relative knee angle theta_shank - theta_thigh, rad;
 *  `margin` tightens every range. */
PlanarLegPose planarLegIk(const SagittalLegModel& leg, const Point2& waist, const Point2& ankle,
                          double alpha, double knee_min, double margin);

/** Planar FK from model joint values (used by the certification and the tests' cross-check). */
PlanarLegPose planarLegFk(const SagittalLegModel& leg, const Point2& waist,
                          const std::array<double, 3>& q);

/** The obstacle rectangle [x0, x1] x [0, h]. */
struct Box {
  double x0 = 0, x1 = 0, h = 0;
};

/** A convex piece of a leg outline in its body frame: a segment (2 points) or a convex polygon
 *  (>= 3 points, counter-clockwise). */
struct OutlinePiece {
  int body = 0;                ///< 0 thigh (hip frame), 1 shank (knee frame), 2 foot (ankle)
  int part = 0;                ///< index into LegOutline::parts (for the exact re-check)
  std::vector<Point2> points;  ///< body frame, m
  /** Unit outward normal of edge i -> i + 1 (both normals of a segment: edge 0 -> 1 and
   *  1 -> 0), body frame. */
  std::vector<Point2> normals;
  std::vector<int> normal_vertex;  ///< a vertex on the edge of each normal
};

/** separation() of a piece placed at `pose` from the box, computed with the piece's cached
 *  normals; when the box axes alone already give a value >= cutoff, returns that (a value
 *  >= cutoff, not necessarily the separation): callers want the minimum over pieces. */
double pieceSeparation(const OutlinePiece& piece, const PlanarLegPose& pose, const Box& box,
                       double cutoff, std::vector<Point2>& scratch);

/** One leg's outline: the original parts (for the exact predicates) and their convex pieces. */
struct LegOutline {
  struct Part {
    std::string name;  ///< "thigh", "shank", "shank axis", "foot"
    int body = 0;
    std::vector<Point2> points;  ///< as in the profile (polygon or segment), body frame
  };
  std::vector<Part> parts;
  std::vector<OutlinePiece> pieces;
};

/** Parts and convex pieces of a leg (ear-clipping triangulation of non-convex polygons).
 *  @throws std::invalid_argument on a degenerate or self-intersecting outline polygon. */
LegOutline makeLegOutline(const SagittalLegModel& leg, bool close_shank_gap);

/** Body origin and angle of piece body b for a pose. */
inline Point2 bodyOrigin(const PlanarLegPose& p, int b) {
  return b == 0 ? p.hip : (b == 1 ? p.knee : p.ankle);
}

/** Places body-frame points in the world. */
void placePoints(const std::vector<Point2>& body_points, const PlanarLegPose& pose, int body,
                 std::vector<Point2>& out);

/** Separating-axis value of a convex piece (world points; segment or CCW polygon) and the box:
 *  > 0 when disjoint (a lower bound of the distance), <= 0 when they meet (minus the
 *  penetration depth). Along a piece edge a->b the gap is min over the box corners q of
 *  signedArea2(b, a, q) / |b - a| (q on the outer side). */
double separation(const std::vector<Point2>& piece, const Box& box);

/** Lowest z of the convex piece within the slab x0 <= x <= x1 (+inf when it does not reach the
 *  slab or lies entirely below z = 0 there). */
double lowestInSlab(const std::vector<Point2>& piece, double x0, double x1);

/** Sagittal CoM x of the robot, m. */
double comX(const SagittalRobotModel& robot, const Point2& waist, const PlanarLegPose& lead,
            const PlanarLegPose& rear);

/** What a snapshot is (file doc of feasibility.h). */
enum class SnapshotKind {
  Phase1Start,
  Phase1Crossing,
  Phase2Start,
  Phase2Sample,
  Phase2End,
  Phase3Crossing,
  Phase3End
};

/** Which snapshot, its owner phase and the phases whose model includes it. */
struct SnapshotSpec {
  std::string name;
  SnapshotKind kind = SnapshotKind::Phase1Start;
  int phase = 1;                   ///< owner phase (reporting)
  std::array<bool, 3> in_phase{};  ///< included in the phase-i model
  SnapshotSupport support = SnapshotSupport::Both;
};

/** A snapshot evaluated at a point x. */
struct SnapshotState {
  const SnapshotSpec* spec = nullptr;
  Point2 waist = Point2::Zero();
  Point2 lead_ankle = Point2::Zero(), rear_ankle = Point2::Zero();
  double lead_alpha = 0, rear_alpha = 0;
  int swing = -1;  ///< -1 none, 0 lead, 1 rear
  PlanarLegPose lead, rear;
  double com_x = 0, support_min = 0, support_max = 0;
};

/** The optimisation model for one depth and a set of phases (file doc of feasibility.h).
 *  Variables: [h, s, r, z, a, c, raise, (b, z_ankle, alpha) per phase-1 crossing, same per
 *  phase-3 crossing]. Constraints: 8 per included snapshot, each g <= 0: collision lead, collision
 * rear, joints lead, joints rear, reach lead, reach rear, balance, swing floor. */
class FeasibilityModel {
 public:
  FeasibilityModel(const SagittalRobotModel& robot, double depth, const FeasibilityOptions& options,
                   std::array<bool, 3> phases);

  int dimension() const { return 7 + 6 * static_cast<int>(offsets_.size()); }
  int constraintCount() const { return 8 * static_cast<int>(active_.size()); }
  const std::vector<double>& lowerBounds() const { return lb_; }
  const std::vector<double>& upperBounds() const { return ub_; }
  std::vector<double> initialGuess() const;
  /** The waist heights the legs allow with both feet under the hip: [ankle + the hip-ankle
   *  distance at the knee's upper limit, ankle + the distance at min_knee_flexion], m. */
  std::pair<double, double> waistHeightRange() const;
  /** Index of the waist height variable. */
  static constexpr int kWaistHeightIndex = 3;
  double depth() const { return w_; }

  /** x_o of a point. */
  double obstacleDistance(const double* x) const;
  /** The included snapshots at x. */
  std::vector<SnapshotState> states(const double* x) const;
  /** All snapshots (every phase) at x, for reporting. */
  std::vector<SnapshotState> allStates(const double* x) const;
  /** Constraint values at x (constraintCount() of them). */
  void constraints(const double* x, double* g) const;

  /** The global stage's objective (to maximise): the height the configuration of x clears
   *  (x[0] ignored) minus penalty times the sum of the non-collision constraint excesses
   *  (joints, reach in rad and m; balance and floor in m). */
  double penalised(const double* x, double penalty) const;

  /** Smallest separating-axis value of the two legs of `st` from the obstacle of height x[0],
   *  m. */
  double clearanceOf(const double* x, const SnapshotState& st) const;

  /** Height margin of `st`: the largest obstacle height its two legs clear (lowest outline
   *  point within the obstacle's x-slab, minus clearance) minus x[0], m; +inf when no part is
   *  above the slab. */
  double heightMarginOf(const double* x, const SnapshotState& st) const;

  /** The non-collision constraints hold at x (with the inner margins): joints, reach, balance,
   *  floor, for every included snapshot. */
  bool kinematicallyFeasible(const double* x) const;
  /** Largest height the configuration of x clears, exactly from the outline (minus
   *  clearance), m; +inf when nothing is above the obstacle's slab. */
  double clearedHeight(const double* x) const;
  /** The exact predicates agree that at x with height h no part meets the (clearance-grown)
   *  rectangle. */
  bool exactClear(const double* x, double h) const;

  /** Maps a point of the model of depth `from_depth` (>= this depth) to this model, keeping the
   *  obstacle's centre (and so every configuration) in place; see feasibility.h, "Monotone
   *  repair". */
  std::vector<double> mapFromDeeper(const std::vector<double>& x, double from_depth) const;

  const SagittalRobotModel& robot() const { return robot_; }
  const LegOutline& outline(int leg) const { return leg == 0 ? lead_outline_ : rear_outline_; }
  double clearance() const { return clearance_; }

 private:
  void evaluate(const double* x, const SnapshotState& s, double* g) const;
  /** Entries 2..7 of evaluate() (everything but the collisions). */
  void evaluateKinematics(const SnapshotState& s, double* g) const;
  std::vector<SnapshotState> buildStates(const double* x, bool all) const;
  double legSeparation(const PlanarLegPose& pose, const LegOutline& outline, const Box& box) const;

  const SagittalRobotModel& robot_;
  double w_;
  std::vector<double> offsets_;
  int phase2_samples_;
  double clearance_, balance_margin_, knee_min_;
  double gap_;  ///< the obstacle's distance from the stance toe and heel at r = 0 and 1, m
  std::array<bool, 3> phases_;
  LegOutline lead_outline_, rear_outline_;
  std::vector<SnapshotSpec> specs_;
  std::vector<int> active_;     ///< indices into specs_ of the included snapshots
  std::vector<bool> included_;  ///< per spec: in active_
  std::vector<double> lb_, ub_;
  double ankle_z_ = 0;  ///< stance ankle height above the floor, m
};

/** The shape of the Phase-2 waist raise over the phase's normalised progress t in [0, 1]:
 *  16 t^2 (1 - t)^2, 0 with zero slope at both ends, 1 at the middle. */
double raiseProfile(double t);

/** A 64-bit mix (splitmix64) for seeds. */
inline unsigned long long mixSeed(unsigned long long v) {
  v += 0x9E3779B97F4A7C15ull;
  v = (v ^ (v >> 30)) * 0xBF58476D1CE4E5B9ull;
  v = (v ^ (v >> 27)) * 0x94D049BB133111EBull;
  return v ^ (v >> 31);
}

}  // namespace clearstep::detail
