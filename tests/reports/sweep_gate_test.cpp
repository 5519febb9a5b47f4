// Sweeps (grid, shards, CSV, merge, safety map) and the CI gate (suite, baseline, comparison).
#include <clearstep/geometry/profile.h>
#include <clearstep/geometry/robot_loader.h>
#include <clearstep/planner/feasibility.h>
#include <clearstep/reports/gate.h>
#include <clearstep/reports/sweep.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>

namespace clearstep {
namespace {

namespace fs = std::filesystem;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

ScenarioResult result(const std::string& name, double w, double h, Outcome o, double clearance) {
  ScenarioResult r;
  r.name = name;
  r.obstacle = Obstacle{w, h, 1.0};
  r.outcome = o;
  r.min_clearance = clearance;
  if (o != Outcome::Infeasible) {
    r.step_length = 0.4142;
    r.waist_height = 0.5836;
    r.obstacle_x = 0.2392;
    r.certified_fraction = o == Outcome::CertifiedSafe ? 1.0 : 0.75;
  }
  r.attempts = 2;
  r.seconds = 0.125;
  r.reason = "why, with \"quotes\", commas,\nand a new line";
  return r;
}

bool sameResult(const ScenarioResult& a, const ScenarioResult& b) {
  auto same = [](double x, double y) { return x == y || (std::isnan(x) && std::isnan(y)); };
  return a.name == b.name && a.obstacle.depth == b.obstacle.depth &&
         a.obstacle.height == b.obstacle.height && a.obstacle.width == b.obstacle.width &&
         a.outcome == b.outcome && same(a.step_length, b.step_length) &&
         same(a.waist_height, b.waist_height) && same(a.obstacle_x, b.obstacle_x) &&
         same(a.min_clearance, b.min_clearance) &&
         same(a.certified_fraction, b.certified_fraction) && a.attempts == b.attempts &&
         a.seconds == b.seconds && a.reason == b.reason;
}

TEST(Sweep, RangesAreInclusiveAndExact) {
  const std::vector<double> d = parseRange("0.01:0.30:0.01", "--depths");
  ASSERT_EQ(d.size(), 30u);
  EXPECT_EQ(d.front(), 0.01);
  EXPECT_EQ(d[2], 0.03);  // rounded, not 0.030000000000000002
  EXPECT_EQ(d.back(), 0.30);
  EXPECT_EQ(parseRange("0.05", "--depths"), std::vector<double>{0.05});
  for (const char* bad : {"", "0.1:0.05:0.01", "0.01:0.3:0", "0.01:0.3:-1", "a:b:c", "0,05",
                          "0.01:0.3", "0.01:0.3:0.01:1", "nan", "0:1:1e-9"}) {
    try {
      parseRange(bad, "--heights");
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("--heights"), std::string::npos) << e.what();
    }
  }
}

TEST(Sweep, ShardsPartitionTheGrid) {
  const std::vector<Scenario> grid =
      obstacleGrid(parseRange("0.01:0.30:0.01", "d"), parseRange("0.02:0.30:0.01", "h"));
  ASSERT_EQ(grid.size(), 30u * 29u);
  EXPECT_EQ(grid.front().name, "w010_h020");
  EXPECT_EQ(grid.back().name, "w300_h300");
  for (int n : {1, 2, 7, 64, 2000}) {
    std::multiset<std::string> seen;
    std::size_t largest = 0, smallest = grid.size();
    for (int i = 1; i <= n; ++i) {
      const std::vector<Scenario> s = shardOf(grid, i, n);
      largest = std::max(largest, s.size());
      smallest = std::min(smallest, s.size());
      for (const Scenario& sc : s) seen.insert(sc.name);
    }
    EXPECT_EQ(seen.size(), grid.size()) << n << " shards";
    for (const Scenario& sc : grid) EXPECT_EQ(seen.count(sc.name), 1u) << sc.name;
    EXPECT_LE(largest - smallest, 1u) << "unbalanced with " << n << " shards";
  }
  EXPECT_EQ(parseShard("3/8"), std::make_pair(3, 8));
  for (const char* bad : {"0/8", "9/8", "3", "3/0", "a/b", "3/8x", "-1/2"})
    EXPECT_THROW(parseShard(bad), std::invalid_argument) << bad;
}

TEST(Sweep, CsvRoundTripsExactly) {
  std::vector<ScenarioResult> rows = {
      result("w050_h150", 0.05, 0.15, Outcome::CertifiedSafe, 0.0012345678901234567),
      result("w050_h250", 0.05, 0.25, Outcome::Infeasible, kNaN),
      result("w100_h100", 0.1, 0.1, Outcome::Unsafe, -0.0031),
      result("w100_h110", 0.1, 0.11, Outcome::Unknown, 1e-7)};
  const std::string text = sweepCsv(rows);
  const std::vector<ScenarioResult> back = parseSweepCsv(text, "mem");
  ASSERT_EQ(back.size(), rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) EXPECT_TRUE(sameResult(rows[i], back[i])) << i;
  EXPECT_EQ(sweepCsv(back), text);
}

TEST(Sweep, BadCsvNamesTheLineAndColumn) {
  const std::string good = sweepCsv({result("a", 0.05, 0.15, Outcome::Unsafe, 0.001)});
  auto expectError = [](const std::string& text, const std::string& needle) {
    try {
      parseSweepCsv(text, "shard.csv");
      ADD_FAILURE() << "accepted:\n" << text;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("shard.csv"), std::string::npos) << e.what();
    }
  };
  expectError("name,depth_m\n", "line 1");
  expectError("# clearstep-sweep/1\nname,depth\n", "line 2");
  expectError(good + "b,0.05,0.15\n", "line 4");
  std::string comma = good;
  comma.replace(comma.find("0.05"), 4, "0,05");
  expectError(comma, "line 3");
  std::string outcome = good;
  outcome.replace(outcome.find("unsafe"), 6, "safe!!");
  expectError(outcome, "column outcome");
  std::string number = good;
  number.replace(number.find("0.15"), 4, "0.1x");
  expectError(number, "column height_m");
}

