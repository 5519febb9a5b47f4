// The step-over planner's robot data: legs as chains, their forward kinematics and Jacobian, the
// sagittal outline posed from 3D link frames and tested against the obstacle rectangle, and
// support polygons.
#include "step_over_planner_internal.h"

#include <clearstep/geometry/kinematics.h>
#include <clearstep/geometry/model_summary.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace clearstep::detail {

namespace {

const Joint& jointAt(const RobotModel& model, int j) {
  return model.joints()[static_cast<std::size_t>(j)];
}

LegData makeLeg(const RobotModel& model, const RobotProfile& profile, const LegProfile& leg) {
  LegData d;
  d.name = leg.name;
  d.chain = makeLegChain(model, profile, leg);
  if (d.chain.joints.size() != 6) {
    throw std::invalid_argument("planStepOver(): the " + leg.name + " leg has " +
                                std::to_string(d.chain.joints.size()) +
                                " joints; the planner needs six (hip yaw, roll, pitch, knee, "
                                "ankle pitch, roll)");
  }
  d.foot_link = d.chain.foot_link;
  auto link = [&](const std::string& name, const char* role) {
    const auto l = model.findLink(name);
    if (!l || !model.isAncestor(*l, d.foot_link) || !model.isAncestor(d.chain.base_link, *l)) {
      throw std::invalid_argument("planStepOver(): the " + leg.name + " leg's " + role + " link '" +
                                  name + "' is not on the chain from '" + profile.waist_link +
                                  "' to '" + leg.foot_link + "'");
    }
    return *l;
  };
  d.thigh_link = link(leg.thigh_link, "thigh");
  d.shank_link = link(leg.shank_link, "shank");
  d.ankle_link = jointAt(model, d.chain.joints.back()).child_link;
  for (int l = d.foot_link; l != d.chain.base_link;) {
    const int j = model.links()[static_cast<std::size_t>(l)].parent_joint;
    d.path.push_back(j);
    l = jointAt(model, j).parent_link;
  }
  std::reverse(d.path.begin(), d.path.end());
  d.X_FS = leg.X_FS;
  {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    for (int ji : d.path) {
      X = X * jointAt(model, ji).X_PJ;
      if (ji == d.chain.joints[2]) break;
    }
    d.p_BH = X.translation();
  }
  for (std::size_t k = 0; k < 6; ++k) {
    const Joint& j = jointAt(model, d.chain.joints[k]);
    d.has_limits[k] = j.limits.has_position_limits;
    d.lower[k] =
        j.limits.has_position_limits ? j.limits.lower : -std::numeric_limits<double>::infinity();
    d.upper[k] =
        j.limits.has_position_limits ? j.limits.upper : std::numeric_limits<double>::infinity();
    d.speed[k] = j.limits.velocity;
  }
  prepareFastIk(model, d);
  d.meshes = makeLegMeshes(model, d);
  return d;
}

Eigen::Isometry3d jointMotion(const Joint& j, double q) {
  Eigen::Isometry3d M = Eigen::Isometry3d::Identity();
  if (j.type == JointType::Revolute || j.type == JointType::Continuous) {
    M.linear() = Eigen::AngleAxisd(q, j.axis_J).toRotationMatrix();
  } else if (j.type == JointType::Prismatic) {
    M.translation() = j.axis_J * q;
  }
  return M;
}

/** X = X * jointMotion(j, q) for a revolute joint about +-e_k (k = Joint::aligned_axis): two of
 *  X's columns mixed, the third scaled, instead of a full product. Bit for bit the values of
 *  composePoses(X, jointMotion(j, q)) up to the sign of a zero: Eigen's AngleAxis gives the
 *  motion's diagonal entry on the axis as (1 - c) + c and its off-axis entries as c and
 *  +-a_k s, the other entries are zeros, which add nothing, and a sum of two products does not
 *  depend on their order. */
void rotateAboutAlignedAxis(Eigen::Isometry3d& X, const Joint& j, double q) {
  const int k = j.aligned_axis, i = (k + 1) % 3, jj = (k + 2) % 3;
  const double c = std::cos(q), s = std::sin(q);
  const double sk = j.axis_J[k] * s, one = (1.0 - c) + c;
  Eigen::Matrix4d& M = X.matrix();
  for (int r = 0; r < 3; ++r) {
    const double xi = M(r, i), xj = M(r, jj);
    M(r, k) *= one;
    M(r, i) = xi * c + xj * sk;
    M(r, jj) = xj * c - xi * sk;
  }
}

template <class Points>
Rect2 boundsOf(const Points& pts) {
  Rect2 b{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
          -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
  for (const Point2& p : pts) {
    b.x_min = std::min(b.x_min, p.x());
    b.x_max = std::max(b.x_max, p.x());
    b.z_min = std::min(b.z_min, p.y());
    b.z_max = std::max(b.z_max, p.y());
  }
  return b;
}

/** Distance between two axis-aligned boxes in x-z (0 when they overlap), m. */
double rectRectDistance(const Rect2& b, const Rect2& r) {
  const double dx = std::max({r.x_min - b.x_max, 0.0, b.x_min - r.x_max});
  const double dz = std::max({r.z_min - b.z_max, 0.0, b.z_min - r.z_max});
  return std::sqrt(dx * dx + dz * dz);  // not std::hypot: slow, and dx, dz are metres
}

template <class Points>
bool boxesDisjoint(const Points& pts, const Rect2& r) {
  const Rect2 b = boundsOf(pts);
  return b.x_max < r.x_min || b.x_min > r.x_max || b.z_max < r.z_min || b.z_min > r.z_max;
}

template <class Points>
double outlineRectDistance(const Points& pts, const Rect2& r, bool closed) {
  const std::size_t n = pts.size();
  double d = std::numeric_limits<double>::infinity();
  if (n == 1) return pointRectDistance(pts[0], r);
  const std::size_t edges = closed ? n : n - 1;
  for (std::size_t i = 0; i < edges; ++i)
    d = std::min(d, segmentRectDistance(pts[i], pts[(i + 1) % n], r));
  return d;
}

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

}  // namespace

double pointRectDistance(const Point2& p, const Rect2& r) {
  const double dx = std::max({r.x_min - p.x(), 0.0, p.x() - r.x_max});
  const double dz = std::max({r.z_min - p.y(), 0.0, p.y() - r.z_max});
  return std::sqrt(dx * dx + dz * dz);  // not std::hypot: slow, and dx, dz are metres
}

double pointSegmentDistance(const Point2& p, const Point2& a, const Point2& b) {
  const Point2 e = b - a;
  const double len2 = e.squaredNorm();
  const double u = len2 > 0 ? std::clamp((p - a).dot(e) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + u * e)).norm();
}

