// libFuzzer target: the obstacle JSON reader (parseObstacleJson).
#include <clearstep/planner/obstacle.h>

#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  clearstep::fuzz::expectOnlyInputErrors([&] {
    const clearstep::Obstacle o = clearstep::parseObstacleJson(text, "fuzz");
    clearstep::validateObstacle(o);  // what is accepted is valid
    const clearstep::Obstacle back =
        clearstep::parseObstacleJson(clearstep::obstacleToJson(o), "fuzz-again");
    if (back.depth != o.depth || back.height != o.height || back.width != o.width) __builtin_trap();
  });
  return 0;
}
