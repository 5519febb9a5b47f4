// Leg inverse kinematics: the chain builder, the closed form for the HRP-2 leg structure and a
// damped-least-squares solver for any serial leg.
//
// Closed form. Everything is expressed in the base (waist) frame B at the zero posture and
// written as a product of exponentials: X_BF(q) = exp(xi_1 q_1) ... exp(xi_6 q_6) X_BF(0), with
// xi_i the screw of joint i's axis at zero posture (direction a_i through point o_i). The
// structure requires a_1 = s_1 z, a_2 = s_2 x, a_3..a_5 = s_i y, a_6 = s_6 x (s_i = +-1), the
// hip axes meeting at H, the ankle axes meeting at A; K is any point of the knee axis. With
// theta_i = s_i q_i, u = K - H, v = A - K:
//   R_BF R_BF(0)^T = Ra = Rz(t1) Rx(t2) Ry(t3 + t4 + t5) Rx(t6),
//   p_A(q) - H = Rz(t1) Rx(t2) Ry(t3) (u + Ry(t4) v),      p_BF = p_A + R_BF c_F,
// where c_F = R_BF(0)^T (p_BF(0) - A) is the fixed foot-frame offset of the foot from A.
// With r = Ra^T (H - p_A) (hip seen from the ankle, in the ankle-roll frame) and
// w = Ry(-(t4 + t5)) u + Ry(-t5) v (ankle seen from the hip in the same frame, before roll):
//   Rx(t6) r = -w, and w_y = u_y + v_y = d (the lateral offsets add up),
// so  r_y cos t6 - r_z sin t6 = -d  gives the ankle roll (two branches), then
// (w_x, w_z) = (-r_x, -+sqrt(rho^2 - d^2)) (rho^2 = r_y^2 + r_z^2), and in the sagittal plane
// (x, z), where Ry(-t) is the counter-clockwise rotation Rot(t),
//   (w_x, w_z) = Rot(t5) (Rot(t4) u_xz + v_xz),
// a planar two-link with link offset angles: the knee from the law of cosines, the ankle pitch
// from the angle between the two sides; the hip angles from Rz(t1) Rx(t2) Ry(t3) =
// Ra Rx(-t6) Ry(-(t4 + t5)) (Z-X-Y Euler angles, hip roll in (-90, 90) degrees).
//
// Branches. Knee: the flexed one, q_knee >= the value aligning thigh and shank (the zero
// posture when the leg is straight at zero, as on HRP-2 and HRP-4C). Ankle roll: both roots are
// solved and the one with the smaller total limit excess is returned, the hip-above-ankle one
// on a tie; the two coincide (a singularity) when the hip lies at distance |d| from the roll
// axis, and only near there can both respect HRP-2's limits. Revolute angles are reported in
// (-pi, pi], or shifted by 2 pi when that brings them inside the limits.
#include <clearstep/geometry/leg_ik.h>

