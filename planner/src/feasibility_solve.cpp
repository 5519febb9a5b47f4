// The feasibility analysis: NLopt global search and local polish per depth, certification of
// the optimum, the monotone repair, and threads over depths (feasibility.h).
#include "feasibility_internal.h"
#include "format_number.h"

#include <nlopt.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <thread>

namespace clearstep {

namespace {

using detail::FeasibilityModel;
using detail::num;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const std::vector<std::string>& globalAlgorithms() {
  static const std::vector<std::string> names = {"GN_ISRES", "GN_CRS2_LM", "GN_ESCH",
                                                 "GN_DIRECT_L"};
  return names;
}
const std::vector<std::string>& localAlgorithms() {
  static const std::vector<std::string> names = {"LN_COBYLA"};
  return names;
}

nlopt_algorithm algorithmByName(const std::string& name) {
  return nlopt_algorithm_from_string(name.c_str());
}

/** A point of a model and its certified height. */
struct Solution {
  std::vector<double> x;
  double h = -kInf;  ///< certified h_max; -inf when not certified
  bool certified = false;
};

/** The certification of feasibility.h: non-collision constraints strictly, then the exact
 *  cleared height and the exact predicates. */
Solution certify(const FeasibilityModel& model, std::vector<double> x) {
  Solution s;
  if (!model.kinematicallyFeasible(x.data())) return s;
  const double cleared = model.clearedHeight(x.data()) - detail::kCertifyMargin;
  const double h = std::min(x[0], cleared);
  if (!(h > 0) || !std::isfinite(h)) return s;
  x[0] = h;
  if (!model.exactClear(x.data(), h)) return s;
  s.x = std::move(x);
  s.h = h;
  s.certified = true;
  return s;
}

/** NLopt callback data: the model, the evaluation count, and the best point whose constraints
 *  all hold. */
struct Context {
  const FeasibilityModel* model = nullptr;
  long evaluations = 0;
  std::vector<double> best_x;
  double best_h = -kInf;
};

double objective(unsigned n, const double* x, double* grad, void* /*data*/) {
  if (grad) std::fill(grad, grad + n, 0.0);
  return x[0];
}

void constraintsCallback(unsigned m, double* result, unsigned n, const double* x, double* grad,
                         void* data) {
  auto* ctx = static_cast<Context*>(data);
  ctx->model->constraints(x, result);
  ++ctx->evaluations;
  if (grad) std::fill(grad, grad + static_cast<std::size_t>(m) * n, 0.0);
  if (x[0] <= ctx->best_h) return;
  for (unsigned i = 0; i < m; ++i)
    if (!(result[i] <= 0)) return;
  ctx->best_h = x[0];
  ctx->best_x.assign(x, x + n);
}

/** Weight of the constraint excesses in the global stage's penalised objective (m per rad or
 *  per m). */
constexpr double kPenalty = 10.0;

struct PenaltyContext {
  const FeasibilityModel* model = nullptr;
  long evaluations = 0;
};

double penalisedObjective(unsigned n, const double* x, double* grad, void* data) {
  auto* ctx = static_cast<PenaltyContext*>(data);
  if (grad) std::fill(grad, grad + n, 0.0);
  ++ctx->evaluations;
  return ctx->model->penalised(x, kPenalty);
}

/** The global stage: maximise the penalised cleared height over the configuration (h fixed to
 *  0: it is the result, not a variable, here). Returns the configuration with x[0] = the height
 *  it clears when it satisfies every non-collision constraint, else x[0] = 0. */
std::vector<double> runGlobal(const FeasibilityModel& model, const std::string& algorithm,
                              int max_evaluations, int population, unsigned long seed,
                              std::pair<double, double> waist_band, long& evaluations) {
  const unsigned n = static_cast<unsigned>(model.dimension());
  nlopt_opt opt = nlopt_create(algorithmByName(algorithm), n);
  if (!opt) throw std::runtime_error("computeFeasibility(): nlopt_create failed for " + algorithm);
  PenaltyContext ctx;
  ctx.model = &model;
  std::vector<double> lb = model.lowerBounds(), ub = model.upperBounds();
  lb[0] = ub[0] = 0.0;
  const int iz = FeasibilityModel::kWaistHeightIndex;
  lb[iz] = std::max(lb[iz], waist_band.first);
  ub[iz] = std::min(ub[iz], waist_band.second);
  nlopt_set_lower_bounds(opt, lb.data());
  nlopt_set_upper_bounds(opt, ub.data());
  nlopt_set_max_objective(opt, penalisedObjective, &ctx);
  nlopt_set_maxeval(opt, max_evaluations);
  if (population > 0) nlopt_set_population(opt, static_cast<unsigned>(population));
  nlopt_srand(seed);
  std::vector<double> x = model.initialGuess();
  x[0] = 0.0;
  x[iz] = 0.5 * (lb[iz] + ub[iz]);
  double f = 0;
  nlopt_optimize(opt, x.data(), &f);  // any result code: x is the best point found
  nlopt_destroy(opt);
  evaluations += ctx.evaluations;
  x[0] = model.kinematicallyFeasible(x.data()) ? std::max(0.0, model.clearedHeight(x.data())) : 0.0;
  return x;
}

/** One NLopt run from x0; returns the best certified of NLopt's answer and the best feasible
 *  point seen. */
Solution runNlopt(const FeasibilityModel& model, const std::string& algorithm,
                  std::vector<double> x0, int max_evaluations, int population, double xtol_rel,
                  unsigned long seed, long& evaluations) {
  const unsigned n = static_cast<unsigned>(model.dimension());
  nlopt_opt opt = nlopt_create(algorithmByName(algorithm), n);
  if (!opt) throw std::runtime_error("computeFeasibility(): nlopt_create failed for " + algorithm);
  Context ctx;
  ctx.model = &model;
  const std::vector<double> tol(static_cast<std::size_t>(model.constraintCount()), 0.0);
  nlopt_set_lower_bounds(opt, model.lowerBounds().data());
  nlopt_set_upper_bounds(opt, model.upperBounds().data());
  nlopt_set_max_objective(opt, objective, nullptr);
  nlopt_add_inequality_mconstraint(opt, static_cast<unsigned>(model.constraintCount()),
                                   constraintsCallback, &ctx, tol.data());
  nlopt_set_maxeval(opt, max_evaluations);
  if (population > 0) nlopt_set_population(opt, static_cast<unsigned>(population));
  if (xtol_rel > 0) nlopt_set_xtol_rel(opt, xtol_rel);
  nlopt_srand(seed);
  for (std::size_t i = 0; i < x0.size(); ++i)
    x0[i] = std::max(model.lowerBounds()[i], std::min(model.upperBounds()[i], x0[i]));
  double f = 0;
  nlopt_optimize(opt, x0.data(), &f);  // any result code: the answer is what certifies
  nlopt_destroy(opt);
  evaluations += ctx.evaluations;
  Solution best = certify(model, x0);
  if (!ctx.best_x.empty()) {
    Solution seen = certify(model, ctx.best_x);
    if (seen.h > best.h) best = std::move(seen);
  }
  return best;
}

/** Global restarts, each polished; the best certified. Restart k searches the k-th of
 *  global_restarts equal bands of the waist height range (FeasibilityModel::waistHeightRange()):
 *  the optima for different waist heights are separate basins (a crouched long step or an
 *  upright short one), and one search over the whole range settles in one of them. */
Solution solveModel(const FeasibilityModel& model, const FeasibilityOptions& o,
                    unsigned long long seed, long& evaluations) {
  Solution best;
  const auto [z_lo, z_hi] = model.waistHeightRange();
  for (int k = 0; k < o.global_restarts; ++k) {
    const unsigned long s =
        static_cast<unsigned long>(detail::mixSeed(seed + static_cast<unsigned>(k)));
    const double band = (z_hi - z_lo) / o.global_restarts;
    const std::vector<double> start =
        runGlobal(model, o.global_algorithm, o.global_evaluations, o.global_population, s,
                  {z_lo + k * band, z_lo + (k + 1) * band}, evaluations);
    Solution g = certify(model, start);
    Solution l = runNlopt(model, o.local_algorithm, start, o.local_evaluations, 0, o.local_xtol_rel,
                          s, evaluations);
    if (g.h > best.h) best = std::move(g);
    if (l.h > best.h) best = std::move(l);
  }
  return best;
}

unsigned long long depthSeed(unsigned seed, double depth) {
  return detail::mixSeed(
      static_cast<unsigned long long>(seed) ^
      detail::mixSeed(static_cast<unsigned long long>(std::llround(depth * 1e6))));
}

/** The row of a certified solution of the integrated model. */
FeasibilityRow makeRow(const FeasibilityModel& model, const Solution& sol) {
  const double* x = sol.x.data();
  FeasibilityRow row;
  row.depth = model.depth();
  row.h_max = sol.h;
  row.step_length = x[1];
  row.obstacle_distance = model.obstacleDistance(x);
  row.waist_z_end_phase1 = x[3];
  row.phase_height_margin = {kInf, kInf, kInf};
  double min_margin = kInf;
  row.binding_phase = 1;
  for (const detail::SnapshotState& st : model.allStates(x)) {
    FeasibilitySnapshot s;
    s.name = st.spec->name;
    s.phase = st.spec->phase;
    s.support = st.spec->support;
    s.p_W_waist = st.waist;
    s.q_lead = st.lead.q;
    s.q_rear = st.rear.q;
    s.p_W_lead_ankle = st.lead.ankle;
    s.p_W_rear_ankle = st.rear.ankle;
    s.lead_sole_angle = st.lead_alpha;
    s.rear_sole_angle = st.rear_alpha;
    s.com_x = st.com_x;
    s.support_min_x = st.support_min;
    s.support_max_x = st.support_max;
    s.clearance = model.clearanceOf(x, st);
    s.height_margin = model.heightMarginOf(x, st);
    if (st.spec->kind == detail::SnapshotKind::Phase2Start) row.waist_x_end_phase1 = st.waist.x();
    if (st.spec->kind == detail::SnapshotKind::Phase2End) row.waist_x_start_phase3 = st.waist.x();
    auto& pm = row.phase_height_margin[static_cast<std::size_t>(s.phase - 1)];
    pm = std::min(pm, s.height_margin);
    if (s.height_margin < min_margin) {
      min_margin = s.height_margin;
      row.binding_phase = s.phase;
    }
    row.snapshots.push_back(std::move(s));
  }
  return row;
}

struct DepthResult {
  FeasibilityRow row;
  Solution solution;
};

DepthResult solveDepth(const SagittalRobotModel& robot, const FeasibilityOptions& o, double depth) {
  DepthResult out;
  long evaluations = 0;
  const unsigned long long seed = depthSeed(o.seed, depth);
  const FeasibilityModel model(robot, depth, o, {true, true, true});
  out.solution = solveModel(model, o, seed, evaluations);
  if (!out.solution.certified)
    throw std::runtime_error("computeFeasibility(): depth " + num(depth) +
                             " m: no configuration satisfying every constraint was found (" +
                             std::to_string(evaluations) +
                             " evaluations); raise the budgets or check the robot model");
  out.row = makeRow(model, out.solution);
  out.row.h_independent = out.row.h_max;
  out.row.phase_h_max = {kNaN, kNaN, kNaN};
  if (o.solve_phases_separately) {
    for (std::size_t p = 0; p < 3; ++p) {
      std::array<bool, 3> mask{false, false, false};
      mask[p] = true;
      const FeasibilityModel phase_model(robot, depth, o, mask);
      const Solution s = solveModel(phase_model, o, seed + 1000 * (p + 1), evaluations);
      // The integrated solution is feasible for every phase: a phase bound below it would be
      // the optimiser's failure, not the phase's.
      out.row.phase_h_max[p] = std::max(s.certified ? s.h : -kInf, out.row.h_max);
    }
  }
  out.row.evaluations = evaluations;
  return out;
}

}  // namespace

std::vector<double> FeasibilityOptions::defaultDepths() {
  std::vector<double> d;
  for (int i = 1; i <= 30; ++i) d.push_back(i / 100.0);
  return d;
}

const char* toString(SnapshotSupport support) {
  switch (support) {
    case SnapshotSupport::Rear:
      return "rear";
    case SnapshotSupport::Front:
      return "front";
    case SnapshotSupport::Both:
      return "both";
  }
  return "?";
}

void validateFeasibilityOptions(const FeasibilityOptions& o) {
  auto fail = [](const std::string& what) {
    throw std::invalid_argument("validateFeasibilityOptions(): " + what);
  };
  if (o.depths.empty()) fail("depths is empty");
  for (std::size_t i = 0; i < o.depths.size(); ++i) {
    const double d = o.depths[i];
    if (!std::isfinite(d) || d <= 0 || d > 1)
      fail("depths[" + std::to_string(i) + "] = " + num(d) + " m must be in (0, 1]");
    if (i > 0 && !(d > o.depths[i - 1]))
      fail("depths[" + std::to_string(i) + "] = " + num(d) + " m does not increase (previous " +
           num(o.depths[i - 1]) + ")");
  }
  auto known = [](const std::vector<std::string>& list, const std::string& name) {
    return std::find(list.begin(), list.end(), name) != list.end();
  };
  if (!known(globalAlgorithms(), o.global_algorithm))
    fail("global_algorithm '" + o.global_algorithm +
         "' is not one of GN_ISRES, GN_CRS2_LM, GN_ESCH, GN_DIRECT_L");
  if (!known(localAlgorithms(), o.local_algorithm))
    fail("local_algorithm '" + o.local_algorithm +
         "' is not LN_COBYLA (the derivative-free NLopt local method with inequality "
         "constraints)");
  if (o.global_evaluations < 1)
    fail("global_evaluations = " + std::to_string(o.global_evaluations) + " must be >= 1");
  if (o.global_restarts < 1)
    fail("global_restarts = " + std::to_string(o.global_restarts) + " must be >= 1");
  if (o.global_population < 0)
    fail("global_population = " + std::to_string(o.global_population) + " must be >= 0");
  if (o.local_evaluations < 1)
    fail("local_evaluations = " + std::to_string(o.local_evaluations) + " must be >= 1");
  if (!std::isfinite(o.local_xtol_rel) || o.local_xtol_rel < 0)
    fail("local_xtol_rel = " + num(o.local_xtol_rel) + " must be >= 0");
  if (!std::isfinite(o.clearance) || o.clearance < 0 || o.clearance > 0.1)
    fail("clearance = " + num(o.clearance) + " m must be in [0, 0.1]");
  if (!std::isfinite(o.balance_margin) || o.balance_margin < 0 || o.balance_margin > 0.1)
    fail("balance_margin = " + num(o.balance_margin) + " m must be in [0, 0.1]");
  if (!std::isfinite(o.min_knee_flexion) || o.min_knee_flexion < 0 || o.min_knee_flexion > 1.5)
    fail("min_knee_flexion = " + num(o.min_knee_flexion) + " rad must be in [0, 1.5]");
  if (o.phase2_samples < 0 || o.phase2_samples > 100)
    fail("phase2_samples = " + std::to_string(o.phase2_samples) + " must be in [0, 100]");
  if (o.crossing_offsets.empty()) fail("crossing_offsets is empty");
  for (std::size_t i = 0; i < o.crossing_offsets.size(); ++i) {
    const double d = o.crossing_offsets[i];
    if (!std::isfinite(d) || std::abs(d) > 0.5)
      fail("crossing_offsets[" + std::to_string(i) + "] = " + num(d) + " m must be in [-0.5, 0.5]");
    if (i > 0 && !(d > o.crossing_offsets[i - 1]))
      fail("crossing_offsets[" + std::to_string(i) + "] = " + num(d) + " m does not increase");
  }
  if (o.jobs < 0) fail("jobs = " + std::to_string(o.jobs) + " must be >= 0");
}

FeasibilityTable computeFeasibility(const RobotModel& model, const RobotProfile& profile,
                                    const FeasibilityOptions& options,
                                    const FeasibilityProgressCallback& progress) {
  validateFeasibilityOptions(options);
  FeasibilityTable table;
  table.robot_name = model.name();
  table.generator = "clearstep computeFeasibility()";
  table.options = options;
  table.sagittal_model = makeSagittalRobotModel(model, profile);
  const SagittalRobotModel& robot = table.sagittal_model;

  const std::size_t n = options.depths.size();
  std::vector<DepthResult> results(n);
  std::vector<std::exception_ptr> errors(n);
  std::atomic<std::size_t> next{0};
  std::mutex progress_mutex;
  int completed = 0;
  auto worker = [&] {
    for (std::size_t i = next++; i < n; i = next++) {
      try {
        results[i] = solveDepth(robot, options, options.depths[i]);
      } catch (...) {
        errors[i] = std::current_exception();
      }
      std::lock_guard<std::mutex> lock(progress_mutex);
      ++completed;
      if (progress)
        progress({completed, static_cast<int>(n), options.depths[i],
                  errors[i] ? kNaN : results[i].row.h_max});
    }
  };
  unsigned jobs = options.jobs > 0 ? static_cast<unsigned>(options.jobs)
                                   : std::max(1u, std::thread::hardware_concurrency());
  jobs = std::min<unsigned>(jobs, static_cast<unsigned>(n));
  std::vector<std::thread> threads;
  for (unsigned t = 1; t < jobs; ++t) threads.emplace_back(worker);
  worker();
  for (std::thread& t : threads) t.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);

