// The CSV writers: golden files compared field by field, the text parses back (RFC 4180) to
// the report's values, nearest-clearance selection against a brute-force search, quoting, and
// '.' decimals under a locale with a decimal comma.
#include <clearstep/reports/csv_report.h>

#include "csv_reader.h"
#include "report_fixture.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <locale>
#include <map>

namespace clearstep::test {
namespace {

/** Parses a CSV field as a number: "inf", "-inf", "nan" and decimal text; nothing else. */
bool asNumber(const std::string& s, double* v) {
  if (s.empty()) return false;
  if (s == "inf" || s == "-inf" || s == "nan") {
    *v = s == "nan" ? std::nan("") : (s == "inf" ? HUGE_VAL : -HUGE_VAL);
    return true;
  }
  if (s.find_first_not_of("0123456789+-.eE") != std::string::npos) return false;
  char* end = nullptr;
  *v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size();
}

/** Field-by-field comparison with a golden file. Numbers: |a - b| <= 1e-12 max(1, |b|) (the
 *  writer prints shortest round-trip forms, so equal doubles print equal; the tolerance only
 *  absorbs a different libm in sin() of the fixture); other fields: exactly equal. */
void expectMatchesGolden(const std::string& actual, const std::string& golden_name) {
  const std::string path = goldenPath(golden_name);
  if (updateGolden()) {
    writeText(path, actual);
    GTEST_SKIP() << "rewrote " << path << ": review it by hand before committing";
  }
  const std::vector<CsvRow> got = parseCsv(actual), want = parseCsv(readText(path));
  ASSERT_FALSE(want.empty()) << "missing golden file " << path;
  ASSERT_EQ(got.size(), want.size()) << golden_name;
  for (std::size_t r = 0; r < want.size(); ++r) {
    ASSERT_EQ(got[r].size(), want[r].size()) << golden_name << " row " << r;
    for (std::size_t c = 0; c < want[r].size(); ++c) {
      double a = 0, b = 0;
      const std::string where = golden_name + " row " + std::to_string(r) + " column " +
                                want[0][c] + ": got '" + got[r][c] + "', want '" + want[r][c] + "'";
      if (r > 0 && asNumber(want[r][c], &b) && asNumber(got[r][c], &a)) {
        if (std::isnan(b))
          EXPECT_TRUE(std::isnan(a)) << where;
        else if (std::isinf(b))
          EXPECT_EQ(a, b) << where;
        else
          EXPECT_LE(std::abs(a - b), 1e-12 * std::max(1.0, std::abs(b))) << where;
      } else {
        EXPECT_EQ(got[r][c], want[r][c]) << where;
      }
    }
  }
}

std::map<std::string, std::size_t> columns(const CsvRow& header) {
  std::map<std::string, std::size_t> c;
  for (std::size_t i = 0; i < header.size(); ++i) c[header[i]] = i;
  return c;
}

double num(const std::string& s) {
  double v = 0;
  EXPECT_TRUE(asNumber(s, &v)) << "not a number: '" << s << "'";
  return v;
}

TEST(CsvReport, SamplesMatchGolden) {
  const ReportFixture f = makeReportFixture();
  expectMatchesGolden(samplesCsv(f.report, f.plan), "samples.csv");
}

TEST(CsvReport, PairsMatchGolden) {
  const ReportFixture f = makeReportFixture();
  expectMatchesGolden(pairsCsv(f.report), "pairs.csv");
}

TEST(CsvReport, ViolationsMatchGolden) {
  const ReportFixture f = makeReportFixture();
  expectMatchesGolden(violationsCsv(f.report), "violations.csv");
}

TEST(CsvReport, HeadersAreTheDocumentedOnes) {
  const ReportFixture f = makeReportFixture();
  EXPECT_EQ(parseCsv(samplesCsv(f.report, f.plan)).front(),
            (CsvRow{"t_s", "phase", "stance_foot", "min_clearance_m", "clearance_t_s",
                    "clearance_a", "clearance_b", "com_x_m", "com_y_m", "zmp_x_m", "zmp_y_m",
                    "com_margin_m", "zmp_margin_m"}));
  EXPECT_EQ(parseCsv(pairsCsv(f.report)).front(),
            (CsvRow{"kind", "a", "b", "margin_m", "min_distance_m", "clearance_m", "t_min_s",
                    "certified_lower_bound_m", "certified_fraction", "checked_duration_s",
                    "queries", "violated", "undecided"}));
  EXPECT_EQ(
      parseCsv(violationsCsv(f.report)).front(),
      (CsvRow{
          "status",          "kind",     "t_s",      "a",        "b",          "signed_distance_m",
          "amount",          "p_WA_x_m", "p_WA_y_m", "p_WA_z_m", "p_WB_x_m",   "p_WB_y_m",
          "p_WB_z_m",        "normal_x", "normal_y", "normal_z", "triangle_a", "triangle_b",
          "decided_exactly", "detail"}));
}

TEST(CsvReport, RecordsEndWithCrlfAndHaveEqualFieldCounts) {
  const ReportFixture f = makeReportFixture();
  for (const std::string& text :
       {samplesCsv(f.report, f.plan), pairsCsv(f.report), violationsCsv(f.report)}) {
    ASSERT_GE(text.size(), 2u);
    EXPECT_EQ(text.substr(text.size() - 2), "\r\n");
    for (std::size_t i = 0; i < text.size(); ++i)
      if (text[i] == '\n') {
        EXPECT_EQ(text[i - 1], '\r') << "bare LF at byte " << i;
      }
    const std::vector<CsvRow> rows = parseCsv(text);
    for (const CsvRow& r : rows) EXPECT_EQ(r.size(), rows.front().size());
  }
}

TEST(CsvReport, PairsParseBackToTheReportValuesExactly) {
  const ReportFixture f = makeReportFixture();
  const std::vector<CsvRow> rows = parseCsv(pairsCsv(f.report));
  ASSERT_EQ(rows.size(), f.report.pairs.size() + 1);
  auto c = columns(rows.front());
  for (std::size_t i = 0; i < f.report.pairs.size(); ++i) {
    const PairResult& p = f.report.pairs[i];
    const CsvRow& r = rows[i + 1];
    EXPECT_EQ(r[c["kind"]], toString(p.kind));
    EXPECT_EQ(r[c["a"]], p.a);
    EXPECT_EQ(r[c["b"]], p.b);
    EXPECT_EQ(num(r[c["margin_m"]]), p.margin);  // shortest round-trip: exact
    EXPECT_EQ(num(r[c["min_distance_m"]]), p.min_distance);
    EXPECT_EQ(num(r[c["clearance_m"]]), p.min_distance - p.margin);
    EXPECT_EQ(num(r[c["t_min_s"]]), p.t_min);
    EXPECT_EQ(num(r[c["certified_lower_bound_m"]]), p.certified_lower_bound);
    EXPECT_EQ(num(r[c["certified_fraction"]]), p.certified_fraction);
    EXPECT_EQ(num(r[c["queries"]]), static_cast<double>(p.queries));
    EXPECT_EQ(r[c["violated"]], p.violated ? "true" : "false");
    EXPECT_EQ(r[c["undecided"]], p.undecided ? "true" : "false");
  }
}

TEST(CsvReport, ViolationsParseBackIncludingQuotedDetail) {
  FixtureNames names;
  names.violation_detail = "a, b \"quoted\"\r\nsecond line, and a trailing space ";
  const ReportFixture f = makeReportFixture(names);
  const std::vector<CsvRow> rows = parseCsv(violationsCsv(f.report));
  ASSERT_EQ(rows.size(), 1 + f.report.violations.size() + f.report.undecided.size());
  auto c = columns(rows.front());
  const Violation& v = f.report.violations.front();
  const CsvRow& r = rows[1];
  EXPECT_EQ(r[c["status"]], "violation");
  EXPECT_EQ(r[c["detail"]], names.violation_detail);
  EXPECT_EQ(num(r[c["t_s"]]), v.t);
  EXPECT_EQ(num(r[c["signed_distance_m"]]), v.signed_distance);
  EXPECT_EQ(num(r[c["p_WA_z_m"]]), v.p_WA.z());
  EXPECT_EQ(num(r[c["p_WB_z_m"]]), v.p_WB.z());
  EXPECT_EQ(num(r[c["normal_z"]]), v.normal.z());
  EXPECT_EQ(r[c["triangle_a"]], "4");
  EXPECT_EQ(r[c["decided_exactly"]], "true");
  EXPECT_EQ(rows.back()[c["status"]], "undecided");
  EXPECT_EQ(rows.back()[c["a"]], f.report.undecided.front().a);
}

TEST(CsvReport, SamplesTakeTheNearestClearanceSampleTiesToTheEarlier) {
  const ReportFixture f = makeReportFixture();
  const std::vector<CsvRow> rows = parseCsv(samplesCsv(f.report, f.plan));
  ASSERT_EQ(rows.size(), f.report.balance.size() + 1);
  auto c = columns(rows.front());
  bool saw_tie = false;
  for (std::size_t i = 0; i < f.report.balance.size(); ++i) {
    const BalanceSample& b = f.report.balance[i];
    const CsvRow& r = rows[i + 1];
    EXPECT_EQ(num(r[c["t_s"]]), b.t);
    // Brute force: the clearance sample with the smallest |t - t_c|, the first one on a tie.
    std::size_t best = 0;
    for (std::size_t k = 1; k < f.report.clearance.size(); ++k)
      if (std::abs(f.report.clearance[k].t - b.t) < std::abs(f.report.clearance[best].t - b.t))
        best = k;
    const ClearanceSample& cs = f.report.clearance[best];
    if (best + 1 < f.report.clearance.size() &&
        std::abs(f.report.clearance[best + 1].t - b.t) == std::abs(cs.t - b.t))
      saw_tie = true;
    EXPECT_EQ(num(r[c["clearance_t_s"]]), cs.t) << "t = " << b.t;
    EXPECT_EQ(num(r[c["min_clearance_m"]]), cs.clearance);
    EXPECT_EQ(r[c["clearance_a"]], cs.a);
    EXPECT_EQ(r[c["clearance_b"]], cs.b);
    // Phase and stance foot from the plan's support intervals.
    const SupportInterval& s = f.plan.support()[f.plan.supportIndexAt(b.t)];
    EXPECT_EQ(r[c["phase"]], s.phase);
    EXPECT_EQ(r[c["stance_foot"]], s.support == Support::Left    ? "left"
                                   : s.support == Support::Right ? "right"
                                                                 : "both");
    EXPECT_EQ(num(r[c["com_x_m"]]), b.com_xy.x());
    EXPECT_EQ(num(r[c["zmp_y_m"]]), b.zmp_xy.y());
    EXPECT_EQ(num(r[c["com_margin_m"]]), b.com_margin);
    EXPECT_EQ(num(r[c["zmp_margin_m"]]), b.zmp_margin);
  }
  EXPECT_TRUE(saw_tie) << "the fixture is meant to contain a tie (t = 0.125 s)";
}

TEST(CsvReport, SamplesFallBackToClearanceRowsWithoutBalance) {
  ReportFixture f = makeReportFixture();
  f.report.balance.clear();
  const std::vector<CsvRow> rows = parseCsv(samplesCsv(f.report, f.plan));
  ASSERT_EQ(rows.size(), f.report.clearance.size() + 1);
  auto c = columns(rows.front());
  for (std::size_t i = 0; i < f.report.clearance.size(); ++i) {
    EXPECT_EQ(num(rows[i + 1][c["t_s"]]), f.report.clearance[i].t);
    EXPECT_EQ(rows[i + 1][c["com_x_m"]], "");
    EXPECT_EQ(rows[i + 1][c["zmp_margin_m"]], "");
  }
  f.report.clearance.clear();
  EXPECT_EQ(parseCsv(samplesCsv(f.report, f.plan)).size(), 1u);  // header only
}

TEST(CsvReport, NonFiniteNumbersAreWrittenAsWords) {
  ReportFixture f = makeReportFixture();
  f.report.pairs[0].min_distance = HUGE_VAL;
  f.report.pairs[0].certified_lower_bound = -HUGE_VAL;
  f.report.pairs[0].t_min = std::nan("");
  const std::vector<CsvRow> rows = parseCsv(pairsCsv(f.report));
  auto c = columns(rows.front());
  EXPECT_EQ(rows[1][c["min_distance_m"]], "inf");
  EXPECT_EQ(rows[1][c["certified_lower_bound_m"]], "-inf");
  EXPECT_EQ(rows[1][c["t_min_s"]], "nan");
}

/** A numpunct with a decimal comma and digit grouping, as de_DE has. */
struct CommaDecimal : std::numpunct<char> {
  char do_decimal_point() const override { return ','; }
  char do_thousands_sep() const override { return '.'; }
  std::string do_grouping() const override { return "\3"; }
};

TEST(CsvReport, DecimalPointIsADotWhateverTheGlobalLocale) {
  const ReportFixture f = makeReportFixture();
  const std::string s0 = samplesCsv(f.report, f.plan), p0 = pairsCsv(f.report),
                    v0 = violationsCsv(f.report);
  const std::locale previous =
      std::locale::global(std::locale(std::locale::classic(), new CommaDecimal));
  std::ostringstream probe;
  probe << 1234.5;
  const std::string s1 = samplesCsv(f.report, f.plan), p1 = pairsCsv(f.report),
                    v1 = violationsCsv(f.report);
  std::locale::global(previous);
  EXPECT_EQ(probe.str(), "1.234,5") << "the test locale is not in effect";
  EXPECT_EQ(s1, s0);
  EXPECT_EQ(p1, p0);
  EXPECT_EQ(v1, v0);
  EXPECT_NE(p0.find("0.01"), std::string::npos);
}

TEST(CsvReader, RejectsMalformedText) {
  EXPECT_THROW(parseCsv("a,\"b\r\n"), std::runtime_error);
  EXPECT_THROW(parseCsv("a,b\"c\r\n"), std::runtime_error);
  EXPECT_THROW(parseCsv("\"a\"b\r\n"), std::runtime_error);
  EXPECT_EQ(parseCsv("a,\"b,\"\"c\"\"\r\nd\",\r\n"),
            (std::vector<CsvRow>{{"a", "b,\"c\"\r\nd", ""}}));
}

}  // namespace
}  // namespace clearstep::test
