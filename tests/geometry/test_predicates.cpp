// Tests of the signed-area predicates and the 2D intersection tests.
//
// Oracles: closed forms (the Kettner et al. near-collinear grid, whose true orientation is
// 12 (p_z - p_x)); an independent exact orientation in 128-bit integers; an independent
// parametric (Cramer) formulation of segment intersection, exact in integers on a coarse grid
// and with margins on random doubles; Liang-Barsky clipping for segment/rectangle, exact in
// rationals on the grid; the angle-sum winding number for point in polygon; metamorphic moves
// (exact translation, swapping and reversing segments, reversing the polygon winding).
#include <clearstep/geometry/predicates.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace clearstep {
namespace {

__extension__ typedef __int128 Int128;

constexpr Arithmetic kExact = Arithmetic::Exact;
constexpr Arithmetic kDouble = Arithmetic::Double;
const double kPi = std::acos(-1.0);

template <typename T>
int sgn(T v) {
  return (v > T(0)) - (v < T(0));
}

// ---------------------------------------------------------------------------------------------
// Independent exact orientation: every double with 2^-1 <= |x| < 256 (and some smaller ones) is
// an integer multiple of 2^-53 below 2^61 in magnitude, so the determinant (differences below
// 2^62, products below 2^124) is exact in 128-bit integers.
constexpr int kFixedShift = 53;

bool toFixed(double x, std::int64_t* out) {
  if (!(std::fabs(x) < 256.0)) return false;
  const double y = std::ldexp(x, kFixedShift);
  if (y != std::trunc(y)) return false;
  *out = static_cast<std::int64_t>(y);
  return true;
}

bool representable(const Point2& p) {
  std::int64_t dummy = 0;
  return toFixed(p.x(), &dummy) && toFixed(p.y(), &dummy);
}

int oracleOrientation(const Point2& a, const Point2& b, const Point2& c) {
  std::int64_t ax = 0, ay = 0, bx = 0, by = 0, cx = 0, cy = 0;
  if (!toFixed(a.x(), &ax) || !toFixed(a.y(), &ay) || !toFixed(b.x(), &bx) ||
      !toFixed(b.y(), &by) || !toFixed(c.x(), &cx) || !toFixed(c.y(), &cy)) {
    ADD_FAILURE() << "oracleOrientation: input not representable in the fixed-point oracle";
    return 2;
  }
  const Int128 det = (Int128(bx) - ax) * (Int128(cy) - ay) - (Int128(by) - ay) * (Int128(cx) - ax);
  return sgn(det);
}

Point2 randomRepresentablePoint(std::mt19937_64& rng, double range) {
  std::uniform_real_distribution<double> u(-range, range);
  for (;;) {
    const Point2 p(u(rng), u(rng));
    if (representable(p)) return p;
  }
}

// ---------------------------------------------------------------------------------------------
// Integer-grid oracles (coordinates small integers, exact in 64-bit integers).
struct IPoint {
  std::int64_t x, z;
};

std::int64_t cross(IPoint o, IPoint a, IPoint b) {
  return (a.x - o.x) * (b.z - o.z) - (a.z - o.z) * (b.x - o.x);
}

// Closed segments meet: parametric formulation a0 + t da = b0 + u db, t, u in [0, 1].
bool oracleSegments(IPoint a0, IPoint a1, IPoint b0, IPoint b1) {
  const std::int64_t dax = a1.x - a0.x, daz = a1.z - a0.z, dbx = b1.x - b0.x, dbz = b1.z - b0.z;
  const std::int64_t wx = b0.x - a0.x, wz = b0.z - a0.z;
  const std::int64_t denom = dax * dbz - daz * dbx;
  if (denom != 0) {
    std::int64_t tn = wx * dbz - wz * dbx;  // t = tn / denom
    std::int64_t un = wx * daz - wz * dax;  // u = un / denom
    std::int64_t d = denom;
    if (d < 0) {
      d = -d;
      tn = -tn;
      un = -un;
    }
    return 0 <= tn && tn <= d && 0 <= un && un <= d;
  }
  const bool a_point = dax == 0 && daz == 0;
  const bool b_point = dbx == 0 && dbz == 0;
  if (a_point && b_point) return a0.x == b0.x && a0.z == b0.z;
  if (a_point || b_point) {
    // Point P on segment S0 + s dS: collinear and 0 <= (P - S0).dS <= |dS|^2.
    const IPoint p = a_point ? a0 : b0;
    const IPoint s0 = a_point ? b0 : a0;
    const std::int64_t sx = a_point ? dbx : dax, sz = a_point ? dbz : daz;
    const std::int64_t px = p.x - s0.x, pz = p.z - s0.z;
    if (px * sz - pz * sx != 0) return false;
    const std::int64_t dot = px * sx + pz * sz;
    return 0 <= dot && dot <= sx * sx + sz * sz;
  }
  // Parallel: distinct lines never meet; on one line, compare projections on da.
  if (wx * daz - wz * dax != 0) return false;
  const std::int64_t len2 = dax * dax + daz * daz;
  const std::int64_t s0 = wx * dax + wz * daz;
  const std::int64_t s1 = (b1.x - a0.x) * dax + (b1.z - a0.z) * daz;
  return std::max(std::min(s0, s1), std::int64_t{0}) <= std::min(std::max(s0, s1), len2);
}

// A rational n / d with d > 0.
struct Frac {
  std::int64_t n, d;
};
bool lessEq(Frac a, Frac b) { return a.n * b.d <= b.n * a.d; }

// Liang-Barsky clipping of a + t (b - a), t in [0, 1], against the closed box, in rationals.
bool oracleSegmentRect(IPoint a, IPoint b, std::int64_t x0, std::int64_t z0, std::int64_t x1,
                       std::int64_t z1) {
  Frac lo{0, 1}, hi{1, 1};
  const std::int64_t p0[2] = {a.x, a.z}, dp[2] = {b.x - a.x, b.z - a.z};
  const std::int64_t mins[2] = {x0, z0}, maxs[2] = {x1, z1};
  for (int k = 0; k < 2; ++k) {
    if (dp[k] == 0) {
      if (p0[k] < mins[k] || p0[k] > maxs[k]) return false;
      continue;
    }
    Frac t_min{mins[k] - p0[k], dp[k]}, t_max{maxs[k] - p0[k], dp[k]};
    if (dp[k] < 0) {
      t_min = Frac{-t_min.n, -t_min.d};
      t_max = Frac{-t_max.n, -t_max.d};
      std::swap(t_min, t_max);
    }
    if (lessEq(lo, t_min)) lo = t_min;
    if (lessEq(t_max, hi)) hi = t_max;
  }
  return lessEq(lo, hi);
}

// Winding number by summing the signed angles subtended by the edges (independent of the
// Sunday crossing rule used by the library). Valid away from the boundary.
int angleWinding(const Point2& p, const std::vector<Point2>& poly) {
  double total = 0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Point2 u = poly[i] - p;
    const Point2 v = poly[(i + 1) % poly.size()] - p;
    total += std::atan2(u.x() * v.y() - u.y() * v.x(), u.dot(v));
  }
  return static_cast<int>(std::lround(total / (2 * kPi)));
}