  // Monotone repair, deepest first (feasibility.h).
  for (std::size_t i = n - 1; i-- > 0;) {
    DepthResult& shallow = results[i];
    const DepthResult& deep = results[i + 1];
    if (!(deep.row.h_max > shallow.row.h_max)) continue;
    const FeasibilityModel m(robot, options.depths[i], options, {true, true, true});
    const std::vector<double> mapped = m.mapFromDeeper(deep.solution.x, options.depths[i + 1]);
    Solution best = certify(m, mapped);
    long evaluations = 0;
    if (best.certified) {
      Solution polished = runNlopt(
          m, options.local_algorithm, best.x, options.local_evaluations, 0, options.local_xtol_rel,
          static_cast<unsigned long>(depthSeed(options.seed, options.depths[i])), evaluations);
      if (polished.h > best.h) best = std::move(polished);
    }
    if (!(best.h > shallow.row.h_max)) continue;
    FeasibilityRow row = makeRow(m, best);
    row.h_independent = shallow.row.h_independent;
    row.phase_h_max = shallow.row.phase_h_max;
    for (double& ph : row.phase_h_max)
      if (!std::isnan(ph)) ph = std::max(ph, row.h_max);
    row.repaired = true;
    row.evaluations = shallow.row.evaluations + evaluations;
    shallow.row = std::move(row);
    shallow.solution = std::move(best);
  }
  for (DepthResult& r : results) table.rows.push_back(std::move(r.row));
  return table;
}

}  // namespace clearstep