#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace clearstep {
namespace {

constexpr double kPi = 3.14159265358979323846;
/** Tolerance of the structure test: axis direction (sine of the angle) and axis distances, m. */
constexpr double kStructureTol = 1e-10;
/** Rounding allowance on the law-of-cosines argument at full stretch (not a clamp of reach). */
constexpr double kCosineSlack = 1e-12;
/** A closed-form solution whose own forward kinematics misses the target by more than this is
 *  reported unreachable (fail closed): m and rad. */
constexpr double kResidualTol = 1e-8;

std::string fmt(double v) {
  std::ostringstream out;
  out.precision(10);
  out << v;
  return out.str();
}

std::string fmt(const Eigen::Vector3d& v) {
  std::ostringstream out;
  out.precision(10);
  out << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return out.str();
}

const Joint& jointAt(const RobotModel& model, int j) {
  return model.joints()[static_cast<std::size_t>(j)];
}

const Link& linkAt(const RobotModel& model, int l) {
  return model.links()[static_cast<std::size_t>(l)];
}

Eigen::Isometry3d motion(const Joint& j, double q) {
  Eigen::Isometry3d M = Eigen::Isometry3d::Identity();
  if (j.type == JointType::Revolute || j.type == JointType::Continuous) {
    M.linear() = Eigen::AngleAxisd(q, j.axis_J).toRotationMatrix();
  } else if (j.type == JointType::Prismatic) {
    M.translation() = j.axis_J * q;
  }
  return M;
}

/** All joints (fixed included) from `base` down to `foot`, base first; empty when `foot` is not
 *  below `base`. */
std::vector<int> pathJoints(const RobotModel& model, int base, int foot) {
  std::vector<int> path;
  int l = foot;
  while (l != base) {
    const int j = linkAt(model, l).parent_joint;
    if (j < 0) return {};
    path.push_back(j);
    l = jointAt(model, j).parent_link;
  }
  std::reverse(path.begin(), path.end());
  return path;
}

/** The path of a chain, checked against the model. */
std::vector<int> chainPath(const char* function, const RobotModel& model, const LegChain& chain) {
  const int n_links = static_cast<int>(model.links().size());
  if (chain.base_link < 0 || chain.base_link >= n_links || chain.foot_link < 0 ||
      chain.foot_link >= n_links) {
    throw std::invalid_argument(std::string(function) + "(): chain '" + chain.name +
                                "' has link indices base " + std::to_string(chain.base_link) +
                                ", foot " + std::to_string(chain.foot_link) + "; model '" +
                                model.name() + "' has " + std::to_string(n_links) + " links");
  }
  std::vector<int> path = pathJoints(model, chain.base_link, chain.foot_link);
  std::vector<int> moving;
  for (int j : path) {
    if (jointAt(model, j).type != JointType::Fixed) moving.push_back(j);
  }
  if (path.empty() && chain.base_link != chain.foot_link) moving.push_back(-1);
  if (moving != chain.joints || chain.q.size() != chain.joints.size()) {
    throw std::invalid_argument(std::string(function) + "(): chain '" + chain.name +
                                "' does not match model '" + model.name() +
                                "' (rebuild it with makeLegChain)");
  }
  return path;
}

void checkTarget(const char* function, const Eigen::Isometry3d& X_BF) {
  if (!X_BF.matrix().allFinite()) {
    throw std::invalid_argument(std::string(function) + "(): target pose X_BF is not finite");
  }
  const Eigen::Matrix3d R = X_BF.linear();
  const double orth = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (orth > 1e-9 || R.determinant() < 0) {
    throw std::invalid_argument(std::string(function) +
                                "(): target rotation is not a rotation: max |R^T R - I| = " +
                                fmt(orth) + ", det R = " + fmt(R.determinant()));
  }
}

double rotationAngle(const Eigen::Matrix3d& R) {
  return Eigen::AngleAxisd(Eigen::Quaterniond(R).normalized()).angle();
}

Eigen::Vector3d rotationVector(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(Eigen::Quaterniond(R).normalized());
  return aa.angle() * aa.axis();
}

/** Fills the limit fields of a result from its q. */
void fillLimits(const RobotModel& model, const LegChain& chain, LegIkResult& r) {
  r.limit_excess.assign(r.q.size(), 0.0);
  r.within_limits = true;
  for (std::size_t k = 0; k < r.q.size(); ++k) {
    const JointLimits& lim = jointAt(model, chain.joints[k]).limits;
    if (!lim.has_position_limits) continue;
    const double excess = std::max({0.0, lim.lower - r.q[k], r.q[k] - lim.upper});
    r.limit_excess[k] = excess;
    if (excess > 0) {
      r.message += std::string(r.within_limits ? "joint limits exceeded:" : ";") + " '" +
                   jointAt(model, chain.joints[k]).name + "' q = " + fmt(r.q[k]) + " rad is " +
                   fmt(excess) + " rad " + (r.q[k] < lim.lower ? "below" : "above") + " [" +
                   fmt(lim.lower) + ", " + fmt(lim.upper) + "]";
      r.within_limits = false;
    }
  }
}

/** Sets position_error and orientation_error of r against the target. */
void fillErrors(const RobotModel& model, const LegChain& chain, const Eigen::Isometry3d& X_BF,
                LegIkResult& r) {
  const Eigen::Isometry3d X = legForwardKinematics(model, chain, r.q);
  r.position_error = (X_BF.translation() - X.translation()).norm();
  r.orientation_error = rotationAngle(X_BF.linear().transpose() * X.linear());
}

/** The zero-posture geometry the closed form needs, or why the chain does not have it. */
struct AnalyticLeg {
  bool ok = false;
  std::string reason;
  double s[6] = {1, 1, 1, 1, 1, 1};                     ///< axis signs: a_i = s_i e_i
  Eigen::Vector3d H = Eigen::Vector3d::Zero();          ///< hip centre at zero posture, B, m
  Eigen::Vector3d u = Eigen::Vector3d::Zero();          ///< K - H, B, m
  Eigen::Vector3d v = Eigen::Vector3d::Zero();          ///< A - K, B, m
  Eigen::Vector3d c_F = Eigen::Vector3d::Zero();        ///< foot origin from A, in F, m
  Eigen::Matrix3d R_BF0 = Eigen::Matrix3d::Identity();  ///< foot orientation at zero posture
  double d = 0;                                         ///< lateral offset u_y + v_y, m
};

AnalyticLeg analyzeLeg(const RobotModel& model, int base, int foot) {
  AnalyticLeg g;
  const std::vector<int> path = pathJoints(model, base, foot);
  // Zero-posture joint frames in B.
  std::vector<Eigen::Vector3d> axes, points;
  std::vector<int> moving;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int ji : path) {
    const Joint& j = jointAt(model, ji);
    X = X * j.X_PJ;
    if (j.type == JointType::Fixed) continue;
    moving.push_back(ji);
    if (j.type == JointType::Prismatic) {
      g.reason = "joint '" + j.name + "' is prismatic; the closed form needs revolute joints";
      return g;
    }
    axes.push_back(X.linear() * j.axis_J);
    points.push_back(X.translation());
  }
  if (moving.size() != 6) {
    g.reason = "the chain has " + std::to_string(moving.size()) +
               " moving joints; the closed form needs 6 (hip yaw, roll, pitch, knee, ankle "
               "pitch, roll)";
    return g;
  }
  const char* roles[6] = {"hip yaw", "hip roll", "hip pitch", "knee", "ankle pitch", "ankle roll"};
  const int dirs[6] = {2, 0, 1, 1, 1, 0};
  const char* dir_names[3] = {"x", "y", "z"};
  for (int i = 0; i < 6; ++i) {
    const Eigen::Vector3d e = Eigen::Vector3d::Unit(dirs[i]);
    const Eigen::Vector3d& a = axes[static_cast<std::size_t>(i)];
    if (a.cross(e).norm() > kStructureTol) {
      g.reason = std::string(roles[i]) + " joint '" + jointAt(model, moving[i]).name +
                 "' has axis " + fmt(a) +
                 " in the base frame at zero posture; the closed form "
                 "needs it along " +
                 dir_names[dirs[i]];
      return g;
    }
    g.s[i] = a.dot(e) > 0 ? 1.0 : -1.0;
  }
  const Eigen::Vector3d &o1 = points[0], &o2 = points[1], &o3 = points[2], &o4 = points[3],
                        &o5 = points[4], &o6 = points[5];
  // Lines: yaw (o1x, o1y, *), roll (*, o2y, o2z), pitch (o3x, *, o3z).
  const double hip_gap =
      std::max({std::abs(o1.x() - o3.x()), std::abs(o1.y() - o2.y()), std::abs(o2.z() - o3.z())});
  if (hip_gap > kStructureTol) {
    g.reason = "the hip axes do not meet at one point: yaw axis through " + fmt(o1) +
               ", roll through " + fmt(o2) + ", pitch through " + fmt(o3) + " (gap " +
               fmt(hip_gap) + " m)";
    return g;
  }
  // Ankle pitch (o5x, *, o5z) and roll (*, o6y, o6z).
  if (std::abs(o5.z() - o6.z()) > kStructureTol) {
    g.reason = "the ankle pitch axis (through " + fmt(o5) + ") and roll axis (through " + fmt(o6) +
               ") do not meet (height gap " + fmt(std::abs(o5.z() - o6.z())) + " m)";
    return g;
  }
  g.H = Eigen::Vector3d(o1.x(), o1.y(), o2.z());
  const Eigen::Vector3d A(o5.x(), o6.y(), o5.z());
  g.u = o4 - g.H;
  g.v = A - o4;
  g.d = g.u.y() + g.v.y();
  const double thigh = std::hypot(g.u.x(), g.u.z()), shank = std::hypot(g.v.x(), g.v.z());
  if (thigh < 1e-6 || shank < 1e-6) {
    g.reason =
        "degenerate sagittal two-link: thigh " + fmt(thigh) + " m, shank " + fmt(shank) + " m";
    return g;
  }
  g.R_BF0 = X.linear();
  g.c_F = g.R_BF0.transpose() * (X.translation() - A);
  g.ok = true;
  return g;
}

