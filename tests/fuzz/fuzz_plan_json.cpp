// libFuzzer target: the plan JSON reader (parsePlanJson).
#include <clearstep/planner/plan_io.h>

#include "fuzz_support.h"

#include <optional>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  clearstep::PlanReadLimits limits;
  limits.max_waypoints = 10000;  // keep single inputs fast; the limit path is still exercised
  std::optional<clearstep::Plan> plan;
  clearstep::fuzz::expectOnlyInputErrors(
      [&] { plan.emplace(clearstep::parsePlanJson(text, "fuzz", limits)); });
  // What was accepted must be writable and readable again: no exception allowed here.
  if (plan) (void)clearstep::parsePlanJson(clearstep::planToJson(*plan), "fuzz-again");
  return 0;
}