double pointSegmentDistance(const Point2& p, const Point2& a, const Point2& b) {
  const Point2 d = b - a;
  const double len2 = d.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
  return (a + t * d - p).norm();
}

double boundaryDistance(const Point2& p, const std::vector<Point2>& poly) {
  double best = INFINITY;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    best = std::min(best, pointSegmentDistance(p, poly[i], poly[(i + 1) % poly.size()]));
  }
  return best;
}

// Star-shaped simple polygon around c, counter-clockwise, angular gaps < pi.
std::vector<Point2> randomStarPolygon(std::mt19937_64& rng, const Point2& c, double r_min,
                                      double r_max) {
  std::uniform_int_distribution<int> count(3, 12);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int n = count(rng);
  std::vector<Point2> poly;
  const double sector = 2 * kPi / n;
  for (int i = 0; i < n; ++i) {
    const double angle = sector * (i + 0.8 * unit(rng));
    const double radius = r_min + (r_max - r_min) * unit(rng);
    poly.emplace_back(c.x() + radius * std::cos(angle), c.y() + radius * std::sin(angle));
  }
  return poly;
}

Rect2 randomRect(std::mt19937_64& rng, double range, double max_size) {
  std::uniform_real_distribution<double> u(-range, range), s(0.01, max_size);
  const double x = u(rng), z = u(rng);
  return Rect2{x, z, x + s(rng), z + s(rng)};
}

// ---------------------------------------------------------------------------------------------
TEST(SignedArea2, ClosedFormValues) {
  const Point2 o(0, 0), ex(1, 0), ez(0, 1);
  EXPECT_EQ(signedArea2(o, ex, ez), 1.0);
  EXPECT_EQ(signedArea2(o, ez, ex), -1.0);
  EXPECT_EQ(signedArea2(ex, ez, o), 1.0);  // cyclic
  EXPECT_EQ(signedArea2(o, ex, Point2(7, 0)), 0.0);
  // Triangle (1,2), (4,2), (1,6): legs 3 and 4, area 6, counter-clockwise.
  EXPECT_EQ(signedArea2(Point2(1, 2), Point2(4, 2), Point2(1, 6)), 12.0);
  EXPECT_EQ(signedArea2(Point2(1, 2), Point2(1, 6), Point2(4, 2)), -12.0);
  // Scaling by 2 (exact) multiplies the doubled area by 4.
  EXPECT_EQ(signedArea2(Point2(2, 4), Point2(8, 4), Point2(2, 12)), 48.0);
  EXPECT_EQ(orientation(o, ex, ez, kExact), 1);
  EXPECT_EQ(orientation(o, ez, ex, kExact), -1);
  EXPECT_EQ(orientation(o, ex, Point2(-3, 0), kExact), 0);
  EXPECT_EQ(orientation(o, ex, ez, kDouble), 1);
}

TEST(Orientation, ExactMatchesIndependentIntegerOracleIncludingNearDegenerate) {
  std::mt19937_64 rng(20050802);
  std::uniform_real_distribution<double> t(-2.0, 3.0);
  std::uniform_int_distribution<int> nudge(-3, 3);
  int checked = 0, degenerate = 0, near_degenerate = 0, double_wrong = 0;
  for (int i = 0; i < 20000; ++i) {
    const Point2 a = randomRepresentablePoint(rng, 30.0);
    const Point2 b = randomRepresentablePoint(rng, 30.0);
    Point2 c = randomRepresentablePoint(rng, 30.0);
    if (i % 2 == 1) {
      // Near collinear: a rounded point of line ab, moved by a few ulps.
      c = a + t(rng) * (b - a);
      for (int k = 0; k < 2; ++k) {
        const int steps = nudge(rng);
        for (int s = 0; s < std::abs(steps); ++s) {
          c[k] = std::nextafter(c[k], steps > 0 ? INFINITY : -INFINITY);
        }
      }
      if (!representable(c)) continue;
      ++near_degenerate;
    }
    const int expected = oracleOrientation(a, b, c);
    ASSERT_EQ(orientation(a, b, c, kExact), expected)
        << "a " << a.transpose() << " b " << b.transpose() << " c " << c.transpose();
    // Exact antisymmetry and cyclic invariance.
    ASSERT_EQ(orientation(b, a, c, kExact), -expected);
    ASSERT_EQ(orientation(b, c, a, kExact), expected);
    degenerate += expected == 0;
    double_wrong += orientation(a, b, c, kDouble) != expected;
    ++checked;
  }
  EXPECT_GT(checked, 15000);
  EXPECT_GT(near_degenerate, 5000);
  RecordProperty("checked", checked);
  RecordProperty("exactly_collinear", degenerate);
  RecordProperty("double_wrong_near_degenerate", double_wrong);
  std::printf(
      "orientation oracle: %d triples (%d near-degenerate, %d exactly collinear); double "
      "predicate wrong on %d\n",
      checked, near_degenerate, degenerate, double_wrong);
}

