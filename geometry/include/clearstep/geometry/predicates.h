#pragma once
/** @file Signed-area (orientation) predicates and the 2D intersection tests built on them, in
 * the sagittal plane (x forward, z up). Touching counts as intersecting everywhere.
 *
 * Every test comes in two arithmetics: Double evaluates the determinants in floating point
 * (fast, may be wrong within rounding of a degeneracy); Exact decides the sign exactly for the
 * given double inputs (CGAL's filtered exact predicates), so it is right on collinear and
 * touching configurations.
 */
#include <Eigen/Core>

#include <vector>

namespace clearstep {

/** A point of the sagittal plane: (x, z), m. */
using Point2 = Eigen::Vector2d;

enum class Arithmetic { Double, Exact };

/** Twice the signed area of triangle abc, in double: > 0 when a, b, c turn counter-clockwise
 *  (x right, z up), < 0 clockwise, 0 collinear (up to rounding). m^2. */
double signedArea2(const Point2& a, const Point2& b, const Point2& c);

/** Sign of the orientation of abc: +1 CCW, -1 CW, 0 collinear, in the chosen arithmetic. */
int orientation(const Point2& a, const Point2& b, const Point2& c,
                Arithmetic arithmetic = Arithmetic::Exact);

/** True when closed segments [a0,a1] and [b0,b1] share a point (touching included). */
bool segmentsIntersect(const Point2& a0, const Point2& a1, const Point2& b0, const Point2& b1,
                       Arithmetic arithmetic = Arithmetic::Exact);

/** An axis-aligned closed rectangle in the sagittal plane, m. */
struct Rect2 {
  double x_min = 0, z_min = 0, x_max = 0, z_max = 0;
};

/** True when the closed segment meets the closed rectangle (boundary or interior). */
bool segmentIntersectsRect(const Point2& a, const Point2& b, const Rect2& rect,
                           Arithmetic arithmetic = Arithmetic::Exact);

/** True when the closed polygon region (boundary and interior; simple polygon, either winding,
 *  at least 3 vertices; 2 vertices are treated as a segment, 1 as a point) meets the closed
 *  rectangle. @throws std::invalid_argument on an empty polygon or a degenerate rectangle
 *  (x_min > x_max or z_min > z_max) or non-finite input. */
bool polygonIntersectsRect(const std::vector<Point2>& polygon, const Rect2& rect,
                           Arithmetic arithmetic = Arithmetic::Exact);

/** True when point p lies in the closed simple polygon (boundary included). */
bool pointInPolygon(const Point2& p, const std::vector<Point2>& polygon,
                    Arithmetic arithmetic = Arithmetic::Exact);

}  // namespace clearstep
