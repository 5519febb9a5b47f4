#pragma once
// Private to clearstep::reports: the pieces of the HTML report (figures, 3D view) and what they
// share (the sampled plan, the worst instant).
#include <clearstep/reports/report_input.h>

#include "plan_sampling.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <optional>
#include <string>
#include <vector>

namespace clearstep::reports_detail {

/** The plan evaluated at the figure sample times. */
struct SampledPlan {
  std::vector<double> t;                             ///< s
  std::vector<PlanState> states;                     ///< plan.state(t[k])
  std::vector<Eigen::VectorXd> q;                    ///< model configuration at t[k]
  std::vector<Eigen::VectorXd> qdot;                 ///< model velocity at t[k]
  std::vector<std::vector<Eigen::Isometry3d>> X_WL;  ///< link poses at t[k]
};

SampledPlan samplePlan(const PlanSampler& sampler, double period, const char* fn);

/** The instant the report is about: the worst violation, else the first undecided case, else
 *  the smallest clearance. */
struct FocusInstant {
  bool valid = false;
  double t = 0;                               ///< s
  std::string a, b;                           ///< the pair (or joint in a)
  std::string what;                           ///< one line, e.g. "worst violation: ..."
  std::optional<Eigen::Vector3d> p_WA, p_WB;  ///< witness points when known, m
};
FocusInstant focusInstant(const VerificationReport& report);

/** The collision case with the least clearance (obstacle pairs only when `obstacle_only`): the
 *  collision violation furthest inside its margin (with witnesses), else (all kinds only) the
 *  smallest report.clearance sample, else the pair with the smallest min_distance - margin. */
FocusInstant worstClearance(const VerificationReport& report, bool obstacle_only);

/** The closest pairs by min_distance - margin (at most n), as indices into report.pairs. */
std::vector<std::size_t> closestPairs(const VerificationReport& report, std::size_t n);

/** Figures (HTML fragments: an <svg> and its legend). */
std::string sagittalFigure(const ReportInput& in, const SampledPlan& sp);
std::string clearanceFigure(const ReportInput& in);
std::string balanceFigures(const ReportInput& in, const SampledPlan& sp);
std::string jointFigures(const ReportInput& in, const SampledPlan& sp);

/** The interactive 3D view (HTML fragment with its data and scripts), or a notice saying why it
 *  is unavailable. `three_js_used` receives the inlined file's path (empty if none). */
std::string scene3dSection(const ReportInput& in, const PlanSampler& sampler,
                           std::string* three_js_used);

/** The whole HTML page; `three_js_used` receives the inlined three.js path (empty if none). */
std::string renderHtml(const ReportInput& in, std::string* three_js_used);

/** Name of a support state for people: "double support", "right foot", "left foot". */
const char* supportLabel(Support s);

}  // namespace clearstep::reports_detail
