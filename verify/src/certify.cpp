#include "certify.h"

#include "exact.h"
#include "fault_injection.h"
#include "hull_gjk.h"

#include <clearstep/geometry/kinematics.h>
#include <clearstep/geometry/link_hulls.h>
#include <clearstep/geometry/mesh_distance.h>

#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/detail/primitive_shape_algorithm/triangle_distance.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace clearstep::detail {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
/** GJK's stopping tolerance on the hulls (its result only gives the direction of the bound). */
constexpr double kGjkTolerance = 1e-7;
/** Rounding allowance of the separating-axis gap (dot products of coordinates of a few m). */
constexpr double kAxisGuard = 1e-9;
/** FCL's triangle distances are exact up to rounding; a distance must exceed the required one
 *  by at least this much (or the ambiguity band, if larger) to certify. */
constexpr double kMeshGuard = 1e-9;

fcl::Transform3d toFcl(const Eigen::Isometry3d& X) {
  fcl::Transform3d T = fcl::Transform3d::Identity();
  T.linear() = X.linear();
  T.translation() = X.translation();
  return T;
}

double overlap(double a0, double a1, const std::vector<std::pair<double, double>>& spans) {
  double s = 0;
  for (const auto& [b0, b1] : spans) s += std::max(0.0, std::min(a1, b1) - std::max(a0, b0));
  return s;
}

bool inSpans(double t, const std::vector<std::pair<double, double>>& spans) {
  for (const auto& [b0, b1] : spans)
    if (t >= b0 && t <= b1) return true;
  return false;
}

std::vector<std::pair<double, double>> complementOf(
    const std::vector<std::pair<double, double>>& excluded, double t0, double t1) {
  std::vector<std::pair<double, double>> out;
  double cur = t0;
  for (const auto& [a, b] : excluded) {
    if (a > cur) out.emplace_back(cur, a);
    cur = std::max(cur, b);
  }
  if (cur < t1) out.emplace_back(cur, t1);
  return out;
}

/** Adds the wall time of its scope to a counter (profiling only). */
class ScopedTimer {
 public:
  ScopedTimer(double& sink, bool on)
      : sink_(on ? &sink : nullptr),
        start_(on ? std::chrono::steady_clock::now() : std::chrono::steady_clock::time_point{}) {}
  ~ScopedTimer() {
    if (sink_)
      *sink_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  ScopedTimer(const ScopedTimer&) = delete;
  ScopedTimer& operator=(const ScopedTimer&) = delete;

 private:
  double* sink_;
  std::chrono::steady_clock::time_point start_;
};

std::string fmt(double v, int prec = 6) {
  std::ostringstream s;
  s.precision(prec);
  s << v;
  return s.str();
}

std::atomic<DistanceFaultHook> g_distance_fault{nullptr};

/** Test-only fault injection (fault_injection.h): nothing unless a test set a hook. */
void injectFault(DistanceQuery query, double& min_distance) {
  if (const DistanceFaultHook hook = g_distance_fault.load(std::memory_order_relaxed))
    hook(query, min_distance);
}

}  // namespace

void setDistanceFaultHook(DistanceFaultHook hook) {
  g_distance_fault.store(hook, std::memory_order_relaxed);
}

BodyDistance meshDistanceFcl(const BodyGeometry& a, const Eigen::Isometry3d& X_WA,
                             const BodyGeometry& b, const Eigen::Isometry3d& X_WB,
                             std::pair<int, int> seed) {
  // The geometry overload: a CollisionObject would recompute the shared model's local AABB
  // over all its vertices (and write to it) on every query; the result is the same.
  const fcl::DistanceRequestd req(true);
  fcl::DistanceResultd res;
  if (seed.first >= 0 && seed.second >= 0 && seed.first < a.bvh->num_tris &&
      seed.second < b.bvh->num_tris) {
    // FCL keeps the smallest triangle distance it meets in `res` and prunes every pair of
    // boxes at least that far apart; it does not reset `res`. Seeded with the distance of the
    // given triangles (computed as FCL's OBBRSS traversal computes a leaf: the same relative
    // transform and function), it searches only for closer pairs and returns the same minimum.
    const fcl::Transform3d tf = toFcl(X_WA).inverse(Eigen::Isometry) * toFcl(X_WB);
    const fcl::Triangle& ta = a.bvh->tri_indices[seed.first];
    const fcl::Triangle& tb = b.bvh->tri_indices[seed.second];
    const fcl::Vector3d* va = a.bvh->vertices;
    const fcl::Vector3d* vb = b.bvh->vertices;
    fcl::Vector3d p, q;
    const double d = fcl::detail::TriangleDistance<double>::triDistance(
        va[ta[0]], va[ta[1]], va[ta[2]], vb[tb[0]], vb[tb[1]], vb[tb[2]], tf, p, q);
    if (std::isfinite(d)) res.update(d, a.bvh.get(), b.bvh.get(), seed.first, seed.second, p, q);
  }
  fcl::distance(a.bvh.get(), toFcl(X_WA), b.bvh.get(), toFcl(X_WB), req, res);
  injectFault(DistanceQuery::Mesh, res.min_distance);
  // A NaN would pass std::max below as 0 (contact), an infinity as certainly clear: neither is
  // a distance, so the query fails (the certifier makes the pair undecided).
  if (!std::isfinite(res.min_distance))
    throw std::runtime_error("meshDistanceFcl(): FCL returned distance " + fmt(res.min_distance));
  BodyDistance out;
  out.distance = std::max(0.0, res.min_distance);
  out.triangle_a = static_cast<int>(res.b1);
  out.triangle_b = static_cast<int>(res.b2);
  if (res.b1 >= 0 && res.b2 >= 0 && static_cast<std::size_t>(res.b1) < a.mesh.triangles.size() &&
      static_cast<std::size_t>(res.b2) < b.mesh.triangles.size()) {
    const TriangleDistance td =
        triangleDistance(posedTriangle(a.mesh, X_WA, static_cast<std::size_t>(out.triangle_a)),
                         posedTriangle(b.mesh, X_WB, static_cast<std::size_t>(out.triangle_b)));
    out.p_WA = td.p_A;
    out.p_WB = td.p_B;
  }
  return out;
}

namespace {

/** The body's hull as GJK and hullSupport() read it. */
GjkHull gjkHull(const BodyGeometry& g) {
  return {&g.hull_vertices, &g.hull_offsets, &g.hull_neighbours};
}

/** max over the body's hull vertices v of u_W . (X v): u_W . p + max (R^T u_W) . v, every
 *  vertex looked at. NaN when there is no vertex or u_W or X is not finite (maxDot() skips NaN
 *  products). */
double maxProjection(const BodyGeometry& g, const Eigen::Isometry3d& X,
                     const Eigen::Vector3d& u_W) {
  const Eigen::Vector3d d = X.linear().transpose() * u_W;
  const double offset = u_W.dot(X.translation());
  if (g.hull_vertices.empty() || !d.allFinite() || !std::isfinite(offset))
    return std::numeric_limits<double>::quiet_NaN();
  return offset + maxDot(g.hull_vertices, d);
}

}  // namespace

