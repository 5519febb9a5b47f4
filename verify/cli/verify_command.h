#pragma once
#include <clearstep/planner/plan.h>
#include <clearstep/reports/report_directory.h>
#include <clearstep/verify/report.h>
#include <clearstep/verify/verify.h>

#include <CLI/CLI.hpp>

#include <string>

namespace clearstep::cli {

/** The exit code of a verdict (DESIGN.md): 0 certified safe, 1 unsafe, 3 unknown. */
int exitCodeOf(Verdict verdict);

/** Registers every VerifyOptions field; `prefix` goes in front of the names that other commands
 *  use for their own options (margin, floor-tolerance, balance-margin), e.g. "verify-". */
void addVerifyOptions(CLI::App& cmd, VerifyOptions& options, const std::string& prefix);

/** The one-screen human summary of a report. */
void printVerifySummary(const VerificationReport& report, const Plan& plan, double seconds);

/** Writes the JSON report (when `json` is not empty) and the report directory (when
 *  `report_dir` is not empty), atomically, and says where. */
void writeVerifyOutputs(const VerificationReport& report, const ReportInput& input,
                        const std::string& json, const std::string& report_dir);

/** Registers `clearstep verify`; the callback stores its exit code in *exit_code. */
void addVerifyCommand(CLI::App& app, int* exit_code);

}  // namespace clearstep::cli
