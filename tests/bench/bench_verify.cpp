// Speed of verify() on the default plan (the paper's 50 x 150 mm box, made by the planner at
// benchmark start, whole body, all checks, one thread), side by side with two references:
//   (a) BM_VerifyCertified       certified verify(), continuous time, all checks;
//   (b) BM_DiscreteBooleanCheck  a plain discrete check as a sampling validator (MoveIt,
//                                Tesseract) does it: at every 1 ms sample, FK, then a boolean
//                                FCL collision test of every checked pair on meshes padded by
//                                the margins (AABB cull first, first contact ends the sample);
//   (c) BM_NaiveDenseDistance    FCL mesh distance of every pair at every 1 ms sample.
// (c) is measured on every kNaiveStride-th sample and its time extrapolated to all samples
// (manual time = measured time x samples / measured samples); its label says so.
// BM_PlanStateAtSamples and BM_ForwardKinematicsAtSamples time the two primitives every sampled
// check evaluates at each 1 ms sample (Plan::state(), whole-body forwardKinematics()).
// BM_VerifyStages runs the stages of verify() one by one and reports their times and the
// certification's per-stage counts as counters (one iteration per repetition); shared_ms is
// balance, stance and sagittal in the one pass over the samples that verify() makes of them
// (balance_ms + stance_ms + sagittal_ms is what three passes of their own cost). The link
// geometry (BVHs, hulls) is cached per process after the first verify() of a model: every
// iteration of (a) after the first gets it from the cache; model_cold_ms is what building it
// costs without the cache (the first verify() of a model in a process pays it once).
// Run:
//   clearstep_bench_verify --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include "certify.h"
#include "collision_model.h"
#include "sampled_checks.h"

#include <clearstep/geometry/kinematics.h>
#include <clearstep/planner/step_over_planner.h>
#include <clearstep/verify/verify.h>

#include "step_over_hrp2.h"

#include <benchmark/benchmark.h>
#include <fcl/narrowphase/collision.h>

#include <chrono>
#include <memory>
#include <stdexcept>
#include <string>

namespace {

using namespace clearstep;

constexpr std::size_t kNaiveStride = 100;

struct Fixture {
  test::Hrp2Planning R{CLEARSTEP_MESHES_DIR};
  Plan plan;
  Scene scene;
  VerifyOptions options;
  detail::PlanModelMap map;
  detail::CollisionModel cm;
  std::vector<detail::PairSpec> pairs;
  std::vector<double> samples;

  static Plan makePlan(const test::Hrp2Planning& R) {
    PlanResult r = planStepOver(Obstacle{0.05, 0.15, 1.0}, R.model, R.profile, R.lookup);
    if (!r.plan) throw std::runtime_error("bench_verify: no 50 x 150 mm plan: " + r.reason);
    return std::move(*r.plan);
  }

  Fixture() : plan(makePlan(R)), scene(sceneFromPlan(plan)) {
    options.threads = 1;
    map = detail::mapPlanToModel(plan, R.model);
    cm = detail::buildCollisionModel(R.model, scene);
    pairs = detail::collisionPairs(plan, R.model, R.profile, cm, options);
    samples = detail::sampleTimes(plan, options.sample_period_s);
  }
};

const Fixture& fixture() {
  static const auto* f = new Fixture();
  return *f;
}

fcl::Transform3d toFcl(const Eigen::Isometry3d& X) {
  fcl::Transform3d T = fcl::Transform3d::Identity();
  T.linear() = X.linear();
  T.translation() = X.translation();
  return T;
}

// ---- (a) ------------------------------------------------------------------------------------

void BM_VerifyCertified(benchmark::State& state) {
  const Fixture& F = fixture();
  Verdict verdict = Verdict::Unknown;
  std::size_t exact = 0;
  for (auto _ : state) {
    VerificationReport r = verify(F.plan, F.R.model, F.R.profile, F.scene, F.options);
    verdict = r.verdict;
    exact = r.exact.queries;
    benchmark::DoNotOptimize(r);
  }
  state.counters["pairs"] = static_cast<double>(F.pairs.size());
  state.counters["samples"] = static_cast<double>(F.samples.size());
  state.counters["exact_queries"] = static_cast<double>(exact);
  state.SetLabel(std::string("verdict ") + toString(verdict));
}
BENCHMARK(BM_VerifyCertified)->Unit(benchmark::kMillisecond)->MinTime(1.0);

// ---- (b) ------------------------------------------------------------------------------------

/** A mesh moved outward along its area-weighted vertex normals (MoveIt-style link padding). */
TriangleMesh padded(const TriangleMesh& m, double padding) {
  std::vector<Eigen::Vector3d> n(m.vertices.size(), Eigen::Vector3d::Zero());
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d& a = m.vertices[static_cast<std::size_t>(t[0])];
    const Eigen::Vector3d& b = m.vertices[static_cast<std::size_t>(t[1])];
    const Eigen::Vector3d& c = m.vertices[static_cast<std::size_t>(t[2])];
    const Eigen::Vector3d f = (b - a).cross(c - a);
    for (int k : t) n[static_cast<std::size_t>(k)] += f;
  }
  TriangleMesh out = m;
  for (std::size_t i = 0; i < out.vertices.size(); ++i)
    if (n[i].norm() > 0) out.vertices[i] += padding * n[i].normalized();
  return out;
}

