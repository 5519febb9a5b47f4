// The HTML report: verdict banner, sections, paper anchors, figure contents, escaping of every
// input string (a link named <script>alert(1)</script>), self-containedness, the 3D view with
// and without three.js, and input errors.
#include <clearstep/reports/html_report.h>

#include "report_fixture.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <map>
#include <regex>

namespace clearstep::test {
namespace {

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

/** The document with the content of every <script> element removed (kept: the tags). */
std::string withoutScriptContent(const std::string& html) {
  std::string out;
  std::size_t at = 0;
  for (;;) {
    const std::size_t open = html.find("<script", at);
    if (open == std::string::npos) break;
    const std::size_t body = html.find('>', open);
    const std::size_t close = html.find("</script>", body);
    if (body == std::string::npos || close == std::string::npos) break;
    out += html.substr(at, body + 1 - at);
    at = close;
  }
  return out + html.substr(at);
}

ReportOptions withoutThree() {
  ReportOptions o;
  o.three_js_path = "/nonexistent/three.cjs";
  return o;
}

TEST(HtmlReport, BannerShowsTheVerdictInColourAndText) {
  const ReportFixture f = makeReportFixture();
  const struct {
    Verdict v;
    const char* text;
    const char* cls;
  } cases[] = {{Verdict::CertifiedSafe, "CERTIFIED SAFE", "banner safe"},
               {Verdict::Unsafe, "UNSAFE", "banner unsafe"},
               {Verdict::Unknown, "UNKNOWN", "banner unknown"}};
  for (const auto& c : cases) {
    VerificationReport r = f.report;
    r.verdict = c.v;
    const std::string html =
        reportToHtml({r, f.plan, f.model, f.profile, f.scene, "t", withoutThree()});
    const std::size_t banner =
        html.find(std::string("<div class=\"") + c.cls + "\" id=\"verdict\"");
    ASSERT_NE(banner, std::string::npos) << c.text;
    EXPECT_NE(html.find(std::string("<span class=\"verdict\">") + c.text + "</span>", banner),
              std::string::npos)
        << c.text;
    EXPECT_NE(html.find(std::string("data-verdict=\"") + toString(c.v) + "\""), std::string::npos);
    EXPECT_NE(html.find(std::string("<title>t — ") + c.text + "</title>"), std::string::npos);
  }
}

TEST(HtmlReport, HasEverySection) {
  const ReportFixture f = makeReportFixture();
  const std::string html =
      reportToHtml({f.report, f.plan, f.model, f.profile, f.scene, "t", withoutThree()});
  for (const char* id :
       {"facts", "anchors", "sagittal", "clearance", "balance", "joints", "violations", "cross",
        "exact", "view3d-section", "provenance", "violations-table", "sagittal-table",
        "exact-table", "versions-table", "settings-table", "hashes-table", "certified"})
    EXPECT_NE(html.find(std::string("id=\"") + id + "\""), std::string::npos) << id;
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(html.find("</html>"), std::string::npos);
}

TEST(HtmlReport, ParametersStandNextToThePapersAnchors) {
  const ReportFixture f = makeReportFixture();
  const std::string html =
      reportToHtml({f.report, f.plan, f.model, f.profile, f.scene, "t", withoutThree()});
  // Paper anchors.
  for (const char* anchor :
       {"242.1 mm", "50 × 150 mm box", "590 mm", "<td>0.1</td>", "<td>72 %</td>"})
    EXPECT_NE(html.find(anchor), std::string::npos) << anchor;
  // This plan: a 50 x 150 mm box (150 / 242.1 = 61.96 %), step 400 mm, waist 728 mm.
  EXPECT_NE(html.find("50 × 150 × 1000 mm"), std::string::npos);
  EXPECT_NE(html.find("h = 150.0 mm = 62.0 % of 242.1 mm"), std::string::npos);
  EXPECT_NE(html.find("<td>400.0 mm</td>"), std::string::npos);
  EXPECT_NE(html.find("728.0 mm (constant)"), std::string::npos);
  // Upper-body mass from the model, computed here independently: all links but the legs.
  double total = 0, legs = 0;
  for (const Link& l : f.model.links()) {
    total += l.inertial.mass;
    if (l.name.find("LEG_") != std::string::npos) legs += l.inertial.mass;
  }
  const std::string expected = [&] {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.1f %% of %.2f kg", 100 * (total - legs) / total, total);
    return std::string(buf);
  }();
  EXPECT_NE(html.find(expected), std::string::npos) << expected;
}

TEST(HtmlReport, SagittalFigureHasObstacleTrianglesAndLegsAtPhaseBoundaries) {
  const ReportFixture f = makeReportFixture();
  const std::string html =
      reportToHtml({f.report, f.plan, f.model, f.profile, f.scene, "t", withoutThree()});
  const std::size_t begin = html.find("<section id=\"sagittal\">");
  const std::size_t end = html.find("</section>", begin);
  ASSERT_NE(begin, std::string::npos);
  const std::string fig = html.substr(begin, end - begin);
  EXPECT_EQ(count(fig, "class=\"tri-front\""), f.plan.parameters->front_foot.size());
  EXPECT_EQ(count(fig, "class=\"tri-rear\""), f.plan.parameters->rear_foot.size());
  EXPECT_EQ(count(fig, "class=\"obstacle\""), f.scene.obstacles.size());
  // Phase boundaries 0, 0.5, 1, 1.5 and the end 2: two legs each.
  EXPECT_EQ(count(fig, "<title>legs at t = "), 5u);
  EXPECT_EQ(count(fig, "class=\"leg-key\""), 10u);
  // Two ankle paths, and the worst clearance (the collision, with its witness points).
  EXPECT_EQ(count(fig, "class=\"path\""), 2u);
  EXPECT_EQ(count(fig, "class=\"leg-worst\""), 2u);
  EXPECT_EQ(count(fig, "class=\"worst-point\""), 2u);
  EXPECT_NE(fig.find("worst obstacle collision: RLEG_LINK3 / obstacle signed distance -2.10 mm "
                     "(12.10 mm inside the margin) at t = 0.750 s"),
            std::string::npos);
}

TEST(HtmlReport, SagittalFigureMarksTheWorstObstacleClearanceNotASelfCollision) {
  // A self-collision further inside its margin than the obstacle collision: the sagittal
  // figure (legs against the obstacle) still marks the obstacle collision, while the summary's
  // least clearance names the self-collision.
  ReportFixture f = makeReportFixture();
  Violation self = f.report.undecided.front();
  self.signed_distance = -0.02;
  self.amount = 0.025;
  f.report.violations.push_back(self);
  const std::string html =
      reportToHtml({f.report, f.plan, f.model, f.profile, f.scene, "t", withoutThree()});
  const std::size_t begin = html.find("<section id=\"sagittal\">");
  const std::string fig = html.substr(begin, html.find("</section>", begin) - begin);
  EXPECT_NE(fig.find("worst obstacle collision: RLEG_LINK3 / obstacle"), std::string::npos);
  EXPECT_EQ(fig.find("RLEG_LINK2 / LLEG_LINK2"), std::string::npos);
  EXPECT_NE(html.find("<dt>least clearance</dt><dd>worst collision: RLEG_LINK2 / LLEG_LINK2 "
                      "signed distance -20.00 mm"),
            std::string::npos);
}

TEST(HtmlReport, ObstacleRectangleIsAtTheObstaclesPlaceInTheFigure) {
  // Metamorphic: moving the obstacle 0.1 m forward moves its rectangle by 0.1 m worth of
  // pixels, while nothing else changes.
  ReportFixture f = makeReportFixture();
  const auto rectOf = [&](const Scene& scene) {
    const std::string html =
        reportToHtml({f.report, f.plan, f.model, f.profile, scene, "t", withoutThree()});
    const std::smatch m = [&] {
      std::smatch s;
      static const std::regex re(
          "<rect x=\"([-0-9.]+)\" y=\"([-0-9.]+)\" width=\"([-0-9.]+)\" height=\"([-0-9.]+)\" "
          "class=\"obstacle\"/>");
      EXPECT_TRUE(std::regex_search(html, s, re));
      return s;
    }();
    return std::vector<double>{std::stod(m[1]), std::stod(m[2]), std::stod(m[3]), std::stod(m[4])};
  };
  const std::vector<double> r0 = rectOf(f.scene);
  Scene moved = f.scene;
  moved.obstacles[0].p_WC.x() += 0.02;  // stays inside the data range: same scale
  const std::vector<double> r1 = rectOf(moved);
  const double px_per_m = r0[2] / f.scene.obstacles[0].size.x();  // width / depth
  EXPECT_NEAR(r1[0] - r0[0], 0.02 * px_per_m, 0.02);
  EXPECT_NEAR(r1[1], r0[1], 1e-9);
  EXPECT_NEAR(r0[3] / px_per_m, f.scene.obstacles[0].size.z(), 1e-3);  // equal aspect
}

TEST(HtmlReport, ClearanceTableListsTheClosestPairsInOrder) {
  const ReportFixture f = makeReportFixture();
  const std::string html =
      reportToHtml({f.report, f.plan, f.model, f.profile, f.scene, "t", withoutThree()});
  // distance - margin: -12.1, -0.0001, 1.0, 21.2, 31.0 mm.
  const std::vector<std::string> order = {"RLEG_LINK3 / obstacle", "RLEG_LINK2 / LLEG_LINK2",
                                          "RLEG_LINK5 / floor", "RLEG_LINK5 / obstacle",
                                          "LLEG_LINK3 / obstacle"};
  const std::size_t section = html.find("<section id=\"clearance\">");
  std::size_t at = section;
  for (const std::string& p : order) {
    const std::size_t next = html.find("<td>" + p + "</td>", at);
    ASSERT_NE(next, std::string::npos) << p;
    at = next;
  }
  EXPECT_NE(html.find("class=\"margin-line\"", section), std::string::npos);
  EXPECT_EQ(
      count(html.substr(section, html.find("</section>", section) - section), "class=\"pair-min\""),
      5u);
}

TEST(HtmlReport, TablesCarryTheReportsNumbers) {
  const ReportFixture f = makeReportFixture();
  const std::string html =
      reportToHtml({f.report, f.plan, f.model, f.profile, f.scene, "t", withoutThree()});
  // Violations: time, parts, signed distance in mm, witness points.
  EXPECT_NE(html.find("<td>violation</td><td>obstacle</td><td>0.7500</td><td>RLEG_LINK3 / "
                      "obstacle</td><td>-2.100</td>"),
            std::string::npos);
  EXPECT_NE(html.find("(0.2620, -0.0800, 0.1480)"), std::string::npos);
  EXPECT_NE(html.find("<td>undecided</td><td>self-collision</td><td>1.2000</td>"),
            std::string::npos);
  // Cross-validation and exact counts.
  EXPECT_NE(html.find("<td>RLEG shank</td><td>1980</td><td>15</td><td>6</td><td>0</td>"),
            std::string::npos);
  EXPECT_NE(html.find("<td>12</td><td>11</td><td>1</td>"), std::string::npos);
  EXPECT_NE(html.find("t=0.750 RLEG_LINK3/obstacle: FCL 1e-7, CGAL touching"), std::string::npos);
  // Provenance.
  EXPECT_NE(html.find("<td>cgal</td><td><code>5.5.1</code></td>"), std::string::npos);
  EXPECT_NE(html.find("<td>self_margin_m</td><td><code>0.005</code></td>"), std::string::npos);
  EXPECT_NE(html.find("<b>certified:</b> collision: 5 pairs"), std::string::npos);
  EXPECT_NE(html.find("<b>sampled:</b> balance (CoM, ZMP): at samples"), std::string::npos);
  EXPECT_NE(html.find(f.report.mesh_hashes.begin()->second), std::string::npos);
}

TEST(HtmlReport, EveryInputStringIsEscaped) {
  FixtureNames names;
  names.waist = "<script>alert(1)</script>";
  names.chest_joint = "<img src=x onerror=alert(2)>";
  names.violation_detail = "</script><script>alert(3)</script>";
  ReportFixture f = makeReportFixture(names);
  f.report.summary = "<b>bold</b> & \"quoted\"";
  f.report.settings["<option>"] = "<value>";
  f.report.mesh_hashes[names.waist] = "<hash>";
  f.plan.generator = "<iframe src=x>";
  f.scene.obstacles[0].name = "<svg onload=alert(4)>";
  for (const bool three : {false, true}) {
    ReportOptions options;
    if (!three) options = withoutThree();
    const std::string html =
        reportToHtml({f.report, f.plan, f.model, f.profile, f.scene, "<title>&'\"", options});
    EXPECT_NE(html.find("&lt;script&gt;alert(1)&lt;/script&gt;"), std::string::npos);
    EXPECT_NE(html.find("&lt;img src=x onerror=alert(2)&gt;"), std::string::npos);
    EXPECT_NE(html.find("&lt;/script&gt;&lt;script&gt;alert(3)&lt;/script&gt;"), std::string::npos);
    EXPECT_NE(html.find("&lt;b&gt;bold&lt;/b&gt; &amp; &quot;quoted&quot;"), std::string::npos);
    EXPECT_NE(html.find("&lt;title&gt;&amp;&#39;&quot;"), std::string::npos);
    for (const char* raw : {"<script>alert", "<img", "<iframe", "<svg onload", "<option>",
                            "<value>", "<hash>", "<b>bold", "<title>&'\""})
      EXPECT_EQ(html.find(raw), std::string::npos) << raw << (three ? " (with three.js)" : "");
    // Only the report's own script elements: the 3D data, three.js and the viewer.
    EXPECT_EQ(count(html, "<script"), three && !findThreeJs().empty() ? 3u : 0u);
    EXPECT_EQ(count(html, "</script>"), count(html, "<script"));
  }
}

TEST(HtmlReport, IsSelfContained) {
  const ReportFixture f = makeReportFixture();
  for (const bool three : {false, true}) {
    const std::string html = reportToHtml({f.report, f.plan, f.model, f.profile, f.scene, "t",
                                           three ? ReportOptions{} : withoutThree()});
    const std::string outside = withoutScriptContent(html);
    for (const char* external : {"http://", "https://", "//cdn", " src=", "<link", "<img",
                                 "<iframe", "@import", "url(", "<object", "<embed"})
      EXPECT_EQ(outside.find(external), std::string::npos) << external;
    EXPECT_EQ(count(html, "<script src"), 0u);
    // Content-Security-Policy forbids any fetch even if something slipped through.
    EXPECT_NE(html.find("default-src 'none'"), std::string::npos);
  }
}

TEST(HtmlReport, ThreeDViewWithoutThreeJsSaysItIsUnavailable) {
  const ReportFixture f = makeReportFixture();
  const std::string html =
      reportToHtml({f.report, f.plan, f.model, f.profile, f.scene, "t", withoutThree()});
  EXPECT_NE(html.find("3D view unavailable: three.js was not found"), std::string::npos);
  EXPECT_NE(html.find("/nonexistent/three.cjs is not readable"), std::string::npos);
  EXPECT_EQ(html.find("scene3d-data"), std::string::npos);
  ReportOptions off;
  off.embed_3d = false;
  EXPECT_NE(reportToHtml({f.report, f.plan, f.model, f.profile, f.scene, "t", off})
                .find("3D view disabled"),
            std::string::npos);
}

TEST(HtmlReport, ThreeDViewEmbedsMeshesOncePerLinkAndPosesPerFrame) {
  const std::string three = findThreeJs();
  if (three.empty())
    GTEST_SKIP() << "SKIPPED: three.js not installed (bash .ci/install-deps installs it)";
  const ReportFixture f = makeReportFixture();
  const std::string html = reportToHtml({f.report, f.plan, f.model, f.profile, f.scene, "t"});
  const std::size_t a = html.find("<script type=\"application/json\" id=\"scene3d-data\">");
  ASSERT_NE(a, std::string::npos);
  const std::size_t b = html.find('>', a) + 1;
  const nlohmann::json data = nlohmann::json::parse(html.substr(b, html.find("</script>", b) - b));
  std::size_t with_meshes = 0;
  for (const Link& l : f.model.links()) with_meshes += !l.collision.empty();
  ASSERT_EQ(data["links"].size(), with_meshes);
  // Base64 sizes: 3 floats per vertex and 3 uint32 per triangle; box meshes: 8 or 24 vertices.
  for (const auto& l : data["links"]) {
    const Link& link = f.model.links()[static_cast<std::size_t>(f.model.linkIndex(l["name"]))];
    const TriangleMesh& m = *link.collision.front().mesh;
    EXPECT_EQ(l["positions"].get<std::string>().size(), (m.vertices.size() * 12 + 2) / 3 * 4);
    EXPECT_EQ(l["indices"].get<std::string>().size(), (m.triangles.size() * 12 + 2) / 3 * 4);
  }
  // Frames every 20 ms over 2 s (101) plus the worst instant 0.75 s, which is the start frame.
  const auto& t = data["t"];
  EXPECT_EQ(t.size(), 102u);
  EXPECT_EQ(data["poses"].get<std::string>().size(), (t.size() * with_meshes * 28 + 2) / 3 * 4);
  EXPECT_DOUBLE_EQ(t[data["start"].get<std::size_t>()].get<double>(), 0.75);
  // Highlights: the worst violation's link, the undecided pair; the others plain.
  std::map<std::string, std::string> h;
  for (const auto& l : data["links"]) h[l["name"]] = l["highlight"];
  EXPECT_EQ(h["RLEG_LINK3"], "worst");
  EXPECT_EQ(h["RLEG_LINK2"], "undecided");
  EXPECT_EQ(h["LLEG_LINK2"], "undecided");
  EXPECT_EQ(h["RLEG_LINK5"], "none");
  EXPECT_NE(html.find("var THREE = (function () {"), std::string::npos);
}

TEST(HtmlReport, InputErrorsThrowNamingTheFunction) {
  const ReportFixture f = makeReportFixture();
  const auto expectThrow = [&](const ReportInput& in, const std::string& part) {
    try {
      reportToHtml(in);
      FAIL() << "expected an exception (" << part << ")";
    } catch (const std::invalid_argument& e) {
      const std::string m = e.what();
      EXPECT_EQ(m.rfind("reportToHtml(): ", 0), 0u) << m;
      EXPECT_NE(m.find(part), std::string::npos) << m;
    }
  };
  ReportOptions bad;
  bad.animation_period_s = 0;
  expectThrow({f.report, f.plan, f.model, f.profile, f.scene, "t", bad}, "animation_period_s");
  bad = ReportOptions{};
  bad.plot_period_s = std::nan("");
  expectThrow({f.report, f.plan, f.model, f.profile, f.scene, "t", bad}, "plot_period_s");
  // A plan moving a joint the model does not have.
  std::vector<std::string> names = f.plan.jointNames();
  names[0] = "NO_SUCH_JOINT";
  const Plan alien("report_biped", names, f.plan.waypoints(), f.plan.support());
  expectThrow({f.report, alien, f.model, f.profile, f.scene}, "NO_SUCH_JOINT");
}

}  // namespace
}  // namespace clearstep::test
