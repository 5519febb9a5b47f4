// JUnit XML: well-formed and valid against tests/data/reports/junit.xsd (xmllint), one test
// case per scenario, Unsafe as <failure> naming pair, time and depth, Unknown as <error>,
// everything XML-escaped.
#include <clearstep/reports/junit_report.h>

#include "report_fixture.h"

#include <gtest/gtest.h>

namespace clearstep::test {
namespace {

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

/** xmllint on a document: 0 when well-formed (and valid against the XSD when `schema`). */
int xmllint(const std::string& xml, bool schema, std::string* output) {
  ScratchDir dir("junit");
  const std::string file = dir.file("junit.xml");
  writeText(file, xml);
  const std::string cmd = "xmllint --noout " +
                          (schema ? "--schema '" + goldenPath("junit.xsd") + "' " : std::string()) +
                          "'" + file + "'";
  return runCommand(cmd, output);
}

#define REQUIRE_XMLLINT()                                                                    \
  do {                                                                                       \
    if (!haveProgram("xmllint"))                                                             \
      GTEST_SKIP() << "SKIPPED: xmllint not found (Debian package libxml2-utils, installed " \
                      "by .ci/install-deps)";                                                \
  } while (0)

struct Suite {
  ReportFixture unsafe = makeReportFixture();
  VerificationReport safe = verdictOnly(Verdict::CertifiedSafe, "all 5 pairs certified");
  VerificationReport unknown =
      verdictOnly(Verdict::Unknown, "1 interval(s) could not be certified");
  Suite() { unknown.undecided = unsafe.report.undecided; }
  std::string xml() const {
    return junitXml("clearstep gate", {JunitCase{"hrp2/box_50x100", safe, 1.25},
                                       JunitCase{"hrp2/box_50x150", unsafe.report, 2.5},
                                       JunitCase{"hrp2/box_50x200", unknown, 0.0}});
  }
};

TEST(JunitReport, WellFormedAndValidAgainstTheXsd) {
  REQUIRE_XMLLINT();
  const std::string xml = Suite().xml();
  std::string out;
  EXPECT_EQ(xmllint(xml, false, &out), 0) << out << xml;
  EXPECT_EQ(xmllint(xml, true, &out), 0) << out << xml;
}

TEST(JunitReport, XsdCheckCanFail) {
  REQUIRE_XMLLINT();
  const std::string good = Suite().xml();
  std::string out;
  // A test case without a name is well-formed but not valid.
  std::string nameless = good;
  const std::size_t at = nameless.find("<testcase name=\"hrp2/box_50x100\"");
  ASSERT_NE(at, std::string::npos);
  nameless.replace(at, std::string("<testcase name=\"hrp2/box_50x100\"").size(), "<testcase");
  EXPECT_EQ(xmllint(nameless, false, &out), 0) << out;
  EXPECT_NE(xmllint(nameless, true, &out), 0) << "the XSD accepted a nameless test case";
  // Two outcomes in one test case are not valid either.
  std::string two = good;
  two.replace(two.find("<failure "), 0, "<error type=\"x\" message=\"y\"/>");
  EXPECT_NE(xmllint(two, true, &out), 0) << "the XSD accepted error and failure together";
  // An unescaped '<' is not even well-formed.
  EXPECT_NE(xmllint("<testsuites><a>1 < 2</a></testsuites>", false, &out), 0);
}

TEST(JunitReport, OneTestCasePerScenarioWithCounts) {
  const std::string xml = Suite().xml();
  EXPECT_EQ(count(xml, "<testcase "), 3u);
  EXPECT_EQ(count(xml, "<failure "), 1u);
  EXPECT_EQ(count(xml, "<error "), 1u);
  EXPECT_NE(xml.find("<testsuites name=\"clearstep gate\" tests=\"3\" failures=\"1\" errors=\"1\" "
                     "time=\"3.750\">"),
            std::string::npos)
      << xml;
  EXPECT_NE(xml.find("<testcase name=\"hrp2/box_50x150\" classname=\"clearstep.verify\" "
                     "time=\"2.500\">"),
            std::string::npos);
  EXPECT_NE(xml.find("<property name=\"verdict\" value=\"certified-safe\"/>"), std::string::npos);
}

TEST(JunitReport, FailureNamesPairTimeAndDepth) {
  const Suite s;
  const std::string m = junitMessage(s.unsafe.report);
  EXPECT_NE(m.find("RLEG_LINK3 / obstacle"), std::string::npos) << m;
  EXPECT_NE(m.find("t = 0.7500 s"), std::string::npos) << m;
  EXPECT_NE(m.find("depth 2.1000 mm"), std::string::npos) << m;
  EXPECT_NE(m.find("(2 violations)"), std::string::npos) << m;
  const std::string xml = s.xml();
  const std::size_t f = xml.find("<failure type=\"unsafe\" message=\"");
  ASSERT_NE(f, std::string::npos);
  EXPECT_NE(xml.find("depth 2.1000 mm", f), std::string::npos);
  // The body lists every violation, the joint one with its amount.
  EXPECT_NE(xml.find("LLEG_JOINT3 (joint-position) at t = 1.8000 s: beyond the limit by 0.012", f),
            std::string::npos)
      << xml;
}

TEST(JunitReport, UnknownIsAnErrorNamingTheUndecidedCase) {
  const Suite s;
  const std::string m = junitMessage(s.unknown);
  EXPECT_EQ(m.rfind("unknown (could not certify): ", 0), 0u) << m;
  EXPECT_NE(m.find("RLEG_LINK2 / LLEG_LINK2"), std::string::npos) << m;
  EXPECT_NE(s.xml().find("<error type=\"unknown\""), std::string::npos);
  EXPECT_EQ(junitMessage(s.safe), "");
}

TEST(JunitReport, TextIsEscaped) {
  REQUIRE_XMLLINT();
  VerificationReport r = verdictOnly(Verdict::Unsafe, "summary with <tag> & \"quotes\" and \x01");
  Violation v;
  v.kind = CheckKind::SelfCollision;
  v.a = "<script>alert(1)</script>";
  v.b = "b&c";
  v.t = 0.5;
  v.signed_distance = -0.001;
  r.violations = {v};
  r.worst_violation = v;
  const std::string xml = junitXml("suite 'x' <y>", {JunitCase{"name \"q\" <&>", r, 0.0}});
  EXPECT_EQ(xml.find("<script>"), std::string::npos);
  EXPECT_NE(xml.find("&lt;script&gt;alert(1)&lt;/script&gt; / b&amp;c"), std::string::npos) << xml;
  EXPECT_NE(xml.find("name=\"name &quot;q&quot; &lt;&amp;&gt;\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("suite &#39;x&#39; &lt;y&gt;"), std::string::npos) << xml;
  EXPECT_EQ(xml.find('\x01'), std::string::npos) << "control character not allowed in XML 1.0";
  std::string out;
  EXPECT_EQ(xmllint(xml, true, &out), 0) << out << xml;
}

TEST(JunitReport, RejectsEmptyNamesAndBadTimes) {
  const VerificationReport r = verdictOnly(Verdict::CertifiedSafe, "ok");
  for (const JunitCase& c :
       {JunitCase{"", r, 0.0}, JunitCase{"a", r, -1.0}, JunitCase{"a", r, std::nan("")}}) {
    try {
      junitXml("s", {c});
      FAIL() << "expected an exception";
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()).rfind("junitXml(): ", 0), 0u) << e.what();
    }
  }
}

TEST(JunitReport, EmptySuiteIsValid) {
  REQUIRE_XMLLINT();
  const std::string xml = junitXml("empty", {});
  EXPECT_NE(xml.find("tests=\"0\""), std::string::npos);
  std::string out;
  EXPECT_EQ(xmllint(xml, true, &out), 0) << out << xml;
}

}  // namespace
}  // namespace clearstep::test
