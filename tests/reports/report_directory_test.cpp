// writeReportDirectory(): the six files, each equal to its writer's output, written atomically
// (an input error leaves an existing report untouched; no temporary file is left behind).
#include <clearstep/reports/csv_report.h>
#include <clearstep/reports/html_report.h>
#include <clearstep/reports/json_report.h>
#include <clearstep/reports/junit_report.h>
#include <clearstep/reports/report_directory.h>

#include "report_fixture.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <set>

namespace clearstep::test {
namespace {

const std::vector<std::string> kFiles = {"index.html",     "samples.csv", "pairs.csv",
                                         "violations.csv", "report.json", "junit.xml"};

TEST(ReportDirectory, WritesEveryFileWithItsWritersContent) {
  const ReportFixture f = makeReportFixture();
  ScratchDir dir("dir");
  const std::string out = dir.file("nested/report");  // created, with its parent
  const ReportInput in{f.report, f.plan, f.model, f.profile, f.scene, "fixture step-over"};
  const ReportFiles files = writeReportDirectory(out, in);
  ASSERT_EQ(files.paths.size(), kFiles.size());
  for (std::size_t i = 0; i < kFiles.size(); ++i)
    EXPECT_EQ(files.paths[i], (std::filesystem::path(out) / kFiles[i]).string());
  EXPECT_EQ(readText(out + "/index.html"), reportToHtml(in));
  EXPECT_EQ(readText(out + "/samples.csv"), samplesCsv(f.report, f.plan));
  EXPECT_EQ(readText(out + "/pairs.csv"), pairsCsv(f.report));
  EXPECT_EQ(readText(out + "/violations.csv"), violationsCsv(f.report));
  EXPECT_EQ(readText(out + "/report.json"), reportToJson(f.report));
  EXPECT_EQ(readText(out + "/junit.xml"),
            junitXml("clearstep", {JunitCase{"fixture step-over", f.report, 0.0}}));
  // Nothing else in the directory (no temporary file left behind).
  std::set<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(out))
    names.insert(e.path().filename().string());
  EXPECT_EQ(names, std::set<std::string>(kFiles.begin(), kFiles.end()));
  EXPECT_EQ(files.three_js.empty(),
            readText(out + "/index.html").find("id=\"scene3d-data\"") == std::string::npos);
  if (const char* keep = std::getenv("CLEARSTEP_REPORT_EXAMPLE_DIR"))
    writeReportDirectory(keep, in);  // for looking at by hand
}

TEST(ReportDirectory, InputErrorLeavesAnExistingReportUntouched) {
  const ReportFixture f = makeReportFixture();
  ScratchDir dir("keep");
  const ReportInput good{f.report, f.plan, f.model, f.profile, f.scene, "first"};
  writeReportDirectory(dir.path().string(), good);
  std::vector<std::string> before;
  for (const std::string& n : kFiles) before.push_back(readText(dir.file(n)));
  // A second report that changes every file but fails in the HTML writer (bad option).
  VerificationReport other = f.report;
  other.verdict = Verdict::CertifiedSafe;
  other.summary = "changed";
  ReportInput bad{other, f.plan, f.model, f.profile, f.scene, "second"};
  bad.options.plot_period_s = -1;
  try {
    writeReportDirectory(dir.path().string(), bad);
    FAIL() << "expected an exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("reportToHtml(): ", 0), 0u) << e.what();
  }
  for (std::size_t i = 0; i < kFiles.size(); ++i)
    EXPECT_EQ(readText(dir.file(kFiles[i])), before[i]) << kFiles[i];
  // The same report with a valid option replaces every file.
  bad.options.plot_period_s = 0.01;
  writeReportDirectory(dir.path().string(), bad);
  EXPECT_NE(readText(dir.file("report.json")), before[4]);
  EXPECT_NE(readText(dir.file("report.json")).find("\"changed\""), std::string::npos);
}

TEST(ReportDirectory, UnwritableDirectoryThrowsNamingIt) {
  const ReportFixture f = makeReportFixture();
  ScratchDir dir("file");
  writeText(dir.file("plain"), "a file, not a directory");
  const ReportInput in{f.report, f.plan, f.model, f.profile, f.scene};
  try {
    writeReportDirectory(dir.file("plain"), in);
    FAIL() << "expected an exception";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind("writeReportDirectory(): ", 0), 0u) << m;
    EXPECT_NE(m.find("plain"), std::string::npos) << m;
  }
  EXPECT_EQ(readText(dir.file("plain")), "a file, not a directory");
}

TEST(ReportDirectory, PlanForAnotherRobotIsRejected) {
  ReportFixture f = makeReportFixture();
  const RobotModel other("another_robot", std::vector<Link>(f.model.links()),
                         std::vector<Joint>(f.model.joints()));
  ScratchDir dir("robot");
  const ReportInput in{f.report, f.plan, other, f.profile, f.scene};
  try {
    writeReportDirectory(dir.path().string(), in);
    FAIL() << "expected an exception";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind("reportToHtml(): ", 0), 0u) << m;
    EXPECT_NE(m.find("another_robot"), std::string::npos) << m;
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

}  // namespace
}  // namespace clearstep::test
