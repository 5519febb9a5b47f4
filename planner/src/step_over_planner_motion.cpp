// The step-over planner's motion: evaluation with leg IK, the checks of steps 11, 12 and 14, the
// swing foot's control points (steps 5-9), the resolved momentum control pass (step 15) and the
// assembly of the Plan.
#include "step_over_planner_motion.h"

#include <clearstep/geometry/kinematics.h>
#include <clearstep/geometry/leg_ik.h>

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace clearstep::detail {

namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::Isometry3d translation(const Eigen::Vector3d& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = p;
  return X;
}

/** s(u) = 10 u^3 - 15 u^4 + 6 u^5 (0 to 1 on [0, 1] with zero slope and curvature at both
 *  ends) or its first or second derivative. */
double restToRest(double u, int derivative) {
  switch (derivative) {
    case 0:
      return u * u * u * (10 + u * (-15 + 6 * u));
    case 1:
      return 30 * u * u * (1 + u * (-2 + u));
    default:
      return 60 * u * (1 + u * (-3 + 2 * u));
  }
}

std::string at(double t, int part) { return "t = " + fmt(t, 3) + " s (" + partName(part) + ")"; }

/** IK of one leg for the ankle pose and waist, with the velocity and the per-instant checks
 *  (reach, limits, knee bound, speed). */
Failure solveLegAt(const CheckContext& ctx, const LegData& leg, const Eigen::Vector3d& p_WB,
                   const Eigen::Vector3d& v_WB, double yaw, double yaw_rate, double y,
                   const SagittalPose& pose, const SagittalPose& vel, double t, int part,
                   LegState& out) {
  const RobotData& robot = *ctx.robot;
  const Eigen::Isometry3d X_WB = basePose(p_WB, yaw);
  const Eigen::Vector3d w_WB(0.0, 0.0, yaw_rate);
  double beta_dot = 0;
  out.beta = 0;
  if (ctx.options->swing_foot_roll)
    followingRoll(leg, robot.ankle_height, X_WB, v_WB, w_WB, y, pose.z, vel.z, out.beta, beta_dot);
  const Eigen::Matrix3d R = soleRotation(pose.alpha, out.beta);
  const Eigen::Isometry3d X_WF = footLinkPose(leg, robot.ankle_height, pose.x, y, pose.z, R);
  const Eigen::Isometry3d X_BF = X_WB.inverse() * X_WF;
  // The failure, built only when there is one (this runs twice per waypoint).
  auto failure = [&](FailKind kind, std::string message) {
    Failure f;
    f.kind = kind;
    f.t = t;
    f.part = part;
    f.where = leg.name + " leg";
    f.message = std::move(message);
    return f;
  };
  bool reachable = false;
  if (leg.fast.ok) {
    reachable = fastLegIk(leg, X_BF, out.q);
  } else {
    const LegIkResult ik =
        solveLeg(*robot.model, leg.chain, X_BF, std::vector<double>(out.q.begin(), out.q.end()));
    reachable = ik.reachable;
    if (reachable)
      for (std::size_t k = 0; k < 6; ++k) out.q[k] = ik.q[k];
  }
  if (!reachable) {
    const LegIkResult ik =
        solveLeg(*robot.model, leg.chain, X_BF, std::vector<double>(out.q.begin(), out.q.end()));
    return failure(
        FailKind::Ik,
        "leg IK: the " + leg.name + " leg cannot reach its foot at " + at(t, part) + " (ankle (" +
            fmt(pose.x) + ", " + fmt(y) + ", " + fmt(pose.z) + ") m, sole " +
            fmt(pose.alpha * 180 / kPi, 2) + " deg, waist (" + fmt(p_WB.x()) + ", " +
            fmt(p_WB.y()) + ", " + fmt(p_WB.z()) + ") m): " +
            (ik.reachable ? std::string("out of reach of the closed form") : ik.message));
  }
  std::string beyond;
  FailKind beyond_kind = FailKind::Ik;
  for (std::size_t k = 0; k < 6; ++k) {
    if (!leg.has_limits[k] || (out.q[k] >= leg.lower[k] && out.q[k] <= leg.upper[k])) continue;
    const Joint& j = robot.model->joints()[static_cast<std::size_t>(leg.chain.joints[k])];
    beyond += (beyond.empty() ? "'" : "; '") + j.name + "' q = " + fmt(out.q[k], 6) + " rad " +
              (out.q[k] < leg.lower[k] ? "below " + fmt(leg.lower[k], 6)
                                       : "above " + fmt(leg.upper[k], 6));
    if (k == kKnee && out.q[k] > leg.upper[k]) beyond_kind = FailKind::KneeUpper;
  }
  if (!beyond.empty()) {
    Failure f =
        failure(beyond_kind, "leg IK: the " + leg.name + " leg is outside its joint limits at " +
                                 at(t, part) + ": " + beyond);
    f.beyond_limits = true;
    return f;
  }
  if (out.q[kKnee] < ctx.min_knee)
    return failure(FailKind::Knee, "knee bound: the " + leg.name + " knee is flexed " +
                                       fmt(out.q[kKnee] * 180 / kPi, 2) + " deg < " +
                                       fmt(ctx.min_knee * 180 / kPi, 2) + " deg at " + at(t, part));
  legFrames(*robot.model, leg, X_WB, out.q, out.frames);
  const double e_p = (out.frames.X_WFoot.translation() - X_WF.translation()).norm();
  const double e_R = (out.frames.X_WFoot.linear() - X_WF.linear()).norm();
  if (!(e_p <= 1e-8 && e_R <= 1e-8))  // fail closed, as solveLegAnalytic() does
    return failure(FailKind::Ik, "leg IK: the " + leg.name +
                                     " leg's closed-form solution misses its target by " +
                                     fmt(e_p, 12) + " m at " + at(t, part));
  // Foot link origin velocity and angular velocity, from the ankle's polynomial derivatives.
  // R = Rx(beta) Ry(alpha): w = beta' x + Rx(beta) alpha' y.
  const Eigen::Vector3d w_F =
      beta_dot * Eigen::Vector3d::UnitX() +
      Eigen::AngleAxisd(out.beta, Eigen::Vector3d::UnitX()) * Eigen::Vector3d(0.0, vel.alpha, 0.0);
  const Eigen::Vector3d v_F = Eigen::Vector3d(vel.x, 0.0, vel.z) + w_F.cross(R * leg.c_AF);
  // The base's twist carries the leg: v_F = v_WB + w_WB x (p_F - p_WB) + J_v qdot, w_F = w_WB +
  // J_w qdot.
  Eigen::Matrix<double, 6, 1> rhs;
  rhs << v_F - v_WB - w_WB.cross(X_WF.translation() - p_WB), w_F - w_WB;
  const Eigen::Matrix<double, 6, 1> qdot = out.frames.J.partialPivLu().solve(rhs);
  for (std::size_t k = 0; k < 6; ++k) {
    out.qdot[k] = qdot[static_cast<Eigen::Index>(k)];
    if (!std::isfinite(out.qdot[k]))
      return failure(FailKind::Speed, "leg velocity: the " + leg.name +
                                          " leg Jacobian is singular at " + at(t, part));
    if (leg.speed[k] > 0 && std::abs(out.qdot[k]) > leg.speed[k]) {
      const Joint& j = robot.model->joints()[static_cast<std::size_t>(leg.chain.joints[k])];
      return failure(FailKind::Speed, "joint speed: '" + j.name + "' moves at " +
                                          fmt(out.qdot[k], 3) + " rad/s, beyond its limit " +
                                          fmt(leg.speed[k], 3) + " rad/s at " + at(t, part));
    }
  }
  poseLeg(*robot.profile, out.frames, out.posed);
  if (ctx.options->sagittal_meshes) poseLegMeshes(leg, out.frames, out.posed.X_WM);
  return {};
}

/** Step 7: the sole angle allowed by an ankle pitch limit, from the shank orientation: with the
 *  ankle at (x, y, z) and the waist at p, the leg IK (sole at alpha0) gives the shank link's
 *  pitch theta in the world x-z plane (toe-down positive, like alpha); the sole angle at which
 *  the ankle pitch reaches `limit` is theta + limit (exact in the sagittal plane, where the foot
 *  pitch is the shank pitch plus the ankle pitch; the IK at every waypoint checks the 3D leg). */
bool soleAngleForAnkle(const CheckContext& ctx, const LegData& leg, const Eigen::Vector3d& p,
                       double yaw, double x, double y, double z, double limit, double alpha0,
                       double& alpha, std::string& message) {
  const RobotData& robot = *ctx.robot;
  const Eigen::Isometry3d X_WB = basePose(p, yaw);
  double beta = 0, beta_dot = 0;
  if (ctx.options->swing_foot_roll)
    followingRoll(leg, robot.ankle_height, X_WB, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                  y, z, 0.0, beta, beta_dot);
  const Eigen::Isometry3d X_BF =
      X_WB.inverse() * footLinkPose(leg, robot.ankle_height, x, y, z, alpha0, beta);
  std::array<double, 6> q{};
  bool reachable = leg.fast.ok && fastLegIk(leg, X_BF, q);
  if (!reachable) {
    const LegIkResult ik = solveLeg(*robot.model, leg.chain, X_BF, std::vector<double>(6, 0.0));
    reachable = ik.reachable;
    if (!reachable) {
      message = "the leg cannot reach the ankle: " + ik.message;
      return false;
    }
    for (std::size_t k = 0; k < 6; ++k) q[k] = ik.q[k];
  }
  LegFrames frames;
  legFrames(*robot.model, leg, X_WB, q, frames);
  const Eigen::Matrix3d& R = frames.X_WShank.linear();
  alpha = std::atan2(-R(2, 0), R(0, 0)) + limit;
  return true;
}

bool monotoneX(const FootTrajectory& f) {
  return f.x.derivative().extrema(f.startTime(), f.endTime()).min >= -1e-9;
}

}  // namespace