/** Revolute angle representative (mod 2 pi) inside the limits when one exists. */
double bestRepresentative(const Joint& j, double q) {
  q = wrapAngle(q);
  if (!j.limits.has_position_limits) return q;
  auto excess = [&](double x) { return std::max({0.0, j.limits.lower - x, x - j.limits.upper}); };
  double best = q;
  for (double c : {q - 2 * kPi, q + 2 * kPi}) {
    if (excess(c) < excess(best)) best = c;
  }
  return best;
}

Eigen::Matrix3d Rx(double t) { return Eigen::AngleAxisd(t, Eigen::Vector3d::UnitX()).matrix(); }
Eigen::Matrix3d Ry(double t) { return Eigen::AngleAxisd(t, Eigen::Vector3d::UnitY()).matrix(); }

}  // namespace

Eigen::Isometry3d legForwardKinematics(const RobotModel& model, const LegChain& chain,
                                       const std::vector<double>& q) {
  const std::vector<int> path = chainPath("legForwardKinematics", model, chain);
  if (q.size() != chain.joints.size()) {
    throw std::invalid_argument("legForwardKinematics(): q has " + std::to_string(q.size()) +
                                " entries; chain '" + chain.name + "' has " +
                                std::to_string(chain.joints.size()) + " joints");
  }
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  std::size_t k = 0;
  for (int ji : path) {
    const Joint& j = jointAt(model, ji);
    if (j.type == JointType::Fixed) {
      X = X * j.X_PJ;
    } else {
      if (!std::isfinite(q[k])) {
        throw std::invalid_argument("legForwardKinematics(): q[" + std::to_string(k) +
                                    "] (joint '" + j.name + "') is not finite");
      }
      X = X * j.X_PJ * motion(j, q[k]);
      ++k;
    }
  }
  return X;
}

