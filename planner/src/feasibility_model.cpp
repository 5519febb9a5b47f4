// The sagittal robot model of the feasibility analysis: extraction from the URDF model and the
// profile, planar leg kinematics, the outline's convex pieces and the separating-axis measure.
#include "feasibility_internal.h"
#include "format_number.h"

#include <clearstep/geometry/kinematics.h>

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace clearstep {

namespace {

using detail::num;

constexpr double kAxisTolerance = 1e-9;

Point2 xz(const Eigen::Vector3d& p) { return {p.x(), p.z()}; }

/** The link a profile leg's foot outline is given in: the child of the leg's last joint. */
int ankleLink(const RobotModel& model, const LegProfile& leg) {
  return model.joints()[static_cast<std::size_t>(model.jointIndex(leg.joints.back()))].child_link;
}

/** Joint frame X_WJ at the posture of X_WL. */
Eigen::Isometry3d jointFrame(const RobotModel& model, const std::vector<Eigen::Isometry3d>& X_WL,
                             int joint) {
  const Joint& j = model.joints()[static_cast<std::size_t>(joint)];
  return X_WL[static_cast<std::size_t>(j.parent_link)] * j.X_PJ;
}

struct LegExtraction {
  SagittalLegModel leg;
  std::array<int, 3> pitch_joints{};  ///< joint indices
};

/** The outline points of `link`'s frame, placed at zero posture and expressed relative to
 *  `origin` (a body origin). */
std::vector<Point2> outlineInBody(const std::string& what, const std::vector<Point2>& points,
                                  const Eigen::Isometry3d& X_WF, const Point2& origin) {
  const Eigen::Matrix3d& R = X_WF.linear();
  if (std::abs(std::abs(R(1, 1)) - 1.0) > kAxisTolerance)
    throw std::invalid_argument("makeSagittalRobotModel(): the " + what +
                                " outline frame is turned off the sagittal plane at zero posture "
                                "(its y axis has world y component " +
                                num(R(1, 1)) + ")");
  std::vector<Point2> out;
  for (const Point2& p : points)
    out.push_back(xz(X_WF * Eigen::Vector3d(p.x(), 0.0, p.y())) - origin);
  return out;
}

LegExtraction extractLeg(const RobotModel& model, const RobotProfile& profile,
                         const LegProfile& leg, const std::vector<Eigen::Isometry3d>& X_WL) {
  LegExtraction out;
  SagittalLegModel& s = out.leg;
  s.name = leg.name;
  std::vector<int> pitch;
  for (const std::string& name : leg.joints) {
    const int ji = model.jointIndex(name);
    const Joint& j = model.joints()[static_cast<std::size_t>(ji)];
    const Eigen::Vector3d axis_W = jointFrame(model, X_WL, ji).linear() * j.axis_J;
    if (std::abs(std::abs(axis_W.y()) - 1.0) <= kAxisTolerance) pitch.push_back(ji);
  }
  if (pitch.size() != 3)
    throw std::invalid_argument("makeSagittalRobotModel(): the " + leg.name + " leg has " +
                                std::to_string(pitch.size()) +
                                " joints with a +-y axis at zero posture; the sagittal model "
                                "needs exactly 3 (hip pitch, knee, ankle pitch)");
  std::array<Point2, 3> p_W;
  for (std::size_t k = 0; k < 3; ++k) {
    const int ji = pitch[k];
    out.pitch_joints[k] = ji;
    const Joint& j = model.joints()[static_cast<std::size_t>(ji)];
    const Eigen::Isometry3d X_WJ = jointFrame(model, X_WL, ji);
    s.joints[k] = j.name;
    s.sign[k] = (X_WJ.linear() * j.axis_J).y() > 0 ? 1.0 : -1.0;
    if (!j.limits.has_position_limits)
      throw std::invalid_argument("makeSagittalRobotModel(): joint " + j.name + " of the " +
                                  leg.name + " leg has no position limits");
    s.lower[k] = j.limits.lower;
    s.upper[k] = j.limits.upper;
    p_W[k] = xz(X_WJ.translation());
  }
  const Point2 waist = xz(X_WL[static_cast<std::size_t>(model.rootLink())].translation());
  s.p_WH = p_W[0] - waist;
  s.p_HK = p_W[1] - p_W[0];
  s.p_KA = p_W[2] - p_W[1];
  if (s.p_HK.norm() <= 0 || s.p_KA.norm() <= 0)
    throw std::invalid_argument("makeSagittalRobotModel(): the " + leg.name +
                                " leg's thigh or shank has zero sagittal length");
  const Eigen::Isometry3d X_WS =
      X_WL[static_cast<std::size_t>(model.linkIndex(leg.foot_link))] * leg.X_FS;
  if (std::abs(X_WS.linear()(2, 2) - 1.0) > kAxisTolerance)
    throw std::invalid_argument("makeSagittalRobotModel(): the " + leg.name +
                                " sole frame is not flat at zero posture");
  s.p_AS = xz(X_WS.translation()) - p_W[2];
  if (std::abs(-s.p_AS.y() - profile.ankle_height) > 1e-6)
    throw std::invalid_argument("makeSagittalRobotModel(): the " + leg.name + " sole is " +
                                num(-s.p_AS.y()) +
                                " m below the ankle pitch axis but the profile's ankle_height is " +
                                num(profile.ankle_height) + " m");
  s.thigh = outlineInBody(leg.name + " thigh", profile.outline.thigh,
                          X_WL[static_cast<std::size_t>(model.linkIndex(leg.thigh_link))], p_W[0]);
  s.shank = outlineInBody(leg.name + " shank", profile.outline.shank,
                          X_WL[static_cast<std::size_t>(model.linkIndex(leg.shank_link))], p_W[1]);
  s.foot = outlineInBody(leg.name + " foot", profile.outline.foot,
                         X_WL[static_cast<std::size_t>(ankleLink(model, leg))], p_W[2]);
  return out;
}

void addMass(SagittalBody& body, double mass, const Point2& p) {
  const double total = body.mass + mass;
  if (total <= 0) return;
  body.p_BCm = (body.p_BCm * body.mass + p * mass) / total;
  body.mass = total;
}

}  // namespace

SagittalRobotModel makeSagittalRobotModel(const RobotModel& model, const RobotProfile& profile) {
  if (!(profile.toe_length > 0) || !(profile.heel_length > 0) || !(profile.ankle_height > 0))
    throw std::invalid_argument(
        "makeSagittalRobotModel(): the profile's foot sizes must be > 0 (d1 " +
        num(profile.toe_length) + ", d2 " + num(profile.heel_length) + ", h_f " +
        num(profile.ankle_height) + " m)");
  Eigen::VectorXd q = standingConfiguration(profile, model);
  for (const LegProfile* leg : {&profile.right_leg, &profile.left_leg})
    for (const std::string& name : leg->joints) q[model.qIndex(name)] = 0.0;
  const std::vector<Eigen::Isometry3d> X_WL =
      forwardKinematics(model, Eigen::Isometry3d::Identity(), q);

  SagittalRobotModel robot;
  robot.robot_name = model.name();
  robot.toe_length = profile.toe_length;
  robot.heel_length = profile.heel_length;
  robot.ankle_height = profile.ankle_height;
  LegExtraction lead = extractLeg(model, profile, profile.right_leg, X_WL);
  LegExtraction rear = extractLeg(model, profile, profile.left_leg, X_WL);

  // Every link joins the body of its nearest ancestor pitch joint, or the waist.
  const Point2 waist = xz(X_WL[static_cast<std::size_t>(model.rootLink())].translation());
  for (std::size_t li = 0; li < model.links().size(); ++li) {
    const Link& link = model.links()[li];
    if (link.inertial.mass <= 0) continue;
    const Point2 p = xz(X_WL[li] * link.inertial.p_LCm);
    SagittalBody* body = &robot.waist_body;
    Point2 origin = waist;
    for (int cur = static_cast<int>(li); cur >= 0;) {
      const int ji = model.links()[static_cast<std::size_t>(cur)].parent_joint;
      if (ji < 0) break;
      bool found = false;
      for (LegExtraction* e : {&lead, &rear})
        for (std::size_t k = 0; k < 3 && !found; ++k)
          if (e->pitch_joints[k] == ji) {
            body = k == 0 ? &e->leg.thigh_body : (k == 1 ? &e->leg.shank_body : &e->leg.foot_body);
            origin = xz(jointFrame(model, X_WL, ji).translation());
            found = true;
          }
      if (found) break;
      cur = model.joints()[static_cast<std::size_t>(ji)].parent_link;
    }
    addMass(*body, link.inertial.mass, p - origin);
    robot.total_mass += link.inertial.mass;
  }
  if (!(robot.total_mass > 0))
    throw std::invalid_argument("makeSagittalRobotModel(): model '" + model.name() +
                                "' has no mass");
  robot.lead = std::move(lead.leg);
  robot.rear = std::move(rear.leg);
  return robot;
}

namespace detail {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double clamp1(double v) { return std::max(-1.0, std::min(1.0, v)); }

void fillTrig(PlanarLegPose& pose) {
  for (std::size_t k = 0; k < 3; ++k) {
    pose.cos_theta[k] = std::cos(pose.theta[k]);
    pose.sin_theta[k] = std::sin(pose.theta[k]);
  }
}

/** rotate(theta[b], p) with the cached cosine and sine. */
Point2 rotated(const PlanarLegPose& pose, std::size_t b, const Point2& p) {
  const double c = pose.cos_theta[b], s = pose.sin_theta[b];
  return {p.x() * c + p.y() * s, -p.x() * s + p.y() * c};
}

double jointViolation(const SagittalLegModel& leg, const std::array<double, 3>& q,
                      double knee_flexion, double knee_min, double margin) {
  double v = -kInf;
  for (std::size_t k = 0; k < 3; ++k)
    v = std::max(v, std::max(leg.lower[k] + margin - q[k], q[k] - (leg.upper[k] - margin)));
  return std::max(v, knee_min + margin - knee_flexion);
}

double cross(const Point2& a, const Point2& b) { return a.x() * b.y() - a.y() * b.x(); }

double polygonArea2(const std::vector<Point2>& p) {
  double a = 0;
  for (std::size_t i = 0; i < p.size(); ++i) a += cross(p[i], p[(i + 1) % p.size()]);
  return a;
}

bool isConvexCcw(const std::vector<Point2>& p) {
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Point2& a = p[i];
    const Point2& b = p[(i + 1) % p.size()];
    const Point2& c = p[(i + 2) % p.size()];
    if (cross(b - a, c - b) < 0) return false;
  }
  return true;
}

/** Ear clipping of a simple CCW polygon. */
std::vector<std::vector<Point2>> triangulate(std::vector<Point2> p, const std::string& what) {
  std::vector<std::vector<Point2>> out;
  while (p.size() > 3) {
    bool clipped = false;
    for (std::size_t i = 0; i < p.size() && !clipped; ++i) {
      const std::size_t ip = (i + p.size() - 1) % p.size(), in = (i + 1) % p.size();
      const Point2 &a = p[ip], &b = p[i], &c = p[in];
      if (cross(b - a, c - b) <= 0) continue;  // reflex or flat
      bool empty = true;
      for (std::size_t j = 0; j < p.size() && empty; ++j) {
        if (j == ip || j == i || j == in) continue;
        const Point2& v = p[j];
        if (cross(b - a, v - a) >= 0 && cross(c - b, v - b) >= 0 && cross(a - c, v - c) >= 0)
          empty = false;
      }
      if (!empty) continue;
      out.push_back({a, b, c});
      p.erase(p.begin() + static_cast<std::ptrdiff_t>(i));
      clipped = true;
    }
    if (!clipped)
      throw std::invalid_argument("makeLegOutline(): the " + what +
                                  " outline is not a simple polygon (no ear to clip)");
  }
  out.push_back(p);
  return out;
}

}  // namespace