const char* partName(int part) {
  static const char* const names[kParts] = {"approach", "phase1", "phase2", "phase3", "settle"};
  return part >= 0 && part < kParts ? names[part] : "?";
}

int Motion::partAt(double t) const {
  if (t < times.phase1_start) return kApproach;
  if (t < times.phase2_start) return kPhase1;
  if (t < times.phase3_start) return kPhase2;
  if (t < times.settle_start) return kPhase3;
  return kSettle;
}

double Motion::yawAt(double t, int derivative) const {
  // The rest-to-rest quintic from 0 to `yaw` over Phase 1 and back over Phase 3.
  auto s = [derivative](double u, double h) {
    return restToRest(u, derivative) / std::pow(h, derivative);
  };
  const int part = partAt(t);
  if (yaw == 0 || part == kApproach || part == kSettle) return 0;
  if (part == kPhase2) return derivative == 0 ? yaw : 0;
  if (part == kPhase1) {
    const double h = times.phase2_start - times.phase1_start;
    return yaw * s(std::clamp((t - times.phase1_start) / h, 0.0, 1.0), h);
  }
  const double h = times.settle_start - times.phase3_start;
  const double u = std::clamp((t - times.phase3_start) / h, 0.0, 1.0);
  return derivative == 0 ? yaw * (1 - s(u, h)) : -yaw * s(u, h);
}

