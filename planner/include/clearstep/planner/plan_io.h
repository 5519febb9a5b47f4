#pragma once
/** @file Plan files: versioned JSON that round-trips exactly, and CSV import of plans made
 * elsewhere. Both formats are documented in planner/README.md.
 */
#include <clearstep/geometry/profile.h>
#include <clearstep/geometry/robot_model.h>
#include <clearstep/planner/plan.h>

#include <string>

namespace clearstep {

/** The schema string written and accepted. */
inline constexpr const char* kPlanSchema = "clearstep-plan/1";

/** Limits that protect the readers from hostile or accidental huge inputs. */
struct PlanReadLimits {
  std::uintmax_t max_file_bytes = 512u << 20;  ///< refuse larger files
  std::size_t max_waypoints = 2'000'000;       ///< refuse more waypoints / rows
  std::size_t max_joints = 1000;
};

/** The plan as JSON text (schema first; doubles in shortest round-trip form, so
 *  parsePlanJson(planToJson(p)) reproduces every number exactly). */
std::string planToJson(const Plan& plan);

/** Parses plan JSON; `label` names the source in messages.
 *  @throws std::invalid_argument naming the label, the field (e.g. "waypoints[17].q") and the
 *  value: not JSON, unknown schema version, missing or mistyped field, non-finite number,
 *  non-monotonic or repeated time, wrong joint count; and whatever Plan() rejects. */
Plan parsePlanJson(const std::string& text, const std::string& label,
                   const PlanReadLimits& limits = {});

/** Reads a plan file. @throws std::runtime_error when it cannot be read; as parsePlanJson(). */
Plan readPlan(const std::string& path, const PlanReadLimits& limits = {});

/** Writes a plan file atomically (temporary file in the same directory, then rename), so an
 *  existing file is never left half-written. @throws std::runtime_error on failure. */
void writePlan(const Plan& plan, const std::string& path);

/** Options of the CSV import. */
struct CsvImportOptions {
  /** A foot is in contact when every sole corner is within this height of the floor, m. Used
   *  to infer the support intervals when the file has no `support` column. */
  double contact_tolerance = 1e-3;
  /** Refuse a row-to-row joint or base-coordinate jump larger than this (rad or m): such a plan
   *  is too coarse for the interpolation to stand for the motion. */
  double max_jump = 0.2;
  PlanReadLimits limits;
};

/** Imports a plan from CSV: a header row, then one row per waypoint. Columns (any order, by
 *  name): `t` (s), `base_x`, `base_y`, `base_z` (m), `base_qw`, `base_qx`, `base_qy`, `base_qz`
 *  (unit quaternion), one column per moving joint of `model` named as the joint (rad), and an
 *  optional `support` column ("double", "right", "left"). Decimal point only ("," is refused
 *  with a message about locales). Velocities at the waypoints are not read: they are chosen by
 *  monotone piecewise-cubic (Fritsch–Carlson) interpolation, so that the interpolated motion
 *  never overshoots the samples; without a `support` column, support is inferred from the feet's
 *  sole heights (profile sole frames and sizes) at each row.
 *  @throws std::invalid_argument naming the file, the row (1-based, header = 1), the column and
 *  the value: ragged rows, unknown or missing columns, unparsable numbers, NaN, non-monotonic
 *  time, jumps beyond max_jump, a row where neither foot is on the floor (when inferring). */
Plan importPlanCsv(const std::string& path, const RobotModel& model, const RobotProfile& profile,
                   const CsvImportOptions& options = {});

}  // namespace clearstep
