// Tests of the mesh utilities (mesh.h), the writers (mesh_io.h) and the brute-force distance
// queries (mesh_distance.h). Oracles: closed forms of the tessellated solids, invariants under
// rigid motions and mirroring, crafted topologies, byte layouts of the file formats, and dense
// sampling of random triangle pairs.
#include <clearstep/geometry/mesh.h>
#include <clearstep/geometry/mesh_distance.h>
#include <clearstep/geometry/mesh_io.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

namespace clearstep {
namespace {

namespace fs = std::filesystem;
using Eigen::Vector3d;
constexpr double kPi = 3.14159265358979323846;

fs::path scratchDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() /
                       ("clearstep_test_mesh_" + name + "_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

std::string readBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

Eigen::Isometry3d pose(const Vector3d& rpy, const Vector3d& t) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = (Eigen::AngleAxisd(rpy.z(), Vector3d::UnitZ()) *
                Eigen::AngleAxisd(rpy.y(), Vector3d::UnitY()) *
                Eigen::AngleAxisd(rpy.x(), Vector3d::UnitX()))
                   .toRotationMatrix();
  X.translation() = t;
  return X;
}

void expectMatrixNear(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b, double tol) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      EXPECT_NEAR(a(i, j), b(i, j), tol) << "entry (" << i << "," << j << ")";
}

void expectClosedOutward(const TriangleMesh& m) {
  const MeshTopology t = analyzeTopology(m);
  EXPECT_TRUE(t.closed()) << t.boundary_edges << " boundary, " << t.nonmanifold_edges
                          << " non-manifold";
  EXPECT_TRUE(t.consistentlyOriented()) << t.misoriented_edges << " misoriented";
  EXPECT_EQ(t.degenerate_triangles, 0u);
  EXPECT_GT(signedVolume(m), 0);
}

// ---------------------------------------------------------------- mass properties

TEST(MeshMass, BoxMatchesClosedForm) {
  const Vector3d size(0.3, 0.5, 0.7);
  const TriangleMesh box = makeBox(size);
  expectClosedOutward(box);
  EXPECT_EQ(box.triangles.size(), 12u);
  const double m = 2.5;
  const MassProperties p = uniformMassProperties(box, m);
  EXPECT_NEAR(p.volume, 0.3 * 0.5 * 0.7, 1e-15);
  EXPECT_NEAR(p.p_GCm.norm(), 0, 1e-15);
  const double a = size.x(), b = size.y(), c = size.z();
  const Eigen::Matrix3d I =
      Eigen::Vector3d(m * (b * b + c * c) / 12, m * (a * a + c * c) / 12, m * (a * a + b * b) / 12)
          .asDiagonal();
  expectMatrixNear(p.I_Cm_G, I, 1e-14);
}

TEST(MeshMass, CylinderMatchesRegularPrismExactlyAndCircleApproximately) {
  const double r = 0.05, L = 0.3, m = 1.7;
  for (int n : {8, 32, 128}) {
    const TriangleMesh cyl = makeCylinder(r, L, n);
    expectClosedOutward(cyl);
    const MassProperties p = uniformMassProperties(cyl, m);
    // Exact: a prism over the regular n-gon of circumradius r (apex angle th per sector).
    const double th = 2 * kPi / n;
    const double area = 0.5 * n * r * r * std::sin(th);
    EXPECT_NEAR(p.volume, area * L, 1e-15) << n;
    const double izz = m * r * r * (2 + std::cos(th)) / 6;  // polar moment of the sectors
    const double ixx = m * L * L / 12 + izz / 2;
    expectMatrixNear(p.I_Cm_G, Eigen::Vector3d(ixx, ixx, izz).asDiagonal(), 1e-14);
    EXPECT_NEAR(p.p_GCm.norm(), 0, 1e-15);
    // Against the true cylinder: the n-gon under-fills the circle by about th^2/6.
    const double rel = th * th / 6 * 1.01;
    EXPECT_NEAR(p.volume / (kPi * r * r * L), 1, rel) << n;
    EXPECT_NEAR(p.I_Cm_G(2, 2) / (m * r * r / 2), 1, rel) << n;
  }
}

TEST(MeshMass, SphereConvergesToClosedForm) {
  const double r = 0.1, m = 3;
  double previous_error = 1;
  for (int k : {1, 2, 4}) {
    const TriangleMesh s = makeSphere(r, 8 * k, 16 * k);
    expectClosedOutward(s);
    const MassProperties p = uniformMassProperties(s, m);
    const double vol_err = std::abs(p.volume / (4.0 / 3.0 * kPi * r * r * r) - 1);
    EXPECT_LT(vol_err, 0.08 / (k * k)) << k;
    EXPECT_LT(vol_err, previous_error) << "finer tessellation must be closer";
    previous_error = vol_err;
    EXPECT_NEAR(p.p_GCm.norm(), 0, 1e-15);
    const double i0 = 2.0 / 5.0 * m * r * r;
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(p.I_Cm_G(i, i) / i0, 1, 0.08 / (k * k)) << k;
    EXPECT_NEAR(p.I_Cm_G(0, 0), p.I_Cm_G(1, 1), 1e-15);  // symmetric about z
    EXPECT_NEAR(p.I_Cm_G(0, 1), 0, 1e-15);
  }
}

TEST(MeshMass, RigidMotionMovesCentreAndRotatesInertia) {
  TriangleMesh m = makeBox({0.2, 0.1, 0.05});
  append(m, transformed(makeCylinder(0.03, 0.2, 12), pose({0.3, 0, 0}, {0.15, 0.02, 0})));
  const MassProperties p0 = uniformMassProperties(m, 2.0);
  const Eigen::Isometry3d X = pose({0.4, -0.7, 1.1}, {1.0, -2.0, 0.5});
  const MassProperties p1 = uniformMassProperties(transformed(m, X), 2.0);
  EXPECT_NEAR(p1.volume, p0.volume, 1e-15);
  EXPECT_NEAR((p1.p_GCm - X * p0.p_GCm).norm(), 0, 1e-14);
  expectMatrixNear(p1.I_Cm_G, X.linear() * p0.I_Cm_G * X.linear().transpose(), 1e-15);
}

TEST(MeshMass, AppendOfDisjointSolidsAddsVolumesAndWeighsCentres) {
  const TriangleMesh a = makeBox({0.1, 0.1, 0.1});
  const TriangleMesh b = transformed(makeBox({0.2, 0.1, 0.1}), pose({0, 0, 0}, {1, 0, 0}));
  TriangleMesh ab = a;
  append(ab, b);
  EXPECT_EQ(ab.vertices.size(), a.vertices.size() + b.vertices.size());
  EXPECT_EQ(ab.triangles.size(), a.triangles.size() + b.triangles.size());
  expectClosedOutward(ab);
  const MassProperties p = uniformMassProperties(ab, 3.0);
  EXPECT_NEAR(p.volume, 0.001 + 0.002, 1e-15);
  EXPECT_NEAR(p.p_GCm.x(), 2.0 / 3.0, 1e-14);  // volumes 1 : 2, centres 0 and 1
}

TEST(MeshMass, RejectsBadInput) {
  TriangleMesh flipped = makeBox({1, 1, 1});
  for (auto& t : flipped.triangles) std::swap(t[1], t[2]);
  EXPECT_NEAR(signedVolume(flipped), -1, 1e-15);
  EXPECT_THROW(uniformMassProperties(flipped, 1), std::invalid_argument);
  EXPECT_THROW(uniformMassProperties(makeBox({1, 1, 1}), 0), std::invalid_argument);
  EXPECT_THROW(uniformMassProperties(makeBox({1, 1, 1}), std::nan("")), std::invalid_argument);
  EXPECT_THROW(uniformMassProperties(TriangleMesh{}, 1), std::invalid_argument);
  TriangleMesh bad = makeBox({1, 1, 1});
  bad.triangles[3][1] = 8;
  EXPECT_THROW(signedVolume(bad), std::invalid_argument);
}

// ---------------------------------------------------------------- transforms and primitives

TEST(MeshTransform, MirroringScaleKeepsPositiveVolumeAndOrientation) {
  TriangleMesh m = makeCylinder(0.05, 0.2, 10);
  append(m, transformed(makeBox({0.1, 0.05, 0.02}), pose({0, 0, 0}, {0.1, 0.05, 0})));
  const double v = signedVolume(m);
  for (const Vector3d& s : {Vector3d(-1, 1, 1), Vector3d(1, -2, 1), Vector3d(-1, -1, -1),
                            Vector3d(-1, -1, 1), Vector3d(2, 3, 4)}) {
    const TriangleMesh t = scaled(m, s);
    EXPECT_NEAR(signedVolume(t), v * std::abs(s.x() * s.y() * s.z()), 1e-15) << s.transpose();
    expectClosedOutward(t);
    EXPECT_EQ(t.vertices[5], m.vertices[5].cwiseProduct(s));
  }
  EXPECT_THROW(scaled(m, Vector3d(1, std::nan(""), 1)), std::invalid_argument);
}

TEST(MeshTransform, BoundingBoxOfTransformedMesh) {
  const TriangleMesh box = makeBox({2, 4, 6});
  const Eigen::AlignedBox3d b0 = boundingBox(box);
  EXPECT_EQ(b0.min(), Vector3d(-1, -2, -3));
  EXPECT_EQ(b0.max(), Vector3d(1, 2, 3));
  // A quarter turn about z swaps the x and y extents.
  const Eigen::AlignedBox3d b1 = boundingBox(box, pose({0, 0, kPi / 2}, {10, 0, 0}));
  EXPECT_NEAR((b1.min() - Vector3d(8, -1, -3)).norm(), 0, 1e-14);
  EXPECT_NEAR((b1.max() - Vector3d(12, 1, 3)).norm(), 0, 1e-14);
  EXPECT_TRUE(boundingBox(TriangleMesh{}).isEmpty());
}

TEST(MeshPrimitives, RejectBadDimensions) {
  EXPECT_THROW(makeBox({1, 0, 1}), std::invalid_argument);
  EXPECT_THROW(makeBox({1, -1, 1}), std::invalid_argument);
  EXPECT_THROW(makeCylinder(0, 1), std::invalid_argument);
  EXPECT_THROW(makeCylinder(1, 1, 2), std::invalid_argument);
  EXPECT_THROW(makeSphere(-1), std::invalid_argument);
  EXPECT_THROW(makeSphere(1, 1, 8), std::invalid_argument);
  const TriangleMesh s = makeSphere(1, 3, 5);
  expectClosedOutward(s);
  // Euler characteristic of a sphere: V - E + F = 2.
  const MeshTopology t = analyzeTopology(s);
  EXPECT_EQ(static_cast<long>(s.vertices.size()) - static_cast<long>(t.edges) +
                static_cast<long>(s.triangles.size()),
            2);
}

// ---------------------------------------------------------------- topology

TriangleMesh tetrahedron() {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  m.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  return m;
}

TEST(MeshTopology, CraftedMeshes) {
  const TriangleMesh tet = tetrahedron();
  MeshTopology t = analyzeTopology(tet);
  EXPECT_EQ(t.edges, 6u);
  EXPECT_TRUE(t.consistentlyOriented());
  EXPECT_NEAR(signedVolume(tet), 1.0 / 6.0, 1e-16);

  // Open: remove a face of the box: its three edges become boundary edges.
  TriangleMesh open = makeBox({1, 1, 1});
  open.triangles.pop_back();
  t = analyzeTopology(open);
  EXPECT_EQ(t.edges, 18u);
  EXPECT_EQ(t.boundary_edges, 3u);
  EXPECT_FALSE(t.closed());
  EXPECT_FALSE(t.consistentlyOriented());

  // Flipped: one triangle with reversed winding: its three edges are misoriented.
  TriangleMesh flipped = makeBox({1, 1, 1});
  std::swap(flipped.triangles[4][1], flipped.triangles[4][2]);
  t = analyzeTopology(flipped);
  EXPECT_TRUE(t.closed());
  EXPECT_EQ(t.misoriented_edges, 3u);
  EXPECT_FALSE(t.consistentlyOriented());

  // Non-manifold: two tetrahedra sharing the edge (0, 1) only: four triangles on that edge.
  TriangleMesh two = tet;
  // The half turn about x keeps vertices 0 and 1 and puts the copy in y <= 0, z <= 0.
  append(two, scaled(tet, {1, -1, -1}));
  // Weld the shared edge: re-point the second tetrahedron's 0 and 1 to the first's.
  for (std::size_t k = 4; k < two.triangles.size(); ++k)
    for (int& i : two.triangles[k]) {
      if (i == 4) i = 0;
      if (i == 5) i = 1;
    }
  EXPECT_NEAR(signedVolume(two), 2.0 / 6.0, 1e-16);
  t = analyzeTopology(two);
  EXPECT_EQ(t.nonmanifold_edges, 1u);
  EXPECT_EQ(t.edges, 11u);
  EXPECT_FALSE(t.closed());

  // Degenerate triangles: a repeated index and a zero-area sliver.
  TriangleMesh degenerate = tet;
  degenerate.vertices.push_back({0.5, 0.5, 0});  // on the segment (1, 2)
  degenerate.triangles.push_back({0, 0, 1});
  degenerate.triangles.push_back({1, 2, 4});
  EXPECT_EQ(analyzeTopology(degenerate).degenerate_triangles, 2u);

  TriangleMesh bad = tet;
  bad.triangles[0][0] = -1;
  EXPECT_THROW(analyzeTopology(bad), std::invalid_argument);
}

// ---------------------------------------------------------------- hash

std::uint64_t referenceFnv(const std::vector<unsigned char>& bytes) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char b : bytes) h = (h ^ b) * 0x100000001b3ull;
  return h;
}

