#include <clearstep/planner/polynomial.h>

#include "format_number.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace clearstep {
namespace {

using detail::num;

/** i! / (i - k)!, as a double. */
double fallingFactorial(int i, int k) {
  double f = 1;
  for (int j = 0; j < k; ++j) f *= static_cast<double>(i - j);
  return f;
}

/** A polynomial's ascending coefficients a[0], ..., a[n - 1] (n >= 1, no trailing zero unless
 *  n == 1): a Polynomial's, or a derivative's kept in a caller's buffer, so that root finding
 *  allocates nothing for low degrees. */
struct Coeffs {
  const double* a;
  std::size_t n;
  int degree() const { return static_cast<int>(n) - 1; }
};

Coeffs coeffsOf(const Polynomial& p) { return {p.coefficients().data(), p.coefficients().size()}; }

/** p(t) by Horner's rule, the same loop as Polynomial::value(). */
double valueOf(Coeffs p, double t) {
  double v = 0;
  for (std::size_t i = p.n; i-- > 0;) v = v * t + p.a[i];
  return v;
}

/** The k-th derivative of p at t (k >= 1), by Horner's rule on the derivative's coefficients. */
double derivativeValueOf(Coeffs p, double t, int k) {
  const int n = p.degree();
  if (k > n) return 0.0;
  double v = 0;
  for (int i = n; i >= k; --i) v = v * t + p.a[i] * fallingFactorial(i, k);
  return v;
}

/** p'(t), as Polynomial::derivativeValue(t, 1). */
double slopeOf(Coeffs p, double t) { return derivativeValueOf(p, t, 1); }

/** @throws std::invalid_argument, as Polynomial() does, when a coefficient is not finite. */
void requireFinite(const double* a, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(a[i])) {
      throw std::invalid_argument("Polynomial(): coefficient " + std::to_string(i) + " is " +
                                  num(a[i]) + ", not finite");
    }
  }
}

/** p' of a non-constant p (degree >= 1) into d (room for p.n - 1 values), with the trailing
 *  zeros dropped: the coefficients of Polynomial::derivative(). */
Coeffs derivativeOf(Coeffs p, double* d) {
  const std::size_t n = p.n - 1;
  for (std::size_t j = 0; j < n; ++j)
    d[j] = p.a[j + 1] * fallingFactorial(static_cast<int>(j) + 1, 1);
  requireFinite(d, n);
  std::size_t m = n;
  while (m > 1 && d[m - 1] == 0.0) --m;
  return {d, m};
}

/** n values of T: on the stack up to kInline of them, on the heap beyond. */
template <class T>
class Scratch {
 public:
  explicit Scratch(std::size_t n) {
    if (n > kInline) {
      heap_.resize(n);
      data_ = heap_.data();
    }
  }
  Scratch(const Scratch&) = delete;
  Scratch& operator=(const Scratch&) = delete;
  T* data() { return data_; }
  T& operator[](std::size_t i) { return data_[i]; }

 private:
  static constexpr std::size_t kInline = 16;
  T inline_[kInline];
  std::vector<T> heap_;
  T* data_ = inline_;
};

/** How many roots rootsRecursive() may give for degree n: at most one per break of the
 *  monotone split, and there are at most 2 + (those of p') breaks, so 2 n; at least 1. */
std::size_t rootCapacity(int degree) {
  return std::max<std::size_t>(1, 2 * static_cast<std::size_t>(degree));
}

/** Horner's rule on |a_k| at |t|: the scale of the rounding error of p(t). */
double absoluteSum(Coeffs p, double t) {
  const double at = std::abs(t);
  double s = 0;
  for (std::size_t i = p.n; i-- > 0;) s = s * at + std::abs(p.a[i]);
  return s;
}

/** -1, 0, +1: the sign of p(t), 0 when |p(t)| is within its rounding bound. */
int signWithinRounding(Coeffs p, double t) {
  const double v = valueOf(p, t);
  const double eps = std::numeric_limits<double>::epsilon();
  const double bound = 4.0 * static_cast<double>(p.n) * eps * absoluteSum(p, t);
  if (std::abs(v) <= bound) return 0;
  return v > 0 ? 1 : -1;
}

/** Moves the bracket end that has the sign of p(x) to x (x inside the bracket); true when p(x)
 *  is exactly 0. */