/** Distance of a closed segment from the rectangle, assuming they are disjoint. */
double segmentRectDistance(const Point2& a, const Point2& b, const Rect2& r) {
  double d = std::min(pointRectDistance(a, r), pointRectDistance(b, r));
  for (const Point2& c : {Point2(r.x_min, r.z_min), Point2(r.x_max, r.z_min),
                          Point2(r.x_max, r.z_max), Point2(r.x_min, r.z_max)})
    d = std::min(d, pointSegmentDistance(c, a, b));
  return d;
}

RobotData makeRobotData(const RobotModel& model, const RobotProfile& profile) {
  RobotData r;
  r.model = &model;
  r.profile = &profile;
  r.right = makeLeg(model, profile, profile.right_leg);
  r.left = makeLeg(model, profile, profile.left_leg);
  r.ankle_height = profile.ankle_height;
  r.toe = profile.toe_length;
  r.heel = profile.heel_length;
  r.sole_width = profile.sole_width;
  if (!(r.ankle_height > 0) || !(r.toe > 0) || !(r.heel > 0) || !(r.sole_width > 0))
    throw std::invalid_argument("planStepOver(): the profile's foot sizes must be > 0 (toe " +
                                fmt(r.toe) + ", heel " + fmt(r.heel) + ", ankle height " +
                                fmt(r.ankle_height) + ", sole width " + fmt(r.sole_width) + " m)");
  r.q_stand = standingConfiguration(profile, model);
  r.X_WB_stand = standingBasePose(model, profile);
  const auto X_WL = forwardKinematics(model, r.X_WB_stand, r.q_stand);
  double ankle_x = 0;
  for (LegData* leg : {&r.right, &r.left}) {
    const Eigen::Isometry3d X_WS = X_WL[static_cast<std::size_t>(leg->foot_link)] * leg->X_FS;
    leg->foot_y = X_WS.translation().y();
    ankle_x += 0.5 * (X_WS * Eigen::Vector3d(0, 0, r.ankle_height)).x();
    const Eigen::Isometry3d X_SF = leg->X_FS.inverse();
    leg->R_SF = X_SF.linear();
    leg->c_AF = X_SF.translation() - Eigen::Vector3d(0, 0, r.ankle_height);
  }
  r.X_WB_stand.translation().x() -= ankle_x;
  return r;
}

