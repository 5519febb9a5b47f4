#pragma once
// An HRP-2 waist with two legs built in code from the numbers of ../shared/hrp2.md (joint
// placement, axes, limits and masses stated in [WG], [TC], [M]), for IK and kinematics tests
// that must not depend on the bundled URDF. Variants change how the same kinematics is written
// (extra fixed joints, rotated joint frames, negated axes) or break the HRP-2 structure.
#include <clearstep/geometry/profile.h>
#include <clearstep/geometry/robot_model.h>

#include <Eigen/Geometry>

#include <cmath>
#include <map>
#include <random>
#include <string>
#include <vector>

namespace clearstep::test {

inline double degToRad(double degrees) { return degrees * std::acos(-1.0) / 180.0; }

/** How to write the HRP-2 legs. */
struct Hrp2LegOptions {
  /** A fixed joint to a sole link 0.105 m below the ankle; the profile's foot link is then the
   *  sole (the foot frame at a fixed offset from the ankle) instead of LINK5 (at the ankle). */
  bool sole_links = true;
  /** Split each thigh with a fixed joint rotated 0.3 rad about z (compensated in the knee
   *  joint origin): same kinematics, one more fixed joint to fold. */
  bool thigh_mount = false;
  /** Same kinematics in other coordinates: hip yaw axis -z and ankle roll axis -x (their q and
   *  limits negated), knee joint frame rotated by pi about z with axis -y. The joint vector
   *  (q0, q1, ..., q5) of the plain model corresponds to (-q0, q1, q2, q3, q4, -q5) here. */
  bool alternative_frames = false;
  /** Tilts the hip yaw axis by this angle about x (the hip roll frame compensates, so only the
   *  yaw axis moves): no longer the HRP-2 structure when non-zero. rad. */
  double hip_yaw_tilt = 0;
};

/** The model and a profile naming its legs. */
struct Hrp2Legs {
  RobotModel model;
  RobotProfile profile;
};

namespace detail {

inline Eigen::Isometry3d translation(double x, double y, double z) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

inline Eigen::Isometry3d rotation(const Eigen::Vector3d& axis, double angle) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
  return X;
}

inline Link makeLink(const std::string& name, double mass) {
  Link l;
  l.name = name;
  l.inertial.mass = mass;
  return l;
}

inline Joint makeJoint(const std::string& name, JointType type, int parent, int child,
                       const Eigen::Isometry3d& X_PJ, const Eigen::Vector3d& axis, double lower_deg,
                       double upper_deg) {
  Joint j;
  j.name = name;
  j.type = type;
  j.parent_link = parent;
  j.child_link = child;
  j.X_PJ = X_PJ;
  j.axis_J = axis;
  if (type != JointType::Fixed) {
    j.limits.has_position_limits = true;
    j.limits.lower = degToRad(lower_deg);
    j.limits.upper = degToRad(upper_deg);
    j.limits.velocity = 4.0;
    j.limits.effort = 100.0;
  }
  return j;
}

}  // namespace detail

/** HRP-2 waist and legs: per leg RLEG_JOINT0..5 / LLEG_JOINT0..5 (hip yaw z at (0, -+0.060, 0)
 *  from the waist, hip roll x, hip pitch y, knee y at (0, -+0.035, -0.300) from the hip, ankle
 *  pitch y at (0, 0, -0.300) from the knee, ankle roll x), the sole 0.105 m below the ankle. */
