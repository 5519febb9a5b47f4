#pragma once
/** @file Robot profile: what clearstep needs to know about a humanoid beyond its URDF: which
 * joints form each leg, the sole, the sagittal outline used by the 2D checks, the standing
 * posture and the pairs excluded from self-collision. Read from a JSON file beside the URDF
 * (format documented in meshes/hrp2/README.md).
 */
#include <clearstep/geometry/predicates.h>
#include <clearstep/geometry/robot_model.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <map>
#include <string>
#include <vector>

namespace clearstep {

/** One leg: six joints hip yaw, hip roll, hip pitch, knee, ankle pitch, ankle roll (for the
 *  HRP-2 structure; other structures list their own six or more joints in base-to-foot order). */
struct LegProfile {
  std::string name;                 ///< "right" or "left"
  std::vector<std::string> joints;  ///< base to foot
  std::string thigh_link, shank_link, foot_link;
  /** Sole frame S in the foot link frame F: origin at the sole centre line below the ankle
   *  (on the sole plane), x forward, z up. m. */
  Eigen::Isometry3d X_FS = Eigen::Isometry3d::Identity();
};

/** Sagittal (x, z) outline of the leg parts, each in its own part frame at zero posture:
 *  thigh in the hip-pitch frame, shank in the knee frame, foot in the ankle frame. m. */
struct SagittalOutline {
  std::vector<Point2> thigh;  ///< hip point then knee point (a segment)
  std::vector<Point2> shank;  ///< closed polygon
  std::vector<Point2> foot;   ///< triangle ankle, toe, heel
};

/** A pair of links excluded from self-collision checks, with the reason. */
struct CollisionExclusion {
  std::string link_a, link_b;
  std::string reason;
};

/** Everything the planner and verifier need beyond the URDF. */
struct RobotProfile {
  std::string robot_name;  ///< must equal the URDF robot name
  std::string waist_link;  ///< the floating base link
  LegProfile right_leg, left_leg;
  double toe_length = 0;    ///< d1: ankle to toe along x, m
  double heel_length = 0;   ///< d2: ankle to heel along x, m
  double ankle_height = 0;  ///< h_f: ankle above the sole plane, m
  double sole_width = 0;    ///< along y, m
  SagittalOutline outline;
  std::map<std::string, double> standing_posture;  ///< joint name -> position (rad); others 0
  double standing_waist_height = 0;                ///< waist link origin above the floor, m
  std::vector<std::string> upper_body_joints;      ///< joints used for balance (chest, arms)
  std::vector<CollisionExclusion> self_collision_exclusions;
  std::string source;  ///< file it was read from
};

/** Reads and validates a profile against `model`: every link and joint named must exist, the
 *  leg joints must form a chain to the foot, numbers must be finite and dimensions positive.
 *  @throws std::runtime_error naming the file, the field and the value. */
RobotProfile loadProfile(const std::string& path, const RobotModel& model);

/** The standing configuration of the profile as a q vector of the model. */
Eigen::VectorXd standingConfiguration(const RobotProfile& profile, const RobotModel& model);

/** True when the unordered pair (a, b) is excluded from self-collision by the profile. */
bool isExcludedPair(const RobotProfile& profile, const std::string& a, const std::string& b);

}  // namespace clearstep