TEST(Orientation, DoubleAgreesWithExactOnRandomNonDegenerateTriples) {
  std::mt19937_64 rng(17);
  int agreed = 0;
  for (int i = 0; i < 20000; ++i) {
    const Point2 a = randomRepresentablePoint(rng, 30.0);
    const Point2 b = randomRepresentablePoint(rng, 30.0);
    const Point2 c = randomRepresentablePoint(rng, 30.0);
    // Non-degenerate: the double determinant is far above its rounding error (< 1e-12 here).
    if (std::fabs(signedArea2(a, b, c)) < 1e-6) continue;
    const int expected = oracleOrientation(a, b, c);
    ASSERT_NE(expected, 0);
    ASSERT_EQ(orientation(a, b, c, kDouble), expected);
    ASSERT_EQ(orientation(a, b, c, kExact), expected);
    ++agreed;
  }
  EXPECT_GT(agreed, 19000);
}

// Kettner, Mehlhorn, Pion, Schirra, Yap, "Classroom examples of robustness problems in geometric
// computations": p = (0.5 + k u, 0.5 + j u), u = 2^-53, q = (12, 12), r = (24, 24). Exactly,
// orient(p, q, r) = 12 (p_z - p_x), so its sign is sign(j - k).
TEST(Orientation, KettnerNearCollinearGridDoubleWrongExactRight) {
  const double u = std::ldexp(1.0, -53);
  const Point2 q(12, 12), r(24, 24);
  int wrong = 0, wrong_zero = 0, wrong_flipped = 0;
  for (int k = 0; k < 256; ++k) {
    for (int j = 0; j < 256; ++j) {
      const Point2 p(0.5 + k * u, 0.5 + j * u);
      const int truth = sgn(j - k);
      ASSERT_EQ(orientation(p, q, r, kExact), truth) << "k " << k << " j " << j;
      ASSERT_EQ(oracleOrientation(p, q, r), truth);  // the closed form, cross-checked
      const int d = orientation(p, q, r, kDouble);
      wrong += d != truth;
      wrong_zero += truth != 0 && d == 0;
      wrong_flipped += truth != 0 && d == -truth;
    }
  }
  // The double predicate is wrong on this grid: points off the line reported collinear, and
  // points reported on the wrong side.
  EXPECT_GT(wrong_zero, 0);
  EXPECT_GT(wrong_flipped, 0);
  std::printf(
      "Kettner grid 256x256: double orientation wrong on %d (off-line reported "
      "collinear: %d, opposite sign: %d); exact wrong on 0\n",
      wrong, wrong_zero, wrong_flipped);
}

// Points exactly on the line z = 3x: p = (0.5 + k v, 1.5 + (3k + j) v), v = 2^-52 (3 p_x is
// exact there), q = (12, 36), r = (24, 72). Exactly, orient(p, q, r) = 12 (p_z - 3 p_x) = 12 j v:
// j = 0 is exactly collinear, yet the double determinant is not 0 for many k.
TEST(Orientation, ExactlyCollinearPointsReportedOffTheLineByDouble) {
  const double v = std::ldexp(1.0, -52);
  const Point2 q(12, 36), r(24, 72);
  int on_line_reported_off = 0, wrong = 0;
  for (int k = 0; k < 1024; ++k) {
    for (int j = -4; j <= 4; ++j) {
      const Point2 p(0.5 + k * v, 1.5 + (3 * k + j) * v);
      ASSERT_EQ(p.y() - 1.5, (3 * k + j) * v);  // p is the intended point, exactly
      const int truth = sgn(j);
      ASSERT_EQ(orientation(p, q, r, kExact), truth) << "k " << k << " j " << j;
      ASSERT_EQ(oracleOrientation(p, q, r), truth);
      const int d = orientation(p, q, r, kDouble);
      wrong += d != truth;
      on_line_reported_off += truth == 0 && d != 0;
    }
  }
  EXPECT_GT(on_line_reported_off, 0);
  std::printf(
      "line z = 3x, 1024 x 9 points: double wrong on %d, exactly collinear reported off "
      "the line on %d of 1024; exact wrong on 0\n",
      wrong, on_line_reported_off);
}