TEST(MeshHash, Fnv1aOverVertexAndIndexBytes) {
  EXPECT_EQ(meshHash(TriangleMesh{}), "cbf29ce484222325");  // the FNV-1a 64 offset basis
  const TriangleMesh tet = tetrahedron();
  std::vector<unsigned char> bytes;
  for (const Vector3d& p : tet.vertices)
    for (int i = 0; i < 3; ++i) {
      unsigned char b[8];
      const double d = p[i];
      std::memcpy(b, &d, 8);
      bytes.insert(bytes.end(), b, b + 8);
    }
  for (const auto& t : tet.triangles)
    for (int i : t) {
      unsigned char b[4];
      const std::int32_t v = i;
      std::memcpy(b, &v, 4);
      bytes.insert(bytes.end(), b, b + 4);
    }
  char expected[17];
  std::snprintf(expected, sizeof expected, "%016llx",
                static_cast<unsigned long long>(referenceFnv(bytes)));
  EXPECT_EQ(meshHash(tet), expected);
  TriangleMesh moved = tet;
  moved.vertices[2].z() = std::nextafter(0.0, 1.0);
  EXPECT_NE(meshHash(moved), meshHash(tet));
  EXPECT_TRUE(std::regex_match(meshHash(moved), std::regex("[0-9a-f]{16}")));
}

