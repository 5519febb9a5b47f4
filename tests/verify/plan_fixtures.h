#pragma once
// Builders of robots and plans for the verifier's tests: a biped with HRP-2 leg kinematics
// built in code (no files), the bundled HRP-2 when present, a standing plan, and a plan sampled
// from a function of time.
#include <clearstep/geometry/kinematics.h>
#include <clearstep/geometry/profile.h>
#include <clearstep/geometry/robot_loader.h>
#include <clearstep/geometry/robot_model.h>
#include <clearstep/planner/plan.h>
#include <clearstep/verify/scene.h>

#include <Eigen/Geometry>

#include <cmath>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace clearstep::test {

/** A model and the profile naming its legs. */
struct TestRobot {
  RobotModel model;
  RobotProfile profile;
};

inline double deg(double degrees) { return degrees * std::acos(-1.0) / 180.0; }

namespace fixture_detail {

inline Eigen::Isometry3d translation(double x, double y, double z) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

/** Inertia about the CoM of a solid box of the given mass and full extents, kg m^2. */
inline Eigen::Matrix3d boxInertia(double mass, double a, double b, double c) {
  return (mass / 12.0 * Eigen::Vector3d(b * b + c * c, a * a + c * c, a * a + b * b)).asDiagonal();
}

inline Link link(const std::string& name, double mass, const Eigen::Vector3d& p_LCm,
                 const Eigen::Vector3d& box) {
  Link l;
  l.name = name;
  l.inertial.mass = mass;
  l.inertial.p_LCm = p_LCm;
  l.inertial.I_Cm_L = boxInertia(mass, box.x(), box.y(), box.z());
  return l;
}

inline Joint joint(const std::string& name, int parent, int child, const Eigen::Isometry3d& X_PJ,
                   const Eigen::Vector3d& axis, double lower_deg, double upper_deg,
                   double velocity) {
  Joint j;
  j.name = name;
  j.type = JointType::Revolute;
  j.parent_link = parent;
  j.child_link = child;
  j.X_PJ = X_PJ;
  j.axis_J = axis;
  j.limits.has_position_limits = true;
  j.limits.lower = deg(lower_deg);
  j.limits.upper = deg(upper_deg);
  j.limits.velocity = velocity;
  j.limits.effort = 100;
  return j;
}

}  // namespace fixture_detail

/** "test_biped": WAIST (root, 15.03 kg), a chest pitch joint CHEST_JOINT1 (y axis, 0.35 m above
 *  the waist, limits −5°…60°, no velocity limit: velocity 0 as in a URDF that gives none) to
 *  CHEST (20 kg, CoM 0.2 m above the joint), and two legs with HRP-2's kinematics, limits
 *  (velocity limit 4 rad/s) and masses from ../shared/hrp2.md: RLEG_JOINT0..5 / LLEG_JOINT0..5,
 *  hip at (0, ∓0.060, 0), knee (0, ∓0.035, −0.300) from the hip, ankle (0, 0, −0.300) from the
 *  knee; foot link LINK5 (the ankle frame), the sole frame 0.105 m below it (X_FS). Every link
 *  has a box inertia. Profile: d1 = 0.1356, d2 = 0.105, h_f = 0.105, sole width 0.138 m; the
 *  sagittal outline of hrp2.md (thigh hip–knee segment, shank polygon, foot triangle ankle, toe,
 *  heel); half-sitting legs (0, 0, −26°, 50°, −24°, 0) with the waist height computed by FK so
 *  that the soles are at z = 0 to rounding. The feet are at y = ±0.095 m, the ankles at
 *  x = 0.3 (sin 26° − sin 24°) m. */