// Segment a = [p, r] with p on or near the line through q and r, segment b = [q, q + (0, 100)]
// rising from q, which lies between p and r. a passes through q (touching) when p is on the
// line, above q (crossing b) when p is above the line and below q (missing b) when below it.
TEST(SegmentsIntersect, KettnerTouchingCasesDoubleWrongExactRight) {
  {
    // Line y = x (the Kettner grid): truth j >= k.
    const double u = std::ldexp(1.0, -53);
    const Point2 q(12, 12), r(24, 24), top(12, 112);
    int false_hit = 0, missed_hit = 0;
    for (int k = 0; k < 256; ++k) {
      for (int j = 0; j < 256; ++j) {
        const Point2 p(0.5 + k * u, 0.5 + j * u);
        const bool truth = j >= k;
        ASSERT_EQ(segmentsIntersect(p, r, q, top, kExact), truth) << "k " << k << " j " << j;
        ASSERT_EQ(segmentsIntersect(q, top, p, r, kExact), truth);
        const bool d = segmentsIntersect(p, r, q, top, kDouble);
        false_hit += d && !truth;
        missed_hit += !d && truth;
      }
    }
    EXPECT_GT(false_hit + missed_hit, 0);
    std::printf(
        "touching segments near y = x, 65536 cases: double reports %d false "
        "intersections and misses %d; exact wrong on 0\n",
        false_hit, missed_hit);
  }
  {
    // Line z = 3x: truth j >= 0; j = 0 is an exact touch at q.
    const double v = std::ldexp(1.0, -52);
    const Point2 q(12, 36), r(24, 72), top(12, 136);
    int missed_touch = 0, wrong = 0;
    for (int k = 0; k < 1024; ++k) {
      for (int j = -4; j <= 4; ++j) {
        const Point2 p(0.5 + k * v, 1.5 + (3 * k + j) * v);
        const bool truth = j >= 0;
        ASSERT_EQ(segmentsIntersect(p, r, q, top, kExact), truth) << "k " << k << " j " << j;
        ASSERT_EQ(segmentsIntersect(top, q, r, p, kExact), truth);
        const bool d = segmentsIntersect(p, r, q, top, kDouble);
        wrong += d != truth;
        missed_touch += j == 0 && !d;
      }
    }
    EXPECT_GT(missed_touch, 0);
    std::printf(
        "touching segments on z = 3x, 9216 cases: double wrong on %d, exact touch "
        "missed on %d of 1024; exact wrong on 0\n",
        wrong, missed_touch);
  }
}

TEST(SegmentsIntersect, RandomNonDegenerateAgreeWithParametricFormulation) {
  std::mt19937_64 rng(4242);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int hits = 0, misses = 0;
  for (int i = 0; i < 20000; ++i) {
    const Point2 a0(u(rng), u(rng)), a1(u(rng), u(rng)), b0(u(rng), u(rng)), b1(u(rng), u(rng));
    const Point2 da = a1 - a0, db = b1 - b0, w = b0 - a0;
    const double denom = da.x() * db.y() - da.y() * db.x();
    if (std::fabs(denom) < 1e-3) continue;
    const double t = (w.x() * db.y() - w.y() * db.x()) / denom;
    const double s = (w.x() * da.y() - w.y() * da.x()) / denom;
    const double m = 1e-9;
    bool expected = false;
    if (t > m && t < 1 - m && s > m && s < 1 - m) {
      expected = true;
    } else if (!(t < -m || t > 1 + m || s < -m || s > 1 + m)) {
      continue;  // within the margin of touching: not a non-degenerate case
    }
    ASSERT_EQ(segmentsIntersect(a0, a1, b0, b1, kExact), expected) << i;
    ASSERT_EQ(segmentsIntersect(a0, a1, b0, b1, kDouble), expected) << i;
    (expected ? hits : misses)++;
  }
  EXPECT_GT(hits, 2000);
  EXPECT_GT(misses, 5000);
}

TEST(SegmentsIntersect, ExactMatchesIntegerParametricOracleOnDegenerateGrid) {
  // Coordinates on a 5 x 5 grid of step 0.375 (exactly representable): many collinear,
  // overlapping, touching and zero-length segments.
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int> g(0, 4);
  const double step = 0.375;
  int hits = 0, collinear = 0;
  for (int i = 0; i < 20000; ++i) {
    const IPoint ia0{g(rng), g(rng)}, ia1{g(rng), g(rng)}, ib0{g(rng), g(rng)}, ib1{g(rng), g(rng)};
    auto P = [&](IPoint p) { return Point2(step * double(p.x), step * double(p.z)); };
    const bool expected = oracleSegments(ia0, ia1, ib0, ib1);
    ASSERT_EQ(segmentsIntersect(P(ia0), P(ia1), P(ib0), P(ib1), kExact), expected)
        << "a (" << ia0.x << "," << ia0.z << ")-(" << ia1.x << "," << ia1.z << ") b (" << ib0.x
        << "," << ib0.z << ")-(" << ib1.x << "," << ib1.z << ")";
    hits += expected;
    collinear += cross(ia0, ia1, ib0) == 0 && cross(ia0, ia1, ib1) == 0;
  }
  EXPECT_GT(hits, 3000);
  EXPECT_GT(collinear, 500);
}

TEST(SegmentIntersectsRect, ExactMatchesRationalLiangBarskyOnDegenerateGrid) {
  std::mt19937_64 rng(8);
  std::uniform_int_distribution<int> g(0, 6);
  const double step = 0.125;
  int hits = 0;
  for (int i = 0; i < 20000; ++i) {
    const IPoint a{g(rng), g(rng)}, b{g(rng), g(rng)};
    std::int64_t x0 = g(rng), x1 = g(rng), z0 = g(rng), z1 = g(rng);
    if (x0 > x1) std::swap(x0, x1);
    if (z0 > z1) std::swap(z0, z1);  // zero-width rectangles (segments, points) included
    const Rect2 rect{step * double(x0), step * double(z0), step * double(x1), step * double(z1)};
    const Point2 pa(step * double(a.x), step * double(a.z)),
        pb(step * double(b.x), step * double(b.z));
    const bool expected = oracleSegmentRect(a, b, x0, z0, x1, z1);
    ASSERT_EQ(segmentIntersectsRect(pa, pb, rect, kExact), expected)
        << pa.transpose() << " - " << pb.transpose() << " rect " << rect.x_min << " " << rect.z_min
        << " " << rect.x_max << " " << rect.z_max;
    ASSERT_EQ(segmentIntersectsRect(pb, pa, rect, kExact), expected);
    hits += expected;
  }
  EXPECT_GT(hits, 4000);
  EXPECT_LT(hits, 16000);
}

