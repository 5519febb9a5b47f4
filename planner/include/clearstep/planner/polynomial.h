#pragma once
/** @file Real polynomials and piecewise polynomials of one variable (time, s, in the planner),
 * with the operations the planner and the verifier need: values and derivatives, real roots in
 * an interval and extrema over an interval.
 *
 * Units: the variable is whatever the caller uses (the planner uses seconds); a coefficient of
 * t^k has the unit of the value divided by the variable's unit to the power k.
 */
#include <cstddef>
#include <vector>

namespace clearstep {

/** Where a real function of one variable attains its smallest and largest value over a closed
 *  interval. When the extreme value is attained at several candidate points, the smallest such
 *  candidate is reported (a tie is decided in floating point, so of two points whose values
 *  agree to rounding, either may be the one reported). */
struct Extrema {
  double t_min = 0;  ///< where the minimum is attained (unit of the variable)
  double min = 0;    ///< the minimum value (unit of the function)
  double t_max = 0;  ///< where the maximum is attained (unit of the variable)
  double max = 0;    ///< the maximum value (unit of the function)
};

/** A real polynomial p(t) = a_0 + a_1 t + ... + a_n t^n, stored by ascending coefficients.
 *
 * Trailing exact zeros are dropped on construction, so `coefficients().size() == degree() + 1`
 * (the zero polynomial keeps the single coefficient 0 and has degree 0; test it with
 * `isZero()`). Immutable after construction.
 */
class Polynomial {
 public:
  /** The zero polynomial. */
  Polynomial();
  /** From ascending coefficients a_0, a_1, ...; an empty vector gives the zero polynomial.
   *  @throws std::invalid_argument when a coefficient is not finite. */
  explicit Polynomial(std::vector<double> coefficients);

  /** Ascending coefficients, without trailing zeros (at least one entry). */
  const std::vector<double>& coefficients() const { return coefficients_; }
  /** Index of the highest non-zero coefficient; 0 for constants and for the zero polynomial. */
  int degree() const { return static_cast<int>(coefficients_.size()) - 1; }
  /** True when every coefficient is exactly zero. */
  bool isZero() const;

  /** p(t), by Horner's rule. Non-finite t gives a non-finite result (no check, hot path:
   *  inline, the same loop as the root finder's). */
  double value(double t) const {
    double v = 0;
    for (std::size_t i = coefficients_.size(); i-- > 0;) v = v * t + coefficients_[i];
    return v;
  }
  /** p'(t), the same value as derivativeValue(t, 1) and as derivative().value(t) (the same
   *  Horner steps; inline for hot paths). */
  double slope(double t) const {
    double v = 0;
    for (std::size_t i = coefficients_.size(); i-- > 1;)
      v = v * t + coefficients_[i] * static_cast<double>(i);
    return v;
  }
  /** The k-th derivative p^(k)(t); k = 0 is the value. @throws std::invalid_argument when
   *  k < 0. */
  double derivativeValue(double t, int k) const;
  /** The polynomial p^(k) (the zero polynomial when k > degree()). @throws
   *  std::invalid_argument when k < 0. */
  Polynomial derivative(int k = 1) const;

  /** The real roots of p in the closed interval [a, b], ascending.
   *
   * Method (robust for any degree, no eigenvalues): the real roots of p' split [a, b] into
   * pieces on which p is monotone, found recursively; a piece whose end values have strictly
   * opposite signs holds exactly one simple root, located by bisection to the limit of double
   * precision (at most 200 halvings). A piece end (a critical point, or a or b) at which |p| is
   * within the rounding bound of Horner's rule, 4 (n + 1) eps sum |a_k t^k|, is reported as a
   * root itself: that is how roots of even multiplicity (tangencies) are found. Roots closer
   * together than the problem's conditioning may be reported as several values within rounding
   * of each other, or as one.
   * @throws std::invalid_argument when a or b is not finite, a > b, or p is the zero
   *  polynomial (which vanishes everywhere). */
  std::vector<double> realRoots(double a, double b) const;