Eigen::Isometry3d basePose(const Eigen::Vector3d& p, double yaw) {
  Eigen::Isometry3d X = translation(p);
  if (yaw != 0) X.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return X;
}

PhaseTimes phaseTimes(const PhaseDurations& d) {
  PhaseTimes t;
  t.approach_start = 0;
  t.phase1_start = d.approach;
  t.phase2_start = t.phase1_start + d.phase1;
  t.phase3_start = t.phase2_start + d.phase2;
  t.settle_start = t.phase3_start + d.phase3;
  t.end = t.settle_start + d.settle;
  return t;
}

std::vector<double> timeGrid(const PhaseTimes& times, double period) {
  const double starts[kParts + 1] = {times.approach_start, times.phase1_start, times.phase2_start,
                                     times.phase3_start,   times.settle_start, times.end};
  std::vector<double> grid;
  for (int p = 0; p < kParts; ++p) {
    const double d = starts[p + 1] - starts[p];
    const int n = std::max(1, static_cast<int>(std::ceil(d / period - 1e-9)));
    for (int j = 0; j < n; ++j) grid.push_back(starts[p] + d * j / n);
  }
  grid.push_back(times.end);
  return grid;
}

Failure evaluateSample(const CheckContext& ctx, const Motion& m, double t, Sample& out) {
  out.t = t;
  out.part = m.partAt(t);
  const WaistTrajectory& w = m.waist[static_cast<std::size_t>(out.part)];
  out.p_WB = w.at(t);
  out.v_WB = w.at(t, 1);
  out.yaw = m.yawAt(t);
  out.yaw_rate = m.yawAt(t, 1);
  out.front_pose = m.front.at(t);
  out.rear_pose = m.rear.at(t);
  if (Failure f = solveLegAt(ctx, *m.front_leg, out.p_WB, out.v_WB, out.yaw, out.yaw_rate,
                             m.front_y, out.front_pose, m.front.at(t, 1), t, out.part, out.front))
    return f;
  if (Failure f = solveLegAt(ctx, *m.rear_leg, out.p_WB, out.v_WB, out.yaw, out.yaw_rate, m.rear_y,
                             out.rear_pose, m.rear.at(t, 1), t, out.part, out.rear))
    return f;
  const StepOverOptions& o = *ctx.options;
  for (const auto& [leg, state] :
       {std::pair<const LegData*, const LegState*>{m.front_leg, &out.front},
        std::pair<const LegData*, const LegState*>{m.rear_leg, &out.rear}}) {
    const std::string part =
        legHitsObstacle(state->posed, ctx.rect, o.sagittal_clearance, o.close_shank_gap);
    if (!part.empty()) {
      Failure f;
      f.kind = FailKind::Collision;
      f.t = t;
      f.part = out.part;
      f.where = leg->name + " " + part;
      f.message = "sagittal collision: " + f.where + " comes within " + fmt(o.sagittal_clearance) +
                  " m of the obstacle at " + at(t, out.part);
      return f;
    }
    if (o.sagittal_meshes) {
      const double need = o.sagittal_clearance + o.sagittal_buffer;
      std::string mesh_part;
      const double d = legMeshRectDistance(*leg, state->posed.X_WM, ctx.rect, need, &mesh_part);
      if (d < need) {
        Failure f;
        f.kind = FailKind::Collision;
        f.t = t;
        f.part = out.part;
        f.where = leg->name + " " + mesh_part;
        f.message = "sagittal collision (collision meshes): the " + f.where +
                    " mesh projected onto x-z is " + fmt(d * 1000, 2) +
                    " mm from the obstacle, less than clearance + buffer = " + fmt(need * 1000, 2) +
                    " mm at " + at(t, out.part);
        return f;
      }
    }
    double low = footLowestZ(state->posed);
    // Exact below the floor tolerance, all the check needs.
    if (o.sagittal_meshes)
      low = std::min(low, legMeshLowestZ(*leg, state->posed.X_WM, -o.floor_tolerance));
    if (low < -o.floor_tolerance) {
      Failure f;
      f.kind = FailKind::Floor;
      f.t = t;
      f.part = out.part;
      f.where = leg->name + " foot";
      f.message = "floor: the " + leg->name + " foot dips " + fmt(-low * 1000, 2) +
                  " mm below the floor at " + at(t, out.part);
      return f;
    }
  }
  return {};
}