// ---------------------------------------------------------------- writers

float floatAt(const std::string& s, std::size_t at) {
  std::uint32_t bits = 0;
  for (int i = 0; i < 4; ++i)
    bits |=
        static_cast<std::uint32_t>(static_cast<unsigned char>(s[at + static_cast<std::size_t>(i)]))
        << (8 * i);
  float f = 0;
  std::memcpy(&f, &bits, 4);
  return f;
}

TEST(MeshWriters, BinaryStlLayout) {
  const fs::path dir = scratchDir("stl");
  TriangleMesh m = makeCylinder(0.04, 0.1, 9);
  m = transformed(m, pose({0.1, 0.2, 0.3}, {0.5, 0.25, -0.125}));
  const fs::path file = dir / "part.stl";
  writeStl(m, file.string(), "solid part");
  const std::string s = readBytes(file);
  ASSERT_EQ(s.size(), 84 + 50 * m.triangles.size());
  EXPECT_NE(s.rfind("solid", 0), 0u) << "a binary STL header must not start with 'solid'";
  std::uint32_t n = 0;
  for (int i = 0; i < 4; ++i)
    n |= static_cast<std::uint32_t>(static_cast<unsigned char>(s[80 + static_cast<std::size_t>(i)]))
         << (8 * i);
  EXPECT_EQ(n, m.triangles.size());
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    const std::size_t rec = 84 + 50 * t;
    const Vector3d normal(floatAt(s, rec), floatAt(s, rec + 4), floatAt(s, rec + 8));
    EXPECT_NEAR(normal.norm(), 1, 1e-6);
    Vector3d corner[3];
    for (std::size_t c = 0; c < 3; ++c) {
      for (std::size_t i = 0; i < 3; ++i) {
        const float f = floatAt(s, rec + 12 + 12 * c + 4 * i);
        EXPECT_EQ(
            f, static_cast<float>(
                   m.vertices[static_cast<std::size_t>(m.triangles[t][c])][static_cast<int>(i)]));
        corner[c][static_cast<int>(i)] = f;
      }
    }
    EXPECT_GT(normal.dot((corner[1] - corner[0]).cross(corner[2] - corner[0])), 0);
    EXPECT_EQ(s[rec + 48], '\0');
    EXPECT_EQ(s[rec + 49], '\0');
  }
  EXPECT_THROW(writeStl(m, (dir / "missing_dir" / "x.stl").string(), "x"), std::runtime_error);
  fs::remove_all(dir);
}

