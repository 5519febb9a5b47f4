#include "robot_options.h"

#include <cstdlib>
#include <filesystem>

namespace clearstep::cli {

namespace fs = std::filesystem;

void addRobotOptions(CLI::App& app, RobotOptions& options) {
  app.add_option("--robot", options.urdf,
                 "Robot URDF file (default: the bundled HRP-2, meshes/hrp2/hrp2.urdf)");
  app.add_option("--package", options.packages,
                 "Resolve package://NAME/ mesh URIs to DIR (NAME=DIR; repeatable)");
  app.add_option(
      "--profile", options.profile,
      "Robot profile JSON (default: <urdf name>_profile.json beside the URDF, if present)");
  app.add_flag("--no-profile", options.no_profile, "Do not look for a robot profile");
}

std::string bundledMeshesDir() {
  if (const char* env = std::getenv("CLEARSTEP_MESHES_DIR"); env && *env) return env;
  for (const char* dir : {CLEARSTEP_SOURCE_MESHES_DIR, CLEARSTEP_INSTALL_MESHES_DIR})
    if (fs::is_directory(dir)) return dir;
  throw std::runtime_error(std::string("bundled models not found in ") +
                           CLEARSTEP_SOURCE_MESHES_DIR + " or " + CLEARSTEP_INSTALL_MESHES_DIR +
                           "; set CLEARSTEP_MESHES_DIR or give --robot");
}

LoadedRobot loadSelectedRobot(const RobotOptions& options) {
  RobotLoadOptions load;
  for (const std::string& p : options.packages) {
    auto [name, dir] = parsePackageArgument(p);
    load.packages[name] = dir;
  }
  const std::string urdf =
      options.urdf.empty() ? bundledMeshesDir() + "/hrp2/hrp2.urdf" : options.urdf;
  LoadedRobot out{loadRobot(urdf, load), std::nullopt, urdf};
  if (options.no_profile) return out;
  std::string profile = options.profile;
  if (profile.empty()) {
    const fs::path guess =
        fs::path(urdf).parent_path() / (fs::path(urdf).stem().string() + "_profile.json");
    if (fs::is_regular_file(guess)) profile = guess.string();
  }
  if (!profile.empty()) out.profile = loadProfile(profile, out.model);
  return out;
}

}  // namespace clearstep::cli