void legFrames(const RobotModel& model, const LegData& leg, const Eigen::Isometry3d& X_WB,
               const std::array<double, 6>& q, LegFrames& out) {
  Eigen::Isometry3d X = X_WB;
  std::array<Eigen::Vector3d, 6> axis, origin;
  std::size_t k = 0;
  out.X_WPath.resize(leg.path.size());
  for (std::size_t pi = 0; pi < leg.path.size(); ++pi) {
    const Joint& j = jointAt(model, leg.path[pi]);
    X = composePoses(X, j.X_PJ);
    if (j.type != JointType::Fixed) {
      axis[k] = X.linear() * j.axis_J;
      origin[k] = X.translation();
      if (j.aligned_axis >= 0 && j.type != JointType::Prismatic)
        rotateAboutAlignedAxis(X, j, q[k]);
      else
        X = composePoses(X, jointMotion(j, q[k]));
      ++k;
    }
    out.X_WPath[pi] = X;
    if (j.child_link == leg.thigh_link) out.X_WThigh = X;
    if (j.child_link == leg.shank_link) out.X_WShank = X;
    if (j.child_link == leg.ankle_link) out.X_WAnkle = X;
  }
  out.X_WFoot = X;
  const Eigen::Vector3d p = X.translation();
  for (std::size_t c = 0; c < 6; ++c) {
    const auto col = static_cast<Eigen::Index>(c);
    if (jointAt(model, leg.chain.joints[c]).type == JointType::Prismatic) {
      out.J.block<3, 1>(0, col) = axis[c];
      out.J.block<3, 1>(3, col).setZero();
    } else {
      out.J.block<3, 1>(0, col) = axis[c].cross(p - origin[c]);
      out.J.block<3, 1>(3, col) = axis[c];
    }
  }
}

Eigen::Matrix3d soleRotation(double alpha, double beta) {
  if (beta == 0.0) return Eigen::AngleAxisd(alpha, Eigen::Vector3d::UnitY()).toRotationMatrix();
  return (Eigen::AngleAxisd(beta, Eigen::Vector3d::UnitX()) *
          Eigen::AngleAxisd(alpha, Eigen::Vector3d::UnitY()))
      .toRotationMatrix();
}

Eigen::Isometry3d solePose(double ankle_height, double x, double y, double z,
                           const Eigen::Matrix3d& R_WS) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R_WS;
  X.translation() = Eigen::Vector3d(x, y, z) - X.linear() * Eigen::Vector3d(0, 0, ankle_height);
  return X;
}

Eigen::Isometry3d solePose(double ankle_height, double x, double y, double z, double alpha,
                           double beta) {
  return solePose(ankle_height, x, y, z, soleRotation(alpha, beta));
}

