// Mesh loading through assimp. assimp types stay in this file.
#include <clearstep/geometry/mesh_io.h>

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/version.h>
#include <assimp/Importer.hpp>

#include <array>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <regex>
#include <sstream>
#include <stdexcept>

namespace clearstep {

namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw std::runtime_error("loadMesh(): " + path + ": " + what);
}

std::string lowerExtension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

bool isCollada(const std::string& path) { return lowerExtension(path) == ".dae"; }

/** The formats read (by extension; assimp then uses only that importer). assimp's other
 *  importers are not exposed to untrusted files: its PLY importer, for one, loops for minutes
 *  and leaks on a malformed 316-byte file (found by fuzz_mesh). */
constexpr const char* kMeshFormats[] = {".stl", ".dae", ".obj"};

/** COLLADA <unit meter="..."/> scale, read from the file's asset header as ROS tools (rviz)
 *  do; 1 when absent. assimp puts this factor into the root transform, which we clear. */
double colladaUnitScale(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string head(16384, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  static const std::regex unit_re(R"(<unit[^>]*\bmeter\s*=\s*["']([^"']+)["'])");
  std::smatch m;
  if (!std::regex_search(head, m, unit_re)) return 1.0;
  double scale = 0;
  try {
    std::size_t used = 0;
    scale = std::stod(m[1].str(), &used);
    if (used != m[1].str().size()) scale = 0;
  } catch (const std::exception&) {
    scale = 0;
  }
  if (!(scale > 0) || !std::isfinite(scale))
    fail(path, "<unit meter=\"" + m[1].str() + "\"> is not a positive number");
  return scale;
}

/** The value of attribute `name` in an element's attribute text (name="value", the name
 *  preceded by white space), or nothing. */
std::optional<std::string> attributeValue(const std::string& attrs, const std::string& name) {
  const std::string key = name + "=\"";
  for (std::size_t at = attrs.find(key); at != std::string::npos; at = attrs.find(key, at + 1)) {
    if (at > 0 && !std::isspace(static_cast<unsigned char>(attrs[at - 1]))) continue;
    const std::size_t begin = at + key.size(), end = attrs.find('"', begin);
    return attrs.substr(begin, (end == std::string::npos ? attrs.size() : end) - begin);
  }
  return std::nullopt;
}

/** Calls f(at, name_end, gt) for each start tag "<tag" in text whose name ends there (followed
 *  by '>', '/' or white space: <param> is not a <p>); gt is the position of the next '>', or
 *  npos. f returns where the search goes on (clamped to at least name_end). */
template <class F>
void forEachStartTag(const std::string& text, const std::string& tag, F f) {
  const std::string open = "<" + tag;
  for (std::size_t at = text.find(open); at != std::string::npos;) {
    const std::size_t name_end = at + open.size();
    std::size_t next = name_end;
    if (name_end < text.size() && (text[name_end] == '>' || text[name_end] == '/' ||
                                   std::isspace(static_cast<unsigned char>(text[name_end]))))
      next = std::max(name_end, f(at, name_end, text.find('>', name_end)));
    at = text.find(open, next);
  }
}

/** True when the token is an optionally signed integer (integers) or decimal number: digits
 *  with at most one '.', at least one digit before an optional exponent, and an exponent of
 *  optionally signed digits. */
bool isNumberToken(const std::string& t, bool integers) {
  std::size_t i = 0;
  if (i < t.size() && (t[i] == '+' || t[i] == '-')) ++i;
  std::size_t digits = 0;
  bool point = false;
  for (; i < t.size(); ++i) {
    const char c = t[i];
    if (c >= '0' && c <= '9') {
      ++digits;
    } else if (c == '.' && !point && !integers) {
      point = true;
    } else {
      break;
    }
  }
  if (digits == 0) return false;
  if (i < t.size() && !integers && (t[i] == 'e' || t[i] == 'E')) {
    ++i;
    if (i < t.size() && (t[i] == '+' || t[i] == '-')) ++i;
    std::size_t exponent = 0;
    for (; i < t.size() && t[i] >= '0' && t[i] <= '9'; ++i) ++exponent;
    if (exponent == 0) return false;
  }
  return i == t.size();
}

