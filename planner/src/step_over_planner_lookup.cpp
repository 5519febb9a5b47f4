// The feasibility mappings the planner reads, and the adapter from the feasibility table.
#include <clearstep/planner/feasibility.h>
#include <clearstep/planner/feasibility_lookup.h>

#include "format_number.h"

#include <cmath>
#include <memory>
#include <stdexcept>

namespace clearstep {

using detail::num;

void validateFeasibilityLookup(const FeasibilityLookup& lookup) {
  const char* missing = !lookup.h_max              ? "h_max"
                        : !lookup.w_max            ? "w_max"
                        : !lookup.step_length      ? "step_length"
                        : !lookup.waist_end_phase1 ? "waist_end_phase1"
                                                   : nullptr;
  if (missing)
    throw std::invalid_argument(std::string("validateFeasibilityLookup(): function '") + missing +
                                "' is empty (source '" + lookup.source + "')");
  if (!std::isfinite(lookup.min_depth) || !std::isfinite(lookup.max_depth) ||
      !(lookup.min_depth > 0) || !(lookup.min_depth <= lookup.max_depth))
    throw std::invalid_argument("validateFeasibilityLookup(): depth range [" +
                                num(lookup.min_depth) + ", " + num(lookup.max_depth) +
                                "] m must be finite with 0 < min <= max (source '" + lookup.source +
                                "')");
}

FeasibilityLookup feasibilityLookup(const FeasibilityTable& table) {
  if (table.rows.empty())
    throw std::invalid_argument("feasibilityLookup(): the table for robot '" + table.robot_name +
                                "' has no rows");
  const auto t = std::make_shared<const FeasibilityTable>(table);
  FeasibilityLookup l;
  l.h_max = [t](double w) { return t->hMax(w); };
  l.w_max = [t](double h) { return t->wMax(h); };
  l.step_length = [t](double w) { return t->stepLength(w); };
  l.waist_end_phase1 = [t](double w) { return t->waistEndPhase1(w); };
  l.waist_x_start_phase3 = [t](double w) {
    const std::vector<FeasibilityRow>& rows = t->rows;
    if (!std::isfinite(w) || w < rows.front().depth || w > rows.back().depth)
      throw std::invalid_argument("feasibilityLookup(): waist_x_start_phase3: depth " + num(w) +
                                  " m is outside the table's range [" + num(rows.front().depth) +
                                  ", " + num(rows.back().depth) + "] m");
    for (std::size_t i = 0; i + 1 < rows.size(); ++i) {
      if (w <= rows[i + 1].depth) {
        const double u = (w - rows[i].depth) / (rows[i + 1].depth - rows[i].depth);
        return rows[i].waist_x_start_phase3 +
               u * (rows[i + 1].waist_x_start_phase3 - rows[i].waist_x_start_phase3);
      }
    }
    return rows.back().waist_x_start_phase3;
  };
  l.min_depth = table.rows.front().depth;
  l.max_depth = table.rows.back().depth;
  l.source = "feasibility table (" + table.robot_name + ", " + table.generator + ")";
  return l;
}

}  // namespace clearstep
