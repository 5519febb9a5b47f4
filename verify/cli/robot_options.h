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
};

/** Adds --robot, --package, --profile and --no-profile to a (sub)command. */
void addRobotOptions(CLI::App& app, RobotOptions& options);

/** The loaded robot and, when one was found or given, its profile. */
struct LoadedRobot {
  RobotModel model;
  std::optional<RobotProfile> profile;
  std::string urdf_path;
};

/** Loads what the options select. @throws std::runtime_error with a clear message. */
LoadedRobot loadSelectedRobot(const RobotOptions& options);

/** Directory of the bundled models: $CLEARSTEP_MESHES_DIR, the source tree's meshes/, or the
 *  installed data directory, whichever exists first. */
std::string bundledMeshesDir();

}  // namespace clearstep::cli