namespace {

/** A lower bound of the distance between the bodies' hulls for any unit u: the gap
 *  min_b u.b - max_a u.a of their hull vertices along u, less a rounding allowance (negative
 *  when the projections overlap; NaN when a pose or u is not finite). */
double axisGap(const BodyGeometry& a, const Eigen::Isometry3d& X_WA, const BodyGeometry& b,
               const Eigen::Isometry3d& X_WB, const Eigen::Vector3d& u) {
  return -maxProjection(b, X_WB, -u) - maxProjection(a, X_WA, u) - kAxisGuard;
}

/** GJK on the hulls and the separating-axis gap along the direction between its nearest
 *  points: `lower` is -1 when a body has no hull, 0 when they overlap or GJK fails. */
struct HullGap {
  double lower = 0;
  Eigen::Vector3d p_WA = Eigen::Vector3d::Zero(), p_WB = Eigen::Vector3d::Zero();
};

HullGap hullGap(const BodyGeometry& a, const Eigen::Isometry3d& X_WA, const BodyGeometry& b,
                const Eigen::Isometry3d& X_WB,
                const Eigen::Vector3d& toward = Eigen::Vector3d::Zero(),
                std::array<int, 2>* start = nullptr) {
  HullGap out;
  if (!a.hull || !b.hull || a.hull_vertices.empty() || b.hull_vertices.empty()) {
    out.lower = -1;
    return out;
  }
  // Our GJK (hull_gjk.h) climbs the hulls' edges for its support points and starts from the
  // pair's last direction; FCL's (libccd) scans every vertex on each support query. FCL's
  // answers when ours does not converge.
  const GjkResult g =
      gjkHullDistance(gjkHull(a), X_WA, gjkHull(b), X_WB, toward, kGjkTolerance, start);
  double distance = 0;
  if (g.status == GjkResult::Status::Failed) {
    fcl::DistanceRequestd req(true);  // with the nearest points
    req.gjk_solver_type = fcl::GST_LIBCCD;
    req.distance_tolerance = kGjkTolerance;
    fcl::DistanceResultd res;
    fcl::distance(a.hull.get(), toFcl(X_WA), b.hull.get(), toFcl(X_WB), req, res);
    distance = res.min_distance;
    out.p_WA = res.nearest_points[0];
    out.p_WB = res.nearest_points[1];
  } else if (g.status == GjkResult::Status::Separated) {
    distance = g.distance;
    out.p_WA = g.p_WA;
    out.p_WB = g.p_WB;
  }
  injectFault(DistanceQuery::Hull, distance);
  if (!std::isfinite(distance)) return out;  // fail closed: no bound
  if (distance <= 0) return out;
  // GJK's distance is not itself a bound (it stops when its own bounds are within the
  // tolerance, in floating point). The separating-axis gap along the direction between its
  // nearest points is one: for any unit u, the hulls are at least min_b u.b - max_a u.a apart.
  // With GJK converged, u is the closest direction and the gap is the distance; a poor u only
  // makes the bound weaker.
  Eigen::Vector3d u = out.p_WB - out.p_WA;
  const double n = u.norm();
  if (!std::isfinite(n) || !(n > 0)) return out;
  u /= n;
  out.lower = std::max(0.0, axisGap(a, X_WA, b, X_WB, u));
  return out;
}

/** The point of g's mesh (posed by X) nearest to p_W, in W, and its triangle, when it is within
 *  `within` of p_W; triangle -1 otherwise. */
std::pair<Eigen::Vector3d, int> nearestMeshPoint(const BodyGeometry& g, const Eigen::Isometry3d& X,
                                                 const Eigen::Vector3d& p_W, double within) {
  const Eigen::Vector3d p = X.inverse() * p_W;  // in the body frame
  double best = within * within;
  int best_t = -1;
  Eigen::Vector3d best_p = p;
  for (std::size_t i = 0; i < g.mesh.triangles.size(); ++i) {
    const Eigen::Vector3d q = closestPointOnTriangle(p, meshTriangle(g.mesh, i));
    const double d2 = (q - p).squaredNorm();
    if (d2 <= best) {
      best = d2;
      best_t = static_cast<int>(i);
      best_p = q;
    }
  }
  return {X * best_p, best_t};
}

}  // namespace

double hullDistanceLowerBound(const BodyGeometry& a, const Eigen::Isometry3d& X_WA,
                              const BodyGeometry& b, const Eigen::Isometry3d& X_WB) {
  return hullGap(a, X_WA, b, X_WB).lower;
}

std::optional<BodyDistance> meshDistanceFromHulls(const BodyGeometry& a,
                                                  const Eigen::Isometry3d& X_WA,
                                                  const BodyGeometry& b,
                                                  const Eigen::Isometry3d& X_WB) {
  constexpr double kOnSurface = 1e-9;  // m
  const HullGap h = hullGap(a, X_WA, b, X_WB);
  if (!(h.lower > 0)) return std::nullopt;
  const auto [q_a, t_a] = nearestMeshPoint(a, X_WA, h.p_WA, kOnSurface);
  if (t_a < 0) return std::nullopt;
  const auto [q_b, t_b] = nearestMeshPoint(b, X_WB, h.p_WB, kOnSurface);
  if (t_b < 0) return std::nullopt;
  BodyDistance out;
  out.distance = (q_b - q_a).norm();
  if (!(out.distance - h.lower <= kHullMeasureTolerance)) return std::nullopt;
  out.p_WA = q_a;
  out.p_WB = q_b;
  out.triangle_a = t_a;
  out.triangle_b = t_b;
  return out;
}

double facingVertexDistance(const BodyGeometry& a, const Eigen::Isometry3d& X_WA,
                            const BodyGeometry& b, const Eigen::Isometry3d& X_WB,
                            std::array<int, 2>* start) {
  if (a.hull_vertices.empty() || b.hull_vertices.empty()) return kInf;
  Eigen::Vector3d toward = X_WB * b.sphere_center - X_WA * a.sphere_center;
  if (!(toward.squaredNorm() > 0)) toward = Eigen::Vector3d::UnitX();
  // Any two vertices give an upper bound: the hull climbs' ends are as good as the scan's.
  const int ia = hullSupport(gjkHull(a), X_WA, toward, start ? (*start)[0] : -1);
  const int ib = hullSupport(gjkHull(b), X_WB, -toward, start ? (*start)[1] : -1);
  if (start) *start = {ia, ib};
  return (X_WA * a.hull_vertices[static_cast<std::size_t>(ia)] -
          X_WB * b.hull_vertices[static_cast<std::size_t>(ib)])
      .norm();
}

double floorDistance(const BodyGeometry& a, const Eigen::Isometry3d& X_WA, int* vertex) {
  double z = kInf;
  const Eigen::RowVector3d r = X_WA.linear().row(2);
  const double tz = X_WA.translation().z();
  for (std::size_t i = 0; i < a.hull_vertices.size(); ++i) {
    const double zi = r.dot(a.hull_vertices[i]) + tz;
    if (zi < z) {
      z = zi;
      if (vertex) *vertex = static_cast<int>(i);
    }
  }
  return z;
}

