// Cross-validation of the planner's 2D sagittal signed-area check against the 3D check.
#include "sampled_checks.h"

#include <clearstep/geometry/kinematics.h>
#include <clearstep/geometry/predicates.h>

#include <algorithm>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace clearstep::detail {

namespace {

constexpr std::size_t kMaxMissTimes = 100;

/** One leg part of the 2D check. */
struct Part {
  std::string name;     ///< "right thigh", ...
  int frame_link = -1;  ///< link whose frame the outline is given in
  int link = -1;        ///< link the 3D oracle is asked about
  const std::vector<Point2>* outline = nullptr;
};

/** The link moved by the leg's last joint: the ankle frame of the foot outline. */
int ankleLink(const RobotModel& model, const LegProfile& leg) {
  if (leg.joints.empty())
    throw std::invalid_argument("crossValidateSagittal(): the " + leg.name +
                                " leg of the profile lists no joints");
  return model.joints()[static_cast<std::size_t>(model.jointIndex(leg.joints.back()))].child_link;
}

bool intersectsAny(const std::vector<Point2>& outline, const std::vector<Rect2>& rects) {
  for (const Rect2& r : rects) {
    const bool hit = outline.size() == 2
                         ? segmentIntersectsRect(outline[0], outline[1], r, Arithmetic::Exact)
                         : polygonIntersectsRect(outline, r, Arithmetic::Exact);
    if (hit) return true;
  }
  return false;
}

}  // namespace

Rect2 sagittalRect(const SceneBox& box, double margin) {
  Rect2 r;
  r.x_min = box.p_WC.x() - 0.5 * box.size.x() - margin;
  r.x_max = box.p_WC.x() + 0.5 * box.size.x() + margin;
  r.z_min = std::max(0.0, box.p_WC.z() - 0.5 * box.size.z() - margin);
  r.z_max = box.p_WC.z() + 0.5 * box.size.z() + margin;
  return r;
}

namespace {

/** crossValidateSagittal() fed by a shared pass over the samples (see makeSagittalCheck()). */
class SagittalCheck final : public SampleConsumer {
 public:
  SagittalCheck(const RobotModel& model, const RobotProfile& profile, const Scene& scene,
                const VerifyOptions& options, ObstacleProximity proximity3d)
      : proximity3d_(std::move(proximity3d)) {
    if (!proximity3d_)
      throw std::invalid_argument("crossValidateSagittal(): no 3D proximity oracle given");
    for (const SceneBox& box : scene.obstacles)
      rects_.push_back(sagittalRect(box, options.obstacle_margin_m));

    for (const LegProfile* leg : {&profile.right_leg, &profile.left_leg}) {
      parts_.push_back({leg->name + " thigh", model.linkIndex(leg->thigh_link),
                        model.linkIndex(leg->thigh_link), &profile.outline.thigh});
      parts_.push_back({leg->name + " shank", model.linkIndex(leg->shank_link),
                        model.linkIndex(leg->shank_link), &profile.outline.shank});
      parts_.push_back({leg->name + " foot", ankleLink(model, *leg),
                        model.linkIndex(leg->foot_link), &profile.outline.foot});
    }
    for (const Part& p : parts_)
      if (p.outline->empty())
        throw std::invalid_argument("crossValidateSagittal(): the profile's outline for the " +
                                    p.name + " is empty");

    out_.resize(parts_.size());
    for (std::size_t i = 0; i < parts_.size(); ++i) out_[i].part = parts_[i].name;
    for (const Part& p : parts_) {
      posed_links_.push_back(p.frame_link);
      posed_links_.push_back(p.link);
    }
  }

  const std::vector<int>& links() const override { return posed_links_; }

  void sample(double t, const std::vector<Eigen::Isometry3d>& X_WL) override {
    ++samples_;
    for (std::size_t i = 0; i < parts_.size(); ++i) {
      const Part& part = parts_[i];
      const Eigen::Isometry3d& X_WF = X_WL[static_cast<std::size_t>(part.frame_link)];
      posed_.clear();
      for (const Point2& p : *part.outline) {
        const Eigen::Vector3d p_W = transformPoint(X_WF, Eigen::Vector3d(p.x(), 0.0, p.y()));
        posed_.emplace_back(p_W.x(), p_W.z());
      }
      const bool unsafe2d = intersectsAny(posed_, rects_);
      const bool unsafe3d = proximity3d_(t, part.link, X_WL);
      SagittalConfusion& c = out_[i];
      if (unsafe2d && unsafe3d) {
        ++c.both_unsafe;
      } else if (unsafe2d) {
        ++c.unsafe2d_safe3d;
      } else if (unsafe3d) {
        ++c.safe2d_unsafe3d;
        if (c.miss_times.size() < kMaxMissTimes) c.miss_times.push_back(t);
      } else {
        ++c.both_safe;
      }
    }
  }

  void finish(VerificationReport& report) override {
    report.samples = samples_;
    report.sagittal.insert(report.sagittal.end(), out_.begin(), out_.end());
    report.sampled.push_back("sagittal cross-validation: the 2D signed-area check of " +
                             std::to_string(parts_.size()) + " leg parts against " +
                             std::to_string(rects_.size()) + " obstacle rectangles at " +
                             std::to_string(samples_) + " samples, compared with 3D");
  }

 private:
  ObstacleProximity proximity3d_;
  std::vector<Rect2> rects_;
  std::vector<Part> parts_;
  std::vector<int> posed_links_;  ///< only the legs' links are posed
  std::vector<SagittalConfusion> out_;
  std::size_t samples_ = 0;    ///< sample() calls
  std::vector<Point2> posed_;  ///< scratch: an outline in W x-z
};

}  // namespace

std::unique_ptr<SampleConsumer> makeSagittalCheck(const RobotModel& model,
                                                  const RobotProfile& profile, const Scene& scene,
                                                  const VerifyOptions& options,
                                                  ObstacleProximity proximity3d) {
  return std::make_unique<SagittalCheck>(model, profile, scene, options, std::move(proximity3d));
}

void crossValidateSagittal(const Plan& plan, const RobotModel& model, const RobotProfile& profile,
                           const Scene& scene, const PlanModelMap& map,
                           const VerifyOptions& options, const ObstacleProximity& proximity3d,
                           VerificationReport& report) {
  const std::unique_ptr<SampleConsumer> check =
      makeSagittalCheck(model, profile, scene, options, proximity3d);
  const std::vector<double> samples = sampleTimes(plan, options.sample_period_s);
  feedSamples(plan, model, map, samples, {check.get()});
  check->finish(report);
}

}  // namespace clearstep::detail
