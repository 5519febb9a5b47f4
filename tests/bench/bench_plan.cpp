// Speed of the step-over planner on the bundled HRP-2 (target: median under 20 ms): the paper's
// 50 x 150 mm box with the paper's planar check, the same box and 50 x 130 mm with our defaults;
// and the 1 ms re-check of a plan. Run:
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

using test::paperOptions;

/** planStepOver() for a box of height state.range(0) mm, 50 mm deep; state.range(1) = 1 plans
 *  with paperOptions(), 0 with the defaults. */
void BM_Plan(benchmark::State& state) {
  const test::Hrp2Planning& R = hrp2();
  const Obstacle box{0.05, static_cast<double>(state.range(0)) / 1000, 1.0};
  const StepOverOptions options = state.range(1) ? paperOptions() : StepOverOptions{};
  bool feasible = false;
  std::size_t attempts = 0, waypoints = 0;
  for (auto _ : state) {
    PlanResult r = planStepOver(box, R.model, R.profile, R.lookup, options);
    feasible = r.feasible;
    attempts = r.log.size();
    waypoints = r.plan ? r.plan->waypoints().size() : 0;
    benchmark::DoNotOptimize(r);
  }
  state.counters["feasible"] = feasible ? 1 : 0;
  state.counters["log_entries"] = static_cast<double>(attempts);
  state.counters["waypoints"] = static_cast<double>(waypoints);
  state.SetLabel(std::string(state.range(1) ? "paper's 2D check" : "defaults") +
                 (R.committed_table ? ", committed table" : ", stand-in table"));
}
BENCHMARK(BM_Plan)
    ->ArgNames({"h_mm", "paper"})
    ->Args({150, 1})
    ->Args({150, 0})
    ->Args({130, 0})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);

void BM_CheckAt1ms(benchmark::State& state) {
  const test::Hrp2Planning& R = hrp2();
  const PlanResult r =
      planStepOver(Obstacle{0.05, 0.15, 1.0}, R.model, R.profile, R.lookup, paperOptions());
  if (!r.plan) {
    state.SkipWithError(("no plan: " + r.reason).c_str());
    return;
  }
  StepOverCheckOptions o;
  o.sagittal_meshes = false;
  for (auto _ : state) {
    StepOverChecks c = checkStepOverPlan(*r.plan, R.model, R.profile, o);
    benchmark::DoNotOptimize(c);
  }
}
BENCHMARK(BM_CheckAt1ms)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
