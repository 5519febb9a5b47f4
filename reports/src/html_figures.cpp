// The HTML report's figures: sagittal foot paths and legs (paper Fig. 6/8 style), clearance
// over time, CoM/ZMP against the support polygons, balance margins, joint angles vs limits.
#include "html_sections.h"
#include "svg.h"
#include "text_format.h"

#include <clearstep/geometry/kinematics.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>

namespace clearstep::reports_detail {

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string mm(double metres, int decimals = 1) { return formatFixed(metres * 1000, decimals); }

bool isCollision(CheckKind k) {
  return k == CheckKind::Obstacle || k == CheckKind::SelfCollision || k == CheckKind::Floor;
}

std::string pairName(const std::string& a, const std::string& b) {
  return b.empty() ? a : a + " / " + b;
}

const char* supportClass(Support s) {
  switch (s) {
    case Support::Right:
      return "band-right";
    case Support::Left:
      return "band-left";
    case Support::Double:
      return "band-double";
  }
  return "band-double";
}

/** Shaded support intervals behind a time plot, labelled with the phase names. */
void phaseBands(Svg& svg, const PlotFrame& f, const Plan& plan, bool labels = true) {
  for (const SupportInterval& s : plan.support()) {
    const double a = std::max(s.t_begin, f.x0), b = std::min(s.t_end, f.x1);
    if (!(b > a)) continue;
    svg.rect(f.px(a), f.top, f.px(b) - f.px(a), f.height, supportClass(s.support));
    if (labels && f.px(b) - f.px(a) > 30)
      svg.text((f.px(a) + f.px(b)) / 2, f.top + 12, s.phase, "band-label", "middle");
  }
}

/** Keeps at most `n` points of a time series, keeping each bucket's minimum (so minima survive). */
std::vector<std::size_t> decimateKeepingMinima(const std::vector<double>& v, std::size_t n) {
  std::vector<std::size_t> keep;
  if (v.size() <= n || n < 2) {
    for (std::size_t i = 0; i < v.size(); ++i) keep.push_back(i);
    return keep;
  }
  const double per = static_cast<double>(v.size()) / static_cast<double>(n);
  for (std::size_t b = 0; b < n; ++b) {
    const auto lo = static_cast<std::size_t>(static_cast<double>(b) * per);
    const auto hi = std::min(v.size(), static_cast<std::size_t>(static_cast<double>(b + 1) * per));
    std::size_t best = lo;
    for (std::size_t i = lo; i < hi; ++i)
      if (v[i] < v[best]) best = i;
    if (hi > lo) keep.push_back(best);
  }
  return keep;
}

/** Frame with equal scale on both axes fitting the data box into at most max_w x max_h px. */
PlotFrame equalAspectFrame(double x0, double x1, double y0, double y1, double max_w, double max_h,
                           double margin_left, double margin_top) {
  const double sx = max_w / (x1 - x0), sy = max_h / (y1 - y0), s = std::min(sx, sy);
  PlotFrame f;
  f.x0 = x0;
  f.x1 = x1;
  f.y0 = y0;
  f.y1 = y1;
  f.left = margin_left;
  f.top = margin_top;
  f.width = (x1 - x0) * s;
  f.height = (y1 - y0) * s;
  return f;
}

Eigen::Vector2d xz(const PlotFrame& f, const Eigen::Vector3d& p) {
  return {f.px(p.x()), f.py(p.z())};
}

/** Foot triangle (ankle, toe, heel) of the profile at a sagittal control point (x, z, alpha),
 *  alpha positive toe-down (clockwise in the x-z view). */
std::vector<Eigen::Vector3d> footTriangle(const RobotProfile& profile, const Eigen::Vector3d& c,
                                          double x_offset) {
  std::vector<Point2> outline = profile.outline.foot;
  if (outline.size() < 3)
    outline = {Point2(0, 0), Point2(profile.toe_length, -profile.ankle_height),
               Point2(-profile.heel_length, -profile.ankle_height)};
  const double ca = std::cos(c.z()), sa = std::sin(c.z());
  std::vector<Eigen::Vector3d> out;
  for (const Point2& p : outline)
    out.emplace_back(c.x() + x_offset + p.x() * ca + p.y() * sa, 0,
                     c.y() - p.x() * sa + p.y() * ca);
  return out;
}

struct Bounds {
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, z0 = x0, z1 = -x0;
  void add(const Eigen::Vector3d& p) {
    if (!p.allFinite()) return;
    x0 = std::min(x0, p.x());
    x1 = std::max(x1, p.x());
    z0 = std::min(z0, p.z());
    z1 = std::max(z1, p.z());
  }
  bool valid() const { return x1 > x0 && z1 > z0; }
};

double parseSetting(const VerificationReport& r, const std::string& key, double fallback) {
  const auto it = r.settings.find(key);
  if (it == r.settings.end()) return fallback;
  try {
    std::size_t used = 0;
    const double v = std::stod(it->second, &used);
    return used == it->second.size() && std::isfinite(v) ? v : fallback;
  } catch (const std::exception&) {
    return fallback;
  }
}

std::string swatch(const std::string& colour) {
  return "<span class=\"swatch\" style=\"background:" + colour + "\"></span>";
}

}  // namespace

