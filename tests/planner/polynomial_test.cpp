// Polynomial and PiecewisePolynomial: values, derivatives, roots and extrema against closed
// forms, against an independent implementation (companion-matrix eigenvalues) and against
// dense sampling.
#include <clearstep/planner/polynomial.h>

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

namespace clearstep {
namespace {

/** Coefficients of k * prod (t - r_i), ascending. */
std::vector<double> fromRoots(const std::vector<double>& roots, double k) {
  std::vector<double> c{k};
  for (double r : roots) {
    std::vector<double> next(c.size() + 1, 0.0);
    for (std::size_t i = 0; i < c.size(); ++i) {
      next[i + 1] += c[i];
      next[i] -= r * c[i];
    }
    c = next;
  }
  return c;
}

TEST(Polynomial, ValueAndDerivativesClosedForm) {
  // p = 1 - 2t + 3t^2 + 0.5t^4; p' = -2 + 6t + 2t^3; p'' = 6 + 6t^2; p''' = 12t; p'''' = 12.
  const Polynomial p({1, -2, 3, 0, 0.5});
  EXPECT_EQ(p.degree(), 4);
  for (double t : {-2.0, -0.3, 0.0, 0.7, 3.0}) {
    EXPECT_NEAR(p.value(t), 1 - 2 * t + 3 * t * t + 0.5 * t * t * t * t, 1e-12);
    EXPECT_NEAR(p.derivativeValue(t, 1), -2 + 6 * t + 2 * t * t * t, 1e-12);
    EXPECT_NEAR(p.derivativeValue(t, 2), 6 + 6 * t * t, 1e-12);
    EXPECT_NEAR(p.derivativeValue(t, 3), 12 * t, 1e-12);
    EXPECT_NEAR(p.derivativeValue(t, 4), 12, 1e-12);
    EXPECT_EQ(p.derivativeValue(t, 5), 0.0);
    for (int k = 0; k <= 5; ++k) {
      EXPECT_NEAR(p.derivative(k).value(t), p.derivativeValue(t, k), 1e-12) << "k " << k;
    }
  }
  const Polynomial d = p.derivative();
  ASSERT_EQ(d.coefficients().size(), 4u);
  EXPECT_EQ(d.coefficients()[0], -2.0);
  EXPECT_EQ(d.coefficients()[1], 6.0);
  EXPECT_EQ(d.coefficients()[2], 0.0);
  EXPECT_EQ(d.coefficients()[3], 2.0);
  EXPECT_TRUE(p.derivative(5).isZero());
}

TEST(Polynomial, SlopeIsTheDerivativeBitForBit) {
  // Plan::state() takes joint velocities from slope() of the position pieces; it must be the
  // value of the derivative polynomial exactly (as the velocity splines gave it), and
  // derivativeValue(t, 1); closed form for one case.
  EXPECT_EQ(Polynomial({1.0, -2.0, 3.0, 0.5}).slope(2.0), -2.0 + 6.0 * 2.0 + 1.5 * 4.0);
  EXPECT_EQ(Polynomial({4.0}).slope(3.0), 0.0);
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int trial = 0; trial < 400; ++trial) {
    std::vector<double> c(static_cast<std::size_t>(1 + trial % 9));
    for (double& x : c) x = u(rng);
    const Polynomial p(c);
    const Polynomial d = p.derivative(1);
    for (double t : {u(rng), u(rng), 0.0, -1e-3}) {
      EXPECT_EQ(p.slope(t), d.value(t)) << "trial " << trial << " t " << t;
      EXPECT_EQ(p.slope(t), p.derivativeValue(t, 1)) << "trial " << trial << " t " << t;
    }
  }
}

TEST(Polynomial, CriticalPointsAreTheDerivativesRootsBitForBit) {
  // The verifier takes each piece's critical points from appendCriticalPoints(); oracle:
  // derivative().realRoots() on the same interval, value for value, appended after what the
  // vector held. Products of known factors make the roots fall inside the interval.
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int with_roots = 0, with_slope_roots = 0;
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<double> c(static_cast<std::size_t>(1 + trial % 7));
    for (double& x : c) x = u(rng);
    const Polynomial p(c);
    const double a = -1.0 + 0.1 * u(rng), b = 1.0 + 0.1 * u(rng);
    std::vector<double> out{42.0};
    p.appendCriticalPoints(a, b, out);
    std::vector<double> expected{42.0};
    if (p.degree() >= 2) {
      const std::vector<double> r = p.derivative().realRoots(a, b);
      expected.insert(expected.end(), r.begin(), r.end());
    }
    EXPECT_EQ(out, expected) << "trial " << trial;
    with_roots += out.size() > 1 ? 1 : 0;
    // The critical points of p' (the joint velocity limits' extrema): those of derivative().
    std::vector<double> slope_out{7.0}, slope_expected{7.0};
    p.appendSlopeCriticalPoints(a, b, slope_out);
    p.derivative().appendCriticalPoints(a, b, slope_expected);
    EXPECT_EQ(slope_out, slope_expected) << "trial " << trial;
    with_slope_roots += slope_out.size() > 1 ? 1 : 0;
  }
  EXPECT_GT(with_roots, 100);
  EXPECT_GT(with_slope_roots, 80);
  std::vector<double> out;
  EXPECT_THROW(Polynomial({1.0, 2.0, 3.0}).appendCriticalPoints(1.0, 0.0, out),
               std::invalid_argument);
  EXPECT_THROW(Polynomial({1.0, 2.0, 3.0, 4.0}).appendSlopeCriticalPoints(1.0, 0.0, out),
               std::invalid_argument);
}

