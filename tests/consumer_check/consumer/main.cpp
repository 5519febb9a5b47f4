// A program built against the installed clearstep package: loads the bundled HRP-2 from the
// installed data directory and prints its mass. Fails (non-zero) on any error.
#include <clearstep/geometry/kinematics.h>
#include <clearstep/geometry/robot_loader.h>

#include <iostream>

int main() {
  try {
    const std::string urdf = std::string(CLEARSTEP_MESHES_DIR) + "/hrp2/hrp2.urdf";
    const clearstep::RobotModel model = clearstep::loadRobot(urdf);
    const auto poses = clearstep::forwardKinematics(model, Eigen::Isometry3d::Identity(),
                                                    model.zeroConfiguration());
    const Eigen::Vector3d com = clearstep::centerOfMass(model, poses);
    std::cout << model.name() << ": " << model.links().size() << " links, " << model.totalMass()
              << " kg, CoM z " << com.z() << " m\n";
    return model.nq() == 30 ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "consumer: " << e.what() << "\n";
    return 1;
  }
}
