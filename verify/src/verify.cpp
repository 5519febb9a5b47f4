#include <clearstep/verify/verify.h>

#include "certify.h"
#include "collision_model.h"
#include "sampled_checks.h"

#include <clearstep/geometry/kinematics.h>
#include <clearstep/geometry/mesh_io.h>

#include <CGAL/version.h>
#include <fcl/config.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <memory>
#include <sstream>
#include <stdexcept>

namespace clearstep {

const char* toString(Verdict verdict) {
  switch (verdict) {
    case Verdict::CertifiedSafe:
      return "certified-safe";
    case Verdict::Unsafe:
      return "unsafe";
    case Verdict::Unknown:
      return "unknown";
  }
  return "unknown";
}

const char* toString(CheckKind kind) {
  switch (kind) {
    case CheckKind::Obstacle:
      return "obstacle";
    case CheckKind::SelfCollision:
      return "self-collision";
    case CheckKind::Floor:
      return "floor";
    case CheckKind::JointPosition:
      return "joint-position";
    case CheckKind::JointVelocity:
      return "joint-velocity";
    case CheckKind::Balance:
      return "balance";
    case CheckKind::Stance:
      return "stance";
    case CheckKind::Kinematics:
      return "kinematics";
    case CheckKind::Sagittal:
      return "sagittal";
  }
  return "unknown";
}

namespace {

std::string num(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

void requireFiniteNonNegative(const char* name, double v) {
  if (!std::isfinite(v) || v < 0)
    throw std::invalid_argument(std::string("VerifyOptions::validate(): ") + name + " = " + num(v) +
                                " must be finite and >= 0");
}

void requirePositive(const char* name, double v) {
  if (!std::isfinite(v) || !(v > 0))
    throw std::invalid_argument(std::string("VerifyOptions::validate(): ") + name + " = " + num(v) +
                                " must be finite and > 0");
}

std::map<std::string, std::string> settingsOf(const VerifyOptions& o) {
  auto b = [](bool v) { return std::string(v ? "true" : "false"); };
  return {{"obstacle_margin_m", num(o.obstacle_margin_m)},
          {"self_margin_m", num(o.self_margin_m)},
          {"floor_tolerance_m", num(o.floor_tolerance_m)},
          {"sample_period_s", num(o.sample_period_s)},
          {"ambiguity_band_m", num(o.ambiguity_band_m)},
          {"max_bisection_depth", std::to_string(o.max_bisection_depth)},
          {"stance_height_tolerance_m", num(o.stance_height_tolerance_m)},
          {"stance_tilt_tolerance_rad", num(o.stance_tilt_tolerance_rad)},
          {"stance_slide_tolerance_m", num(o.stance_slide_tolerance_m)},
          {"kinematic_tolerance_m", num(o.kinematic_tolerance_m)},
          {"kinematic_tolerance_rad", num(o.kinematic_tolerance_rad)},
          {"balance_margin_m", num(o.balance_margin_m)},
          {"check_obstacles", b(o.check_obstacles)},
          {"check_self", b(o.check_self)},
          {"check_floor", b(o.check_floor)},
          {"check_sagittal", b(o.check_sagittal)},
          {"check_stance", b(o.check_stance)},
          {"check_limits", b(o.check_limits)},
          {"check_balance", b(o.check_balance)},
          {"check_kinematics", b(o.check_kinematics)},
          {"check_zmp", b(o.check_zmp)},
          {"threads", std::to_string(o.threads)}};
}

}  // namespace

void VerifyOptions::validate() const {
  requireFiniteNonNegative("obstacle_margin_m", obstacle_margin_m);
  requireFiniteNonNegative("self_margin_m", self_margin_m);
  requireFiniteNonNegative("floor_tolerance_m", floor_tolerance_m);
  requirePositive("sample_period_s", sample_period_s);
  requireFiniteNonNegative("ambiguity_band_m", ambiguity_band_m);
  requireFiniteNonNegative("stance_height_tolerance_m", stance_height_tolerance_m);
  requireFiniteNonNegative("stance_tilt_tolerance_rad", stance_tilt_tolerance_rad);
  requireFiniteNonNegative("stance_slide_tolerance_m", stance_slide_tolerance_m);
  requireFiniteNonNegative("kinematic_tolerance_m", kinematic_tolerance_m);
  requireFiniteNonNegative("kinematic_tolerance_rad", kinematic_tolerance_rad);
  if (!std::isfinite(balance_margin_m))
    throw std::invalid_argument("VerifyOptions::validate(): balance_margin_m = " +
                                num(balance_margin_m) + " must be finite");
  if (max_bisection_depth < 1 || max_bisection_depth > 60)
    throw std::invalid_argument("VerifyOptions::validate(): max_bisection_depth = " +
                                std::to_string(max_bisection_depth) + " must be in [1, 60]");
  if (max_samples < 2)
    throw std::invalid_argument("VerifyOptions::validate(): max_samples = " +
                                std::to_string(max_samples) + " must be >= 2");
  if (max_queries < 1)
    throw std::invalid_argument("VerifyOptions::validate(): max_queries = " +
                                std::to_string(max_queries) + " must be >= 1");
  if (threads < 1 || threads > 256)
    throw std::invalid_argument("VerifyOptions::validate(): threads = " + std::to_string(threads) +
                                " must be in [1, 256]");
  if (floor_tolerance_m > 0.05)
    throw std::invalid_argument(
        "VerifyOptions::validate(): floor_tolerance_m = " + num(floor_tolerance_m) +
        " m is larger than 0.05 m: a unit mistake?");
  if (ambiguity_band_m > std::max(obstacle_margin_m, self_margin_m) && ambiguity_band_m > 1e-3)
    throw std::invalid_argument("VerifyOptions::validate(): ambiguity_band_m = " +
                                num(ambiguity_band_m) + " m is larger than the margins");
}

VerificationReport verify(const Plan& plan, const RobotModel& model, const RobotProfile& profile,
                          const Scene& scene, const VerifyOptions& options) {
  options.validate();
  {
    const double samples = (plan.endTime() - plan.startTime()) / options.sample_period_s + 1;
    if (!(samples <= static_cast<double>(options.max_samples)))
      throw std::invalid_argument(
          "verify(): the plan's " + num(plan.endTime() - plan.startTime()) +
          " s at a sample period of " + num(options.sample_period_s) + " s needs " +
          num(std::ceil(samples)) +
          " samples, more than max_samples = " + std::to_string(options.max_samples));
  }
  for (const SceneBox& b : scene.obstacles)
    if (!b.p_WC.allFinite() || !b.size.allFinite() || (b.size.array() <= 0).any())
      throw std::invalid_argument("verify(): obstacle '" + b.name +
                                  "' has a non-finite or non-positive size");
  VerificationReport report;
  report.settings = settingsOf(options);
  report.versions = {
      {"clearstep", CLEARSTEP_VERSION},
      {"fcl", FCL_VERSION},
      {"cgal", CGAL_VERSION_STR},
      {"assimp", assimpVersion()},
      {"eigen", std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) +
                    "." + std::to_string(EIGEN_MINOR_VERSION)}};
  for (const Link& l : model.links()) {
    std::string h;
    for (const LinkGeometry& g : l.collision) h += (h.empty() ? "" : "+") + g.hash;
    if (!h.empty()) report.mesh_hashes[l.name] = h;
  }
  report.duration = plan.endTime() - plan.startTime();

