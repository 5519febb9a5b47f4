// Joint position and velocity limits at the samples and at the exact extrema of the plan's
// piecewise polynomials (cubic positions, quadratic velocities).
#include "sampled_checks.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace clearstep::detail {

namespace {

std::string num(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

/** A time and the function's value there. */
struct Candidate {
  double t = 0;
  double value = 0;
};

/** f (slope false) or f' (slope true) at local time tau of piece p: Polynomial::slope() is
 *  derivative().value() bit for bit, so f' needs no derivative polynomials. */
double pieceValue(const Polynomial& p, double tau, bool slope) {
  return slope ? p.slope(tau) : p.value(tau);
}

/** Values of f (or f') at every knot and at every critical point of every piece (cp: the real
 *  roots of the piece's derivative, or of its second derivative for f'), piece by piece (its
 *  two knots, then its critical points: stableSortByTime() puts them in time order).
 *  `extrema` counts them. On each piece the largest and smallest values lie among these, so no
 *  sample inside the knots goes beyond them. */
std::vector<Candidate> criticalCandidates(const PiecewisePolynomial& f, bool slope,
                                          const PieceCriticalPoints& cp, std::size_t& extrema) {
  const std::vector<double>& knots = f.knots();
  std::vector<Candidate> critical;
  critical.reserve(4 * f.numPieces());  // 2 knots per piece and (cubic) at most 2 roots
  for (std::size_t k = 0; k < f.numPieces(); ++k) {
    const Polynomial& p = f.pieces()[k];
    const double h = knots[k + 1] - knots[k];
    critical.push_back({knots[k], pieceValue(p, 0.0, slope)});
    critical.push_back({knots[k + 1], pieceValue(p, h, slope)});
    extrema += 2;
    for (const double* tau = cp.begin(k); tau != cp.end(k); ++tau) {
      critical.push_back({knots[k] + *tau, pieceValue(p, *tau, slope)});
      ++extrema;
    }
  }
  return critical;
}

void stableSortByTime(std::vector<Candidate>& c) {
  std::stable_sort(c.begin(), c.end(),
                   [](const Candidate& a, const Candidate& b) { return a.t < b.t; });
}

/** The critical candidates (sorted) merged with f's (or f''s) values at the samples, sorted
 *  by time. */
std::vector<Candidate> withSamples(const PiecewisePolynomial& f, bool slope,
                                   const std::vector<Candidate>& critical,
                                   const std::vector<double>& samples) {
  const std::vector<double>& knots = f.knots();
  // The samples (sorted) with a moving piece index instead of a search per sample: the same
  // piece and local time as f.value(t) for t inside the knots. Outside, the end values are
  // held (f' too: the end slopes, as f.derivative().value(t) holds them).
  std::vector<Candidate> at_samples;
  at_samples.reserve(samples.size());
  std::size_t piece = 0;
  for (double t : samples) {
    if (t < knots.front() || t > knots.back()) {
      const bool before = t < knots.front();
      const Polynomial& p = before ? f.pieces().front() : f.pieces().back();
      const double h = knots.back() - knots[knots.size() - 2];
      at_samples.push_back({t, pieceValue(p, before ? 0.0 : h, slope)});
      continue;
    }
    while (piece + 1 < f.numPieces() && knots[piece + 1] <= t) ++piece;
    at_samples.push_back({t, pieceValue(f.pieces()[piece], t - knots[piece], slope)});
  }
  // Samples before critical points at equal times, as a stable sort of samples then critical
  // points would order them.
  std::vector<Candidate> out(at_samples.size() + critical.size());
  std::merge(at_samples.begin(), at_samples.end(), critical.begin(), critical.end(), out.begin(),
             [](const Candidate& a, const Candidate& b) { return a.t < b.t; });
  return out;
}

/** A critical candidate's excess up to which the samples need not be looked at, in the limit's
 *  unit: the samples inside the knots cannot exceed the critical values (their roots are found
 *  to far better than this, and an excess is reported only beyond kLimitSlack). */
constexpr double kClearOfLimit = -1e-7;

/** Appends one violation per stretch of candidates whose excess is > kLimitSlack. */
void appendStretches(const std::vector<Candidate>& c, const std::vector<double>& excess,
                     CheckKind kind, const std::string& joint, const std::string& unit,
                     const std::string& limit_text, VerificationReport& report) {
  // Most joints never come near their limits: then there is no stretch to look for.
  if (std::all_of(excess.begin(), excess.end(), [](double e) { return e - kLimitSlack <= 0; }))
    return;
  std::vector<double> t(c.size()), slack_excess(c.size());
  for (std::size_t i = 0; i < c.size(); ++i) {
    t[i] = c[i].t;
    slack_excess[i] = excess[i] - kLimitSlack;
  }
  for (const Stretch& s : violatingStretches(t, slack_excess)) {
    Violation v;
    v.kind = kind;
    v.t = c[s.worst].t;
    v.a = joint;
    v.amount = excess[s.worst];
    v.detail = joint + (kind == CheckKind::JointVelocity ? " velocity " : " = ") +
               num(c[s.worst].value) + " " + unit + " at t = " + num(v.t) + " s is " +
               num(v.amount) + " " + unit + " beyond " + limit_text +
               "; violating from t = " + num(c[s.first].t) + " to " + num(c[s.last].t) + " s";
    report.violations.push_back(std::move(v));
  }
}

/** Checks f (or f' when `slope`) against a limit: excess_of(value) is how far a value is
 *  beyond it; cp holds the critical points of the function checked. The samples are evaluated
 *  (and the candidates sorted) only when some critical candidate's excess exceeds
 *  kClearOfLimit or a sample lies outside the knots; otherwise no sample can be a violation
 *  and the result is the same. */
template <class Excess>
void checkFunction(const PiecewisePolynomial& f, bool slope, const PieceCriticalPoints& cp,
                   const std::vector<double>& samples, std::size_t& extrema, Excess excess_of,
                   CheckKind kind, const std::string& joint, const std::string& unit,
                   const std::string& limit_text, VerificationReport& report) {
  std::vector<Candidate> critical = criticalCandidates(f, slope, cp, extrema);
  const bool inside = samples.empty() ||
                      (samples.front() >= f.knots().front() && samples.back() <= f.knots().back());
  if (inside && std::all_of(critical.begin(), critical.end(), [&](const Candidate& c) {
        return excess_of(c.value) <= kClearOfLimit;
      }))
    return;
  stableSortByTime(critical);
  const std::vector<Candidate> c = withSamples(f, slope, critical, samples);
  std::vector<double> excess(c.size());
  for (std::size_t k = 0; k < c.size(); ++k) excess[k] = excess_of(c[k].value);
  appendStretches(c, excess, kind, joint, unit, limit_text, report);
}

}  // namespace

PieceCriticalPoints::PieceCriticalPoints(const PiecewisePolynomial& f, bool of_slope) {
  const std::vector<double>& knots = f.knots();
  offset_.reserve(f.numPieces() + 1);
  offset_.push_back(0);
  for (std::size_t i = 0; i < f.numPieces(); ++i) {
    const Polynomial& p = f.pieces()[i];
    if (of_slope)
      p.appendSlopeCriticalPoints(0.0, knots[i + 1] - knots[i], roots_);
    else
      p.appendCriticalPoints(0.0, knots[i + 1] - knots[i], roots_);
    offset_.push_back(roots_.size());
  }
}

std::vector<PieceCriticalPoints> jointCriticalPoints(const Plan& plan) {
  std::vector<PieceCriticalPoints> out;
  out.reserve(plan.jointNames().size());
  for (std::size_t i = 0; i < plan.jointNames().size(); ++i) out.emplace_back(plan.joint(i));
  return out;
}

void checkJointLimits(const Plan& plan, const RobotModel& model, const PlanModelMap& map,
                      const VerifyOptions& options, VerificationReport& report) {
  checkJointLimits(plan, model, map, options, report, jointCriticalPoints(plan));
}

void checkJointLimits(const Plan& plan, const RobotModel& model, const PlanModelMap& map,
                      const VerifyOptions& options, VerificationReport& report,
                      const std::vector<PieceCriticalPoints>& joint_critical) {
  if (joint_critical.size() != map.q_of_plan_joint.size())
    throw std::invalid_argument("checkJointLimits(): critical points of " +
                                std::to_string(joint_critical.size()) + " joints for " +
                                std::to_string(map.q_of_plan_joint.size()) + " plan joints");
  const std::vector<double> samples = sampleTimes(plan, options.sample_period_s);
  report.samples = samples.size();
  std::size_t position_joints = 0, velocity_joints = 0, position_extrema = 0, velocity_extrema = 0;
  for (std::size_t i = 0; i < map.q_of_plan_joint.size(); ++i) {
    const Joint& joint =
        model.joints()[static_cast<std::size_t>(model.jointOfQ(map.q_of_plan_joint[i]))];
    const JointLimits& lim = joint.limits;
    const bool prismatic = joint.type == JointType::Prismatic;
    if (lim.has_position_limits) {
      ++position_joints;
      checkFunction(
          plan.joint(i), false, joint_critical[i], samples, position_extrema,
          [&](double v) { return std::max(v - lim.upper, lim.lower - v); },
          CheckKind::JointPosition, joint.name, prismatic ? "m" : "rad",
          "the limits [" + num(lim.lower) + ", " + num(lim.upper) + "]", report);
    }
    if (lim.velocity > 0) {
      ++velocity_joints;
      checkFunction(
          plan.joint(i), true, PieceCriticalPoints(plan.joint(i), true), samples, velocity_extrema,
          [&](double v) { return std::abs(v) - lim.velocity; }, CheckKind::JointVelocity,
          joint.name, prismatic ? "m/s" : "rad/s", "the velocity limit " + num(lim.velocity),
          report);
    }
  }
  report.sampled.push_back("joint limits: position of " + std::to_string(position_joints) +
                           " joints and velocity of " + std::to_string(velocity_joints) +
                           " joints (those with a velocity limit) at " +
                           std::to_string(samples.size()) +
                           " samples and at the knots and exact extrema of their "
                           "polynomial pieces (" +
                           std::to_string(position_extrema) + " position, " +
                           std::to_string(velocity_extrema) + " velocity candidates)");
}

}  // namespace clearstep::detail