TEST(SegmentIntersectsRect, RandomNonDegenerateAgreeWithLiangBarsky) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int hits = 0, misses = 0;
  for (int i = 0; i < 20000; ++i) {
    const Point2 a(u(rng), u(rng)), b(u(rng), u(rng));
    const Rect2 rect = randomRect(rng, 0.8, 0.6);
    double lo = 0, hi = 1;
    bool ambiguous = false, outside = false;
    const double p0[2] = {a.x(), a.y()}, dp[2] = {b.x() - a.x(), b.y() - a.y()};
    const double mins[2] = {rect.x_min, rect.z_min}, maxs[2] = {rect.x_max, rect.z_max};
    for (int k = 0; k < 2; ++k) {
      if (std::fabs(dp[k]) < 1e-6) {
        ambiguous = true;
        continue;
      }
      double t0 = (mins[k] - p0[k]) / dp[k], t1 = (maxs[k] - p0[k]) / dp[k];
      if (t0 > t1) std::swap(t0, t1);
      lo = std::max(lo, t0);
      hi = std::min(hi, t1);
    }
    if (ambiguous) continue;
    if (hi - lo > 1e-9) {
      // expected inside
    } else if (lo - hi > 1e-9) {
      outside = true;
    } else {
      continue;
    }
    ASSERT_EQ(segmentIntersectsRect(a, b, rect, kExact), !outside) << i;
    ASSERT_EQ(segmentIntersectsRect(a, b, rect, kDouble), !outside) << i;
    (outside ? misses : hits)++;
  }
  EXPECT_GT(hits, 2000);
  EXPECT_GT(misses, 2000);
}

TEST(PointInPolygon, RandomStarPolygonsAgreeWithAngleSumWindingEitherWinding) {
  std::mt19937_64 rng(10);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  int inside = 0, outside = 0;
  for (int i = 0; i < 3000; ++i) {
    std::vector<Point2> poly = randomStarPolygon(rng, Point2(u(rng), u(rng)) * 0.3, 0.2, 1.0);
    std::vector<Point2> reversed(poly.rbegin(), poly.rend());
    for (int s = 0; s < 4; ++s) {
      const Point2 p(0.8 * u(rng), 0.8 * u(rng));
      if (boundaryDistance(p, poly) < 1e-9) continue;
      const bool expected = angleWinding(p, poly) != 0;
      ASSERT_EQ(std::abs(angleWinding(p, poly)), expected ? 1 : 0);
      ASSERT_EQ(pointInPolygon(p, poly, kExact), expected);
      ASSERT_EQ(pointInPolygon(p, reversed, kExact), expected);
      ASSERT_EQ(pointInPolygon(p, poly, kDouble), expected);
      (expected ? inside : outside)++;
    }
  }
  EXPECT_GT(inside, 1500);
  EXPECT_GT(outside, 2000);
}

TEST(PolygonIntersectsRect, RandomNonDegenerateAgreeWithIndependentFormulation) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int hits = 0, misses = 0;
  const double m = 1e-9;
  for (int i = 0; i < 8000; ++i) {
    const std::vector<Point2> poly = randomStarPolygon(rng, Point2(u(rng), u(rng)), 0.1, 0.6);
    const Rect2 rect = randomRect(rng, 1.0, 0.8);
    // Robustly meeting: a polygon vertex inside the rectangle by a margin, a rectangle corner
    // inside the polygon by a margin, or an edge with a chord of positive parameter length
    // (Liang-Barsky). Robustly apart: every edge's clip interval empty by a margin and the
    // corner outside by a margin. Otherwise the case is near-degenerate and skipped.
    bool meets = false, apart = true;
    for (const Point2& v : poly) {
      if (v.x() > rect.x_min + m && v.x() < rect.x_max - m && v.y() > rect.z_min + m &&
          v.y() < rect.z_max - m)
        meets = true;
    }
    const Point2 corner(rect.x_min, rect.z_min);
    const double corner_distance = boundaryDistance(corner, poly);
    if (corner_distance <= m || angleWinding(corner, poly) != 0) apart = false;
    if (corner_distance > m && angleWinding(corner, poly) != 0) meets = true;
    for (std::size_t e = 0; e < poly.size(); ++e) {
      const Point2 a = poly[e], b = poly[(e + 1) % poly.size()];
      const double p0[2] = {a.x(), a.y()}, dp[2] = {b.x() - a.x(), b.y() - a.y()};
      const double mins[2] = {rect.x_min, rect.z_min}, maxs[2] = {rect.x_max, rect.z_max};
      double lo = 0, hi = 1;
      bool parallel_out = false;
      for (int k = 0; k < 2; ++k) {
        if (dp[k] == 0) {
          if (p0[k] < mins[k] - m || p0[k] > maxs[k] + m) parallel_out = true;
          continue;
        }
        double t0 = (mins[k] - p0[k]) / dp[k], t1 = (maxs[k] - p0[k]) / dp[k];
        if (t0 > t1) std::swap(t0, t1);
        lo = std::max(lo, t0);
        hi = std::min(hi, t1);
      }
      if (parallel_out) continue;
      if (hi - lo > m) meets = true;
      if (!(lo - hi > m)) apart = false;
    }
    if (meets == apart) continue;  // near-degenerate (or inconsistent margins): skipped
    ASSERT_EQ(polygonIntersectsRect(poly, rect, kExact), meets) << i;
    ASSERT_EQ(polygonIntersectsRect(poly, rect, kDouble), meets) << i;
    std::vector<Point2> reversed(poly.rbegin(), poly.rend());
    ASSERT_EQ(polygonIntersectsRect(reversed, rect, kExact), meets) << i;
    (meets ? hits : misses)++;
  }
  EXPECT_GT(hits, 1500);
  EXPECT_GT(misses, 1500);
}