PlanarLegPose planarLegIk(const SagittalLegModel& leg, const Point2& waist, const Point2& ankle,
                          double alpha, double knee_min, double margin) {
  PlanarLegPose pose;
  pose.hip = waist + leg.p_WH;
  const double L1 = leg.p_HK.norm(), L2 = leg.p_KA.norm();
  const double beta1 = std::atan2(-leg.p_HK.x(), -leg.p_HK.y());
  const double beta2 = std::atan2(-leg.p_KA.x(), -leg.p_KA.y());
  const Point2 d = ankle - pose.hip;
  const double D = d.norm();
  pose.reach_violation = std::max(D - (L1 + L2), std::abs(L1 - L2) - D);
  const double gamma = std::acos(clamp1((D * D - L1 * L1 - L2 * L2) / (2 * L1 * L2)));
  const double psi_d = D > 1e-12 ? std::atan2(-d.x(), -d.y()) : 0.0;
  const double delta =
      std::acos(clamp1((L1 * L1 + D * D - L2 * L2) / (2 * L1 * std::max(D, 1e-12))));
  const double psi1 = psi_d - delta, psi2 = psi1 + gamma;
  pose.theta = {psi1 - beta1, psi2 - beta2, alpha};
  fillTrig(pose);
  pose.knee = pose.hip + rotated(pose, 0, leg.p_HK);
  pose.ankle = pose.knee + rotated(pose, 1, leg.p_KA);
  pose.q = {pose.theta[0] / leg.sign[0], (pose.theta[1] - pose.theta[0]) / leg.sign[1],
            (pose.theta[2] - pose.theta[1]) / leg.sign[2]};
  pose.joint_violation =
      jointViolation(leg, pose.q, pose.theta[1] - pose.theta[0], knee_min, margin);
  return pose;
}

