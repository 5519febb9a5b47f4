// Signed-area predicates and the 2D intersection tests built on them.
//
// Every sign that decides an answer comes from orient() in the caller's arithmetic; the only
// other operations are comparisons of input coordinates, which are exact in any arithmetic.
// So with Arithmetic::Exact every answer is exact for the given double inputs.
#include <clearstep/geometry/predicates.h>

// Only CGAL's kernel predicates (LGPL part) are used here.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <sstream>
#include <stdexcept>
#include <string>

namespace clearstep {
namespace {

using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;

std::string str(const Point2& p) {
  std::ostringstream out;
  out.precision(17);
  out << "(" << p.x() << ", " << p.y() << ")";
  return out.str();
}

std::string str(const Rect2& r) {
  std::ostringstream out;
  out.precision(17);
  out << "{x_min " << r.x_min << ", z_min " << r.z_min << ", x_max " << r.x_max << ", z_max "
      << r.z_max << "}";
  return out.str();
}

bool finite(const Point2& p) { return std::isfinite(p.x()) && std::isfinite(p.y()); }

void requireFinite(const char* function, const char* what, const Point2& p) {
  if (!finite(p)) {
    throw std::invalid_argument(std::string(function) + "(): " + what + " = " + str(p) +
                                " is not finite");
  }
}

void requireValidRect(const char* function, const Rect2& r) {
  if (!std::isfinite(r.x_min) || !std::isfinite(r.z_min) || !std::isfinite(r.x_max) ||
      !std::isfinite(r.z_max)) {
    throw std::invalid_argument(std::string(function) + "(): rectangle " + str(r) +
                                " has a non-finite bound");
  }
  if (r.x_min > r.x_max || r.z_min > r.z_max) {
    throw std::invalid_argument(std::string(function) + "(): rectangle " + str(r) +
                                " is degenerate (x_min > x_max or z_min > z_max)");
  }
}

void requireValidPolygon(const char* function, const std::vector<Point2>& polygon) {
  if (polygon.empty()) {
    throw std::invalid_argument(std::string(function) + "(): polygon has 0 vertices");
  }
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    if (!finite(polygon[i])) {
      throw std::invalid_argument(std::string(function) + "(): polygon vertex " +
                                  std::to_string(i) + " = " + str(polygon[i]) + " is not finite");
    }
  }
}

int sign(double v) { return (v > 0) - (v < 0); }

// Orientation without input validation (inputs already checked by the public entry point).
int orient(const Point2& a, const Point2& b, const Point2& c, Arithmetic arithmetic) {
  if (arithmetic == Arithmetic::Double) {
    return sign(signedArea2(a, b, c));
  }
  const CGAL::Orientation o = CGAL::orientation(
      Epick::Point_2(a.x(), a.y()), Epick::Point_2(b.x(), b.y()), Epick::Point_2(c.x(), c.y()));
  return o == CGAL::LEFT_TURN ? 1 : (o == CGAL::RIGHT_TURN ? -1 : 0);
}

// True when c, known to be collinear with a and b, lies in the closed bounding box of [a, b]
// (hence on the closed segment). Comparisons only: exact.
bool inBox(const Point2& a, const Point2& b, const Point2& c) {
  return std::min(a.x(), b.x()) <= c.x() && c.x() <= std::max(a.x(), b.x()) &&
         std::min(a.y(), b.y()) <= c.y() && c.y() <= std::max(a.y(), b.y());
}

bool onSegment(const Point2& a, const Point2& b, const Point2& p, Arithmetic arithmetic) {
  return orient(a, b, p, arithmetic) == 0 && inBox(a, b, p);
}

bool segmentsMeet(const Point2& a0, const Point2& a1, const Point2& b0, const Point2& b1,
                  Arithmetic arithmetic) {
  const int o1 = orient(a0, a1, b0, arithmetic);
  const int o2 = orient(a0, a1, b1, arithmetic);
  const int o3 = orient(b0, b1, a0, arithmetic);
  const int o4 = orient(b0, b1, a1, arithmetic);
  if (o1 == 0 && o2 == 0 && o3 == 0 && o4 == 0) {
    // All four points on one line (or a segment is a point on the other's line): the
    // segments meet when their boxes overlap, which on a common line is overlap of intervals.
    return std::max(std::min(a0.x(), a1.x()), std::min(b0.x(), b1.x())) <=
               std::min(std::max(a0.x(), a1.x()), std::max(b0.x(), b1.x())) &&
           std::max(std::min(a0.y(), a1.y()), std::min(b0.y(), b1.y())) <=
               std::min(std::max(a0.y(), a1.y()), std::max(b0.y(), b1.y()));
  }
  // Not all collinear: each segment must reach the other's line. When one orientation is 0 the
  // two lines are distinct and meet at that endpoint, which the other test places on the
  // segment.
  return o1 * o2 <= 0 && o3 * o4 <= 0;
}

bool pointInRect(const Point2& p, const Rect2& r) {
  return r.x_min <= p.x() && p.x() <= r.x_max && r.z_min <= p.y() && p.y() <= r.z_max;
}

bool segmentMeetsRect(const Point2& a, const Point2& b, const Rect2& r, Arithmetic arithmetic) {
  // Bounding boxes apart: no meeting (comparisons of the given doubles, exact in any mode).
  if (std::max(a.x(), b.x()) < r.x_min || std::min(a.x(), b.x()) > r.x_max ||
      std::max(a.y(), b.y()) < r.z_min || std::min(a.y(), b.y()) > r.z_max) {
    return false;
  }
  if (pointInRect(a, r) || pointInRect(b, r)) {
    return true;
  }
  // Both endpoints outside: a connected segment meeting the closed rectangle crosses its
  // boundary, i.e. meets one of the four edges.
  const Point2 c00(r.x_min, r.z_min), c10(r.x_max, r.z_min), c11(r.x_max, r.z_max),
      c01(r.x_min, r.z_max);
  return segmentsMeet(a, b, c00, c10, arithmetic) || segmentsMeet(a, b, c10, c11, arithmetic) ||
         segmentsMeet(a, b, c11, c01, arithmetic) || segmentsMeet(a, b, c01, c00, arithmetic);
}

bool pointInPolygonImpl(const Point2& p, const std::vector<Point2>& poly, Arithmetic arithmetic) {
  const std::size_t n = poly.size();
  if (n == 1) {
    return p == poly[0];
  }
  // Boundary first (closed polygon).
  for (std::size_t i = 0; i < n; ++i) {
    if (onSegment(poly[i], poly[(i + 1) % n], p, arithmetic)) {
      return true;
    }
  }
  if (n == 2) {
    return false;
  }
  // Winding number (Sunday): upward edges with p strictly left count +1, downward edges with p
  // strictly right count -1. The half-open z rule makes vertices on the ray count once. Any
  // winding; non-zero means inside for a simple polygon.
  int winding = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Point2& a = poly[i];
    const Point2& b = poly[(i + 1) % n];
    if (a.y() <= p.y()) {
      if (b.y() > p.y() && orient(a, b, p, arithmetic) > 0) {
        ++winding;
      }
    } else if (b.y() <= p.y() && orient(a, b, p, arithmetic) < 0) {
      --winding;
    }
  }
  return winding != 0;
}

}  // namespace