  /** The real roots of p' in [a, b], ascending, appended to `out`: the same values as
   *  derivative().realRoots(a, b), without building p' or a result vector. Nothing for degree
   *  <= 1 (p' constant; realRoots() would throw on the zero polynomial of a constant p).
   *  @throws std::invalid_argument as realRoots() does for a bad interval. */
  void appendCriticalPoints(double a, double b, std::vector<double>& out) const;
  /** The critical points of p' (the real roots of p'' in [a, b]), ascending, appended to `out`:
   *  the same values as derivative().appendCriticalPoints(a, b, out), without building p'.
   *  Nothing for degree <= 2. @throws std::invalid_argument as realRoots() does for a bad
   *  interval. */
  void appendSlopeCriticalPoints(double a, double b, std::vector<double>& out) const;

  /** The extrema of p over the closed interval [a, b] (a == b allowed): candidates are a, b
   *  and the real roots of p' in [a, b]. @throws std::invalid_argument when a or b is not
   *  finite or a > b. */
  Extrema extrema(double a, double b) const;

 private:
  std::vector<double> coefficients_;
};

/** A piecewise polynomial of time: knots t_0 < t_1 < ... < t_n and one Polynomial per piece.
 *
 * **Local time.** Piece i is stored in the local variable tau = t - t_i, so that on
 * [t_i, t_{i+1}] the function is `pieces()[i].value(t - t_i)` (better conditioned than global
 * time when t_i is large). Piece i covers [t_i, t_{i+1}); the last piece also covers t_n, so at
 * an interior knot the value and derivatives are those of the piece that starts there.
 *
 * **Outside [t_0, t_n]** the function is held: the value is the end value (of piece 0 at t_0,
 * of the last piece at t_n) and every derivative of order >= 1 is 0, i.e. the trajectory rests
 * before its start and after its end. Nothing checks continuity between pieces: a caller that
 * builds a discontinuous function gets one.
 *
 * Immutable after construction.
 */
class PiecewisePolynomial {
 public:
  /** The zero function on the degenerate interval [0, 0] (knots {0, 0}, one zero piece), so
   *  that aggregates holding a PiecewisePolynomial are default-constructible. */
  PiecewisePolynomial();
  /** From knots (s) and pieces in local time. @throws std::invalid_argument when there are no
   *  pieces, knots.size() != pieces.size() + 1, or the knots are not finite and strictly
   *  increasing. */
  PiecewisePolynomial(std::vector<double> knots, std::vector<Polynomial> pieces);

  /** t_0 ... t_n. */
  const std::vector<double>& knots() const { return knots_; }
  /** Piece i in local time tau = t - t_i. */
  const std::vector<Polynomial>& pieces() const { return pieces_; }
  std::size_t numPieces() const { return pieces_.size(); }
  double startTime() const { return knots_.front(); }
  double endTime() const { return knots_.back(); }

  /** The piece that evaluates t: i with t_i <= t < t_{i+1}; 0 before t_0, n - 1 from t_n on.
   *  @throws std::invalid_argument when t is NaN. */
  std::size_t pieceIndex(double t) const;
  /** The value at t (held outside [t_0, t_n]). @throws std::invalid_argument when t is not
   *  finite. */
  double value(double t) const;
  /** The k-th derivative at t (0 outside [t_0, t_n] for k >= 1; the one-sided derivative of
   *  the piece at t_0 and t_n). @throws std::invalid_argument when t is not finite or k < 0. */
  double derivativeValue(double t, int k) const;
  /** The piecewise k-th derivative, same knots. @throws std::invalid_argument when k < 0. */
  PiecewisePolynomial derivative(int k = 1) const;

  /** The extrema of the value over [ta, tb], interval clipped to [t_0, t_n] (consistent with
   *  holding: values outside are end values). Candidates: the ends of the clipped interval,
   *  every knot inside it (both adjacent pieces' values there, so a discontinuity is covered)
   *  and the real roots of each piece's derivative. Reported times lie in the clipped interval.
   *  @throws std::invalid_argument when ta or tb is not finite or ta > tb. */
  Extrema extrema(double ta, double tb) const;

 private:
  std::vector<double> knots_;
  std::vector<Polynomial> pieces_;
};

}  // namespace clearstep
