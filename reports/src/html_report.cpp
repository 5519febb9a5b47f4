// The self-contained HTML safety report: page, banner, tables; figures in html_figures.cpp and
// the 3D view in html_scene3d.cpp.
#include <clearstep/reports/html_report.h>

#include "html_sections.h"
#include "text_format.h"

#include <clearstep/geometry/kinematics.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace clearstep {

namespace {

using namespace reports_detail;

constexpr double kPi = 3.14159265358979323846;
constexpr std::size_t kMaxTableRows = 500;

std::string esc(const std::string& s) { return escapeXml(s); }
std::string mm(double metres, int decimals = 1) { return formatFixed(metres * 1000, decimals); }
std::string deg(double rad, int decimals = 1) { return formatFixed(rad * 180 / kPi, decimals); }

bool isCollision(CheckKind k) {
  return k == CheckKind::Obstacle || k == CheckKind::SelfCollision || k == CheckKind::Floor;
}

std::string parts(const Violation& v) { return v.b.empty() ? v.a : v.a + " / " + v.b; }

/** How far beyond the limit, in the unit of the check. */
std::string amountText(const Violation& v) {
  switch (v.kind) {
    case CheckKind::JointPosition:
      return formatFixed(v.amount, 5) + " rad";
    case CheckKind::JointVelocity:
      return formatFixed(v.amount, 5) + " rad/s";
    case CheckKind::Stance:
    case CheckKind::Kinematics:
      return formatNumber(v.amount) + " (m or rad: see detail)";
    default:
      return mm(v.amount, 3) + " mm";
  }
}

const char* kCss = R"CSS(
body { font-family: system-ui, -apple-system, "Segoe UI", Roboto, "DejaVu Sans", sans-serif;
       margin: 0; color: #1d232a; background: #fbfcfd; }
main { max-width: 1180px; margin: 0 auto; padding: 0 20px 40px; }
h1 { font-size: 1.5em; margin: 18px 0 6px; }
h2 { font-size: 1.2em; margin: 28px 0 8px; border-bottom: 1px solid #d6dbe0; padding-bottom: 4px; }
nav a { margin-right: 12px; font-size: 0.9em; }
.banner { padding: 16px 20px; color: #fff; font-size: 1.1em; }
.banner .verdict { font-size: 1.9em; font-weight: 700; letter-spacing: 0.04em; display: block; }
.banner.safe { background: #1b7f3b; } .banner.unsafe { background: #b3261e; }
.banner.unknown { background: #9a5b00; }
table.data { border-collapse: collapse; font-size: 0.86em; margin: 6px 0 10px; }
table.data th, table.data td { border: 1px solid #d6dbe0; padding: 3px 7px; text-align: left;
                               vertical-align: top; }
table.data th { background: #eef1f4; }
table.data td.num { text-align: right; font-variant-numeric: tabular-nums; }
tr.bad td { background: #fde8e6; } tr.unk td { background: #fff3d6; }
.note { color: #4a5560; font-size: 0.88em; } .notice { background: #fff3d6; padding: 8px 12px; }
figure { margin: 8px 0 16px; } figcaption { font-size: 0.85em; color: #4a5560; max-width: 1000px; }
.swatch { display: inline-block; width: 12px; height: 12px; margin-right: 4px;
          vertical-align: middle; border-radius: 2px; }
svg.plot { background: #fff; display: block; }
svg .grid { stroke: #e6e9ec; stroke-width: 1; } svg .frame { fill: none; stroke: #8a949e; }
svg .tick { font-size: 10px; fill: #4a5560; } svg .axis-title { font-size: 11px; fill: #1d232a; }
svg .plot-title { font-size: 11px; font-weight: 600; fill: #1d232a; } svg .bad-text { fill: #b3261e; }
svg .floor { stroke: #444; stroke-width: 2; }
svg .obstacle { fill: #d62728; fill-opacity: 0.45; stroke: #a01d1d; }
svg .leg-key { fill: none; stroke: #9aa3ad; stroke-width: 1.2; }
svg .foot-key { fill: none; stroke: #9aa3ad; stroke-width: 1; }
svg .leg-worst { fill: none; stroke: #ff7f0e; stroke-width: 2.5; }
svg .foot-worst { fill: #ff7f0e; fill-opacity: 0.25; stroke: #ff7f0e; stroke-width: 1.5; }
svg .sole-trace { stroke: #b0b7bf; stroke-width: 0.8; }
svg .path { fill: none; stroke-width: 2; }
svg .tri-front { fill: #1f5fbf; fill-opacity: 0.35; stroke: #1f5fbf; }
svg .tri-rear { fill: #138a8a; fill-opacity: 0.35; stroke: #138a8a; }
svg .cp-label { font-size: 10px; fill: #1d232a; }
svg .worst-point { fill: none; stroke: #d62728; stroke-width: 2; }
svg .worst-link { stroke: #d62728; stroke-width: 2; }
svg .series { fill: none; stroke-width: 1.6; }
svg .dots { fill: none; stroke-linecap: round; } svg .pair-min { fill: #fff; stroke-width: 2.5; }
svg .margin-line { stroke: #d62728; stroke-dasharray: 6 4; stroke-width: 1.3; }
svg .margin-label { font-size: 10px; fill: #d62728; }
svg .limit-line { stroke: #d62728; stroke-dasharray: 4 3; stroke-width: 1.2; }
svg .band-double { fill: #eceff2; } svg .band-right { fill: #e3eefb; } svg .band-left { fill: #e4f5e6; }
svg .poly { fill-opacity: 0.55; stroke: #6a747e; } svg .band-label { font-size: 10px; fill: #56606a; }
.small-multiples { display: flex; flex-wrap: wrap; gap: 6px; }
.view3d { width: 100%; min-height: 40px; }
.view3d-controls { margin: 6px 0; } .view3d-controls input { width: 60%; vertical-align: middle; }
dl.facts { display: grid; grid-template-columns: max-content auto; gap: 2px 14px; font-size: 0.92em; }
dl.facts dt { color: #4a5560; } dl.facts dd { margin: 0; }
code { font-size: 0.92em; }
)CSS";

const char* verdictText(Verdict v) {
  switch (v) {
    case Verdict::CertifiedSafe:
      return "CERTIFIED SAFE";
    case Verdict::Unsafe:
      return "UNSAFE";
    case Verdict::Unknown:
      return "UNKNOWN";
  }
  return "UNKNOWN";
}

const char* verdictClass(Verdict v) {
  switch (v) {
    case Verdict::CertifiedSafe:
      return "safe";
    case Verdict::Unsafe:
      return "unsafe";
    case Verdict::Unknown:
      return "unknown";
  }
  return "unknown";
}

const char* verdictMeaning(Verdict v) {
  switch (v) {
    case Verdict::CertifiedSafe:
      return "Every checked pair keeps its margin over the plan's continuous time, and the "
             "sampled checks passed.";
    case Verdict::Unsafe:
      return "At least one violation was found: do not execute this plan.";
    case Verdict::Unknown:
      return "The verifier could not decide some interval or check (fail closed): do not "
             "treat this plan as safe.";
  }
  return "";
}

std::string row(const std::vector<std::string>& cells, const char* cls = nullptr) {
  std::string s = cls ? std::string("<tr class=\"") + cls + "\">" : std::string("<tr>");
  for (const std::string& c : cells) s += "<td>" + c + "</td>";
  return s + "</tr>\n";
}

std::string header(const std::vector<std::string>& cells) {
  std::string s = "<thead><tr>";
  for (const std::string& c : cells) s += "<th>" + c + "</th>";
  return s + "</tr></thead>\n";
}

std::string point(const Eigen::Vector3d& p) {
  return "(" + formatFixed(p.x(), 4) + ", " + formatFixed(p.y(), 4) + ", " + formatFixed(p.z(), 4) +
         ")";
}

/** Fraction of the model's mass above the hips: total minus the two legs' subtrees. */
double upperBodyMassFraction(const RobotModel& model, const RobotProfile& profile) {
  const double total = model.totalMass();
  if (!(total > 0)) return std::nan("");
  double legs = 0;
  for (const LegProfile* leg : {&profile.right_leg, &profile.left_leg}) {
    if (leg->joints.empty()) return std::nan("");
    const std::optional<int> j = model.findJoint(leg->joints.front());
    if (!j) return std::nan("");
    for (int l : subtreeLinks(model, model.joints()[static_cast<std::size_t>(*j)].child_link))
      legs += model.links()[static_cast<std::size_t>(l)].inertial.mass;
  }
  return (total - legs) / total;
}

std::string bannerSection(const ReportInput& in) {
  const VerificationReport& r = in.report;
  return "<div class=\"banner " + std::string(verdictClass(r.verdict)) +
         "\" id=\"verdict\" data-verdict=\"" + toString(r.verdict) + "\"><span class=\"verdict\">" +
         verdictText(r.verdict) + "</span>" + esc(r.summary) + "<br><small>" +
         verdictMeaning(r.verdict) + "</small></div>\n";
}

std::string factsSection(const ReportInput& in, const SampledPlan& sp) {
  const VerificationReport& r = in.report;
  const Plan& plan = in.plan;
  std::string h = "<dl class=\"facts\">";
  const auto fact = [&h](const std::string& k, const std::string& v) {
    h += "<dt>" + k + "</dt><dd>" + v + "</dd>";
  };
  fact("robot", esc(plan.robot()) + " (model " + esc(in.model.name()) + ", " +
                    std::to_string(in.model.links().size()) + " links, " +
                    std::to_string(in.model.nq()) + " moving joints)");
  fact("plan", std::to_string(plan.waypoints().size()) + " waypoints, " +
                   std::to_string(plan.jointNames().size()) + " joints, t = " +
                   formatFixed(plan.startTime(), 3) + " … " + formatFixed(plan.endTime(), 3) +
                   " s (" + formatFixed(r.duration, 3) + " s verified)" +
                   (plan.generator.empty() ? "" : "; made by " + esc(plan.generator)));
  fact("checked pairs", std::to_string(r.pairs.size()) + "; certified fraction " +
                            formatFixed(r.certified_fraction, 6));
  fact("violations", std::to_string(r.violations.size()) +
                         " (undecided: " + std::to_string(r.undecided.size()) + ")");
  if (r.first_violation)
    fact("first violation",
         esc(std::string(toString(r.first_violation->kind)) + " " + parts(*r.first_violation) +
             " at t = " + formatFixed(r.first_violation->t, 4) + " s"));
  if (r.worst_violation) {
    const Violation& v = *r.worst_violation;
    fact("worst violation",
         esc(std::string(toString(v.kind)) + " " + parts(v) + " at t = " + formatFixed(v.t, 4) +
             " s: " +
             (isCollision(v.kind) ? "signed distance " + mm(v.signed_distance, 3) + " mm"
                                  : "beyond the limit by " + amountText(v))));
  }
  const FocusInstant w = worstClearance(r, false);
  if (w.valid) fact("least clearance", esc(w.what));
  fact("balance", "minimum CoM margin " + mm(r.min_com_margin) + " mm, minimum ZMP margin " +
                      mm(r.min_zmp_margin) + " mm (" + std::to_string(r.balance.size()) +
                      " samples)");
  double zmin = std::numeric_limits<double>::infinity(), zmax = -zmin;
  for (const PlanState& s : sp.states) {
    zmin = std::min(zmin, s.X_WB.translation().z());
    zmax = std::max(zmax, s.X_WB.translation().z());
  }
  if (std::isfinite(zmin))
    fact("waist height (base origin z)", mm(zmin) + " … " + mm(zmax) + " mm over the plan");
  h += "</dl>\n";
  return h;
}

std::string anchorsSection(const ReportInput& in) {
  const Plan& plan = in.plan;
  const std::optional<StepOverParameters>& p = plan.parameters;
  std::string h = "<table class=\"data\">" +
                  header({"quantity", "this plan", "paper (Guan, Neo, Yokoi, IROS 2005)"}) +
                  "<tbody>";
  // Obstacle.
  std::optional<Eigen::Vector3d> size;  // depth, width, height
  if (plan.obstacle)
    size = Eigen::Vector3d(plan.obstacle->depth, plan.obstacle->width, plan.obstacle->height);
  else if (!in.scene.obstacles.empty())
    size = in.scene.obstacles.front().size;
  h += row({"obstacle depth × height × width",
            size ? mm(size->x(), 0) + " × " + mm(size->z(), 0) + " × " + mm(size->y(), 0) + " mm"
                 : "none recorded",
            "50 × 150 mm box (Sec. V-A)"});
  std::string hmax = "—";
  if (size && std::abs(size->x() - 0.05) < 5e-4)
    hmax = "h = " + mm(size->z()) + " mm = " + formatFixed(size->z() / 0.2421 * 100, 1) +
           " % of 242.1 mm";
  else if (size)
    hmax = "the paper's value is for a 50 mm deep box; this one is " + mm(size->x()) +
           " mm deep (h_max of this depth is in the feasibility table, not in the report)";
  h += row({"h_max(50 mm), the highest 50 mm deep box HRP-2 can step over", hmax,
            "242.1 mm (feasibility analysis)"});
  h += row(
      {"obstacle near face x_o",
       (plan.obstacle_x ? mm(*plan.obstacle_x) + " mm (world x)" : std::string("not recorded")) +
           (p ? "; " + mm(p->obstacle_distance) + " mm from the initial ankle (eq. (3))" : ""),
       "eq. (3)"});
  h += row({"step length s_l", p ? mm(p->step_length) + " mm" : "not recorded",
            "eq. (2): s_l = s_vo1 + λ (s_vo2 − s_vo1)"});
  h += row({"λ in eq. (2)", "not recorded in the plan (StepOverParameters has no λ)", "0.1"});
  std::string waist = p ? mm(p->waist_height) + " mm (constant)" : "not recorded";
  if (p && p->p0) waist += "; raised to " + mm(p->p0->z()) + " mm mid Phase 2";
  h += row({"waist height", waist,
            "590 mm constant in simulation; about 540 mm on the real robot in Phases 1 and 3, "
            "raised mid Phase 2"});
  std::string alphas = "not recorded";
  if (p) {
    alphas = "α2 = " + deg(p->alpha2) + "°, α3 = " + deg(p->alpha3) + "°; front foot α at f1..f4: ";
    for (std::size_t i = 0; i < p->front_foot.size(); ++i)
      alphas += (i ? ", " : "") + deg(p->front_foot[i].z());
    alphas += "°; rear foot: ";
    for (std::size_t i = 0; i < p->rear_foot.size(); ++i)
      alphas += (i ? ", " : "") + deg(p->rear_foot[i].z());
    alphas += "° (positive toe-down)";
  }
  h += row({"sole angles", alphas,
            "front foot α first negative then positive; rear foot α positive throughout "
            "(50 × 150 mm box, Fig. 6)"});
  const double upper = upperBodyMassFraction(in.model, in.profile);
  h += row({"upper-body mass (all but the legs below the hip joints)",
            std::isfinite(upper) ? formatFixed(upper * 100, 1) + " % of " +
                                       formatFixed(in.model.totalMass(), 2) + " kg"
                                 : "not computable (model has no mass or legs)",
            "72 %"});
  h += "</tbody></table>\n";
  return h;
}

std::string violationsSection(const VerificationReport& r) {
  if (r.violations.empty() && r.undecided.empty())
    return "<p>No violation and no undecided case.</p>\n";
  std::string h = "<table class=\"data\" id=\"violations-table\">" +
                  header({"status", "kind", "t (s)", "parts", "signed distance (mm)", "amount",
                          "p_WA (m)", "p_WB (m)", "decided exactly", "detail"}) +
                  "<tbody>";
  std::size_t rows = 0;
  const auto add = [&](const char* status, const Violation& v, const char* cls) {
    if (rows++ >= kMaxTableRows) return;
    const bool c = isCollision(v.kind);
    h += row({status, toString(v.kind), formatFixed(v.t, 4), esc(parts(v)),
              c ? mm(v.signed_distance, 3) : "—", amountText(v), c ? point(v.p_WA) : "—",
              c ? point(v.p_WB) : "—", v.decided_exactly ? "yes" : "no", esc(v.detail)},
             cls);
  };
  for (const Violation& v : r.violations) add("violation", v, "bad");
  for (const Violation& v : r.undecided) add("undecided", v, "unk");
  h += "</tbody></table>\n";
  if (rows > kMaxTableRows)
    h += "<p class=\"note\">" + std::to_string(rows - kMaxTableRows) +
         " more rows are in violations.csv.</p>\n";
  h += "<p class=\"note\">Signed distance &lt; 0 is penetration; the amount is how far beyond "
       "the limit (m inside a margin for collisions, rad or rad/s for joints, m for balance and "
       "stance); witness points p_WA on part A and p_WB on part B, world frame.</p>\n";
  return h;
}

std::string sagittalTable(const VerificationReport& r) {
  if (r.sagittal.empty()) return "<p>The sagittal cross-validation did not run.</p>\n";
  std::string h =
      "<table class=\"data\" id=\"sagittal-table\">" +
      header({"leg part", "both safe", "both unsafe", "2D safe, 3D unsafe (dangerous miss)",
              "2D unsafe, 3D safe (false alarm)", "times of the misses (s)"}) +
      "<tbody>";
  for (const SagittalConfusion& s : r.sagittal) {
    std::string times;
    for (std::size_t i = 0; i < s.miss_times.size() && i < 12; ++i)
      times += (i ? ", " : "") + formatFixed(s.miss_times[i], 3);
    if (s.miss_times.size() > 12) times += ", …";
    h += row({esc(s.part), std::to_string(s.both_safe), std::to_string(s.both_unsafe),
              std::to_string(s.safe2d_unsafe3d), std::to_string(s.unsafe2d_safe3d), times},
             s.safe2d_unsafe3d > 0 ? "bad" : nullptr);
  }
  h += "</tbody></table>\n<p class=\"note\">Counts of samples: the planner's 2D signed-area "
       "check of each leg part against the obstacle rectangle, against the 3D mesh distance.</p>\n";
  return h;
}

std::string exactSection(const ExactCheckStats& e) {
  std::string h =
      "<table class=\"data\" id=\"exact-table\">" +
      header({"queries re-decided exactly (CGAL)", "FCL and CGAL agree",
              "disagreements (CGAL used)"}) +
      "<tbody>" +
      row({std::to_string(e.queries), std::to_string(e.confirmed), std::to_string(e.disagreements)},
          e.disagreements ? "unk" : nullptr) +
      "</tbody></table>\n";
  if (!e.disagreement_list.empty()) {
    h += "<ul>";
    for (std::size_t i = 0; i < e.disagreement_list.size() && i < kMaxTableRows; ++i)
      h += "<li><code>" + esc(e.disagreement_list[i]) + "</code></li>";
    h += "</ul>\n";
  }
  return h;
}

std::string pairsSection(const VerificationReport& r) {
  std::string h = "<details><summary>All " + std::to_string(r.pairs.size()) +
                  " checked pairs</summary><table class=\"data\">" +
                  header({"kind", "pair", "margin (mm)", "min distance (mm)", "at t (s)",
                          "certified lower bound (mm)", "certified fraction",
                          "checked duration (s)", "queries", "status"}) +
                  "<tbody>";
  const std::vector<std::size_t> order = closestPairs(r, r.pairs.size());
  for (std::size_t n = 0; n < order.size() && n < 4 * kMaxTableRows; ++n) {
    const PairResult& p = r.pairs[order[n]];
    h += row(
        {toString(p.kind), esc(p.a + " / " + p.b), mm(p.margin, 1), mm(p.min_distance, 2),
         formatFixed(p.t_min, 3), mm(p.certified_lower_bound, 2),
         formatFixed(p.certified_fraction, 6), formatFixed(p.checked_duration, 3),
         std::to_string(p.queries), p.violated ? "violated" : (p.undecided ? "undecided" : "ok")},
        p.violated ? "bad" : (p.undecided ? "unk" : nullptr));
  }
  h += "</tbody></table><p class=\"note\">With 0 queries no mesh distance was measured: the "
       "min distance is then a lower bound (the convex hulls' distance at a queried instant, or "
       "the certified lower bound).</p></details>\n";
  return h;
}

std::string mapTable(const std::map<std::string, std::string>& m, const std::string& k,
                     const std::string& v, const char* id) {
  std::string h =
      std::string("<table class=\"data\" id=\"") + id + "\">" + header({k, v}) + "<tbody>";
  for (const auto& [key, value] : m) h += row({esc(key), "<code>" + esc(value) + "</code>"});
  return h + "</tbody></table>\n";
}

std::string provenanceSection(const ReportInput& in, const std::string& three_used) {
  const VerificationReport& r = in.report;
  const Plan& plan = in.plan;
  std::string h = "<h3>What was certified, what was only sampled</h3><ul id=\"certified\">";
  for (const std::string& c : r.certified) h += "<li><b>certified:</b> " + esc(c) + "</li>";
  for (const std::string& s : r.sampled) h += "<li><b>sampled:</b> " + esc(s) + "</li>";
  h += "</ul><p class=\"note\">" + std::to_string(r.samples) +
       " sampled instants. Certified means for every instant of continuous time (distance "
       "lower bound against a bound on motion, bisected); sampled means at the samples and, "
       "for joint limits, the extrema of the plan's polynomials.</p>\n";
  h += "<h3>Versions</h3>" + mapTable(r.versions, "component", "version", "versions-table");
  h += "<h3>Settings</h3>" + mapTable(r.settings, "option", "value", "settings-table");
  h += "<details><summary>Mesh hashes (" + std::to_string(r.mesh_hashes.size()) +
       " links)</summary>" +
       mapTable(r.mesh_hashes, "link", "hash of its collision meshes", "hashes-table") +
       "</details>\n";
  h += "<h3>Inputs</h3><dl class=\"facts\">";
  h += "<dt>robot model</dt><dd>" + esc(in.model.name()) +
       (in.model.source().empty() ? " (built in code)"
                                  : " from <code>" + esc(in.model.source()) + "</code>") +
       "</dd>";
  h += "<dt>robot profile</dt><dd>" +
       (in.profile.source.empty() ? std::string("built in code")
                                  : "<code>" + esc(in.profile.source) + "</code>") +
       "</dd>";
  h += "<dt>plan</dt><dd>" +
       esc(plan.generator.empty() ? std::string("no generator recorded") : plan.generator) +
       "</dd>";
  h += "<dt>scene</dt><dd>" + std::to_string(in.scene.obstacles.size()) + " box obstacle(s)";
  for (const SceneBox& b : in.scene.obstacles)
    h += "; " + esc(b.name) + " centre " + point(b.p_WC) + " m, size " + point(b.size) + " m";
  h += in.scene.floor ? "; floor z = 0" : "; no floor";
  h += "</dd><dt>3D view</dt><dd>" +
       (three_used.empty() ? std::string("not embedded")
                           : "three.js from <code>" + esc(three_used) + "</code>") +
       "</dd></dl>\n";
  h += "<h3>Support phases</h3><table class=\"data\">" +
       header({"phase", "support", "t begin (s)", "t end (s)"}) + "<tbody>";
  for (const SupportInterval& s : plan.support())
    h += row({esc(s.phase), supportLabel(s.support), formatFixed(s.t_begin, 4),
              formatFixed(s.t_end, 4)});
  h += "</tbody></table>\n";
  if (!plan.log.empty()) {
    h += "<h3>Planner log</h3><table class=\"data\">" + header({"tried", "outcome", "change"}) +
         "<tbody>";
    for (const PlanAttempt& a : plan.log) h += row({esc(a.tried), esc(a.outcome), esc(a.change)});
    h += "</tbody></table>\n";
  }
  h += "<p class=\"note\">Files of this report: index.html, samples.csv, pairs.csv, "
       "violations.csv, report.json (schema clearstep-report/1), junit.xml; columns in "
       "reports/README.md.</p>\n";
  return h;
}

void requirePositive(const char* name, double v) {
  if (!std::isfinite(v) || !(v > 0))
    throw std::invalid_argument(std::string("reportToHtml(): ReportOptions::") + name + " = " +
                                formatNumber(v) + " must be finite and > 0");
}

}  // namespace

}  // namespace clearstep

namespace clearstep::reports_detail {

std::string renderHtml(const ReportInput& in, std::string* three_js_used) {
  requirePositive("animation_period_s", in.options.animation_period_s);
  requirePositive("plot_period_s", in.options.plot_period_s);
  const PlanSampler sampler(in.plan, in.model, "reportToHtml");
  const SampledPlan sp = samplePlan(sampler, in.options.plot_period_s, "reportToHtml");
  std::string three_used;
  const std::string view3d = scene3dSection(in, sampler, &three_used);

  std::string h = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  h += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  h += "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; "
       "script-src 'unsafe-inline'; style-src 'unsafe-inline'; img-src data: blob:\">\n";
  h += "<title>" + esc(in.title) + " — " + verdictText(in.report.verdict) + "</title>\n";
  // data-view3d: "pending" until the 3D viewer script runs and sets "ok", "no-webgl", ...;
  // "unavailable" when the page has no 3D view.
  h += "<style>" + std::string(kCss) + "</style>\n</head>\n<body data-view3d=\"" +
       (three_used.empty() ? "unavailable" : "pending") + "\">\n";
  h += bannerSection(in);
  h += "<main>\n<h1>" + esc(in.title) + "</h1>\n";
  h += "<nav><a href=\"#facts\">Summary</a><a href=\"#anchors\">Parameters</a><a "
       "href=\"#sagittal\">Sagittal figure</a><a href=\"#clearance\">Clearance</a><a "
       "href=\"#balance\">Balance</a><a href=\"#joints\">Joints</a><a "
       "href=\"#violations\">Violations</a><a href=\"#cross\">2D vs 3D</a><a "
       "href=\"#exact\">FCL vs CGAL</a><a href=\"#view3d-section\">3D view</a><a "
       "href=\"#provenance\">Provenance</a></nav>\n";
  h += "<section id=\"facts\"><h2>Summary</h2>" + factsSection(in, sp) + "</section>\n";
  h +=
      "<section id=\"anchors\"><h2>Obstacle and plan parameters, next to the paper's anchors</h2>" +
      anchorsSection(in) + "</section>\n";
  h += "<section id=\"sagittal\"><h2>Sagittal view (paper Fig. 6 / Fig. 8 style)</h2>" +
       sagittalFigure(in, sp) + "</section>\n";
  h += "<section id=\"clearance\"><h2>Clearance over time</h2>" + clearanceFigure(in) +
       pairsSection(in.report) + "</section>\n";
  h += "<section id=\"balance\"><h2>Balance: CoM and ZMP against the support polygon</h2>" +
       balanceFigures(in, sp) + "</section>\n";
  h += "<section id=\"joints\"><h2>Leg joint angles against their limits</h2>" +
       jointFigures(in, sp) + "</section>\n";
  h += "<section id=\"violations\"><h2>Violations</h2>" + violationsSection(in.report) +
       "</section>\n";
  h += "<section id=\"cross\"><h2>2D (sagittal signed areas) against 3D</h2>" +
       sagittalTable(in.report) + "</section>\n";
  h += "<section id=\"exact\"><h2>FCL against CGAL (exact tie-break)</h2>" +
       exactSection(in.report.exact) + "</section>\n";
  h += "<section id=\"view3d-section\"><h2>3D view</h2>" + view3d + "</section>\n";
  h += "<section id=\"provenance\"><h2>Provenance</h2>" + provenanceSection(in, three_used) +
       "</section>\n";
  h += "</main>\n</body>\n</html>\n";
  if (three_js_used) *three_js_used = three_used;
  return h;
}

}  // namespace clearstep::reports_detail

namespace clearstep {

std::string reportToHtml(const ReportInput& in) { return reports_detail::renderHtml(in, nullptr); }

}  // namespace clearstep