std::shared_ptr<detail::BvhModel> bvhOf(const TriangleMesh& mesh) { return detail::makeBvh(mesh); }

/** Padded geometry of the discrete check: links padded by half the self margin, obstacles
 *  grown by the obstacle margin less that half, so that a pair collides when closer than its
 *  margin (up to the vertex-normal padding's approximation). */
struct DiscreteModel {
  std::vector<std::shared_ptr<detail::BvhModel>> links, obstacles;
  std::vector<Eigen::AlignedBox3d> link_boxes;  ///< local AABBs of the padded links
  std::vector<Eigen::AlignedBox3d> obstacle_boxes;

  explicit DiscreteModel(const Fixture& F) {
    const double pad = 0.5 * F.options.self_margin_m;
    for (const detail::BodyGeometry& b : F.cm.links) {
      const TriangleMesh m = padded(b.mesh, pad);
      links.push_back(bvhOf(m));
      link_boxes.push_back(boundingBox(m));
    }
    for (const SceneBox& box : F.scene.obstacles) {
      const double grow = F.options.obstacle_margin_m - pad;
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.translation() = box.p_WC;
      const TriangleMesh m =
          transformed(makeBox(box.size + Eigen::Vector3d::Constant(2 * grow)), X);
      obstacles.push_back(bvhOf(m));
      obstacle_boxes.push_back(boundingBox(m));
    }
  }
};

Eigen::AlignedBox3d worldBox(const Eigen::AlignedBox3d& local, const Eigen::Isometry3d& X) {
  const Eigen::Vector3d c = X * local.center();
  const Eigen::Vector3d h = X.linear().cwiseAbs() * (0.5 * local.sizes());
  return {c - h, c + h};
}

bool inSpans(double t, const std::vector<std::pair<double, double>>& spans) {
  for (const auto& [a, b] : spans)
    if (t >= a && t <= b) return true;
  return false;
}