const char* supportLabel(Support s) {
  switch (s) {
    case Support::Right:
      return "right foot";
    case Support::Left:
      return "left foot";
    case Support::Double:
      return "double support";
  }
  return "double support";
}

SampledPlan samplePlan(const PlanSampler& sampler, double period, const char* fn) {
  SampledPlan sp;
  const Plan& plan = sampler.plan();
  sp.t = sampleTimes(plan.startTime(), plan.endTime(), period, kMaxPlotSamples, fn);
  for (double t : sp.t) {
    sp.states.push_back(plan.state(t));
    sp.q.push_back(sampler.configuration(sp.states.back()));
    sp.qdot.push_back(sampler.velocity(sp.states.back()));
    sp.X_WL.push_back(forwardKinematics(sampler.model(), sp.states.back().X_WB, sp.q.back()));
  }
  return sp;
}

FocusInstant worstClearance(const VerificationReport& r, bool obstacle_only) {
  FocusInstant f;
  const auto wanted = [&](CheckKind k) {
    return obstacle_only ? k == CheckKind::Obstacle : isCollision(k);
  };
  // The collision violation furthest inside its margin (as verify() picks its worst).
  const Violation* worst = nullptr;
  for (const Violation& v : r.violations)
    if (wanted(v.kind) &&
        (!worst || v.amount > worst->amount ||
         (v.amount == worst->amount && v.signed_distance < worst->signed_distance)))
      worst = &v;
  if (worst) {
    f.valid = true;
    f.t = worst->t;
    f.a = worst->a;
    f.b = worst->b;
    f.p_WA = worst->p_WA;
    f.p_WB = worst->p_WB;
    f.what = std::string("worst ") + (obstacle_only ? "obstacle " : "") +
             "collision: " + pairName(f.a, f.b) + " signed distance " +
             mm(worst->signed_distance, 2) + " mm (" + mm(worst->amount, 2) +
             " mm inside the margin) at t = " + formatFixed(f.t, 3) + " s";
    return f;
  }
  if (!obstacle_only && !r.clearance.empty()) {
    const auto it = std::min_element(r.clearance.begin(), r.clearance.end(),
                                     [](const ClearanceSample& x, const ClearanceSample& y) {
                                       return x.clearance < y.clearance;
                                     });
    f.valid = true;
    f.t = it->t;
    f.a = it->a;
    f.b = it->b;
    f.what = "smallest clearance (distance - margin): " + mm(it->clearance, 2) + " mm, " +
             pairName(f.a, f.b) + " at t = " + formatFixed(f.t, 3) + " s";
    return f;
  }
  for (std::size_t i : closestPairs(r, r.pairs.size())) {
    const PairResult& p = r.pairs[i];
    if (!wanted(p.kind) || !std::isfinite(p.min_distance)) continue;
    f.valid = true;
    f.t = p.t_min;
    f.a = p.a;
    f.b = p.b;
    f.what = std::string("smallest ") + (obstacle_only ? "obstacle " : "") +
             "clearance (distance - margin): " + mm(p.min_distance - p.margin, 2) + " mm, " +
             pairName(f.a, f.b) + " at t = " + formatFixed(f.t, 3) + " s";
    break;
  }
  return f;
}

FocusInstant focusInstant(const VerificationReport& r) {
  if (r.worst_violation) {
    const Violation& v = *r.worst_violation;
    FocusInstant f;
    f.valid = true;
    f.t = v.t;
    f.a = v.a;
    f.b = v.b;
    if (isCollision(v.kind)) {
      f.p_WA = v.p_WA;
      f.p_WB = v.p_WB;
    }
    f.what = std::string("worst violation: ") + toString(v.kind) + " " + pairName(v.a, v.b) +
             " at t = " + formatFixed(v.t, 3) + " s";
    return f;
  }
  if (!r.undecided.empty()) {
    const Violation& v = r.undecided.front();
    FocusInstant f;
    f.valid = true;
    f.t = v.t;
    f.a = v.a;
    f.b = v.b;
    f.what = std::string("first undecided case: ") + toString(v.kind) + " " + pairName(v.a, v.b) +
             " at t = " + formatFixed(v.t, 3) + " s";
    return f;
  }
  return worstClearance(r, false);
}

std::vector<std::size_t> closestPairs(const VerificationReport& r, std::size_t n) {
  std::vector<std::size_t> idx;
  for (std::size_t i = 0; i < r.pairs.size(); ++i) idx.push_back(i);
  std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) {
    const double ca = r.pairs[a].min_distance - r.pairs[a].margin;
    const double cb = r.pairs[b].min_distance - r.pairs[b].margin;
    if (std::isnan(ca)) return false;
    if (std::isnan(cb)) return true;
    return ca < cb;
  });
  if (idx.size() > n) idx.resize(n);
  return idx;
}

// ---------------------------------------------------------------------------------------------
// Sagittal figure (paper Fig. 6/8 style)

