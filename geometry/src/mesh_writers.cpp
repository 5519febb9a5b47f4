// Mesh writers: binary STL and COLLADA 1.4.1. Both are deterministic (no timestamps, no
// locale dependence), so generated files can be compared byte for byte.
#include <clearstep/geometry/mesh_io.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>

namespace clearstep {

namespace {

void appendLe32(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFFu));
}

void appendFloat(std::string& out, double v) {
  const float f = static_cast<float>(v);
  std::uint32_t bits = 0;
  static_assert(sizeof bits == sizeof f, "float must be 32 bits");
  std::memcpy(&bits, &f, sizeof f);
  appendLe32(out, bits);
}

void checkIndices(const TriangleMesh& mesh, const char* fn, const std::string& path) {
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int i : mesh.triangles[t])
      if (i < 0 || static_cast<std::size_t>(i) >= mesh.vertices.size())
        throw std::runtime_error(std::string(fn) + ": " + path + ": triangle " + std::to_string(t) +
                                 " has vertex index " + std::to_string(i) + "; the mesh has " +
                                 std::to_string(mesh.vertices.size()) + " vertices");
}

void writeFile(const std::string& path, const std::string& bytes, const char* fn) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error(std::string(fn) + ": cannot open " + path + " for writing");
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) throw std::runtime_error(std::string(fn) + ": writing " + path + " failed");
}

/** %.17g, independent of the global C++ locale (snprintf uses the "C" locale unless the
 *  program calls setlocale, which clearstep never does). */
std::string g17(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

/** Characters allowed in XML ids/names: keep [A-Za-z0-9_.-], replace the rest by '_'. */
std::string xmlId(const std::string& name) {
  std::string out = name.empty() ? std::string("mesh") : name;
  for (char& c : out) {
    const bool ok = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-' || c == '.';
    if (!ok) c = '_';
  }
  if (!((out[0] >= 'A' && out[0] <= 'Z') || (out[0] >= 'a' && out[0] <= 'z') || out[0] == '_'))
    out = "_" + out;
  return out;
}

}  // namespace

void writeStl(const TriangleMesh& mesh, const std::string& path, const std::string& solid_name) {
  checkIndices(mesh, "writeStl()", path);
  if (mesh.triangles.size() > 0xFFFFFFFFull)
    throw std::runtime_error("writeStl(): " + path + ": too many triangles for STL");
  std::string bytes;
  bytes.reserve(84 + 50 * mesh.triangles.size());
  // 80-byte header. It must not start with "solid", which would make readers take the file
  // for ASCII STL.
  std::string header = "clearstep binary STL: " + solid_name;
  header.resize(80, ' ');
  bytes += header;
  appendLe32(bytes, static_cast<std::uint32_t>(mesh.triangles.size()));
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[static_cast<std::size_t>(t[0])];
    const Eigen::Vector3d& b = mesh.vertices[static_cast<std::size_t>(t[1])];
    const Eigen::Vector3d& c = mesh.vertices[static_cast<std::size_t>(t[2])];
    Eigen::Vector3d n = (b - a).cross(c - a);
    const double len = n.norm();
    n = len > 0 ? Eigen::Vector3d(n / len) : Eigen::Vector3d::Zero();
    for (int i = 0; i < 3; ++i) appendFloat(bytes, n[i]);
    for (const Eigen::Vector3d* p : {&a, &b, &c})
      for (int i = 0; i < 3; ++i) appendFloat(bytes, (*p)[i]);
    bytes.push_back('\0');  // attribute byte count (uint16) = 0
    bytes.push_back('\0');
  }
  writeFile(path, bytes, "writeStl()");
}