bool comAtPhase2End(const CheckContext& ctx, const Motion& m, const Eigen::Vector3d& p,
                    double rear_x, double front_x, Eigen::Vector3d& com) {
  const RobotData& robot = *ctx.robot;
  const double h_f = robot.ankle_height;
  Eigen::VectorXd q = robot.q_stand;
  LegState s;
  const SagittalPose rest{};
  for (const auto& [leg, x, y] :
       {std::tuple<const LegData*, double, double>{m.rear_leg, rear_x, m.rear_y},
        std::tuple<const LegData*, double, double>{m.front_leg, front_x, m.front_y}}) {
    const SagittalPose pose{x, h_f, 0.0};
    if (solveLegAt(ctx, *leg, p, Eigen::Vector3d::Zero(), m.yaw, 0.0, y, pose, rest, 0.0, kPhase2,
                   s))
      return false;
    for (std::size_t k = 0; k < 6; ++k) q[leg->chain.q[k]] = s.q[k];
  }
  com = centerOfMass(*robot.model, forwardKinematics(*robot.model, basePose(p, m.yaw), q));
  return true;
}

Failure phase2EndCheck(const CheckContext& ctx, const Motion& m, const Eigen::Vector3d& p,
                       double s_l, const char* label, double t, int part) {
  const double h_f = ctx.robot->ankle_height;
  LegState s;
  const SagittalPose rest{};
  for (const auto& [leg, x, y] :
       {std::tuple<const LegData*, double, double>{m.rear_leg, 0.0, m.rear_y},
        std::tuple<const LegData*, double, double>{m.front_leg, s_l, m.front_y}}) {
    const SagittalPose pose{x, h_f, 0.0};
    if (Failure f = solveLegAt(ctx, *leg, p, Eigen::Vector3d::Zero(), m.yawAt(t), 0.0, y, pose,
                               rest, t, part, s)) {
      f.message = std::string("step 11: with the waist at ") + label + " = (" + fmt(p.x()) + ", " +
                  fmt(p.y()) + ", " + fmt(p.z()) + ") m: " + f.message;
      return f;
    }
  }
  return {};
}

Failure checkMotion(const CheckContext& ctx, const Motion& motion, const std::vector<double>& times,
                    std::size_t from, std::size_t to, const std::vector<double>& control_times,
                    std::vector<Sample>& samples) {
  samples.resize(times.size());
  to = std::min(to, times.size());
  if (from >= to) return {};
  for (std::size_t i = from; i < to; ++i) {
    if (i > 0) {  // warm start for a numeric IK
      samples[i].front.q = samples[i - 1].front.q;
      samples[i].rear.q = samples[i - 1].rear.q;
    }
    if (Failure f = evaluateSample(ctx, motion, times[i], samples[i])) return f;
  }
  Sample extra;
  for (double t : control_times) {
    if (t < times[from] || t > times[to - 1]) continue;
    extra.front.q = samples[from].front.q;
    extra.rear.q = samples[from].rear.q;
    if (Failure f = evaluateSample(ctx, motion, t, extra)) {
      f.message = "at a control point: " + f.message;
      return f;
    }
  }
  return {};
}

