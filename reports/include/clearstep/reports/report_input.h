#pragma once
/** @file What the report writers read: the verification report and the inputs it is about. */
#include <clearstep/geometry/profile.h>
#include <clearstep/geometry/robot_model.h>
#include <clearstep/planner/plan.h>
#include <clearstep/verify/report.h>
#include <clearstep/verify/scene.h>

#include <cstddef>
#include <string>

namespace clearstep {

/** Options of the HTML report (the CSV, JSON and JUnit files have none). */
struct ReportOptions {
  /** Period of the 3D view's frames (link poses from FK of plan.state), s. Raised when the plan
   *  would need more than kMaxAnimationFrames frames. */
  double animation_period_s = 0.02;
  /** Period at which plan.state is sampled for the figures (foot paths, joint angles), s;
   *  raised when the plan would need more than kMaxPlotSamples samples. */
  double plot_period_s = 0.005;
  /** three.js file to inline (three.cjs or three.min.js; a CommonJS or UMD build). Empty:
   *  $CLEARSTEP_THREE_JS, then the locations of findThreeJs(). When none is readable the HTML
   *  has no 3D view and says so. */
  std::string three_js_path;
  bool embed_3d = true;  ///< false: no 3D view (smaller file), the page says it was disabled
};

/** Most frames the 3D view embeds. */
inline constexpr std::size_t kMaxAnimationFrames = 3000;
/** Most samples of plan.state the figures use. */
inline constexpr std::size_t kMaxPlotSamples = 4000;

/** Everything a report is written from. Holds references: the referenced objects must outlive
 *  it. The plan's joints must be moving joints of the model, and the plan's robot name the
 *  model's (as verify() requires). */
struct ReportInput {
  const VerificationReport& report;
  const Plan& plan;
  const RobotModel& model;
  const RobotProfile& profile;
  const Scene& scene;
  std::string title = "clearstep safety report";
  ReportOptions options = {};
};

}  // namespace clearstep