TEST(MeshWriters, ColladaStructureRoundTripsDoublesAndIsDeterministic) {
  const fs::path dir = scratchDir("dae");
  const TriangleMesh m =
      transformed(makeSphere(0.07, 5, 7), pose({0.3, 0.2, 0.1}, {0.1, 0.2, 0.3}));
  const fs::path f1 = dir / "a.dae", f2 = dir / "b.dae";
  writeCollada(m, f1.string(), "LINK_A");
  writeCollada(m, f2.string(), "LINK_A");
  const std::string s = readBytes(f1);
  EXPECT_EQ(s, readBytes(f2)) << "two writes must be byte-identical";
  EXPECT_NE(s.find("version=\"1.4.1\""), std::string::npos);
  EXPECT_NE(s.find("<up_axis>Z_UP</up_axis>"), std::string::npos);
  EXPECT_NE(s.find("<unit name=\"meter\" meter=\"1\"/>"), std::string::npos);
  EXPECT_NE(s.find("name=\"LINK_A\""), std::string::npos);
  std::smatch match;
  ASSERT_TRUE(
      std::regex_search(s, match, std::regex("<float_array[^>]*count=\"(\\d+)\">([^<]*)<")));
  EXPECT_EQ(std::stoul(match[1].str()), 3 * m.vertices.size());
  std::istringstream floats(match[2].str());
  for (const Vector3d& p : m.vertices)
    for (int i = 0; i < 3; ++i) {
      std::string tok;
      floats >> tok;
      EXPECT_EQ(std::strtod(tok.c_str(), nullptr), p[i]) << "17 digits must round-trip";
    }
  ASSERT_TRUE(std::regex_search(
      s, match, std::regex("<triangles[^>]*count=\"(\\d+)\">[\\s\\S]*?<p>([^<]*)</p>")));
  EXPECT_EQ(std::stoul(match[1].str()), m.triangles.size());
  std::istringstream idx(match[2].str());
  for (const auto& t : m.triangles)
    for (int i : t) {
      int j = -1;
      idx >> j;
      EXPECT_EQ(j, i);
    }
  std::string rest;
  EXPECT_FALSE(idx >> rest) << "extra indices: " << rest;
  fs::remove_all(dir);
}

