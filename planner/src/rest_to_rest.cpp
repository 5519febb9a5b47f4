#include "rest_to_rest.h"

#include "format_number.h"

#include <Eigen/Dense>

#include <array>
#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>

namespace clearstep::detail {
namespace {

/** d^r/ds^r of s^k at s, for the unit-interval basis. */
double basisDerivative(int k, int r, double s) {
  if (r > k) return 0.0;
  double f = 1;
  for (int j = 0; j < r; ++j) f *= static_cast<double>(k - j);
  return f * std::pow(s, k - r);
}

std::string listNumbers(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + num(v[i]);
  return s + "]";
}

/** The row-scaled conditions matrix of a rest-to-rest fit and its factorization: they depend
 *  on the knots and degrees only, not on the values, so a caller that fits many value sets on
 *  the same knots (a bisection on one control value) factorizes once. */
struct Factored {
  std::vector<double> knots;
  std::vector<int> degrees;
  Eigen::MatrixXd A;      ///< conditions, each row divided by its largest |entry|
  Eigen::VectorXd scale;  ///< those row divisors
  Eigen::FullPivLU<Eigen::MatrixXd> lu;
};

/** @throws std::runtime_error when the system is singular or ill-conditioned. */
std::shared_ptr<const Factored> factor(const std::string& name, const std::vector<double>& knots,
                                       const std::vector<int>& degrees,
                                       const std::vector<int>& offset) {
  const std::size_t n = degrees.size();
  const int unknowns = offset[n];
  std::vector<double> h(n);
  for (std::size_t j = 0; j < n; ++j) h[j] = knots[j + 1] - knots[j];
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(unknowns, unknowns);
  int row = 0;
  // Positions at both ends of every piece.
  for (std::size_t j = 0; j < n; ++j) {
    for (int k = 0; k <= degrees[j]; ++k) {
      A(row, offset[j] + k) = basisDerivative(k, 0, 0.0);
      A(row + 1, offset[j] + k) = 1.0;
    }
    row += 2;
  }
  // C1 and C2 at interior knots: G_{j-1}^(r)(1) / h_{j-1}^r = G_j^(r)(0) / h_j^r, multiplied by
  // (h_{j-1} h_j)^r / max(h_{j-1}, h_j)^r so that the row is of unit scale.
  for (std::size_t j = 1; j < n; ++j) {
    for (int r = 1; r <= 2; ++r) {
      const double m = std::max(h[j - 1], h[j]);
      const double left = std::pow(h[j] / m, r);
      const double right = std::pow(h[j - 1] / m, r);
      for (int k = 0; k <= degrees[j - 1]; ++k) {
        A(row, offset[j - 1] + k) = left * basisDerivative(k, r, 1.0);
      }
      for (int k = 0; k <= degrees[j]; ++k) {
        A(row, offset[j] + k) = -right * basisDerivative(k, r, 0.0);
      }
      ++row;
    }
  }
  // Rest at both ends.
  for (int r = 1; r <= 2; ++r) {
    for (int k = 0; k <= degrees[0]; ++k) A(row, offset[0] + k) = basisDerivative(k, r, 0.0);
    ++row;
    for (int k = 0; k <= degrees[n - 1]; ++k) {
      A(row, offset[n - 1] + k) = basisDerivative(k, r, 1.0);
    }
    ++row;
  }
  // Unit row scale.
  Eigen::VectorXd scale(unknowns);
  for (int i = 0; i < unknowns; ++i) {
    scale(i) = A.row(i).cwiseAbs().maxCoeff();
    A.row(i) /= scale(i);
  }
  Eigen::FullPivLU<Eigen::MatrixXd> lu(A);
  const double rcond = lu.rcond();
  if (lu.rank() < unknowns || !(rcond >= 1e-13)) {
    std::ostringstream s;
    s << name << "the " << unknowns << "x" << unknowns
      << " system is singular or ill-conditioned (rank " << lu.rank() << ", rcond " << num(rcond)
      << ") for knots " << listNumbers(knots);
    throw std::runtime_error(s.str());
  }
  return std::make_shared<const Factored>(
      Factored{knots, degrees, std::move(A), std::move(scale), std::move(lu)});
}

/** factor(), from a per-thread cache of the last few knot/degree sets. */
std::shared_ptr<const Factored> cachedFactor(const std::string& name,
                                             const std::vector<double>& knots,
                                             const std::vector<int>& degrees,
                                             const std::vector<int>& offset) {
  constexpr std::size_t kSize = 4;
  thread_local std::array<std::shared_ptr<const Factored>, kSize> recent;
  thread_local std::size_t next = 0;
  for (const auto& f : recent)
    if (f && f->knots == knots && f->degrees == degrees) return f;
  auto f = factor(name, knots, degrees, offset);
  recent[next] = f;
  next = (next + 1) % kSize;
  return f;
}

}  // namespace

PiecewisePolynomial fitRestToRest(const char* fn, const std::vector<double>& values,
                                  const std::vector<double>& knots,
                                  const std::vector<int>& degrees) {
  const std::string name = std::string(fn) + "(): ";
  const std::size_t n = degrees.size();
  if (n == 0 || values.size() != n + 1 || knots.size() != n + 1) {
    throw std::invalid_argument(name + std::to_string(values.size()) + " values and " +
                                std::to_string(knots.size()) + " knots for " + std::to_string(n) +
                                " pieces; need pieces + 1 of each");
  }
  for (std::size_t i = 0; i <= n; ++i) {
    if (!std::isfinite(values[i])) {
      throw std::invalid_argument(name + "value " + std::to_string(i + 1) + " is " +
                                  num(values[i]));
    }
    if (!std::isfinite(knots[i])) {
      throw std::invalid_argument(name + "knot " + std::to_string(i + 1) + " is " + num(knots[i]));
    }
    if (i > 0 && !(knots[i] > knots[i - 1])) {
      throw std::invalid_argument(name + "knots must increase strictly, got " + listNumbers(knots));
    }
  }
  std::vector<int> offset(n + 1, 0);
  for (std::size_t j = 0; j < n; ++j) offset[j + 1] = offset[j] + degrees[j] + 1;
  const int unknowns = offset[n];
  const int conditions = static_cast<int>(4 * n + 2);
  if (unknowns != conditions) {
    throw std::invalid_argument(name + std::to_string(unknowns) + " coefficients for " +
                                std::to_string(conditions) + " conditions");
  }
  const std::shared_ptr<const Factored> f = cachedFactor(name, knots, degrees, offset);
  const Eigen::MatrixXd& A = f->A;
  Eigen::VectorXd b = Eigen::VectorXd::Zero(unknowns);
  for (std::size_t j = 0; j < n; ++j) {  // the position rows
    b(static_cast<Eigen::Index>(2 * j)) = values[j];
    b(static_cast<Eigen::Index>(2 * j + 1)) = values[j + 1];
  }
  for (int i = 0; i < unknowns; ++i) b(i) /= f->scale(i);
  const Eigen::FullPivLU<Eigen::MatrixXd>& lu = f->lu;
  const Eigen::VectorXd x = lu.solve(b);
  const double scale =
      A.cwiseAbs().rowwise().sum().maxCoeff() * x.cwiseAbs().maxCoeff() + b.cwiseAbs().maxCoeff();
  const double residual = (A * x - b).cwiseAbs().maxCoeff();
  if (!x.allFinite() || !(residual <= 1e-10 * scale)) {
    throw std::runtime_error(name + "the solution's residual " + num(residual) +
                             " exceeds 1e-10 of its scale " + num(scale) + " for knots " +
                             listNumbers(knots) + " and values " + listNumbers(values));
  }

  std::vector<Polynomial> pieces;
  pieces.reserve(n);
  for (std::size_t j = 0; j < n; ++j) {
    const double h = knots[j + 1] - knots[j];
    std::vector<double> c(static_cast<std::size_t>(degrees[j] + 1));
    for (int k = 0; k <= degrees[j]; ++k) c[k] = x(offset[j] + k) / std::pow(h, k);
    pieces.emplace_back(std::move(c));
  }
  return PiecewisePolynomial(knots, std::move(pieces));
}

}  // namespace clearstep::detail