ObstacleProximity obstacleProximity(const CollisionModel& cm, const VerifyOptions& options,
                                    const std::vector<PairSpec>* pairs,
                                    const CertificationResult* certified) {
  const std::size_t n_obstacles = cm.obstacles.size();
  // [body * obstacles + obstacle]: the certified intervals of that pair, or null.
  std::vector<const std::vector<std::pair<double, double>>*> certified_spans(
      cm.links.size() * n_obstacles, nullptr);
  if (pairs && certified && certified->certified.size() == pairs->size())
    for (std::size_t p = 0; p < pairs->size(); ++p) {
      const PairSpec& spec = (*pairs)[p];
      if (spec.kind == CheckKind::Obstacle && spec.margin >= options.obstacle_margin_m)
        certified_spans[static_cast<std::size_t>(spec.body_a) * n_obstacles +
                        static_cast<std::size_t>(spec.body_b)] = &certified->certified[p];
    }
  return
      [&cm, spans_of = std::move(certified_spans), n_obstacles, margin = options.obstacle_margin_m](
          double t, int link, const std::vector<Eigen::Isometry3d>& X_WL) {
        const int body = cm.body_of_link.at(static_cast<std::size_t>(link));
        if (body < 0) return false;
        const BodyGeometry& A = cm.links[static_cast<std::size_t>(body)];
        const Eigen::Isometry3d& X_WA = X_WL.at(static_cast<std::size_t>(link));
        const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
        for (std::size_t o = 0; o < n_obstacles; ++o) {
          const BodyGeometry& O = cm.obstacles[o];
          if (const auto* spans = spans_of[static_cast<std::size_t>(body) * n_obstacles + o]) {
            const auto after = std::upper_bound(
                spans->begin(), spans->end(), t,
                [](double x, const std::pair<double, double>& span) { return x < span.first; });
            if (after != spans->begin() && t <= std::prev(after)->second) continue;  // certified
          }
          // The bounding spheres and the hulls bound the mesh distance from below: beyond the
          // margin (by more than FCL's rounding) they prove the mesh distance is too.
          const double ds =
              (X_WA * A.sphere_center - O.sphere_center).norm() - A.sphere_radius - O.sphere_radius;
          if (ds > margin + kMeshGuard) continue;
          try {
            if (hullDistanceLowerBound(A, X_WA, O, I) > margin + kMeshGuard) continue;
            if (meshDistanceFcl(A, X_WA, O, I).distance < margin) return true;
          } catch (const std::exception&) {
            return true;  // no distance: not shown to be clear of the obstacle
          }
        }
        return false;
      };
}

RangeExtrema::RangeExtrema(const PiecewisePolynomial& f)
    : RangeExtrema(f, PieceCriticalPoints(f)) {}

RangeExtrema::RangeExtrema(const PiecewisePolynomial& f, PieceCriticalPoints critical)
    : f_(&f), critical_(std::move(critical)) {
  if (critical_.numPieces() != f.numPieces())
    throw std::invalid_argument("RangeExtrema(): critical points of " +
                                std::to_string(critical_.numPieces()) + " pieces for " +
                                std::to_string(f.numPieces()));
  // Over a whole piece: the values at its ends and at its critical points, the candidates of
  // Polynomial::extrema() on it.
  const std::vector<double>& knots = f.knots();
  whole_.reserve(f.numPieces());
  for (std::size_t i = 0; i < f.numPieces(); ++i) {
    const Polynomial& p = f.pieces()[i];
    double mn = p.value(0.0), mx = mn;
    const double end = p.value(knots[i + 1] - knots[i]);
    mn = std::min(mn, end);
    mx = std::max(mx, end);
    for (const double* c = critical_.begin(i); c != critical_.end(i); ++c) {
      const double v = p.value(*c);
      mn = std::min(mn, v);
      mx = std::max(mx, v);
    }
    whole_.emplace_back(mn, mx);
  }
}

std::pair<double, double> RangeExtrema::operator()(double ta, double tb) const {
  const std::vector<double>& knots = f_->knots();
  const double lo = std::clamp(ta, knots.front(), knots.back());
  const double hi = std::clamp(tb, knots.front(), knots.back());
  double mn = kInf, mx = -kInf;
  const std::size_t i0 = static_cast<std::size_t>(
      std::lower_bound(knots.begin() + 1, knots.end(), lo) - (knots.begin() + 1));
  for (std::size_t i = i0; i < whole_.size() && knots[i] <= hi; ++i) {
    const double a = std::max(lo, knots[i]), b = std::min(hi, knots[i + 1]);
    if (a > b) continue;
    if (a == knots[i] && b == knots[i + 1]) {
      mn = std::min(mn, whole_[i].first);
      mx = std::max(mx, whole_[i].second);
      continue;
    }
    const Polynomial& p = f_->pieces()[i];
    const double la = a - knots[i], lb = b - knots[i];
    for (const double v : {p.value(la), p.value(lb)}) {
      mn = std::min(mn, v);
      mx = std::max(mx, v);
    }
    for (const double* c = critical_.begin(i); c != critical_.end(i); ++c) {
      if (!(*c > la && *c < lb)) continue;
      const double v = p.value(*c);
      mn = std::min(mn, v);
      mx = std::max(mx, v);
    }
  }
  return {mn, mx};
}

std::vector<PairSpec> collisionPairs(const Plan& plan, const RobotModel& model,
                                     const RobotProfile& profile, const CollisionModel& cm,
                                     const VerifyOptions& options) {
  const double t0 = plan.startTime(), t1 = plan.endTime();
  const std::vector<std::pair<double, double>> all{{t0, t1}};
  std::vector<PairSpec> pairs;
  // Stance intervals per foot link.
  const int right_foot = model.linkIndex(profile.right_leg.foot_link);
  const int left_foot = model.linkIndex(profile.left_leg.foot_link);
  std::vector<std::pair<double, double>> right_stance, left_stance;
  for (const SupportInterval& s : plan.support()) {
    if (s.support != Support::Left) right_stance.emplace_back(s.t_begin, s.t_end);
    if (s.support != Support::Right) left_stance.emplace_back(s.t_begin, s.t_end);
  }
  for (std::size_t i = 0; i < cm.links.size(); ++i) {
    const int link = cm.links[i].link;
    if (options.check_obstacles)
      for (std::size_t o = 0; o < cm.obstacles.size(); ++o)
        pairs.push_back({CheckKind::Obstacle, static_cast<int>(i), static_cast<int>(o),
                         options.obstacle_margin_m, all});
    if (options.check_floor) {
      auto spans = all;
      if (link == right_foot) spans = complementOf(right_stance, t0, t1);
      if (link == left_foot) spans = complementOf(left_stance, t0, t1);
      if (!spans.empty())
        pairs.push_back(
            {CheckKind::Floor, static_cast<int>(i), -1, -options.floor_tolerance_m, spans});
    }
    if (options.check_self)
      for (std::size_t k = i + 1; k < cm.links.size(); ++k)
        if (!isExcludedPair(profile, cm.links[i].name, cm.links[k].name))
          pairs.push_back({CheckKind::SelfCollision, static_cast<int>(i), static_cast<int>(k),
                           options.self_margin_m, all});
  }
  return pairs;
}