PlanarLegPose planarLegFk(const SagittalLegModel& leg, const Point2& waist,
                          const std::array<double, 3>& q) {
  PlanarLegPose pose;
  pose.q = q;
  pose.theta[0] = leg.sign[0] * q[0];
  pose.theta[1] = pose.theta[0] + leg.sign[1] * q[1];
  pose.theta[2] = pose.theta[1] + leg.sign[2] * q[2];
  pose.hip = waist + leg.p_WH;
  fillTrig(pose);
  pose.knee = pose.hip + rotated(pose, 0, leg.p_HK);
  pose.ankle = pose.knee + rotated(pose, 1, leg.p_KA);
  pose.joint_violation = jointViolation(leg, q, pose.theta[1] - pose.theta[0], -kInf, 0.0);
  pose.reach_violation = -kInf;
  return pose;
}

LegOutline makeLegOutline(const SagittalLegModel& leg, bool close_shank_gap) {
  LegOutline out;
  out.parts.push_back({"thigh", 0, leg.thigh});
  out.parts.push_back({"shank", 1, leg.shank});
  if (close_shank_gap) out.parts.push_back({"shank axis", 1, {Point2::Zero(), leg.p_KA}});
  out.parts.push_back({"foot", 2, leg.foot});
  auto finish = [](OutlinePiece& piece) {
    const std::size_t n = piece.points.size();
    const std::size_t edges = n == 2 ? 2 : n;
    for (std::size_t e = 0; e < edges; ++e) {
      const Point2& a = piece.points[e % n];
      const Point2& b = piece.points[(e + 1) % n];
      const Point2 d = b - a;
      const double len = d.norm();
      if (!(len > 0)) continue;
      piece.normals.emplace_back(d.y() / len, -d.x() / len);
      piece.normal_vertex.push_back(static_cast<int>(e % n));
    }
  };
  for (std::size_t i = 0; i < out.parts.size(); ++i) {
    const LegOutline::Part& part = out.parts[i];
    const std::string what = leg.name + " " + part.name;
    if (part.points.size() < 2)
      throw std::invalid_argument("makeLegOutline(): the " + what + " outline has " +
                                  std::to_string(part.points.size()) + " points; need >= 2");
    if (part.points.size() == 2) {
      out.pieces.push_back({part.body, static_cast<int>(i), part.points, {}, {}});
      continue;
    }
    std::vector<Point2> p = part.points;
    const double area2 = polygonArea2(p);
    if (!(std::abs(area2) > 1e-12))
      throw std::invalid_argument("makeLegOutline(): the " + what + " outline has zero area");
    if (area2 < 0) std::reverse(p.begin(), p.end());
    if (isConvexCcw(p)) {
      out.pieces.push_back({part.body, static_cast<int>(i), p, {}, {}});
      continue;
    }
    for (auto& tri : triangulate(p, what))
      out.pieces.push_back({part.body, static_cast<int>(i), std::move(tri), {}, {}});
  }
  for (OutlinePiece& piece : out.pieces) finish(piece);
  return out;
}