inline TestRobot makeTestBiped() {
  using namespace fixture_detail;
  const Eigen::Vector3d ex = Eigen::Vector3d::UnitX(), ey = Eigen::Vector3d::UnitY(),
                        ez = Eigen::Vector3d::UnitZ();
  std::vector<Link> links;
  std::vector<Joint> joints;
  links.push_back(link("WAIST", 15.0295, Eigen::Vector3d(0, 0, 0.05), {0.2, 0.3, 0.15}));
  links.push_back(link("CHEST", 20.0, Eigen::Vector3d(0, 0, 0.2), {0.25, 0.35, 0.4}));
  joints.push_back(joint("CHEST_JOINT1", 0, 1, translation(0, 0, 0.35), ey, -5, 60, 0.0));
  const double masses[6] = {1.23548, 0.80553, 2.07632, 1.74762, 0.65375, 1.63877};
  const Eigen::Vector3d coms[6] = {{0, 0, 0},     {0, 0, 0}, {0, 0, -0.15},
                                   {0, 0, -0.15}, {0, 0, 0}, {0.015, 0, -0.07}};
  const Eigen::Vector3d boxes[6] = {{0.08, 0.08, 0.08}, {0.08, 0.08, 0.08}, {0.12, 0.1, 0.3},
                                    {0.12, 0.1, 0.3},   {0.06, 0.06, 0.06}, {0.24, 0.138, 0.06}};
  RobotProfile profile;
  profile.robot_name = "test_biped";
  profile.waist_link = "WAIST";
  for (int side = 0; side < 2; ++side) {
    const bool right = side == 0;
    const double sy = right ? -1.0 : 1.0;
    const std::string prefix = right ? "RLEG_" : "LLEG_";
    double lim[6][2] = {{-45, 30}, {-35, 20}, {-125, 42}, {-2, 150}, {-75, 42}, {-20, 35}};
    if (!right) {
      for (int k : {0, 1, 5}) {
        const double lo = lim[k][0];
        lim[k][0] = -lim[k][1];
        lim[k][1] = -lo;
      }
    }
    const Eigen::Isometry3d places[6] = {
        translation(0, sy * 0.060, 0), Eigen::Isometry3d::Identity(),
        Eigen::Isometry3d::Identity(), translation(0, sy * 0.035, -0.300),
        translation(0, 0, -0.300),     Eigen::Isometry3d::Identity()};
    const Eigen::Vector3d axes[6] = {ez, ex, ey, ey, ey, ex};
    LegProfile leg;
    leg.name = right ? "right" : "left";
    int parent = 0;
    for (int k = 0; k < 6; ++k) {
      links.push_back(link(prefix + "LINK" + std::to_string(k), masses[k], coms[k], boxes[k]));
      const int child = static_cast<int>(links.size()) - 1;
      joints.push_back(joint(prefix + "JOINT" + std::to_string(k), parent, child, places[k],
                             axes[k], lim[k][0], lim[k][1], 4.0));
      leg.joints.push_back(joints.back().name);
      parent = child;
    }
    leg.thigh_link = prefix + "LINK2";
    leg.shank_link = prefix + "LINK3";
    leg.foot_link = prefix + "LINK5";
    leg.X_FS = translation(0, 0, -0.105);
    (right ? profile.right_leg : profile.left_leg) = leg;
    for (int k : {2, 3, 4})
      profile.standing_posture[prefix + "JOINT" + std::to_string(k)] =
          deg(k == 2 ? -26.0 : (k == 3 ? 50.0 : -24.0));
  }
  profile.toe_length = 0.1356;
  profile.heel_length = 0.105;
  profile.ankle_height = 0.105;
  profile.sole_width = 0.138;
  const double r = 0.118;
  profile.outline.thigh = {Point2(0, 0), Point2(0, -0.300)};
  profile.outline.shank = {Point2(r * std::cos(deg(60)), r * std::sin(deg(60))),
                           Point2(r * std::cos(deg(30)), r * std::sin(deg(30))),
                           Point2(r, 0),
                           Point2(0.0772, -0.2253),
                           Point2(-0.0772, -0.2492),
                           Point2(-0.0163, -0.0939),
                           Point2(-0.0322, -0.0183)};
  profile.outline.foot = {Point2(0, 0), Point2(profile.toe_length, -profile.ankle_height),
                          Point2(-profile.heel_length, -profile.ankle_height)};
  RobotModel model("test_biped", std::move(links), std::move(joints));
  // Waist height that puts the right sole (and, by symmetry, the left) at z = 0.
  const auto X_WL = forwardKinematics(model, Eigen::Isometry3d::Identity(),
                                      standingConfiguration(profile, model));
  const Eigen::Isometry3d X_WS =
      X_WL[static_cast<std::size_t>(model.linkIndex("RLEG_LINK5"))] * profile.right_leg.X_FS;
  profile.standing_waist_height = -X_WS.translation().z();
  return TestRobot{std::move(model), std::move(profile)};
}

/** The bundled HRP-2 (meshes/hrp2/hrp2.urdf and hrp2_profile.json), or nothing when either
 *  file is absent (it is generated by another tool). */