void BM_DiscreteBooleanCheck(benchmark::State& state) {
  const Fixture& F = fixture();
  const DiscreteModel D(F);
  const RobotModel& model = F.R.model;
  std::vector<Eigen::Isometry3d> X_WL;
  std::vector<Eigen::AlignedBox3d> boxes(F.cm.links.size());
  std::size_t colliding = 0, narrow = 0;
  for (auto _ : state) {
    colliding = 0;
    narrow = 0;
    for (double t : F.samples) {
      const PlanState s = F.plan.state(t);
      forwardKinematics(model, s.X_WB, detail::modelConfiguration(F.map, s, model.nq()), X_WL);
      for (std::size_t b = 0; b < F.cm.links.size(); ++b)
        boxes[b] = worldBox(D.link_boxes[b], X_WL[static_cast<std::size_t>(F.cm.links[b].link)]);
      bool hit = false;
      for (const detail::PairSpec& p : F.pairs) {
        if (!inSpans(t, p.spans)) continue;
        const detail::BodyGeometry& A = F.cm.links[static_cast<std::size_t>(p.body_a)];
        const Eigen::Isometry3d& X_A = X_WL[static_cast<std::size_t>(A.link)];
        if (p.kind == CheckKind::Floor) {
          hit = detail::floorDistance(A, X_A) < p.margin;
        } else {
          const std::size_t a = static_cast<std::size_t>(p.body_a);
          const std::size_t bi = static_cast<std::size_t>(p.body_b);
          const bool self = p.kind == CheckKind::SelfCollision;
          const Eigen::AlignedBox3d& box_b = self ? boxes[bi] : D.obstacle_boxes[bi];
          if (!boxes[a].intersects(box_b)) continue;
          ++narrow;
          const Eigen::Isometry3d X_B = self ? X_WL[static_cast<std::size_t>(F.cm.links[bi].link)]
                                             : Eigen::Isometry3d::Identity();
          fcl::CollisionRequestd req;  // boolean: one contact ends the test
          fcl::CollisionResultd res;
          fcl::collide(D.links[a].get(), toFcl(X_A),
                       self ? D.links[bi].get() : D.obstacles[bi].get(), toFcl(X_B), req, res);
          hit = res.isCollision();
        }
        if (hit) break;  // the state is invalid: a validator stops here
      }
      colliding += hit ? 1 : 0;
    }
    benchmark::DoNotOptimize(colliding);
  }
  state.counters["samples"] = static_cast<double>(F.samples.size());
  state.counters["colliding_samples"] = static_cast<double>(colliding);
  state.counters["narrowphase_calls"] = static_cast<double>(narrow);
  state.counters["us_per_sample"] = benchmark::Counter(
      static_cast<double>(F.samples.size()),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_DiscreteBooleanCheck)->Unit(benchmark::kMillisecond)->MinTime(1.0);

// ---- (c) ------------------------------------------------------------------------------------

void BM_NaiveDenseDistance(benchmark::State& state) {
  const Fixture& F = fixture();
  const RobotModel& model = F.R.model;
  std::vector<Eigen::Isometry3d> X_WL;
  std::size_t measured = 0;
  double min_clearance = 0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    measured = 0;
    min_clearance = 1e300;
    for (std::size_t k = 0; k < F.samples.size(); k += kNaiveStride) {
      const double t = F.samples[k];
      ++measured;
      const PlanState s = F.plan.state(t);
      forwardKinematics(model, s.X_WB, detail::modelConfiguration(F.map, s, model.nq()), X_WL);
      for (const detail::PairSpec& p : F.pairs) {
        if (!inSpans(t, p.spans)) continue;
        const detail::BodyGeometry& A = F.cm.links[static_cast<std::size_t>(p.body_a)];
        const Eigen::Isometry3d& X_A = X_WL[static_cast<std::size_t>(A.link)];
        double d = 0;
        if (p.kind == CheckKind::Floor) {
          d = detail::floorDistance(A, X_A);
        } else if (p.kind == CheckKind::SelfCollision) {
          const detail::BodyGeometry& B = F.cm.links[static_cast<std::size_t>(p.body_b)];
          d = detail::meshDistanceFcl(A, X_A, B, X_WL[static_cast<std::size_t>(B.link)]).distance;
        } else {
          d = detail::meshDistanceFcl(A, X_A, F.cm.obstacles[static_cast<std::size_t>(p.body_b)],
                                      Eigen::Isometry3d::Identity())
                  .distance;
        }
        min_clearance = std::min(min_clearance, d - p.margin);
      }
    }
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    state.SetIterationTime(elapsed * static_cast<double>(F.samples.size()) /
                           static_cast<double>(measured));
    benchmark::DoNotOptimize(min_clearance);
  }
  state.counters["measured_samples"] = static_cast<double>(measured);
  state.counters["samples"] = static_cast<double>(F.samples.size());
  state.counters["min_clearance_mm"] = 1e3 * min_clearance;
  state.SetLabel("time extrapolated to all samples from every " + std::to_string(kNaiveStride) +
                 "th");
}
BENCHMARK(BM_NaiveDenseDistance)->Unit(benchmark::kMillisecond)->UseManualTime()->Iterations(1);

// ---- primitives of the sampled checks ----------------------------------------------------------

