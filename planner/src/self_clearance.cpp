// The step-over planner's upper-body self-clearance check (StepOverOptions::self_clearance): a
// lower bound of the distance between two links from their collision mesh vertices.
//
// Every mesh lies in the convex hull of its vertices, so the distance between the two hulls is a
// lower bound of the mesh distance; and for any unit direction u, min_a u.a - max_b u.b (a over
// A's vertices, b over B's) is a lower bound of the hull distance (a separating-axis bound). The
// direction is improved by Gilbert's iteration on the Minkowski difference (Frank-Wolfe with an
// exact line search); whatever the iteration reaches, the bound stays a bound.
#include "step_over_planner_internal.h"

#include <clearstep/geometry/kinematics.h>
#include <clearstep/geometry/link_hulls.h>
#include <clearstep/geometry/mesh.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace clearstep::detail {

namespace {

/** The separating-axis gap min_a u.a - max_b u.b along the unit world direction u of the two
 *  bodies posed by X_A and X_B (a lower bound of the hulls' distance for any u), from their
 *  link-frame vertices: u is turned into each link frame instead of posing every vertex. */
double posedAxisGap(const std::vector<Eigen::Vector3d>& A_L, const Eigen::Isometry3d& X_A,
                    const std::vector<Eigen::Vector3d>& B_L, const Eigen::Isometry3d& X_B,
                    const Eigen::Vector3d& u) {
  const Eigen::Vector3d ua = X_A.linear().transpose() * u, ub = X_B.linear().transpose() * u;
  double amin = std::numeric_limits<double>::infinity(), bmax = -amin;
  for (const auto& a : A_L) amin = std::min(amin, ua.dot(a));
  for (const auto& b : B_L) bmax = std::max(bmax, ub.dot(b));
  return (amin + u.dot(X_A.translation())) - (bmax + u.dot(X_B.translation()));
}

/** Separating-axis lower bound between the posed vertex sets, refined until it reaches `enough`
 *  or the gap to the upper bound is below `tolerance`. `u_io` receives the last direction. Any
 *  direction gives a valid bound. */
double hullLowerBound(const std::vector<Eigen::Vector3d>& A, const std::vector<Eigen::Vector3d>& B,
                      double enough, double tolerance, Eigen::Vector3d& u_io) {
  // Gilbert's iteration from the centroids' difference (a point of the Minkowski difference's
  // hull, so |z| stays an upper bound of the distance).
  Eigen::Vector3d ca = Eigen::Vector3d::Zero(), cb = Eigen::Vector3d::Zero();
  for (const auto& a : A) ca += a;
  for (const auto& b : B) cb += b;
  Eigen::Vector3d z = ca / static_cast<double>(A.size()) - cb / static_cast<double>(B.size());
  struct Store {
    Eigen::Vector3d& out;
    const Eigen::Vector3d& z;
    ~Store() {
      if (z.norm() > 1e-12) out = z.normalized();
    }
  } store{u_io, z};
  double best = 0.0;
  for (int it = 0; it < 200; ++it) {
    const double nz = z.norm();
    if (!(nz > 1e-12)) return best;
    const Eigen::Vector3d u = z / nz;
    double amin = std::numeric_limits<double>::infinity(), bmax = -amin;
    const Eigen::Vector3d* as = nullptr;
    const Eigen::Vector3d* bs = nullptr;
    for (const auto& a : A) {
      const double d = u.dot(a);
      if (d < amin) amin = d, as = &a;
    }
    for (const auto& b : B) {
      const double d = u.dot(b);
      if (d > bmax) bmax = d, bs = &b;
    }
    best = std::max(best, amin - bmax);
    if (best >= enough || nz - best <= tolerance) return best;
    const Eigen::Vector3d s = *as - *bs;
    const Eigen::Vector3d e = z - s;
    const double e2 = e.squaredNorm();
    if (!(e2 > 0)) return best;
    z -= std::clamp(z.dot(e) / e2, 0.0, 1.0) * e;
  }
  return best;
}

}  // namespace