inline Hrp2Legs makeHrp2Legs(const Hrp2LegOptions& options = {}) {
  using detail::makeJoint;
  using detail::makeLink;
  using detail::rotation;
  using detail::translation;
  const Eigen::Vector3d ex = Eigen::Vector3d::UnitX(), ey = Eigen::Vector3d::UnitY(),
                        ez = Eigen::Vector3d::UnitZ();
  std::vector<Link> links;
  std::vector<Joint> joints;
  links.push_back(makeLink("WAIST", 15.0295));
  const double masses[6] = {1.23548, 0.80553, 2.07632, 1.74762, 0.65375, 1.63877};
  const double pi = std::acos(-1.0);
  RobotProfile profile;
  profile.robot_name = "hrp2_legs";
  profile.waist_link = "WAIST";
  for (int side = 0; side < 2; ++side) {
    const bool right = side == 0;
    const double sy = right ? -1.0 : 1.0;
    const std::string prefix = right ? "RLEG_" : "LLEG_";
    // Limits (deg); the left leg mirrors hip yaw, hip roll and ankle roll.
    double lim[6][2] = {{-45, 30}, {-35, 20}, {-125, 42}, {-2, 150}, {-75, 42}, {-20, 35}};
    if (!right) {
      for (int k : {0, 1, 5}) {
        const double lo = lim[k][0];
        lim[k][0] = -lim[k][1];
        lim[k][1] = -lo;
      }
    }
    auto link = [&](const std::string& name, double mass) {
      links.push_back(makeLink(name, mass));
      return static_cast<int>(links.size()) - 1;
    };
    std::vector<int> L(6);
    for (int k = 0; k < 6; ++k) L[k] = link(prefix + "LINK" + std::to_string(k), masses[k]);
    const bool alt = options.alternative_frames;
    const double yaw_sign = alt ? -1.0 : 1.0, roll6_sign = alt ? -1.0 : 1.0;
    auto J = [&](int k) { return prefix + "JOINT" + std::to_string(k); };
    const JointType R = JointType::Revolute;
    // Hip yaw, optionally tilted; the roll joint's frame undoes the tilt.
    joints.push_back(makeJoint(
        J(0), R, 0, L[0], translation(0, sy * 0.060, 0) * rotation(ex, options.hip_yaw_tilt),
        yaw_sign * ez, alt ? -lim[0][1] : lim[0][0], alt ? -lim[0][0] : lim[0][1]));
    joints.push_back(makeJoint(J(1), R, L[0], L[1], rotation(ex, -options.hip_yaw_tilt), ex,
                               lim[1][0], lim[1][1]));
    joints.push_back(
        makeJoint(J(2), R, L[1], L[2], Eigen::Isometry3d::Identity(), ey, lim[2][0], lim[2][1]));
    int knee_parent = L[2];
    Eigen::Isometry3d X_knee = translation(0, sy * 0.035, -0.300);
    if (options.thigh_mount) {
      const int mount = link(prefix + "THIGH_MOUNT", 0.0);
      joints.push_back(makeJoint(prefix + "THIGH_MOUNT_FIXED", JointType::Fixed, L[2], mount,
                                 translation(0, 0, -0.150) * rotation(ez, 0.3), ex, 0, 0));
      knee_parent = mount;
      X_knee = rotation(ez, -0.3) * translation(0, sy * 0.035, -0.150);
    }
    if (alt) {
      joints.push_back(makeJoint(J(3), R, knee_parent, L[3], X_knee * rotation(ez, pi), -ey,
                                 lim[3][0], lim[3][1]));
      joints.push_back(makeJoint(J(4), R, L[3], L[4], translation(0, 0, -0.300) * rotation(ez, pi),
                                 ey, lim[4][0], lim[4][1]));
    } else {
      joints.push_back(makeJoint(J(3), R, knee_parent, L[3], X_knee, ey, lim[3][0], lim[3][1]));
      joints.push_back(
          makeJoint(J(4), R, L[3], L[4], translation(0, 0, -0.300), ey, lim[4][0], lim[4][1]));
    }
    joints.push_back(makeJoint(J(5), R, L[4], L[5], Eigen::Isometry3d::Identity(), roll6_sign * ex,
                               alt ? -lim[5][1] : lim[5][0], alt ? -lim[5][0] : lim[5][1]));
    LegProfile leg;
    leg.name = right ? "right" : "left";
    for (int k = 0; k < 6; ++k) leg.joints.push_back(J(k));
    leg.thigh_link = prefix + "LINK2";
    leg.shank_link = prefix + "LINK3";
    if (options.sole_links) {
      const int sole = link(prefix + "SOLE", 0.0);
      joints.push_back(makeJoint(prefix + "SOLE_FIXED", JointType::Fixed, L[5], sole,
                                 translation(0, 0, -0.105), ex, 0, 0));
      leg.foot_link = prefix + "SOLE";
    } else {
      leg.foot_link = prefix + "LINK5";
      leg.X_FS = translation(0, 0, -0.105);
    }
    (right ? profile.right_leg : profile.left_leg) = leg;
  }
  profile.toe_length = 0.1356;
  profile.heel_length = 0.105;
  profile.ankle_height = 0.105;
  profile.sole_width = 0.138;
  profile.standing_waist_height = 0.648702;
  for (const char* p : {"RLEG_", "LLEG_"}) {
    profile.standing_posture[std::string(p) + "JOINT2"] = degToRad(-26);
    profile.standing_posture[std::string(p) + "JOINT3"] = degToRad(50);
    profile.standing_posture[std::string(p) + "JOINT4"] = degToRad(-24);
  }
  return Hrp2Legs{RobotModel("hrp2_legs", std::move(links), std::move(joints)), std::move(profile)};
}

}  // namespace clearstep::test