  std::vector<std::string> missing;
  const detail::PlanModelMap map = detail::mapPlanToModel(plan, model, &missing);
  if (!missing.empty() && !options.allow_missing_joints) {
    std::string names;
    for (std::size_t i = 0; i < missing.size(); ++i) {
      if (i == 8) {
        names += ", ... (" + std::to_string(missing.size() - 8) + " more)";
        break;
      }
      names += (i ? ", " : "") + missing[i];
    }
    throw std::invalid_argument(
        "verify(): the plan lists " + std::to_string(plan.jointNames().size()) + " joints but " +
        std::to_string(missing.size()) + " movable joint(s) of model '" + model.name() +
        "' are not among them: " + names +
        " (a joint the plan does not command has no known position; allow_missing_joints / "
        "--allow-missing-joints holds them at 0)");
  }
  const detail::CollisionModel cm = detail::buildCollisionModel(model, scene);
  const std::vector<detail::PairSpec> pairs =
      detail::collisionPairs(plan, model, profile, cm, options);
  // Every joint's critical points, for the certification's motion bounds and the limit check.
  const std::vector<detail::PieceCriticalPoints> joint_critical = detail::jointCriticalPoints(plan);
  detail::CertificationResult cert =
      detail::certifyCollisions(plan, model, cm, map, pairs, options, false, true, &joint_critical);
  report.pairs = std::move(cert.pairs);
  report.violations = std::move(cert.violations);
  report.undecided = std::move(cert.undecided);
  report.clearance = std::move(cert.clearance);
  report.exact = std::move(cert.exact);
  report.certified_fraction = 1.0;
  for (const PairResult& p : report.pairs)
    report.certified_fraction = std::min(report.certified_fraction, p.certified_fraction);
  report.certified.push_back("collision: " + std::to_string(report.pairs.size()) +
                             " pairs (obstacle, self, floor) in continuous time");