SelfClearance makeSelfClearance(const RobotModel& model, const RobotProfile& profile,
                                const std::vector<int>& moving_joints) {
  SelfClearance out;
  const std::size_t nl = model.links().size();
  std::vector<std::vector<bool>> moved_by(moving_joints.size(), std::vector<bool>(nl, false));
  std::vector<bool> moved(nl, false);
  for (std::size_t j = 0; j < moving_joints.size(); ++j)
    for (std::size_t l = 0; l < nl; ++l)
      if (model.isAncestor(model.joints()[static_cast<std::size_t>(moving_joints[j])].child_link,
                           static_cast<int>(l)))
        moved_by[j][l] = moved[l] = true;
  std::vector<int> body_of(nl, -1);
  const auto geometry = linkCollisionGeometry(model);  // qhull once per model and process
  for (std::size_t l = 0; l < nl; ++l) {
    const LinkCollisionGeometry& g = (*geometry)[l];
    if (g.mesh.vertices.empty()) continue;
    SelfClearance::Body b;
    b.link = static_cast<int>(l);
    // Only the hull's vertices matter to the bound (the same hull): often far fewer.
    b.p_L = g.hull.vertices.empty() ? g.mesh.vertices : g.hull.vertices;
    Eigen::AlignedBox3d box;
    for (const Eigen::Vector3d& p : b.p_L) box.extend(p);
    b.centre_L = box.center();
    for (const Eigen::Vector3d& p : b.p_L) b.radius = std::max(b.radius, (p - b.centre_L).norm());
    body_of[l] = static_cast<int>(out.bodies.size());
    out.bodies.push_back(std::move(b));
  }
  for (std::size_t a = 0; a < nl; ++a) {
    for (std::size_t b = a + 1; b < nl; ++b) {
      if (body_of[a] < 0 || body_of[b] < 0 || !(moved[a] || moved[b])) continue;
      // Links moved by exactly the same joints keep their relative pose: nothing to check.
      bool same = true;
      for (const auto& m : moved_by) same = same && m[a] == m[b];
      if (same) continue;
      if (isExcludedPair(profile, model.links()[a].name, model.links()[b].name)) continue;
      out.pairs.push_back({body_of[a], body_of[b]});
    }
  }
  return out;
}

namespace {

/** How far any vertex of one body moves relative to the other when their relative pose goes
 *  from X0 to X1 (the second body's pose in the first's frame), which bounds how much the
 *  distance between them can change (a rigid motion of both leaves it unchanged): the sphere
 *  centre's shift plus the rotation change's norm (Frobenius, >= the spectral norm) times the
 *  radius, for whichever body gives the smaller figure. */
double relativeMotion(const SelfClearance::Body& a, const SelfClearance::Body& b,
                      const Eigen::Isometry3d& X0, const Eigen::Isometry3d& X1) {
  const double turn = (X1.linear() - X0.linear()).norm();  // the same for the inverses
  const double b_moves = (X1 * b.centre_L - X0 * b.centre_L).norm() + turn * b.radius;
  const double a_moves =
      (X1.inverse() * a.centre_L - X0.inverse() * a.centre_L).norm() + turn * a.radius;
  return std::min(a_moves, b_moves);
}

}  // namespace