std::string sagittalFigure(const ReportInput& in, const SampledPlan& sp) {
  const RobotModel& model = in.model;
  const RobotProfile& profile = in.profile;
  const Plan& plan = in.plan;
  const LegProfile& front = firstSwingLeg(plan, profile);
  const LegProfile& rear = (&front == &profile.right_leg) ? profile.left_leg : profile.right_leg;

  // Ankle paths and sole segments of both feet.
  struct FootTrack {
    const LegProfile* leg;
    std::vector<Eigen::Vector3d> ankle;
    std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> soles;  // toe, heel
  };
  FootTrack tracks[2] = {{&front, {}, {}}, {&rear, {}, {}}};
  Bounds bounds;
  for (FootTrack& ft : tracks) {
    Eigen::Vector3d last_sole = Eigen::Vector3d::Constant(std::nan(""));
    for (std::size_t k = 0; k < sp.t.size(); ++k) {
      const LegPoints p = legPoints(model, profile, *ft.leg, sp.X_WL[k]);
      ft.ankle.push_back(p.ankle);
      bounds.add(p.ankle);
      bounds.add(p.toe);
      bounds.add(p.heel);
      // A sole segment every 25 mm of ankle travel (the line segments of the paper's Fig. 8).
      if (!last_sole.allFinite() || (p.ankle - last_sole).norm() > 0.025) {
        ft.soles.emplace_back(p.toe, p.heel);
        last_sole = p.ankle;
      }
    }
  }
  // Key instants: the phase boundaries.
  std::vector<double> key_times;
  for (const SupportInterval& s : plan.support()) key_times.push_back(s.t_begin);
  key_times.push_back(plan.endTime());
  key_times.erase(std::unique(key_times.begin(), key_times.end()), key_times.end());
  const PlanSampler sampler(plan, model, "reportToHtml");
  std::vector<std::vector<LegPoints>> key_legs;
  for (double t : key_times) {
    const auto X_WL = sampler.poses(t);
    key_legs.push_back({legPoints(model, profile, profile.right_leg, X_WL),
                        legPoints(model, profile, profile.left_leg, X_WL)});
    for (const LegPoints& l : key_legs.back())
      for (const Eigen::Vector3d& p : {l.hip, l.knee, l.ankle, l.toe, l.heel}) bounds.add(p);
  }
  // Obstacles (sagittal projection of the scene boxes).
  for (const SceneBox& b : in.scene.obstacles) {
    bounds.add(b.p_WC - b.size / 2);
    bounds.add(b.p_WC + b.size / 2);
  }
  // Control points of the planner (sagittal frame: x = 0 at the initial ankle).
  double x_offset = 0;
  const std::optional<StepOverParameters>& params = plan.parameters;
  if (params) {
    if (plan.obstacle_x)
      x_offset = *plan.obstacle_x - params->obstacle_distance;
    else if (!tracks[0].ankle.empty() && tracks[0].ankle.front().allFinite())
      x_offset = tracks[0].ankle.front().x();
  }
  std::vector<std::pair<std::vector<Eigen::Vector3d>, std::string>> triangles;  // points, class
  if (params) {
    for (std::size_t i = 0; i < params->front_foot.size(); ++i)
      triangles.emplace_back(footTriangle(profile, params->front_foot[i], x_offset), "tri-front");
    for (std::size_t i = 0; i < params->rear_foot.size(); ++i)
      triangles.emplace_back(footTriangle(profile, params->rear_foot[i], x_offset), "tri-rear");
    for (const auto& t : triangles)
      for (const Eigen::Vector3d& p : t.first) bounds.add(p);
  }
  const FocusInstant worst = worstClearance(in.report, true);
  std::vector<LegPoints> worst_legs;
  if (worst.valid) {
    const auto X_WL = sampler.poses(worst.t);
    worst_legs = {legPoints(model, profile, profile.right_leg, X_WL),
                  legPoints(model, profile, profile.left_leg, X_WL)};
    if (worst.p_WA) bounds.add(*worst.p_WA);
    if (worst.p_WB) bounds.add(*worst.p_WB);
  }
  bounds.add(Eigen::Vector3d(bounds.x0, 0, 0));  // the floor is always in view
  if (!bounds.valid())
    return "<p class=\"note\">No sagittal figure: the plan has no leg points.</p>";

  const double pad = 0.03;
  const PlotFrame f =
      equalAspectFrame(bounds.x0 - pad, bounds.x1 + pad, std::min(bounds.z0, 0.0) - pad,
                       bounds.z1 + pad, 1040, 640, 60, 10);
  Svg svg(f.left + f.width + 20, f.top + f.height + 45, "Sagittal view: foot paths, feet and legs");
  svg.axes(f, "x (m, world)", "z (m)", 10, 6);
  svg.line(f.px(f.x0), f.py(0), f.px(f.x1), f.py(0), "floor");
  for (const SceneBox& b : in.scene.obstacles) {
    svg.beginGroup("obstacle " + b.name + ": " + mm(b.size.x(), 0) + " x " + mm(b.size.z(), 0) +
                   " mm (depth x height)");
    svg.rect(f.px(b.p_WC.x() - b.size.x() / 2), f.py(b.p_WC.z() + b.size.z() / 2),
             b.size.x() * (f.px(1) - f.px(0)), b.size.z() * (f.py(0) - f.py(1)), "obstacle");
    svg.endGroup();
  }
  // Legs at the phase boundaries.
  for (std::size_t k = 0; k < key_legs.size(); ++k) {
    svg.beginGroup("legs at t = " + formatFixed(key_times[k], 3) + " s (phase boundary)");
    for (const LegPoints& l : key_legs[k]) {
      svg.polyline({xz(f, l.hip), xz(f, l.knee), xz(f, l.ankle)}, "leg-key");
      svg.polygon({xz(f, l.ankle), xz(f, l.toe), xz(f, l.heel)}, "foot-key");
    }
    svg.endGroup();
  }
  // Sole segments and ankle paths.
  const char* path_colour[2] = {paletteColour(0), paletteColour(2)};
  for (int i = 0; i < 2; ++i) {
    for (const auto& s : tracks[i].soles)
      svg.line(xz(f, s.first).x(), xz(f, s.first).y(), xz(f, s.second).x(), xz(f, s.second).y(),
               "sole-trace");
    std::vector<Eigen::Vector2d> px;
    for (const Eigen::Vector3d& p : tracks[i].ankle) px.push_back(xz(f, p));
    svg.polyline(px, "path", std::string("stroke:") + path_colour[i]);
  }
  // Control-point triangles (shaded, as in the paper).
  if (params) {
    const std::size_t nf = params->front_foot.size();
    for (std::size_t i = 0; i < triangles.size(); ++i) {
      std::vector<Eigen::Vector2d> px;
      for (const Eigen::Vector3d& p : triangles[i].first) px.push_back(xz(f, p));
      svg.polygon(px, triangles[i].second);
      const bool is_front = i < nf;
      const std::size_t j = is_front ? i : i - nf;
      const Eigen::Vector3d& c = is_front ? params->front_foot[j] : params->rear_foot[j];
      svg.text(px[0].x() + 4, px[0].y() - 4, (is_front ? "f" : "f'") + std::to_string(j + 1),
               "cp-label");
      (void)c;
    }
  }
  // The worst clearance.
  if (worst.valid) {
    svg.beginGroup(worst.what);
    for (const LegPoints& l : worst_legs) {
      svg.polyline({xz(f, l.hip), xz(f, l.knee), xz(f, l.ankle)}, "leg-worst");
      svg.polygon({xz(f, l.ankle), xz(f, l.toe), xz(f, l.heel)}, "foot-worst");
    }
    if (worst.p_WA && worst.p_WB) {
      const Eigen::Vector2d a = xz(f, *worst.p_WA), b = xz(f, *worst.p_WB);
      svg.line(a.x(), a.y(), b.x(), b.y(), "worst-link");
      svg.circle(a.x(), a.y(), 4, "worst-point");
      svg.circle(b.x(), b.y(), 4, "worst-point");
    }
    svg.endGroup();
  }
  std::string html = "<figure>" + svg.str() + "<figcaption>";
  html += swatch(path_colour[0]) + "ankle path of the " + escapeXml(front.name) +
          " (front) foot, which steps first; " + swatch(path_colour[1]) + "ankle path of the " +
          escapeXml(rear.name) +
          " (rear) foot; grey lines: the sole every 25 mm of ankle travel "
          "(paper Fig. 8); ";
  if (params)
    html +=
        "shaded triangles: the foot outline (ankle, toe, heel) at the planner's control "
        "points f1..f4 of the front foot (blue) and f'1..f'4 of the rear foot (teal), placed "
        "with x offset " +
        mm(x_offset) + " mm (paper Fig. 6); ";
  else
    html += "no control points (the plan records no step-over parameters); ";
  html +=
      "red: the obstacle; thin grey legs (hip-knee-ankle, foot triangle): both legs at the "
      "phase boundaries t = ";
  for (std::size_t k = 0; k < key_times.size(); ++k)
    html += (k ? ", " : "") + formatFixed(key_times[k], 2);
  html += " s; ";
  if (worst.valid)
    html += "orange: the legs at the worst clearance (" + escapeXml(worst.what) + ")" +
            (worst.p_WA ? ", witness points joined by a red line" : "") + ".";
  html +=
      " Points are FK of the plan's joints; the figure is the x-z "
      "projection.</figcaption></figure>";
  return html;
}