bool narrow(Coeffs p, double x, double& lo, double& hi, int sign_lo) {
  const double v = valueOf(p, x);
  if (v == 0) {
    lo = hi = x;
    return true;
  }
  ((v > 0) == (sign_lo > 0) ? lo : hi) = x;
  return false;
}

/** The single root of p in (lo, hi), where p(lo) and p(hi) have strictly opposite signs (p is
 *  monotone there): bisection down to adjacent doubles. Newton steps from the midpoint first
 *  shrink the bracket (each step only replaces a bracket end by a point with the same sign, so
 *  the bracket stays valid whatever Newton does), then a bracket of about 1e-12 of the root's
 *  scale around Newton's estimate is tried: bisection then needs about 40 steps fewer. */
double bisect(Coeffs p, double lo, double hi, int sign_lo) {
  double x = 0.5 * (lo + hi);
  for (int it = 0; it < 4; ++it) {
    const double d = slopeOf(p, x);
    if (!(std::abs(d) > 0)) break;
    const double next = x - valueOf(p, x) / d;
    if (!(next > lo && next < hi)) break;
    x = next;
  }
  if (x > lo && x < hi) {
    if (narrow(p, x, lo, hi, sign_lo)) return x;
    const double step = 1e-12 * std::max(std::abs(x), hi - lo) + 1e-300;
    const double other = lo == x ? std::min(hi, x + step) : std::max(lo, x - step);
    if (other > lo && other < hi && narrow(p, other, lo, hi, sign_lo)) return other;
  }
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (!(mid > lo && mid < hi)) break;  // adjacent doubles: converged
    const double v = valueOf(p, mid);
    if (v == 0) return mid;
    if ((v > 0) == (sign_lo > 0)) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  // The end with the smaller |p| is the better estimate.
  return std::abs(valueOf(p, lo)) <= std::abs(valueOf(p, hi)) ? lo : hi;
}

/** Roots of a non-zero p in [a, b], a <= b, by monotone splitting (see the header), ascending
 *  and distinct, into roots (room for rootCapacity(p.degree()) values); returns their count. */
std::size_t rootsRecursive(Coeffs p, double a, double b, double* roots) {
  if (p.degree() == 0) return 0;  // a non-zero constant
  Scratch<double> d(p.n - 1);
  const Coeffs dp = derivativeOf(p, d.data());
  Scratch<double> critical(rootCapacity(dp.degree()));
  const std::size_t n_critical = rootsRecursive(dp, a, b, critical.data());
  Scratch<double> breaks(n_critical + 2);
  std::size_t n_breaks = 0;
  breaks[n_breaks++] = a;
  for (std::size_t i = 0; i < n_critical; ++i) {
    const double c = critical[i];
    if (c > breaks[n_breaks - 1] && c < b) breaks[n_breaks++] = c;
  }
  if (b > a) breaks[n_breaks++] = b;
  Scratch<int> signs(n_breaks);
  for (std::size_t i = 0; i < n_breaks; ++i) signs[i] = signWithinRounding(p, breaks[i]);
  std::size_t n = 0;
  for (std::size_t i = 0; i < n_breaks; ++i) {
    if (signs[i] == 0) roots[n++] = breaks[i];
    if (i + 1 < n_breaks && signs[i] * signs[i + 1] < 0) {
      roots[n++] = bisect(p, breaks[i], breaks[i + 1], signs[i]);
    }
  }
  std::sort(roots, roots + n);
  return static_cast<std::size_t>(std::unique(roots, roots + n) - roots);
}

/** The real roots of p' in [a, b] (none when p has degree < 2: p' is constant), ascending,
 *  into out (room for rootCapacity(p.degree()) values); returns their count. */
std::size_t criticalPointsOf(Coeffs p, double a, double b, double* out) {
  if (p.degree() < 2) return 0;
  Scratch<double> d(p.n - 1);
  return rootsRecursive(derivativeOf(p, d.data()), a, b, out);
}

void checkInterval(const char* fn, double a, double b) {
  if (!std::isfinite(a) || !std::isfinite(b) || a > b) {
    throw std::invalid_argument(std::string(fn) + "(): interval [" + num(a) + ", " + num(b) +
                                "] must be finite with a <= b");
  }
}

}  // namespace