TEST(Sweep, MergeJoinsShardsAndRejectsConflicts) {
  const ScenarioResult a = result("w050_h150", 0.05, 0.15, Outcome::CertifiedSafe, 0.002);
  const ScenarioResult b = result("w040_h150", 0.04, 0.15, Outcome::Unsafe, -0.001);
  const ScenarioResult c = result("w050_h100", 0.05, 0.10, Outcome::Infeasible, kNaN);
  const std::vector<ScenarioResult> merged = mergeSweeps({{a, c}, {b}, {a}});
  ASSERT_EQ(merged.size(), 3u);
  EXPECT_EQ(merged[0].name, "w040_h150");  // sorted by depth, then height
  EXPECT_EQ(merged[1].name, "w050_h100");
  EXPECT_EQ(merged[2].name, "w050_h150");
  ScenarioResult a2 = a;
  a2.outcome = Outcome::Unsafe;
  try {
    mergeSweeps({{a}, {a2}});
    FAIL() << "a conflict was merged";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("w050_h150"), std::string::npos) << e.what();
  }
}

TEST(Sweep, SafetyMapEscapesNamesAndDrawsEveryCellAndTheBoundary) {
  ScenarioResult hostile = result("<script>alert(1)</script>", 0.05, 0.15, Outcome::Unsafe, -0.01);
  hostile.reason = "</td><img src=x onerror=alert(2)>";
  const std::vector<ScenarioResult> rows = {
      hostile, result("w060_h150", 0.06, 0.15, Outcome::CertifiedSafe, 0.003),
      result("w050_h250", 0.05, 0.25, Outcome::Infeasible, kNaN)};
  const std::string html = safetyMapHtml(rows, {{0.01, 0.3}, {0.05, 0.22}, {0.3, 0.08}}, "t&t");
  EXPECT_EQ(html.find("<script>alert"), std::string::npos);
  EXPECT_EQ(html.find("<img"), std::string::npos);
  EXPECT_NE(html.find("&lt;script&gt;"), std::string::npos);
  EXPECT_NE(html.find("t&amp;t"), std::string::npos);
  std::size_t cells = 0;
  for (std::size_t p = html.find("<rect"); p != std::string::npos; p = html.find("<rect", p + 1))
    ++cells;
  EXPECT_EQ(cells, rows.size());
  EXPECT_NE(html.find("<polyline"), std::string::npos);
  EXPECT_EQ(html.find("http://"), html.find("http://www.w3.org/2000/svg"));  // no requests
}

