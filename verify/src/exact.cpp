#include "exact.h"

#include <clearstep/geometry/mesh_distance.h>

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/intersections.h>
#include <CGAL/squared_distance_3.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

namespace clearstep::detail {

namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;

void pose(const TriangleMesh& m, const Eigen::Isometry3d& X, std::vector<Eigen::Vector3d>& v) {
  v.resize(m.vertices.size());
  for (std::size_t i = 0; i < m.vertices.size(); ++i) v[i] = X * m.vertices[i];
}

std::vector<Eigen::Vector3d> posed(const TriangleMesh& m, const Eigen::Isometry3d& X) {
  std::vector<Eigen::Vector3d> v;
  pose(m, X, v);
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

/** Error allowance of the double-precision triangle distance (triangleDistance on posed
 *  coordinates of magnitude below 100 m: its rounding error is below 1e-12 m). A candidate
 *  whose double distance is farther than this from 0 and from the margin is decided by it;
 *  only those within it of a threshold are decided in exact arithmetic. */
constexpr double kDoubleError = 1e-9;

/** Per-thread scratch, so that a query allocates nothing once warmed up. */
struct Scratch {
  std::vector<Eigen::Vector3d> va, vb;
  std::vector<Eigen::AlignedBox3d> boxes_a, boxes_b;
  std::vector<std::size_t> near_a, near_b;
  std::vector<std::pair<std::size_t, std::size_t>> straddling;  ///< candidates near the margin
};

}  // namespace

ExactDistanceDecision exactDistanceBelow(const TriangleMesh& a, const Eigen::Isometry3d& X_WA,
                                         const TriangleMesh& b, const Eigen::Isometry3d& X_WB,
                                         double margin, double filter, int hint_a, int hint_b) {
  ExactDistanceDecision out;
  if (hint_a >= 0 && hint_b >= 0 && static_cast<std::size_t>(hint_a) < a.triangles.size() &&
      static_cast<std::size_t>(hint_b) < b.triangles.size()) {
    const K::Triangle_3 ka = ktri(posedTriangle(a, X_WA, static_cast<std::size_t>(hint_a))),
                        kb = ktri(posedTriangle(b, X_WB, static_cast<std::size_t>(hint_b)));
    if (!ka.is_degenerate() && !kb.is_degenerate() && CGAL::do_intersect(ka, kb)) {
      out.intersecting = true;
      out.below_margin = true;
      out.distance = 0;
      out.triangle_a = hint_a;
      out.triangle_b = hint_b;
      out.candidates = 1;
      return out;
    }
  }
  thread_local Scratch s;
  pose(a, X_WA, s.va);
  pose(b, X_WB, s.vb);
  const double reach = std::max(margin, 0.0) + filter;
  const double m = std::max(margin, 0.0);
  out.distance = std::numeric_limits<double>::infinity();
  // Candidate pairs (i, k) have box(i) grown by reach meeting box(k). So k's box meets the
  // grown box of all of A, and i's grown box meets the box of all such k: two linear culls
  // before the pairwise one (none of them changes the candidate set).
  auto boxes = [](const TriangleMesh& mesh, const std::vector<Eigen::Vector3d>& v,
                  std::vector<Eigen::AlignedBox3d>& out_boxes) {
    out_boxes.resize(mesh.triangles.size());
    Eigen::AlignedBox3d all;
    for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
      out_boxes[i] = box(tri(v, mesh.triangles[i]));
      all.extend(out_boxes[i]);
    }
    return all;
  };
  Eigen::AlignedBox3d all_a = boxes(a, s.va, s.boxes_a);
  boxes(b, s.vb, s.boxes_b);
  all_a.min().array() -= reach;
  all_a.max().array() += reach;
  s.near_b.clear();
  Eigen::AlignedBox3d all_near_b;
  for (std::size_t k = 0; k < s.boxes_b.size(); ++k)
    if (all_a.intersects(s.boxes_b[k])) {
      s.near_b.push_back(k);
      all_near_b.extend(s.boxes_b[k]);
    }
  if (s.near_b.empty()) return out;
  all_near_b.min().array() -= reach;
  all_near_b.max().array() += reach;
  s.near_a.clear();
  for (std::size_t i = 0; i < s.boxes_a.size(); ++i)
    if (all_near_b.intersects(s.boxes_a[i])) s.near_a.push_back(i);

  s.straddling.clear();
  bool below = false;  // some candidate is closer than the margin
  for (std::size_t i : s.near_a) {
    const Triangle3 ta = tri(s.va, a.triangles[i]);
    Eigen::AlignedBox3d ba = s.boxes_a[i];
    ba.min().array() -= reach;
    ba.max().array() += reach;
    for (std::size_t k : s.near_b) {
      if (!ba.intersects(s.boxes_b[k])) continue;
      const Triangle3 tb = tri(s.vb, b.triangles[k]);
      const double df = triangleDistance(ta, tb).distance;
      if (df > reach) continue;
      ++out.candidates;
      if (df <= kDoubleError) {  // may touch: the exact intersection test
        const K::Triangle_3 ka = ktri(ta), kb = ktri(tb);
        if (!ka.is_degenerate() && !kb.is_degenerate() && CGAL::do_intersect(ka, kb)) {
          out.intersecting = true;
          out.below_margin = true;
          out.distance = 0;
          out.triangle_a = static_cast<int>(i);
          out.triangle_b = static_cast<int>(k);
          return out;
        }
      }
      if (std::abs(df - m) <= kDoubleError)
        s.straddling.emplace_back(i, k);
      else if (df < m)
        below = true;
      if (df < out.distance) {
        out.distance = df;
        out.triangle_a = static_cast<int>(i);
        out.triangle_b = static_cast<int>(k);
      }
    }
  }
  if (margin > 0 && !below && !s.straddling.empty()) {
    // Only candidates within the double error of the margin need the exact numbers.
    const K::FT exact_margin2 = K::FT(m) * K::FT(m);
    for (const auto& [i, k] : s.straddling) {
      const K::FT d2 =
          CGAL::squared_distance(ktri(tri(s.va, a.triangles[i])), ktri(tri(s.vb, b.triangles[k])));
      if (d2 < exact_margin2) {
        below = true;
        out.distance = std::min(out.distance, std::sqrt(CGAL::to_double(d2)));
        break;
      }
    }
  }
  out.below_margin = margin > 0 && below;
  return out;
}

bool exactPointInMesh(const Eigen::Vector3d& p_W, const TriangleMesh& mesh,
                      const Eigen::Isometry3d& X_WM) {
  const auto v = posed(mesh, X_WM);
  // Outside the posed vertices' bounding box (double comparisons of the very coordinates the
  // predicates below read, so exact): neither inside nor on the surface. An empty mesh has an
  // empty box: no surface, no inside (as the parity of no crossing).
  Eigen::AlignedBox3d all;
  for (const Eigen::Vector3d& x : v) all.extend(x);
  if (!all.contains(p_W)) return false;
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
      // A triangle whose corners all lie strictly behind p along an axis on which the ray
      // advances (or ahead of it where the ray recedes) can neither hold p nor meet the ray:
      // skipped by exact comparisons, without the predicates.
      const Triangle3 corners = tri(v, t);
      const Eigen::AlignedBox3d b = box(corners);
      bool behind = false;
      for (int k = 0; k < 3 && !behind; ++k)
        behind = d[k] > 0 ? b.max()[k] < p_W[k] : b.min()[k] > p_W[k];
      if (behind) continue;
      const K::Triangle_3 kt = ktri(corners);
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