Polynomial::Polynomial() : coefficients_{0.0} {}

Polynomial::Polynomial(std::vector<double> coefficients) : coefficients_(std::move(coefficients)) {
  requireFinite(coefficients_.data(), coefficients_.size());
  while (coefficients_.size() > 1 && coefficients_.back() == 0.0) coefficients_.pop_back();
  if (coefficients_.empty()) coefficients_.push_back(0.0);
}

bool Polynomial::isZero() const { return coefficients_.size() == 1 && coefficients_[0] == 0.0; }

double Polynomial::derivativeValue(double t, int k) const {
  if (k < 0) {
    throw std::invalid_argument("Polynomial::derivativeValue(): order " + std::to_string(k) +
                                " is negative");
  }
  if (k == 0) return value(t);
  return derivativeValueOf(coeffsOf(*this), t, k);
}

Polynomial Polynomial::derivative(int k) const {
  if (k < 0) {
    throw std::invalid_argument("Polynomial::derivative(): order " + std::to_string(k) +
                                " is negative");
  }
  const int n = degree();
  if (k > n) return Polynomial();
  std::vector<double> d(static_cast<std::size_t>(n - k + 1));
  for (int j = 0; j <= n - k; ++j) d[j] = coefficients_[j + k] * fallingFactorial(j + k, k);
  return Polynomial(std::move(d));
}

std::vector<double> Polynomial::realRoots(double a, double b) const {
  checkInterval("Polynomial::realRoots", a, b);
  if (isZero()) {
    throw std::invalid_argument(
        "Polynomial::realRoots(): the zero polynomial vanishes on all of [" + num(a) + ", " +
        num(b) + "]");
  }
  Scratch<double> roots(rootCapacity(degree()));
  const std::size_t n = rootsRecursive(coeffsOf(*this), a, b, roots.data());
  return std::vector<double>(roots.data(), roots.data() + n);
}

void Polynomial::appendCriticalPoints(double a, double b, std::vector<double>& out) const {
  checkInterval("Polynomial::appendCriticalPoints", a, b);
  Scratch<double> roots(rootCapacity(degree()));
  const std::size_t n = criticalPointsOf(coeffsOf(*this), a, b, roots.data());
  out.insert(out.end(), roots.data(), roots.data() + n);
}

void Polynomial::appendSlopeCriticalPoints(double a, double b, std::vector<double>& out) const {
  checkInterval("Polynomial::appendSlopeCriticalPoints", a, b);
  if (degree() < 3) return;  // p' of degree < 2 has no critical points
  Scratch<double> d(coefficients_.size() - 1), roots(rootCapacity(degree()));
  const Coeffs p = coeffsOf(*this);
  const std::size_t n = criticalPointsOf(derivativeOf(p, d.data()), a, b, roots.data());
  out.insert(out.end(), roots.data(), roots.data() + n);
}

Extrema Polynomial::extrema(double a, double b) const {
  checkInterval("Polynomial::extrema", a, b);
  // a, the real roots of p' in [a, b], b; on the stack for low degrees.
  Scratch<double> candidates(rootCapacity(degree()) + 2);
  std::size_t n = 0;
  candidates[n++] = a;
  n += criticalPointsOf(coeffsOf(*this), a, b, candidates.data() + n);
  candidates[n++] = b;
  std::sort(candidates.data(), candidates.data() + n);
  Extrema e;
  e.t_min = e.t_max = candidates[0];
  e.min = e.max = value(candidates[0]);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = candidates[i];
    const double v = value(t);
    if (v < e.min) {
      e.min = v;
      e.t_min = t;
    }
    if (v > e.max) {
      e.max = v;
      e.t_max = t;
    }
  }
  return e;
}

// ---------------------------------------------------------------------------------------------

PiecewisePolynomial::PiecewisePolynomial() : knots_{0.0, 0.0}, pieces_{Polynomial()} {}