inline std::optional<TestRobot> loadBundledHrp2() {
  const std::string dir = std::string(CLEARSTEP_MESHES_DIR) + "/hrp2/";
  if (!std::filesystem::exists(dir + "hrp2.urdf") ||
      !std::filesystem::exists(dir + "hrp2_profile.json"))
    return std::nullopt;
  RobotModel model = loadRobot(dir + "hrp2.urdf");
  RobotProfile profile = loadProfile(dir + "hrp2_profile.json", model);
  return TestRobot{std::move(model), std::move(profile)};
}

/** The moving joints of the model, in configuration order. */
inline std::vector<std::string> movingJointNames(const RobotModel& model) {
  std::vector<std::string> names;
  for (int i = 0; i < model.nq(); ++i)
    names.push_back(model.joints()[static_cast<std::size_t>(model.jointOfQ(i))].name);
  return names;
}

/** The standing base pose: identity orientation, origin (0, 0, standing_waist_height). */
inline Eigen::Isometry3d standingBasePose(const RobotProfile& profile) {
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.translation() = Eigen::Vector3d(0, 0, profile.standing_waist_height);
  return X_WB;
}

/** A whole-body pose: base pose and q in the model's configuration order (size nq). */
struct FixturePose {
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  Eigen::VectorXd q;
};

/** `n` equally spaced times from a to b inclusive (n >= 2). */
inline std::vector<double> linspace(double a, double b, int n) {
  std::vector<double> t;
  for (int i = 0; i < n; ++i) t.push_back(a + (b - a) * i / (n - 1));
  return t;
}

/** A plan through f(t) at the given waypoint times, over all moving joints of the model (in
 *  model order); joint and base velocities by central differences of f with step dt (exact up
 *  to rounding for f quadratic in t, so the cubic Hermite plan then reproduces f). Support
 *  intervals default to one double-support interval over the whole span. */
inline Plan planFromFunction(const RobotModel& model, const std::vector<double>& times,
                             const std::function<FixturePose(double)>& f,
                             std::vector<SupportInterval> support = {}, double dt = 1e-5) {
  std::vector<PlanWaypoint> waypoints;
  for (double t : times) {
    const FixturePose p = f(t), pm = f(t - dt), pp = f(t + dt);
    PlanWaypoint w;
    w.t = t;
    w.p_WB = p.X_WB.translation();
    w.R_WB = Eigen::Quaterniond(p.X_WB.linear()).normalized();
    w.v_WB = (pp.X_WB.translation() - pm.X_WB.translation()) / (2 * dt);
    w.q = p.q;
    w.qdot = (pp.q - pm.q) / (2 * dt);
    waypoints.push_back(std::move(w));
  }
  if (support.empty()) support.push_back({times.front(), times.back(), Support::Double, "stand"});
  return Plan(model.name(), movingJointNames(model), std::move(waypoints), std::move(support));
}

/** A plan through explicit waypoints (joint positions and velocities in model order) with a
 *  fixed base pose. Support defaults to double support over the whole span. */
inline Plan planThroughWaypoints(const RobotModel& model, const Eigen::Isometry3d& X_WB,
                                 const std::vector<double>& times,
                                 const std::vector<Eigen::VectorXd>& q,
                                 const std::vector<Eigen::VectorXd>& qdot,
                                 std::vector<SupportInterval> support = {}) {
  std::vector<PlanWaypoint> waypoints;
  for (std::size_t k = 0; k < times.size(); ++k) {
    PlanWaypoint w;
    w.t = times[k];
    w.p_WB = X_WB.translation();
    w.R_WB = Eigen::Quaterniond(X_WB.linear()).normalized();
    w.q = q.at(k);
    w.qdot = qdot.at(k);
    waypoints.push_back(std::move(w));
  }
  if (support.empty()) support.push_back({times.front(), times.back(), Support::Double, "stand"});
  return Plan(model.name(), movingJointNames(model), std::move(waypoints), std::move(support));
}

/** Standing still at the profile's posture and waist height over [0, duration] (5 waypoints). */
inline Plan standingPlan(const TestRobot& robot, double duration = 1.0,
                         std::vector<SupportInterval> support = {}) {
  const FixturePose pose{standingBasePose(robot.profile),
                         standingConfiguration(robot.profile, robot.model)};
  return planFromFunction(
      robot.model, linspace(0, duration, 5), [pose](double) { return pose; }, std::move(support));
}

/** A scene with one box on the floor, near face at x_near, 1 m wide (m). */
inline Scene boxAt(double x_near, double depth, double height) {
  Scene s;
  s.obstacles.push_back(obstacleBox(Obstacle{depth, height, 1.0}, x_near));
  return s;
}

}  // namespace clearstep::test