Eigen::Isometry3d footLinkPose(const LegData& leg, double ankle_height, double x, double y,
                               double z, const Eigen::Matrix3d& R_WS) {
  return solePose(ankle_height, x, y, z, R_WS) * leg.X_FS.inverse();
}

Eigen::Isometry3d footLinkPose(const LegData& leg, double ankle_height, double x, double y,
                               double z, double alpha, double beta) {
  return footLinkPose(leg, ankle_height, x, y, z, soleRotation(alpha, beta));
}

void followingRoll(const LegData& leg, double ankle_height, const Eigen::Isometry3d& X_WB,
                   const Eigen::Vector3d& v_WB, const Eigen::Vector3d& w_WB, double y, double z,
                   double zdot, double& beta, double& beta_dot) {
  const Eigen::Vector3d r = X_WB.linear() * leg.p_BH;  // waist origin -> hip, in W
  const Eigen::Vector3d p_WH = X_WB.translation() + r, v_WH = v_WB + w_WB.cross(r);
  const double a = y - p_WH.y();
  const double b = p_WH.z() - z;
  const double bg = p_WH.z() - ankle_height;
  const double adot = -v_WH.y(), bdot = v_WH.z() - zdot, bgdot = v_WH.z();
  beta = std::atan2(a, b) - std::atan2(a, bg);
  beta_dot = (b * adot - a * bdot) / (a * a + b * b) - (bg * adot - a * bgdot) / (a * a + bg * bg);
}

void poseLeg(const RobotProfile& profile, const LegFrames& f, PosedLeg& out) {
  auto place = [](const Eigen::Isometry3d& X, const Point2& p) {
    return sagittal(X * Eigen::Vector3d(p.x(), 0.0, p.y()));
  };
  const SagittalOutline& o = profile.outline;
  out.thigh = {place(f.X_WThigh, o.thigh.front()), place(f.X_WThigh, o.thigh.back())};
  out.shank.resize(o.shank.size());
  for (std::size_t i = 0; i < o.shank.size(); ++i) out.shank[i] = place(f.X_WShank, o.shank[i]);
  out.gap = {sagittal(f.X_WShank.translation()), sagittal(f.X_WAnkle.translation())};
  for (std::size_t i = 0; i < 3; ++i) out.foot[i] = place(f.X_WAnkle, o.foot[i]);
}

void poseLeg(const RobotProfile& profile, const LegData& leg,
             const std::vector<Eigen::Isometry3d>& X_WL, PosedLeg& out) {
  LegFrames f;
  f.X_WThigh = X_WL[static_cast<std::size_t>(leg.thigh_link)];
  f.X_WShank = X_WL[static_cast<std::size_t>(leg.shank_link)];
  f.X_WAnkle = X_WL[static_cast<std::size_t>(leg.ankle_link)];
  f.X_WFoot = X_WL[static_cast<std::size_t>(leg.foot_link)];
  poseLeg(profile, f, out);
}

