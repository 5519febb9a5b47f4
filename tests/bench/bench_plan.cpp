// Speed of the step-over planner: planStepOver() for the paper's 50 x 150 mm box on the bundled
// HRP-2 (target: median under 20 ms), and the 1 ms re-check of its plan. Run:
//   clearstep_bench --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
#include <clearstep/planner/step_over_planner.h>

#include "step_over_hrp2.h"

#include <benchmark/benchmark.h>

namespace {

using namespace clearstep;

const test::Hrp2Planning& hrp2() {
  static const auto* r = new test::Hrp2Planning(CLEARSTEP_MESHES_DIR);
  return *r;
}

void BM_PlanBox50x150(benchmark::State& state) {
  const test::Hrp2Planning& R = hrp2();
  const Obstacle box{0.05, 0.15, 1.0};
  bool feasible = false;
  std::size_t attempts = 0, waypoints = 0;
  for (auto _ : state) {
    PlanResult r = planStepOver(box, R.model, R.profile, R.lookup);
    feasible = r.feasible;
    attempts = r.log.size();
    waypoints = r.plan ? r.plan->waypoints().size() : 0;
    benchmark::DoNotOptimize(r);
  }
  state.counters["feasible"] = feasible ? 1 : 0;
  state.counters["log_entries"] = static_cast<double>(attempts);
  state.counters["waypoints"] = static_cast<double>(waypoints);
  state.SetLabel(R.committed_table ? "committed feasibility table" : "stand-in table");
}
BENCHMARK(BM_PlanBox50x150)->Unit(benchmark::kMillisecond)->MinTime(2.0);

void BM_CheckBox50x150At1ms(benchmark::State& state) {
  const test::Hrp2Planning& R = hrp2();
  const PlanResult r = planStepOver(Obstacle{0.05, 0.15, 1.0}, R.model, R.profile, R.lookup);
  if (!r.plan) {
    state.SkipWithError(("no plan: " + r.reason).c_str());
    return;
  }
  for (auto _ : state) {
    StepOverChecks c = checkStepOverPlan(*r.plan, R.model, R.profile);
    benchmark::DoNotOptimize(c);
  }
}
BENCHMARK(BM_CheckBox50x150At1ms)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
