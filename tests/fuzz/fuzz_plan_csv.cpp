// libFuzzer target: the CSV plan importer (importPlanCsv) against the bundled HRP-2.
#include <clearstep/geometry/profile.h>
#include <clearstep/geometry/robot_loader.h>
#include <clearstep/planner/plan_io.h>

#include "fuzz_support.h"

#include <optional>

namespace {

struct Hrp2 {
  clearstep::RobotModel model;
  clearstep::RobotProfile profile;
};

const Hrp2& hrp2() {
  static const Hrp2 robot = [] {
    clearstep::RobotLoadOptions options;
    options.load_visual = false;
    clearstep::RobotModel model =
        clearstep::loadRobot(CLEARSTEP_MESHES_DIR "/hrp2/hrp2.urdf", options);
    clearstep::RobotProfile profile =
        clearstep::loadProfile(CLEARSTEP_MESHES_DIR "/hrp2/hrp2_profile.json", model);
    return Hrp2{std::move(model), std::move(profile)};
  }();
  return robot;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const Hrp2& robot = hrp2();
  const std::string path = clearstep::fuzz::writeTemp(data, size, ".csv");
  clearstep::CsvImportOptions options;
  options.limits.max_waypoints = 10000;
  std::optional<clearstep::Plan> plan;
  clearstep::fuzz::expectOnlyInputErrors(
      [&] { plan.emplace(clearstep::importPlanCsv(path, robot.model, robot.profile, options)); });
  // An imported plan is always representable and readable: no exception allowed here.
  if (plan) (void)clearstep::parsePlanJson(clearstep::planToJson(*plan), "fuzz-again");
  return 0;
}