TEST(Sweep, ScenariosRunInParallelGiveTheSameResultsInOrder) {
  const std::string dir = std::string(CLEARSTEP_MESHES_DIR) + "/hrp2/";
  const RobotModel model = loadRobot(dir + "hrp2.urdf");
  const RobotProfile profile = loadProfile(dir + "hrp2_profile.json", model);
  const FeasibilityLookup lookup =
      feasibilityLookup(readFeasibilityTable(dir + "feasibility.json"));
  // Infeasible scenarios (above h_max, outside the table): fast, and each with its reason.
  const std::vector<Scenario> grid =
      obstacleGrid({0.005, 0.05, 0.10, 0.20, 0.35}, {0.26, 0.30, 0.40});
  ScenarioOptions one;
  ScenarioOptions two = one;
  two.jobs = 2;
  std::size_t calls = 0;
  two.progress = [&](std::size_t done, std::size_t total, const ScenarioResult&) {
    ++calls;
    EXPECT_LE(done, total);
  };
  const auto r1 = runScenarios(grid, model, profile, lookup, one);
  const auto r2 = runScenarios(grid, model, profile, lookup, two);
  EXPECT_EQ(calls, grid.size());
  ASSERT_EQ(r1.size(), grid.size());
  for (std::size_t i = 0; i < grid.size(); ++i) {
    EXPECT_EQ(r1[i].name, grid[i].name);
    EXPECT_EQ(r1[i].outcome, Outcome::Infeasible) << r1[i].name;
    EXPECT_FALSE(r1[i].reason.empty());
    ScenarioResult a = r1[i], b = r2[i];
    a.seconds = b.seconds = 0;
    EXPECT_TRUE(sameResult(a, b)) << grid[i].name;
  }
}

struct Hrp2Run {
  RobotModel model;
  RobotProfile profile;
  FeasibilityLookup lookup;
};

const Hrp2Run& hrp2Run() {
  static const Hrp2Run* r = [] {
    const std::string dir = std::string(CLEARSTEP_MESHES_DIR) + "/hrp2/";
    RobotModel model = loadRobot(dir + "hrp2.urdf");
    RobotProfile profile = loadProfile(dir + "hrp2_profile.json", model);
    FeasibilityLookup lookup = feasibilityLookup(readFeasibilityTable(dir + "feasibility.json"));
    return new Hrp2Run{std::move(model), std::move(profile), std::move(lookup)};
  }();
  return *r;
}

TEST(Sweep, ShardsMergedEqualTheUnshardedRunRowForRow) {
  // One feasible obstacle (plans and verifies) and infeasible ones, over 3 shards.
  const std::vector<Scenario> grid = obstacleGrid({0.02, 0.05}, {0.05, 0.26});
  ScenarioOptions o;
  o.repair_enabled = false;
  o.repair.planner.waypoint_period = 0.02;
  o.repair.verify.sample_period_s = 0.01;
  const Hrp2Run& R = hrp2Run();
  const std::vector<ScenarioResult> whole = runScenarios(grid, R.model, R.profile, R.lookup, o);
  std::vector<std::vector<ScenarioResult>> parts;
  for (int i = 3; i >= 1; --i)  // any order
    parts.push_back(parseSweepCsv(
        sweepCsv(runScenarios(shardOf(grid, i, 3), R.model, R.profile, R.lookup, o)), "shard"));
  const std::vector<ScenarioResult> merged = mergeSweeps(parts);
  ASSERT_EQ(merged.size(), whole.size());
  std::size_t planned = 0;
  for (std::size_t i = 0; i < whole.size(); ++i) {
    ScenarioResult a = whole[i], b = merged[i];
    a.seconds = b.seconds = 0;
    EXPECT_TRUE(sameResult(a, b)) << a.name << " vs " << b.name;
    planned += a.outcome != Outcome::Infeasible;
  }
  EXPECT_GE(planned, 1u) << "the grid should hold at least one planned obstacle";
}

