// Verification results as JUnit XML: one test case per scenario.
#include <clearstep/reports/junit_report.h>

#include "text_format.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace clearstep {

namespace {

using reports_detail::escapeXml;
using reports_detail::formatFixed;
using reports_detail::formatNumber;

bool isCollision(CheckKind k) {
  return k == CheckKind::Obstacle || k == CheckKind::SelfCollision || k == CheckKind::Floor;
}

std::string parts(const Violation& v) { return v.a + (v.b.empty() ? "" : " / " + v.b); }

/** "RLEG_LINK3 / obstacle (obstacle) at t = 3.412 s: depth 2.100 mm (signed distance ...)". */
std::string describe(const Violation& v) {
  std::string s = parts(v) + " (" + toString(v.kind) + ") at t = " + formatFixed(v.t, 4) + " s: ";
  if (isCollision(v.kind)) {
    if (v.signed_distance < 0)
      s += "depth " + formatFixed(-v.signed_distance * 1000, 4) + " mm";
    else
      s += "distance " + formatFixed(v.signed_distance * 1000, 4) + " mm";
    s += " (signed distance " + formatNumber(v.signed_distance) + " m";
    if (v.amount != 0) s += ", " + formatFixed(v.amount * 1000, 4) + " mm inside the margin";
    s += v.decided_exactly ? ", decided exactly)" : ")";
  } else {
    s += "beyond the limit by " + formatNumber(v.amount);
  }
  if (!v.detail.empty()) s += " [" + v.detail + "]";
  return s;
}

std::string timeAttr(double seconds) { return formatFixed(seconds, 3); }

}  // namespace

std::string junitMessage(const VerificationReport& r) {
  switch (r.verdict) {
    case Verdict::CertifiedSafe:
      return {};
    case Verdict::Unsafe: {
      std::string m = "unsafe: ";
      if (r.worst_violation)
        m += "worst " + describe(*r.worst_violation);
      else if (!r.violations.empty())
        m += describe(r.violations.front());
      else
        m += r.summary;
      if (r.violations.size() > 1) m += " (" + std::to_string(r.violations.size()) + " violations)";
      return m;
    }
    case Verdict::Unknown: {
      std::string m = "unknown (could not certify): " + r.summary;
      if (!r.undecided.empty()) m += "; first undecided: " + describe(r.undecided.front());
      return m;
    }
  }
  return r.summary;
}

std::string junitXml(const std::string& suite_name, const std::vector<JunitCase>& cases) {
  std::size_t failures = 0, errors = 0;
  double total = 0;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const JunitCase& c = cases[i];
    if (c.name.empty())
      throw std::invalid_argument("junitXml(): case " + std::to_string(i) + " has an empty name");
    if (!std::isfinite(c.time_s) || c.time_s < 0)
      throw std::invalid_argument("junitXml(): case '" + c.name + "' has time " +
                                  formatNumber(c.time_s) + " s; it must be finite and >= 0");
    const Verdict v = c.report.get().verdict;
    failures += v == Verdict::Unsafe;
    errors += v == Verdict::Unknown;
    total += c.time_s;
  }
  const std::string suite = escapeXml(suite_name);
  const std::string counts = " tests=\"" + std::to_string(cases.size()) + "\" failures=\"" +
                             std::to_string(failures) + "\" errors=\"" + std::to_string(errors) +
                             "\"";
  std::string x = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  x += "<testsuites name=\"" + suite + "\"" + counts + " time=\"" + timeAttr(total) + "\">\n";
  x += "  <testsuite name=\"" + suite + "\"" + counts + " skipped=\"0\" time=\"" + timeAttr(total) +
       "\">\n";
  for (const JunitCase& c : cases) {
    const VerificationReport& r = c.report.get();
    x += "    <testcase name=\"" + escapeXml(c.name) + "\" classname=\"clearstep.verify\" time=\"" +
         timeAttr(c.time_s) + "\">\n";
    x += "      <properties>\n";
    x +=
        "        <property name=\"verdict\" value=\"" + std::string(toString(r.verdict)) + "\"/>\n";
    x += "        <property name=\"certified_fraction\" value=\"" +
         formatNumber(r.certified_fraction) + "\"/>\n";
    x += "        <property name=\"duration_s\" value=\"" + formatNumber(r.duration) + "\"/>\n";
    x += "        <property name=\"pairs\" value=\"" + std::to_string(r.pairs.size()) + "\"/>\n";
    x += "      </properties>\n";
    if (r.verdict == Verdict::Unsafe) {
      std::string body;
      for (const Violation& v : r.violations) body += describe(v) + "\n";
      x += "      <failure type=\"unsafe\" message=\"" + escapeXml(junitMessage(r)) + "\">" +
           escapeXml(body) + "</failure>\n";
    } else if (r.verdict == Verdict::Unknown) {
      std::string body;
      for (const Violation& v : r.undecided) body += describe(v) + "\n";
      x += "      <error type=\"unknown\" message=\"" + escapeXml(junitMessage(r)) + "\">" +
           escapeXml(body) + "</error>\n";
    }
    x += "      <system-out>" + escapeXml(std::string(toString(r.verdict)) + ": " + r.summary) +
         "</system-out>\n";
    x += "    </testcase>\n";
  }
  x += "  </testsuite>\n</testsuites>\n";
  return x;
}

}  // namespace clearstep