double selfClearance(const RobotModel& model, const SelfClearance& sc,
                     const std::vector<Eigen::Isometry3d>& X_WL, double enough, std::string* pair,
                     SelfClearanceMemo* memo) {
  const std::size_t nb = sc.bodies.size(), np = sc.pairs.size();
  constexpr double kNone = -std::numeric_limits<double>::infinity();
  // Without a memo, a fresh one: nothing carried over (no bound, no slack, no direction).
  SelfClearanceMemo fresh;
  SelfClearanceMemo& w = memo ? *memo : fresh;
  // Each body's sphere centre in W, posed once for all its pairs, and the path it has travelled.
  const bool afresh = w.warm.size() != np || w.centre.size() != nb || w.enough != enough;
  if (afresh) {
    w.warm.assign(np, Eigen::Vector3d::Zero());
    w.bound.assign(np, kNone);
    w.X_AB.assign(np, Eigen::Isometry3d::Identity());
    w.sphere_until.assign(np, kNone);
    w.centre.resize(nb);
    w.travel.assign(nb, 0.0);
    w.posed.resize(nb);
    w.enough = enough;
  }
  for (std::size_t i = 0; i < nb; ++i) {
    const Eigen::Vector3d c =
        X_WL[static_cast<std::size_t>(sc.bodies[i].link)] * sc.bodies[i].centre_L;
    if (!afresh) w.travel[i] += (c - w.centre[i]).norm();
    w.centre[i] = c;
  }
  // A body's vertices are posed only for a pair the cheaper bounds do not settle.
  w.is_posed.assign(nb, 0);
  auto posedVertices = [&](std::size_t i) -> const std::vector<Eigen::Vector3d>& {
    if (!w.is_posed[i]) {
      const auto& b = sc.bodies[i];
      const Eigen::Isometry3d& X = X_WL[static_cast<std::size_t>(b.link)];
      w.posed[i].resize(b.p_L.size());
      for (std::size_t k = 0; k < b.p_L.size(); ++k) w.posed[i][k] = transformPoint(X, b.p_L[k]);
      w.is_posed[i] = 1;
    }
    return w.posed[i];
  };
  double best = std::numeric_limits<double>::infinity();
  std::size_t best_k = np;
  const Eigen::Vector3d* const c = w.centre.data();
  const double* const travel = w.travel.data();
  double* const sphere_until = w.sphere_until.data();
  for (std::size_t k = 0; k < np; ++k) {
    const auto ia = static_cast<std::size_t>(sc.pairs[k].first),
               ib = static_cast<std::size_t>(sc.pairs[k].second);
    // The spheres were far enough apart by a slack, and their centres have since travelled
    // less than it between them: |c_a - c_b| - r_a - r_b still reaches `enough`.
    const double travelled = travel[ia] + travel[ib];
    if (travelled + 1e-12 < sphere_until[k]) continue;
    // The spheres' gap |c_a - c_b| - r_a - r_b reaches `enough` (a lower bound already large
    // enough) when |c_a - c_b| >= reach = enough + r_a + r_b: compared squared, without the
    // square root, the square of reach rounded up by 1e-12 relative (a few ulps would do).
    const SelfClearance::Body& A = sc.bodies[ia];
    const SelfClearance::Body& B = sc.bodies[ib];
    const double reach = enough + A.radius + B.radius;
    const double d2 = (c[ia] - c[ib]).squaredNorm();
    if (reach <= 0 || d2 >= reach * reach * (1 + 1e-12)) {
      sphere_until[k] = travelled + std::sqrt(d2) - reach;
      continue;
    }
    const Eigen::Isometry3d& X_A = X_WL[static_cast<std::size_t>(A.link)];
    const Eigen::Isometry3d& X_B = X_WL[static_cast<std::size_t>(B.link)];
    const Eigen::Isometry3d X_AB = X_A.inverse() * X_B;
    if (w.bound[k] - relativeMotion(A, B, w.X_AB[k], X_AB) - 1e-12 >= enough)
      continue;  // the earlier bound, less the relative motion since, is still large enough
    // The direction that settled this pair at the previous, nearby pose first: most pairs stay
    // settled by it, and then no vertex is posed.
    Eigen::Vector3d& z = w.warm[k];
    double d = kNone;
    if (z.squaredNorm() > 0) d = posedAxisGap(A.p_L, X_A, B.p_L, X_B, z);
    if (!(d >= enough)) d = hullLowerBound(posedVertices(ia), posedVertices(ib), enough, 1e-4, z);
    w.bound[k] = d;
    w.X_AB[k] = X_AB;
    if (d < best) {
      best = d;
      best_k = k;
    }
  }
  if (pair && best_k < sc.pairs.size()) {
    auto name = [&](int body) -> const std::string& {
      return model.links()[static_cast<std::size_t>(sc.bodies[static_cast<std::size_t>(body)].link)]
          .name;
    };
    *pair = name(sc.pairs[best_k].first) + " / " + name(sc.pairs[best_k].second);
  }
  return best;
}

}  // namespace clearstep::detail