LegChain makeLegChain(const RobotModel& model, const RobotProfile& profile, const LegProfile& leg) {
  const std::string where = "makeLegChain(): leg '" + leg.name + "': ";
  LegChain chain;
  chain.name = leg.name;
  const auto base = model.findLink(profile.waist_link);
  if (!base) {
    throw std::invalid_argument(where + "waist link '" + profile.waist_link +
                                "' is not a link of model '" + model.name() + "'");
  }
  const auto foot = model.findLink(leg.foot_link);
  if (!foot) {
    throw std::invalid_argument(where + "foot link '" + leg.foot_link +
                                "' is not a link of model '" + model.name() + "'");
  }
  chain.base_link = *base;
  chain.foot_link = *foot;
  if (leg.joints.empty()) throw std::invalid_argument(where + "the leg lists no joints");
  for (const std::string& name : leg.joints) {
    const auto j = model.findJoint(name);
    if (!j) {
      throw std::invalid_argument(where + "joint '" + name + "' is not a joint of model '" +
                                  model.name() + "'");
    }
    if (jointAt(model, *j).type == JointType::Fixed) {
      throw std::invalid_argument(where + "joint '" + name + "' is fixed");
    }
  }
  const std::vector<int> path = pathJoints(model, *base, *foot);
  if (path.empty()) {
    throw std::invalid_argument(where + "foot link '" + leg.foot_link +
                                "' is not below waist link '" + profile.waist_link + "'");
  }
  std::vector<std::string> moving_names;
  for (int ji : path) {
    const Joint& j = jointAt(model, ji);
    if (j.type == JointType::Fixed) continue;
    chain.joints.push_back(ji);
    chain.q.push_back(j.q_index);
    moving_names.push_back(j.name);
  }
  if (moving_names != leg.joints) {
    std::string listed, actual;
    for (const auto& n : leg.joints) listed += (listed.empty() ? "" : ", ") + n;
    for (const auto& n : moving_names) actual += (actual.empty() ? "" : ", ") + n;
    throw std::invalid_argument(
        where + "joints [" + listed + "] are not the serial chain of moving joints from '" +
        profile.waist_link + "' to '" + leg.foot_link + "', which is [" + actual + "]");
  }
  const AnalyticLeg g = analyzeLeg(model, *base, *foot);
  chain.analytic = g.ok;
  chain.analytic_reason = g.reason;
  return chain;
}