SwingPlan planSwing(const CheckContext& ctx, const Obstacle& obstacle, const SwingInputs& in) {
  const StepOverOptions& o = *ctx.options;
  const RobotData& robot = *ctx.robot;
  const FootGeometry foot{robot.toe, robot.heel, robot.ankle_height};
  const LegData& leg = *in.leg;
  SwingPlan out;
  const SagittalPose f1 = liftOffPoint(foot), f4 = touchDownPoint(in.s_l, foot);
  InteriorPoints ip = startInteriorPoints(in.x_o, obstacle, foot);
  double alpha2 = 0, alpha3 = 0;
  const double target2 = leg.lower[kAnklePitch] + o.ankle_limit_margin;
  const double target3 = leg.upper[kAnklePitch] - o.ankle_limit_margin;
  bool converged = false;
  for (int it = 1; it <= o.max_sole_angle_iterations; ++it) {
    out.iterations = it;
    const std::array<Eigen::Vector2d, 4> poly = {
        Eigen::Vector2d(f1.x, f1.z), Eigen::Vector2d(ip.f2.x, ip.f2.z),
        Eigen::Vector2d(ip.f3.x, ip.f3.z), Eigen::Vector2d(f4.x, f4.z)};
    std::array<Eigen::Vector3d, 4> p = equalRatioWaistPoints(in.waist_start, in.waist_end, poly);
    for (std::size_t i = 0; i < 4; ++i) p[i].z() += in.waist_lift[i];
    // The pelvis yaw at f2 and f3, at their chord-length fractions of the polyline.
    const double l12 = (poly[1] - poly[0]).norm(), l23 = (poly[2] - poly[1]).norm();
    const double length = l12 + l23 + (poly[3] - poly[2]).norm();
    auto yawAt = [&](double u) {
      return in.yaw_start + restToRest(u, 0) * (in.yaw_end - in.yaw_start);
    };
    const double yaw2 = yawAt(l12 / length), yaw3 = yawAt((l12 + l23) / length);
    std::string why;
    if (!soleAngleForAnkle(ctx, leg, p[1], yaw2, ip.f2.x, in.foot_y, ip.f2.z, target2, ip.f2.alpha,
                           out.alpha2_limit, why)) {
      out.message = "step 7: at f2 = (" + fmt(ip.f2.x) + ", " + fmt(ip.f2.z) +
                    ") m with the waist at x = " + fmt(p[1].x()) + " m: " + why;
      return out;
    }
    if (!soleAngleForAnkle(ctx, leg, p[2], yaw3, ip.f3.x, in.foot_y, ip.f3.z, target3, ip.f3.alpha,
                           out.alpha3_limit, why)) {
      out.message = "step 7: at f3 = (" + fmt(ip.f3.x) + ", " + fmt(ip.f3.z) +
                    ") m with the waist at x = " + fmt(p[2].x()) + " m: " + why;
      return out;
    }
    const double cap = o.max_sole_angle;
    const double a2 =
        std::clamp(out.alpha2_limit <= 0 ? in.r_h * out.alpha2_limit : out.alpha2_limit, -cap, cap);
    const double a3 =
        std::clamp(out.alpha3_limit >= 0 ? in.r_h * out.alpha3_limit : out.alpha3_limit, -cap, cap);
    if (!(std::abs(a2) < 0.5 * kPi) || !(std::abs(a3) < 0.5 * kPi)) {
      out.message = "step 7: sole angles alpha2 = " + fmt(a2 * 180 / kPi, 2) +
                    " deg, alpha3 = " + fmt(a3 * 180 / kPi, 2) +
                    " deg: the foot would be turned beyond vertical";
      return out;
    }
    const double change = std::max(std::abs(a2 - alpha2), std::abs(a3 - alpha3));
    alpha2 = a2;
    alpha3 = a3;
    ip = interiorPoints(in.x_o, in.s_l, obstacle, alpha2, alpha3, foot, in.interior);
    if (change < o.sole_angle_tolerance) {
      converged = true;
      break;
    }
  }
  if (!converged) {
    out.message = "step 7: the sole angles did not settle to within " +
                  fmt(o.sole_angle_tolerance * 180 / kPi, 3) + " deg in " +
                  std::to_string(o.max_sole_angle_iterations) + " iterations";
    return out;
  }
  out.f3_clamped = ip.f3_clamped;
  out.x3_formula = ip.x3_unclamped;
  if (!(ip.f2.x < ip.f3.x)) {
    out.message =
        "step 8: f2.x = " + fmt(ip.f2.x) + " m is not before f3.x = " + fmt(ip.f3.x) + " m";
    return out;
  }
  // Step 8 with the clamp (decision): f3 is where the heel is delta'_x beyond the far face and
  // delta'_z above the top. When x3 is clamped to x4 (or moved back below so that x(t) stays
  // monotone), a toe-down alpha3 would leave the heel behind the far face; alpha3 is then
  // lowered to the largest angle that keeps the heel delta'_x beyond it (z3 follows from the
  // same formula), never above the rule's r_h alpha3_max.
  const FootLever heel = heelLever(foot);
  const double heel_x = in.x_o + obstacle.depth + in.interior.delta_x_far;
  auto f3At = [&](double x3) {
    double a3 = alpha3;
    const double c = (x3 - heel_x) / heel.length;
    if (c < 1) a3 = std::min(a3, c <= -1 ? -kPi : heel.angle - std::acos(c));
    a3 = std::clamp(a3, -o.max_sole_angle, o.max_sole_angle);
    return SagittalPose{
        x3, obstacle.height + heel.length * std::sin(heel.angle - a3) + in.interior.delta_z_far,
        a3};
  };
  std::array<SagittalPose, 4> cp = {f1, ip.f2, f3At(ip.f3.x), f4};
  auto fit = [&](const std::array<SagittalPose, 4>& c) {
    return makeFootTrajectory(c, in.t_start, in.duration, o.foot);
  };
  FootTrajectory traj = fit(cp);
  for (int round = 0; !monotoneX(traj); ++round) {
    // Move x3 back until x(t) is monotone: scan down in 2 mm steps for the first monotone x3
    // (the monotone set need not reach down to x2), then bisect against the last one that is not.
    if (round == 20) {
      out.message = "step 8: x(t) did not become monotone after 20 rounds of moving f3 back";
      return out;
    }
    auto monotoneAt = [&](double x3) {
      std::array<SagittalPose, 4> trial = cp;
      trial[2] = f3At(x3);
      return monotoneX(fit(trial));
    };
    const double scan = 0.002;
    double bad = cp[2].x, good = bad;
    bool found = false;
    for (double x3 = bad - scan; x3 > ip.f2.x + 1e-6; x3 -= scan) {
      if (monotoneAt(x3)) {
        good = x3;
        found = true;
        break;
      }
      bad = x3;
    }
    if (!found) {
      out.message =
          "step 8: the fitted x(t) is not monotone for any x3 between x2 = " + fmt(ip.f2.x) +
          " m and x3 = " + fmt(cp[2].x) + " m";
      return out;
    }
    for (int i = 0; i < 30; ++i) {
      const double mid = 0.5 * (good + bad);
      (monotoneAt(mid) ? good : bad) = mid;
    }
    cp[2] = f3At(good);
    traj = fit(cp);
    out.f3_moved_back = true;
  }
  out.foot = traj;
  out.waist = makeEqualRatioWaistTrajectory(in.waist_start, in.waist_end, traj, in.waist_lift);
  if (in.lift_follows_foot && in.waist_lift[0] == 0 && in.waist_lift[1] > 0) {
    if (auto z = liftFollowingAnkle(traj.z, in.waist_start.z(), in.waist_lift[1], traj.knots[3]))
      out.waist.z = std::move(*z);
  }
  out.ok = true;
  return out;
}