PiecewisePolynomial::PiecewisePolynomial(std::vector<double> knots, std::vector<Polynomial> pieces)
    : knots_(std::move(knots)), pieces_(std::move(pieces)) {
  if (pieces_.empty()) throw std::invalid_argument("PiecewisePolynomial(): no pieces");
  if (knots_.size() != pieces_.size() + 1) {
    throw std::invalid_argument("PiecewisePolynomial(): " + std::to_string(knots_.size()) +
                                " knots for " + std::to_string(pieces_.size()) +
                                " pieces; need pieces + 1");
  }
  for (std::size_t i = 0; i < knots_.size(); ++i) {
    if (!std::isfinite(knots_[i])) {
      throw std::invalid_argument("PiecewisePolynomial(): knot " + std::to_string(i) + " is " +
                                  num(knots_[i]));
    }
    if (i > 0 && !(knots_[i] > knots_[i - 1])) {
      throw std::invalid_argument("PiecewisePolynomial(): knots must increase strictly; knot " +
                                  std::to_string(i - 1) + " = " + num(knots_[i - 1]) + ", knot " +
                                  std::to_string(i) + " = " + num(knots_[i]));
    }
  }
}

std::size_t PiecewisePolynomial::pieceIndex(double t) const {
  if (std::isnan(t)) throw std::invalid_argument("PiecewisePolynomial::pieceIndex(): t is nan");
  const auto it = std::upper_bound(knots_.begin(), knots_.end(), t);
  if (it == knots_.begin()) return 0;
  const auto i = static_cast<std::size_t>(it - knots_.begin()) - 1;
  return std::min(i, pieces_.size() - 1);
}

double PiecewisePolynomial::value(double t) const { return derivativeValue(t, 0); }

double PiecewisePolynomial::derivativeValue(double t, int k) const {
  if (!std::isfinite(t)) {
    throw std::invalid_argument("PiecewisePolynomial::derivativeValue(): t is " + num(t));
  }
  if (k < 0) {
    throw std::invalid_argument("PiecewisePolynomial::derivativeValue(): order " +
                                std::to_string(k) + " is negative");
  }
  if (t < knots_.front()) return k == 0 ? pieces_.front().value(0.0) : 0.0;
  if (t > knots_.back()) {
    const std::size_t n = pieces_.size();
    return k == 0 ? pieces_.back().value(knots_[n] - knots_[n - 1]) : 0.0;
  }
  const std::size_t i = pieceIndex(t);
  return pieces_[i].derivativeValue(t - knots_[i], k);
}

PiecewisePolynomial PiecewisePolynomial::derivative(int k) const {
  if (k < 0) {
    throw std::invalid_argument("PiecewisePolynomial::derivative(): order " + std::to_string(k) +
                                " is negative");
  }
  std::vector<Polynomial> d;
  d.reserve(pieces_.size());
  for (const Polynomial& p : pieces_) d.push_back(p.derivative(k));
  PiecewisePolynomial result;
  result.knots_ = knots_;
  result.pieces_ = std::move(d);
  return result;
}

Extrema PiecewisePolynomial::extrema(double ta, double tb) const {
  checkInterval("PiecewisePolynomial::extrema", ta, tb);
  const double lo = std::clamp(ta, knots_.front(), knots_.back());
  const double hi = std::clamp(tb, knots_.front(), knots_.back());
  bool first = true;
  Extrema e;
  // The pieces that meet [lo, hi]: from the first whose end is >= lo (binary search) to the
  // last whose start is <= hi; the others would be skipped (a > b) anyway.
  const std::size_t i0 = static_cast<std::size_t>(
      std::lower_bound(knots_.begin() + 1, knots_.end(), lo) - (knots_.begin() + 1));
  for (std::size_t i = i0; i < pieces_.size() && knots_[i] <= hi; ++i) {
    const double a = std::max(lo, knots_[i]);
    const double b = std::min(hi, knots_[i + 1]);
    if (a > b) continue;
    const Extrema pe = pieces_[i].extrema(a - knots_[i], b - knots_[i]);
    const double t_min = std::clamp(pe.t_min + knots_[i], a, b);
    const double t_max = std::clamp(pe.t_max + knots_[i], a, b);
    if (first || pe.min < e.min || (pe.min == e.min && t_min < e.t_min)) {
      e.min = pe.min;
      e.t_min = t_min;
    }
    if (first || pe.max > e.max || (pe.max == e.max && t_max < e.t_max)) {
      e.max = pe.max;
      e.t_max = t_max;
    }
    first = false;
  }
  return e;
}

}  // namespace clearstep
