// libFuzzer target: the URDF loader (loadRobotFromString) with the bad-input corpus's mesh
// directory as the model root (tests/bad_inputs/urdf: a box, broken and hostile meshes).
#include <clearstep/geometry/robot_loader.h>

#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  clearstep::RobotLoadOptions options;
  options.max_joints = 200;
  options.mesh_limits.max_triangles = 100000;
  options.mesh_limits.max_file_bytes = 1u << 20;
  clearstep::fuzz::expectOnlyInputErrors([&] {
    (void)clearstep::loadRobotFromString(text, CLEARSTEP_FUZZ_URDF_ROOT, "fuzz", options);
  });
  return 0;
}