/** assimp 5.2's COLLADA importer loops, allocating gigabytes, on a number list holding a
 *  non-numeric byte or more numbers than its `count` (found by fuzz_mesh: 2.4 GB and minutes
 *  for a 1 kB file), and reads through a null pointer on a <float_array> without `count`
 *  (found by fuzz_mesh too). The arrays must have the `count` the COLLADA schema requires of
 *  them, and the number lists (<float_array>, <int_array>, <p>, <vcount>, <v>) are checked
 *  before assimp reads them: only number characters, and exactly `count` numbers where given. */
void checkColladaNumberLists(const std::string& path, std::uintmax_t bytes) {
  std::ifstream in(path, std::ios::binary);
  std::string text(static_cast<std::size_t>(bytes), '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  for (const std::string tag :
       {"float_array", "int_array", "bool_array", "Name_array", "IDREF_array"})
    forEachStartTag(text, tag, [&](std::size_t at, std::size_t name_end, std::size_t gt) {
      const std::string attrs =
          text.substr(name_end, (gt == std::string::npos ? text.size() : gt) - name_end);
      if (!attributeValue(attrs, "count"))
        fail(path, "COLLADA <" + tag + "> at byte " + std::to_string(at) +
                       " has no count attribute (the COLLADA schema requires one)");
      return name_end;
    });
  for (const std::string tag : {"float_array", "int_array", "p", "vcount", "v"}) {
    const std::string close = "</" + tag + ">";
    forEachStartTag(text, tag, [&](std::size_t, std::size_t name_end, std::size_t gt) {
      if (gt == std::string::npos) return text.size();
      if (text[gt - 1] == '/') return gt;  // empty element
      const std::size_t end = text.find(close, gt);
      if (end == std::string::npos) fail(path, "COLLADA <" + tag + "> is not closed");
      // Every whitespace-separated token must be a whole number: an integer in the index and
      // integer lists, a decimal number in <float_array>. (A lone "." in a <p> list made
      // assimp allocate 2.4 GB: fuzz_mesh, 2026-12-23.)
      const bool integers = tag != "float_array";
      std::size_t numbers = 0;
      for (std::size_t i = gt + 1; i < end;) {
        if (std::isspace(static_cast<unsigned char>(text[i]))) {
          ++i;
          continue;
        }
        std::size_t j = i;
        while (j < end && !std::isspace(static_cast<unsigned char>(text[j]))) ++j;
        const std::string token = text.substr(i, j - i);
        if (!isNumberToken(token, integers)) {
          std::string shown;  // printable, at most 40 bytes
          for (std::size_t k = 0; k < token.size() && k < 40; ++k) {
            const unsigned char c = static_cast<unsigned char>(token[k]);
            static const char* const kHex = "0123456789abcdef";
            if (std::isprint(c))
              shown += static_cast<char>(c);
            else
              shown += std::string("\\x") + kHex[c >> 4] + kHex[c & 15];
          }
          fail(path, "COLLADA <" + tag + "> holds '" + shown + "' at byte " + std::to_string(i) +
                         ": not part of a number list (" + (integers ? "integers" : "numbers") +
                         " only)");
        }
        ++numbers;
        i = j;
      }
      const std::optional<std::string> count =
          attributeValue(text.substr(name_end, gt - name_end), "count");
      if (count && (tag == "float_array" || tag == "int_array")) {
        const std::string& digits = *count;
        if (digits.empty() || digits.size() > 18 ||
            digits.find_first_not_of("0123456789") != std::string::npos ||
            std::stoull(digits) != numbers)
          fail(path, "COLLADA <" + tag + " count=\"" + digits + "\"> holds " +
                         std::to_string(numbers) + " numbers");
      }
      return end;
    });
  }
}

struct Collector {
  const std::string& path;
  const MeshLoadLimits& limits;
  TriangleMesh mesh;
  std::map<std::array<double, 3>, int> index_of;  // exact-position weld
  std::size_t dropped_degenerate = 0;
  std::size_t non_triangles = 0;

  int vertex(const Eigen::Vector3d& p) {
    if (!p.allFinite()) fail(path, "a vertex coordinate is not finite");
    const std::array<double, 3> key{p.x(), p.y(), p.z()};
    auto [it, inserted] = index_of.emplace(key, static_cast<int>(mesh.vertices.size()));
    if (inserted) mesh.vertices.push_back(p);
    return it->second;
  }

