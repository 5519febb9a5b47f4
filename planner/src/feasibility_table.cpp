// Interpolation in the feasibility table (feasibility.h).
#include <clearstep/planner/feasibility.h>

#include "format_number.h"

#include <cmath>
#include <stdexcept>

namespace clearstep {

namespace {

using detail::num;

/** Linear interpolation of field(row) at depth w; exact at the grid depths. */
template <class F>
double interpolate(const FeasibilityTable& t, double w, const char* fn, F field) {
  if (t.rows.empty())
    throw std::invalid_argument(std::string("FeasibilityTable::") + fn + "(): the table is empty");
  const double first = t.rows.front().depth, last = t.rows.back().depth;
  if (!std::isfinite(w) || w < first || w > last)
    throw std::invalid_argument(std::string("FeasibilityTable::") + fn + "(): depth " + num(w) +
                                " m is outside the table's range [" + num(first) + ", " +
                                num(last) + "] m");
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    if (w == t.rows[i].depth) return field(t.rows[i]);
    if (i + 1 < t.rows.size() && w < t.rows[i + 1].depth) {
      const double u = (w - t.rows[i].depth) / (t.rows[i + 1].depth - t.rows[i].depth);
      return field(t.rows[i]) + u * (field(t.rows[i + 1]) - field(t.rows[i]));
    }
  }
  return field(t.rows.back());  // not reached: w == last returns above
}

}  // namespace

double FeasibilityTable::hMax(double w) const {
  return interpolate(*this, w, "hMax", [](const FeasibilityRow& r) { return r.h_max; });
}

double FeasibilityTable::stepLength(double w) const {
  return interpolate(*this, w, "stepLength", [](const FeasibilityRow& r) { return r.step_length; });
}

double FeasibilityTable::obstacleDistance(double w) const {
  return interpolate(*this, w, "obstacleDistance",
                     [](const FeasibilityRow& r) { return r.obstacle_distance; });
}

Eigen::Vector2d FeasibilityTable::waistEndPhase1(double w) const {
  return {interpolate(*this, w, "waistEndPhase1",
                      [](const FeasibilityRow& r) { return r.waist_x_end_phase1; }),
          interpolate(*this, w, "waistEndPhase1",
                      [](const FeasibilityRow& r) { return r.waist_z_end_phase1; })};
}

bool FeasibilityTable::coversHeight(double h) const {
  return !rows.empty() && h > rows.back().h_max;
}

double FeasibilityTable::wMax(double h) const {
  if (rows.empty()) throw std::invalid_argument("FeasibilityTable::wMax(): the table is empty");
  if (!std::isfinite(h) || h <= 0)
    throw std::invalid_argument("FeasibilityTable::wMax(): height " + num(h) +
                                " m must be finite and > 0");
  if (h > rows.front().h_max)
    throw std::invalid_argument("FeasibilityTable::wMax(): height " + num(h) +
                                " m is above h_max " + num(rows.front().h_max) +
                                " m of the shallowest depth " + num(rows.front().depth) +
                                " m: no depth of the table allows it");
  if (h <= rows.back().h_max) return rows.back().depth;
  // The largest j with h_max(j) >= h; then h_max(j + 1) < h.
  std::size_t j = rows.size() - 1;
  while (rows[j].h_max < h) --j;
  const FeasibilityRow &a = rows[j], &b = rows[j + 1];
  if (a.h_max == h) return a.depth;
  const double u = (a.h_max - h) / (a.h_max - b.h_max);
  return a.depth + u * (b.depth - a.depth);
}

}  // namespace clearstep
