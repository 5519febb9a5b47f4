#pragma once
/** @file Reading and writing mesh files. */
#include <clearstep/geometry/mesh.h>

#include <cstdint>
#include <string>
#include <vector>

namespace clearstep {

/** Limits that protect the loader from hostile or accidental huge inputs. */
struct MeshLoadLimits {
  std::uintmax_t max_file_bytes = 256u << 20;  ///< refuse larger files
  std::size_t max_triangles = 2'000'000;       ///< refuse meshes with more triangles
};

/** Loads every mesh of a file (STL, COLLADA or OBJ, by its extension, case-insensitive; other
 *  formats assimp could read are refused, to keep its less robust importers away from untrusted
 *  files) into one mesh in
 *  the file's own frame, metres assumed. Node transforms below the root are applied; the root
 *  node's transform is cleared the way ROS tools do, so a COLLADA file's up-axis conversion is
 *  ignored. A COLLADA `<unit meter="...">` is applied. Warnings are appended to `warnings`
 *  when given: degenerate triangles (a repeated vertex after welding equal positions) dropped,
 *  non-triangle faces ignored, and a mesh that is not closed (boundary or non-manifold edges:
 *  it still bounds distances, but a body completely inside it cannot be detected). Open and
 *  non-manifold meshes are warned about, not rejected, because many published models have them.
 *  COLLADA number lists (<float_array>, <int_array>, <p>, <vcount>, <v>) must hold only numbers,
 *  and exactly `count` of them where an array gives one (assimp loops on anything else).
 *  @throws std::runtime_error naming the file when it is missing, of another format, unreadable,
 *  over a limit, has no triangles or contains non-finite coordinates. */
TriangleMesh loadMesh(const std::string& path, const MeshLoadLimits& limits = {},
                      std::vector<std::string>* warnings = nullptr);

/** Writes a binary STL file. @throws std::runtime_error when the file cannot be written. */
void writeStl(const TriangleMesh& mesh, const std::string& path, const std::string& solid_name);

/** Writes a COLLADA 1.4.1 file with `<up_axis>Z_UP</up_axis>` and `<unit meter="1"/>`, one
 *  geometry named `name`. Numbers are written with 17 significant digits so that the file
 *  round-trips to the same doubles. @throws std::runtime_error when it cannot be written. */
void writeCollada(const TriangleMesh& mesh, const std::string& path, const std::string& name);

/** The version of the assimp library meshes are read with ("5.2.5"), for provenance. */
std::string assimpVersion();

}  // namespace clearstep
