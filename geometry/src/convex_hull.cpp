// The convex hull of a point set (qhull), for the verifier's first distance bounds and the
// planner's self-clearance bound.
#include <clearstep/geometry/mesh.h>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

#include <array>
#include <cstdio>

namespace clearstep {

TriangleMesh convexHull(const std::vector<Eigen::Vector3d>& points) {
  TriangleMesh hull;
  if (points.size() < 4) return hull;
  std::vector<coordT> coords;
  coords.reserve(points.size() * 3);
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) {
    coords.insert(coords.end(), {p.x(), p.y(), p.z()});
    centroid += p;
  }
  centroid /= static_cast<double>(points.size());
  qhT qh_qh;
  qhT* qh = &qh_qh;
  QHULL_LIB_CHECK
  qh_zero(qh, nullptr);
  char flags[] = "qhull Qt";
  std::FILE* devnull = std::fopen("/dev/null", "w");
  const int rc = qh_new_qhull(qh, 3, static_cast<int>(points.size()), coords.data(), False, flags,
                              nullptr, devnull);
  if (rc == 0) {
    std::vector<int> new_index(points.size(), -1);
    facetT* facet;
    FORALLfacets {
      std::array<int, 3> tri{};
      int k = 0;
      vertexT *vertex, **vertexp;
      FOREACHvertex_(facet->vertices) {
        if (k < 3) {
          const int id = qh_pointid(qh, vertex->point);
          int& ni = new_index[static_cast<std::size_t>(id)];
          if (ni < 0) {
            ni = static_cast<int>(hull.vertices.size());
            hull.vertices.push_back(points[static_cast<std::size_t>(id)]);
          }
          tri[static_cast<std::size_t>(k)] = ni;
        }
        ++k;
      }
      if (k != 3) continue;
      const Eigen::Vector3d &a = hull.vertices[static_cast<std::size_t>(tri[0])],
                            &b = hull.vertices[static_cast<std::size_t>(tri[1])],
                            &c = hull.vertices[static_cast<std::size_t>(tri[2])];
      if ((b - a).cross(c - a).dot(a - centroid) < 0) std::swap(tri[1], tri[2]);
      hull.triangles.push_back(tri);
    }
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong = 0, totlong = 0;
  qh_memfreeshort(qh, &curlong, &totlong);
  if (devnull) std::fclose(devnull);
  if (rc != 0) return {};
  return hull;
}

}  // namespace clearstep
