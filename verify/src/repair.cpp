// repair(): plan, verify, shrink the step or lower the waist, plan again (repair.h).
#include <clearstep/verify/repair.h>
#include <clearstep/verify/scene.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace clearstep {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string mm(double metres) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(1) << metres * 1000 << " mm";
  return s.str();
}

std::string seconds(double t) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(3) << t << " s";
  return s.str();
}

std::string describe(const Violation& v) {
  std::string text = std::string(toString(v.kind)) + " " + v.a;
  if (!v.b.empty()) text += " / " + v.b;
  return text + " at t = " + seconds(v.t);
}

/** The problem that decides the verdict: the worst violation, else the first undecided. */
const Violation* decidingProblem(const VerificationReport& report) {
  if (report.worst_violation) return &*report.worst_violation;
  if (report.first_violation) return &*report.first_violation;
  if (!report.violations.empty()) return &report.violations.front();
  if (!report.undecided.empty()) return &report.undecided.front();
  return nullptr;
}

/** Smallest distance - margin over the obstacle and self-collision pairs whose distance was
 *  measured (queried at least once), m; if there is none, over all pairs. Left out: a pair
 *  certified by bounds alone, whose min_distance is its certified lower bound, which
 *  certification makes just exceed the margin whatever the real distance (a head 1 m from a
 *  foot can show 6 mm), and the floor pairs, where a swing sole touches the floor at every
 *  lift-off and touch-down by design (always floor_tolerance_m): as a measure of a plan either
 *  would be noise. */
double minClearance(const VerificationReport& report) {
  double measured = std::numeric_limits<double>::infinity(), any = measured;
  for (const PairResult& p : report.pairs) {
    any = std::min(any, p.min_distance - p.margin);
    if (p.queries > 0 && p.kind != CheckKind::Floor)
      measured = std::min(measured, p.min_distance - p.margin);
  }
  return std::isfinite(measured) ? measured : any;
}

}  // namespace

void RepairOptions::validate() const {
  auto bad = [](const std::string& field, double value, const char* rule) {
    std::ostringstream s;
    s << "RepairOptions::validate(): " << field << " = " << value << " " << rule;
    throw std::invalid_argument(s.str());
  };
  if (!std::isfinite(step_reduction_m) || !(step_reduction_m > 0))
    bad("step_reduction_m", step_reduction_m, "must be finite and > 0");
  if (!std::isfinite(waist_lowering_m) || !(waist_lowering_m > 0))
    bad("waist_lowering_m", waist_lowering_m, "must be finite and > 0");
  if (!std::isfinite(clearance_slack_m) || clearance_slack_m < 0)
    bad("clearance_slack_m", clearance_slack_m, "must be finite and >= 0");
  if (!std::isfinite(max_sagittal_clearance_m) || max_sagittal_clearance_m < 0)
    bad("max_sagittal_clearance_m", max_sagittal_clearance_m, "must be finite and >= 0");
  if (max_attempts < 1) bad("max_attempts", max_attempts, "must be >= 1");
  validateStepOverOptions(planner);
  verify.validate();
}