LegIkResult solveLegAnalytic(const RobotModel& model, const LegChain& chain,
                             const Eigen::Isometry3d& X_BF) {
  if (!chain.analytic) {
    throw std::invalid_argument("solveLegAnalytic(): chain '" + chain.name +
                                "' has no closed form: " + chain.analytic_reason);
  }
  chainPath("solveLegAnalytic", model, chain);
  checkTarget("solveLegAnalytic", X_BF);
  const AnalyticLeg g = analyzeLeg(model, chain.base_link, chain.foot_link);
  if (!g.ok) {
    throw std::invalid_argument("solveLegAnalytic(): chain '" + chain.name +
                                "' has no closed form in this model: " + g.reason);
  }
  LegIkResult result;
  const Eigen::Matrix3d R = X_BF.linear();
  const Eigen::Matrix3d Ra = R * g.R_BF0.transpose();
  const Eigen::Vector3d p_A = X_BF.translation() - R * g.c_F;
  const Eigen::Vector3d r = Ra.transpose() * (g.H - p_A);

  // Ankle roll: r_y cos t6 - r_z sin t6 = rho cos(t6 + phi) = -d.
  const double rho = std::hypot(r.y(), r.z());
  if (rho < std::abs(g.d)) {
    result.message = "solveLegAnalytic(): unreachable: the hip is " + fmt(rho) +
                     " m from the ankle roll axis, less than the lateral leg offset |d| = " +
                     fmt(std::abs(g.d)) + " m";
    return result;
  }
  const double phi = std::atan2(r.z(), r.y());
  const double roll_angle = std::acos(std::clamp(-g.d / rho, -1.0, 1.0));
  const double w_x = -r.x();
  const double w_z_abs = std::sqrt(std::max(0.0, rho * rho - g.d * g.d));

  // Knee: law of cosines on the sagittal two-link (the same for both roll branches).
  const Eigen::Vector2d u2(g.u.x(), g.u.z()), v2(g.v.x(), g.v.z());
  const double lu = u2.norm(), lv = v2.norm();
  const double L = std::hypot(w_x, w_z_abs);
  const double C = (L * L - lu * lu - lv * lv) / (2 * lu * lv);
  if (C > 1 + kCosineSlack) {
    result.message = "solveLegAnalytic(): unreachable: hip-to-ankle distance in the leg plane " +
                     fmt(L) + " m exceeds the full leg length " + fmt(lu + lv) + " m by " +
                     fmt(L - (lu + lv)) + " m";
    return result;
  }
  if (C < -1 - kCosineSlack) {
    result.message = "solveLegAnalytic(): unreachable: hip-to-ankle distance in the leg plane " +
                     fmt(L) + " m is below the fully folded length " + fmt(std::abs(lu - lv)) +
                     " m";
    return result;
  }
  const double alpha_u = std::atan2(u2.y(), u2.x()), alpha_v = std::atan2(v2.y(), v2.x());
  // Flexed branch: q4 = q4_straight + acos(C), at or beyond the angle aligning thigh and shank
  // (the zero posture when the leg is straight at zero, as on HRP-2).
  const double q4_straight = g.s[3] * (alpha_v - alpha_u);
  const double q4 = q4_straight + std::acos(std::clamp(C, -1.0, 1.0));
  const double t4 = g.s[3] * q4;
  const Eigen::Vector2d m = Eigen::Rotation2Dd(t4) * u2 + v2;

  // Two ankle-roll branches: t6 + phi = +-roll_angle, i.e. the hip above (w_z < 0) or below
  // (w_z > 0) the ankle in the ankle-pitch frame. Both reach the target; the one with the
  // smaller total limit excess is returned, the hip-above branch on a tie.
  LegIkResult best;
  double best_excess = 0;
  for (int branch = 0; branch < 2; ++branch) {
    const double t6 = (branch == 0 ? roll_angle : -roll_angle) - phi;
    const double w_z = branch == 0 ? -w_z_abs : w_z_abs;
    // Ankle pitch: (w_x, w_z) = Rot(t5) m.
    const double t5 = std::atan2(m.x() * w_z - m.y() * w_x, m.x() * w_x + m.y() * w_z);
    // Hip: Rz(t1) Rx(t2) Ry(t3) = Ra Rx(-t6) Ry(-(t4 + t5)), hip roll in [-90, 90] degrees.
    const Eigen::Matrix3d M = Ra * Rx(-t6) * Ry(-(t4 + t5));
    const double t1 = std::atan2(-M(0, 1), M(1, 1));
    const double t2 = std::atan2(M(2, 1), std::hypot(M(0, 1), M(1, 1)));
    const double t3 = std::atan2(-M(2, 0), M(2, 2));
    const double theta[6] = {t1, t2, t3, t4, t5, t6};
    LegIkResult candidate;
    candidate.q.resize(6);
    for (std::size_t k = 0; k < 6; ++k) {
      candidate.q[k] = bestRepresentative(jointAt(model, chain.joints[k]), g.s[k] * theta[k]);
    }
    candidate.reachable = true;
    fillLimits(model, chain, candidate);
    double excess = 0;
    for (double x : candidate.limit_excess) excess += x;
    if (branch == 0 || excess < best_excess) {
      best = std::move(candidate);
      best_excess = excess;
    }
  }
  result = std::move(best);
  fillErrors(model, chain, X_BF, result);
  if (!(result.position_error <= kResidualTol && result.orientation_error <= kResidualTol)) {
    result.reachable = false;
    result.within_limits = false;
    result.message = "solveLegAnalytic(): closed-form solution misses the target by " +
                     fmt(result.position_error) + " m, " + fmt(result.orientation_error) +
                     " rad (numerical breakdown near a singularity)";
  }
  return result;
}

