#pragma once
/** @file All report files of one verification run, written into a directory. */
#include <clearstep/reports/report_input.h>

#include <string>
#include <vector>

namespace clearstep {

/** What writeReportDirectory() wrote. */
struct ReportFiles {
  std::vector<std::string> paths;  ///< DIR/index.html, samples.csv, pairs.csv, violations.csv,
                                   ///< report.json, junit.xml, in that order
  std::string three_js;            ///< the three.js file inlined into index.html; empty if none
};

/** Writes DIR/index.html (reportToHtml), DIR/samples.csv, DIR/pairs.csv, DIR/violations.csv
 *  (csv_report.h), DIR/report.json (reportToJson) and DIR/junit.xml (one test case named after
 *  the title). Creates DIR when absent. Every file's content is produced before any is
 *  written, and each is written atomically (writeFileAtomically), so a failure never leaves a
 *  half-written file, and an input error leaves an existing report untouched.
 *  @throws std::invalid_argument as reportToHtml(), std::runtime_error
 *  ("writeReportDirectory(): ...") when DIR cannot be created or a file cannot be written. */
ReportFiles writeReportDirectory(const std::string& dir, const ReportInput& input);

}  // namespace clearstep