RepairResult repair(const Obstacle& obstacle, const RobotModel& model, const RobotProfile& profile,
                    const FeasibilityLookup& lookup, const RepairOptions& options) {
  options.validate();
  RepairResult result;
  StepOverOptions planner = options.planner;
  std::optional<RepairAttempt> last;  // the last attempt that produced a plan
  // Where the waist starts after a shorter step: the caller's start (NaN: eq. (5) for the new
  // step) until repair lowers the waist itself. The planner's own lowering (step 11) was for the
  // longer step and is not carried over: it would pin the shorter step below eq. (5)'s waist.
  double waist_start = options.planner.initial_waist_height;
  bool last_change_was_step = false, tried_other = false;
  for (int index = 1;; ++index) {
    if (index > options.max_attempts) {
      result.reason = "gave up after " + std::to_string(options.max_attempts) +
                      " attempts (max_attempts) without a certified plan";
      return result;
    }
    RepairAttempt a;
    a.index = index;
    a.start_step_length = planner.initial_step_length;
    a.start_waist_height = planner.initial_waist_height;
    a.start_sagittal_clearance = planner.sagittal_clearance;
    PlanResult planned = planStepOver(obstacle, model, profile, lookup, planner);
    a.planned = planned.feasible;
    auto finish = [&](std::string change, std::string reason) {
      a.change = std::move(change);
      if (options.on_attempt) options.on_attempt(a);
      result.attempts.push_back(a);
      if (!reason.empty()) result.reason = std::move(reason);
    };
    if (!planned.feasible) {
      a.planner_reason = planned.reason;
      a.step_length = a.waist_height = kNaN;
      // The preferred change left no plan: try the other one from the last plan, once.
      if (last && !tried_other) {
        tried_other = true;
        if (last_change_was_step) {
          const double z = last->waist_height - options.waist_lowering_m;
          if (z >= planner.min_waist_height) {
            planner.initial_step_length = last->step_length;
            planner.initial_waist_height = waist_start = z;
            last_change_was_step = false;
            finish("waist height -= " + mm(options.waist_lowering_m) + " (to " + mm(z) +
                       ") from attempt " + std::to_string(last->index) +
                       ", since the shorter step has no plan",
                   "");
            continue;
          }
        } else {
          planner.initial_step_length = last->step_length - options.step_reduction_m;
          planner.initial_waist_height = waist_start = last->start_waist_height;
          last_change_was_step = true;
          finish("step length -= " + mm(options.step_reduction_m) + " (to " +
                     mm(planner.initial_step_length) + ") from attempt " +
                     std::to_string(last->index) + ", since the lower waist has no plan",
                 "");
          continue;
        }
      }
      finish("none: the planner found no plan",
             "no change left: the planner found no plan (" + planned.reason + ")");
      return result;
    }
    const Plan& plan = *planned.plan;
    a.step_length = plan.parameters ? plan.parameters->step_length : kNaN;
    a.waist_height = plan.parameters ? plan.parameters->waist_height : kNaN;
    VerificationReport report = verify(plan, model, profile, sceneFromPlan(plan), options.verify);
    a.verdict = report.verdict;
    a.verify_summary = report.summary;
    a.min_clearance = minClearance(report);
    const Violation* problem = decidingProblem(report);
    if (problem) a.deciding_problem = describe(*problem);
    result.plan = plan;
    result.report = std::move(report);
    result.planner_result = std::move(planned);

    if (a.verdict == Verdict::CertifiedSafe) {
      result.certified = true;
      finish("none: certified safe", "certified safe after " + std::to_string(index) +
                                         (index == 1 ? " attempt" : " attempts"));
      return result;
    }
    if (!std::isfinite(a.step_length) || !std::isfinite(a.waist_height)) {
      finish("none: the plan records no step length or waist height",
             "no change left: the plan records no step length or waist height");
      return result;
    }
    last = a;
    tried_other = false;
    const bool shrink_step = !problem || problem->kind == CheckKind::Obstacle ||
                             problem->kind == CheckKind::Sagittal ||
                             (a.verdict == Verdict::Unknown && result.report->violations.empty());
    last_change_was_step = shrink_step;
    if (shrink_step) {
      planner.initial_step_length = a.step_length - options.step_reduction_m;
      planner.initial_waist_height = waist_start;
      std::string change = "step length -= " + mm(options.step_reduction_m) + " (to " +
                           mm(planner.initial_step_length) + ")";
      if (problem && problem->kind == CheckKind::Obstacle &&
          std::isfinite(problem->signed_distance)) {
        const double shortfall = options.verify.obstacle_margin_m - problem->signed_distance;
        const double c = planner.sagittal_clearance + shortfall + options.clearance_slack_m;
        if (shortfall > 0 && c <= options.max_sagittal_clearance_m) {
          planner.sagittal_clearance = c;
          change += ", planner 2D clearance += " + mm(shortfall + options.clearance_slack_m) +
                    " (to " + mm(c) + ": " + mm(shortfall) + " short of the obstacle margin)";
        }
      }
      finish(change, "");
    } else {
      const double z = a.waist_height - options.waist_lowering_m;
      if (z < planner.min_waist_height) {
        finish(
            "none: the waist would drop below min_waist_height = " + mm(planner.min_waist_height),
            "no change left: the waist would drop below min_waist_height (" + a.deciding_problem +
                ")");
        return result;
      }
      planner.initial_step_length = a.step_length;
      planner.initial_waist_height = waist_start = z;
      finish("waist height -= " + mm(options.waist_lowering_m) + " (to " + mm(z) + ")", "");
    }
  }
}

}  // namespace clearstep
