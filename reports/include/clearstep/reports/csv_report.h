#pragma once
/** @file The report's tables as CSV (RFC 4180; columns documented in reports/README.md).
 *
 * Every file has a header row, then one record per line, CRLF line ends (RFC 4180), fields
 * quoted when they hold a comma, quote, CR, LF or leading/trailing space. Numbers are written
 * in their shortest round-trip decimal form with a '.' decimal point whatever the locale
 * (exponent notation where shorter, e.g. 1e-07), non-finite values as inf, -inf or nan; a
 * missing value is an empty field. Units are in the column names (_m, _s, ...).
 */
#include <clearstep/planner/plan.h>
#include <clearstep/verify/report.h>

#include <string>

namespace clearstep {

/** One row per report.balance sample (or, when there are none, per report.clearance sample):
 *  t_s, phase, stance_foot (right, left or both, from plan.support at t), the minimum
 *  clearance of the report.clearance sample *nearest* in time (ties: the earlier; its time in
 *  clearance_t_s, its pair in clearance_a/clearance_b; not interpolated: the minimum over pairs
 *  is not smooth and its pair changes), CoM and ZMP ground projections and their margins. */
std::string samplesCsv(const VerificationReport& report, const Plan& plan);

/** One row per checked pair (report.pairs, in order), with clearance_m = min_distance_m −
 *  margin_m. */
std::string pairsCsv(const VerificationReport& report);

/** One row per violation (status "violation") then per undecided case (status "undecided"),
 *  in report order, with witness points and normal. */
std::string violationsCsv(const VerificationReport& report);

}  // namespace clearstep