namespace {

/** True when the closed segment meets the closed rectangle: bounding boxes (exact comparisons),
 *  then the exact predicate. */
bool segmentHits(const Point2& a, const Point2& b, const Rect2& r) {
  if (std::max(a.x(), b.x()) < r.x_min || std::min(a.x(), b.x()) > r.x_max ||
      std::max(a.y(), b.y()) < r.z_min || std::min(a.y(), b.y()) > r.z_max)
    return false;
  return segmentIntersectsRect(a, b, r, Arithmetic::Exact);
}

/** True when the closed polygon region meets the closed rectangle: some edge meets it, or the
 *  rectangle lies inside the polygon (then its corner does). The same decision as
 *  polygonIntersectsRect(), with every edge culled by its bounding box first. */
template <class Points>
bool polygonHits(const Points& pts, const Rect2& r) {
  if (boxesDisjoint(pts, r)) return false;
  const std::size_t n = pts.size();
  for (std::size_t i = 0; i < n; ++i)
    if (segmentHits(pts[i], pts[(i + 1) % n], r)) return true;
  const Point2 corner(r.x_min, r.z_min);
  const Rect2 bounds = boundsOf(pts);
  const double x0 = bounds.x_min, x1 = bounds.x_max, z0 = bounds.z_min, z1 = bounds.z_max;
  if (corner.x() < x0 || corner.x() > x1 || corner.y() < z0 || corner.y() > z1) return false;
  const std::vector<Point2> poly(pts.begin(), pts.end());
  return pointInPolygon(corner, poly, Arithmetic::Exact);
}

/** Which part meets the closed rectangle r (bounding boxes, then exact predicates). */
std::string partHitsRect(const PosedLeg& leg, const Rect2& rect, bool close_shank_gap) {
  if (segmentHits(leg.thigh[0], leg.thigh[1], rect)) return "thigh";
  if (polygonHits(leg.shank, rect)) return "shank";
  if (close_shank_gap && segmentHits(leg.gap[0], leg.gap[1], rect)) return "shank";
  if (polygonHits(leg.foot, rect)) return "foot";
  return {};
}

template <class Points>
double outlinePointDistance(const Points& pts, const Point2& c, bool closed) {
  const std::size_t n = pts.size();
  double d = (pts[0] - c).norm();
  const std::size_t edges = closed ? n : n - 1;
  for (std::size_t i = 0; i < edges; ++i)
    d = std::min(d, pointSegmentDistance(c, pts[i], pts[(i + 1) % n]));
  return d;
}

/** Which part comes within `clearance` of the corner point c (or contains it). */
std::string partNearPoint(const PosedLeg& leg, const Point2& c, double clearance,
                          bool close_shank_gap) {
  if (outlinePointDistance(leg.thigh, c, false) < clearance) return "thigh";
  if (outlinePointDistance(leg.shank, c, true) < clearance ||
      pointInPolygon(c, leg.shank, Arithmetic::Exact))
    return "shank";
  if (close_shank_gap && outlinePointDistance(leg.gap, c, false) < clearance) return "shank";
  const std::vector<Point2> foot(leg.foot.begin(), leg.foot.end());
  if (outlinePointDistance(leg.foot, c, true) < clearance ||
      pointInPolygon(c, foot, Arithmetic::Exact))
    return "foot";
  return {};
}

}  // namespace

double legBoxRectDistance(const PosedLeg& leg, const Rect2& rect) {
  Rect2 b = boundsOf(leg.thigh);
  for (const Rect2& part : {boundsOf(leg.shank), boundsOf(leg.gap), boundsOf(leg.foot)}) {
    b.x_min = std::min(b.x_min, part.x_min);
    b.x_max = std::max(b.x_max, part.x_max);
    b.z_min = std::min(b.z_min, part.z_min);
    b.z_max = std::max(b.z_max, part.z_max);
  }
  return rectRectDistance(b, rect);
}

std::string legHitsObstacle(const PosedLeg& leg, const Rect2& rect, double clearance,
                            bool close_shank_gap) {
  // Every outline point lies in the outline's bounding box: farther than the clearance, no hit.
  if (legBoxRectDistance(leg, rect) > clearance) return {};
  if (clearance <= 0) return partHitsRect(leg, rect, close_shank_gap);
  Rect2 wide = rect, tall = rect;
  wide.x_min -= clearance;
  wide.x_max += clearance;
  tall.z_max += clearance;
  std::string hit = partHitsRect(leg, wide, close_shank_gap);
  if (hit.empty()) hit = partHitsRect(leg, tall, close_shank_gap);
  if (!hit.empty()) return hit;
  // The corner discs matter only when the leg is near them.
  for (const Point2& c : {Point2(rect.x_min, rect.z_max), Point2(rect.x_max, rect.z_max)}) {
    Rect2 box{c.x() - clearance, c.y() - clearance, c.x() + clearance, c.y() + clearance};
    if (boxesDisjoint(leg.thigh, box) && boxesDisjoint(leg.shank, box) &&
        boxesDisjoint(leg.gap, box) && boxesDisjoint(leg.foot, box))
      continue;
    hit = partNearPoint(leg, c, clearance, close_shank_gap);
    if (!hit.empty()) return hit;
  }
  return {};
}

