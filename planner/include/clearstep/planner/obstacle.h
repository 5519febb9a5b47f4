#pragma once
/** @file The box obstacle to step over, and its JSON file format.
 *
 * File format (UTF-8 JSON object, every size in metres):
 * @code
 * {"schema": "clearstep-obstacle/1", "depth": 0.05, "height": 0.15, "width": 1.0}
 * @endcode
 * - `schema` (string, required): exactly "clearstep-obstacle/1".
 * - `depth` (number, required): w, extent along x (walking direction), m.
 * - `height` (number, required): h, top face above the floor, m.
 * - `width` (number, optional, default 1.0): b, lateral extent along y, m.
 * Each size must be finite, > 0 and <= kMaxObstacleSize. Any other member is an error (so a
 * misspelt optional field is not silently replaced by its default). Where the box stands
 * (x_o) is not part of the obstacle: the planner chooses it (eq. (3)).
 */
#include <string>

namespace clearstep {

/** Largest accepted obstacle size, m: anything larger is taken for a unit mistake. */
inline constexpr double kMaxObstacleSize = 10.0;

/** A box on the floor: near face at x_o (chosen by the planner), far face at x_o + depth,
 *  centred laterally on the robot's path. Plain aggregate; check it with validateObstacle(). */
struct Obstacle {
  double depth = 0;    ///< w: extent along x, m
  double height = 0;   ///< h: top face z above the floor, m
  double width = 1.0;  ///< b: extent along y, m (default 1.0 m, wider than the robot, so it
                       ///< has to be stepped over)
};

/** @throws std::invalid_argument ("validateObstacle(): depth -0.1 m must be > 0", ...) when a
 *  size is not finite, not > 0, or larger than kMaxObstacleSize. */
void validateObstacle(const Obstacle& obstacle);

/** Reads an obstacle file (format above).
 *  @throws std::runtime_error when the file cannot be opened or read; std::invalid_argument
 *  when it is not JSON, a field is missing, of the wrong type, not finite (a string such as
 *  "nan", or a number beyond the double range such as 1e400), not > 0, larger than
 *  kMaxObstacleSize, unknown, or the schema is not "clearstep-obstacle/1". Messages start with
 *  "readObstacle(): " followed by the path, and name the field and the offending value. */
Obstacle readObstacle(const std::string& path);

/** Parses obstacle JSON text; `label` names the source in error messages (a path, "stdin",
 *  ...). @throws std::invalid_argument as readObstacle(), messages starting with
 *  "parseObstacleJson(): " followed by the label. */
Obstacle parseObstacleJson(const std::string& text, const std::string& label);

/** The obstacle as JSON text in the format above (schema first, numbers in their shortest
 *  round-trip form, so parseObstacleJson(obstacleToJson(o)) == o exactly).
 *  @throws std::invalid_argument when the obstacle is not valid (see validateObstacle()). */
std::string obstacleToJson(const Obstacle& obstacle);

}  // namespace clearstep
