#include "hull_gjk.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace clearstep::detail {

void hullAdjacency(const std::vector<std::array<int, 3>>& triangles, std::size_t vertex_count,
                   std::vector<int>& offsets, std::vector<int>& neighbours) {
  std::vector<std::vector<int>> adj(vertex_count);
  for (const auto& t : triangles)
    for (int e = 0; e < 3; ++e) {
      const int i = t[static_cast<std::size_t>(e)], j = t[static_cast<std::size_t>((e + 1) % 3)];
      if (i < 0 || j < 0 || static_cast<std::size_t>(i) >= vertex_count ||
          static_cast<std::size_t>(j) >= vertex_count || i == j)
        continue;
      adj[static_cast<std::size_t>(i)].push_back(j);
      adj[static_cast<std::size_t>(j)].push_back(i);
    }
  offsets.assign(1, 0);
  neighbours.clear();
  for (std::vector<int>& n : adj) {
    std::sort(n.begin(), n.end());
    n.erase(std::unique(n.begin(), n.end()), n.end());
    neighbours.insert(neighbours.end(), n.begin(), n.end());
    offsets.push_back(static_cast<int>(neighbours.size()));
  }
}

namespace {

/** Support queries on one posed hull: the vertex farthest along a world direction. After the
 *  first query (a scan), queries climb from the previous answer along the hull's edges: on a
 *  convex polytope a vertex with no better neighbour is a farthest vertex. */
class Support {
 public:
  Support(const GjkHull& h, const Eigen::Isometry3d& X, int start)
      : h_(h),
        X_(X),
        last_(start >= 0 && static_cast<std::size_t>(start) < h.vertices->size() ? start : -1) {}
  int last() const { return last_; }

  int operator()(const Eigen::Vector3d& d_W) {
    const std::vector<Eigen::Vector3d>& v = *h_.vertices;
    const Eigen::Vector3d d = X_.linear().transpose() * d_W;
    const bool climb =
        last_ >= 0 && h_.offsets && h_.neighbours && h_.offsets->size() == v.size() + 1;
    if (!climb) {
      int best = 0;
      double best_dot = -std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < v.size(); ++i) {
        const double x = d.dot(v[i]);
        if (x > best_dot) {
          best_dot = x;
          best = static_cast<int>(i);
        }
      }
      return last_ = best;
    }
    int cur = last_;
    double cur_dot = d.dot(v[static_cast<std::size_t>(cur)]);
    for (bool moved = true; moved;) {
      moved = false;
      const int end = (*h_.offsets)[static_cast<std::size_t>(cur) + 1];
      for (int k = (*h_.offsets)[static_cast<std::size_t>(cur)]; k < end; ++k) {
        const int n = (*h_.neighbours)[static_cast<std::size_t>(k)];
        const double x = d.dot(v[static_cast<std::size_t>(n)]);
        if (x > cur_dot) {
          cur_dot = x;
          cur = n;
          moved = true;
        }
      }
    }
    return last_ = cur;
  }

  Eigen::Vector3d posed(int i) const { return X_ * (*h_.vertices)[static_cast<std::size_t>(i)]; }

 private:
  const GjkHull& h_;
  const Eigen::Isometry3d& X_;
  int last_;
};

}  // namespace

int hullSupport(const GjkHull& h, const Eigen::Isometry3d& X, const Eigen::Vector3d& d_W,
                int start) {
  if (!h.vertices || h.vertices->empty()) return -1;
  return Support(h, X, start)(d_W);
}