double pieceSeparation(const OutlinePiece& piece, const PlanarLegPose& pose, const Box& box,
                       double cutoff, std::vector<Point2>& placed) {
  placePoints(piece.points, pose, piece.body, placed);
  double min_x = kInf, max_x = -kInf, min_z = kInf, max_z = -kInf;
  for (const Point2& p : placed) {
    min_x = std::min(min_x, p.x());
    max_x = std::max(max_x, p.x());
    min_z = std::min(min_z, p.y());
    max_z = std::max(max_z, p.y());
  }
  double sep = std::max(std::max(box.x0 - max_x, min_x - box.x1), std::max(min_z - box.h, -max_z));
  if (sep >= cutoff) return sep;
  const std::size_t b = static_cast<std::size_t>(piece.body);
  const double c = pose.cos_theta[b], s = pose.sin_theta[b];
  for (std::size_t e = 0; e < piece.normals.size(); ++e) {
    const Point2& nb = piece.normals[e];
    const double nx = nb.x() * c + nb.y() * s, nz = -nb.x() * s + nb.y() * c;
    // The box corner minimising n.q.
    const double qx = nx >= 0 ? box.x0 : box.x1, qz = nz >= 0 ? 0.0 : box.h;
    const Point2& a = placed[static_cast<std::size_t>(piece.normal_vertex[e])];
    sep = std::max(sep, nx * (qx - a.x()) + nz * (qz - a.y()));
  }
  return sep;
}

