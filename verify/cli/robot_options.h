#pragma once
// Robot selection shared by every command: --robot, --package, --profile.
#include <clearstep/geometry/profile.h>
#include <clearstep/geometry/robot_loader.h>

#include <CLI/CLI.hpp>

#include <optional>
#include <string>
#include <vector>

namespace clearstep::cli {

/** Exit codes of DESIGN.md. */
enum ExitCode { kSafe = 0, kUnsafe = 1, kInputError = 2, kUnknown = 3, kInternalError = 4 };

struct RobotOptions {
  std::string urdf;                   ///< empty: the bundled HRP-2
  std::vector<std::string> packages;  ///< NAME=DIR
  std::string profile;                ///< empty: <urdf stem>_profile.json beside the URDF, if any
  bool no_profile = false;
  /** Input limits (RobotLoadOptions, MeshLoadLimits); the defaults are theirs. */
  std::uintmax_t max_urdf_bytes = RobotLoadOptions{}.max_urdf_bytes;
  std::uintmax_t max_mesh_bytes = MeshLoadLimits{}.max_file_bytes;
  std::size_t max_triangles = MeshLoadLimits{}.max_triangles;
  std::size_t max_joints = RobotLoadOptions{}.max_joints;
};

/** Adds --robot, --package, --profile, --no-profile and the input limits (--max-urdf-bytes,
 *  --max-mesh-bytes, --max-triangles, --max-joints) to a (sub)command. */
void addRobotOptions(CLI::App& app, RobotOptions& options);

/** The loaded robot and, when one was found or given, its profile. */
struct LoadedRobot {
  RobotModel model;
  std::optional<RobotProfile> profile;
  std::string urdf_path;
};

/** Loads what the options select. @throws std::runtime_error with a clear message; a limit
 *  that was hit is named by its command-line option. */
LoadedRobot loadSelectedRobot(const RobotOptions& options);

/** Directory of the bundled models: $CLEARSTEP_MESHES_DIR, the source tree's meshes/, or the
 *  installed data directory, whichever exists first. */
std::string bundledMeshesDir();

}  // namespace clearstep::cli