namespace {

/** A simplex of the Minkowski difference a - b: its points w = p_a - p_b with their origins. */
struct Simplex {
  std::array<Eigen::Vector3d, 4> w, pa, pb;
  std::array<int, 4> ia{}, ib{};
  int n = 0;
};

/** The point of conv(s.w) nearest the origin, by trying every face (subset): a face whose
 *  affine projection of the origin has non-negative barycentric coordinates contributes that
 *  projection, a point of the hull; the nearest such point is the answer, since the answer lies
 *  in the relative interior of some face. Reduces s to that face and returns the point, with
 *  the nearest points on a and b in pa, pb. */
Eigen::Vector3d reduceToNearestFace(Simplex& s, Eigen::Vector3d& pa, Eigen::Vector3d& pb) {
  double best = std::numeric_limits<double>::infinity();
  int best_mask = 1 << (s.n - 1);
  std::array<double, 4> best_mu{1, 0, 0, 0};  // the newest point alone
  // The face nearest the origin contains the newest point: the previous simplex's nearest
  // point was its own (the loop only adds a point that improves on it).
  const int newest = 1 << (s.n - 1);
  for (int mask = newest; mask < (1 << s.n); ++mask) {
    if (!(mask & newest)) continue;
    std::array<int, 4> idx{};
    int k = 0;
    for (int i = 0; i < s.n; ++i)
      if (mask & (1 << i)) idx[static_cast<std::size_t>(k++)] = i;
    const Eigen::Vector3d& p0 = s.w[static_cast<std::size_t>(idx[0])];
    std::array<double, 4> mu{1, 0, 0, 0};
    if (k > 1) {
      // Minimise |p0 + E lambda| over lambda: (E^T E) lambda = -E^T p0.
      Eigen::Matrix3d G = Eigen::Matrix3d::Identity();
      Eigen::Vector3d r = Eigen::Vector3d::Zero();
      std::array<Eigen::Vector3d, 3> e;
      for (int j = 1; j < k; ++j)
        e[static_cast<std::size_t>(j - 1)] =
            s.w[static_cast<std::size_t>(idx[static_cast<std::size_t>(j)])] - p0;
      const int m = k - 1;
      for (int r0 = 0; r0 < m; ++r0) {
        r[r0] = -e[static_cast<std::size_t>(r0)].dot(p0);
        for (int c = 0; c < m; ++c)
          G(r0, c) = e[static_cast<std::size_t>(r0)].dot(e[static_cast<std::size_t>(c)]);
      }
      double scale = 1;
      for (int j = 0; j < m; ++j) scale *= G(j, j);
      const double det = G.determinant();
      if (!(scale > 0) || !(std::abs(det) > 1e-12 * scale)) continue;  // degenerate face
      const Eigen::Vector3d lambda = G.inverse() * r;
      double sum = 0;
      bool inside = true;
      for (int j = 0; j < m; ++j) {
        mu[static_cast<std::size_t>(j + 1)] = lambda[j];
        sum += lambda[j];
        inside = inside && lambda[j] >= 0;
      }
      mu[0] = 1 - sum;
      if (!inside || !(mu[0] >= 0)) continue;
    }
    Eigen::Vector3d v = Eigen::Vector3d::Zero();
    for (int j = 0; j < k; ++j)
      v += mu[static_cast<std::size_t>(j)] *
           s.w[static_cast<std::size_t>(idx[static_cast<std::size_t>(j)])];
    const double d2 = v.squaredNorm();
    if (d2 < best) {
      best = d2;
      best_mask = mask;
      best_mu = mu;
    }
  }
  Simplex r;
  pa.setZero();
  pb.setZero();
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  int j = 0;
  for (int i = 0; i < s.n; ++i) {
    if (!(best_mask & (1 << i))) continue;
    const auto si = static_cast<std::size_t>(i);
    const double m = best_mu[static_cast<std::size_t>(j)];
    pa += m * s.pa[si];
    pb += m * s.pb[si];
    v += m * s.w[si];
    const auto rj = static_cast<std::size_t>(r.n++);
    r.w[rj] = s.w[si];
    r.pa[rj] = s.pa[si];
    r.pb[rj] = s.pb[si];
    r.ia[rj] = s.ia[si];
    r.ib[rj] = s.ib[si];
    ++j;
  }
  s = r;
  return v;
}

}  // namespace

GjkResult gjkHullDistance(const GjkHull& a, const Eigen::Isometry3d& X_WA, const GjkHull& b,
                          const Eigen::Isometry3d& X_WB, const Eigen::Vector3d& toward,
                          double tolerance, std::array<int, 2>* start) {
  GjkResult out;
  if (!a.vertices || !b.vertices || a.vertices->empty() || b.vertices->empty() || !(tolerance > 0))
    return out;
  constexpr int kMaxIterations = 64;
  Support sa(a, X_WA, start ? (*start)[0] : -1), sb(b, X_WB, start ? (*start)[1] : -1);
  struct SaveStart {  // the last support vertices, where the pair's next query climbs from
    std::array<int, 2>* start;
    const Support &sa, &sb;
    ~SaveStart() {
      if (start) *start = {sa.last(), sb.last()};
    }
  } save{start, sa, sb};
  Simplex s;
  auto push = [&](int i, int j) {  // a's vertex i minus b's vertex j
    const auto k = static_cast<std::size_t>(s.n++);
    s.ia[k] = i;
    s.ib[k] = j;
    s.pa[k] = sa.posed(i);
    s.pb[k] = sb.posed(j);
    s.w[k] = s.pa[k] - s.pb[k];
  };
  Eigen::Vector3d d0 = toward;
  if (!(d0.squaredNorm() > 0) || !d0.allFinite())
    d0 = X_WB * (*b.vertices)[0] - X_WA * (*a.vertices)[0];
  if (!(d0.squaredNorm() > 0)) d0 = Eigen::Vector3d::UnitX();
  push(sa(d0), sb(-d0));
  Eigen::Vector3d v = s.w[0], pa = s.pa[0], pb = s.pb[0];
  auto separated = [&](double distance) {
    out.status = GjkResult::Status::Separated;
    out.distance = distance;
    out.p_WA = pa;
    out.p_WB = pb;
    return out;
  };
  for (int it = 1; it <= kMaxIterations; ++it) {
    out.iterations = it;
    const double vv = v.squaredNorm();
    if (!std::isfinite(vv)) return out;
    const double vn = std::sqrt(vv);
    if (vn <= 1e-12) {
      out.status = GjkResult::Status::Overlapping;
      return out;
    }
    // Support of a - b along -v: a's farthest along -v, b's farthest along v.
    const int i = sa(-v), j = sb(v);
    bool known = false;
    for (int k = 0; k < s.n; ++k)
      known = known ||
              (s.ia[static_cast<std::size_t>(k)] == i && s.ib[static_cast<std::size_t>(k)] == j);
    const Eigen::Vector3d w = sa.posed(i) - sb.posed(j);
    // |v| is an upper bound of the distance, v.w/|v| a lower one.
    if (known || vn - v.dot(w) / vn <= tolerance) return separated(vn);
    if (s.n == 4) return out;  // cannot happen after a reduction; fail rather than overflow
    push(i, j);
    Eigen::Vector3d na, nb;
    const Eigen::Vector3d nv = reduceToNearestFace(s, na, nb);
    if (s.n == 4) {  // the origin is inside the tetrahedron
      out.status = GjkResult::Status::Overlapping;
      return out;
    }
    if (!(nv.squaredNorm() < vv)) return separated(vn);  // no progress (rounding): v is final
    v = nv;
    pa = na;
    pb = nb;
  }
  return out;
}

}  // namespace clearstep::detail