void placePoints(const std::vector<Point2>& body_points, const PlanarLegPose& pose, int body,
                 std::vector<Point2>& out) {
  const Point2 o = bodyOrigin(pose, body);
  const double c = pose.cos_theta[static_cast<std::size_t>(body)];
  const double s = pose.sin_theta[static_cast<std::size_t>(body)];
  out.resize(body_points.size());
  for (std::size_t i = 0; i < body_points.size(); ++i) {
    const Point2& p = body_points[i];
    out[i] = {o.x() + p.x() * c + p.y() * s, o.y() - p.x() * s + p.y() * c};
  }
}

double separation(const std::vector<Point2>& piece, const Box& box) {
  double min_x = kInf, max_x = -kInf, min_z = kInf, max_z = -kInf;
  for (const Point2& p : piece) {
    min_x = std::min(min_x, p.x());
    max_x = std::max(max_x, p.x());
    min_z = std::min(min_z, p.y());
    max_z = std::max(max_z, p.y());
  }
  // The box's own axes.
  double sep = std::max(std::max(box.x0 - max_x, min_x - box.x1), std::max(min_z - box.h, -max_z));
  const std::array<Point2, 4> corners = {Point2(box.x0, 0.0), Point2(box.x1, 0.0),
                                         Point2(box.x1, box.h), Point2(box.x0, box.h)};
  // The piece's edge normals: gap = min over the corners of the signed distance from the edge's
  // line on the outer side (signedArea2(b, a, q) / |b - a| for a CCW edge a->b).
  auto edgeGap = [&](const Point2& a, const Point2& b) {
    const Point2 e = b - a;
    const double len = e.norm();
    if (!(len > 0)) return -kInf;
    double g = kInf;
    for (const Point2& q : corners) g = std::min(g, cross(q - a, e) / len);
    return g;
  };
  if (piece.size() == 2) {
    sep = std::max(sep, std::max(edgeGap(piece[0], piece[1]), edgeGap(piece[1], piece[0])));
  } else {
    for (std::size_t i = 0; i < piece.size(); ++i)
      sep = std::max(sep, edgeGap(piece[i], piece[(i + 1) % piece.size()]));
  }
  return sep;
}

double lowestInSlab(const std::vector<Point2>& piece, double x0, double x1) {
  double min_x = kInf, max_x = -kInf;
  for (const Point2& p : piece) {
    min_x = std::min(min_x, p.x());
    max_x = std::max(max_x, p.x());
  }
  if (max_x < x0 || min_x > x1) return kInf;
  // Clip to x >= x0 then x <= x1 (Sutherland-Hodgman; for a segment, the same on its ends).
  auto clip = [](const std::vector<Point2>& in, double bound, double side,
                 std::vector<Point2>& out) {
    out.clear();
    const std::size_t n = in.size();
    const bool closed = n > 2;
    for (std::size_t i = 0; i < n; ++i) {
      const Point2& a = in[i];
      const bool a_in = side * (a.x() - bound) >= 0;
      if (a_in) out.push_back(a);
      if (!closed && i + 1 == n) break;
      const Point2& b = in[(i + 1) % n];
      const bool b_in = side * (b.x() - bound) >= 0;
      if (a_in != b_in) {
        const double t = (bound - a.x()) / (b.x() - a.x());
        out.emplace_back(bound, a.y() + t * (b.y() - a.y()));
      }
    }
  };
  thread_local std::vector<Point2> once, twice;
  clip(piece, x0, 1.0, once);
  if (once.empty()) return kInf;
  clip(once, x1, -1.0, twice);
  if (twice.empty()) return kInf;
  double lo = kInf, hi = -kInf;
  for (const Point2& v : twice) {
    lo = std::min(lo, v.y());
    hi = std::max(hi, v.y());
  }
  return hi < 0 ? kInf : lo;
}

double comX(const SagittalRobotModel& robot, const Point2& waist, const PlanarLegPose& lead,
            const PlanarLegPose& rear) {
  double m = robot.waist_body.mass * (waist.x() + robot.waist_body.p_BCm.x());
  auto leg = [&m](const SagittalLegModel& model, const PlanarLegPose& p) {
    m += model.thigh_body.mass * (p.hip + rotated(p, 0, model.thigh_body.p_BCm)).x();
    m += model.shank_body.mass * (p.knee + rotated(p, 1, model.shank_body.p_BCm)).x();
    m += model.foot_body.mass * (p.ankle + rotated(p, 2, model.foot_body.p_BCm)).x();
  };
  leg(robot.lead, lead);
  leg(robot.rear, rear);
  return m / robot.total_mass;
}

}  // namespace detail

}  // namespace clearstep