// ---------------------------------------------------------------------------------------------
// Clearance over time

std::string clearanceFigure(const ReportInput& in) {
  const VerificationReport& r = in.report;
  if (r.clearance.empty() && r.pairs.empty())
    return "<p class=\"note\">No clearance data: no collision pair was checked.</p>";
  const std::vector<std::size_t> top = closestPairs(r, 8);
  std::map<std::pair<std::string, std::string>, std::size_t> colour_of;
  for (std::size_t i = 0; i < top.size(); ++i)
    colour_of[{r.pairs[top[i]].a, r.pairs[top[i]].b}] = i;
  // y range: from the lowest value (and 0) up to a cap, so that the region near the margin is
  // readable; larger values are drawn on the top edge.
  double lowest = 0;
  for (const ClearanceSample& c : r.clearance)
    if (std::isfinite(c.clearance)) lowest = std::min(lowest, c.clearance);
  for (std::size_t i : top)
    if (std::isfinite(r.pairs[i].min_distance - r.pairs[i].margin))
      lowest = std::min(lowest, r.pairs[i].min_distance - r.pairs[i].margin);
  double highest = lowest;
  for (const ClearanceSample& c : r.clearance)
    if (std::isfinite(c.clearance)) highest = std::max(highest, c.clearance);
  for (std::size_t i : top)
    if (std::isfinite(r.pairs[i].min_distance - r.pairs[i].margin))
      highest = std::max(highest, r.pairs[i].min_distance - r.pairs[i].margin);
  const double cap = std::max(0.05, 3 * std::abs(lowest) + 0.01);
  const bool capped = highest > cap;
  const double y_hi = std::min(highest, cap), span = std::max(y_hi - lowest, 1e-3);
  PlotFrame f;
  f.x0 = in.plan.startTime();
  f.x1 = in.plan.endTime();
  if (!(f.x1 > f.x0)) f.x1 = f.x0 + 1;
  f.y0 = (lowest - 0.06 * span) * 1000;
  f.y1 = (y_hi + 0.06 * span) * 1000;
  f.left = 70;
  f.top = 10;
  f.width = 820;
  f.height = 300;
  Svg svg(910, 360, "Clearance over time");
  phaseBands(svg, f, in.plan);
  svg.axes(f, "t (s)", "distance - margin (mm)");
  svg.line(f.left, f.py(0), f.left + f.width, f.py(0), "margin-line");
  svg.text(f.left + f.width - 4, f.py(0) - 4, "margin", "margin-label", "end");
  // The minimum over the pairs queried at each instant, one dot per instant (at most 3000, the
  // minimum of each time bucket kept), coloured by the pair attaining it.
  std::vector<double> curve;
  for (const ClearanceSample& c : r.clearance) curve.push_back(c.clearance);
  const std::vector<std::size_t> keep = decimateKeepingMinima(curve, 3000);
  std::map<std::string, std::vector<Eigen::Vector2d>> dots;  // colour -> pixels
  for (std::size_t k : keep) {
    const ClearanceSample& c = r.clearance[k];
    if (!std::isfinite(c.clearance)) continue;
    const auto it = colour_of.find({c.a, c.b});
    const std::string colour = it == colour_of.end() ? "#9aa3ad" : paletteColour(it->second);
    dots[colour].emplace_back(f.px(c.t), f.py(std::min(c.clearance, y_hi) * 1000));
  }
  if (dots.count("#9aa3ad")) svg.dots(dots["#9aa3ad"], "#9aa3ad", 2.5);  // grey first, below
  for (const auto& [colour, pixels] : dots)
    if (colour != "#9aa3ad") svg.dots(pixels, colour, 3.0);
  // Each close pair's minimum.
  for (std::size_t i = 0; i < top.size(); ++i) {
    const PairResult& p = r.pairs[top[i]];
    const double c = p.min_distance - p.margin;
    if (!std::isfinite(c)) continue;
    svg.beginGroup(pairName(p.a, p.b) + ": minimum " + mm(c, 2) +
                   " mm at t = " + formatFixed(p.t_min, 3) + " s");
    svg.circle(f.px(p.t_min), f.py(std::min(c, y_hi) * 1000), 4.5, "pair-min",
               std::string("stroke:") + paletteColour(i));
    svg.endGroup();
  }
  std::string html =
      "<figure>" + svg.str() +
      "<figcaption>Each dot is the smallest distance minus margin over the "
      "pairs the verifier queried at one instant (" +
      std::to_string(r.clearance.size()) +
      " instants; the verifier queries a pair only where its bound does not "
      "certify the interval, so far-apart pairs have few dots), coloured by the "
      "pair attaining it (grey: a pair outside the closest 8); circles mark each "
      "close pair's own minimum. The report keeps this minimum per instant and "
      "each pair's minimum, not a full time series per pair." +
      (capped ? " Values above " + mm(y_hi, 0) + " mm are drawn on the top edge." : std::string()) +
      " Shaded bands: support phases (grey double, blue "
      "right foot, green left foot).</figcaption></figure>";
  html +=
      "<table class=\"data\"><thead><tr><th></th><th>pair</th><th>kind</th><th>min distance "
      "(mm)</th><th>margin (mm)</th><th>clearance (mm)</th><th>at t (s)</th><th>certified "
      "lower bound (mm)</th><th>certified fraction</th><th>queries</th></tr></thead><tbody>";
  for (std::size_t i = 0; i < top.size(); ++i) {
    const PairResult& p = r.pairs[top[i]];
    html += std::string("<tr") +
            (p.violated ? " class=\"bad\"" : (p.undecided ? " class=\"unk\"" : "")) + "><td>" +
            swatch(paletteColour(i)) + "</td><td>" + escapeXml(pairName(p.a, p.b)) + "</td><td>" +
            toString(p.kind) + "</td><td>" + mm(p.min_distance, 2) + "</td><td>" + mm(p.margin, 1) +
            "</td><td>" + mm(p.min_distance - p.margin, 2) + "</td><td>" + formatFixed(p.t_min, 3) +
            "</td><td>" + mm(p.certified_lower_bound, 2) + "</td><td>" +
            formatFixed(p.certified_fraction, 6) + "</td><td>" + std::to_string(p.queries) +
            "</td></tr>";
  }
  html += "</tbody></table>";
  return html;
}