namespace {

struct Accumulator {
  PairResult result;
  double certified_time = 0;
  std::vector<Violation> violations;
};

struct Node {
  double ta, tb;
  int depth;
  std::vector<int> pending;
};

/** One violation per contiguous violating stretch of a pair (instants closer than two sample
 *  periods): the stretch's first time, with the witnesses of its worst instant. */
std::vector<Violation> mergeStretches(std::vector<Violation> instants, double gap) {
  std::sort(instants.begin(), instants.end(),
            [](const Violation& a, const Violation& b) { return a.t < b.t; });
  std::vector<Violation> out;
  double last_t = -kInf;
  for (Violation& v : instants) {
    const double t = v.t;
    if (!out.empty() && t - last_t <= gap) {
      Violation& cur = out.back();
      if (v.signed_distance < cur.signed_distance) {
        const double first = cur.t;
        cur = std::move(v);
        cur.t = first;
        cur.detail += "; worst at t = " + fmt(t) + " s";
      }
    } else {
      out.push_back(std::move(v));
    }
    last_t = t;
  }
  return out;
}

class Certifier {
 public:
  Certifier(const Plan& plan, const RobotModel& model, const CollisionModel& cm,
            const PlanModelMap& map, const std::vector<PairSpec>& pairs, const VerifyOptions& opt,
            bool time_stages, bool skip_futile,
            const std::vector<PieceCriticalPoints>* joint_critical)
      : plan_(plan),
        model_(model),
        cm_(cm),
        map_(map),
        pairs_(pairs),
        opt_(opt),
        time_stages_(time_stages),
        skip_futile_(skip_futile),
        witness_(pairs.size(), {0, 0}),
        mesh_seed_(pairs.size(), {-1, -1}),
        certified_(pairs.size()),
        relative_(pairs.size()),
        hull_direction_(pairs.size(), Eigen::Vector3d::Zero()),
        hull_start_(pairs.size(), {-1, -1}),
        facing_start_(pairs.size(), {-1, -1}),
        hull_gap_(pairs.size(), kInf),
        closest_hull_(pairs.size(), {0.0, kInf}),
        pose_(plan, model, map) {
    if (joint_critical && joint_critical->size() != plan.jointNames().size())
      throw std::invalid_argument("certifyCollisions(): critical points of " +
                                  std::to_string(joint_critical->size()) + " joints for " +
                                  std::to_string(plan.jointNames().size()) + " plan joints");
    for (std::size_t i = 0; i < plan.jointNames().size(); ++i)
      joint_range_.push_back(joint_critical ? RangeExtrema(plan.joint(i), (*joint_critical)[i])
                                            : RangeExtrema(plan.joint(i)));
    for (int c = 0; c < 3; ++c) base_range_.emplace_back(plan.basePosition(c));
    moving_joints_.resize(cm.links.size());
    for (std::size_t b = 0; b < cm.links.size(); ++b)
      for (std::size_t j = 0; j < model.joints().size(); ++j) {
        if (model.joints()[j].type == JointType::Fixed) continue;  // its excursion is 0
        const double lever = model.joints()[j].type == JointType::Prismatic
                                 ? 1.0
                                 : cm.lever[static_cast<std::size_t>(cm.links[b].link)][j];
        if (lever != 0) moving_joints_[b].emplace_back(j, lever);
      }
    acc_.resize(pairs.size());
    for (std::size_t p = 0; p < pairs.size(); ++p)
      if (pairs[p].kind == CheckKind::SelfCollision)
        relative_[p] = relativeJoints(cm.links[static_cast<std::size_t>(pairs[p].body_a)].link,
                                      cm.links[static_cast<std::size_t>(pairs[p].body_b)].link);
    for (std::size_t p = 0; p < pairs.size(); ++p) {
      PairResult& r = acc_[p].result;
      const PairSpec& s = pairs[p];
      r.kind = s.kind;
      r.a = cm.links[static_cast<std::size_t>(s.body_a)].name;
      r.b = s.kind == CheckKind::Floor      ? "floor"
            : s.kind == CheckKind::Obstacle ? cm.obstacles[static_cast<std::size_t>(s.body_b)].name
                                            : cm.links[static_cast<std::size_t>(s.body_b)].name;
      r.margin = s.margin;
      r.min_distance = kInf;
      r.certified_lower_bound = kInf;
      for (const auto& [a, b] : s.spans) r.checked_duration += b - a;
    }
  }

  CertificationResult run() {
    const auto start = std::chrono::steady_clock::now();
    std::vector<Node> stack;
    Node root{plan_.startTime(), plan_.endTime(), 0, {}};
    for (std::size_t p = 0; p < pairs_.size(); ++p) root.pending.push_back(static_cast<int>(p));
    stack.push_back(std::move(root));
    while (!stack.empty()) {
      Node node = std::move(stack.back());
      stack.pop_back();
      process(node, stack);
    }
    measureClosestHullInstants();
    CertificationResult out;
    out.nodes = nodes_;
    stats_.nodes = nodes_;
    stats_.exact_queries = exact_.queries;
    stats_.total_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    out.stats = stats_;
    out.exact = exact_;
    out.clearance = std::move(clearance_);
    std::sort(out.clearance.begin(), out.clearance.end(),
              [](const ClearanceSample& a, const ClearanceSample& b) { return a.t < b.t; });
    for (Accumulator& a : acc_) {
      PairResult& r = a.result;
      r.certified_fraction =
          r.checked_duration > 0 ? std::min(1.0, a.certified_time / r.checked_duration) : 1.0;
      if (r.violated || r.undecided)
        r.certified_fraction =
            std::min(r.certified_fraction, a.certified_time / std::max(r.checked_duration, 1e-300));
      if (!std::isfinite(r.min_distance)) r.min_distance = r.certified_lower_bound;
      for (Violation& v : mergeStretches(std::move(a.violations), 2 * opt_.sample_period_s))
        out.violations.push_back(std::move(v));
      out.pairs.push_back(r);
    }
    out.undecided = std::move(undecided_);
    // Depth first and earliest first, a pair's certified nodes come in time order and were
    // merged as they came; sort and merge again so that this never depends on the order.
    for (auto& list : certified_) {
      std::sort(list.begin(), list.end());
      std::vector<std::pair<double, double>> merged;
      for (const auto& span : list)
        if (!merged.empty() && span.first <= merged.back().second)
          merged.back().second = std::max(merged.back().second, span.second);
        else
          merged.push_back(span);
      list = std::move(merged);
    }
    out.certified = std::move(certified_);
    return out;
  }

