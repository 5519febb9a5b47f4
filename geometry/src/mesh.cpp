// Triangle mesh utilities: topology, volume and mass properties, transforms, primitive
// tessellations and the mesh hash.
#include <clearstep/geometry/mesh.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace clearstep {

namespace {

std::string num(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

std::size_t checkedIndex(const TriangleMesh& mesh, std::size_t t, int c, const char* fn) {
  const int i = mesh.triangles[t][static_cast<std::size_t>(c)];
  if (i < 0 || static_cast<std::size_t>(i) >= mesh.vertices.size())
    throw std::invalid_argument(std::string(fn) + ": triangle " + std::to_string(t) +
                                " has vertex index " + std::to_string(i) + "; the mesh has " +
                                std::to_string(mesh.vertices.size()) + " vertices");
  return static_cast<std::size_t>(i);
}

void requirePositiveFinite(double v, const char* fn, const char* what) {
  if (!(v > 0) || !std::isfinite(v))
    throw std::invalid_argument(std::string(fn) + ": " + what +
                                " must be positive and finite, got " + num(v));
}

}  // namespace

MeshTopology analyzeTopology(const TriangleMesh& mesh) {
  // Per undirected edge (lo, hi): uses in direction lo->hi and hi->lo.
  std::map<std::pair<int, int>, std::pair<int, int>> uses;
  MeshTopology topo;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    std::array<std::size_t, 3> v{};
    for (int c = 0; c < 3; ++c)
      v[static_cast<std::size_t>(c)] = checkedIndex(mesh, t, c, "analyzeTopology()");
    const bool repeated = v[0] == v[1] || v[1] == v[2] || v[0] == v[2];
    const Eigen::Vector3d& a = mesh.vertices[v[0]];
    const Eigen::Vector3d& b = mesh.vertices[v[1]];
    const Eigen::Vector3d& c = mesh.vertices[v[2]];
    const double area = 0.5 * (b - a).cross(c - a).norm();
    if (repeated || !(area >= 1e-14)) ++topo.degenerate_triangles;
    for (int e = 0; e < 3; ++e) {
      const int i = static_cast<int>(v[static_cast<std::size_t>(e)]);
      const int j = static_cast<int>(v[static_cast<std::size_t>((e + 1) % 3)]);
      if (i == j) continue;  // a collapsed edge of a degenerate triangle
      auto& u = uses[{std::min(i, j), std::max(i, j)}];
      if (i < j)
        ++u.first;
      else
        ++u.second;
    }
  }
  topo.edges = uses.size();
  for (const auto& [edge, u] : uses) {
    const int n = u.first + u.second;
    if (n == 1)
      ++topo.boundary_edges;
    else if (n >= 3)
      ++topo.nonmanifold_edges;
    else if (u.first != 1)  // n == 2 but both uses in the same direction
      ++topo.misoriented_edges;
  }
  return topo;
}

double signedVolume(const TriangleMesh& mesh) {
  double six_v = 0;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Eigen::Vector3d& a = mesh.vertices[checkedIndex(mesh, t, 0, "signedVolume()")];
    const Eigen::Vector3d& b = mesh.vertices[checkedIndex(mesh, t, 1, "signedVolume()")];
    const Eigen::Vector3d& c = mesh.vertices[checkedIndex(mesh, t, 2, "signedVolume()")];
    six_v += a.dot(b.cross(c));
  }
  return six_v / 6.0;
}