BalancePass balancePass(const CheckContext& ctx, const Motion& m,
                        const std::vector<Sample>& samples, double s_l) {
  const RobotData& robot = *ctx.robot;
  const RobotModel& model = *robot.model;
  const StepOverOptions& o = *ctx.options;
  // The joints the controller may move (StepOverOptions::balance_pitch_joints_only): with the
  // option, those whose axis is the waist's y axis in the zero configuration.
  std::vector<std::string> joint_names;
  std::vector<int> joint_indices;
  {
    const auto X0 =
        forwardKinematics(model, Eigen::Isometry3d::Identity(), model.zeroConfiguration());
    for (const std::string& name : robot.profile->upper_body_joints) {
      const auto j = model.findJoint(name);
      if (j && o.balance_pitch_joints_only) {
        const Joint& joint = model.joints()[static_cast<std::size_t>(*j)];
        const Eigen::Vector3d axis = X0[static_cast<std::size_t>(joint.parent_link)].linear() *
                                     joint.X_PJ.linear() * joint.axis_J;
        if (!(std::abs(axis.y()) > 1.0 - 1e-9)) continue;
      }
      joint_names.push_back(name);
      if (j) joint_indices.push_back(*j);
    }
    if (joint_names.empty()) joint_names = robot.profile->upper_body_joints;
  }
  UpperBodyBalancer balancer(model, joint_names, o.balance);
  BalancePass out;
  const std::size_t n = samples.size();
  out.q.resize(n);
  out.com.resize(n);

  // Support polygons and their centres.
  const double h_f = robot.ankle_height;
  auto sole = [&](double x, double y) { return solePose(h_f, x, y, h_f, 0.0); };
  auto centre = [&](double x, double y) {
    return Eigen::Vector2d(x + 0.5 * (robot.toe - robot.heel), y);
  };
  auto hull = [&](std::initializer_list<std::pair<double, double>> feet) {
    std::vector<Eigen::Vector2d> pts;
    for (const auto& [x, y] : feet) soleCorners(robot, sole(x, y), pts);
    return convexHull(pts);
  };
  const std::array<std::vector<Eigen::Vector2d>, kParts> polygons = {
      hull({{0.0, m.rear_y}, {0.0, m.front_y}}), hull({{0.0, m.rear_y}}),
      hull({{0.0, m.rear_y}, {s_l, m.front_y}}), hull({{s_l, m.front_y}}),
      hull({{s_l, m.rear_y}, {s_l, m.front_y}})};
  // Single-support references: the stance sole's centre in x, the planned CoM y in y
  // (StepOverOptions::single_support_com_margin).
  const Eigen::Vector2d c_rear = centre(0.0, m.rear_com_y), c_front = centre(s_l, m.front_com_y);
  const Eigen::Vector2d c_end = 0.5 * (centre(s_l, m.rear_y) + c_front);
  auto progress = [](double t0, double t1) {
    return fitTwoQuartics({0.0, 0.5, 1.0}, {t0, 0.5 * (t0 + t1), t1});
  };
  const PiecewisePolynomial s_approach = progress(m.times.approach_start, m.times.phase1_start);
  const PiecewisePolynomial s_phase2 = progress(m.times.phase2_start, m.times.phase3_start);
  const PiecewisePolynomial s_settle = progress(m.times.settle_start, m.times.end);

  auto configuration = [&](const Sample& s, Eigen::VectorXd& q) {
    for (std::size_t k = 0; k < 6; ++k) {
      q[m.front_leg->chain.q[k]] = s.front.q[k];
      q[m.rear_leg->chain.q[k]] = s.rear.q[k];
    }
  };
  Eigen::VectorXd q = robot.q_stand;
  configuration(samples[0], q);
  Eigen::Vector3d com = balancer.centerOfMass(basePose(samples[0].p_WB, samples[0].yaw), q);
  const Eigen::Vector2d c_start = com.head<2>();
  // The resolved momentum control pass.
  for (std::size_t k = 0; k < n; ++k) {
    const Sample& s = samples[k];
    out.q[k] = q;
    if (k + 1 == n) break;
    Eigen::Vector2d target;
    switch (s.part) {
      case kApproach:
        target = c_start + s_approach.value(s.t) * (c_rear - c_start);
        break;
      case kPhase1:
        target = c_rear;
        break;
      case kPhase2:
        target = c_rear + s_phase2.value(s.t) * (c_front - c_rear);
        break;
      case kPhase3:
        target = c_front;
        break;
      default:
        target = c_front + s_settle.value(s.t) * (c_end - c_front);
        break;
    }
    const Sample& next = samples[k + 1];
    configuration(next, q);
    const Eigen::Isometry3d X_WB = basePose(next.p_WB, next.yaw);
    com = balancer.step(X_WB, q, com.head<2>(), target, next.t - s.t, robot.q_stand).com_after;
  }

  // Smoothing (decision, StepOverOptions::upper_body_smoothing): a moving average over about
  // upper_body_smoothing / period waypoints, applied twice (a triangular window), per upper-body
  // joint, ends held. Averages of positions inside the joint boxes stay inside them.
  const double period = (samples.back().t - samples.front().t) / static_cast<double>(n - 1);
  const auto half = static_cast<std::ptrdiff_t>(std::lround(0.5 * o.upper_body_smoothing / period));
  if (half > 0) {
    const auto N = static_cast<std::ptrdiff_t>(n);
    std::vector<double> a(n), b(n);
    auto box = [&](const std::vector<double>& in, std::vector<double>& res) {
      double sum = 0;
      auto at_clamped = [&](std::ptrdiff_t i) {
        return in[static_cast<std::size_t>(std::clamp<std::ptrdiff_t>(i, 0, N - 1))];
      };
      for (std::ptrdiff_t i = -half; i <= half; ++i) sum += at_clamped(i);
      for (std::ptrdiff_t k = 0; k < N; ++k) {
        res[static_cast<std::size_t>(k)] = sum / static_cast<double>(2 * half + 1);
        sum += at_clamped(k + half + 1) - at_clamped(k - half);
      }
    };
    for (int qi : balancer.qIndices()) {
      for (std::size_t k = 0; k < n; ++k) a[k] = out.q[k][qi];
      box(a, b);
      box(b, a);
      for (std::size_t k = 0; k < n; ++k) out.q[k][qi] = a[k];
    }
  }

  // The self-clearance check (StepOverOptions::self_clearance) and the balance check (the exact
  // CoM) on the final motion, at every waypoint, from one forward kinematics per waypoint. A
  // self-collision is reported before a balance failure, wherever each is.
  const SelfClearance* sc = nullptr;
  if (o.self_clearance > 0) {
    if (!ctx.self_clearance || ctx.self_clearance_joints != joint_indices) {
      ctx.self_clearance = std::make_shared<const SelfClearance>(
          makeSelfClearance(model, *robot.profile, joint_indices));
      ctx.self_clearance_joints = joint_indices;
    }
    sc = ctx.self_clearance.get();
  }
  out.min_self_clearance = std::numeric_limits<double>::infinity();
  out.min_margin = std::numeric_limits<double>::infinity();
  Failure self_failure, balance_failure;
  SelfClearanceMemo memo;  // each pair's iterate and bound, carried from waypoint to waypoint
  for (std::size_t k = 0; k < n; ++k) {
    const Sample& s = samples[k];
    const Eigen::Vector3d c = balancer.centerOfMass(basePose(s.p_WB, s.yaw), out.q[k]);
    if (sc) {
      std::string pair;
      const double d =
          selfClearance(model, *sc, balancer.linkPoses(), o.self_clearance, &pair, &memo);
      out.min_self_clearance = std::min(out.min_self_clearance, d);
      if (d < o.self_clearance && !self_failure) {
        self_failure.kind = FailKind::SelfCollision;
        self_failure.t = s.t;
        self_failure.part = s.part;
        self_failure.where = pair;
        self_failure.message = "self clearance: " + pair + " may be as close as " +
                               fmt(std::max(d, 0.0) * 1000, 2) + " mm (lower bound; required " +
                               fmt(o.self_clearance * 1000, 1) + " mm) at " + at(s.t, s.part);
      }
    }
    out.com[k] = c;
    const double margin = polygonMargin(c.head<2>(), polygons[static_cast<std::size_t>(s.part)]);
    out.min_margin = std::min(out.min_margin, margin);
    if (margin < o.balance_margin && !balance_failure) {
      balance_failure.kind = FailKind::Balance;
      balance_failure.t = s.t;
      balance_failure.part = s.part;
      balance_failure.where = s.part == kPhase1   ? m.rear_leg->name
                              : s.part == kPhase3 ? m.front_leg->name
                                                  : "double";
      balance_failure.message = "balance: the CoM ground projection (" + fmt(c.x()) + ", " +
                                fmt(c.y()) + ") m is " + fmt(margin * 1000, 1) +
                                " mm inside the support polygon (required " +
                                fmt(o.balance_margin * 1000, 1) + " mm) at " + at(s.t, s.part);
    }
  }
  out.failure = self_failure ? self_failure : balance_failure;
  return out;
}

