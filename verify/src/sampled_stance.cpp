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

/** One support interval of the stance check: its times (start, the samples inside, end) and
 *  what was measured at them. */
struct StanceInterval {
  std::size_t index = 0;  ///< in plan.support()
  double tb = 0, te = 0;  ///< s
  std::vector<double> times;
  std::size_t next = 1;  ///< the entry of times the next sample inside fills
  std::vector<const LegProfile*> legs;
  std::vector<std::size_t> foot;
  /** values[leg][quantity][time] */
  std::vector<std::vector<std::vector<double>>> values;
  std::vector<std::vector<Eigen::Vector3d>> origin;
  /** Per leg: the sole origin and its four corners (x, y) at the interval's start. */
  std::vector<std::array<Eigen::Vector2d, 5>> reference;
};

/** checkStance() fed by a shared pass over the samples (see makeStanceCheck()). */
class StanceCheck final : public SampleConsumer {
 public:
  StanceCheck(const Plan& p, const RobotModel& model, const RobotProfile& prof,
              const PlanModelMap& map, const VerifyOptions& options,
              const std::vector<double>& sample_times)
      : plan_(p),
        profile_(prof),
        quantities_{{"height", "m", options.stance_height_tolerance_m},
                    {"tilt", "rad", options.stance_tilt_tolerance_rad},
                    {"slide", "m", options.stance_slide_tolerance_m}},
        feet_{model.linkIndex(prof.right_leg.foot_link), model.linkIndex(prof.left_leg.foot_link)},
        pe_(p, model, map, feet_),  // only the feet are posed
        samples_(sample_times.size()) {
    const double w = 0.5 * profile_.sole_width;
    corners_S_[0] = Eigen::Vector3d(profile_.toe_length, w, 0);
    corners_S_[1] = Eigen::Vector3d(profile_.toe_length, -w, 0);
    corners_S_[2] = Eigen::Vector3d(-profile_.heel_length, -w, 0);
    corners_S_[3] = Eigen::Vector3d(-profile_.heel_length, w, 0);
    for (std::size_t k = 0; k < plan_.support().size(); ++k) {
      const SupportInterval& iv = plan_.support()[k];
      StanceInterval s;
      s.index = k;
      s.tb = std::max(iv.t_begin, plan_.startTime());
      s.te = std::min(iv.t_end, plan_.endTime());
      if (s.te < s.tb) continue;
      s.times.push_back(s.tb);
      for (double t : sample_times)
        if (t > s.tb && t < s.te) s.times.push_back(t);
      if (s.te > s.tb) s.times.push_back(s.te);
      if (iv.support != Support::Left) s.legs.push_back(&profile_.right_leg);
      if (iv.support != Support::Right) s.legs.push_back(&profile_.left_leg);
      s.values.assign(s.legs.size(),
                      std::vector<std::vector<double>>(3, std::vector<double>(s.times.size())));
      s.origin.assign(s.legs.size(), std::vector<Eigen::Vector3d>(s.times.size()));
      for (const LegProfile* leg : s.legs)
        s.foot.push_back(static_cast<std::size_t>(model.linkIndex(leg->foot_link)));
      s.reference.resize(s.legs.size());
      measure(s, 0, pe_.at(s.tb));
      intervals_.push_back(std::move(s));
    }
  }

  const std::vector<int>& links() const override { return feet_; }

  void sample(double t, const std::vector<Eigen::Isometry3d>& X_WL) override {
    for (StanceInterval& s : intervals_) {
      if (!(t > s.tb && t < s.te)) continue;
      if (s.next + 1 >= s.times.size() || s.times[s.next] != t)  // the last entry is the end
        throw std::logic_error("StanceCheck::sample(): t = " + num(t) +
                               " s is not one of the sample times it was made for");
      measure(s, s.next++, X_WL);
    }
  }

  void finish(VerificationReport& report) override {
    report.samples = samples_;
    for (StanceInterval& s : intervals_) {
      if (s.te > s.tb) measure(s, s.times.size() - 1, pe_.at(s.te));
      checked_ += s.times.size() * s.legs.size();
      appendViolations(s, report);
    }
    report.sampled.push_back(
        "stance: sole height, tilt and x-y slide of every supporting foot at " +
        std::to_string(checked_) + " foot-samples (support interval ends and samples inside)");
  }

 private:
  const Plan& plan_;
  const RobotProfile& profile_;
  Quantity quantities_[3];
  Eigen::Vector3d corners_S_[4];
  std::vector<int> feet_;
  PoseEvaluator pe_;  ///< the feet at the intervals' ends
  std::vector<StanceInterval> intervals_;
  std::size_t samples_ = 0, checked_ = 0;

  /** Height, tilt and slide of the interval's stance soles at times[i] from the poses there. */
  void measure(StanceInterval& s, std::size_t i, const std::vector<Eigen::Isometry3d>& X_WL) {
    for (std::size_t f = 0; f < s.legs.size(); ++f) {
      const Eigen::Isometry3d X_WS = composePoses(X_WL[s.foot[f]], s.legs[f]->X_FS);
      std::array<Eigen::Vector2d, 5> pts;
      pts[0] = X_WS.translation().head<2>();
      for (std::size_t c = 0; c < 4; ++c) pts[c + 1] = (X_WS * corners_S_[c]).head<2>();
      if (i == 0) s.reference[f] = pts;
      double slide = 0;
      for (std::size_t p = 0; p < pts.size(); ++p)
        slide = std::max(slide, (pts[p] - s.reference[f][p]).norm());
      s.origin[f][i] = X_WS.translation();
      s.values[f][0][i] = std::abs(X_WS.translation().z());
      s.values[f][1][i] = tiltOf(X_WS.linear());
      s.values[f][2][i] = slide;
    }
  }