TEST(MeshWriters, FilesReadBackThroughTheLoader) {
  const fs::path dir = scratchDir("load");
  TriangleMesh m = makeCylinder(0.05, 0.2, 16);
  append(m, transformed(makeSphere(0.03, 6, 8), pose({0, 0, 0}, {0.2, 0, 0})));
  writeCollada(m, (dir / "m.dae").string(), "m");
  writeStl(m, (dir / "m.stl").string(), "m");
  for (const char* name : {"m.dae", "m.stl"}) {
    const TriangleMesh back = loadMesh((dir / name).string());
    EXPECT_EQ(back.triangles.size(), m.triangles.size()) << name;
    EXPECT_EQ(back.vertices.size(), m.vertices.size()) << name;
    const MeshTopology t = analyzeTopology(back);
    EXPECT_TRUE(t.consistentlyOriented()) << name;
    EXPECT_NEAR(signedVolume(back), signedVolume(m), 1e-9) << name;
  }
  fs::remove_all(dir);
}

// ---------------------------------------------------------------- triangle distance

Triangle3 tri(const Vector3d& a, const Vector3d& b, const Vector3d& c) { return {a, b, c}; }

/** Distance from p to the closed triangle, by an independent route: minimum of the in-plane
 *  projection (if inside) and the three edge distances. */
double pointTriangleReference(const Vector3d& p, const Triangle3& t) {
  const Vector3d n = (t[1] - t[0]).cross(t[2] - t[0]).normalized();
  const Vector3d q = p - n * n.dot(p - t[0]);
  bool inside = true;
  for (std::size_t i = 0; i < 3; ++i)
    if (n.dot((t[(i + 1) % 3] - t[i]).cross(q - t[i])) < 0) inside = false;
  double d = inside ? (p - q).norm() : 1e300;
  for (std::size_t i = 0; i < 3; ++i) {
    const Vector3d a = t[i], b = t[(i + 1) % 3];
    const double s = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
    d = std::min(d, (a + s * (b - a) - p).norm());
  }
  return d;
}