TEST(Polynomial, TrimsTrailingZerosAndRejectsNonFinite) {
  const Polynomial p({2, 3, 0, 0});
  EXPECT_EQ(p.degree(), 1);
  EXPECT_EQ(p.coefficients().size(), 2u);
  EXPECT_TRUE(Polynomial().isZero());
  EXPECT_TRUE(Polynomial(std::vector<double>{}).isZero());
  EXPECT_TRUE(Polynomial({0, 0}).isZero());
  EXPECT_FALSE(Polynomial({0, 1e-300}).isZero());
  EXPECT_THROW(Polynomial({1, std::nan("")}), std::invalid_argument);
  EXPECT_THROW(Polynomial({std::numeric_limits<double>::infinity()}), std::invalid_argument);
  EXPECT_THROW(p.derivative(-1), std::invalid_argument);
  EXPECT_THROW(p.derivativeValue(0.0, -1), std::invalid_argument);
}

TEST(Polynomial, RootsClosedForms) {
  // Linear 2t - 1: t = 0.5.
  auto r = Polynomial({-1, 2}).realRoots(-10, 10);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_NEAR(r[0], 0.5, 1e-15);
  // t^2 + 1 and t^4 + 1 have no real roots.
  EXPECT_TRUE(Polynomial({1, 0, 1}).realRoots(-10, 10).empty());
  EXPECT_TRUE(Polynomial({1, 0, 0, 0, 1}).realRoots(-10, 10).empty());
  // Non-zero constant: none.
  EXPECT_TRUE(Polynomial({3}).realRoots(-1, 1).empty());
  // t (t - 1) on [0, 1]: both interval ends are roots.
  r = Polynomial({0, -1, 1}).realRoots(0, 1);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0], 0.0);
  EXPECT_EQ(r[1], 1.0);
  // Roots outside the interval are not reported: (t - 1)(t - 3) on [1.5, 2.5].
  EXPECT_TRUE(Polynomial({3, -4, 1}).realRoots(1.5, 2.5).empty());
  // A double root (tangency) found: (t - 0.5)^2 (t + 1) = t^3 - 0.75 t + 0.25.
  r = Polynomial({0.25, -0.75, 0, 1}).realRoots(-3, 3);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_NEAR(r[0], -1.0, 1e-14);
  EXPECT_NEAR(r[1], 0.5, 1e-8);
  // A triple root: (t - 2)^3 = t^3 - 6t^2 + 12t - 8.
  r = Polynomial({-8, 12, -6, 1}).realRoots(-5, 5);
  ASSERT_FALSE(r.empty());
  for (double x : r) EXPECT_NEAR(x, 2.0, 1e-5);
  // Quartic with four roots: (t^2 - 1)(t^2 - 4).
  r = Polynomial({4, 0, -5, 0, 1}).realRoots(-3, 3);
  ASSERT_EQ(r.size(), 4u);
  const double expected[] = {-2, -1, 1, 2};
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(r[i], expected[i], 1e-14);
  // a == b: a point interval.
  r = Polynomial({-1, 1}).realRoots(1, 1);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0], 1.0);
}