double signedArea2(const Point2& a, const Point2& b, const Point2& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

int orientation(const Point2& a, const Point2& b, const Point2& c, Arithmetic arithmetic) {
  requireFinite("orientation", "a", a);
  requireFinite("orientation", "b", b);
  requireFinite("orientation", "c", c);
  return orient(a, b, c, arithmetic);
}

bool segmentsIntersect(const Point2& a0, const Point2& a1, const Point2& b0, const Point2& b1,
                       Arithmetic arithmetic) {
  requireFinite("segmentsIntersect", "a0", a0);
  requireFinite("segmentsIntersect", "a1", a1);
  requireFinite("segmentsIntersect", "b0", b0);
  requireFinite("segmentsIntersect", "b1", b1);
  return segmentsMeet(a0, a1, b0, b1, arithmetic);
}

bool segmentIntersectsRect(const Point2& a, const Point2& b, const Rect2& rect,
                           Arithmetic arithmetic) {
  requireFinite("segmentIntersectsRect", "a", a);
  requireFinite("segmentIntersectsRect", "b", b);
  requireValidRect("segmentIntersectsRect", rect);
  return segmentMeetsRect(a, b, rect, arithmetic);
}

bool polygonIntersectsRect(const std::vector<Point2>& polygon, const Rect2& rect,
                           Arithmetic arithmetic) {
  requireValidPolygon("polygonIntersectsRect", polygon);
  requireValidRect("polygonIntersectsRect", rect);
  const std::size_t n = polygon.size();
  if (n == 1) {
    return pointInRect(polygon[0], rect);
  }
  // The polygon's bounding box apart from the rectangle: disjoint (exact comparisons).
  double x_min = polygon[0].x(), x_max = x_min, z_min = polygon[0].y(), z_max = z_min;
  for (const Point2& p : polygon) {
    x_min = std::min(x_min, p.x());
    x_max = std::max(x_max, p.x());
    z_min = std::min(z_min, p.y());
    z_max = std::max(z_max, p.y());
  }
  if (x_max < rect.x_min || x_min > rect.x_max || z_max < rect.z_min || z_min > rect.z_max) {
    return false;
  }
  // Boundaries meet, or a polygon vertex is inside the rectangle (covered by the edge test,
  // which accepts an endpoint inside).
  for (std::size_t i = 0; i < n; ++i) {
    if (segmentMeetsRect(polygon[i], polygon[(i + 1) % n], rect, arithmetic)) {
      return true;
    }
  }
  if (n == 2) {
    return false;
  }
  // Boundaries disjoint: either the rectangle lies inside the polygon or they are disjoint.
  return pointInPolygonImpl(Point2(rect.x_min, rect.z_min), polygon, arithmetic);
}

bool pointInPolygon(const Point2& p, const std::vector<Point2>& polygon, Arithmetic arithmetic) {
  requireFinite("pointInPolygon", "p", p);
  requireValidPolygon("pointInPolygon", polygon);
  return pointInPolygonImpl(p, polygon, arithmetic);
}

}  // namespace clearstep