void expectConsistent(const TriangleDistance& r, const Triangle3& a, const Triangle3& b) {
  EXPECT_NEAR((r.p_B - r.p_A).norm(), r.distance, 1e-12);
  EXPECT_LT(pointTriangleReference(r.p_A, a), 1e-12) << "p_A must lie on A";
  EXPECT_LT(pointTriangleReference(r.p_B, b), 1e-12) << "p_B must lie on B";
}

TEST(TriangleDistance, ClosedFormCases) {
  const double h = 0.37;
  // Parallel, overlapping in projection: the plane gap.
  const Triangle3 base = tri({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  const Triangle3 above = tri({0.1, 0.1, h}, {0.6, 0.1, h}, {0.1, 0.6, h});
  TriangleDistance r = triangleDistance(base, above);
  EXPECT_NEAR(r.distance, h, 1e-15);
  EXPECT_FALSE(r.intersecting);
  expectConsistent(r, base, above);
  // Vertex over the face interior.
  const Triangle3 spike = tri({0.2, 0.3, h}, {0.5, 0.3, 1.0}, {0.2, 0.7, 1.0});
  r = triangleDistance(base, spike);
  EXPECT_NEAR(r.distance, h, 1e-15);
  EXPECT_NEAR((r.p_A - Vector3d(0.2, 0.3, 0)).norm(), 0, 1e-15);
  // Edge over edge, crossing at right angles, the upper triangle rising away.
  const Triangle3 lower = tri({-1, 0, 0}, {1, 0, 0}, {0, 0, -1});
  const Triangle3 upper = tri({0.3, -1, h}, {0.3, 1, h}, {0.3, 0, h + 1});
  r = triangleDistance(lower, upper);
  EXPECT_NEAR(r.distance, h, 1e-15);
  EXPECT_NEAR((r.p_A - Vector3d(0.3, 0, 0)).norm(), 0, 1e-15);
  EXPECT_NEAR((r.p_B - Vector3d(0.3, 0, h)).norm(), 0, 1e-15);
  // A triangle leaving the edge's end at 45 degrees: its lowest vertex is the closest point.
  const Triangle3 skew = tri({0, 0, h}, {1, 1, h}, {1, 1, h + 1});
  EXPECT_NEAR(triangleDistance(lower, skew).distance, h, 1e-15);
  // Coplanar, disjoint: the gap between the facing edges.
  const Triangle3 beside = tri({1.5, 0, 0}, {2.5, 0, 0}, {1.5, 1, 0});
  EXPECT_NEAR(triangleDistance(base, beside).distance, 0.5, 1e-15);
  // A triangle touching another at one vertex (distance exactly zero, counts as intersecting).
  const Triangle3 touching = tri({1, 0, 0}, {2, 0, 1}, {2, 1, 1});
  r = triangleDistance(base, touching);
  EXPECT_EQ(r.distance, 0);
  EXPECT_TRUE(r.intersecting);
}

TEST(TriangleDistance, IntersectingPairsGiveZeroWithACommonPoint) {
  // Piercing: an edge of B passes through the interior of A and an edge of A through B; no
  // vertex or edge of one touches a vertex or edge of the other (the minimum over the fifteen
  // feature pairs alone would be about 0.36).
  const Triangle3 a = tri({-1, -1, 0}, {1, -1, 0}, {0, 1, 0});
  const Triangle3 b = tri({0, -0.2, -0.5}, {0, -0.2, 0.5}, {0, -3, 0});
  EXPECT_TRUE(trianglesIntersect(a, b));
  TriangleDistance r = triangleDistance(a, b);
  EXPECT_EQ(r.distance, 0);
  EXPECT_TRUE(r.intersecting);
  expectConsistent(r, a, b);
  // Coplanar overlap, one triangle inside the other.
  const Triangle3 inner = tri({-0.1, -0.5, 0}, {0.1, -0.5, 0}, {0, -0.4, 0});
  EXPECT_TRUE(trianglesIntersect(a, inner));
  EXPECT_EQ(triangleDistance(inner, a).distance, 0);
  // Moved just clear along the normal: no longer intersecting, distance equals the move.
  const Vector3d up(0, 0, 1e-6);
  const Triangle3 lifted = tri(inner[0] + up, inner[1] + up, inner[2] + up);
  EXPECT_FALSE(trianglesIntersect(a, lifted));
  EXPECT_NEAR(triangleDistance(a, lifted).distance, 1e-6, 1e-18);
}

Vector3d sampleOn(const Triangle3& t, int i, int j, int n) {
  const double u = static_cast<double>(i) / n, v = static_cast<double>(j) / n;
  return t[0] + u * (t[1] - t[0]) + v * (t[2] - t[0]);
}

double longestEdge(const Triangle3& t) {
  return std::max({(t[1] - t[0]).norm(), (t[2] - t[1]).norm(), (t[0] - t[2]).norm()});
}

TEST(TriangleDistance, RandomPairsAgainstDenseSampling) {
  std::mt19937_64 rng(20240521);
  std::uniform_real_distribution<double> U(-1, 1);
  const int n = 24;  // samples per edge
  int positive = 0, zero = 0;
  for (int trial = 0; trial < 300; ++trial) {
    Triangle3 a, b;
    const Vector3d offset(U(rng), U(rng), U(rng));
    const double spread = trial % 3 == 0 ? 0.3 : 1.0;  // some pairs far apart, some close
    for (auto& p : a) p = Vector3d(U(rng), U(rng), U(rng));
    for (auto& p : b) p = spread * Vector3d(U(rng), U(rng), U(rng)) + 1.5 * offset * (trial % 2);
    const TriangleDistance r = triangleDistance(a, b);
    expectConsistent(r, a, b);
    // Symmetry.
    const TriangleDistance s = triangleDistance(b, a);
    EXPECT_NEAR(s.distance, r.distance, 1e-14);
    // Dense sampling: every sampled pair is at least the distance apart, and the closest
    // sampled pair is within the sampling resolution of it.
    double sampled = 1e300;
    std::vector<Vector3d> sb;
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j) sb.push_back(sampleOn(b, i, j, n));
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j) {
        const Vector3d pa = sampleOn(a, i, j, n);
        for (const Vector3d& pb : sb) sampled = std::min(sampled, (pa - pb).squaredNorm());
      }
    sampled = std::sqrt(sampled);
    EXPECT_LE(r.distance, sampled + 1e-12) << "trial " << trial;
    EXPECT_LE(sampled - r.distance, (longestEdge(a) + longestEdge(b)) / n + 1e-12)
        << "trial " << trial;
    if (r.distance > 0) {
      ++positive;
      // Metamorphic: translate B by the separation towards A: it touches (distance ~0);
      // translate it away by eps more: the distance grows by eps.
      const Vector3d dir = (r.p_B - r.p_A) / r.distance;
      Triangle3 closer = b, farther = b;
      for (std::size_t k = 0; k < 3; ++k) {
        closer[k] -= r.distance * dir;
        farther[k] += 0.01 * dir;
      }
      EXPECT_LT(triangleDistance(a, closer).distance, 1e-9) << "trial " << trial;
      EXPECT_NEAR(triangleDistance(a, farther).distance, r.distance + 0.01, 1e-9)
          << "trial " << trial;
    } else {
      ++zero;
      EXPECT_TRUE(trianglesIntersect(a, b));
    }
  }
  EXPECT_GT(positive, 50);
  EXPECT_GT(zero, 10) << "the random set must contain intersecting pairs too";
}