// Plan::state() at every 1 ms sample (what each sampled check evaluates per sample).
void BM_PlanStateAtSamples(benchmark::State& state) {
  const Fixture& F = fixture();
  for (auto _ : state)
    for (double t : F.samples) {
      PlanState s = F.plan.state(t);
      benchmark::DoNotOptimize(s);
    }
  state.counters["ns_per_sample"] = benchmark::Counter(
      static_cast<double>(F.samples.size()),
      benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_PlanStateAtSamples)->Unit(benchmark::kMillisecond);

// forwardKinematics() of the whole body at every 1 ms sample's configuration.
void BM_ForwardKinematicsAtSamples(benchmark::State& state) {
  const Fixture& F = fixture();
  const RobotModel& model = F.R.model;
  std::vector<Eigen::Isometry3d> base;
  std::vector<Eigen::VectorXd> q;
  for (double t : F.samples) {
    const PlanState s = F.plan.state(t);
    base.push_back(s.X_WB);
    q.push_back(detail::modelConfiguration(F.map, s, model.nq()));
  }
  std::vector<Eigen::Isometry3d> X_WL;
  for (auto _ : state)
    for (std::size_t k = 0; k < q.size(); ++k) {
      forwardKinematics(model, base[k], q[k], X_WL);
      benchmark::DoNotOptimize(X_WL.data());
    }
  state.counters["links"] = static_cast<double>(model.links().size());
}
BENCHMARK(BM_ForwardKinematicsAtSamples)->Unit(benchmark::kMillisecond);

// ---- stage breakdown of (a) -------------------------------------------------------------------

template <class F>
double seconds(F&& f) {
  const auto start = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void BM_VerifyStages(benchmark::State& state) {
  const Fixture& F = fixture();
  const RobotModel& model = F.R.model;
  const RobotProfile& profile = F.R.profile;
  for (auto _ : state) {
    VerificationReport report;
    detail::CertificationResult cert;
    const double t_model_cold = seconds([&] {
      const detail::CollisionModel cm = detail::buildCollisionModelUncached(model, F.scene);
      benchmark::DoNotOptimize(cm);
    });
    const double t_model = seconds([&] {  // the link bodies come from the process's cache
      const detail::CollisionModel cm = detail::buildCollisionModel(model, F.scene);
      benchmark::DoNotOptimize(cm);
    });
    const double t_cert = seconds([&] {
      cert = detail::certifyCollisions(F.plan, model, F.cm, F.map, F.pairs, F.options, true);
    });
    const double t_limits =
        seconds([&] { detail::checkJointLimits(F.plan, model, F.map, F.options, report); });
    const double t_balance =
        seconds([&] { detail::checkBalance(F.plan, model, profile, F.map, F.options, report); });
    const double t_stance =
        seconds([&] { detail::checkStance(F.plan, model, profile, F.map, F.options, report); });
    const double t_kin =
        seconds([&] { detail::checkKinematics(F.plan, model, F.map, F.options, report); });
    const double t_sag = seconds([&] {
      const detail::ObstacleProximity prox =
          detail::obstacleProximity(F.cm, F.options, &F.pairs, &cert);
      detail::crossValidateSagittal(F.plan, model, profile, F.scene, F.map, F.options, prox,
                                    report);
    });
    // Balance, stance and sagittal as verify() runs them: one pass over the samples.
    const double t_shared = seconds([&] {
      VerificationReport r;
      const auto stance =
          detail::makeStanceCheck(F.plan, model, profile, F.map, F.options, F.samples);
      const auto sagittal =
          detail::makeSagittalCheck(model, profile, F.scene, F.options,
                                    detail::obstacleProximity(F.cm, F.options, &F.pairs, &cert));
      detail::checkBalance(F.plan, model, profile, F.map, F.options, r,
                           {stance.get(), sagittal.get()});
      stance->finish(r);
      sagittal->finish(r);
      benchmark::DoNotOptimize(r);
    });
    const detail::CertifyStats& s = cert.stats;
    auto ms = [](double v) { return 1e3 * v; };
    state.counters["model_ms"] = ms(t_model);
    state.counters["model_cold_ms"] = ms(t_model_cold);
    state.counters["certify_ms"] = ms(t_cert);
    state.counters["limits_ms"] = ms(t_limits);
    state.counters["balance_ms"] = ms(t_balance);
    state.counters["stance_ms"] = ms(t_stance);
    state.counters["kinematics_ms"] = ms(t_kin);
    state.counters["sagittal_ms"] = ms(t_sag);
    state.counters["shared_ms"] = ms(t_shared);
    state.counters["c_fk_ms"] = ms(s.fk_s);
    state.counters["c_motion_ms"] = ms(s.motion_s);
    state.counters["c_hull_ms"] = ms(s.hull_s);
    state.counters["c_mesh_ms"] = ms(s.mesh_s);
    state.counters["c_contain_ms"] = ms(s.containment_s);
    state.counters["c_exact_ms"] = ms(s.exact_s);
    state.counters["n_nodes"] = static_cast<double>(s.nodes);
    state.counters["n_visits"] = static_cast<double>(s.pair_visits);
    state.counters["n_sphere_ok"] = static_cast<double>(s.sphere_certified);
    state.counters["n_hull"] = static_cast<double>(s.hull_queries);
    state.counters["n_hull_ok"] = static_cast<double>(s.hull_certified);
    state.counters["n_warm"] = static_cast<double>(s.hull_warm);
    state.counters["n_warm_ok"] = static_cast<double>(s.hull_warm_certified);
    state.counters["n_mesh"] = static_cast<double>(s.mesh_queries);
    state.counters["n_mesh_ok"] = static_cast<double>(s.mesh_certified);
    state.counters["n_floor"] = static_cast<double>(s.floor_queries);
    state.counters["n_contain"] = static_cast<double>(s.containment_tests);
    state.counters["n_exact"] = static_cast<double>(s.exact_queries);
    state.counters["n_skipped"] = static_cast<double>(s.futile_skipped);
    state.counters["n_hull_measured"] = static_cast<double>(s.hull_measured);
  }
}
BENCHMARK(BM_VerifyStages)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
