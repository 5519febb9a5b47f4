#pragma once
/** @file Loading a RobotModel from URDF (urdfdom) with meshes read through assimp. */
#include <clearstep/geometry/mesh_io.h>
#include <clearstep/geometry/robot_model.h>

#include <map>
#include <string>
#include <vector>

namespace clearstep {

/** How mesh references in a URDF are resolved and what is accepted. */
struct RobotLoadOptions {
  /** `package://NAME/rest` resolves to `packages.at(NAME)/rest`. */
  std::map<std::string, std::string> packages;
  /** Extra directories a mesh may be read from. The URDF's own directory and every package
   *  directory are always roots. A `package://NAME/` not given in `packages` resolves to the
   *  nearest directory named NAME above the URDF (the ROS layout), with a warning. A resolved
   *  path (after following symlinks) outside every root is refused. */
  std::vector<std::string> search_roots;
  MeshLoadLimits mesh_limits;
  std::uintmax_t max_urdf_bytes = 16u << 20;  ///< refuse larger URDF files
  std::size_t max_joints = 1000;              ///< refuse models with more joints
  bool load_visual = true;                    ///< also load visual meshes
};

/** Loads a URDF file. Relative mesh paths resolve against the URDF's directory; `file://`
 *  URIs and absolute paths are accepted only inside a root. URDF `<origin>` and mesh `scale`
 *  are applied; primitives are tessellated.
 *  @throws std::runtime_error whose message names the file and the element (link, joint or
 *  mesh) for every failure: unreadable or invalid XML, unknown parent/child, cycle, NaN or
 *  infinite numbers, zero axis, negative mass, missing or unreadable mesh, path outside the
 *  roots, unsupported joint type. */
RobotModel loadRobot(const std::string& urdf_path, const RobotLoadOptions& options = {});

/** Same, from URDF text; `base_dir` plays the role of the URDF's directory and `label` names the
 *  source in messages. */
RobotModel loadRobotFromString(const std::string& urdf_xml, const std::string& base_dir,
                               const std::string& label, const RobotLoadOptions& options = {});

/** Parses "NAME=DIR". @throws std::invalid_argument on a malformed argument. */
std::pair<std::string, std::string> parsePackageArgument(const std::string& arg);

}  // namespace clearstep