TEST(TriangleDistance, SegmentsAndPoints) {
  // Parallel overlapping segments at distance 2.
  SegmentClosestPoints s = closestPointsOnSegments({0, 0, 0}, {4, 0, 0}, {1, 2, 0}, {6, 2, 0});
  EXPECT_NEAR(s.distance, 2, 1e-15);
  // Zero-length segment (a point) against a segment.
  s = closestPointsOnSegments({1, 1, 0}, {1, 1, 0}, {0, 0, 0}, {2, 0, 0});
  EXPECT_NEAR(s.distance, 1, 1e-15);
  EXPECT_NEAR((s.q - Vector3d(1, 0, 0)).norm(), 0, 1e-15);
  // Point regions of the triangle.
  const Triangle3 t = tri({0, 0, 0}, {1, 0, 0}, {0, 1, 0});
  EXPECT_EQ(closestPointOnTriangle({-1, -1, 3}, t), Vector3d(0, 0, 0));
  EXPECT_NEAR((closestPointOnTriangle({1, 1, 0}, t) - Vector3d(0.5, 0.5, 0)).norm(), 0, 1e-15);
  EXPECT_NEAR((closestPointOnTriangle({0.2, 0.2, -5}, t) - Vector3d(0.2, 0.2, 0)).norm(), 0, 1e-15);
}