MassProperties uniformMassProperties(const TriangleMesh& mesh, double mass) {
  requirePositiveFinite(mass, "uniformMassProperties()", "mass");
  // Integrate about a reference point r inside the vertex cloud to limit cancellation: every
  // triangle (a, b, c) with r spans a signed tetrahedron (r, a, b, c).
  Eigen::Vector3d r = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : mesh.vertices) r += p;
  if (!mesh.vertices.empty()) r /= static_cast<double>(mesh.vertices.size());

  double six_v = 0;                                  // 6 * volume
  Eigen::Vector3d first = Eigen::Vector3d::Zero();   // 24 * integral of x dV
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();  // 120 * integral of x x^T dV
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Eigen::Vector3d a =
        mesh.vertices[checkedIndex(mesh, t, 0, "uniformMassProperties()")] - r;
    const Eigen::Vector3d b =
        mesh.vertices[checkedIndex(mesh, t, 1, "uniformMassProperties()")] - r;
    const Eigen::Vector3d c =
        mesh.vertices[checkedIndex(mesh, t, 2, "uniformMassProperties()")] - r;
    const double det = a.dot(b.cross(c));
    const Eigen::Vector3d s = a + b + c;
    six_v += det;
    first += det * s;
    // Covariance of the tetrahedron (0, a, b, c): det/120 * (sum v v^T + s s^T).
    second += det * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
  }
  const double volume = six_v / 6.0;
  if (!(volume > 0) || !std::isfinite(volume))
    throw std::invalid_argument("uniformMassProperties(): the enclosed volume is " + num(volume) +
                                " m^3; it must be positive (a closed mesh with outward normals)");
  const double density = mass / volume;
  const Eigen::Vector3d p_rCm = (first / 24.0) / volume;
  const Eigen::Matrix3d C_r = density * second / 120.0;  // integral of rho x x^T about r
  // Shift the second moment to the centre of mass, then convert to the inertia tensor.
  const Eigen::Matrix3d C_cm = C_r - mass * p_rCm * p_rCm.transpose();
  MassProperties out;
  out.volume = volume;
  out.mass = mass;
  out.p_GCm = r + p_rCm;
  out.I_Cm_G = C_cm.trace() * Eigen::Matrix3d::Identity() - C_cm;
  out.I_Cm_G = 0.5 * (out.I_Cm_G + out.I_Cm_G.transpose()).eval();
  return out;
}

Eigen::AlignedBox3d boundingBox(const TriangleMesh& mesh, const Eigen::Isometry3d& X_AG) {
  Eigen::AlignedBox3d box;  // empty
  for (const Eigen::Vector3d& p : mesh.vertices) box.extend(X_AG * p);
  return box;
}

TriangleMesh transformed(const TriangleMesh& mesh, const Eigen::Isometry3d& X_AG) {
  TriangleMesh out;
  out.vertices.reserve(mesh.vertices.size());
  for (const Eigen::Vector3d& p : mesh.vertices) out.vertices.push_back(X_AG * p);
  out.triangles = mesh.triangles;
  return out;
}

TriangleMesh scaled(const TriangleMesh& mesh, const Eigen::Vector3d& scale) {
  if (!scale.allFinite())
    throw std::invalid_argument("scaled(): scale (" + num(scale.x()) + ", " + num(scale.y()) +
                                ", " + num(scale.z()) + ") is not finite");
  TriangleMesh out;
  out.vertices.reserve(mesh.vertices.size());
  for (const Eigen::Vector3d& p : mesh.vertices) out.vertices.push_back(p.cwiseProduct(scale));
  out.triangles = mesh.triangles;
  if (scale.x() * scale.y() * scale.z() < 0)
    for (auto& t : out.triangles) std::swap(t[1], t[2]);
  return out;
}

void append(TriangleMesh& mesh, const TriangleMesh& other) {
  const int base = static_cast<int>(mesh.vertices.size());
  mesh.vertices.insert(mesh.vertices.end(), other.vertices.begin(), other.vertices.end());
  mesh.triangles.reserve(mesh.triangles.size() + other.triangles.size());
  for (const auto& t : other.triangles)
    mesh.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
}