Plan assemblePlan(const CheckContext& ctx, const Motion& m, const std::vector<Sample>& samples,
                  const BalancePass& b) {
  const RobotData& robot = *ctx.robot;
  const RobotModel& model = *robot.model;
  const std::size_t n = samples.size();
  std::vector<std::string> names;
  for (int i = 0; i < model.nq(); ++i)
    names.push_back(model.joints()[static_cast<std::size_t>(model.jointOfQ(i))].name);
  std::vector<bool> is_leg(static_cast<std::size_t>(model.nq()), false);
  for (const LegData* leg : {m.front_leg, m.rear_leg})
    for (int qi : leg->chain.q) is_leg[static_cast<std::size_t>(qi)] = true;

  std::vector<PlanWaypoint> waypoints(n);
  for (std::size_t k = 0; k < n; ++k) {
    PlanWaypoint& w = waypoints[k];
    const Sample& s = samples[k];
    w.t = s.t;
    w.p_WB = s.p_WB;
    w.R_WB = Eigen::Quaterniond(Eigen::AngleAxisd(s.yaw, Eigen::Vector3d::UnitZ()));
    w.v_WB = s.v_WB;
    w.q = b.q[k];
    w.qdot = Eigen::VectorXd::Zero(model.nq());
    // Non-leg joints: central differences of the positions (one-sided at the ends).
    for (int i = 0; i < model.nq(); ++i) {
      if (is_leg[static_cast<std::size_t>(i)]) continue;
      double v = 0;
      if (k == 0) {
        v = (b.q[1][i] - b.q[0][i]) / (samples[1].t - samples[0].t);
      } else if (k + 1 == n) {
        v = (b.q[k][i] - b.q[k - 1][i]) / (samples[k].t - samples[k - 1].t);
      } else {
        const double ha = s.t - samples[k - 1].t, hb = samples[k + 1].t - s.t;
        v = (ha * ha * (b.q[k + 1][i] - b.q[k][i]) + hb * hb * (b.q[k][i] - b.q[k - 1][i])) /
            (ha * hb * (ha + hb));
      }
      w.qdot[i] = v;
    }
    for (std::size_t j = 0; j < 6; ++j) {
      w.qdot[m.front_leg->chain.q[j]] = s.front.qdot[j];
      w.qdot[m.rear_leg->chain.q[j]] = s.rear.qdot[j];
    }
  }
  const bool right_front = m.front_leg == &robot.right;
  const Support front_support = right_front ? Support::Right : Support::Left;
  const Support rear_support = right_front ? Support::Left : Support::Right;
  const PhaseTimes& T = m.times;
  std::vector<SupportInterval> support = {
      {T.approach_start, T.phase1_start, Support::Double, partName(kApproach)},
      {T.phase1_start, T.phase2_start, rear_support, partName(kPhase1)},
      {T.phase2_start, T.phase3_start, Support::Double, partName(kPhase2)},
      {T.phase3_start, T.settle_start, front_support, partName(kPhase3)},
      {T.settle_start, T.end, Support::Double, partName(kSettle)}};
  Plan plan(model.name(), std::move(names), std::move(waypoints), std::move(support));

  // Planned frames: both sole frames and the waist at the waypoint times.
  const double h_f = robot.ankle_height;
  for (const auto& [leg, y, front] :
       {std::tuple<const LegData*, double, bool>{m.front_leg, m.front_y, true},
        std::tuple<const LegData*, double, bool>{m.rear_leg, m.rear_y, false}}) {
    FrameTrack track;
    track.link = model.links()[static_cast<std::size_t>(leg->foot_link)].name;
    track.X_LF = leg->X_FS;
    track.t.reserve(n);
    track.X_WF.reserve(n);
    for (const Sample& s : samples) {
      const SagittalPose& p = front ? s.front_pose : s.rear_pose;
      track.t.push_back(s.t);
      track.X_WF.push_back(solePose(h_f, p.x, y, p.z, p.alpha, front ? s.front.beta : s.rear.beta));
    }
    plan.targets.push_back(std::move(track));
  }
  FrameTrack waist;
  waist.link = model.links()[static_cast<std::size_t>(model.rootLink())].name;
  waist.t.reserve(n);
  waist.X_WF.reserve(n);
  for (const Sample& s : samples) {
    waist.t.push_back(s.t);
    waist.X_WF.push_back(basePose(s.p_WB, s.yaw));
  }
  plan.targets.push_back(std::move(waist));
  return plan;
}

}  // namespace clearstep::detail