TEST(Polynomial, InexactDoubleRootsAreFound) {
  // (t - r)^2 (t + 1) with r not a binary fraction: the computed minimum near r is a rounding
  // error away from 0, of either sign; the tangency must still be reported (once, or as a pair
  // within the root's conditioning), and nothing else but -1.
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> u(-0.8, 1.9);
  for (int trial = 0; trial < 300; ++trial) {
    const double r = u(rng);
    const std::vector<double> found = Polynomial(fromRoots({r, r, -1.0}, 1.0)).realRoots(-3, 3);
    int near_r = 0, near_minus_one = 0;
    for (double x : found) {
      if (std::abs(x - r) < 1e-7) ++near_r;
      if (std::abs(x + 1) < 1e-12) ++near_minus_one;
    }
    EXPECT_GE(near_r, 1) << "trial " << trial << " r " << r;
    EXPECT_EQ(near_minus_one, 1) << "trial " << trial;
    EXPECT_EQ(near_r + near_minus_one, static_cast<int>(found.size())) << "trial " << trial;
  }
}

TEST(Polynomial, RootsRejectBadInput) {
  EXPECT_THROW(Polynomial().realRoots(0, 1), std::invalid_argument);
  EXPECT_THROW(Polynomial({1, 1}).realRoots(1, 0), std::invalid_argument);
  EXPECT_THROW(Polynomial({1, 1}).realRoots(std::nan(""), 0), std::invalid_argument);
  EXPECT_THROW(Polynomial({1, 1}).extrema(0, std::numeric_limits<double>::infinity()),
               std::invalid_argument);
}

TEST(Polynomial, RootsOfRandomProductsMatchTheirFactors) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> root(-2.0, 2.0), lead(0.2, 5.0);
  int checked = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int degree = 1 + trial % 5;  // 1..5
    std::vector<double> roots(degree);
    for (double& r : roots) r = root(rng);
    std::sort(roots.begin(), roots.end());
    bool separated = true;
    for (int i = 1; i < degree; ++i) separated = separated && roots[i] - roots[i - 1] > 0.05;
    if (!separated) continue;
    const double k = (trial % 2 ? -1 : 1) * lead(rng);
    const std::vector<double> found = Polynomial(fromRoots(roots, k)).realRoots(-3, 3);
    ASSERT_EQ(found.size(), roots.size()) << "trial " << trial;
    for (int i = 0; i < degree; ++i) EXPECT_NEAR(found[i], roots[i], 1e-9) << "trial " << trial;
    ++checked;
  }
  EXPECT_GT(checked, 150);
}

TEST(Polynomial, RootsAgreeWithCompanionMatrixEigenvalues) {
  // Independent implementation: the real eigenvalues of the companion matrix.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> coef(-1.0, 1.0);
  int compared = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const int n = 3 + trial % 2;  // cubics and quartics
    std::vector<double> c(n + 1);
    for (double& x : c) x = coef(rng);
    if (std::abs(c[n]) < 0.1) continue;
    Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(n, n);
    for (int i = 1; i < n; ++i) companion(i, i - 1) = 1.0;
    for (int i = 0; i < n; ++i) companion(i, n - 1) = -c[i] / c[n];
    const Eigen::VectorXcd eig = Eigen::EigenSolver<Eigen::MatrixXd>(companion).eigenvalues();
    std::vector<double> real;
    bool ambiguous = false;
    for (int i = 0; i < n; ++i) {
      const double im = std::abs(eig[i].imag());
      const double re = eig[i].real();
      if (im < 1e-9) {
        if (std::abs(re - 1.5) < 1e-6 || std::abs(re + 1.5) < 1e-6) ambiguous = true;
        if (std::abs(re) < 1.5) real.push_back(re);
      } else if (im < 1e-3) {
        ambiguous = true;  // nearly a double root: the two methods may legitimately differ
      }
    }
    std::sort(real.begin(), real.end());
    for (std::size_t i = 1; i < real.size(); ++i)
      ambiguous = ambiguous || real[i] - real[i - 1] < 1e-3;
    if (ambiguous) continue;
    const std::vector<double> found = Polynomial(c).realRoots(-1.5, 1.5);
    ASSERT_EQ(found.size(), real.size()) << "trial " << trial;
    for (std::size_t i = 0; i < real.size(); ++i) EXPECT_NEAR(found[i], real[i], 1e-8);
    ++compared;
  }
  EXPECT_GT(compared, 300);
}