// ---------------------------------------------------------------------------------------------
// Touching configurations, with coordinates that are not small integers.
TEST(Touching, EndpointOnSegmentAndCollinearOverlapIntersectInExactArithmetic) {
  // Line z = x: (0.3, 0.3) lies exactly on [(0.1, 0.1), (0.7, 0.7)].
  const Point2 a0(0.1, 0.1), a1(0.7, 0.7);
  EXPECT_TRUE(segmentsIntersect(a0, a1, Point2(0.3, 0.3), Point2(0.3, 5.0), kExact));     // T
  EXPECT_TRUE(segmentsIntersect(a0, a1, Point2(0.7, 0.7), Point2(0.9, -3.0), kExact));    // end-end
  EXPECT_TRUE(segmentsIntersect(a0, a1, Point2(0.5, 0.5), Point2(1.1, 1.1), kExact));     // overlap
  EXPECT_TRUE(segmentsIntersect(a0, a1, Point2(0.7, 0.7), Point2(1.1, 1.1), kExact));     // end
  EXPECT_TRUE(segmentsIntersect(a0, a1, Point2(0.2, 0.2), Point2(0.4, 0.4), kExact));     // inside
  EXPECT_FALSE(segmentsIntersect(a0, a1, Point2(0.75, 0.75), Point2(1.1, 1.1), kExact));  // gap
  EXPECT_FALSE(segmentsIntersect(a0, a1, Point2(0.3, 0.31), Point2(0.3, 5.0), kExact));
  // Zero-length segments: a point on the segment, a point off it, two equal points.
  EXPECT_TRUE(segmentsIntersect(a0, a1, Point2(0.3, 0.3), Point2(0.3, 0.3), kExact));
  EXPECT_TRUE(segmentsIntersect(Point2(0.3, 0.3), Point2(0.3, 0.3), a0, a1, kExact));
  EXPECT_FALSE(segmentsIntersect(a0, a1, Point2(0.8, 0.8), Point2(0.8, 0.8), kExact));
  EXPECT_TRUE(segmentsIntersect(Point2(0.3, 0.2), Point2(0.3, 0.2), Point2(0.3, 0.2),
                                Point2(0.3, 0.2), kExact));
  // Vertical collinear overlap and a touching cross at an interior point.
  EXPECT_TRUE(segmentsIntersect(Point2(0.1, 0.0), Point2(0.1, 1.0), Point2(0.1, 1.0),
                                Point2(0.1, 2.0), kExact));
  EXPECT_FALSE(segmentsIntersect(Point2(0.1, 0.0), Point2(0.1, 1.0), Point2(0.1, 1.0000001),
                                 Point2(0.1, 2.0), kExact));
}

TEST(Touching, SegmentAlongOrAtCornerOfRectangleIntersects) {
  const Rect2 r{0.1, 0.2, 0.7, 0.9};
  EXPECT_TRUE(segmentIntersectsRect(Point2(-1, 0.2), Point2(2, 0.2), r, kExact));     // bottom
  EXPECT_TRUE(segmentIntersectsRect(Point2(0.7, 1.5), Point2(0.7, 0.9), r, kExact));  // to corner
  EXPECT_TRUE(segmentIntersectsRect(Point2(0.7, 1.5), Point2(0.7, -3), r, kExact));   // right edge
  EXPECT_TRUE(segmentIntersectsRect(Point2(0.3, 1.1), Point2(0.5, 0.9), r, kExact));  // top point
  // A segment ending on the corner, and one through the corner only, both ends outside: the
  // line z = x + 0.75 touches the rectangle {0.125, 0.25, 0.75, 0.875} at its corner
  // (0.125, 0.875) (dyadic numbers: exactly collinear).
  EXPECT_TRUE(segmentIntersectsRect(Point2(-0.25, 1.25), Point2(0.1, 0.9), r, kExact));
  const Rect2 rd{0.125, 0.25, 0.75, 0.875};
  EXPECT_TRUE(segmentIntersectsRect(Point2(-0.375, 0.375), Point2(0.625, 1.375), rd, kExact));
  EXPECT_FALSE(segmentIntersectsRect(Point2(-0.375, 0.375 + std::ldexp(1.0, -50)),
                                     Point2(0.625, 1.375 + std::ldexp(1.0, -50)), rd, kExact));
  EXPECT_FALSE(segmentIntersectsRect(Point2(-1, 0.19), Point2(2, 0.19), r, kExact));
  EXPECT_FALSE(segmentIntersectsRect(Point2(0.71, 1.5), Point2(0.71, -3), r, kExact));
  // Segment entirely inside and a zero-length segment on the boundary.
  EXPECT_TRUE(segmentIntersectsRect(Point2(0.2, 0.3), Point2(0.3, 0.4), r, kExact));
  EXPECT_TRUE(segmentIntersectsRect(Point2(0.1, 0.5), Point2(0.1, 0.5), r, kExact));
  // A rectangle of zero width (a segment) crossed exactly.
  EXPECT_TRUE(segmentIntersectsRect(Point2(0, 0), Point2(1, 1), Rect2{0.5, 0, 0.5, 1}, kExact));
}

