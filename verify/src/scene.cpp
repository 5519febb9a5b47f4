#include <clearstep/verify/scene.h>

#include <stdexcept>

namespace clearstep {

SceneBox obstacleBox(const Obstacle& obstacle, double x_near, const std::string& name) {
  validateObstacle(obstacle);
  SceneBox box;
  box.name = name;
  box.size = Eigen::Vector3d(obstacle.depth, obstacle.width, obstacle.height);
  box.p_WC = Eigen::Vector3d(x_near + 0.5 * obstacle.depth, 0.0, 0.5 * obstacle.height);
  return box;
}

Scene sceneFromPlan(const Plan& plan) {
  if (!plan.obstacle || !plan.obstacle_x)
    throw std::invalid_argument(
        "sceneFromPlan(): the plan records no obstacle (give one with --obstacle)");
  Scene scene;
  scene.obstacles.push_back(obstacleBox(*plan.obstacle, *plan.obstacle_x));
  return scene;
}

}  // namespace clearstep