// ---------------------------------------------------------------------------------------------
// Balance

std::string balanceFigures(const ReportInput& in, const SampledPlan& sp) {
  const VerificationReport& r = in.report;
  const Plan& plan = in.plan;
  const PlanSampler sampler(plan, in.model, "reportToHtml");
  // Support polygons at the middle of each support interval.
  struct Poly {
    std::vector<Eigen::Vector2d> hull;
    Support support;
    std::string phase;
  };
  std::vector<Poly> polys;
  std::vector<double> xs, ys;
  for (const SupportInterval& s : plan.support()) {
    const auto X_WL = sampler.poses(0.5 * (s.t_begin + s.t_end));
    polys.push_back({supportPolygon(in.model, in.profile, s.support, X_WL), s.support, s.phase});
    for (const auto& p : polys.back().hull) {
      xs.push_back(p.x());
      ys.push_back(p.y());
    }
  }
  // The view fits the polygons and the CoM; the ZMP can leave the support polygon by far (or be
  // undefined when the vertical force vanishes), so its points are clamped to the view's edge.
  for (const BalanceSample& b : r.balance) {
    xs.push_back(b.com_xy.x());
    ys.push_back(b.com_xy.y());
  }
  std::string html;
  if (xs.empty()) {
    html += "<p class=\"note\">No balance data.</p>";
  } else {
    Eigen::Vector2d xr = paddedRange(xs, 0.0), yr = paddedRange(ys, 0.0);
    xr += Eigen::Vector2d(-0.08, 0.08);
    yr += Eigen::Vector2d(-0.08, 0.08);
    const PlotFrame f = equalAspectFrame(xr[0], xr[1], yr[0], yr[1], 820, 380, 70, 10);
    bool clamped = false;
    const auto clampedPx = [&](const Eigen::Vector2d& p) {
      const Eigen::Vector2d c(std::clamp(p.x(), f.x0, f.x1), std::clamp(p.y(), f.y0, f.y1));
      if (c != p) clamped = true;
      return Eigen::Vector2d(f.px(c.x()), f.py(c.y()));
    };
    Svg svg(f.left + f.width + 20, f.top + f.height + 45,
            "Top view: CoM and ZMP against the support polygons");
    svg.axes(f, "x (m)", "y (m)");
    for (const Poly& p : polys) {
      std::vector<Eigen::Vector2d> px;
      for (const auto& c : p.hull) px.push_back({f.px(c.x()), f.py(c.y())});
      svg.beginGroup("support polygon, " + p.phase + " (" + supportLabel(p.support) + ")");
      svg.polygon(px, std::string("poly ") + supportClass(p.support));
      svg.endGroup();
    }
    std::vector<double> com_margin;
    for (const BalanceSample& b : r.balance)
      com_margin.push_back(std::min(b.com_margin, b.zmp_margin));
    const std::vector<std::size_t> keep = decimateKeepingMinima(com_margin, 2000);
    std::vector<Eigen::Vector2d> com_px, zmp_px;
    for (std::size_t k : keep) {
      if (r.balance[k].com_xy.allFinite()) com_px.push_back(clampedPx(r.balance[k].com_xy));
      if (r.balance[k].zmp_xy.allFinite()) zmp_px.push_back(clampedPx(r.balance[k].zmp_xy));
    }
    svg.dots(zmp_px, paletteColour(3), 2.5);  // dots: the ZMP can jump
    svg.polyline(com_px, "series", std::string("stroke:") + paletteColour(0));
    if (!r.balance.empty()) {
      const auto worst =
          std::min_element(com_margin.begin(), com_margin.end()) - com_margin.begin();
      const BalanceSample& b = r.balance[static_cast<std::size_t>(worst)];
      svg.beginGroup("smallest margin at t = " + formatFixed(b.t, 3) + " s: CoM " +
                     mm(b.com_margin) + " mm, ZMP " + mm(b.zmp_margin) + " mm");
      if (b.com_xy.allFinite()) {
        const Eigen::Vector2d c = clampedPx(b.com_xy);
        svg.circle(c.x(), c.y(), 4.5, "worst-point");
      }
      if (b.zmp_xy.allFinite()) {
        const Eigen::Vector2d z = clampedPx(b.zmp_xy);
        svg.circle(z.x(), z.y(), 4.5, "worst-point");
      }
      svg.endGroup();
    }
    html += "<figure>" + svg.str() + "<figcaption>" + swatch(paletteColour(0)) +
            "CoM ground projection (line), " + swatch(paletteColour(3)) +
            "ZMP (dots; report.balance, " + std::to_string(r.balance.size()) +
            " samples); polygons: the support polygon of each support interval (hull of the "
            "supporting soles from FK at the interval's middle; grey double support, blue right "
            "foot, green left foot); red circles: the sample with the smallest "
            "margin." +
            (clamped ? " Points outside the view (the ZMP far outside the polygon, or "
                       "undefined) are drawn on its edge."
                     : std::string()) +
            "</figcaption></figure>";
  }
  if (!r.balance.empty()) {
    std::vector<double> vals = {0};
    const double required = parseSetting(r, "balance_margin_m", 0.0);
    vals.push_back(required * 1000);
    for (const BalanceSample& b : r.balance) {
      vals.push_back(b.com_margin * 1000);
      vals.push_back(b.zmp_margin * 1000);
    }
    // Margins far outside (the ZMP can be metres away, or undefined) are drawn on the bottom
    // edge: the view keeps at most 100 mm below the required margin.
    const double floor_mm = required * 1000 - 100;
    for (double& v : vals) v = std::max(v, floor_mm);
    const Eigen::Vector2d yr = paddedRange(vals, 0.08);
    PlotFrame f;
    f.x0 = plan.startTime();
    f.x1 = plan.endTime() > plan.startTime() ? plan.endTime() : plan.startTime() + 1;
    f.y0 = yr[0];
    f.y1 = yr[1];
    bool clipped = false;
    const auto marginPx = [&](double t, double margin) {
      double v = margin * 1000;
      if (!(v >= floor_mm)) {  // also NaN
        v = floor_mm;
        clipped = true;
      }
      return Eigen::Vector2d(f.px(t), f.py(std::min(v, f.y1)));
    };
    f.left = 70;
    f.top = 10;
    f.width = 820;
    f.height = 240;
    Svg svg(910, 300, "Balance margins over time");
    phaseBands(svg, f, plan);
    svg.axes(f, "t (s)", "margin inside polygon (mm)");
    svg.line(f.left, f.py(required * 1000), f.left + f.width, f.py(required * 1000), "margin-line");
    svg.text(f.left + f.width - 4, f.py(required * 1000) - 4, "required " + mm(required) + " mm",
             "margin-label", "end");
    std::vector<double> m;
    for (const BalanceSample& b : r.balance) m.push_back(std::min(b.com_margin, b.zmp_margin));
    const std::vector<std::size_t> keep = decimateKeepingMinima(m, 2000);
    std::vector<Eigen::Vector2d> com_px, zmp_px;
    for (std::size_t k : keep) {
      com_px.push_back(marginPx(r.balance[k].t, r.balance[k].com_margin));
      zmp_px.push_back(marginPx(r.balance[k].t, r.balance[k].zmp_margin));
    }
    svg.polyline(zmp_px, "series", std::string("stroke:") + paletteColour(3));
    svg.polyline(com_px, "series", std::string("stroke:") + paletteColour(0));
    html += "<figure>" + svg.str() + "<figcaption>" + swatch(paletteColour(0)) + "CoM margin, " +
            swatch(paletteColour(3)) +
            "ZMP margin: signed distance inside the support polygon "
            "(negative outside). Minimum CoM margin " +
            mm(r.min_com_margin) + " mm, minimum ZMP margin " + mm(r.min_zmp_margin) + " mm." +
            (clipped ? " Margins below " + formatFixed(floor_mm, 0) +
                           " mm (or undefined) are drawn on the bottom edge."
                     : std::string()) +
            "</figcaption></figure>";
  }
  (void)sp;
  return html;
}

