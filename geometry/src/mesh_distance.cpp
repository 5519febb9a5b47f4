// Brute-force triangle and mesh distance queries (the oracle for the FCL-based checks).
#include <clearstep/geometry/mesh_distance.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace clearstep {

namespace {

using Eigen::Vector3d;

double orient3d(const Vector3d& a, const Vector3d& b, const Vector3d& c, const Vector3d& d) {
  return (b - a).dot((c - a).cross(d - a));
}

int sign(double v) { return (v > 0) - (v < 0); }

/** 2D orientation in the coordinate plane (i, j). */
double orient2d(const Vector3d& a, const Vector3d& b, const Vector3d& c, int i, int j) {
  return (b[i] - a[i]) * (c[j] - a[j]) - (b[j] - a[j]) * (c[i] - a[i]);
}

bool pointInTriangle2d(const Vector3d& p, const Triangle3& t, int i, int j) {
  const int s0 = sign(orient2d(t[0], t[1], p, i, j));
  const int s1 = sign(orient2d(t[1], t[2], p, i, j));
  const int s2 = sign(orient2d(t[2], t[0], p, i, j));
  const bool has_neg = s0 < 0 || s1 < 0 || s2 < 0;
  const bool has_pos = s0 > 0 || s1 > 0 || s2 > 0;
  return !(has_neg && has_pos);
}

/** Closed segments [p, q] and [a, b] of one plane, projected on the coordinate plane (i, j). */
bool segmentsIntersect2d(const Vector3d& p, const Vector3d& q, const Vector3d& a, const Vector3d& b,
                         int i, int j) {
  const int d1 = sign(orient2d(a, b, p, i, j)), d2 = sign(orient2d(a, b, q, i, j));
  const int d3 = sign(orient2d(p, q, a, i, j)), d4 = sign(orient2d(p, q, b, i, j));
  if (d1 * d2 < 0 && d3 * d4 < 0) return true;
  auto onSegment = [i, j](const Vector3d& s0, const Vector3d& s1, const Vector3d& r) {
    return std::min(s0[i], s1[i]) <= r[i] && r[i] <= std::max(s0[i], s1[i]) &&
           std::min(s0[j], s1[j]) <= r[j] && r[j] <= std::max(s0[j], s1[j]);
  };
  if (d1 == 0 && onSegment(a, b, p)) return true;
  if (d2 == 0 && onSegment(a, b, q)) return true;
  if (d3 == 0 && onSegment(p, q, a)) return true;
  if (d4 == 0 && onSegment(p, q, b)) return true;
  return false;
}

/** Closed segment [p, q] against closed triangle t. On success `point` is a common point. */
bool segmentTriangleIntersect(const Vector3d& p, const Vector3d& q, const Triangle3& t,
                              Vector3d* point) {
  const double dp = orient3d(t[0], t[1], t[2], p);
  const double dq = orient3d(t[0], t[1], t[2], q);
  if ((dp > 0 && dq > 0) || (dp < 0 && dq < 0)) return false;
  if (dp == 0 && dq == 0) {
    // Coplanar: project on the coordinate plane where the triangle is largest.
    const Vector3d n = (t[1] - t[0]).cross(t[2] - t[0]);
    int drop = 0;
    if (std::abs(n.y()) > std::abs(n[drop])) drop = 1;
    if (std::abs(n.z()) > std::abs(n[drop])) drop = 2;
    const int i = (drop + 1) % 3, j = (drop + 2) % 3;
    if (n.squaredNorm() == 0) return false;  // degenerate triangle: left to the feature tests
    if (pointInTriangle2d(p, t, i, j)) {
      if (point) *point = p;
      return true;
    }
    if (pointInTriangle2d(q, t, i, j)) {
      if (point) *point = q;
      return true;
    }
    for (int e = 0; e < 3; ++e) {
      const Vector3d& a = t[static_cast<std::size_t>(e)];
      const Vector3d& b = t[static_cast<std::size_t>((e + 1) % 3)];
      if (segmentsIntersect2d(p, q, a, b, i, j)) {
        if (point) {
          const SegmentClosestPoints c = closestPointsOnSegments(p, q, a, b);
          *point = 0.5 * (c.p + c.q);
        }
        return true;
      }
    }
    return false;
  }
  // The segment meets the plane at one point; it is in the triangle when the line through
  // p, q passes on the same side of the three edges.
  const double s0 = orient3d(p, q, t[0], t[1]);
  const double s1 = orient3d(p, q, t[1], t[2]);
  const double s2 = orient3d(p, q, t[2], t[0]);
  const bool has_neg = s0 < 0 || s1 < 0 || s2 < 0;
  const bool has_pos = s0 > 0 || s1 > 0 || s2 > 0;
  if (has_neg && has_pos) return false;
  if (!has_neg && !has_pos) return false;  // degenerate triangle or segment: feature tests decide
  if (point) {
    const double s = dp / (dp - dq);
    *point = p + s * (q - p);
  }
  return true;
}

struct Box {
  Vector3d lo, hi;
};

double boxDistanceSquared(const Box& a, const Box& b) {
  double d2 = 0;
  for (int i = 0; i < 3; ++i) {
    const double gap = std::max({0.0, a.lo[i] - b.hi[i], b.lo[i] - a.hi[i]});
    d2 += gap * gap;
  }
  return d2;
}

std::vector<Triangle3> posedTriangles(const TriangleMesh& m, const Eigen::Isometry3d& X,
                                      const char* which) {
  if (m.triangles.empty())
    throw std::invalid_argument(std::string("meshDistance(): mesh ") + which + " has no triangles");
  std::vector<Vector3d> v;
  v.reserve(m.vertices.size());
  for (const Vector3d& p : m.vertices) v.push_back(X * p);
  std::vector<Triangle3> out;
  out.reserve(m.triangles.size());
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    Triangle3 tri;
    for (std::size_t c = 0; c < 3; ++c) {
      const int i = m.triangles[t][c];
      if (i < 0 || static_cast<std::size_t>(i) >= v.size())
        throw std::invalid_argument(std::string("meshDistance(): mesh ") + which + " triangle " +
                                    std::to_string(t) + " has vertex index " + std::to_string(i) +
                                    "; the mesh has " + std::to_string(v.size()) + " vertices");
      tri[c] = v[static_cast<std::size_t>(i)];
    }
    out.push_back(tri);
  }
  return out;
}

