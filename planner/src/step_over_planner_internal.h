#pragma once
// Private to the step-over planner: the robot data it caches, leg kinematics along a chain, the
// sagittal outline posed from 3D link frames, and support polygons.
#include <clearstep/geometry/leg_ik.h>
#include <clearstep/geometry/predicates.h>
#include <clearstep/geometry/profile.h>
#include <clearstep/geometry/robot_model.h>
#include <clearstep/planner/plan.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <limits>
#include <string>
#include <vector>

namespace clearstep::detail {

/** Chain index of the knee and the ankle pitch in a six-joint leg (hip yaw, roll, pitch, knee,
 *  ankle pitch, roll). */
inline constexpr std::size_t kKnee = 3;
inline constexpr std::size_t kAnklePitch = 4;

/** The zero-posture geometry of an HRP-2-structure leg for the closed-form IK (as
 *  geometry/src/leg_ik.cpp derives it on every call). */
struct FastLegGeometry {
  bool ok = false;            ///< the chain is analytic and the geometry is set
  std::array<double, 6> s{};  ///< axis signs
  Eigen::Vector3d H = Eigen::Vector3d::Zero(), u = Eigen::Vector3d::Zero(),
                  v = Eigen::Vector3d::Zero(), c_F = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_BF0 = Eigen::Matrix3d::Identity();
  double d = 0;
  std::array<bool, 6> revolute_limited{};
  /** From u and v, fixed per leg: their x-z lengths and angles atan2(z, x). */
  double lu = 0, lv = 0, alpha_u = 0, alpha_v = 0;
};

/** The collision meshes of one link of a leg, for the 3D-conservative sagittal check
 *  (StepOverOptions::sagittal_meshes). */
struct LegMesh {
  int link = -1;        ///< model link index
  int path_index = -1;  ///< index into LegData::path of the joint whose child the link is
  std::string part;     ///< "thigh", "shank", "ankle", "foot", or the link name
  std::vector<Eigen::Vector3d> p_L;           ///< vertices of all its meshes in the link frame, m
  std::vector<std::array<int, 3>> triangles;  ///< indices into p_L, grouped by cluster
  std::array<Eigen::Vector3d, 8> box_L;       ///< corners of the vertices' bounding box in L, m
  /** A bounding box in L by its centre and half sizes, m. */
  struct Box {
    Eigen::Vector3d centre = Eigen::Vector3d::Zero(), half = Eigen::Vector3d::Zero();
    double pad_scale = 1;  ///< 1 + |centre|_1, the rounding pad's scale in projectedBox()
  };
  Box box;  ///< the vertices' bounding box
  /** Nearby triangles, so that a distance query skips a group by its box (the box of its leaf
   *  in `tree`): triangles [begin, end) and their vertices (indices into p_L). */
  struct Cluster {
    int begin = 0, end = 0;
    std::vector<int> vertices;
  };
  std::vector<Cluster> clusters;  ///< cover `triangles` in order
  /** A bounding-box tree over the clusters, in preorder: a node's box holds its subtree's
   *  triangles; a leaf names its cluster, an inner node has cluster -1; `skip` is the index of
   *  the first node after its subtree (where a query goes when the box is far enough away). */
  struct Node {
    Box box;
    int cluster = -1;
    int skip = 0;
  };
  std::vector<Node> tree;
};

/** One leg of the robot as the planner uses it. */
struct LegData {
  std::string name;  ///< "right" / "left"
  LegChain chain;
  std::vector<int> path;  ///< every joint (fixed included) from the waist to the foot link
  int thigh_link = -1, shank_link = -1, ankle_link = -1, foot_link = -1;
  Eigen::Isometry3d X_FS = Eigen::Isometry3d::Identity();  ///< sole frame in the foot link
  /** Foot link origin in the frame A (ankle point h_f above the sole origin, sole axes):
   *  p_F = a + R c, R the sole orientation. m. */
  Eigen::Vector3d c_AF = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_SF = Eigen::Matrix3d::Identity();  ///< foot link axes in the sole frame
  double foot_y = 0;                               ///< y of the sole origin when standing, m, world
  Eigen::Vector3d p_BH = Eigen::Vector3d::Zero();  ///< hip pitch joint in the waist frame, m
  std::array<double, 6> lower{}, upper{}, speed{};  ///< limits of the chain's joints
  std::array<bool, 6> has_limits{};
  FastLegGeometry fast;
  std::vector<LegMesh> meshes;  ///< every link on the path with collision geometry
};

/** Fills leg.fast when the chain has the HRP-2 structure (leg.chain.analytic). */
void prepareFastIk(const RobotModel& model, LegData& leg);

/** The closed form of solveLegAnalytic() with the cached geometry: the foot link pose X_BF in
 *  the base frame; q gets the knee-flexed solution, of the two ankle-roll branches the one with
 *  the smaller total limit excess (the first on a tie), angles as leg_ik.cpp reports them. false
 *  when out of reach (no message: call solveLeg() for it). Needs leg.fast.ok. */
bool fastLegIk(const LegData& leg, const Eigen::Isometry3d& X_BF, std::array<double, 6>& q);

/** Robot data cached by the planner and by the plan checks. */
struct RobotData {
  const RobotModel* model = nullptr;
  const RobotProfile* profile = nullptr;
  LegData right, left;
  Eigen::VectorXd q_stand;       ///< standing configuration (model order)
  Eigen::Isometry3d X_WB_stand;  ///< standing base pose, shifted so the ankles are at x = 0
  double ankle_height = 0, toe = 0, heel = 0, sole_width = 0;
};

/** Builds the cached robot data. @throws std::invalid_argument when a leg is not a six-joint
 *  chain or a link of the profile is missing. */
RobotData makeRobotData(const RobotModel& model, const RobotProfile& profile);

/** Poses of the leg links and the leg Jacobian at one configuration. */
struct LegFrames {
  Eigen::Isometry3d X_WThigh, X_WShank, X_WAnkle, X_WFoot;
  std::vector<Eigen::Isometry3d> X_WPath;  ///< pose of the child link of each LegData::path joint
  /** Jacobian of the foot link origin (rows: linear, angular velocity in W) w.r.t. the six chain
   *  joints, for a base that neither moves nor rotates. */
  Eigen::Matrix<double, 6, 6> J;
};

/** Forward kinematics along one leg from the base pose. */
void legFrames(const RobotModel& model, const LegData& leg, const Eigen::Isometry3d& X_WB,
               const std::array<double, 6>& q, LegFrames& out);

/** The sole orientation: pitch alpha (toe down > 0) about y, then roll beta about the world x:
 *  R = Rx(beta) Ry(alpha). */
Eigen::Matrix3d soleRotation(double alpha, double beta);
/** The foot link pose for an ankle at (x, y, z) with sole angle alpha and roll beta. */
Eigen::Isometry3d footLinkPose(const LegData& leg, double ankle_height, double x, double y,
                               double z, double alpha, double beta = 0.0);
/** Same, with the sole orientation R_WS = soleRotation(alpha, beta) given. */
Eigen::Isometry3d footLinkPose(const LegData& leg, double ankle_height, double x, double y,
                               double z, const Eigen::Matrix3d& R_WS);
/** The sole frame pose for the same. */
Eigen::Isometry3d solePose(double ankle_height, double x, double y, double z, double alpha,
                           double beta = 0.0);
/** Same, with the sole orientation given. */
Eigen::Isometry3d solePose(double ankle_height, double x, double y, double z,
                           const Eigen::Matrix3d& R_WS);

/** The swing sole's roll that follows the leg (StepOverOptions::swing_foot_roll): the change
 *  of the roll of the hip-ankle line in the y-z plane since the ankle was on the floor,
 *  beta = phi(z) - phi(h_f), phi = atan2(y_ankle - y_hip, z_hip - z_ankle); 0 whenever the ankle
 *  is at z = h_f. Returns beta and its time derivative from the waist (pose X_WB, origin velocity
 *  v_WB, angular velocity w_WB, all in W) and ankle velocities. */
void followingRoll(const LegData& leg, double ankle_height, const Eigen::Isometry3d& X_WB,
                   const Eigen::Vector3d& v_WB, const Eigen::Vector3d& w_WB, double y, double z,
                   double zdot, double& beta, double& beta_dot);

/** The sagittal outline of one leg posed in the world x-z plane. */
struct PosedLeg {
  std::array<Point2, 2> thigh;
  std::vector<Point2> shank;
  std::array<Point2, 2> gap;  ///< knee origin to ankle origin
  std::array<Point2, 3> foot;
  std::vector<Eigen::Isometry3d> X_WM;  ///< pose of each of LegData::meshes (world)
};

/** Projects a 3D point onto the sagittal plane. */
inline Point2 sagittal(const Eigen::Vector3d& p) { return Point2(p.x(), p.z()); }

/** Poses the profile's outline with the link frames. */
void poseLeg(const RobotProfile& profile, const LegFrames& frames, PosedLeg& out);
/** Same from the full-model link poses. */
void poseLeg(const RobotProfile& profile, const LegData& leg,
             const std::vector<Eigen::Isometry3d>& X_WL, PosedLeg& out);

/** Which part of a posed leg comes closer than `clearance` to the obstacle rectangle `rect`
 *  (the obstacle itself, on the floor): "thigh", "shank", "foot", or empty when none does. The
 *  region within `clearance` of the rectangle (above the floor) is the union of the rectangle
 *  grown by `clearance` in x, the rectangle grown by `clearance` upwards, and the two discs of
 *  radius `clearance` around the top corners: the two rectangles are decided with the exact
 *  predicates (after a bounding-box test), the discs by a floating-point distance (and an exact
 *  point-in-polygon test of the corner). With clearance 0 the test is the exact touching test. */
std::string legHitsObstacle(const PosedLeg& leg, const Rect2& rect, double clearance,
                            bool close_shank_gap);

/** Euclidean distance between the posed leg and the rectangle in x-z (0 when they meet), m. */
double legRectDistance(const PosedLeg& leg, const Rect2& rect, bool close_shank_gap);
/** Distance between the bounding box of the posed leg's outline and the rectangle in x-z: a
 *  lower bound of legRectDistance(), m. */
double legBoxRectDistance(const PosedLeg& leg, const Rect2& rect);
double pointRectDistance(const Point2& p, const Rect2& r);  ///< Euclidean, 0 inside
double pointSegmentDistance(const Point2& p, const Point2& a, const Point2& b);
/** Distance of a closed segment from the rectangle, assuming they are disjoint. */
double segmentRectDistance(const Point2& a, const Point2& b, const Rect2& r);

/** The leg's LegMesh list (model collision geometry of every link on leg.path). */
std::vector<LegMesh> makeLegMeshes(const RobotModel& model, const LegData& leg);
/** The poses of leg.meshes from the leg frames, or from full-model link poses. */
void poseLegMeshes(const LegData& leg, const LegFrames& frames, std::vector<Eigen::Isometry3d>& X);
void poseLegMeshes(const LegData& leg, const std::vector<Eigen::Isometry3d>& X_WL,
                   std::vector<Eigen::Isometry3d>& X);
/** Smallest x-z distance between the sagittal projection of the leg's posed collision meshes and
 *  the rectangle (0 when they meet), m; a lower bound of their 3D distance from a box whose
 *  y-extent covers the leg. Meshes whose bounding box is at least `cutoff` away are skipped, so
 *  the result is exact below `cutoff` and otherwise only known to be >= cutoff (possibly inf).
 *  `part` (when given) receives the LegMesh::part of the closest mesh. */
double legMeshRectDistance(const LegData& leg, const std::vector<Eigen::Isometry3d>& X_WM,
                           const Rect2& rect, double cutoff, std::string* part = nullptr);
/** A lower bound of legMeshRectDistance() for any cutoff: the smallest distance of a mesh's
 *  projected bounding box to the rectangle (the test by which legMeshRectDistance() skips a
 *  mesh), m. */
double legMeshRectLowerBound(const LegData& leg, const std::vector<Eigen::Isometry3d>& X_WM,
                             const Rect2& rect);
/** Lowest world z of the foot link's mesh vertices, m (inf when it has none); exact below
 *  `above` (by default everywhere). A mesh whose bounding box lies at or above `above` is not
 *  posed: its box's lowest corner stands in (a lower bound, >= above). */
double legMeshLowestZ(const LegData& leg, const std::vector<Eigen::Isometry3d>& X_WM,
                      double above = std::numeric_limits<double>::infinity());

/** The link pairs of the upper-body self-clearance check (StepOverOptions::self_clearance):
 *  every pair of links with collision geometry of which at least one is moved by
 *  `moving_joints` (joint indices) and whose relative pose they change, less the profile's
 *  exclusions. */
struct SelfClearance {
  struct Body {
    int link = -1;
    std::vector<Eigen::Vector3d> p_L;  ///< collision mesh vertices in the link frame, m
    /** A sphere holding every vertex: centre in the link frame and radius, m. */
    Eigen::Vector3d centre_L = Eigen::Vector3d::Zero();
    double radius = 0;
  };
  std::vector<Body> bodies;
  std::vector<std::pair<int, int>> pairs;  ///< indices into bodies
};
SelfClearance makeSelfClearance(const RobotModel& model, const RobotProfile& profile,
                                const std::vector<int>& moving_joints);
/** What selfClearance() carries from one call to the next on a sequence of nearby poses (with
 *  the same pairs and `enough`; anything else starts afresh): per pair, the direction its
 *  iteration ended with, the bound it reached, the second body's pose in the first's frame then,
 *  and the two bodies' summed travel up to which their spheres stay apart; per body, its sphere
 *  centre at the last call and the path length it has travelled; and scratch space. */
struct SelfClearanceMemo {
  std::vector<Eigen::Vector3d> warm;
  std::vector<double> bound;                        ///< -inf: none yet
  std::vector<Eigen::Isometry3d> X_AB;              ///< the relative pose `bound` holds for
  std::vector<double> sphere_until;                 ///< -inf: none yet
  std::vector<Eigen::Vector3d> centre;              ///< W, m
  std::vector<double> travel;                       ///< m
  double enough = 0;                                ///< the `enough` the entries were made for
  std::vector<std::vector<Eigen::Vector3d>> posed;  ///< scratch: posed vertices
  std::vector<char> is_posed;                       ///< scratch: posed at this call
};
/** The smallest lower bound of the pairs' distances at the link poses X_WL, m; a pair whose bound
 *  reaches `enough` is not refined further (the result is then only known to be >= enough).
 *  `pair` receives "LINK_A / LINK_B" of the smallest. With `memo` (kept by the caller across
 *  calls on a sequence of nearby poses), each pair's iteration starts where the previous call
 *  ended; a pair whose spheres were apart by a slack that their centres' travel since has not
 *  used up is settled without a look, and a pair whose earlier bound less how far one body has
 *  moved relative to the other since (sphere centre shift plus rotation change times radius, in
 *  the other's frame: a rigid motion of both leaves their distance unchanged) still reaches
 *  `enough` is settled without its vertices; the result is a lower bound either way. */
double selfClearance(const RobotModel& model, const SelfClearance& sc,
                     const std::vector<Eigen::Isometry3d>& X_WL, double enough,
                     std::string* pair = nullptr, SelfClearanceMemo* memo = nullptr);

/** Lowest z of the posed foot triangle, m. */
double footLowestZ(const PosedLeg& leg);

/** The obstacle's rectangle [x_o, x_o + depth] x [0, height]. */
Rect2 obstacleRect(double x_o, double depth, double height);

/** Sole corners (x, y) of a flat sole whose frame is at X_WS. */
void soleCorners(const RobotData& robot, const Eigen::Isometry3d& X_WS,
                 std::vector<Eigen::Vector2d>& out);
/** Convex hull, counter-clockwise. */
std::vector<Eigen::Vector2d> convexHull(std::vector<Eigen::Vector2d> points);
/** Signed distance of p inside the convex CCW polygon (negative outside), m. */
double polygonMargin(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& hull);

/** The number in shortest round-trip form, and a short fixed form for logs ("0.412"). */
std::string fmt(double v, int decimals = 4);

}  // namespace clearstep::detail