// ---------------------------------------------------------------------------------------------
// Joint angles against their limits

std::string jointFigures(const ReportInput& in, const SampledPlan& sp) {
  const RobotModel& model = in.model;
  std::vector<int> leg_joints;
  for (const LegProfile* leg : {&in.profile.right_leg, &in.profile.left_leg})
    for (const std::string& name : leg->joints) {
      const std::optional<int> j = model.findJoint(name);
      if (j && model.joints()[static_cast<std::size_t>(*j)].q_index >= 0) leg_joints.push_back(*j);
    }
  std::set<std::string> in_plan(in.plan.jointNames().begin(), in.plan.jointNames().end());
  const double deg = 180.0 / kPi;
  std::string html = "<div class=\"small-multiples\">";
  for (int j : leg_joints) {
    const Joint& joint = model.joints()[static_cast<std::size_t>(j)];
    const auto qi = static_cast<Eigen::Index>(joint.q_index);
    std::vector<double> vals;
    for (const Eigen::VectorXd& q : sp.q) vals.push_back(q[qi] * deg);
    if (joint.limits.has_position_limits) {
      vals.push_back(joint.limits.lower * deg);
      vals.push_back(joint.limits.upper * deg);
    }
    const Eigen::Vector2d yr = paddedRange(vals, 0.06);
    PlotFrame f;
    f.x0 = in.plan.startTime();
    f.x1 = in.plan.endTime() > f.x0 ? in.plan.endTime() : f.x0 + 1;
    f.y0 = yr[0];
    f.y1 = yr[1];
    f.left = 52;
    f.top = 36;
    f.width = 300;
    f.height = 100;
    Svg svg(370, 176, "Joint " + joint.name + " against its limits");
    phaseBands(svg, f, in.plan, false);
    svg.axes(f, "t (s)", "deg", 5, 4);
    double closest = std::numeric_limits<double>::infinity();
    if (joint.limits.has_position_limits) {
      svg.line(f.left, f.py(joint.limits.lower * deg), f.left + f.width,
               f.py(joint.limits.lower * deg), "limit-line");
      svg.line(f.left, f.py(joint.limits.upper * deg), f.left + f.width,
               f.py(joint.limits.upper * deg), "limit-line");
      for (const Eigen::VectorXd& q : sp.q)
        closest = std::min({closest, q[qi] - joint.limits.lower, joint.limits.upper - q[qi]});
    }
    std::vector<Eigen::Vector2d> px;
    for (std::size_t k = 0; k < sp.t.size(); ++k)
      px.push_back({f.px(sp.t[k]), f.py(sp.q[k][qi] * deg)});
    svg.polyline(px, "series", std::string("stroke:") + paletteColour(0));
    // The verifier's limit violations of this joint, at their times.
    bool violated = false;
    for (const Violation& v : in.report.violations) {
      if ((v.kind != CheckKind::JointPosition && v.kind != CheckKind::JointVelocity) ||
          v.a != joint.name)
        continue;
      violated = true;
      const std::size_t k =
          static_cast<std::size_t>(std::lower_bound(sp.t.begin(), sp.t.end(), v.t) - sp.t.begin());
      const double y = sp.q[std::min(k, sp.q.size() - 1)][qi] * deg;
      svg.beginGroup(std::string(toString(v.kind)) + " violation at t = " + formatFixed(v.t, 3) +
                     " s: " + v.detail);
      svg.circle(f.px(v.t), f.py(std::clamp(y, f.y0, f.y1)), 5, "worst-point");
      svg.endGroup();
    }
    svg.text(f.left, 14,
             joint.name + (in_plan.count(joint.name) ? "" : " (not in the plan: held at 0)"),
             violated || closest < 0 ? "plot-title bad-text" : "plot-title");
    std::string sub = std::isfinite(closest)
                          ? "closest to a limit " + formatFixed(closest * deg, 1) + "°"
                          : std::string("no position limits");
    if (violated) sub += "; violation reported (red circle)";
    svg.text(f.left, 28, sub, violated || closest < 0 ? "tick bad-text" : "tick");
    html += svg.str();
  }
  html += "</div>";
  // Every moving joint: range used, limits, peak speed.
  html += "<details><summary>All " + std::to_string(model.nq()) +
          " moving joints: range used and limits</summary><table class=\"data\"><thead><tr>"
          "<th>joint</th><th>min (deg)</th><th>max (deg)</th><th>lower (deg)</th><th>upper "
          "(deg)</th><th>closest to a limit (deg)</th><th>peak speed (deg/s)</th><th>speed limit "
          "(deg/s)</th></tr></thead><tbody>";
  for (int i = 0; i < model.nq(); ++i) {
    const Joint& joint = model.joints()[static_cast<std::size_t>(model.jointOfQ(i))];
    double lo = std::numeric_limits<double>::infinity(), hi = -lo, speed = 0;
    for (std::size_t k = 0; k < sp.q.size(); ++k) {
      lo = std::min(lo, sp.q[k][i]);
      hi = std::max(hi, sp.q[k][i]);
      speed = std::max(speed, std::abs(sp.qdot[k][i]));
    }
    const bool lim = joint.limits.has_position_limits;
    const double closest = lim ? std::min(lo - joint.limits.lower, joint.limits.upper - hi) : 0;
    const bool over_speed = joint.limits.velocity > 0 && speed > joint.limits.velocity;
    html += std::string("<tr") + ((lim && closest < 0) || over_speed ? " class=\"bad\"" : "") +
            "><td>" + escapeXml(joint.name) + (in_plan.count(joint.name) ? "" : " (not in plan)") +
            "</td><td>" + formatFixed(lo * deg, 2) + "</td><td>" + formatFixed(hi * deg, 2) +
            "</td><td>" + (lim ? formatFixed(joint.limits.lower * deg, 2) : "-") + "</td><td>" +
            (lim ? formatFixed(joint.limits.upper * deg, 2) : "-") + "</td><td>" +
            (lim ? formatFixed(closest * deg, 2) : "-") + "</td><td>" +
            formatFixed(speed * deg, 1) + "</td><td>" +
            (joint.limits.velocity > 0 ? formatFixed(joint.limits.velocity * deg, 1) : "none") +
            "</td></tr>";
  }
  html +=
      "</tbody></table></details><p class=\"note\">Joint angles here are sampled from "
      "plan.state every " +
      formatFixed(sp.t.size() > 1
                      ? (sp.t.back() - sp.t.front()) / static_cast<double>(sp.t.size() - 1) * 1000
                      : 0,
                  1) +
      " ms for display; the verifier's limit check (see Provenance) uses its own samples and "
      "the exact extrema of the plan's polynomials.</p>";
  return html;
}

}  // namespace clearstep::reports_detail