// ---------------------------------------------------------------- mesh distance

TEST(MeshDistance, BoxesAtKnownGaps) {
  const TriangleMesh box = makeBox({0.2, 0.2, 0.2});
  const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
  // Face to face along x.
  MeshDistance d = meshDistance(box, I, box, pose({0, 0, 0}, {0.25, 0.03, -0.02}));
  EXPECT_NEAR(d.distance, 0.05, 1e-15);
  EXPECT_FALSE(d.intersecting);
  EXPECT_NEAR(d.p_WB.x() - d.p_WA.x(), 0.05, 1e-15);
  // Edge first: B turned 45 degrees about z so that a vertical edge faces A, at 0.1 sqrt(2)
  // from B's centre along x.
  d = meshDistance(box, I, box, pose({0, 0, kPi / 4}, {0.1 + 0.1 * std::sqrt(2.0) + 0.03, 0, 0}));
  EXPECT_NEAR(d.distance, 0.03, 1e-14);
  // Overlapping.
  d = meshDistance(box, I, box, pose({0.1, 0.2, 0.3}, {0.15, 0.05, 0}));
  EXPECT_EQ(d.distance, 0);
  EXPECT_TRUE(d.intersecting);
  // Nested without touching: surfaces 0.05 apart.
  d = meshDistance(makeBox({0.1, 0.1, 0.1}), I, box, I);
  EXPECT_NEAR(d.distance, 0.05, 1e-15);
  EXPECT_THROW(meshDistance(TriangleMesh{}, I, box, I), std::invalid_argument);
}

TEST(MeshDistance, InvariantUnderCommonMotionSwapAndAgreesWithAllPairs) {
  const TriangleMesh a = makeSphere(0.1, 6, 9);
  TriangleMesh b = makeCylinder(0.05, 0.3, 11);
  append(b, transformed(makeBox({0.05, 0.05, 0.05}), pose({0, 0, 0}, {0, 0.1, 0})));
  const Eigen::Isometry3d X_WA = pose({0.1, 0.2, 0.3}, {0, 0, 0});
  const Eigen::Isometry3d X_WB = pose({1.0, -0.4, 0.2}, {0.21, 0.07, 0.02});
  const MeshDistance d = meshDistance(a, X_WA, b, X_WB);
  ASSERT_GT(d.distance, 0);
  // Every triangle pair by hand (no culling).
  double all = 1e300;
  for (const auto& ta : a.triangles)
    for (const auto& tb : b.triangles) {
      Triangle3 A, B;
      for (std::size_t k = 0; k < 3; ++k) {
        A[k] = X_WA * a.vertices[static_cast<std::size_t>(ta[k])];
        B[k] = X_WB * b.vertices[static_cast<std::size_t>(tb[k])];
      }
      all = std::min(all, triangleDistance(A, B).distance);
    }
  EXPECT_EQ(d.distance, all);
  // Witnesses lie on the reported triangles.
  Triangle3 A, B;
  for (std::size_t k = 0; k < 3; ++k) {
    A[k] = X_WA * a.vertices[static_cast<std::size_t>(
                      a.triangles[static_cast<std::size_t>(d.triangle_a)][k])];
    B[k] = X_WB * b.vertices[static_cast<std::size_t>(
                      b.triangles[static_cast<std::size_t>(d.triangle_b)][k])];
  }
  EXPECT_LT(pointTriangleReference(d.p_WA, A), 1e-12);
  EXPECT_LT(pointTriangleReference(d.p_WB, B), 1e-12);
  EXPECT_NEAR((d.p_WB - d.p_WA).norm(), d.distance, 1e-12);
  // Same rigid motion applied to both: same distance. Swapped arguments: same distance.
  const Eigen::Isometry3d M = pose({-0.5, 0.9, 2.0}, {3, -1, 2});
  EXPECT_NEAR(meshDistance(a, M * X_WA, b, M * X_WB).distance, d.distance, 1e-13);
  const MeshDistance swapped = meshDistance(b, X_WB, a, X_WA);
  EXPECT_NEAR(swapped.distance, d.distance, 1e-15);
  EXPECT_NEAR((swapped.p_WA - d.p_WB).norm(), 0, 1e-12);
}

}  // namespace
}  // namespace clearstep
