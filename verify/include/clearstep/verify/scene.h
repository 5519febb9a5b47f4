#pragma once
/** @file What the robot must not touch: box obstacles and the floor. */
#include <clearstep/planner/plan.h>

#include <Eigen/Core>

#include <string>
#include <vector>

namespace clearstep {

/** An axis-aligned box in the world frame W. */
struct SceneBox {
  std::string name;
  Eigen::Vector3d p_WC = Eigen::Vector3d::Zero();  ///< centre, m
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  ///< full extents along x, y, z, m
};

/** The environment of a plan. The floor is the plane z = 0 of W (the robot stays above it). */
struct Scene {
  std::vector<SceneBox> obstacles;
  bool floor = true;
};

/** The scene a plan records: its obstacle box with the near face at plan.obstacle_x, centred
 *  on y = 0, standing on the floor, plus the floor.
 *  @throws std::invalid_argument when the plan records no obstacle or obstacle position. */
Scene sceneFromPlan(const Plan& plan);

/** The box of an obstacle whose near face is at x_near. */
SceneBox obstacleBox(const Obstacle& obstacle, double x_near, const std::string& name = "obstacle");

}  // namespace clearstep