TEST(Touching, PolygonVertexOnCornerAndEdgeAlongEdgeIntersect) {
  const Rect2 r{0.1, 0.2, 0.7, 0.9};
  // Triangle whose only common point with the rectangle is the corner (0.7, 0.9).
  const std::vector<Point2> tri{{0.7, 0.9}, {1.5, 1.0}, {1.0, 2.0}};
  EXPECT_TRUE(polygonIntersectsRect(tri, r, kExact));
  const std::vector<Point2> tri_cw(tri.rbegin(), tri.rend());
  EXPECT_TRUE(polygonIntersectsRect(tri_cw, r, kExact));
  // Moved off the corner by one ulp in x: disjoint.
  std::vector<Point2> off = tri;
  off[0].x() = std::nextafter(0.7, 1.0);
  EXPECT_FALSE(polygonIntersectsRect(off, r, kExact));
  // Square sharing the rectangle's right edge segment [0.3, 0.5] in z.
  const std::vector<Point2> square{{0.7, 0.3}, {1.0, 0.3}, {1.0, 0.5}, {0.7, 0.5}};
  EXPECT_TRUE(polygonIntersectsRect(square, r, kExact));
  // Points on the boundary of a polygon are inside (closed region), either winding.
  const std::vector<Point2> quad{{0.1, 0.1}, {0.9, 0.1}, {0.9, 0.7}, {0.1, 0.7}};
  const std::vector<Point2> quad_cw(quad.rbegin(), quad.rend());
  for (const auto& poly : {quad, quad_cw}) {
    EXPECT_TRUE(pointInPolygon(Point2(0.5, 0.1), poly, kExact));
    EXPECT_TRUE(pointInPolygon(Point2(0.9, 0.7), poly, kExact));
    EXPECT_TRUE(pointInPolygon(Point2(0.1, 0.4), poly, kExact));
    EXPECT_TRUE(pointInPolygon(Point2(0.5, 0.5), poly, kExact));
    EXPECT_FALSE(pointInPolygon(Point2(0.5, std::nextafter(0.1, 0.0)), poly, kExact));
    EXPECT_FALSE(pointInPolygon(Point2(1.5, 0.7), poly, kExact));   // on the extension of an edge
    EXPECT_FALSE(pointInPolygon(Point2(-0.5, 0.7), poly, kExact));  // ray through a vertex
  }
}

TEST(Containment, InsideOutsideDisjointAndConcaveNotch) {
  const Rect2 r{0.1, 0.2, 0.7, 0.9};
  const std::vector<Point2> small{{0.3, 0.4}, {0.5, 0.4}, {0.4, 0.6}};  // inside the rect
  const std::vector<Point2> big{{-1, -1}, {2, -1}, {2, 2}, {-1, 2}};    // contains the rect
  const std::vector<Point2> far{{3, 3}, {4, 3}, {3.5, 4}};              // disjoint
  // U shape around the rectangle: its bounding box contains the rectangle, the region does not.
  const std::vector<Point2> u_shape{{-1, -1}, {2, -1}, {2, 2}, {1, 2},
                                    {1, 0},   {0, 0},  {0, 2}, {-1, 2}};
  const std::vector<Point2> notch_hit{
      {-1, -1}, {2, -1}, {2, 2}, {0.7, 2},
      {0.7, 0}, {0, 0},  {0, 2}, {-1, 2}};  // inner wall on the rect's right edge
  for (Arithmetic ar : {kExact, kDouble}) {
    for (bool reverse : {false, true}) {
      auto w = [&](std::vector<Point2> p) {
        if (reverse) std::reverse(p.begin(), p.end());
        return p;
      };
      EXPECT_TRUE(polygonIntersectsRect(w(small), r, ar));
      EXPECT_TRUE(polygonIntersectsRect(w(big), r, ar));
      EXPECT_FALSE(polygonIntersectsRect(w(far), r, ar));
      EXPECT_FALSE(polygonIntersectsRect(w(u_shape), r, ar));
      EXPECT_TRUE(polygonIntersectsRect(w(notch_hit), r, ar));
    }
  }
  // One vertex is a point, two a segment.
  EXPECT_TRUE(polygonIntersectsRect({Point2(0.1, 0.9)}, r));
  EXPECT_FALSE(polygonIntersectsRect({Point2(0.0, 0.9)}, r));
  EXPECT_TRUE(polygonIntersectsRect({Point2(-1, 0.5), Point2(2, 0.5)}, r));
  EXPECT_FALSE(polygonIntersectsRect({Point2(-1, 0.1), Point2(2, 0.1)}, r));
  EXPECT_TRUE(pointInPolygon(Point2(0.2, 0.3), {Point2(0.2, 0.3)}));
  EXPECT_TRUE(pointInPolygon(Point2(0.5, 0.5), {Point2(0.25, 0.25), Point2(0.75, 0.75)}));
  EXPECT_FALSE(pointInPolygon(Point2(0.5, 0.6), {Point2(0.25, 0.25), Point2(0.75, 0.75)}));
}

