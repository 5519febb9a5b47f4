// The HTML report in a real browser (headless Chromium): the screenshot is not blank and shows
// the verdict banner in its colour; the scripts run without errors; with playwright-core, no
// network request is made and the 3D view's slider and "Worst instant" button work.
// Skipped, visibly, when Chromium is not installed (.ci/install-deps installs it).
#include <clearstep/reports/html_report.h>
#include <clearstep/reports/report_directory.h>

#include "png_reader.h"
#include "report_fixture.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <set>
#include <sstream>

namespace clearstep::test {
namespace {

std::string chromium() {
  if (const char* env = std::getenv("CLEARSTEP_CHROMIUM"); env && *env) return env;
  for (const char* name : {"chromium", "chromium-browser", "google-chrome"}) {
    std::string path;
    if (runCommand(std::string("command -v ") + name, &path) == 0) {
      while (!path.empty() && (path.back() == '\n' || path.back() == '\r')) path.pop_back();
      return path;
    }
  }
  return {};
}

#define REQUIRE_CHROMIUM(exe)                                                           \
  const std::string exe = chromium();                                                   \
  if (exe.empty())                                                                      \
  GTEST_SKIP() << "SKIPPED: Chromium not found (Debian package chromium, installed by " \
                  ".ci/install-deps; or set CLEARSTEP_CHROMIUM)"

/** Headless Chromium with the flags of the brief, a fresh profile, and `extra` arguments. */
int runChromium(const std::string& exe, const std::string& extra, const std::string& url,
                std::string* output) {
  ScratchDir profile("chromium-profile");
  const std::string cmd = "timeout 180 '" + exe +
                          "' --headless --no-sandbox --disable-gpu --disable-quic --no-first-run "
                          "--disable-background-networking --disable-component-update "
                          "--disable-sync --enable-unsafe-swiftshader --hide-scrollbars "
                          "--user-data-dir='" +
                          profile.path().string() + "' " + extra + " '" + url + "'";
  return runCommand(cmd, output);
}

std::string fileUrl(const std::string& path) {
  return "file://" + std::filesystem::absolute(path).string();
}

struct Rgb {
  int r, g, b;
};

bool near(const std::array<std::uint8_t, 3>& p, Rgb c, int tol) {
  return std::abs(p[0] - c.r) <= tol && std::abs(p[1] - c.g) <= tol && std::abs(p[2] - c.b) <= tol;
}

/** Writes the report of `f` (with `verdict`) and returns its screenshot, 1280 x 1400. */
PngImage screenshot(const std::string& exe, const ReportFixture& f, Verdict verdict,
                    const ScratchDir& dir, const std::string& tag) {
  VerificationReport r = f.report;
  r.verdict = verdict;
  const std::string out = dir.file("report-" + tag);
  writeReportDirectory(out, {r, f.plan, f.model, f.profile, f.scene, "browser test " + tag});
  const std::string png = dir.file(tag + ".png");
  std::string log;
  const int rc = runChromium(exe, "--window-size=1280,1400 --screenshot='" + png + "'",
                             fileUrl(out + "/index.html"), &log);
  EXPECT_EQ(rc, 0) << log;
  EXPECT_TRUE(std::filesystem::exists(png)) << log;
  if (const char* keep = std::getenv("CLEARSTEP_REPORT_EXAMPLE_DIR")) {
    std::filesystem::create_directories(keep);
    std::filesystem::copy_file(png, std::string(keep) + "/screenshot-" + tag + ".png",
                               std::filesystem::copy_options::overwrite_existing);
  }
  return readPng(png);
}

TEST(Browser, ScreenshotIsNotBlankAndShowsTheVerdictBanner) {
  REQUIRE_CHROMIUM(exe);
  const ReportFixture f = makeReportFixture();
  ScratchDir dir("browser");
  const PngImage unsafe = screenshot(exe, f, Verdict::Unsafe, dir, "unsafe");
  ASSERT_EQ(unsafe.width, 1280u);
  ASSERT_EQ(unsafe.height, 1400u);
  // The banner across the top in the verdict's colour (CSS: unsafe #b3261e).
  for (std::uint32_t x : {5u, 640u, 1270u})
    EXPECT_TRUE(near(unsafe.at(x, 4), {0xb3, 0x26, 0x1e}, 4)) << "x = " << x;
  // Not blank: many colours (text, plots), and much of the page differs from the background.
  std::set<std::uint32_t> colours;
  std::size_t non_background = 0;
  for (const auto& p : unsafe.rgb) {
    colours.insert((std::uint32_t{p[0]} << 16) | (std::uint32_t{p[1]} << 8) | p[2]);
    non_background += !near(p, {0xfb, 0xfc, 0xfd}, 2);
  }
  EXPECT_GT(colours.size(), 100u);
  EXPECT_GT(static_cast<double>(non_background) / static_cast<double>(unsafe.rgb.size()), 0.1);
  // The same report with another verdict: the banner changes colour (CSS: safe #1b7f3b).
  const PngImage safe = screenshot(exe, f, Verdict::CertifiedSafe, dir, "safe");
  EXPECT_TRUE(near(safe.at(640, 4), {0x1b, 0x7f, 0x3b}, 4));
}

TEST(Browser, ScriptsRunWithoutErrors) {
  REQUIRE_CHROMIUM(exe);
  const ReportFixture f = makeReportFixture();
  ScratchDir dir("dom");
  writeReportDirectory(dir.file("r"), {f.report, f.plan, f.model, f.profile, f.scene});
  std::string out;
  ASSERT_EQ(runChromium(exe, "--enable-logging=stderr --v=0 --dump-dom",
                        fileUrl(dir.file("r/index.html")), &out),
            0)
      << out;
  const bool three = !findThreeJs().empty();
  const std::size_t at = out.find("<body data-view3d=\"");
  ASSERT_NE(at, std::string::npos) << out.substr(0, 2000);
  const std::string status = out.substr(at + 19, out.find('"', at + 19) - (at + 19));
  if (three)
    EXPECT_TRUE(status == "ok" || status == "no-webgl")
        << status;  // no-webgl: no GPU nor SwiftShader
  else
    EXPECT_EQ(status, "unavailable");
  // Console messages are logged as "INFO:CONSOLE(...)] \"text\"": no uncaught exception.
  std::istringstream lines(out);
  for (std::string line; std::getline(lines, line);)
    if (line.find(":CONSOLE") != std::string::npos) {
      EXPECT_EQ(line.find("Uncaught"), std::string::npos) << line;
      EXPECT_EQ(line.find("Error"), std::string::npos) << line;
    }
}

TEST(Browser, NoRequestsAndTheSliderWorks) {
  REQUIRE_CHROMIUM(exe);
  const std::string playwright = repoPath("reports/third_party/node_modules/playwright-core");
  if (!haveProgram("node") || !std::filesystem::exists(playwright + "/package.json"))
    GTEST_SKIP() << "SKIPPED: node or playwright-core not installed (bash .ci/install-deps)";
  if (findThreeJs().empty()) GTEST_SKIP() << "SKIPPED: three.js not installed";
  const ReportFixture f = makeReportFixture();
  ScratchDir dir("playwright");
  writeReportDirectory(dir.file("r"), {f.report, f.plan, f.model, f.profile, f.scene});
  std::string out;
  const int rc =
      runCommand("timeout 240 node '" + repoPath("tests/reports/browser_check.js") + "' '" +
                     playwright + "' '" + exe + "' '" + fileUrl(dir.file("r/index.html")) + "'",
                 &out);
  ASSERT_EQ(rc, 0) << out;
  const nlohmann::json r = nlohmann::json::parse(out.substr(out.rfind("{\"errors\"")));
  EXPECT_TRUE(r["errors"].empty()) << r["errors"].dump();
  EXPECT_TRUE(r["requests"].empty()) << r["requests"].dump();
  const std::string status = r["view3d"];
  ASSERT_TRUE(status == "ok" || status == "no-webgl") << status << ": " << r["message"];
  if (status != "ok") GTEST_SKIP() << "SKIPPED the slider part: " << r["message"];
  // The view starts at the worst instant (0.75 s), the slider moves it, the button returns.
  EXPECT_EQ(r["sliderValue"], r["startFrame"]);
  EXPECT_NE(r["startLabel"].get<std::string>().find("t = 0.750 s"), std::string::npos)
      << r["startLabel"];
  EXPECT_NE(r["startLabel"].get<std::string>().find("worst violation"), std::string::npos);
  EXPECT_EQ(r["frameAfterSlide"], "0");
  EXPECT_NE(r["labelAfterSlide"].get<std::string>().find("t = 0.000 s, approach"),
            std::string::npos)
      << r["labelAfterSlide"];
  EXPECT_TRUE(r["canvasChanged"].get<bool>()) << "the robot did not move on the canvas";
  EXPECT_EQ(r["frameAfterFocus"], r["startFrame"]);
  EXPECT_TRUE(r["canvasRestored"].get<bool>());
}

}  // namespace
}  // namespace clearstep::test