 private:
  /** The mesh queries skipped at wide nodes, and hull bounds that certified the rest, can leave
   *  a pair's closest approach unmeasured: its min_distance would then come from some far
   *  instant. For each pair whose smallest hull distance at a queried instant is below its
   *  smallest measured mesh distance and within kMeasureWithin of its margin, measure the mesh
   *  distance at that instant (recorded like any query; it decides nothing: certification is
   *  done), from the hulls when meshDistanceFromHulls() can, else by FCL. Farther pairs keep
   *  the minimum of their queried instants (or, with none, that hull distance): measuring
   *  them all took about as long as the rest of the mesh queries on the default plan, and at
   *  5 cm the two feet side by side (hull distance 4.2 cm beyond the margin) alone took FCL
   *  8 ms, a tenth of verify() (their inner faces lie parallel, so its traversal prunes little;
   *  a box-culled scan of the triangle pairs was no faster), and the chest against each upper
   *  arm 0.6 ms. */
  void measureClosestHullInstants() {
    constexpr double kMeasureWithin = 0.03;  // m
    for (std::size_t p = 0; p < pairs_.size(); ++p) {
      const auto [t, dh] = closest_hull_[p];
      PairResult& r = acc_[p].result;
      const PairSpec& spec = pairs_[p];
      if (!(dh < r.min_distance - 1e-4) || spec.kind == CheckKind::Floor) continue;
      if (dh - r.margin > kMeasureWithin) {
        // Not measured. A pair with no mesh distance at all gets its closest hull distance (a
        // lower bound of the mesh distance at t) instead of the looser certified bound.
        if (r.queries == 0) {
          r.min_distance = dh;
          r.t_min = t;
        }
        continue;
      }
      const std::vector<Eigen::Isometry3d>& X_WL = pose_.at(t);
      const BodyGeometry& A = cm_.links[static_cast<std::size_t>(spec.body_a)];
      const auto [B, X_B] = otherBody(spec, X_WL);
      try {
        const Eigen::Isometry3d& X_A = X_WL[static_cast<std::size_t>(A.link)];
        // From the hulls when their nearest points lie on the meshes (to 1 um; it decides
        // nothing), else by FCL.
        std::optional<BodyDistance> bd = meshDistanceFromHulls(A, X_A, *B, X_B);
        if (bd) {
          ++stats_.hull_measured;
        } else {
          bd = meshDistanceFcl(A, X_A, *B, X_B, mesh_seed_[p]);
          ++stats_.mesh_queries;
          mesh_seed_[p] = {bd->triangle_a, bd->triangle_b};
        }
        record(static_cast<int>(p), t, bd->distance, &*bd);
      } catch (...) {
        // No measurement: min_distance stays what the queries saw (nothing is decided here).
      }
    }
  }

  /** A pair's second body and its pose: the other link (posed by X_WL), the obstacle (in W), or
   *  none for the floor. */
  std::pair<const BodyGeometry*, Eigen::Isometry3d> otherBody(
      const PairSpec& spec, const std::vector<Eigen::Isometry3d>& X_WL) const {
    const auto b = static_cast<std::size_t>(spec.body_b);
    switch (spec.kind) {
      case CheckKind::SelfCollision:
        return {&cm_.links[b], X_WL[static_cast<std::size_t>(cm_.links[b].link)]};
      case CheckKind::Obstacle:
        return {&cm_.obstacles[b], Eigen::Isometry3d::Identity()};
      default:
        return {nullptr, Eigen::Isometry3d::Identity()};
    }
  }

  /** The joints whose motion changes the relative pose of links a and b: those on the paths
   *  from a and from b up to their lowest common ancestor link (whose own parent joint, and the
   *  floating base, move both alike), each with the lever arm to the link on its side (1 for a
   *  prismatic joint, whose travel moves every point by itself). */
  std::vector<std::pair<int, double>> relativeJoints(int a, int b) const {
    std::vector<char> above_b(model_.links().size(), 0);
    for (int l = b; l >= 0;) {
      above_b[static_cast<std::size_t>(l)] = 1;
      const int j = model_.links()[static_cast<std::size_t>(l)].parent_joint;
      l = j < 0 ? -1 : model_.joints()[static_cast<std::size_t>(j)].parent_link;
    }
    int common = a;
    while (common >= 0 && !above_b[static_cast<std::size_t>(common)]) {
      const int j = model_.links()[static_cast<std::size_t>(common)].parent_joint;
      common = j < 0 ? -1 : model_.joints()[static_cast<std::size_t>(j)].parent_link;
    }
    std::vector<std::pair<int, double>> out;
    for (int side : {a, b})
      for (int l = side; l >= 0 && l != common;) {
        const int j = model_.links()[static_cast<std::size_t>(l)].parent_joint;
        if (j < 0) break;
        const Joint& joint = model_.joints()[static_cast<std::size_t>(j)];
        const double lever =
            joint.type == JointType::Prismatic
                ? 1.0
                : cm_.lever[static_cast<std::size_t>(side)][static_cast<std::size_t>(j)];
        out.emplace_back(j, lever);
        l = joint.parent_link;
      }
    return out;
  }

  /** Upper bound on how far any point of each link moves from its position at tm over [ta, tb]. */
  void motionBounds(double ta, double tb, double tm, const PlanState& s) {
    const std::size_t nj = plan_.jointNames().size();
    excursion_.assign(model_.joints().size(), 0.0);
    for (std::size_t i = 0; i < nj; ++i) {
      const auto [lo, hi] = joint_range_[i](ta, tb);
      const double qm = s.q[static_cast<Eigen::Index>(i)];
      excursion_[static_cast<std::size_t>(model_.jointOfQ(map_.q_of_plan_joint[i]))] =
          std::max(std::abs(hi - qm), std::abs(lo - qm));
    }
    double base_sq = 0;
    for (int c = 0; c < 3; ++c) {
      const auto [lo, hi] = base_range_[static_cast<std::size_t>(c)](ta, tb);
      const double pm = s.X_WB.translation()[c];
      base_sq += std::pow(std::max(std::abs(hi - pm), std::abs(lo - pm)), 2);
    }
    const double base_shift = std::sqrt(base_sq);
    const double base_turn = plan_.maxBaseAngularSpeed(ta, tb) * std::max(tm - ta, tb - tm);
    mu_.assign(cm_.links.size(), 0.0);
    for (std::size_t b = 0; b < cm_.links.size(); ++b) {
      const std::size_t l = static_cast<std::size_t>(cm_.links[b].link);
      double m = base_shift + base_turn * cm_.lever_base[l];
      for (const auto& [j, lever] : moving_joints_[b]) m += excursion_[j] * lever;
      mu_[b] = m;
    }
  }

  void record(int p, double t, double d, const BodyDistance* bd) {
    PairResult& r = acc_[static_cast<std::size_t>(p)].result;
    ++r.queries;
    if (d < r.min_distance) {
      r.min_distance = d;
      r.t_min = t;
    }
    clearance_.push_back({t, d - r.margin, r.a, r.b});
    (void)bd;
  }

  /** A Violation of pair p at t with its kind and link names filled in. */
  Violation violationOf(int p, double t) const {
    const Accumulator& a = acc_[static_cast<std::size_t>(p)];
    Violation v;
    v.kind = pairs_[static_cast<std::size_t>(p)].kind;
    v.t = t;
    v.a = a.result.a;
    v.b = a.result.b;
    return v;
  }