// ---------------------------------------------------------------------------------------------
// Metamorphic: exact translation, swapping and reversing segments, reversing windings.
TEST(Metamorphic, ExactTranslationSwapAndReversalPreserveAnswers) {
  std::mt19937_64 rng(12);
  std::uniform_int_distribution<int> g(0, 5);
  std::uniform_int_distribution<int> off(-65536, 65536);
  const double step = 0.125;  // coarse grid: many degenerate configurations
  auto P = [&]() { return Point2(step * g(rng), step * g(rng)); };
  int hits = 0;
  for (int i = 0; i < 20000; ++i) {
    // Offsets are multiples of 2^-10 below 64: every translated coordinate is exact.
    const Point2 t(std::ldexp(double(off(rng)), -10), std::ldexp(double(off(rng)), -10));
    const Point2 a0 = P(), a1 = P(), b0 = P(), b1 = P(), c = P();
    Rect2 r{step * g(rng), step * g(rng), 0, 0};
    r.x_max = r.x_min + step * g(rng);
    r.z_max = r.z_min + step * g(rng);
    const Rect2 rt{r.x_min + t.x(), r.z_min + t.y(), r.x_max + t.x(), r.z_max + t.y()};
    const bool s = segmentsIntersect(a0, a1, b0, b1, kExact);
    hits += s;
    ASSERT_EQ(segmentsIntersect(a0 + t, a1 + t, b0 + t, b1 + t, kExact), s);
    ASSERT_EQ(segmentsIntersect(b0, b1, a0, a1, kExact), s);
    ASSERT_EQ(segmentsIntersect(a1, a0, b1, b0, kExact), s);
    ASSERT_EQ(segmentsIntersect(b0, b1, a0, a1, kDouble),
              segmentsIntersect(a0, a1, b0, b1, kDouble));  // swap symmetric in double too
    const bool sr = segmentIntersectsRect(a0, a1, r, kExact);
    ASSERT_EQ(segmentIntersectsRect(a0 + t, a1 + t, rt, kExact), sr);
    ASSERT_EQ(segmentIntersectsRect(a1, a0, r, kExact), sr);
    const std::vector<Point2> tri{a0, b0, c};
    const std::vector<Point2> tri_t{a0 + t, b0 + t, c + t};
    const std::vector<Point2> tri_rev{c, b0, a0};
    const bool pr = polygonIntersectsRect(tri, r, kExact);
    ASSERT_EQ(polygonIntersectsRect(tri_t, rt, kExact), pr);
    ASSERT_EQ(polygonIntersectsRect(tri_rev, r, kExact), pr);
    const bool pip = pointInPolygon(a1, tri, kExact);
    ASSERT_EQ(pointInPolygon(a1 + t, tri_t, kExact), pip);
    ASSERT_EQ(pointInPolygon(a1, tri_rev, kExact), pip);
  }
  EXPECT_GT(hits, 3000);
}

TEST(Metamorphic, KettnerGridTranslatedByExactOffsetKeepsExactAnswers) {
  // Translating by (0.5, 0.5) keeps every coordinate exact when k and j are even:
  // 1 + k 2^-53 is a multiple of the ulp 2^-52 of [1, 2).
  const double u = std::ldexp(1.0, -53);
  const Point2 q(12, 12), r(24, 24), top(12, 100);
  const Point2 t(0.5, 0.5);
  for (int k = 0; k < 256; k += 2) {
    for (int j = 0; j < 256; j += 2) {
      const Point2 p(0.5 + k * u, 0.5 + j * u);
      const Point2 pt = p + t;
      ASSERT_EQ(pt.x() - t.x(), p.x());  // the translation is exact
      ASSERT_EQ(pt.y() - t.y(), p.y());
      ASSERT_EQ(orientation(pt, q + t, r + t, kExact), orientation(p, q, r, kExact));
      ASSERT_EQ(segmentsIntersect(pt, r + t, q + t, top + t, kExact),
                segmentsIntersect(p, r, q, top, kExact));
    }
  }
}

// ---------------------------------------------------------------------------------------------
TEST(Validation, BadInputThrowsNamingFunctionAndValue) {
  const double nan = std::nan("");
  const Point2 ok(0, 0), bad(nan, 1);
  auto expectThrow = [](auto&& f, const std::string& function, const std::string& value) {
    try {
      f();
      ADD_FAILURE() << function << " did not throw";
    } catch (const std::invalid_argument& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.rfind(function + "()", 0), 0u) << msg;
      EXPECT_NE(msg.find(value), std::string::npos) << msg;
    }
  };
  expectThrow([&] { orientation(ok, bad, ok); }, "orientation", "nan");
  expectThrow([&] { orientation(ok, ok, Point2(INFINITY, 0), kDouble); }, "orientation", "inf");
  expectThrow([&] { segmentsIntersect(ok, ok, bad, ok); }, "segmentsIntersect", "nan");
  expectThrow(
      [&] {
        segmentIntersectsRect(ok, bad, Rect2{0, 0, 1, 1});
      },
      "segmentIntersectsRect", "nan");
  expectThrow(
      [&] {
        segmentIntersectsRect(ok, ok, Rect2{1, 0, 0.5, 1});
      },
      "segmentIntersectsRect", "0.5");
  expectThrow(
      [&] {
        polygonIntersectsRect({}, Rect2{0, 0, 1, 1});
      },
      "polygonIntersectsRect", "0 vertices");
  expectThrow(
      [&] {
        polygonIntersectsRect({ok, bad, ok}, Rect2{0, 0, 1, 1});
      },
      "polygonIntersectsRect", "vertex 1");
  expectThrow(
      [&] {
        polygonIntersectsRect({ok}, Rect2{0, 2.5, 1, 1});
      },
      "polygonIntersectsRect", "2.5");
  expectThrow(
      [&] {
        polygonIntersectsRect({ok}, Rect2{0, 0, nan, 1});
      },
      "polygonIntersectsRect", "nan");
  expectThrow([&] { pointInPolygon(ok, {}); }, "pointInPolygon", "0 vertices");
  expectThrow([&] { pointInPolygon(bad, {ok, ok, ok}); }, "pointInPolygon", "nan");
  // A zero-size rectangle is valid (a point).
  EXPECT_TRUE(segmentIntersectsRect(Point2(0, 0), Point2(1, 1), Rect2{0.5, 0.5, 0.5, 0.5}));
}

}  // namespace
}  // namespace clearstep