Box boxOf(const Triangle3& t) {
  return {t[0].cwiseMin(t[1]).cwiseMin(t[2]), t[0].cwiseMax(t[1]).cwiseMax(t[2])};
}

}  // namespace

Vector3d closestPointOnTriangle(const Vector3d& p, const Triangle3& t) {
  // Ericson, Real-Time Collision Detection, 5.1.5: Voronoi regions of the triangle.
  const Vector3d& a = t[0];
  const Vector3d& b = t[1];
  const Vector3d& c = t[2];
  const Vector3d ab = b - a, ac = c - a, ap = p - a;
  if (ab.cross(ac).squaredNorm() == 0) {
    // Degenerate: the closest point of its three edges.
    Vector3d best = a;
    double best_d = std::numeric_limits<double>::infinity();
    for (int e = 0; e < 3; ++e) {
      const SegmentClosestPoints s = closestPointsOnSegments(
          t[static_cast<std::size_t>(e)], t[static_cast<std::size_t>((e + 1) % 3)], p, p);
      if (s.distance < best_d) {
        best_d = s.distance;
        best = s.p;
      }
    }
    return best;
  }
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
  const Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

SegmentClosestPoints closestPointsOnSegments(const Vector3d& p0, const Vector3d& p1,
                                             const Vector3d& q0, const Vector3d& q1) {
  // Ericson 5.1.9, with the clamping done so that parallel segments are handled.
  const Vector3d d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  double s = 0, t = 0;
  if (a == 0 && e == 0) {
    s = t = 0;
  } else if (a == 0) {
    s = 0;
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e == 0) {
      t = 0;
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2);
      const double denom = a * e - b * b;
      s = denom > 0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0) {
        t = 0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1) {
        t = 1;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  SegmentClosestPoints out;
  out.s = s;
  out.t = t;
  out.p = p0 + s * d1;
  out.q = q0 + t * d2;
  out.distance = (out.p - out.q).norm();
  return out;
}

bool trianglesIntersect(const Triangle3& a, const Triangle3& b, Vector3d* point) {
  // Two closed triangles meet exactly when an edge of one meets the other triangle: the
  // intersection (a segment, a point or, when coplanar, a polygon) has its boundary on edges.
  for (int e = 0; e < 3; ++e) {
    if (segmentTriangleIntersect(a[static_cast<std::size_t>(e)],
                                 a[static_cast<std::size_t>((e + 1) % 3)], b, point))
      return true;
    if (segmentTriangleIntersect(b[static_cast<std::size_t>(e)],
                                 b[static_cast<std::size_t>((e + 1) % 3)], a, point))
      return true;
  }
  return false;
}

TriangleDistance triangleDistance(const Triangle3& a, const Triangle3& b) {
  TriangleDistance out;
  Vector3d common;
  if (trianglesIntersect(a, b, &common)) {
    out.distance = 0;
    out.p_A = out.p_B = common;
    out.intersecting = true;
    return out;
  }
  double best = std::numeric_limits<double>::infinity();
  auto consider = [&](const Vector3d& pa, const Vector3d& pb) {
    const double d = (pa - pb).norm();
    if (d < best) {
      best = d;
      out.p_A = pa;
      out.p_B = pb;
    }
  };
  for (std::size_t i = 0; i < 3; ++i) {
    consider(a[i], closestPointOnTriangle(a[i], b));
    consider(closestPointOnTriangle(b[i], a), b[i]);
  }
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < 3; ++j) {
      const SegmentClosestPoints s =
          closestPointsOnSegments(a[i], a[(i + 1) % 3], b[j], b[(j + 1) % 3]);
      consider(s.p, s.q);
    }
  out.distance = best;
  out.intersecting = best == 0;
  return out;
}

