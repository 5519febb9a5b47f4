#include "robot_options.h"

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <utility>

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
  app.add_option("--max-urdf-bytes", options.max_urdf_bytes, "Refuse larger URDF files")
      ->capture_default_str();
  app.add_option("--max-mesh-bytes", options.max_mesh_bytes, "Refuse larger mesh files")
      ->capture_default_str();
  app.add_option("--max-triangles", options.max_triangles,
                 "Refuse meshes with more triangles (per mesh file)")
      ->capture_default_str();
  app.add_option("--max-joints", options.max_joints, "Refuse robots with more joints")
      ->capture_default_str();
}

std::string bundledMeshesDir() {
  if (const char* env = std::getenv("CLEARSTEP_MESHES_DIR"); env && *env) return env;
  for (const char* dir : {CLEARSTEP_SOURCE_MESHES_DIR, CLEARSTEP_INSTALL_MESHES_DIR})
    if (fs::is_directory(dir)) return dir;
  throw std::runtime_error(std::string("bundled models not found in ") +
                           CLEARSTEP_SOURCE_MESHES_DIR + " or " + CLEARSTEP_INSTALL_MESHES_DIR +
                           "; set CLEARSTEP_MESHES_DIR or give --robot");
}

namespace {

/** The loader names a limit by its API field; on the command line, name the option too. */
[[noreturn]] void rethrowWithOptionHint(const std::runtime_error& e) {
  static const std::pair<const char*, const char*> kHints[] = {
      {"RobotLoadOptions::max_urdf_bytes", "--max-urdf-bytes"},
      {"MeshLoadLimits::max_file_bytes", "--max-mesh-bytes"},
      {"MeshLoadLimits::max_triangles", "--max-triangles"},
      {"RobotLoadOptions::max_joints", "--max-joints"}};
  const std::string what = e.what();
  for (const auto& [field, option] : kHints)
    if (what.find(field) != std::string::npos)
      throw std::runtime_error(what + "; raise it with " + option);
  throw;
}

}  // namespace

LoadedRobot loadSelectedRobot(const RobotOptions& options) {
  RobotLoadOptions load;
  load.max_urdf_bytes = options.max_urdf_bytes;
  load.mesh_limits.max_file_bytes = options.max_mesh_bytes;
  load.mesh_limits.max_triangles = options.max_triangles;
  load.max_joints = options.max_joints;
  for (const std::string& p : options.packages) {
    auto [name, dir] = parsePackageArgument(p);
    load.packages[name] = dir;
  }
  const std::string urdf =
      options.urdf.empty() ? bundledMeshesDir() + "/hrp2/hrp2.urdf" : options.urdf;
  LoadedRobot out{[&] {
                    try {
                      return loadRobot(urdf, load);
                    } catch (const std::runtime_error& e) {
                      rethrowWithOptionHint(e);
                    }
                  }(),
                  std::nullopt, urdf};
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