  void addViolation(int p, double t, double d, const BodyDistance& bd, bool exact,
                    const std::string& detail) {
    Accumulator& a = acc_[static_cast<std::size_t>(p)];
    a.result.violated = true;
    Violation v = violationOf(p, t);
    v.signed_distance = d;
    v.amount = a.result.margin - d;
    v.p_WA = bd.p_WA;
    v.p_WB = bd.p_WB;
    const Eigen::Vector3d n = bd.p_WB - bd.p_WA;
    if (n.norm() > 0) v.normal = n.normalized();
    v.triangle_a = bd.triangle_a;
    v.triangle_b = bd.triangle_b;
    v.decided_exactly = exact;
    v.detail = detail;
    a.violations.push_back(std::move(v));
  }

  /** Pair p is undecided around t (the first 1000 such stretches are listed). `bd`: the
   *  query's witness points, when a distance was known. */
  void markUndecided(int p, double t, double d, const BodyDistance* bd, std::string detail) {
    acc_[static_cast<std::size_t>(p)].result.undecided = true;
    Violation u = violationOf(p, t);
    u.signed_distance = d;
    if (bd) {
      u.p_WA = bd->p_WA;
      u.p_WB = bd->p_WB;
    }
    u.detail = std::move(detail);
    if (undecided_.size() < 1000) undecided_.push_back(std::move(u));
  }

  /** A distance query of pair p failed on [ta, tb]: the pair is undecided there (never
   *  certified, not bisected further: the failure says nothing about the halves). No distance
   *  is known (the detail says why). */
  void queryFailed(int p, double ta, double tb, double tm, const std::string& what) {
    markUndecided(p, tm, 0.0, nullptr,
                  "distance query failed on [" + fmt(ta, 9) + ", " + fmt(tb, 9) + "] s: " + what);
  }