TEST(Polynomial, ExtremaClosedForms) {
  // p = t^3 - 3t: p' = 3(t^2 - 1), critical points -1 (p = 2) and 1 (p = -2).
  const Polynomial p({0, -3, 0, 1});
  // On [-1.5, 2.5]: p(-1.5) = 1.125, p(-1) = 2, p(1) = -2, p(2.5) = 8.125.
  Extrema e = p.extrema(-1.5, 2.5);
  EXPECT_NEAR(e.min, -2.0, 1e-14);
  EXPECT_NEAR(e.t_min, 1.0, 1e-8);
  EXPECT_NEAR(e.max, 8.125, 1e-14);
  EXPECT_EQ(e.t_max, 2.5);
  // On [-3, 0]: p(-3) = -18 the min, p(-1) = 2 the max (interior).
  e = p.extrema(-3, 0);
  EXPECT_NEAR(e.min, -18.0, 1e-13);
  EXPECT_EQ(e.t_min, -3.0);
  EXPECT_NEAR(e.max, 2.0, 1e-14);
  EXPECT_NEAR(e.t_max, -1.0, 1e-8);
  // A constant: min = max, at a.
  e = Polynomial({4}).extrema(-1, 1);
  EXPECT_EQ(e.min, 4.0);
  EXPECT_EQ(e.max, 4.0);
  // Linear: at the ends.
  e = Polynomial({0, -2}).extrema(-1, 3);
  EXPECT_EQ(e.t_min, 3.0);
  EXPECT_EQ(e.t_max, -1.0);
  // A point interval.
  e = p.extrema(2, 2);
  EXPECT_EQ(e.min, 2.0);
  EXPECT_EQ(e.max, 2.0);
}

TEST(Polynomial, ExtremaBoundDenseSamples) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> coef(-2.0, 2.0);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<double> c(1 + trial % 6);
    for (double& x : c) x = coef(rng);
    const Polynomial p(c);
    const double a = -1.3, b = 1.7;
    const Extrema e = p.extrema(a, b);
    EXPECT_EQ(p.value(e.t_min), e.min);
    EXPECT_EQ(p.value(e.t_max), e.max);
    EXPECT_GE(e.t_min, a);
    EXPECT_LE(e.t_max, b);
    for (int i = 0; i <= 3000; ++i) {
      const double v = p.value(a + (b - a) * i / 3000.0);
      EXPECT_GE(v, e.min - 1e-12);
      EXPECT_LE(v, e.max + 1e-12);
    }
  }
}

PiecewisePolynomial tent() {
  // t on [0, 1], then 1 - 2 tau on [1, 2] (tau = t - 1): continuous, max 1 at the knot t = 1.
  return PiecewisePolynomial({0, 1, 2}, {Polynomial({0, 1}), Polynomial({1, -2})});
}

TEST(PiecewisePolynomial, LocalTimeEvaluationAndHolding) {
  const PiecewisePolynomial f = tent();
  EXPECT_EQ(f.numPieces(), 2u);
  EXPECT_EQ(f.startTime(), 0.0);
  EXPECT_EQ(f.endTime(), 2.0);
  EXPECT_DOUBLE_EQ(f.value(0.5), 0.5);
  EXPECT_DOUBLE_EQ(f.value(1.5), 0.0);  // 1 - 2 * 0.5
  EXPECT_DOUBLE_EQ(f.value(2.0), -1.0);
  // At the interior knot the right piece evaluates: slope -2.
  EXPECT_EQ(f.pieceIndex(1.0), 1u);
  EXPECT_EQ(f.derivativeValue(1.0, 1), -2.0);
  EXPECT_EQ(f.derivativeValue(0.999, 1), 1.0);
  // Held outside: end values, zero derivatives.
  EXPECT_EQ(f.value(-3.0), 0.0);
  EXPECT_EQ(f.value(7.0), -1.0);
  EXPECT_EQ(f.derivativeValue(-3.0, 1), 0.0);
  EXPECT_EQ(f.derivativeValue(7.0, 1), 0.0);
  EXPECT_EQ(f.pieceIndex(-1.0), 0u);
  EXPECT_EQ(f.pieceIndex(9.0), 1u);
  // One-sided derivative at the ends.
  EXPECT_EQ(f.derivativeValue(0.0, 1), 1.0);
  EXPECT_EQ(f.derivativeValue(2.0, 1), -2.0);
  EXPECT_THROW(f.value(std::nan("")), std::invalid_argument);
  EXPECT_THROW(f.derivativeValue(std::numeric_limits<double>::infinity(), 0),
               std::invalid_argument);
  EXPECT_THROW(f.pieceIndex(std::nan("")), std::invalid_argument);
  // Derivative function.
  const PiecewisePolynomial d = f.derivative();
  EXPECT_EQ(d.value(0.5), 1.0);
  EXPECT_EQ(d.value(1.5), -2.0);
  // Default: the zero function.
  const PiecewisePolynomial z;
  EXPECT_EQ(z.value(3.0), 0.0);
  EXPECT_EQ(z.extrema(-1, 1).max, 0.0);
}

