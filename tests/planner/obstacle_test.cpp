// The obstacle file: round trips, and error messages that name the file, the field and the
// value (exact substrings).
#include <clearstep/planner/obstacle.h>

#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>

namespace clearstep {
namespace {

namespace fs = std::filesystem;

/** A scratch directory for this test process, removed at the end. */
class ObstacleFile : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("clearstep_obstacle_test_" + std::to_string(static_cast<long>(::getpid())));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
  fs::path dir_;
};

/** The message of the exception E thrown by f; fails the test if none or another is thrown. */
template <class E, class F>
std::string messageOf(F f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception type: " << e.what();
    return "";
  }
  ADD_FAILURE() << "no exception";
  return "";
}

void expectContains(const std::string& what, const std::string& part) {
  EXPECT_NE(what.find(part), std::string::npos) << "'" << part << "' not in: " << what;
}

TEST_F(ObstacleFile, ReadsTheDocumentedFormat) {
  const std::string path =
      write("box.json",
            R"({"schema": "clearstep-obstacle/1", "depth": 0.05, "height": 0.15, "width": 1.0})");
  const Obstacle o = readObstacle(path);
  EXPECT_EQ(o.depth, 0.05);
  EXPECT_EQ(o.height, 0.15);
  EXPECT_EQ(o.width, 1.0);
  // Width is optional (default 1.0 m); integers are numbers.
  const Obstacle p =
      parseObstacleJson(R"({"schema":"clearstep-obstacle/1","depth":1,"height":0.2})", "inline");
  EXPECT_EQ(p.depth, 1.0);
  EXPECT_EQ(p.width, 1.0);
  EXPECT_EQ(Obstacle{}.width, 1.0);
}

TEST_F(ObstacleFile, RoundTripIsExact) {
  const Obstacle o{0.05, 0.15, 1.0};
  const std::string text = obstacleToJson(o);
  EXPECT_EQ(text, R"({"schema":"clearstep-obstacle/1","depth":0.05,"height":0.15,"width":1.0})");
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(1e-6, 10.0);
  for (int i = 0; i < 200; ++i) {
    const Obstacle r{u(rng), u(rng), u(rng)};
    const std::string path = write("r.json", obstacleToJson(r));
    const Obstacle back = readObstacle(path);
    EXPECT_EQ(back.depth, r.depth);
    EXPECT_EQ(back.height, r.height);
    EXPECT_EQ(back.width, r.width);
  }
  EXPECT_THROW(obstacleToJson(Obstacle{0.05, std::nan(""), 1.0}), std::invalid_argument);
  EXPECT_THROW(obstacleToJson(Obstacle{0.05, 0.15, 0.0}), std::invalid_argument);
}

TEST_F(ObstacleFile, MissingFileNamesThePath) {
  const std::string path = (dir_ / "nope.json").string();
  const std::string what = messageOf<std::runtime_error>([&] { readObstacle(path); });
  EXPECT_EQ(what.rfind("readObstacle(): ", 0), 0u) << what;
  expectContains(what, path);
}

struct BadCase {
  const char* name;
  const char* text;
  std::vector<std::string> parts;  // substrings of the message besides the file name
};