LegIkResult solveLegNumeric(const RobotModel& model, const LegChain& chain,
                            const Eigen::Isometry3d& X_BF, const std::vector<double>& q0,
                            const NumericIkOptions& options) {
  const std::vector<int> path = chainPath("solveLegNumeric", model, chain);
  checkTarget("solveLegNumeric", X_BF);
  if (q0.size() != chain.joints.size()) {
    throw std::invalid_argument("solveLegNumeric(): q0 has " + std::to_string(q0.size()) +
                                " entries; chain '" + chain.name + "' has " +
                                std::to_string(chain.joints.size()) + " joints");
  }
  for (std::size_t k = 0; k < q0.size(); ++k) {
    if (!std::isfinite(q0[k])) {
      throw std::invalid_argument("solveLegNumeric(): q0[" + std::to_string(k) +
                                  "] = " + fmt(q0[k]) + " is not finite");
    }
  }
  if (!(options.max_iterations >= 0) || !(options.damping >= 0) ||
      !(options.position_tolerance > 0) || !(options.orientation_tolerance > 0)) {
    throw std::invalid_argument(
        "solveLegNumeric(): options must have max_iterations >= 0, damping >= 0 and positive "
        "tolerances (got " +
        std::to_string(options.max_iterations) + ", " + fmt(options.damping) + ", " +
        fmt(options.position_tolerance) + ", " + fmt(options.orientation_tolerance) + ")");
  }
  const std::size_t n = chain.joints.size();

  // Pose error (position; rotation vector of R_target R^T) and the chain Jacobian, both in B.
  auto evaluate = [&](const std::vector<double>& q, Eigen::Matrix<double, 6, 1>& e,
                      Eigen::MatrixXd* J) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    std::vector<Eigen::Vector3d> axes, origins;
    std::vector<bool> prismatic;
    std::size_t k = 0;
    for (int ji : path) {
      const Joint& j = jointAt(model, ji);
      X = X * j.X_PJ;
      if (j.type == JointType::Fixed) continue;
      axes.push_back(X.linear() * j.axis_J);
      origins.push_back(X.translation());
      prismatic.push_back(j.type == JointType::Prismatic);
      X = X * motion(j, q[k]);
      ++k;
    }
    e.head<3>() = X_BF.translation() - X.translation();
    e.tail<3>() = rotationVector(X_BF.linear() * X.linear().transpose());
    if (J) {
      J->resize(6, static_cast<Eigen::Index>(n));
      for (std::size_t c = 0; c < n; ++c) {
        const auto col = static_cast<Eigen::Index>(c);
        if (prismatic[c]) {
          J->block<3, 1>(0, col) = axes[c];
          J->block<3, 1>(3, col).setZero();
        } else {
          J->block<3, 1>(0, col) = axes[c].cross(X.translation() - origins[c]);
          J->block<3, 1>(3, col) = axes[c];
        }
      }
    }
  };

  LegIkResult result;
  std::vector<double> q = q0;
  Eigen::Matrix<double, 6, 1> e;
  Eigen::MatrixXd J;
  evaluate(q, e, &J);
  double cost = e.squaredNorm();
  double lambda = options.damping;
  int iterations = 0;
  bool converged = false;
  for (;;) {
    if (e.head<3>().norm() <= options.position_tolerance &&
        e.tail<3>().norm() <= options.orientation_tolerance) {
      converged = true;
      break;
    }
    if (iterations >= options.max_iterations) break;
    ++iterations;
    // Damped least squares with Levenberg-Marquardt adaptation: lambda starts at
    // options.damping, shrinks tenfold after a step that reduces the error and grows tenfold
    // when none does (the step is then rejected; each try counts as an iteration). The
    // undamped Gauss-Newton step (SVD pseudo-inverse, with backtracking) is tried too and the
    // candidate that reduces the error most is taken: near a singular solution (the ankle-roll
    // branches merging) the damped step crawls while Gauss-Newton still converges linearly.
    const Eigen::Matrix<double, 6, 6> A =
        J * J.transpose() + lambda * lambda * Eigen::Matrix<double, 6, 6>::Identity();
    const Eigen::VectorXd dq_damped = J.transpose() * A.ldlt().solve(e);
    const Eigen::VectorXd dq_gn =
        Eigen::JacobiSVD<Eigen::MatrixXd>(J, Eigen::ComputeThinU | Eigen::ComputeThinV).solve(e);
    double best_cost = cost;
    std::vector<double> best_q;
    Eigen::Matrix<double, 6, 1> best_e;
    // Candidates: the damped step, and the Gauss-Newton step with backtracking (1, 1/2, 1/4,
    // 1/8: near a fold the full step overshoots).
    const std::pair<const Eigen::VectorXd*, double> candidates[] = {
        {&dq_damped, 1.0}, {&dq_gn, 1.0}, {&dq_gn, 0.5}, {&dq_gn, 0.25}, {&dq_gn, 0.125}};
    for (const auto& [dq, t] : candidates) {
      if (!dq->allFinite()) continue;
      std::vector<double> q_new = q;
      for (std::size_t k = 0; k < n; ++k) q_new[k] += t * (*dq)[static_cast<Eigen::Index>(k)];
      Eigen::Matrix<double, 6, 1> e_new;
      evaluate(q_new, e_new, nullptr);
      const double cost_new = e_new.squaredNorm();
      if (cost_new < best_cost) {
        best_cost = cost_new;
        best_q = std::move(q_new);
        best_e = e_new;
      }
    }
    if (!best_q.empty()) {
      q = std::move(best_q);
      evaluate(q, e, &J);
      cost = best_cost;
      lambda *= 0.1;
    } else {
      lambda = std::max(lambda * 10, 1e-9);
      if (lambda > 1e6) break;  // no descent possible: a local minimum away from the target
    }
  }
  result.q = q;
  result.iterations = iterations;
  result.reachable = converged;
  fillLimits(model, chain, result);
  fillErrors(model, chain, X_BF, result);
  if (!converged) {
    result.within_limits = false;
    result.message = "solveLegNumeric(): did not converge in " + std::to_string(iterations) +
                     " iterations: position error " + fmt(e.head<3>().norm()) +
                     " m, orientation error " + fmt(e.tail<3>().norm()) + " rad";
  }
  return result;
}

LegIkResult solveLeg(const RobotModel& model, const LegChain& chain, const Eigen::Isometry3d& X_BF,
                     const std::vector<double>& q0) {
  if (chain.analytic) return solveLegAnalytic(model, chain, X_BF);
  return solveLegNumeric(model, chain, X_BF, q0);
}

}  // namespace clearstep
