#include "exact.h"

#include <clearstep/geometry/mesh_distance.h>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/intersections.h>
#include <CGAL/squared_distance_3.h>

#include <array>
#include <limits>
#include <vector>

namespace clearstep::detail {

namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;

std::vector<Eigen::Vector3d> posed(const TriangleMesh& m, const Eigen::Isometry3d& X) {
  std::vector<Eigen::Vector3d> v;
  v.reserve(m.vertices.size());
  for (const Eigen::Vector3d& p : m.vertices) v.push_back(X * p);
  return v;
}

Triangle3 tri(const std::vector<Eigen::Vector3d>& v, const std::array<int, 3>& t) {
  return {v[static_cast<std::size_t>(t[0])], v[static_cast<std::size_t>(t[1])],
          v[static_cast<std::size_t>(t[2])]};
}

K::Point_3 pt(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }

K::Triangle_3 ktri(const Triangle3& t) { return {pt(t[0]), pt(t[1]), pt(t[2])}; }

Eigen::AlignedBox3d box(const Triangle3& t) {
  Eigen::AlignedBox3d b(t[0]);
  b.extend(t[1]);
  b.extend(t[2]);
  return b;
}

}  // namespace

ExactDistanceDecision exactDistanceBelow(const TriangleMesh& a, const Eigen::Isometry3d& X_WA,
                                         const TriangleMesh& b, const Eigen::Isometry3d& X_WB,
                                         double margin, double filter) {
  const auto va = posed(a, X_WA), vb = posed(b, X_WB);
  std::vector<Eigen::AlignedBox3d> boxes_b;
  boxes_b.reserve(b.triangles.size());
  for (const auto& t : b.triangles) boxes_b.push_back(box(tri(vb, t)));
  const double reach = std::max(margin, 0.0) + filter;
  const K::FT margin2 = K::FT(std::max(margin, 0.0)) * K::FT(std::max(margin, 0.0));
  ExactDistanceDecision out;
  out.distance = std::numeric_limits<double>::infinity();
  bool have_best = false;
  K::FT best2 = 0;
  for (std::size_t i = 0; i < a.triangles.size(); ++i) {
    const Triangle3 ta = tri(va, a.triangles[i]);
    Eigen::AlignedBox3d ba = box(ta);
    ba.min().array() -= reach;
    ba.max().array() += reach;
    for (std::size_t k = 0; k < b.triangles.size(); ++k) {
      if (!ba.intersects(boxes_b[k])) continue;
      const Triangle3 tb = tri(vb, b.triangles[k]);
      if (triangleDistance(ta, tb).distance > reach) continue;
      ++out.candidates;
      const K::Triangle_3 ka = ktri(ta), kb = ktri(tb);
      if (!ka.is_degenerate() && !kb.is_degenerate() && CGAL::do_intersect(ka, kb)) {
        out.intersecting = true;
        out.below_margin = true;
        out.distance = 0;
        out.triangle_a = static_cast<int>(i);
        out.triangle_b = static_cast<int>(k);
        return out;
      }
      const K::FT d2 = CGAL::squared_distance(ka, kb);
      if (!have_best || d2 < best2) {
        have_best = true;
        best2 = d2;
        out.triangle_a = static_cast<int>(i);
        out.triangle_b = static_cast<int>(k);
      }
    }
  }
  if (have_best) {
    out.distance = std::sqrt(CGAL::to_double(best2));
    out.below_margin = margin > 0 ? best2 < margin2 : false;
  }
  return out;
}

bool exactPointInMesh(const Eigen::Vector3d& p_W, const TriangleMesh& mesh,
                      const Eigen::Isometry3d& X_WM) {
  const auto v = posed(mesh, X_WM);
  const K::Point_3 p = pt(p_W);
  // Directions with irrational-looking components make grazing hits unlikely; on a grazing
  // hit (the ray meets an edge or vertex) the next direction is tried.
  static const std::array<Eigen::Vector3d, 6> dirs{
      Eigen::Vector3d(0.5773502691896258, 0.5773502691896257, 0.5773502691896259),
      Eigen::Vector3d(-0.2672612419124244, 0.5345224838248488, 0.8017837257372732),
      Eigen::Vector3d(0.7071067811865476, -0.1, 0.7),
      Eigen::Vector3d(-0.31, -0.83, 0.46),
      Eigen::Vector3d(0.13, 0.97, -0.2),
      Eigen::Vector3d(-0.91, 0.05, -0.41)};
  for (const Eigen::Vector3d& d : dirs) {
    const K::Ray_3 ray(p, K::Vector_3(d.x(), d.y(), d.z()));
    int crossings = 0;
    bool grazing = false;
    for (const auto& t : mesh.triangles) {
      const K::Triangle_3 kt = ktri(tri(v, t));
      if (kt.is_degenerate()) continue;
      if (kt.has_on(p)) return true;  // on the surface
      if (!CGAL::do_intersect(ray, kt)) continue;
      // A proper crossing meets the interior of the triangle: check the ray against the three
      // edges; touching an edge or vertex is grazing.
      for (int e = 0; e < 3 && !grazing; ++e) {
        const K::Segment_3 edge(kt.vertex(e), kt.vertex((e + 1) % 3));
        if (CGAL::do_intersect(ray, edge)) grazing = true;
      }
      if (grazing) break;
      ++crossings;
    }
    if (!grazing) return (crossings % 2) == 1;
  }
  return true;  // undecidable parity: count as inside (fail closed)
}

}  // namespace clearstep::detail
