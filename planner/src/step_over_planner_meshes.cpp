// The step-over planner's 3D-conservative sagittal check: the leg links' collision meshes, posed
// by forward kinematics and projected onto the world x-z plane, against the obstacle rectangle.
//
// Why it is conservative: the obstacle is a box whose lateral extent covers the robot, so its
// projection along y is the rectangle; the projection is 1-Lipschitz, so the x-z distance between
// the projected mesh and the rectangle is at most the 3D distance between the mesh and the box.
// The projection of a closed surface equals the projection of the solid it bounds (every line
// along y through the solid meets its surface), so the minimum over the projected triangles is
// the projected solid's distance.
#include "step_over_planner_internal.h"

#include <clearstep/geometry/kinematics.h>
#include <clearstep/geometry/link_hulls.h>
#include <clearstep/geometry/recent_cache.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace clearstep::detail {

namespace {

double cross(const Point2& a, const Point2& b) { return a.x() * b.y() - a.y() * b.x(); }

/** True when point p is in the closed triangle (either winding). */
bool inTriangle(const Point2& p, const Point2& a, const Point2& b, const Point2& c) {
  const double d1 = cross(b - a, p - a), d2 = cross(c - b, p - b), d3 = cross(a - c, p - c);
  const bool neg = d1 < 0 || d2 < 0 || d3<0, pos = d1> 0 || d2 > 0 || d3 > 0;
  return !(neg && pos);
}

/** Distance between the closed triangle and the closed rectangle, 0 when they meet. */
double triangleRectDistance(const Point2& a, const Point2& b, const Point2& c, const Rect2& r) {
  for (const Point2* p : {&a, &b, &c})
    if (p->x() >= r.x_min && p->x() <= r.x_max && p->y() >= r.z_min && p->y() <= r.z_max)
      return 0.0;
  if (segmentIntersectsRect(a, b, r, Arithmetic::Exact) ||
      segmentIntersectsRect(b, c, r, Arithmetic::Exact) ||
      segmentIntersectsRect(c, a, r, Arithmetic::Exact) ||
      inTriangle(Point2(r.x_min, r.z_min), a, b, c))
    return 0.0;
  return std::min(
      {segmentRectDistance(a, b, r), segmentRectDistance(b, c, r), segmentRectDistance(c, a, r)});
}

/** Lower bound of the distance between the points' bounding box and the rectangle. */
double boxRectDistance(double x0, double x1, double z0, double z1, const Rect2& r) {
  const double dx = std::max({r.x_min - x1, 0.0, x0 - r.x_max});
  const double dz = std::max({r.z_min - z1, 0.0, z0 - r.z_max});
  return std::sqrt(dx * dx + dz * dz);  // not std::hypot: slow, and dx, dz are metres
}

std::array<Eigen::Vector3d, 8> corners(const Eigen::AlignedBox3d& box) {
  std::array<Eigen::Vector3d, 8> c;
  for (int k = 0; k < 8; ++k)
    c[static_cast<std::size_t>(k)] = box.corner(static_cast<Eigen::AlignedBox3d::CornerType>(k));
  return c;
}

LegMesh::Box centreAndHalf(const Eigen::AlignedBox3d& box) {
  const Eigen::Vector3d centre = 0.5 * (box.min() + box.max());
  return {centre, 0.5 * (box.max() - box.min()), 1.0 + centre.cwiseAbs().sum()};
}

/** Splits m.triangles into clusters of at most kLeaf triangles: halves by the triangle centroids'
 *  median along the longest axis of their box, recursively; reorders m.triangles to match, and
 *  records the halving as m.tree. */
void clusterTriangles(LegMesh& m) {
  constexpr std::size_t kLeaf = 24;
  const std::vector<std::array<int, 3>> tris = m.triangles;
  std::vector<Eigen::Vector3d> centroid(tris.size());
  for (std::size_t i = 0; i < tris.size(); ++i)
    centroid[i] =
        (m.p_L[static_cast<std::size_t>(tris[i][0])] + m.p_L[static_cast<std::size_t>(tris[i][1])] +
         m.p_L[static_cast<std::size_t>(tris[i][2])]) /
        3.0;
  std::vector<std::size_t> order(tris.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  m.triangles.clear();
  m.clusters.clear();
  m.tree.clear();
  auto split = [&](auto& self, std::size_t b, std::size_t e) -> void {
    Eigen::AlignedBox3d box;  // of the triangles' vertices
    for (std::size_t i = b; i < e; ++i)
      for (int v : tris[order[i]]) box.extend(m.p_L[static_cast<std::size_t>(v)]);
    const std::size_t node = m.tree.size();
    m.tree.push_back({centreAndHalf(box), -1, 0});
    if (e - b > kLeaf) {
      Eigen::AlignedBox3d cbox;
      for (std::size_t i = b; i < e; ++i) cbox.extend(centroid[order[i]]);
      Eigen::Index axis = 0;
      cbox.sizes().maxCoeff(&axis);
      const std::size_t mid = b + (e - b) / 2;
      std::nth_element(order.begin() + static_cast<std::ptrdiff_t>(b),
                       order.begin() + static_cast<std::ptrdiff_t>(mid),
                       order.begin() + static_cast<std::ptrdiff_t>(e),
                       [&](std::size_t x, std::size_t y) {
                         return centroid[x][axis] < centroid[y][axis] ||
                                (centroid[x][axis] == centroid[y][axis] && x < y);
                       });
      self(self, b, mid);
      self(self, mid, e);
    } else {
      LegMesh::Cluster c;
      c.begin = static_cast<int>(m.triangles.size());
      for (std::size_t i = b; i < e; ++i) {
        m.triangles.push_back(tris[order[i]]);
        for (int v : tris[order[i]]) c.vertices.push_back(v);
      }
      std::sort(c.vertices.begin(), c.vertices.end());
      c.vertices.erase(std::unique(c.vertices.begin(), c.vertices.end()), c.vertices.end());
      c.end = static_cast<int>(m.triangles.size());
      m.tree[node].cluster = static_cast<int>(m.clusters.size());
      m.clusters.push_back(std::move(c));
    }
    m.tree[node].skip = static_cast<int>(m.tree.size());
  };
  split(split, 0, order.size());
}

/** An x-z box. */
struct Box2 {
  double x0, x1, z0, z1;
};

/** An x-z box around the posed box: the world centre and the half sizes |R| h along x and z
 *  (the corners' extent), padded by 1e-12 (1 + |p| + |c| + e) m, p the translation, so that
 *  rounding never makes it smaller than the posed box's projection. */
Box2 projectedBox(const Eigen::Isometry3d& X, const LegMesh::Box& b) {
  const Eigen::Matrix3d& R = X.linear();
  const Eigen::Vector3d& c = b.centre;
  const Eigen::Vector3d& h = b.half;
  const double cx = R(0, 0) * c.x() + R(0, 1) * c.y() + R(0, 2) * c.z() + X.translation().x();
  const double cz = R(2, 0) * c.x() + R(2, 1) * c.y() + R(2, 2) * c.z() + X.translation().z();
  double ex = std::abs(R(0, 0)) * h.x() + std::abs(R(0, 1)) * h.y() + std::abs(R(0, 2)) * h.z();
  double ez = std::abs(R(2, 0)) * h.x() + std::abs(R(2, 1)) * h.y() + std::abs(R(2, 2)) * h.z();
  constexpr double kPad = 1e-12;
  const double scale = b.pad_scale;
  ex += kPad * (scale + std::abs(X.translation().x()) + ex);
  ez += kPad * (scale + std::abs(X.translation().z()) + ez);
  return {cx - ex, cx + ex, cz - ez, cz + ez};
}

/** Distance of a mesh's projected bounding box (posed by X) to the rectangle: a lower bound of
 *  the mesh's own distance. */
double meshBoxRectDistance(const Eigen::Isometry3d& X, const LegMesh& m, const Rect2& rect) {
  const Box2 mb = projectedBox(X, m.box);
  return boxRectDistance(mb.x0, mb.x1, mb.z0, mb.z1, rect);
}

std::vector<LegMesh> buildLegMeshes(const RobotModel& model, const LegData& leg) {
  std::vector<LegMesh> out;
  for (std::size_t i = 0; i < leg.path.size(); ++i) {
    const int l = model.joints()[static_cast<std::size_t>(leg.path[i])].child_link;
    const Link& link = model.links()[static_cast<std::size_t>(l)];
    if (link.collision.empty()) continue;
    LegMesh m;
    m.link = l;
    m.path_index = static_cast<int>(i);
    m.part = l == leg.thigh_link   ? "thigh"
             : l == leg.shank_link ? "shank"
             : l == leg.foot_link  ? "foot"
             : l == leg.ankle_link ? "ankle"
                                   : link.name;
    Eigen::AlignedBox3d box;
    for (const LinkGeometry& g : link.collision) {
      const auto base = static_cast<int>(m.p_L.size());
      for (const Eigen::Vector3d& v : g.mesh->vertices) {
        m.p_L.push_back(g.X_LG * v);
        box.extend(m.p_L.back());
      }
      for (const auto& t : g.mesh->triangles)
        m.triangles.push_back({base + t[0], base + t[1], base + t[2]});
    }
    if (m.triangles.empty()) continue;
    m.box_L = corners(box);
    m.box = centreAndHalf(box);
    clusterTriangles(m);
    out.push_back(std::move(m));
  }
  return out;
}

/** What buildLegMeshes() reads: the model's collision geometry (shared from
 *  linkCollisionGeometry(), whose cache key covers every link's name, meshes and poses; held
 *  here, so its address is not reused while cached) and the leg's links. */
struct LegMeshKey {
  std::shared_ptr<const std::vector<LinkCollisionGeometry>> geometry;
  std::vector<int> links;  ///< the child link of each path joint, then thigh, shank, foot, ankle
  bool operator==(const LegMeshKey& o) const { return geometry == o.geometry && links == o.links; }
};

}  // namespace

std::vector<LegMesh> makeLegMeshes(const RobotModel& model, const LegData& leg) {
  static RecentCache<LegMeshKey, std::vector<LegMesh>, 8> cache;
  LegMeshKey key{linkCollisionGeometry(model), {}};
  for (int j : leg.path)
    key.links.push_back(model.joints()[static_cast<std::size_t>(j)].child_link);
  key.links.insert(key.links.end(),
                   {leg.thigh_link, leg.shank_link, leg.foot_link, leg.ankle_link});
  return *cache.get(std::move(key), [&] { return buildLegMeshes(model, leg); });
}

void poseLegMeshes(const LegData& leg, const LegFrames& frames, std::vector<Eigen::Isometry3d>& X) {
  X.resize(leg.meshes.size());
  for (std::size_t i = 0; i < leg.meshes.size(); ++i)
    X[i] = frames.X_WPath[static_cast<std::size_t>(leg.meshes[i].path_index)];
}

void poseLegMeshes(const LegData& leg, const std::vector<Eigen::Isometry3d>& X_WL,
                   std::vector<Eigen::Isometry3d>& X) {
  X.resize(leg.meshes.size());
  for (std::size_t i = 0; i < leg.meshes.size(); ++i)
    X[i] = X_WL[static_cast<std::size_t>(leg.meshes[i].link)];
}

double legMeshRectDistance(const LegData& leg, const std::vector<Eigen::Isometry3d>& X_WM,
                           const Rect2& rect, double cutoff, std::string* part) {
  double best = std::numeric_limits<double>::infinity();
  thread_local std::vector<Point2> p;  // the posed vertices (scratch kept between calls)
  for (std::size_t i = 0; i < leg.meshes.size(); ++i) {
    const LegMesh& m = leg.meshes[i];
    const Eigen::Isometry3d& X = X_WM[i];
    const double limit = std::min(best, cutoff);
    if (meshBoxRectDistance(X, m, rect) >= limit) continue;
    p.resize(m.p_L.size());
    double d_mesh = std::numeric_limits<double>::infinity();
    // Down the box tree (an inner root holds the mesh's box, tested above): a subtree whose box is
    // as far as the nearest triangle so far, or the limit, is skipped whole.
    for (std::size_t n = m.tree.empty() || m.tree[0].cluster >= 0 ? 0 : 1; n < m.tree.size();) {
      const LegMesh::Node& node = m.tree[n];
      const Box2 nb = projectedBox(X, node.box);
      if (boxRectDistance(nb.x0, nb.x1, nb.z0, nb.z1, rect) >= std::min(d_mesh, limit)) {
        n = static_cast<std::size_t>(node.skip);
        continue;
      }
      ++n;
      if (node.cluster < 0) continue;
      const LegMesh::Cluster& c = m.clusters[static_cast<std::size_t>(node.cluster)];
      for (int v : c.vertices) {
        const Eigen::Vector3d w = transformPoint(X, m.p_L[static_cast<std::size_t>(v)]);
        p[static_cast<std::size_t>(v)] = Point2(w.x(), w.z());
      }
      for (int k = c.begin; k < c.end; ++k) {
        const auto& t = m.triangles[static_cast<std::size_t>(k)];
        const Point2 &a = p[static_cast<std::size_t>(t[0])], &b = p[static_cast<std::size_t>(t[1])],
                     &cc = p[static_cast<std::size_t>(t[2])];
        // The triangle's box bound, from its cheapest part first: each axis gap alone is a
        // lower bound of boxRectDistance() (sqrt(fl(x^2)) == x), so the same triangles are
        // skipped.
        const double m_now = std::min(d_mesh, limit);
        const double dx = std::max({rect.x_min - std::max({a.x(), b.x(), cc.x()}), 0.0,
                                    std::min({a.x(), b.x(), cc.x()}) - rect.x_max});
        if (dx >= m_now) continue;
        const double dz = std::max({rect.z_min - std::max({a.y(), b.y(), cc.y()}), 0.0,
                                    std::min({a.y(), b.y(), cc.y()}) - rect.z_max});
        if (dz >= m_now || std::sqrt(dx * dx + dz * dz) >= m_now) continue;
        d_mesh = std::min(d_mesh, triangleRectDistance(a, b, cc, rect));
        if (d_mesh == 0.0) break;
      }
      if (d_mesh == 0.0) break;
    }
    if (d_mesh < best) {
      best = d_mesh;
      if (part) *part = m.part;
    }
    if (best == 0.0) break;
  }
  return best;
}

double legMeshRectLowerBound(const LegData& leg, const std::vector<Eigen::Isometry3d>& X_WM,
                             const Rect2& rect) {
  double low = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < leg.meshes.size(); ++i)
    low = std::min(low, meshBoxRectDistance(X_WM[i], leg.meshes[i], rect));
  return low;
}

double legMeshLowestZ(const LegData& leg, const std::vector<Eigen::Isometry3d>& X_WM,
                      double above) {
  double low = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < leg.meshes.size(); ++i) {
    const LegMesh& m = leg.meshes[i];
    if (m.link != leg.foot_link || m.p_L.empty()) continue;
    double box_low = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3d& c : m.box_L)
      box_low = std::min(box_low, transformPoint(X_WM[i], c).z());
    if (box_low >= above) {
      low = std::min(low, box_low);
      continue;
    }
    for (const Eigen::Vector3d& v : m.p_L) low = std::min(low, transformPoint(X_WM[i], v).z());
  }
  return low;
}

}  // namespace clearstep::detail