TEST(Gate, FailsWhenThePlannerIsBrokenAndPassesWhenRestored) {
  // Scenarios the committed baseline records as certified safe.
  const GateSuite suite =
      readGateSuite(std::string(CLEARSTEP_SOURCE_DIR) + "/tests/gate/suite.json");
  const std::vector<GateBaselineEntry> baseline =
      readGateBaseline(std::string(CLEARSTEP_SOURCE_DIR) + "/tests/gate/baseline.json");
  std::vector<Scenario> safe;
  for (const Scenario& s : suite.scenarios)
    for (const GateBaselineEntry& b : baseline)
      if (b.name == s.name && b.outcome == Outcome::CertifiedSafe && safe.size() < 2)
        safe.push_back(s);
  ASSERT_EQ(safe.size(), 2u) << "the baseline should have certified-safe scenarios";
  const Hrp2Run& R = hrp2Run();
  ScenarioOptions restored;
  restored.repair_enabled = suite.repair;
  ScenarioOptions broken = restored;  // every planner margin set to zero
  StepOverOptions& p = broken.repair.planner;
  p.sagittal_clearance = 0;
  p.sagittal_buffer = 0;
  p.sagittal_meshes = false;
  p.interior.delta_x = p.interior.delta_z = p.interior.delta_x_far = p.interior.delta_z_far = 0;
  auto failing = [&](const ScenarioOptions& o) {
    std::size_t n = 0;
    for (const GateFinding& f :
         compareWithBaseline(runScenarios(safe, R.model, R.profile, R.lookup, o), baseline,
                             suite.clearance_drop_threshold_m))
      n += f.fails;
    return n;
  };
  EXPECT_GT(failing(broken), 0u) << "the gate did not notice a planner with zero margins";
  EXPECT_EQ(failing(restored), 0u) << "the gate fails on the planner the baseline was made with";
}

// ---- the gate ----

TEST(Gate, ComparisonFailsOnEveryRegressionKindOnly) {
  const std::vector<GateBaselineEntry> baseline = {
      {"safe", Outcome::CertifiedSafe, 0.004}, {"refused", Outcome::Infeasible, kNaN},
      {"unsafe", Outcome::Unsafe, -0.002},     {"unknown", Outcome::Unknown, 0.0},
      {"drop", Outcome::CertifiedSafe, 0.004}, {"small", Outcome::CertifiedSafe, 0.004}};
  const std::vector<ScenarioResult> now = {
      result("safe", 0.05, 0.15, Outcome::Unsafe, -0.001),         // worse
      result("refused", 0.05, 0.25, Outcome::Unknown, 0.0),        // worse and new unknown
      result("unsafe", 0.05, 0.1, Outcome::CertifiedSafe, 0.001),  // better
      result("unknown", 0.05, 0.1, Outcome::Unknown, 0.0),         // unchanged
      result("drop", 0.05, 0.1, Outcome::CertifiedSafe, 0.0015),   // dropped 2.5 mm
      result("small", 0.05, 0.1, Outcome::CertifiedSafe, 0.0025),  // dropped 1.5 mm
      result("new", 0.05, 0.1, Outcome::CertifiedSafe, 0.0025)};   // not in the baseline
  const std::vector<GateFinding> f = compareWithBaseline(now, baseline, 0.002);
  ASSERT_EQ(f.size(), now.size());
  const std::vector<bool> fails = {true, true, false, false, true, false, true};
  for (std::size_t i = 0; i < f.size(); ++i) {
    EXPECT_EQ(f[i].name, now[i].name);
    EXPECT_EQ(f[i].fails, fails[i]) << f[i].name << ": " << f[i].message;
  }
  EXPECT_NE(f[2].message.find("better"), std::string::npos) << f[2].message;
  EXPECT_TRUE(f[3].message.empty()) << f[3].message;
  EXPECT_FALSE(f[5].message.empty());  // a change, listed but not failing
  // Baseline text round trip, and the gate passes against its own baseline.
  const fs::path file = fs::temp_directory_path() / "clearstep_gate_baseline_test.json";
  {
    std::ofstream out(file);
    out << gateBaselineJson(now);
  }
  const std::vector<GateBaselineEntry> again = readGateBaseline(file.string());
  fs::remove(file);
  for (const GateFinding& g : compareWithBaseline(now, again, 0.0))
    EXPECT_FALSE(g.fails || !g.message.empty()) << g.name << ": " << g.message;
}

