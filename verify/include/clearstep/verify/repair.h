#pragma once
/** @file repair(): plan, verify, and while the plan is not certified, shrink the step length or
 *  lower the waist and plan again, as the paper's planner does with its own 2D checks (method.md
 *  steps 11 and 12), until the verifier certifies the plan or no change is left.
 *
 * ## Which change (decision)
 *
 * The verdict's deciding problem is the worst violation, or the first undecided contact when
 * there is no violation. Then:
 *
 * | deciding problem                                   | change                               |
 * |----------------------------------------------------|--------------------------------------|
 * | link vs obstacle, the 2D sagittal check, undecided | step length -= step_reduction_m     |
 * | link vs obstacle, closer than the margin           | and the planner's 2D clearance +=    |
 * |                                                    | shortfall + clearance_slack_m        |
 * | anything else (self-collision, floor, joint limits,| waist height -= waist_lowering_m     |
 * | balance, stance, kinematics)                       |                                      |
 *
 * A shorter step is the paper's answer to a leg-obstacle collision (step 12) and a lower waist
 * its answer to a leg that cannot reach (step 11); a lower waist also bends the knees away from
 * their limits and lowers the CoM. A link closer to the obstacle than the verifier's margin in a
 * plan the planner's own 2D check passed means that check was too lenient (a smaller
 * sagittal_clearance, or the leg's 3D shape): the next plan must keep the 2D outline the
 * shortfall (margin − distance at the worst violation) further away, and the planner's step 12
 * shrinks the step until it does. Shrinking the start alone would not do it: the planner would
 * again stop at the first step its lenient check passes. The next attempt starts the planner from
 * the changed value (StepOverOptions::initial_step_length / initial_waist_height); the planner may
 * shrink or lower further on its own checks. A shorter step starts from the caller's waist
 * (NaN: eq. (5)'s for the shorter step) unless repair has lowered the waist itself: the planner's
 * own step-11 lowering was for the longer step, and pinning it made shorter steps unplannable.
 * When the chosen change leaves the planner without a
 * plan, the other change is tried once from the last plan (a shorter step cannot help a stance
 * shank that meets the obstacle: eq. (3) moves the obstacle towards it). No change is left when the
 * planner reports the obstacle infeasible (the step has shrunk below its minimum, or the waist
 * below its lowest height), when the waist would drop below StepOverOptions::min_waist_height, or
 * after max_attempts plans.
 */
#include <clearstep/geometry/profile.h>
#include <clearstep/geometry/robot_model.h>
#include <clearstep/planner/feasibility_lookup.h>
#include <clearstep/planner/obstacle.h>
#include <clearstep/planner/plan.h>
#include <clearstep/planner/step_over_planner.h>
#include <clearstep/verify/report.h>
#include <clearstep/verify/verify.h>

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace clearstep {

/** One plan + verify round. */
struct RepairAttempt {
  int index = 0;                        ///< 1, 2, ...
  double start_step_length = 0;         ///< s_l the planner started from, m (NaN: eq. (2))
  double start_waist_height = 0;        ///< waist the planner started from, m (NaN: eq. (5))
  double start_sagittal_clearance = 0;  ///< the planner's 2D clearance (step 12) this round, m
  bool planned = false;                 ///< the planner produced a plan
  std::string planner_reason;           ///< why it did not (when !planned)
  double step_length = 0;               ///< the plan's s_l, m (when planned)
  double waist_height = 0;              ///< the plan's waist height, m (when planned)
  Verdict verdict = Verdict::Unknown;   ///< the verifier's (when planned)
  std::string verify_summary;           ///< the verifier's one-line summary
  std::string deciding_problem;         ///< e.g. "obstacle LLEG_LINK3 / obstacle at t = 7.162 s"
  /** Smallest (distance - margin) over the obstacle and self pairs whose distance was queried,
   *  m (a pair certified by bounds alone only knows a lower bound just above its margin; a
   *  swing sole touches the floor at every lift-off). */
  double min_clearance = 0;
  std::string change;  ///< what the next attempt changes, or "none: why"
};

/** Options of repair(); units in the names. */
struct RepairOptions {
  StepOverOptions planner;          ///< the first attempt's planner options
  VerifyOptions verify;             ///< every attempt is verified with these
  double step_reduction_m = 0.01;   ///< step shrink per repair attempt
  double waist_lowering_m = 0.005;  ///< waist lowering per repair attempt
  /** An obstacle violation raises the planner's 2D clearance by the 3D shortfall plus this, m. */
  double clearance_slack_m = 0.001;
  /** ... but never above this, m (then only the step shrinks). */
  double max_sagittal_clearance_m = 0.05;
  int max_attempts = 30;  ///< at most this many plan + verify rounds
  /** Called after each attempt (for progress output); may be empty. */
  std::function<void(const RepairAttempt&)> on_attempt;

  /** @throws std::invalid_argument naming the option and its value (non-positive steps or
   *  attempts, and whatever StepOverOptions and VerifyOptions reject). */
  void validate() const;
};

/** The result: the last plan made and its report, and every attempt. */
struct RepairResult {
  bool certified = false;                    ///< the final plan is CertifiedSafe
  std::string reason;                        ///< why the loop stopped
  std::optional<Plan> plan;                  ///< the last plan made (certified when `certified`)
  std::optional<VerificationReport> report;  ///< its report
  std::optional<PlanResult> planner_result;  ///< the planner's result for that plan (log, summary)
  std::vector<RepairAttempt> attempts;
};

/** Plans, verifies and repairs the step over `obstacle` (file doc). The scene is the obstacle
 *  where the plan puts it (sceneFromPlan()).
 *  @throws what planStepOver() and verify() throw on bad input (invalid obstacle, options,
 *  lookup or profile); an infeasible or uncertifiable obstacle is a result. */
RepairResult repair(const Obstacle& obstacle, const RobotModel& model, const RobotProfile& profile,
                    const FeasibilityLookup& lookup, const RepairOptions& options = {});

}  // namespace clearstep