  void process(const Node& node, std::vector<Node>& stack) {
    ++nodes_;
    const double ta = node.ta, tb = node.tb, tm = 0.5 * (ta + tb);
    auto budgetSpent = [&](int p) {  // then what is left of pair p here stays undecided
      if (queries_ < opt_.max_queries) return false;
      markUndecided(p, tm, 0.0, nullptr,
                    "work budget of " + std::to_string(opt_.max_queries) +
                        " distance queries (max_queries) spent before [" + fmt(ta, 9) + ", " +
                        fmt(tb, 9) + "] s was certified");
      return true;
    };
    {
      ScopedTimer timer(stats_.fk_s, time_stages_);
      pose_.at(tm);
    }
    const std::vector<Eigen::Isometry3d>& X_WL = pose_.poses();
    {
      ScopedTimer timer(stats_.motion_s, time_stages_);
      motionBounds(ta, tb, tm, pose_.state());
    }
    std::vector<int> next;
    for (int p : node.pending) {
      const PairSpec& spec = pairs_[static_cast<std::size_t>(p)];
      Accumulator& acc = acc_[static_cast<std::size_t>(p)];
      const double span = overlap(ta, tb, spec.spans);
      if (span <= 0) continue;  // not checked here
      ++stats_.pair_visits;
      if (budgetSpent(p)) continue;
      const bool active = inSpans(tm, spec.spans);
      const BodyGeometry& A = cm_.links[static_cast<std::size_t>(spec.body_a)];
      const Eigen::Isometry3d& X_A = X_WL[static_cast<std::size_t>(A.link)];
      double mu = mu_[static_cast<std::size_t>(spec.body_a)];
      const auto [B, X_B] = otherBody(spec, X_WL);
      if (spec.kind == CheckKind::SelfCollision) {
        // The distance of two links changes only with their relative motion: bound it by the
        // joints between them (never more than the sum of their absolute bounds).
        double relative = 0;
        for (const auto& [j, lever] : relative_[static_cast<std::size_t>(p)])
          relative += excursion_[static_cast<std::size_t>(j)] * lever;
        mu = std::min(mu + mu_[static_cast<std::size_t>(spec.body_b)], relative);
      }
      const double need = spec.margin + mu;
      // Every bound must clear the need by the ambiguity band (at least the rounding allowance
      // of a mesh distance) to certify: a pair within the band of its margin is left to the
      // exact tie-break however tight the bound that found it (touching at 0 +- 1e-9 m is never
      // certified, whether a hull, a sphere or a mesh distance comes that close).
      const double guard = std::max(kMeshGuard, opt_.ambiguity_band_m);
      auto certify = [&](double lower_bound) {
        acc.certified_time += span;
        if (spec.kind == CheckKind::Obstacle) {
          auto& list = certified_[static_cast<std::size_t>(p)];
          if (!list.empty() && list.back().second >= ta)
            list.back().second = std::max(list.back().second, tb);
          else
            list.emplace_back(ta, tb);
        }
        acc.result.certified_lower_bound =
            std::min(acc.result.certified_lower_bound, lower_bound - mu);
      };
      BodyDistance bd;
      double d = 0;
      bool contained = false;
      if (!B) {  // floor
        int vi = -1;
        ++stats_.floor_queries;
        ++queries_;
        d = floorDistance(A, X_A, &vi);
        if (vi >= 0) {
          bd.p_WA = X_A * A.hull_vertices[static_cast<std::size_t>(vi)];
          bd.p_WB = Eigen::Vector3d(bd.p_WA.x(), bd.p_WA.y(), 0.0);
        }
        if (active) record(p, tm, d, &bd);
        if (d - guard > need) {
          ++stats_.floor_certified;
          certify(d);
          continue;
        }
      } else {
        // Cheap lower bounds first: bounding spheres, then convex hulls.
        const double ds = (X_A * A.sphere_center - X_B * B->sphere_center).norm() -
                          A.sphere_radius - B->sphere_radius;
        if (ds - guard > need) {
          ++stats_.sphere_certified;
          certify(ds);
          continue;
        }
        if (skip_futile_ && tb - ta > opt_.sample_period_s &&
            node.depth < opt_.max_bisection_depth) {
          // An upper bound of the mesh distance: two mesh vertices (of the pair's last closest
          // triangles). When it is within the requirement, neither the hull nor the mesh
          // distance can certify this node, which is wider than the sample period and so is
          // bisected whatever the instant tm shows: skip the queries (the decisions, so the
          // bisection and what it certifies, are unchanged; tm is just not a queried instant).
          // Before the pair's first mesh query, and whenever those two are too far apart, the
          // hull vertices (mesh vertices too) farthest toward each other give the bound.
          const auto& [va, vb] = witness_[static_cast<std::size_t>(p)];
          double upper = (X_A * A.mesh.vertices[static_cast<std::size_t>(va)] -
                          X_B * B->mesh.vertices[static_cast<std::size_t>(vb)])
                             .norm();
          if (upper > need)
            upper = std::min(
                upper,
                facingVertexDistance(A, X_A, *B, X_B, &facing_start_[static_cast<std::size_t>(p)]));
          if (upper <= need) {
            ++stats_.futile_skipped;
            next.push_back(p);
            continue;
          }
        }
        // Fail closed: an exception from FCL or libccd, or a distance that is not a number
        // (meshDistanceFcl throws then), leaves the pair undecided on this node.
        double dh = 0;
        auto noteHull = [&](double lower) {  // a hull lower bound at tm, for the closest instant
          auto& closest = closest_hull_[static_cast<std::size_t>(p)];
          if (active && lower >= 0 && lower < closest.second) closest = {tm, lower};
        };
        try {
          Eigen::Vector3d& u = hull_direction_[static_cast<std::size_t>(p)];
          if (u.squaredNorm() > 0) {
            // The gap along the direction of the pair's last GJK query is a lower bound too
            // (any direction gives one), and the poses of the next nodes are close to that
            // query's: most nodes are certified by it without GJK.
            double gap = 0;
            {
              ScopedTimer timer(stats_.hull_s, time_stages_);
              ++stats_.hull_warm;
              ++queries_;
              gap = axisGap(A, X_A, *B, X_B, u);
            }
            if (gap - guard > need) {
              ++stats_.hull_warm_certified;
              noteHull(gap);
              certify(gap);
              continue;
            }
          }
          {
            ScopedTimer timer(stats_.hull_s, time_stages_);
            ++stats_.hull_queries;
            ++queries_;
            const HullGap h =
                hullGap(A, X_A, *B, X_B, u, &hull_start_[static_cast<std::size_t>(p)]);
            dh = h.lower;
            if (dh > 0) u = (h.p_WB - h.p_WA).normalized();
          }
          noteHull(dh);
          if (dh - guard > need) {
            ++stats_.hull_certified;
            certify(dh);
            continue;
          }
          double& gap = hull_gap_[static_cast<std::size_t>(p)];
          if (skip_futile_ && dh >= 0 && (std::isinf(gap) || dh + gap <= need) &&
              tb - ta > opt_.sample_period_s && node.depth < opt_.max_bisection_depth) {
            // The mesh distance has exceeded this pair's hull distance by at most `gap` so far:
            // a mesh query here would most likely not certify this node, which is then bisected
            // anyway. Before the pair's first mesh query (gap unknown) the same holds as a rule
            // of thumb: on the default plan 316 of its 351 mesh queries were such first
            // queries, at nodes up to the whole plan wide, and only 21 of the 351 certified.
            // Skipping changes no decision (only which instants are queried).
            ++stats_.futile_skipped;
            next.push_back(p);
            continue;
          }
          {
            ScopedTimer timer(stats_.mesh_s, time_stages_);
            ++stats_.mesh_queries;
            ++queries_;
            bd = meshDistanceFcl(A, X_A, *B, X_B, mesh_seed_[static_cast<std::size_t>(p)]);
          }
          if (dh >= 0) gap = std::isinf(gap) ? bd.distance - dh : std::max(gap, bd.distance - dh);
        } catch (const std::exception& e) {
          queryFailed(p, ta, tb, tm, e.what());
          continue;
        } catch (...) {
          queryFailed(p, ta, tb, tm, "unknown exception");
          continue;
        }
        if (bd.triangle_a >= 0 && bd.triangle_b >= 0) {
          witness_[static_cast<std::size_t>(p)] = {
              A.mesh.triangles[static_cast<std::size_t>(bd.triangle_a)][0],
              B->mesh.triangles[static_cast<std::size_t>(bd.triangle_b)][0]};
          mesh_seed_[static_cast<std::size_t>(p)] = {bd.triangle_a, bd.triangle_b};
        }
        d = bd.distance;
        if (dh == 0 && d > 0) {
          ScopedTimer timer(stats_.containment_s, time_stages_);
          ++stats_.containment_tests;
          // The hulls overlap but the surfaces do not meet: one body may be inside the other.
          contained = exactPointInMesh(X_A * A.mesh.vertices.front(), B->mesh, X_B) ||
                      exactPointInMesh(X_B * B->mesh.vertices.front(), A.mesh, X_A);
          if (contained) d = 0;
        }
        if (active) record(p, tm, d, &bd);
        if (!contained && d - guard > need) {
          ++stats_.mesh_certified;
          certify(d);
          continue;
        }
      }
      // Not certified on this node. Decide the instant tm itself.
      bool violated_here = false;
      bool ambiguous_here = false;  // within the band of the margin, exactly not below it
      if (active) {
        if (contained) {
          addViolation(p, tm, 0.0, bd, true, "body contained in the other (no surface contact)");
          violated_here = true;
        } else if (B && (std::abs(d - spec.margin) <= opt_.ambiguity_band_m || d <= 0)) {
          // Contacts and near-margin distances are re-decided exactly; a distance clearly below
          // the margin (by more than the band) is a violation on FCL's word alone.
          ExactDistanceDecision ex;
          {
            ScopedTimer timer(stats_.exact_s, time_stages_);
            ex = exactDistanceBelow(A.mesh, X_A, B->mesh, X_B, spec.margin,
                                    opt_.ambiguity_band_m + 1e-6, bd.triangle_a, bd.triangle_b);
          }
          ++exact_.queries;
          const bool fcl_below = d < spec.margin;
          if (ex.below_margin == fcl_below) {
            ++exact_.confirmed;
          } else {
            ++exact_.disagreements;
            if (exact_.disagreement_list.size() < 100)
              exact_.disagreement_list.push_back(
                  "t=" + fmt(tm) + " " + acc.result.a + "/" + acc.result.b + ": FCL " + fmt(d, 9) +
                  " m, CGAL " + (ex.intersecting ? "intersecting" : fmt(ex.distance, 9) + " m"));
          }
          if (ex.below_margin) {
            addViolation(
                p, tm, ex.intersecting ? 0.0 : ex.distance, bd, true,
                ex.intersecting ? "surfaces intersect (exact)" : "closer than the margin (exact)");
            violated_here = true;
          } else {
            ambiguous_here = true;
          }
        } else if (!B && d < spec.margin + guard && d >= spec.margin) {
          ambiguous_here = true;
        } else if (d <
                   spec.margin) {  // clearly below the margin (or the floor below its tolerance)
          addViolation(p, tm, d, bd, false,
                       B ? "closer than the margin" : "below the floor beyond its tolerance");
          violated_here = true;
        }
      }
      const double width = tb - ta;
      if (violated_here && width <= opt_.sample_period_s) continue;  // located to the sample period
      // Bisection cannot resolve a distance that stays within the band of the margin: give up on
      // such a stretch once it is as short as the sample period.
      const bool stuck = ambiguous_here && width <= opt_.sample_period_s;
      if (stuck || node.depth >= opt_.max_bisection_depth) {
        if (!violated_here) {
          markUndecided(p, tm, d, &bd,
                        (stuck ? std::string("distance within the ambiguity band of the margin")
                               : "bisection depth limit " +
                                     std::to_string(opt_.max_bisection_depth) + " reached") +
                            " on [" + fmt(ta, 9) + ", " + fmt(tb, 9) + "] s: distance " +
                            fmt(d, 9) + " m, motion bound " + fmt(mu, 9) + " m, margin " +
                            fmt(spec.margin) + " m");
        }
        continue;
      }
      next.push_back(p);
    }
    if (next.empty()) return;
    // Depth first, earliest time first: push the right half, then the left.
    stack.push_back({tm, tb, node.depth + 1, next});
    stack.push_back({ta, tm, node.depth + 1, std::move(next)});
  }