TEST_F(ObstacleFile, ErrorMessagesNameFileFieldAndValue) {
  const BadCase cases[] = {
      {"not_json", "{depth: 0.05", {"not valid JSON"}},
      {"empty", "", {"not valid JSON"}},
      {"array", "[0.05, 0.15]", {"not an object", "array"}},
      {"missing_height",
       R"({"schema": "clearstep-obstacle/1", "depth": 0.05})",
       {"missing field \"height\""}},
      {"missing_schema", R"({"depth": 0.05, "height": 0.15})", {"missing field \"schema\""}},
      {"string_nan",
       R"({"schema": "clearstep-obstacle/1", "depth": "nan", "height": 0.15})",
       {"field \"depth\"", "must be a number", "\"nan\""}},
      {"bool",
       R"({"schema": "clearstep-obstacle/1", "depth": 0.05, "height": true})",
       {"field \"height\"", "must be a number", "true"}},
      {"null_width",
       R"({"schema": "clearstep-obstacle/1", "depth": 0.05, "height": 0.15, "width": null})",
       {"field \"width\"", "must be a number", "null"}},
      {"overflow",
       R"({"schema": "clearstep-obstacle/1", "depth": 0.05, "height": 1e400})",
       {"field \"height\"", "1e400", "not a finite double"}},
      {"negative_overflow",
       R"({"schema": "clearstep-obstacle/1", "depth": -1e400, "height": 0.15})",
       {"field \"depth\"", "-1e400"}},
      {"underflow",
       R"({"schema": "clearstep-obstacle/1", "depth": 1e-400, "height": 0.15})",
       {"field \"depth\"", "must be > 0", "1e-400"}},
      {"zero",
       R"({"schema": "clearstep-obstacle/1", "depth": 0, "height": 0.15})",
       {"field \"depth\"", "value 0 m must be > 0"}},
      {"negative",
       R"({"schema": "clearstep-obstacle/1", "depth": 0.05, "height": -0.15})",
       {"field \"height\"", "value -0.15 m must be > 0"}},
      {"huge",
       R"({"schema": "clearstep-obstacle/1", "depth": 0.05, "height": 0.15, "width": 12.5})",
       {"field \"width\"", "value 12.5 m exceeds the 10 m limit"}},
      {"schema",
       R"({"schema": "clearstep-obstacle/2", "depth": 0.05, "height": 0.15})",
       {"field \"schema\"", "\"clearstep-obstacle/2\"", "clearstep-obstacle/1"}},
      {"schema_type",
       R"({"schema": 1, "depth": 0.05, "height": 0.15})",
       {"field \"schema\"", "must be a string", "1"}},
      {"unknown_field",
       R"({"schema": "clearstep-obstacle/1", "depth": 0.05, "height": 0.15, "heigth": 0.2})",
       {"unknown field \"heigth\"", "0.2"}},
      {"duplicate",
       R"({"schema": "clearstep-obstacle/1", "depth": 0.05, "depth": 0.5, "height": 0.15})",
       {"field \"depth\" appears twice"}},
  };
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string path = write(std::string(c.name) + ".json", c.text);
    const std::string what = messageOf<std::invalid_argument>([&] { readObstacle(path); });
    EXPECT_EQ(what.rfind("readObstacle(): " + path + ": ", 0), 0u) << what;
    for (const std::string& part : c.parts) expectContains(what, part);
    // The same text parsed from memory names the label instead.
    const std::string mem =
        messageOf<std::invalid_argument>([&] { parseObstacleJson(c.text, "my-label"); });
    EXPECT_EQ(mem.rfind("parseObstacleJson(): my-label: ", 0), 0u) << mem;
    for (const std::string& part : c.parts) expectContains(mem, part);
  }
}

TEST(Obstacle, ValidateNamesFieldAndValue) {
  EXPECT_NO_THROW(validateObstacle(Obstacle{0.05, 0.15, 1.0}));
  const std::string what = messageOf<std::invalid_argument>([] {
    validateObstacle(Obstacle{0.05, 0.15, -2.0});
  });
  EXPECT_EQ(what.rfind("validateObstacle(): ", 0), 0u) << what;
  expectContains(what, "width");
  expectContains(what, "-2");
  expectContains(messageOf<std::invalid_argument>([] {
                   validateObstacle(Obstacle{std::nan(""), 0.15, 1.0});
                 }),
                 "depth: value nan m is not finite");
  expectContains(messageOf<std::invalid_argument>([] {
                   validateObstacle(Obstacle{0.05, 11.0, 1.0});
                 }),
                 "height: value 11 m exceeds the 10 m limit");
  EXPECT_THROW(validateObstacle(Obstacle{}), std::invalid_argument);  // depth 0 by default
}

}  // namespace
}  // namespace clearstep