TEST(Gate, JunitMirrorsTheGate) {
  const std::vector<ScenarioResult> now = {
      result("ok & fine", 0.05, 0.15, Outcome::CertifiedSafe, 0.003),
      result("<worse>", 0.05, 0.15, Outcome::Unsafe, -0.001),
      result("new unknown", 0.05, 0.15, Outcome::Unknown, 0.0)};
  const std::vector<GateBaselineEntry> baseline = {{"ok & fine", Outcome::CertifiedSafe, 0.003},
                                                   {"<worse>", Outcome::CertifiedSafe, 0.003},
                                                   {"new unknown", Outcome::CertifiedSafe, 0.0}};
  const std::string xml = gateJunitXml(now, compareWithBaseline(now, baseline, 0.002));
  EXPECT_NE(xml.find("tests=\"3\" failures=\"1\" errors=\"1\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("name=\"&lt;worse&gt;\""), std::string::npos);
  EXPECT_NE(xml.find("name=\"ok &amp; fine\""), std::string::npos);
  EXPECT_EQ(xml.find("<worse>"), std::string::npos);
}

TEST(Gate, TheCommittedSuiteIsValidAndCoversTheRequiredCases) {
  const GateSuite suite =
      readGateSuite(std::string(CLEARSTEP_SOURCE_DIR) + "/tests/gate/suite.json");
  EXPECT_GE(suite.scenarios.size(), 30u);
  auto has = [&](double w, double h) {
    return std::any_of(suite.scenarios.begin(), suite.scenarios.end(), [&](const Scenario& s) {
      return std::abs(s.obstacle.depth - w) < 1e-12 && std::abs(s.obstacle.height - h) < 1e-12;
    });
  };
  EXPECT_TRUE(has(0.05, 0.15));  // the paper's experiment
  EXPECT_TRUE(has(0.05, 0.20));  // the paper's Fig. 8
  const FeasibilityLookup lookup = feasibilityLookup(
      readFeasibilityTable(std::string(CLEARSTEP_MESHES_DIR) + "/hrp2/feasibility.json"));
  int above = 0, near = 0;
  for (const Scenario& s : suite.scenarios) {
    const double w = s.obstacle.depth;
    if (w < lookup.min_depth || w > lookup.max_depth) continue;
    const double h_max = lookup.h_max(w);
    above += s.obstacle.height >= h_max;
    near += s.obstacle.height < h_max && s.obstacle.height > h_max - 0.011;
  }
  EXPECT_GE(above, 3) << "infeasible cases";
  EXPECT_GE(near, 6) << "cases near the feasibility boundary";
}

TEST(Gate, BadSuiteFilesNameTheField) {
  const fs::path file = fs::temp_directory_path() / "clearstep_gate_suite_test.json";
  auto expectError = [&](const std::string& text, const std::string& needle) {
    {
      std::ofstream out(file);
      out << text;
    }
    try {
      readGateSuite(file.string());
      ADD_FAILURE() << "accepted: " << text;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
    }
  };
  expectError("{", "not JSON");
  expectError(R"({"schema":"clearstep-gate-suite/9","scenarios":[]})", "schema");
  expectError(R"({"schema":"clearstep-gate-suite/1","scenarios":[]})", "scenarios");
  expectError(R"({"schema":"clearstep-gate-suite/1","scenarios":[{"name":"a","depth":0.05}]})",
              "scenarios[0].height");
  expectError(
      R"({"schema":"clearstep-gate-suite/1","scenarios":[{"name":"a","depth":0.05,"height":0.1},)"
      R"({"name":"a","depth":0.05,"height":0.1}]})",
      "duplicate");
  expectError(
      R"({"schema":"clearstep-gate-suite/1","scenarios":[{"name":"a","depth":-0.05,"height":0.1}]})",
      "scenarios[0]");
  fs::remove(file);
}

}  // namespace
}  // namespace clearstep