  void addMeshes(const aiScene* scene, const aiNode* node, const aiMatrix4x4& X) {
    for (unsigned k = 0; k < node->mNumMeshes; ++k) {
      if (node->mMeshes[k] >= scene->mNumMeshes) fail(path, "a node refers to a missing mesh");
      const aiMesh* m = scene->mMeshes[node->mMeshes[k]];
      for (unsigned f = 0; f < m->mNumFaces; ++f) {
        const aiFace& face = m->mFaces[f];
        if (face.mNumIndices != 3) {
          ++non_triangles;
          continue;
        }
        std::array<int, 3> t{};
        for (int c = 0; c < 3; ++c) {
          const unsigned vi = face.mIndices[c];
          if (vi >= m->mNumVertices) fail(path, "a face index is out of range");
          const aiVector3D v = X * m->mVertices[vi];
          t[static_cast<std::size_t>(c)] = vertex(Eigen::Vector3d(v.x, v.y, v.z));
        }
        if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
          ++dropped_degenerate;
          continue;
        }
        mesh.triangles.push_back(t);
        if (mesh.triangles.size() > limits.max_triangles)
          fail(path, "more than " + std::to_string(limits.max_triangles) +
                         " triangles (MeshLoadLimits::max_triangles)");
      }
    }
  }

  void visit(const aiScene* scene, const aiNode* node, const aiMatrix4x4& parent) {
    const aiMatrix4x4 X = parent * node->mTransformation;
    addMeshes(scene, node, X);
    for (unsigned c = 0; c < node->mNumChildren; ++c) visit(scene, node->mChildren[c], X);
  }
};

}  // namespace

TriangleMesh loadMesh(const std::string& path, const MeshLoadLimits& limits,
                      std::vector<std::string>* warnings) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) fail(path, "file not found");
  if (!fs::is_regular_file(st)) fail(path, "not a regular file");
  {
    const std::string ext = lowerExtension(path);
    bool supported = false;
    for (const char* f : kMeshFormats) supported = supported || ext == f;
    if (!supported)
      fail(path,
           "unsupported mesh format '" + ext + "': only .stl, .dae (COLLADA) and .obj are read");
  }
  const std::uintmax_t bytes = fs::file_size(path, ec);
  if (ec) fail(path, "cannot read its size: " + ec.message());
  if (bytes == 0) fail(path, "the file is empty");
  if (bytes > limits.max_file_bytes)
    fail(path, std::to_string(bytes) + " bytes exceeds the limit of " +
                   std::to_string(limits.max_file_bytes) + " (MeshLoadLimits::max_file_bytes)");

  if (isCollada(path)) checkColladaNumberLists(path, bytes);

  Assimp::Importer importer;
  // Points and lines are dropped rather than kept as degenerate faces.
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                              aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene = importer.ReadFile(path, aiProcess_Triangulate | aiProcess_SortByPType);
  if (!scene || !scene->mRootNode || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE)) {
    const std::string why = importer.GetErrorString();
    fail(path, "cannot be read as a mesh" + (why.empty() ? std::string() : " (" + why + ")"));
  }
  // ROS convention: ignore the root transform (assimp's up-axis conversion), keep the rest.
  aiMatrix4x4 root;  // identity
  if (isCollada(path)) {
    const double s = colladaUnitScale(path);
    root = aiMatrix4x4(aiVector3D(static_cast<ai_real>(s)), aiQuaternion(), aiVector3D(0, 0, 0));
  }
  Collector collector{path, limits, {}, {}, 0, 0};
  collector.addMeshes(scene, scene->mRootNode, root);
  for (unsigned c = 0; c < scene->mRootNode->mNumChildren; ++c)
    collector.visit(scene, scene->mRootNode->mChildren[c], root);
  if (collector.mesh.triangles.empty()) fail(path, "contains no triangles");
  if (warnings) {
    if (collector.dropped_degenerate > 0)
      warnings->push_back(path + ": dropped " + std::to_string(collector.dropped_degenerate) +
                          " degenerate triangles");
    if (collector.non_triangles > 0)
      warnings->push_back(path + ": ignored " + std::to_string(collector.non_triangles) +
                          " non-triangle faces");
    const MeshTopology topo = analyzeTopology(collector.mesh);
    if (!topo.closed())
      warnings->push_back(path + ": the mesh is not closed (" +
                          std::to_string(topo.boundary_edges) + " boundary edges, " +
                          std::to_string(topo.nonmanifold_edges) +
                          " non-manifold edges): a body inside it cannot be detected");
  }
  return std::move(collector.mesh);
}

std::string assimpVersion() {
  return std::to_string(aiGetVersionMajor()) + "." + std::to_string(aiGetVersionMinor()) + "." +
         std::to_string(aiGetVersionPatch());
}

}  // namespace clearstep
