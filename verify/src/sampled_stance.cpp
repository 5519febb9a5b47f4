// Stance contact (flat, on the floor, not sliding) and kinematic consistency (FK reproduces the
// planner's frame tracks), at the samples.
#include "sampled_checks.h"

#include <clearstep/geometry/kinematics.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace clearstep::detail {

namespace {

std::string num(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

/** Angle between the z axis of R and world z, rad (atan2 form: accurate near 0). */
double tiltOf(const Eigen::Matrix3d& R) { return std::atan2(R.col(2).head<2>().norm(), R(2, 2)); }

/** What one stance quantity measures, for messages. */
struct Quantity {
  const char* name;
  const char* unit;
  double tolerance;
};

}  // namespace

void checkStance(const Plan& plan, const RobotModel& model, const RobotProfile& profile,
                 const PlanModelMap& map, const VerifyOptions& options,
                 VerificationReport& report) {
  const std::vector<double> samples = sampleTimes(plan, options.sample_period_s);
  report.samples = samples.size();
  const Quantity quantities[3] = {{"height", "m", options.stance_height_tolerance_m},
                                  {"tilt", "rad", options.stance_tilt_tolerance_rad},
                                  {"slide", "m", options.stance_slide_tolerance_m}};
  const double w = 0.5 * profile.sole_width;
  const Eigen::Vector3d corners_S[4] = {
      Eigen::Vector3d(profile.toe_length, w, 0), Eigen::Vector3d(profile.toe_length, -w, 0),
      Eigen::Vector3d(-profile.heel_length, -w, 0), Eigen::Vector3d(-profile.heel_length, w, 0)};
  std::size_t checked = 0;
  PoseEvaluator pe(
      plan, model, map,  // only the feet are posed
      {model.linkIndex(profile.right_leg.foot_link), model.linkIndex(profile.left_leg.foot_link)});
  for (std::size_t k = 0; k < plan.support().size(); ++k) {
    const SupportInterval& iv = plan.support()[k];
    const double tb = std::max(iv.t_begin, plan.startTime());
    const double te = std::min(iv.t_end, plan.endTime());
    if (te < tb) continue;
    std::vector<double> times{tb};
    for (double t : samples)
      if (t > tb && t < te) times.push_back(t);
    if (te > tb) times.push_back(te);
    std::vector<const LegProfile*> legs;
    if (iv.support != Support::Left) legs.push_back(&profile.right_leg);
    if (iv.support != Support::Right) legs.push_back(&profile.left_leg);
    // values[leg][quantity][time]
    std::vector<std::vector<std::vector<double>>> values(
        legs.size(), std::vector<std::vector<double>>(3, std::vector<double>(times.size())));
    std::vector<std::vector<Eigen::Vector3d>> origin(legs.size(),
                                                     std::vector<Eigen::Vector3d>(times.size()));
    std::vector<std::size_t> foot(legs.size());
    for (std::size_t f = 0; f < legs.size(); ++f)
      foot[f] = static_cast<std::size_t>(model.linkIndex(legs[f]->foot_link));
    // Per leg: the sole origin and its four corners (x, y) at the interval's start.
    std::vector<std::array<Eigen::Vector2d, 5>> reference(legs.size());
    for (std::size_t i = 0; i < times.size(); ++i) {
      const std::vector<Eigen::Isometry3d>& X_WL = pe.at(times[i]);
      for (std::size_t f = 0; f < legs.size(); ++f) {
        const Eigen::Isometry3d X_WS = X_WL[foot[f]] * legs[f]->X_FS;
        std::array<Eigen::Vector2d, 5> pts;
        pts[0] = X_WS.translation().head<2>();
        for (std::size_t c = 0; c < 4; ++c) pts[c + 1] = (X_WS * corners_S[c]).head<2>();
        if (i == 0) reference[f] = pts;
        double slide = 0;
        for (std::size_t p = 0; p < pts.size(); ++p)
          slide = std::max(slide, (pts[p] - reference[f][p]).norm());
        origin[f][i] = X_WS.translation();
        values[f][0][i] = std::abs(X_WS.translation().z());
        values[f][1][i] = tiltOf(X_WS.linear());
        values[f][2][i] = slide;
      }
    }
    checked += times.size() * legs.size();
    for (std::size_t f = 0; f < legs.size(); ++f) {
      for (int qn = 0; qn < 3; ++qn) {
        const Quantity& qty = quantities[qn];
        const std::vector<double>& v = values[f][static_cast<std::size_t>(qn)];
        std::vector<double> excess(v.size());
        for (std::size_t i = 0; i < v.size(); ++i) excess[i] = v[i] - qty.tolerance;
        for (const Stretch& s : violatingStretches(times, excess)) {
          Violation viol;
          viol.kind = CheckKind::Stance;
          viol.t = times[s.worst];
          viol.a = legs[f]->foot_link;
          viol.b = "floor";
          viol.amount = excess[s.worst];
          viol.p_WA = origin[f][s.worst];
          viol.detail = legs[f]->name + " stance sole (" + legs[f]->foot_link + ") " + qty.name +
                        " " + num(v[s.worst]) + " " + qty.unit + " at t = " + num(viol.t) +
                        " s exceeds the tolerance " + num(qty.tolerance) + " " + qty.unit +
                        (qn == 2 ? " (x-y drift from its pose at t = " + num(tb) + " s)" : "") +
                        " in support interval " + std::to_string(k) + " (" + toString(iv.support) +
                        ", '" + iv.phase + "'); from t = " + num(times[s.first]) + " to " +
                        num(times[s.last]) + " s";
          report.violations.push_back(std::move(viol));
        }
      }
    }
  }
  report.sampled.push_back("stance: sole height, tilt and x-y slide of every supporting foot at " +
                           std::to_string(checked) +
                           " foot-samples (support interval ends and samples inside)");
}

void checkKinematics(const Plan& plan, const RobotModel& model, const PlanModelMap& map,
                     const VerifyOptions& options, VerificationReport& report) {
  std::size_t checked = 0;
  std::vector<int> tracked;  // only the tracked links are posed
  for (const FrameTrack& track : plan.targets)
    if (const std::optional<int> link = model.findLink(track.link)) tracked.push_back(*link);
  PoseEvaluator pe(plan, model, map, tracked);
  for (std::size_t k = 0; k < plan.targets.size(); ++k) {
    const FrameTrack& track = plan.targets[k];
    const std::string which =
        "checkKinematics(): track " + std::to_string(k) + " (link '" + track.link + "')";
    const std::optional<int> link = model.findLink(track.link);
    if (!link)
      throw std::invalid_argument(which + " names a link that model '" + model.name() +
                                  "' does not have");
    if (track.t.size() != track.X_WF.size())
      throw std::invalid_argument(which + " has " + std::to_string(track.t.size()) + " times but " +
                                  std::to_string(track.X_WF.size()) + " poses");
    if (!track.X_LF.matrix().allFinite())
      throw std::invalid_argument(which + ": the tracked frame X_LF is not finite");
    const std::size_t n = track.t.size();
    std::vector<double> pos(n), rot(n);
    for (std::size_t i = 0; i < n; ++i) {
      if (!std::isfinite(track.t[i]) || !track.X_WF[i].matrix().allFinite())
        throw std::invalid_argument(which + ": entry " + std::to_string(i) +
                                    " has a non-finite time or pose");
      const Eigen::Isometry3d X_fk =
          pe.at(track.t[i])[static_cast<std::size_t>(*link)] * track.X_LF;
      pos[i] = (X_fk.translation() - track.X_WF[i].translation()).norm();
      rot[i] = Eigen::Quaterniond(X_fk.linear())
                   .angularDistance(Eigen::Quaterniond(track.X_WF[i].linear()));
    }
    checked += n;
    for (int quantity = 0; quantity < 2; ++quantity) {
      const bool position = quantity == 0;
      const std::vector<double>& err = position ? pos : rot;
      const double tol = position ? options.kinematic_tolerance_m : options.kinematic_tolerance_rad;
      std::vector<double> excess(n);
      for (std::size_t i = 0; i < n; ++i) excess[i] = err[i] - tol;
      for (const Stretch& s : violatingStretches(track.t, excess)) {
        Violation v;
        v.kind = CheckKind::Kinematics;
        v.t = track.t[s.worst];
        v.a = track.link;
        v.amount = excess[s.worst];
        v.p_WA = track.X_WF[s.worst].translation();
        v.detail = "FK of the plan's joints misses the planned frame of " + track.link + " by " +
                   num(err[s.worst]) + (position ? " m in position" : " rad in orientation") +
                   " at t = " + num(v.t) + " s (tolerance " + num(tol) +
                   (position ? " m" : " rad") + "); track entries " + std::to_string(s.first) +
                   " to " + std::to_string(s.last);
        report.violations.push_back(std::move(v));
      }
    }
  }
  report.sampled.push_back("kinematics: FK against " + std::to_string(plan.targets.size()) +
                           " planned frame tracks at their " + std::to_string(checked) + " times");
}

}  // namespace clearstep::detail
