#pragma once
// Private: the interpolating, rest-to-rest piecewise polynomial shared by the foot (4-3-4) and
// waist (4-4) trajectories.
#include <clearstep/planner/polynomial.h>

#include <vector>

namespace clearstep::detail {

/** The piecewise polynomial through values[i] at knots[i] (i = 0..n), piece j of degree
 *  degrees[j] (j = 0..n-1), C1 and C2 at the interior knots, zero first and second derivative
 *  at both ends. The unknown count sum(degree + 1) must equal the condition count 4 n + 2.
 *
 *  Solved as one dense linear system in per-piece normalised time s = (t - t_j) / h_j (rows
 *  scaled to unit maximum), by full-pivot LU; the result is converted to local time.
 *  @throws std::invalid_argument (message starting with `fn`) on sizes that do not match,
 *  non-finite values or knots, knots not strictly increasing.
 *  @throws std::runtime_error when the system is rank deficient, its reciprocal condition
 *  estimate is below 1e-13, or the relative residual exceeds 1e-10. */
PiecewisePolynomial fitRestToRest(const char* fn, const std::vector<double>& values,
                                  const std::vector<double>& knots,
                                  const std::vector<int>& degrees);

}  // namespace clearstep::detail
