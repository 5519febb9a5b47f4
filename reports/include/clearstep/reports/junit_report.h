#pragma once
/** @file Verification results as JUnit XML, for CI systems: one test case per scenario.
 *
 * A CertifiedSafe report is a passing test case; Unsafe is a `<failure type="unsafe">` whose
 * message names the worst violation's pair, time and depth (or amount beyond a limit); Unknown
 * is an `<error type="unknown">` naming what could not be decided. The element text lists every
 * violation / undecided case, `<system-out>` holds the summary, and `<properties>` the verdict
 * and certified fraction. All text is XML-escaped. The structure is checked against
 * tests/data/reports/junit.xsd.
 */
#include <clearstep/verify/report.h>

#include <functional>
#include <string>
#include <vector>

namespace clearstep {

/** One scenario of a suite: a name and the report of its verify() run (referenced, so it must
 *  outlive the call). */
struct JunitCase {
  std::string name;  ///< e.g. "hrp2/box_50x150"
  std::reference_wrapper<const VerificationReport> report;
  double time_s = 0;  ///< wall time of the run, s (0: unknown)
};

/** A `<testsuites>` document with one `<testsuite name=suite_name>` holding one `<testcase>`
 *  per case, in order (classname "clearstep.verify").
 *  @throws std::invalid_argument ("junitXml(): ...") when a case name is empty or a time is
 *  negative or not finite. */
std::string junitXml(const std::string& suite_name, const std::vector<JunitCase>& cases);

/** The failure (Unsafe) or error (Unknown) message of one report; empty when CertifiedSafe. */
std::string junitMessage(const VerificationReport& report);

}  // namespace clearstep