TriangleMesh makeBox(const Eigen::Vector3d& size) {
  for (int i = 0; i < 3; ++i) requirePositiveFinite(size[i], "makeBox()", "every size");
  const Eigen::Vector3d h = 0.5 * size;
  TriangleMesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.emplace_back((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(),
                            (i & 4) ? h.z() : -h.z());
  // Two triangles per face, counter-clockwise seen from outside.
  m.triangles = {{0, 2, 3}, {0, 3, 1},   // z-
                 {4, 5, 7}, {4, 7, 6},   // z+
                 {0, 1, 5}, {0, 5, 4},   // y-
                 {2, 6, 7}, {2, 7, 3},   // y+
                 {0, 4, 6}, {0, 6, 2},   // x-
                 {1, 3, 7}, {1, 7, 5}};  // x+
  return m;
}

TriangleMesh makeCylinder(double radius, double length, int segments) {
  requirePositiveFinite(radius, "makeCylinder()", "radius");
  requirePositiveFinite(length, "makeCylinder()", "length");
  if (segments < 3)
    throw std::invalid_argument("makeCylinder(): segments must be at least 3, got " +
                                std::to_string(segments));
  TriangleMesh m;
  const double hz = 0.5 * length;
  const double pi = 3.14159265358979323846;
  for (int k = 0; k < 2; ++k)
    for (int i = 0; i < segments; ++i) {
      const double a = 2 * pi * i / segments;
      m.vertices.emplace_back(radius * std::cos(a), radius * std::sin(a), k == 0 ? -hz : hz);
    }
  const int bottom = 2 * segments, top = 2 * segments + 1;
  m.vertices.emplace_back(0, 0, -hz);
  m.vertices.emplace_back(0, 0, hz);
  for (int i = 0; i < segments; ++i) {
    const int j = (i + 1) % segments;
    m.triangles.push_back({i, j, segments + j});
    m.triangles.push_back({i, segments + j, segments + i});
    m.triangles.push_back({bottom, j, i});
    m.triangles.push_back({top, segments + i, segments + j});
  }
  return m;
}

TriangleMesh makeSphere(double radius, int rings, int segments) {
  requirePositiveFinite(radius, "makeSphere()", "radius");
  if (rings < 2 || segments < 3)
    throw std::invalid_argument("makeSphere(): needs rings >= 2 and segments >= 3, got " +
                                std::to_string(rings) + " and " + std::to_string(segments));
  const double pi = 3.14159265358979323846;
  TriangleMesh m;
  m.vertices.emplace_back(0, 0, -radius);  // south pole, index 0
  for (int r = 1; r < rings; ++r) {
    const double polar = pi * r / rings;  // from the south pole
    const double z = -radius * std::cos(polar), rho = radius * std::sin(polar);
    for (int i = 0; i < segments; ++i) {
      const double a = 2 * pi * i / segments;
      m.vertices.emplace_back(rho * std::cos(a), rho * std::sin(a), z);
    }
  }
  const int north = static_cast<int>(m.vertices.size());
  m.vertices.emplace_back(0, 0, radius);
  auto at = [segments](int ring, int i) { return 1 + (ring - 1) * segments + (i % segments); };
  for (int i = 0; i < segments; ++i) m.triangles.push_back({0, at(1, i + 1), at(1, i)});
  for (int r = 1; r + 1 < rings; ++r)
    for (int i = 0; i < segments; ++i) {
      m.triangles.push_back({at(r, i), at(r, i + 1), at(r + 1, i + 1)});
      m.triangles.push_back({at(r, i), at(r + 1, i + 1), at(r + 1, i)});
    }
  for (int i = 0; i < segments; ++i)
    m.triangles.push_back({north, at(rings - 1, i), at(rings - 1, i + 1)});
  return m;
}

std::string meshHash(const TriangleMesh& mesh) {
  std::uint64_t h = 14695981039346656037ull;  // FNV-1a 64 offset basis
  auto feed = [&h](const void* data, std::size_t n) {
    const auto* bytes = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) {
      h ^= bytes[i];
      h *= 1099511628211ull;  // FNV-1a 64 prime
    }
  };
  for (const Eigen::Vector3d& p : mesh.vertices)
    for (int i = 0; i < 3; ++i) {
      const double d = p[i];
      feed(&d, sizeof d);
    }
  for (const auto& t : mesh.triangles)
    for (int i : t) {
      const std::int32_t v = static_cast<std::int32_t>(i);
      feed(&v, sizeof v);
    }
  static const char* digits = "0123456789abcdef";
  std::string out(16, '0');
  for (int i = 15; i >= 0; --i) {
    out[static_cast<std::size_t>(i)] = digits[h & 0xF];
    h >>= 4;
  }
  return out;
}

}  // namespace clearstep
