#pragma once
/** @file A robot's summary: what `clearstep model` prints. */
#include <clearstep/geometry/profile.h>
#include <clearstep/geometry/robot_model.h>

#include <Eigen/Geometry>

#include <optional>
#include <string>
#include <vector>

namespace clearstep {

/** One mesh of a link as loaded. */
struct MeshSummary {
  std::string link;
  std::string role;    ///< "collision" or "visual"
  std::string source;  ///< resolved path or primitive name
  std::size_t triangles = 0;
  std::string hash;
};

/** Facts about a loaded model (and its profile, when given). */
struct ModelSummary {
  std::string name, source;
  std::size_t links = 0, moving_joints = 0, fixed_joints = 0;
  double total_mass = 0;                     ///< kg
  std::optional<double> leg_mass;            ///< kg, both legs (needs a profile)
  std::optional<double> share_outside_legs;  ///< fraction of the total mass (needs a profile)
  std::vector<MeshSummary> meshes;
  std::size_t collision_triangles = 0;
  /** Bounding box of all collision geometry at q = 0 with the base at the world origin, m. */
  Eigen::AlignedBox3d bbox_zero;
  /** Same at the profile's standing posture, base at the standing waist height (needs a profile).
   */
  std::optional<Eigen::AlignedBox3d> bbox_standing;
  std::vector<std::string> warnings;
};

/** Bounding box (world frame) of every link's collision geometry at the given link poses. */
Eigen::AlignedBox3d collisionBoundingBox(const RobotModel& model,
                                         const std::vector<Eigen::Isometry3d>& X_WL);

/** Links below the first joint of each leg (both legs), for mass shares. */
std::vector<int> legLinks(const RobotModel& model, const RobotProfile& profile);

/** The base pose of the standing posture: the waist above the origin at the height that puts
 *  the soles (the mean of both sole frames) on the floor z = 0. The profile's
 *  standing_waist_height is the stated value (HRP-2: 0.648702 m, rounded to the micrometre);
 *  this computes it from the kinematics. */
Eigen::Isometry3d standingBasePose(const RobotModel& model, const RobotProfile& profile);

ModelSummary summarize(const RobotModel& model, const RobotProfile* profile = nullptr);

}  // namespace clearstep
