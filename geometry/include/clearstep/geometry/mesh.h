#pragma once
/** @file
 * Triangle meshes: the one geometry representation clearstep checks. URDF primitives are
 * tessellated into meshes when a model is loaded, so every link's geometry is a TriangleMesh.
 */
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace clearstep {

/** An indexed triangle mesh in metres, expressed in its own frame G.
 *  Triangles list vertex indices counter-clockwise when seen from outside (outward normals). */
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;      ///< p_GV, m
  std::vector<std::array<int, 3>> triangles;  ///< indices into vertices, CCW from outside
};

/** Edge-topology facts of a mesh (each counted once). A mesh is closed when every edge is
 *  shared by exactly two triangles, and consistently oriented when every such edge is used once
 *  in each direction. */
struct MeshTopology {
  std::size_t edges = 0;                 ///< distinct undirected edges
  std::size_t boundary_edges = 0;        ///< edges used by one triangle only
  std::size_t nonmanifold_edges = 0;     ///< edges used by three or more triangles
  std::size_t misoriented_edges = 0;     ///< two-triangle edges used twice in the same direction
  std::size_t degenerate_triangles = 0;  ///< repeated index or (near) zero area (< 1e-14 m^2)
  bool closed() const { return boundary_edges == 0 && nonmanifold_edges == 0; }
  bool consistentlyOriented() const { return closed() && misoriented_edges == 0; }
};

/** Mass properties of a solid of uniform density bounded by a closed mesh. */
struct MassProperties {
  double volume = 0;                                 ///< m^3 (signed; > 0 for outward normals)
  double mass = 0;                                   ///< kg
  Eigen::Vector3d p_GCm = Eigen::Vector3d::Zero();   ///< centre of mass in G, m
  Eigen::Matrix3d I_Cm_G = Eigen::Matrix3d::Zero();  ///< inertia about the CoM, axes of G, kg m^2
};

/** Edge topology of `mesh`. @throws std::invalid_argument on an out-of-range index. */
MeshTopology analyzeTopology(const TriangleMesh& mesh);

/** Signed enclosed volume (divergence theorem), m^3; positive for a closed outward mesh. */
double signedVolume(const TriangleMesh& mesh);

/** Mass properties of the solid bounded by `mesh` scaled to total `mass` (kg).
 *  @throws std::invalid_argument when the volume is not positive or mass is not finite/positive. */
MassProperties uniformMassProperties(const TriangleMesh& mesh, double mass);

/** Axis-aligned bounding box of the mesh's vertices after applying X_AG (A the target frame). */
Eigen::AlignedBox3d boundingBox(const TriangleMesh& mesh,
                                const Eigen::Isometry3d& X_AG = Eigen::Isometry3d::Identity());

/** Returns the mesh with every vertex mapped by X_AG (expressed in frame A). */
TriangleMesh transformed(const TriangleMesh& mesh, const Eigen::Isometry3d& X_AG);

/** Returns the mesh with every vertex coordinate multiplied by `scale` (per axis). Mirroring
 *  scales (an odd number of negative factors) flip the triangle winding to stay outward. */
TriangleMesh scaled(const TriangleMesh& mesh, const Eigen::Vector3d& scale);

/** Appends `other` to `mesh` (vertex indices re-based). */
void append(TriangleMesh& mesh, const TriangleMesh& other);

/** Tessellations of URDF primitives, centred at the origin, closed and outward. */
TriangleMesh makeBox(const Eigen::Vector3d& size);
/** The convex hull of the points (qhull), triangulated with outward normals, its vertices a
 *  subset of the points; empty when there are fewer than 4 points or they are coplanar. */
TriangleMesh convexHull(const std::vector<Eigen::Vector3d>& points);
TriangleMesh makeCylinder(double radius, double length, int segments = 32);  ///< axis z
TriangleMesh makeSphere(double radius, int rings = 16, int segments = 32);

/** A 64-bit FNV-1a hash of the mesh's vertex coordinates and indices, as 16 hex digits. Used to
 *  identify meshes in reports. */
std::string meshHash(const TriangleMesh& mesh);

}  // namespace clearstep
