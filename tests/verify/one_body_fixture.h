#pragma once
// The one-body test robot of the collision and pitfall tests: a root link without geometry,
// a prismatic x joint "px" to a slider, a revolute y joint "ry" to an arm carrying one mesh,
// and the identity map between its plan joints and model coordinates.
#include "sampled_checks.h"

#include <clearstep/geometry/mesh.h>
#include <clearstep/geometry/robot_model.h>

#include <Eigen/Geometry>

#include <memory>

namespace clearstep::test {

/** root -> prismatic x "px" -> slider -> revolute y "ry" -> arm carrying `mesh` at
 *  `arm_offset` (m, in the arm's frame). Limits ±10 (m or rad), 100 per s and per s². With
 *  `root_mesh` the root carries that mesh at `root_offset` too (for self-collision tests). */
inline RobotModel oneBodyRobot(const TriangleMesh& mesh,
                               const Eigen::Vector3d& arm_offset = Eigen::Vector3d::Zero(),
                               const TriangleMesh* root_mesh = nullptr,
                               const Eigen::Vector3d& root_offset = Eigen::Vector3d::Zero()) {
  Link root, slider, arm;
  root.name = "root";
  slider.name = "slider";
  arm.name = "arm";
  root.inertial.mass = slider.inertial.mass = arm.inertial.mass = 1;
  LinkGeometry g;
  g.mesh = std::make_shared<const TriangleMesh>(mesh);
  g.X_LG.translation() = arm_offset;
  g.source = "test";
  g.hash = meshHash(mesh);
  arm.collision.push_back(g);
  if (root_mesh) {
    LinkGeometry r;
    r.mesh = std::make_shared<const TriangleMesh>(*root_mesh);
    r.X_LG.translation() = root_offset;
    r.source = "test";
    r.hash = meshHash(*root_mesh);
    root.collision.push_back(r);
  }
  Joint px, ry;
  px.name = "px";
  px.type = JointType::Prismatic;
  px.parent_link = 0;
  px.child_link = 1;
  px.axis_J = Eigen::Vector3d::UnitX();
  px.limits = {true, -10, 10, 100, 100};
  ry.name = "ry";
  ry.type = JointType::Revolute;
  ry.parent_link = 1;
  ry.child_link = 2;
  ry.axis_J = Eigen::Vector3d::UnitY();
  ry.limits = {true, -10, 10, 100, 100};
  return RobotModel("one", {root, slider, arm}, {px, ry});
}

/** Plan joints (px, ry) are model coordinates (0, 1). */
inline detail::PlanModelMap oneBodyMap() {
  detail::PlanModelMap m;
  m.q_of_plan_joint = {0, 1};
  m.plan_joint_of_q = {0, 1};
  return m;
}

}  // namespace clearstep::test