namespace {

/** Distance between the bounding box of pts and the rectangle: a lower bound of the distance of
 *  the points' outline from it. */
template <class Points>
double boxDistance(const Points& pts, const Rect2& r) {
  const Rect2 bounds = boundsOf(pts);
  const double x0 = bounds.x_min, x1 = bounds.x_max, z0 = bounds.z_min, z1 = bounds.z_max;
  const double dx = std::max({r.x_min - x1, 0.0, x0 - r.x_max});
  const double dz = std::max({r.z_min - z1, 0.0, z0 - r.z_max});
  return std::sqrt(dx * dx + dz * dz);  // not std::hypot: slow, and dx, dz are metres
}

}  // namespace

double legRectDistance(const PosedLeg& leg, const Rect2& rect, bool close_shank_gap) {
  if (!partHitsRect(leg, rect, close_shank_gap).empty()) return 0.0;
  double d = outlineRectDistance(leg.thigh, rect, false);
  if (boxDistance(leg.shank, rect) < d) d = std::min(d, outlineRectDistance(leg.shank, rect, true));
  if (close_shank_gap) d = std::min(d, outlineRectDistance(leg.gap, rect, false));
  if (boxDistance(leg.foot, rect) < d) d = std::min(d, outlineRectDistance(leg.foot, rect, true));
  return d;
}

double footLowestZ(const PosedLeg& leg) {
  return std::min({leg.foot[0].y(), leg.foot[1].y(), leg.foot[2].y()});
}

Rect2 obstacleRect(double x_o, double depth, double height) {
  Rect2 r;
  r.x_min = x_o;
  r.x_max = x_o + depth;
  r.z_min = 0.0;
  r.z_max = height;
  return r;
}

void soleCorners(const RobotData& robot, const Eigen::Isometry3d& X_WS,
                 std::vector<Eigen::Vector2d>& out) {
  const double w = 0.5 * robot.sole_width;
  for (const Eigen::Vector3d& c :
       {Eigen::Vector3d(robot.toe, w, 0), Eigen::Vector3d(robot.toe, -w, 0),
        Eigen::Vector3d(-robot.heel, -w, 0), Eigen::Vector3d(-robot.heel, w, 0)}) {
    const Eigen::Vector3d p = X_WS * c;
    out.emplace_back(p.x(), p.y());
  }
}

std::vector<Eigen::Vector2d> convexHull(std::vector<Eigen::Vector2d> points) {
  std::sort(points.begin(), points.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  points.erase(std::unique(points.begin(), points.end()), points.end());
  if (points.size() < 3) return points;
  std::vector<Eigen::Vector2d> hull(2 * points.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    while (k >= 2 && cross2(hull[k - 1] - hull[k - 2], points[i] - hull[k - 2]) <= 0) --k;
    hull[k++] = points[i];
  }
  for (std::size_t i = points.size() - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && cross2(hull[k - 1] - hull[k - 2], points[i] - hull[k - 2]) <= 0) --k;
    hull[k++] = points[i];
  }
  hull.resize(k - 1);
  return hull;
}

double polygonMargin(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& hull) {
  const std::size_t n = hull.size();
  if (n < 3) return -std::numeric_limits<double>::infinity();
  bool inside = true;
  double line = std::numeric_limits<double>::infinity();
  double outside = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& a = hull[i];
    const Eigen::Vector2d& b = hull[(i + 1) % n];
    const double d = cross2(b - a, p - a) / (b - a).norm();
    if (d < 0) inside = false;
    line = std::min(line, d);
    outside = std::min(outside, pointSegmentDistance(p, a, b));
  }
  return inside ? line : -outside;
}

std::string fmt(double v, int decimals) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, v);
  return buffer;
}

}  // namespace clearstep::detail
