#pragma once
/** @file Plan files: versioned JSON that round-trips exactly, and CSV import of plans made
 * elsewhere. Both formats are documented in planner/README.md.
 */
#include <clearstep/geometry/profile.h>
#include <clearstep/geometry/robot_model.h>
#include <clearstep/planner/plan.h>

#include <cstddef>
#include <cstdint>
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
 *  parsePlanJson(planToJson(p)) reproduces every number exactly; the one exception is the
 *  rotation of a `targets` pose, stored as a unit quaternion, which comes back within a few ulp).
 *  @throws std::invalid_argument ("planToJson(): obstacle_x: value nan is not finite ...") when
 *  the plan holds what the format cannot: a non-finite metadata number, an invalid obstacle, a
 *  FrameTrack whose time and pose counts differ or whose times do not increase strictly, a pose
 *  whose linear part is not a rotation, a string that is not valid UTF-8. */
std::string planToJson(const Plan& plan);

/** Parses plan JSON; `label` names the source in messages.
 *  @throws std::invalid_argument "parsePlanJson(): LABEL: FIELD-PATH: ..." naming the field
 *  (e.g. "waypoints[17].q[3]") and the value: not JSON, unknown schema version, unknown,
 *  duplicate, missing or mistyped field (a string or null where a number is required), a number
 *  beyond the double range (1e400), non-monotonic or repeated time, wrong joint count, a
 *  quaternion that is not unit, a limit exceeded; and whatever Plan() rejects. */
Plan parsePlanJson(const std::string& text, const std::string& label,
                   const PlanReadLimits& limits = {});

/** Reads a plan file. @throws std::runtime_error when it cannot be read; std::invalid_argument
 *  as parsePlanJson() (messages start "readPlan(): PATH: ") and when it exceeds
 *  limits.max_file_bytes. */
Plan readPlan(const std::string& path, const PlanReadLimits& limits = {});

/** Writes a plan file atomically: the text goes to "<path>.tmp-<random hex>" in the same
 *  directory, which is flushed to disk (fsync), closed and renamed over `path`; on any failure
 *  the temporary file is removed and an existing file at `path` is left untouched.
 *  @throws std::invalid_argument as planToJson() (before any file is touched);
 *  std::runtime_error ("writePlan(): PATH: cannot ...: REASON") when the file cannot be written. */
void writePlan(const Plan& plan, const std::string& path);

/** Options of the CSV import. */
struct CsvImportOptions {
  /** A foot is in contact when every sole corner is within this height of the floor, m. Used
   *  to infer the support intervals when the file has no `support` column. */
  double contact_tolerance = 1e-3;
  /** Refuse a row-to-row joint or base-coordinate jump larger than this (rad or m; for the base
   *  orientation, the rotation angle between rows, rad): such a plan is too coarse for the
   *  interpolation to stand for the motion. Must be > 0; +infinity disables the check. */
  double max_jump = 0.2;
  PlanReadLimits limits;
};

/** Imports a plan from CSV (format in planner/README.md): a header row, then one row per
 *  waypoint. Columns (any order, by name): `t` (s), `base_x`, `base_y`, `base_z` (m, base link
 *  origin in W), `base_qw`, `base_qx`, `base_qy`, `base_qz` (base orientation in W, unit within
 *  1e-6; normalised and made sign-continuous), one column per moving joint of `model` named as
 *  the joint (rad or m), and an optional `support` column ("double", "right", "left"). Decimal
 *  point only ("0,5" is refused: "decimal comma: the file must use '.' as the decimal
 *  separator"). Velocities at the waypoints are not read: they are monotone piecewise-cubic
 *  (Fritsch–Carlson) slopes, so that the interpolated motion never overshoots the samples.
 *  Without a `support` column, support is inferred from the four sole corners of each foot at
 *  each row (FK, profile sole frames and sizes, |z| <= contact_tolerance). The plan's joints
 *  are the model's moving joints in configuration order; generator = "csv import: PATH".
 *  @throws std::runtime_error when the file cannot be read; std::invalid_argument
 *  "importPlanCsv(): PATH: row R, column 'C': ..." (row = line number, header = 1) naming the
 *  value: ragged rows, unknown, fixed-joint, missing or duplicate columns, unparsable numbers,
 *  decimal commas, NaN/inf/out-of-range numbers, non-monotonic or repeated time, a quaternion
 *  that is not unit, jumps beyond max_jump, a row where neither foot is on the floor (when
 *  inferring), fewer than 2 rows, a limit exceeded, invalid options. */
Plan importPlanCsv(const std::string& path, const RobotModel& model, const RobotProfile& profile,
                   const CsvImportOptions& options = {});

}  // namespace clearstep