TEST(PiecewisePolynomial, RejectsBadConstruction) {
  EXPECT_THROW(PiecewisePolynomial({0, 1}, {}), std::invalid_argument);
  EXPECT_THROW(PiecewisePolynomial({0, 1, 2}, {Polynomial({1})}), std::invalid_argument);
  EXPECT_THROW(PiecewisePolynomial({0, 0}, {Polynomial({1})}), std::invalid_argument);
  EXPECT_THROW(PiecewisePolynomial({1, 0}, {Polynomial({1})}), std::invalid_argument);
  EXPECT_THROW(PiecewisePolynomial({0, std::nan("")}, {Polynomial({1})}), std::invalid_argument);
}

TEST(PiecewisePolynomial, ExtremaIncludePieceEndsAndClip) {
  const PiecewisePolynomial f = tent();
  Extrema e = f.extrema(0, 2);
  EXPECT_EQ(e.max, 1.0);
  EXPECT_EQ(e.t_max, 1.0);
  EXPECT_EQ(e.min, -1.0);
  EXPECT_EQ(e.t_min, 2.0);
  e = f.extrema(0.25, 1.25);  // max at the knot, min at the start: 0.25 vs 1 - 0.5 = 0.5
  EXPECT_EQ(e.max, 1.0);
  EXPECT_EQ(e.min, 0.25);
  EXPECT_EQ(e.t_min, 0.25);
  e = f.extrema(-5, 0.5);  // clipped to [0, 0.5]
  EXPECT_EQ(e.min, 0.0);
  EXPECT_EQ(e.t_min, 0.0);
  EXPECT_EQ(e.max, 0.5);
  e = f.extrema(5, 6);  // clipped to the point 2
  EXPECT_EQ(e.min, -1.0);
  EXPECT_EQ(e.max, -1.0);
  EXPECT_THROW(f.extrema(1, 0), std::invalid_argument);
  // A jump: 0 on [0, 1), 5 - tau on [1, 2]: max 5 at the knot, from the right piece.
  const PiecewisePolynomial jump({0, 1, 2}, {Polynomial({0}), Polynomial({5, -1})});
  e = jump.extrema(0, 2);
  EXPECT_EQ(e.max, 5.0);
  EXPECT_EQ(e.t_max, 1.0);
  // Interior critical point in the local time of the second piece: (tau - 0.5)^2 on [10, 11].
  const PiecewisePolynomial bowl({9, 10, 11}, {Polynomial({0.25, 0}), Polynomial({0.25, -1, 1})});
  e = bowl.extrema(9, 11);
  EXPECT_NEAR(e.min, 0.0, 1e-15);
  EXPECT_NEAR(e.t_min, 10.5, 1e-8);
}

TEST(PiecewisePolynomial, ExtremaBoundDenseSamples) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> coef(-1.0, 1.0), gap(0.1, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<double> knots{coef(rng)};
    std::vector<Polynomial> pieces;
    for (int i = 0; i < 4; ++i) {
      knots.push_back(knots.back() + gap(rng));
      pieces.emplace_back(
          std::vector<double>{coef(rng), coef(rng), coef(rng), coef(rng), coef(rng)});
    }
    const PiecewisePolynomial f(knots, pieces);
    const double a = f.startTime() + 0.1, b = f.endTime() - 0.2;
    const Extrema e = f.extrema(a, b);
    for (int i = 0; i <= 4000; ++i) {
      const double v = f.value(a + (b - a) * i / 4000.0);
      EXPECT_GE(v, e.min - 1e-12);
      EXPECT_LE(v, e.max + 1e-12);
    }
    // The reported extreme values are attained (one of the adjacent pieces at a knot).
    const std::size_t i = f.pieceIndex(e.t_max);
    const double right = f.pieces()[i].value(e.t_max - f.knots()[i]);
    const double left = i > 0 ? f.pieces()[i - 1].value(e.t_max - f.knots()[i - 1]) : right;
    EXPECT_TRUE(std::abs(right - e.max) < 1e-12 || std::abs(left - e.max) < 1e-12);
  }
}

}  // namespace
}  // namespace clearstep