  const Plan& plan_;
  const RobotModel& model_;
  const CollisionModel& cm_;
  const PlanModelMap& map_;
  const std::vector<PairSpec>& pairs_;
  const VerifyOptions& opt_;
  const bool time_stages_;
  const bool skip_futile_;
  std::vector<std::pair<int, int>> witness_;  ///< per pair: a mesh vertex of A and of B
  /** Per pair: the closest triangles (of A, of B) of its last mesh measurement, where the next
   *  FCL query starts; -1 before. */
  std::vector<std::pair<int, int>> mesh_seed_;
  std::vector<std::vector<std::pair<double, double>>> certified_;  ///< obstacle pairs' intervals
  std::vector<std::vector<std::pair<int, double>>> relative_;      ///< self pairs: relativeJoints()
  /** Per pair: the unit direction between the hulls' nearest points at its last GJK query with
   *  separated hulls; zero before. */
  std::vector<Eigen::Vector3d> hull_direction_;
  /** Per pair: the hull vertices of A and B where its last GJK query's support climbs ended
   *  (-1 before), where the next one starts. */
  std::vector<std::array<int, 2>> hull_start_;
  /** Per pair: the vertices of A and B of its last facingVertexDistance(), where the next
   *  one's climbs start (-1 before). */
  std::vector<std::array<int, 2>> facing_start_;
  /** Per pair: the largest (mesh − hull distance) seen so far, m; infinite before the first. */
  std::vector<double> hull_gap_;
  /** Per pair: the queried instant of its smallest hull distance, and that distance (m). */
  std::vector<std::pair<double, double>> closest_hull_;
  std::vector<RangeExtrema> joint_range_, base_range_;  ///< per plan joint; base x, y, z
  std::vector<Accumulator> acc_;
  PoseEvaluator pose_;  ///< the plan's state and link poses at the last instant evaluated
  std::vector<double> excursion_, mu_;
  /** Per link body: the joints that can move it and their lever arms (every prismatic joint
   *  with lever 1, the revolute and continuous ones on its path with a non-zero lever), in
   *  joint order: the terms of its motion bound that can be non-zero, in the same order. */
  std::vector<std::vector<std::pair<std::size_t, double>>> moving_joints_;
  std::vector<ClearanceSample> clearance_;
  std::vector<Violation> undecided_;
  ExactCheckStats exact_;
  std::size_t nodes_ = 0;
  std::size_t queries_ = 0;  ///< floor, hull and mesh queries so far (the work budget)
  CertifyStats stats_;
};

}  // namespace

CertificationResult certifyCollisions(const Plan& plan, const RobotModel& model,
                                      const CollisionModel& cm, const PlanModelMap& map,
                                      const std::vector<PairSpec>& pairs,
                                      const VerifyOptions& options, bool time_stages,
                                      bool skip_futile_queries,
                                      const std::vector<PieceCriticalPoints>* joint_critical) {
  const std::size_t threads =
      std::min<std::size_t>(static_cast<std::size_t>(std::max(options.threads, 1)), pairs.size());
  if (threads <= 1) {
    Certifier c(plan, model, cm, map, pairs, options, time_stages, skip_futile_queries,
                joint_critical);
    return c.run();
  }
  // Threads: the pairs are dealt round-robin to the workers, each certifies its share over the
  // whole plan (the same bisection per pair as one thread, FK not shared across workers), and
  // the results are put back in pair order. The model and collision model are only read.
  std::vector<std::vector<PairSpec>> share(threads);
  std::vector<std::vector<std::size_t>> index(threads);
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    share[p % threads].push_back(pairs[p]);
    index[p % threads].push_back(p);
  }
  std::vector<CertificationResult> part(threads);
  std::vector<std::exception_ptr> error(threads);
  std::vector<std::thread> workers;
  for (std::size_t k = 0; k < threads; ++k)
    workers.emplace_back([&, k] {
      try {
        Certifier c(plan, model, cm, map, share[k], options, time_stages, skip_futile_queries,
                    joint_critical);
        part[k] = c.run();
      } catch (...) {
        error[k] = std::current_exception();
      }
    });
  for (std::thread& w : workers) w.join();
  for (const std::exception_ptr& e : error)
    if (e) std::rethrow_exception(e);
  CertificationResult out;
  out.pairs.resize(pairs.size());
  out.certified.resize(pairs.size());
  for (std::size_t k = 0; k < threads; ++k) {
    CertificationResult& r = part[k];
    for (std::size_t i = 0; i < r.pairs.size(); ++i) {
      out.pairs[index[k][i]] = std::move(r.pairs[i]);
      out.certified[index[k][i]] = std::move(r.certified[i]);
    }
    auto append = [](auto& to, auto& from) {
      to.insert(to.end(), std::make_move_iterator(from.begin()),
                std::make_move_iterator(from.end()));
    };
    append(out.violations, r.violations);
    append(out.undecided, r.undecided);
    append(out.clearance, r.clearance);
    out.exact.queries += r.exact.queries;
    out.exact.confirmed += r.exact.confirmed;
    out.exact.disagreements += r.exact.disagreements;
    append(out.exact.disagreement_list, r.exact.disagreement_list);
    out.nodes += r.nodes;
    CertifyStats& s = out.stats;
    const CertifyStats& t = r.stats;
    s.nodes += t.nodes;
    s.pair_visits += t.pair_visits;
    s.floor_queries += t.floor_queries;
    s.floor_certified += t.floor_certified;
    s.sphere_certified += t.sphere_certified;
    s.hull_queries += t.hull_queries;
    s.hull_certified += t.hull_certified;
    s.mesh_queries += t.mesh_queries;
    s.mesh_certified += t.mesh_certified;
    s.containment_tests += t.containment_tests;
    s.exact_queries += t.exact_queries;
    s.futile_skipped += t.futile_skipped;
    s.hull_measured += t.hull_measured;
    s.hull_warm += t.hull_warm;
    s.hull_warm_certified += t.hull_warm_certified;
    s.fk_s += t.fk_s;
    s.motion_s += t.motion_s;
    s.hull_s += t.hull_s;
    s.mesh_s += t.mesh_s;
    s.containment_s += t.containment_s;
    s.exact_s += t.exact_s;
    s.total_s = std::max(s.total_s, t.total_s);
  }
  const auto byTime = [](const auto& a, const auto& b) { return a.t < b.t; };
  std::stable_sort(out.violations.begin(), out.violations.end(), byTime);
  std::stable_sort(out.undecided.begin(), out.undecided.end(), byTime);
  std::stable_sort(out.clearance.begin(), out.clearance.end(), byTime);
  return out;
}

}  // namespace clearstep::detail
