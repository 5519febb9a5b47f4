#pragma once
/** @file What the step-over planner reads from the feasibility analysis (method.md steps 1, 2 and
 * 10): a small interface of functions, so that the planner does not depend on how the mappings
 * are stored. feasibilityLookup() plugs a FeasibilityTable (feasibility.h, the committed
 * database) into it; tests and other robots can build one from any functions.
 *
 * Frame: the sagittal plane of the feasibility analysis, x forward, z up, floor z = 0, x = 0 the
 * rear ankle (both ankles at the start). Lengths in m.
 */
#include <Eigen/Core>

#include <functional>
#include <string>

namespace clearstep {

struct FeasibilityTable;  // feasibility.h

/** The feasibility mappings of Fig. 2 of the paper, as functions of the obstacle depth w (m) or
 *  height h (m). A plain aggregate; every member but `waist_x_start_phase3` is required
 *  (validateFeasibilityLookup()). */
struct FeasibilityLookup {
  /** w -> h_max(w), m: the largest height steppable at depth w (Fig. 2(a)). */
  std::function<double(double)> h_max;
  /** h -> w_max(h), m: the largest depth steppable at height h, the inverse of h_max. */
  std::function<double(double)> w_max;
  /** w -> s(w), m: the step length of the maximal obstacle of depth w (Fig. 2(b)). */
  std::function<double(double)> step_length;
  /** w -> the waist (x, z), m, at the end of Phase 1 for the maximal obstacle of depth w
   *  (Fig. 2(c)); x from the rear ankle. */
  std::function<Eigen::Vector2d(double)> waist_end_phase1;
  /** Optional: w -> the waist x, m, at the start of Phase 3 for the maximal obstacle of depth w
   *  (from the rear ankle). When empty the planner mirrors Phase 1 (see
   *  StepOverOptions::phase3_start_from_table). */
  std::function<double(double)> waist_x_start_phase3;
  double min_depth = 0;  ///< depths the functions accept: [min_depth, max_depth], m
  double max_depth = 0;
  std::string source;  ///< where the mappings come from (a file path, "test stand-in", ...)
};

/** @throws std::invalid_argument ("validateFeasibilityLookup(): ...") when a required function is
 *  empty or the depth range is not finite with 0 < min_depth <= max_depth. */
void validateFeasibilityLookup(const FeasibilityLookup& lookup);

/** The mappings of a feasibility table: h_max, s, waist end of Phase 1 and w_max as the table's
 *  own piecewise-linear interpolation (FeasibilityTable::hMax() ...); the waist x at the start of
 *  Phase 3 interpolated linearly between the rows' waist_x_start_phase3 in the same way. The
 *  table is copied into the functions (the lookup does not refer to `table` afterwards).
 *  @throws std::invalid_argument when the table has no rows. */
FeasibilityLookup feasibilityLookup(const FeasibilityTable& table);

}  // namespace clearstep
