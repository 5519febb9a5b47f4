// All report files of one verification run, written into a directory.
#include <clearstep/reports/report_directory.h>

#include <clearstep/geometry/atomic_file.h>
#include <clearstep/reports/csv_report.h>
#include <clearstep/reports/html_report.h>
#include <clearstep/reports/json_report.h>
#include <clearstep/reports/junit_report.h>

#include "html_sections.h"

#include <filesystem>
#include <stdexcept>
#include <system_error>
#include <utility>

namespace clearstep {

ReportFiles writeReportDirectory(const std::string& dir, const ReportInput& input) {
  if (dir.empty()) throw std::invalid_argument("writeReportDirectory(): the directory is empty");
  // Everything is produced first: an input error leaves an existing report untouched.
  std::string three_js;
  const std::string html = reports_detail::renderHtml(input, &three_js);
  std::vector<std::pair<std::string, std::string>> files = {
      {"index.html", html},
      {"samples.csv", samplesCsv(input.report, input.plan)},
      {"pairs.csv", pairsCsv(input.report)},
      {"violations.csv", violationsCsv(input.report)},
      {"report.json", reportToJson(input.report)},
      {"junit.xml", junitXml("clearstep", {JunitCase{input.title, input.report, 0.0}})}};
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw std::runtime_error("writeReportDirectory(): cannot create directory '" + dir + "'" +
                             (ec ? ": " + ec.message() : std::string()));
  ReportFiles written;
  for (const auto& [name, text] : files) {
    const std::string path = (std::filesystem::path(dir) / name).string();
    writeFileAtomically(path, text, "writeReportDirectory");
    written.paths.push_back(path);
  }
  written.three_js = three_js;
  return written;
}

}  // namespace clearstep