  const std::vector<double> samples = detail::sampleTimes(plan, options.sample_period_s);
  report.samples = samples.size();
  if (options.check_limits) {
    detail::checkJointLimits(plan, model, map, options, report, joint_critical);
    report.sampled.push_back(
        "joint limits: at samples and at the extrema of the polynomial pieces");
  }
  // Balance, stance and the sagittal check look at the same samples: one pass of plan
  // evaluation and FK serves them (driven by balance when it runs). Their results are
  // appended in the order the checks are listed here; an exception a check's construction
  // throws is thrown where the check comes, as when each check made its own pass.
  std::unique_ptr<detail::SampleConsumer> stance, sagittal;
  std::exception_ptr stance_error, sagittal_error;
  std::vector<detail::SampleConsumer*> consumers;
  if (options.check_stance) {
    try {
      stance = detail::makeStanceCheck(plan, model, profile, map, options, samples);
      consumers.push_back(stance.get());
    } catch (...) {
      stance_error = std::current_exception();
    }
  }
  const bool check_sagittal = options.check_sagittal && !scene.obstacles.empty();
  if (check_sagittal) {
    try {
      sagittal = detail::makeSagittalCheck(model, profile, scene, options,
                                           detail::obstacleProximity(cm, options, &pairs, &cert));
      consumers.push_back(sagittal.get());
    } catch (...) {
      sagittal_error = std::current_exception();
    }
  }
  if (options.check_balance) {
    detail::checkBalance(plan, model, profile, map, options, report, consumers);
    report.sampled.push_back("balance (CoM, ZMP): at samples");
  } else {
    detail::feedSamples(plan, model, map, samples, consumers);
  }
  if (options.check_stance) {
    if (stance_error) std::rethrow_exception(stance_error);
    stance->finish(report);
    report.sampled.push_back("stance contact: at samples");
  }
  if (options.check_kinematics && !plan.targets.empty()) {
    detail::checkKinematics(plan, model, map, options, report);
    report.sampled.push_back("kinematic consistency: at the planned frames' times");
  }
  if (check_sagittal) {
    if (sagittal_error) std::rethrow_exception(sagittal_error);
    sagittal->finish(report);
    report.sampled.push_back("sagittal 2D cross-validation: at samples");
  }
  for (const std::string& m : missing)
    report.sampled.push_back("note: model joint '" + m + "' is not in the plan and held at 0");

  // Verdict: any violation is Unsafe; otherwise anything undecided is Unknown.
  std::vector<Violation> deciding;
  for (const Violation& v : report.violations)
    if (v.kind != CheckKind::Sagittal) deciding.push_back(v);
  if (!deciding.empty()) {
    report.verdict = Verdict::Unsafe;
    const auto first =
        std::min_element(deciding.begin(), deciding.end(),
                         [](const Violation& a, const Violation& b) { return a.t < b.t; });
    report.first_violation = *first;
    // Worst: the deepest collision if any, else the largest amount.
    const Violation* worst = nullptr;
    for (const Violation& v : deciding) {
      const bool collision = v.kind == CheckKind::Obstacle || v.kind == CheckKind::SelfCollision ||
                             v.kind == CheckKind::Floor;
      if (!worst) {
        worst = &v;
        continue;
      }
      const bool worst_collision = worst->kind == CheckKind::Obstacle ||
                                   worst->kind == CheckKind::SelfCollision ||
                                   worst->kind == CheckKind::Floor;
      if (collision && (!worst_collision || v.amount > worst->amount)) worst = &v;
      if (!collision && !worst_collision && v.amount > worst->amount) worst = &v;
    }
    report.worst_violation = *worst;
    report.summary = std::to_string(deciding.size()) +
                     " violation(s); first: " + toString(first->kind) + " " + first->a +
                     (first->b.empty() ? "" : " / " + first->b) + " at t = " + num(first->t) + " s";
  } else if (!report.undecided.empty() || report.certified_fraction < 1.0) {
    report.verdict = Verdict::Unknown;
    report.summary = std::to_string(report.undecided.size()) +
                     " interval(s) could not be certified; certified fraction " +
                     num(report.certified_fraction);
  } else {
    report.verdict = Verdict::CertifiedSafe;
    report.summary = "all " + std::to_string(report.pairs.size()) +
                     " pairs certified over the whole plan; sampled checks passed";
  }
  return report;
}

}  // namespace clearstep
