// libFuzzer target: the mesh loader (loadMesh, through assimp). The first byte picks the file
// extension (.stl, .dae, .obj, or .ply, which must be refused), the rest is the file.
#include <clearstep/geometry/mesh_io.h>

#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const char* const kExtensions[] = {".stl", ".dae", ".obj", ".ply"};
  const std::string path = clearstep::fuzz::writeTemp(data + 1, size - 1, kExtensions[data[0] % 4]);
  clearstep::MeshLoadLimits limits;
  limits.max_triangles = 100000;
  limits.max_file_bytes = 1u << 20;
  std::vector<std::string> warnings;
  clearstep::fuzz::expectOnlyInputErrors(
      [&] { (void)clearstep::loadMesh(path, limits, &warnings); });
  return 0;
}
