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
#include <string>
#include <vector>

namespace clearstep::detail {

/** Chain index of the knee and the ankle pitch in a six-joint leg (hip yaw, roll, pitch, knee,
 *  ankle pitch, roll). */
inline constexpr std::size_t kKnee = 3;
inline constexpr std::size_t kAnklePitch = 4;

/** One leg of the robot as the planner uses it. */
struct LegData {
  std::string name;             ///< "right" / "left"
  LegChain chain;
  std::vector<int> path;        ///< every joint (fixed included) from the waist to the foot link
  int thigh_link = -1, shank_link = -1, ankle_link = -1, foot_link = -1;
  Eigen::Isometry3d X_FS = Eigen::Isometry3d::Identity();  ///< sole frame in the foot link
  /** Foot link origin in the frame A (ankle point h_f above the sole origin, sole axes):
   *  p_F = a + R c, R the sole orientation. m. */
  Eigen::Vector3d c_AF = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_SF = Eigen::Matrix3d::Identity();  ///< foot link axes in the sole frame
  double foot_y = 0;            ///< y of the sole origin when standing, m, world
  std::array<double, 6> lower{}, upper{}, speed{};  ///< limits of the chain's joints
  std::array<bool, 6> has_limits{};
};

/** Robot data cached by the planner and by the plan checks. */
struct RobotData {
  const RobotModel* model = nullptr;
  const RobotProfile* profile = nullptr;
  LegData right, left;
  Eigen::VectorXd q_stand;           ///< standing configuration (model order)
  Eigen::Isometry3d X_WB_stand;      ///< standing base pose, shifted so the ankles are at x = 0
  double ankle_height = 0, toe = 0, heel = 0, sole_width = 0;
};

/** Builds the cached robot data. @throws std::invalid_argument when a leg is not a six-joint
 *  chain or a link of the profile is missing. */
RobotData makeRobotData(const RobotModel& model, const RobotProfile& profile);

/** Poses of the leg links and the leg Jacobian at one configuration. */
struct LegFrames {
  Eigen::Isometry3d X_WThigh, X_WShank, X_WAnkle, X_WFoot;
  /** Jacobian of the foot link origin (rows: linear, angular velocity in W) w.r.t. the six chain
   *  joints, for a base that neither moves nor rotates. */
  Eigen::Matrix<double, 6, 6> J;
};

/** Forward kinematics along one leg from the base pose. */
void legFrames(const RobotModel& model, const LegData& leg, const Eigen::Isometry3d& X_WB,
               const std::array<double, 6>& q, LegFrames& out);

/** The foot link pose for an ankle at (x, y, z) with sole angle alpha (toe down > 0). */
Eigen::Isometry3d footLinkPose(const LegData& leg, double ankle_height, double x, double y,
                               double z, double alpha);
/** The sole frame pose for the same. */
Eigen::Isometry3d solePose(double ankle_height, double x, double y, double z, double alpha);

/** The sagittal outline of one leg posed in the world x-z plane. */
struct PosedLeg {
  std::array<Point2, 2> thigh;
  std::vector<Point2> shank;
  std::array<Point2, 2> gap;  ///< knee origin to ankle origin
  std::array<Point2, 3> foot;
};

/** Projects a 3D point onto the sagittal plane. */
inline Point2 sagittal(const Eigen::Vector3d& p) { return Point2(p.x(), p.z()); }

/** Poses the profile's outline with the link frames. */
void poseLeg(const RobotProfile& profile, const LegFrames& frames, PosedLeg& out);
/** Same from the full-model link poses. */
void poseLeg(const RobotProfile& profile, const LegData& leg,
             const std::vector<Eigen::Isometry3d>& X_WL, PosedLeg& out);

/** Which part of a posed leg meets the rectangle (exact predicates after a bounding-box test):
 *  "thigh", "shank", "foot", or empty when none does. */
std::string legHitsRect(const PosedLeg& leg, const Rect2& rect, bool close_shank_gap);

/** Euclidean distance between the posed leg and the rectangle in x-z (0 when they meet), m. */
double legRectDistance(const PosedLeg& leg, const Rect2& rect, bool close_shank_gap);

/** Lowest z of the posed foot triangle, m. */
double footLowestZ(const PosedLeg& leg);

/** The obstacle's rectangle grown by `clearance` on every side, not below the floor. */
Rect2 obstacleRect(double x_o, double depth, double height, double clearance);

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