void writeCollada(const TriangleMesh& mesh, const std::string& path, const std::string& name) {
  checkIndices(mesh, "writeCollada()", path);
  const std::string id = xmlId(name);
  std::string s;
  s.reserve(200 + 60 * mesh.vertices.size() + 24 * mesh.triangles.size());
  s += "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n";
  s += "<COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" version=\"1.4.1\">\n";
  s += "  <asset>\n";
  s += "    <contributor><authoring_tool>clearstep</authoring_tool></contributor>\n";
  // COLLADA requires these two; a fixed value keeps the file reproducible.
  s += "    <created>2000-01-01T00:00:00Z</created>\n";
  s += "    <modified>2000-01-01T00:00:00Z</modified>\n";
  s += "    <unit name=\"meter\" meter=\"1\"/>\n";
  s += "    <up_axis>Z_UP</up_axis>\n";
  s += "  </asset>\n";
  s += "  <library_effects>\n";
  s += "    <effect id=\"" + id + "-effect\">\n";
  s += "      <profile_COMMON><technique sid=\"common\"><lambert>\n";
  s += "        <diffuse><color>0.7 0.7 0.72 1</color></diffuse>\n";
  s += "      </lambert></technique></profile_COMMON>\n";
  s += "    </effect>\n";
  s += "  </library_effects>\n";
  s += "  <library_materials>\n";
  s += "    <material id=\"" + id + "-material\" name=\"" + id + "-material\">\n";
  s += "      <instance_effect url=\"#" + id + "-effect\"/>\n";
  s += "    </material>\n";
  s += "  </library_materials>\n";
  s += "  <library_geometries>\n";
  s += "    <geometry id=\"" + id + "-mesh\" name=\"" + id + "\">\n";
  s += "      <mesh>\n";
  s += "        <source id=\"" + id + "-positions\">\n";
  s += "          <float_array id=\"" + id + "-positions-array\" count=\"" +
       std::to_string(3 * mesh.vertices.size()) + "\">";
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Eigen::Vector3d& p = mesh.vertices[i];
    s += (i == 0 ? "" : " ") + g17(p.x()) + " " + g17(p.y()) + " " + g17(p.z());
  }
  s += "</float_array>\n";
  s += "          <technique_common>\n";
  s += "            <accessor source=\"#" + id + "-positions-array\" count=\"" +
       std::to_string(mesh.vertices.size()) + "\" stride=\"3\">\n";
  s += "              <param name=\"X\" type=\"float\"/>\n";
  s += "              <param name=\"Y\" type=\"float\"/>\n";
  s += "              <param name=\"Z\" type=\"float\"/>\n";
  s += "            </accessor>\n";
  s += "          </technique_common>\n";
  s += "        </source>\n";
  s += "        <vertices id=\"" + id + "-vertices\">\n";
  s += "          <input semantic=\"POSITION\" source=\"#" + id + "-positions\"/>\n";
  s += "        </vertices>\n";
  s += "        <triangles material=\"material0\" count=\"" +
       std::to_string(mesh.triangles.size()) + "\">\n";
  s += "          <input semantic=\"VERTEX\" source=\"#" + id + "-vertices\" offset=\"0\"/>\n";
  s += "          <p>";
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    s += (t == 0 ? "" : " ") + std::to_string(tri[0]) + " " + std::to_string(tri[1]) + " " +
         std::to_string(tri[2]);
  }
  s += "</p>\n";
  s += "        </triangles>\n";
  s += "      </mesh>\n";
  s += "    </geometry>\n";
  s += "  </library_geometries>\n";
  s += "  <library_visual_scenes>\n";
  s += "    <visual_scene id=\"Scene\" name=\"Scene\">\n";
  s += "      <node id=\"" + id + "\" name=\"" + id + "\">\n";
  s += "        <instance_geometry url=\"#" + id + "-mesh\">\n";
  s += "          <bind_material><technique_common>\n";
  s += "            <instance_material symbol=\"material0\" target=\"#" + id + "-material\"/>\n";
  s += "          </technique_common></bind_material>\n";
  s += "        </instance_geometry>\n";
  s += "      </node>\n";
  s += "    </visual_scene>\n";
  s += "  </library_visual_scenes>\n";
  s += "  <scene>\n";
  s += "    <instance_visual_scene url=\"#Scene\"/>\n";
  s += "  </scene>\n";
  s += "</COLLADA>\n";
  writeFile(path, s, "writeCollada()");
}

}  // namespace clearstep