MeshDistance meshDistance(const TriangleMesh& a, const Eigen::Isometry3d& X_WA,
                          const TriangleMesh& b, const Eigen::Isometry3d& X_WB) {
  const std::vector<Triangle3> ta = posedTriangles(a, X_WA, "A");
  const std::vector<Triangle3> tb = posedTriangles(b, X_WB, "B");
  std::vector<Box> ba, bb;
  ba.reserve(ta.size());
  bb.reserve(tb.size());
  for (const Triangle3& t : ta) ba.push_back(boxOf(t));
  for (const Triangle3& t : tb) bb.push_back(boxOf(t));
  Box all_b = bb.front();
  for (const Box& x : bb) {
    all_b.lo = all_b.lo.cwiseMin(x.lo);
    all_b.hi = all_b.hi.cwiseMax(x.hi);
  }
  MeshDistance out;
  double best = std::numeric_limits<double>::infinity();
  double best2 = best;
  for (std::size_t i = 0; i < ta.size(); ++i) {
    if (boxDistanceSquared(ba[i], all_b) > best2) continue;
    for (std::size_t j = 0; j < tb.size(); ++j) {
      if (boxDistanceSquared(ba[i], bb[j]) > best2) continue;
      const TriangleDistance d = triangleDistance(ta[i], tb[j]);
      if (d.distance < best) {
        best = d.distance;
        best2 = best * best;
        out.distance = d.distance;
        out.p_WA = d.p_A;
        out.p_WB = d.p_B;
        out.triangle_a = static_cast<int>(i);
        out.triangle_b = static_cast<int>(j);
        out.intersecting = d.intersecting;
        if (d.intersecting) return out;
      }
    }
  }
  return out;
}

}  // namespace clearstep