  void appendViolations(const StanceInterval& s, VerificationReport& report) const {
    const SupportInterval& iv = plan_.support()[s.index];
    for (std::size_t f = 0; f < s.legs.size(); ++f) {
      const LegProfile& leg = *s.legs[f];
      for (int qn = 0; qn < 3; ++qn) {
        const Quantity& qty = quantities_[qn];
        const std::vector<double>& v = s.values[f][static_cast<std::size_t>(qn)];
        std::vector<double> excess(v.size());
        for (std::size_t i = 0; i < v.size(); ++i) excess[i] = v[i] - qty.tolerance;
        for (const Stretch& st : violatingStretches(s.times, excess)) {
          Violation viol;
          viol.kind = CheckKind::Stance;
          viol.t = s.times[st.worst];
          viol.a = leg.foot_link;
          viol.b = "floor";
          viol.amount = excess[st.worst];
          viol.p_WA = s.origin[f][st.worst];
          viol.detail = leg.name + " stance sole (" + leg.foot_link + ") " + qty.name + " " +
                        num(v[st.worst]) + " " + qty.unit + " at t = " + num(viol.t) +
                        " s exceeds the tolerance " + num(qty.tolerance) + " " + qty.unit +
                        (qn == 2 ? " (x-y drift from its pose at t = " + num(s.tb) + " s)" : "") +
                        " in support interval " + std::to_string(s.index) + " (" +
                        toString(iv.support) + ", '" + iv.phase +
                        "'); from t = " + num(s.times[st.first]) + " to " + num(s.times[st.last]) +
                        " s";
          report.violations.push_back(std::move(viol));
        }
      }
    }
  }
};

}  // namespace

std::unique_ptr<SampleConsumer> makeStanceCheck(const Plan& plan, const RobotModel& model,
                                                const RobotProfile& profile,
                                                const PlanModelMap& map,
                                                const VerifyOptions& options,
                                                const std::vector<double>& samples) {
  return std::make_unique<StanceCheck>(plan, model, profile, map, options, samples);
}

void checkStance(const Plan& plan, const RobotModel& model, const RobotProfile& profile,
                 const PlanModelMap& map, const VerifyOptions& options,
                 VerificationReport& report) {
  const std::vector<double> samples = sampleTimes(plan, options.sample_period_s);
  const std::unique_ptr<SampleConsumer> check =
      makeStanceCheck(plan, model, profile, map, options, samples);
  feedSamples(plan, model, map, samples, {check.get()});
  check->finish(report);
}

void checkKinematics(const Plan& plan, const RobotModel& model, const PlanModelMap& map,
                     const VerifyOptions& options, VerificationReport& report) {
  const std::size_t n_tracks = plan.targets.size();
  std::vector<int> link_of(n_tracks);
  auto which = [&](std::size_t k) {
    return "checkKinematics(): track " + std::to_string(k) + " (link '" + plan.targets[k].link +
           "')";
  };
  for (std::size_t k = 0; k < n_tracks; ++k) {
    const FrameTrack& track = plan.targets[k];
    const std::optional<int> link = model.findLink(track.link);
    if (!link)
      throw std::invalid_argument(which(k) + " names a link that model '" + model.name() +
                                  "' does not have");
    if (track.t.size() != track.X_WF.size())
      throw std::invalid_argument(which(k) + " has " + std::to_string(track.t.size()) +
                                  " times but " + std::to_string(track.X_WF.size()) + " poses");
    if (!track.X_LF.matrix().allFinite())
      throw std::invalid_argument(which(k) + ": the tracked frame X_LF is not finite");
    for (std::size_t i = 0; i < track.t.size(); ++i)
      if (!std::isfinite(track.t[i]) || !track.X_WF[i].matrix().allFinite())
        throw std::invalid_argument(which(k) + ": entry " + std::to_string(i) +
                                    " has a non-finite time or pose");
    link_of[k] = *link;
  }
  PoseEvaluator pe(plan, model, map, link_of);  // only the tracked links are posed
  // FK of each track's link frame at its times. Tracks with the same times (the planner's feet
  // and waist) share one evaluation per time.
  std::vector<std::vector<Eigen::Isometry3d>> X_fk(n_tracks);
  for (std::size_t k = 0; k < n_tracks; ++k) {
    if (!X_fk[k].empty() || plan.targets[k].t.empty()) continue;
    std::vector<std::size_t> group;
    for (std::size_t j = k; j < n_tracks; ++j)
      if (X_fk[j].empty() && plan.targets[j].t == plan.targets[k].t) group.push_back(j);
    for (std::size_t j : group) X_fk[j].resize(plan.targets[k].t.size());
    for (std::size_t i = 0; i < plan.targets[k].t.size(); ++i) {
      const std::vector<Eigen::Isometry3d>& X_WL = pe.at(plan.targets[k].t[i]);
      for (std::size_t j : group)
        X_fk[j][i] = composePoses(X_WL[static_cast<std::size_t>(link_of[j])], plan.targets[j].X_LF);
    }
  }
  std::size_t checked = 0;
  for (std::size_t k = 0; k < n_tracks; ++k) {
    const FrameTrack& track = plan.targets[k];
    const std::size_t n = track.t.size();
    std::vector<double> pos(n), rot(n);
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Isometry3d& X = X_fk[k][i];
      pos[i] = (X.translation() - track.X_WF[i].translation()).norm();
      rot[i] = Eigen::Quaterniond(X.linear())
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
