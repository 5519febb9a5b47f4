// Plan JSON files: exact round trips of random plans (every double compared bit for bit), error
// messages naming the label, the field path and the value (exact substrings), and atomic writes
// that leave an old file untouched on failure.
#include <clearstep/planner/plan_io.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/resource.h>
#include <unistd.h>

#include <csignal>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace clearstep {
namespace {

namespace fs = std::filesystem;
using ojson = nlohmann::ordered_json;

/** A scratch directory removed at the end of the test. */
class ScratchDir {
 public:
  ScratchDir() {
    std::random_device rd;
    path_ = fs::temp_directory_path() /
            ("clearstep_plan_io_test_" + std::to_string(::getpid()) + "_" + std::to_string(rd()));
    fs::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::permissions(path_, fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const fs::path& path() const { return path_; }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  /** Names of the entries of the directory, sorted. */
  std::vector<std::string> entries() const {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(path_)) out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
  }

 private:
  fs::path path_;
};

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void writeText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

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

// ---------------------------------------------------------------------------------------------
// Random plans
// ---------------------------------------------------------------------------------------------

/** Doubles of every kind a plan may hold: full 53-bit mantissas, tiny and subnormal magnitudes,
 *  signed zeros, integers, values like 0.1 with no short binary form. */
double anyDouble(std::mt19937_64& rng) {
  std::uniform_int_distribution<int> kind(0, 5);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  switch (kind(rng)) {
    case 0:
      return 10 * unit(rng);
    case 1: {  // magnitude 10^[-300, 5]
      const double e = std::uniform_real_distribution<double>(-300, 5)(rng);
      return (unit(rng) < 0 ? -1 : 1) * std::pow(10.0, e);
    }
    case 2: {
      const double specials[] = {0.0,    -0.0,
                                 5e-324, -2.2250738585072014e-308,
                                 0.1,    1.0 / 3.0,
                                 1e5,    std::nextafter(1.0, 2.0),
                                 -7.0,   123456.789012345678};
      return specials[std::uniform_int_distribution<int>(0, 9)(rng)];
    }
    case 3:
      return std::ldexp(unit(rng), std::uniform_int_distribution<int>(-1074, 16)(rng));
    case 4:
      return static_cast<double>(std::uniform_int_distribution<int>(-1000, 1000)(rng));
    default:
      return unit(rng);
  }
}

Eigen::Quaterniond randomQuaternion(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  return Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized();
}

Eigen::Isometry3d randomPose(std::mt19937_64& rng) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = randomQuaternion(rng).toRotationMatrix();
  X.translation() = Eigen::Vector3d(anyDouble(rng), anyDouble(rng), anyDouble(rng));
  return X;
}

std::string randomText(std::mt19937_64& rng) {
  const char* parts[] = {"s_l = 0.412 m",
                         "\"quoted\"",
                         "back\\slash",
                         "new\nline",
                         "tab\t",
                         "\xC3\xBC"
                         "nicode \xE2\x9C\x93",
                         "",
                         "ctrl \x01",
                         "/slash"};
  std::string s;
  const int n = std::uniform_int_distribution<int>(0, 3)(rng);
  for (int i = 0; i < n; ++i) s += parts[std::uniform_int_distribution<int>(0, 8)(rng)];
  return s;
}

Plan randomPlan(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const int n = std::uniform_int_distribution<int>(0, 6)(rng);
  std::vector<std::string> names;
  for (int i = 0; i < n; ++i)
    names.push_back(i == 2 ? "J\xC3\xB6int \"2\"" : "J" + std::to_string(i));
  const int count = std::uniform_int_distribution<int>(2, 25)(rng);
  std::vector<PlanWaypoint> w(static_cast<std::size_t>(count));
  double t = 20 * (u01(rng) - 0.5);
  for (PlanWaypoint& p : w) {
    p.t = t;
    t += u01(rng) < 0.2 ? std::ldexp(1.0 + u01(rng), -20) : 1e-3 + u01(rng);
    // Moderate magnitudes keep the Hermite coefficients finite; subnormals and zeros included.
    auto value = [&] {
      const double v = anyDouble(rng);
      return std::abs(v) > 1e4 ? std::fmod(v, 1e4) : v;
    };
    p.p_WB = Eigen::Vector3d(value(), value(), value());
    p.R_WB = randomQuaternion(rng);
    p.v_WB = Eigen::Vector3d(value(), value(), value());
    p.q.resize(n);
    p.qdot.resize(n);
    for (int i = 0; i < n; ++i) {
      p.q[i] = value();
      p.qdot[i] = value();
    }
  }
  std::vector<SupportInterval> support;
  std::size_t k = 0;
  while (k + 1 < w.size()) {
    const std::size_t next = std::min<std::size_t>(
        w.size() - 1, k + 1 + std::uniform_int_distribution<std::size_t>(0, 6)(rng));
    support.push_back(SupportInterval{
        w[k].t, w[next].t, static_cast<Support>(std::uniform_int_distribution<int>(0, 2)(rng)),
        "phase" + randomText(rng)});
    k = next;
  }
  Plan plan("robot " + randomText(rng), names, std::move(w), std::move(support));
  plan.generator = "test " + randomText(rng);
  if (u01(rng) < 0.7) {
    plan.obstacle = Obstacle{0.01 + 9.9 * u01(rng), 0.01 + 9.9 * u01(rng), 0.01 + 9.9 * u01(rng)};
  }
  if (u01(rng) < 0.7) plan.obstacle_x = anyDouble(rng);
  if (u01(rng) < 0.7) {
    StepOverParameters p;
    p.step_length = anyDouble(rng);
    p.obstacle_distance = anyDouble(rng);
    p.alpha2 = anyDouble(rng);
    p.alpha3 = anyDouble(rng);
    auto points = [&] {
      std::vector<Eigen::Vector3d> v(std::uniform_int_distribution<std::size_t>(0, 4)(rng));
      for (auto& x : v) x = Eigen::Vector3d(anyDouble(rng), anyDouble(rng), anyDouble(rng));
      return v;
    };
    p.front_foot = points();
    p.rear_foot = points();
    p.waist_phase1 = points();
    p.waist_phase3 = points();
    if (u01(rng) < 0.5) p.p0 = Eigen::Vector3d(anyDouble(rng), anyDouble(rng), anyDouble(rng));
    p.waist_height = anyDouble(rng);
    plan.parameters = p;
  }
  for (int i = std::uniform_int_distribution<int>(0, 3)(rng); i > 0; --i)
    plan.log.push_back(PlanAttempt{randomText(rng), randomText(rng), randomText(rng)});
  for (int i = std::uniform_int_distribution<int>(0, 2)(rng); i > 0; --i) {
    FrameTrack track;
    track.link = "LINK" + std::to_string(i);
    track.X_LF = randomPose(rng);
    double tt = anyDouble(rng);
    for (int s = std::uniform_int_distribution<int>(0, 5)(rng); s > 0; --s) {
      track.t.push_back(tt);
      tt += 0.01 + u01(rng);
      track.X_WF.push_back(randomPose(rng));
    }
    plan.targets.push_back(track);
  }
  return plan;
}

// ---------------------------------------------------------------------------------------------
// Exact comparison
// ---------------------------------------------------------------------------------------------

std::uint64_t bits(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

/** Counts compared doubles so that a test can check it compared something. */
struct Comparer {
  std::size_t compared = 0;
  void same(double a, double b, const std::string& what) {
    ++compared;
    EXPECT_EQ(bits(a), bits(b)) << what << ": " << std::hexfloat << a << " vs " << b;
  }
  void same(const Eigen::Ref<const Eigen::VectorXd>& a, const Eigen::Ref<const Eigen::VectorXd>& b,
            const std::string& what) {
    ASSERT_EQ(a.size(), b.size()) << what;
    for (Eigen::Index i = 0; i < a.size(); ++i)
      same(a[i], b[i], what + "[" + std::to_string(i) + "]");
  }
  void samePoints(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b,
                  const std::string& what) {
    ASSERT_EQ(a.size(), b.size()) << what;
    for (std::size_t i = 0; i < a.size(); ++i)
      same(a[i], b[i], what + "[" + std::to_string(i) + "]");
  }
  /** Translation exact; rotation through the file's quaternion, so within rounding. */
  void samePose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, const std::string& what) {
    same(a.translation(), b.translation(), what + ".xyz");
    EXPECT_LE((a.linear() - b.linear()).cwiseAbs().maxCoeff(), 4e-15) << what << ".rotation";
  }
};

void expectSamePlan(const Plan& a, const Plan& b, Comparer& c) {
  EXPECT_EQ(a.robot(), b.robot());
  EXPECT_EQ(a.jointNames(), b.jointNames());
  EXPECT_EQ(a.generator, b.generator);
  ASSERT_EQ(a.waypoints().size(), b.waypoints().size());
  for (std::size_t k = 0; k < a.waypoints().size(); ++k) {
    const PlanWaypoint &x = a.waypoints()[k], &y = b.waypoints()[k];
    const std::string at = "waypoints[" + std::to_string(k) + "]";
    c.same(x.t, y.t, at + ".t");
    c.same(x.p_WB, y.p_WB, at + ".p_WB");
    c.same(x.R_WB.coeffs(), y.R_WB.coeffs(), at + ".R_WB");
    c.same(x.v_WB, y.v_WB, at + ".v_WB");
    c.same(x.q, y.q, at + ".q");
    c.same(x.qdot, y.qdot, at + ".qdot");
  }
  ASSERT_EQ(a.support().size(), b.support().size());
  for (std::size_t s = 0; s < a.support().size(); ++s) {
    const std::string at = "support[" + std::to_string(s) + "]";
    c.same(a.support()[s].t_begin, b.support()[s].t_begin, at + ".t_begin");
    c.same(a.support()[s].t_end, b.support()[s].t_end, at + ".t_end");
    EXPECT_EQ(a.support()[s].support, b.support()[s].support) << at;
    EXPECT_EQ(a.support()[s].phase, b.support()[s].phase) << at;
  }
  ASSERT_EQ(a.obstacle.has_value(), b.obstacle.has_value());
  if (a.obstacle) {
    c.same(a.obstacle->depth, b.obstacle->depth, "obstacle.depth");
    c.same(a.obstacle->height, b.obstacle->height, "obstacle.height");
    c.same(a.obstacle->width, b.obstacle->width, "obstacle.width");
  }
  ASSERT_EQ(a.obstacle_x.has_value(), b.obstacle_x.has_value());
  if (a.obstacle_x) c.same(*a.obstacle_x, *b.obstacle_x, "obstacle_x");
  ASSERT_EQ(a.parameters.has_value(), b.parameters.has_value());
  if (a.parameters) {
    const StepOverParameters &p = *a.parameters, &r = *b.parameters;
    c.same(p.step_length, r.step_length, "step_length");
    c.same(p.obstacle_distance, r.obstacle_distance, "obstacle_distance");
    c.same(p.alpha2, r.alpha2, "alpha2");
    c.same(p.alpha3, r.alpha3, "alpha3");
    c.samePoints(p.front_foot, r.front_foot, "front_foot");
    c.samePoints(p.rear_foot, r.rear_foot, "rear_foot");
    c.samePoints(p.waist_phase1, r.waist_phase1, "waist_phase1");
    c.samePoints(p.waist_phase3, r.waist_phase3, "waist_phase3");
    ASSERT_EQ(p.p0.has_value(), r.p0.has_value());
    if (p.p0) c.same(*p.p0, *r.p0, "p0");
    c.same(p.waist_height, r.waist_height, "waist_height");
  }
  ASSERT_EQ(a.log.size(), b.log.size());
  for (std::size_t i = 0; i < a.log.size(); ++i) {
    EXPECT_EQ(a.log[i].tried, b.log[i].tried);
    EXPECT_EQ(a.log[i].outcome, b.log[i].outcome);
    EXPECT_EQ(a.log[i].change, b.log[i].change);
  }
  ASSERT_EQ(a.targets.size(), b.targets.size());
  for (std::size_t i = 0; i < a.targets.size(); ++i) {
    const FrameTrack &x = a.targets[i], &y = b.targets[i];
    const std::string at = "targets[" + std::to_string(i) + "]";
    EXPECT_EQ(x.link, y.link);
    c.samePose(x.X_LF, y.X_LF, at + ".X_LF");
    ASSERT_EQ(x.t.size(), y.t.size());
    ASSERT_EQ(x.X_WF.size(), y.X_WF.size());
    for (std::size_t s = 0; s < x.t.size(); ++s) {
      c.same(x.t[s], y.t[s], at + ".t");
      c.samePose(x.X_WF[s], y.X_WF[s], at + ".poses");
    }
  }
}

TEST(PlanJson, RandomPlansRoundTripBitForBit) {
  Comparer c;
  for (std::uint64_t seed = 1; seed <= 60; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const Plan original = randomPlan(seed);
    const std::string text = planToJson(original);
    const Plan back = parsePlanJson(text, "mem");
    expectSamePlan(original, back, c);
    // Without target rotations (the only quantity that passes through a conversion), writing
    // the read plan reproduces the text exactly.
    if (original.targets.empty()) {
      EXPECT_EQ(planToJson(back), text);
    }
  }
  EXPECT_GT(c.compared, 5000u);
}

// Plan::state() (its flat coefficient table) and the spline objects of joint() and
// basePosition() (built on first use from the same table) agree bit for bit, inside the plan and
// held outside it; every piece is the Hermite cubic of its waypoints (exact at its start).
TEST(PlanSplines, StateIsTheSplinesBitForBitInsideAndHeldOutside) {
  std::size_t compared = 0;
  for (std::uint64_t seed = 1; seed <= 60; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const Plan plan = randomPlan(seed);
    const std::vector<PlanWaypoint>& w = plan.waypoints();
    std::vector<double> times = {plan.startTime() - 1.0, plan.startTime(), plan.endTime(),
                                 plan.endTime() + 1.0};
    for (std::size_t k = 0; k + 1 < w.size(); ++k) {
      times.push_back(w[k].t);
      times.push_back(0.5 * (w[k].t + w[k + 1].t));
      times.push_back(w[k].t + 0.9 * (w[k + 1].t - w[k].t));
    }
    for (const double t : times) {
      const PlanState st = plan.state(t);
      const bool inside = t >= plan.startTime() && t <= plan.endTime();
      for (std::size_t i = 0; i < plan.jointNames().size(); ++i) {
        const auto e = static_cast<Eigen::Index>(i);
        ASSERT_EQ(bits(st.q[e]), bits(plan.joint(i).value(t))) << "joint " << i << " t " << t;
        ASSERT_EQ(bits(st.qdot[e]), bits(inside ? plan.joint(i).derivativeValue(t, 1) : 0.0))
            << "joint " << i << " t " << t;
        ++compared;
      }
      for (int c = 0; c < 3; ++c) {
        ASSERT_EQ(bits(st.X_WB.translation()[c]), bits(plan.basePosition(c).value(t)));
        ASSERT_EQ(bits(st.v_WB[c]),
                  bits(inside ? plan.basePosition(c).derivativeValue(t, 1) : 0.0));
      }
    }
    for (std::size_t i = 0; i < plan.jointNames().size(); ++i) {
      const std::vector<Polynomial>& pieces = plan.joint(i).pieces();
      ASSERT_EQ(pieces.size(), w.size() - 1);
      for (std::size_t k = 0; k < pieces.size(); ++k) {
        const auto e = static_cast<Eigen::Index>(i);
        EXPECT_EQ(pieces[k].value(0.0), w[k].q[e]);  // equal (Horner turns -0 into +0)
        EXPECT_EQ(pieces[k].slope(0.0), w[k].qdot[e]);
        EXPECT_LE(pieces[k].degree(), 3);
      }
    }
  }
  EXPECT_GT(compared, 1000u);
}

// The splines are built once, on first use, and shared by copies, also when threads ask for
// them at the same time (the ASan and TSan runs check the once-only construction).
TEST(PlanSplines, BuiltOnceAndSharedByCopiesAcrossThreads) {
  Plan plan = randomPlan(11);
  while (plan.jointNames().empty()) plan = randomPlan(plan.waypoints().size() + 100);
  const Plan copy = plan;
  std::vector<const PiecewisePolynomial*> seen(8);
  std::vector<std::thread> threads;
  for (std::size_t k = 0; k < seen.size(); ++k)
    threads.emplace_back([&, k] { seen[k] = &(k % 2 ? copy : plan).joint(0); });
  for (std::thread& t : threads) t.join();
  for (const PiecewisePolynomial* p : seen) EXPECT_EQ(p, seen[0]);
  EXPECT_EQ(&plan.basePosition(2), &copy.basePosition(2));
}

// Waypoints too close in time for their values would give non-finite cubic coefficients: the
// constructor says which ones.
TEST(PlanSplines, NonFiniteInterpolationIsRejectedAtConstruction) {
  std::vector<PlanWaypoint> w(2);
  w[1].t = 1e-300;
  for (PlanWaypoint& p : w) {
    p.q = Eigen::VectorXd::Zero(1);
    p.qdot = Eigen::VectorXd::Zero(1);
  }
  w[1].q[0] = 1e10;
  try {
    Plan("r", {"J0"}, w, {SupportInterval{0.0, 1e-300, Support::Double, "stand"}});
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("between waypoints 0 and 1"), std::string::npos)
        << e.what();
  }
}

TEST(PlanJson, FileRoundTripAndSchemaFirst) {
  ScratchDir dir;
  const Plan original = randomPlan(7);
  writePlan(original, dir.file("p.json"));
  const std::string text = readText(dir.file("p.json"));
  EXPECT_EQ(text.rfind("{\"schema\":\"clearstep-plan/1\"", 0), 0u) << text.substr(0, 60);
  Comparer c;
  expectSamePlan(original, readPlan(dir.file("p.json")), c);
  EXPECT_GT(c.compared, 0u);
}

TEST(PlanJson, WrittenTargetsHoldTheQuaternionOfTheRotation) {
  // Oracle: Eigen's matrix -> quaternion conversion; the file stores it (w >= 0) exactly.
  Plan plan = randomPlan(3);
  FrameTrack track;
  track.link = "FOOT";
  std::mt19937_64 rng(11);
  track.X_LF = randomPose(rng);
  track.t = {0.5};
  track.X_WF = {randomPose(rng)};
  plan.targets = {track};
  const ojson j = ojson::parse(planToJson(plan));
  Eigen::Quaterniond q(track.X_WF[0].linear());
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const ojson& wxyz = j["targets"][0]["poses"][0]["wxyz"];
  EXPECT_EQ(bits(wxyz[0].get<double>()), bits(q.w()));
  EXPECT_EQ(bits(wxyz[1].get<double>()), bits(q.x()));
  EXPECT_EQ(bits(wxyz[2].get<double>()), bits(q.y()));
  EXPECT_EQ(bits(wxyz[3].get<double>()), bits(q.z()));
}

// ---------------------------------------------------------------------------------------------
// Errors
// ---------------------------------------------------------------------------------------------

/** Two joints "a", "b"; waypoints at t = 0, 0.5, 1; one double-support interval. */
Plan smallPlan() {
  std::vector<PlanWaypoint> w(3);
  for (std::size_t k = 0; k < 3; ++k) {
    w[k].t = 0.5 * static_cast<double>(k);
    w[k].p_WB = Eigen::Vector3d(0.1 * static_cast<double>(k), 0, 0.6);
    w[k].q = Eigen::Vector2d(0.25, -0.25);
    w[k].qdot = Eigen::Vector2d(0, 0);
  }
  Plan plan("toy", {"a", "b"}, std::move(w), {SupportInterval{0, 1, Support::Double, "all"}});
  plan.generator = "test";
  plan.obstacle = Obstacle{0.05, 0.15, 1.0};
  plan.obstacle_x = 0.3;
  StepOverParameters p;
  p.waist_height = 0.59;
  plan.parameters = p;
  plan.log.push_back(PlanAttempt{"s_l = 0.4 m", "ok", ""});
  FrameTrack track;
  track.link = "FOOT";
  track.t = {0, 1};
  track.X_WF = {Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity()};
  plan.targets.push_back(track);
  return plan;
}

/** The small plan's JSON after `edit`; parsing it must throw invalid_argument. */
std::string errorAfter(const std::function<void(ojson&)>& edit) {
  ojson j = ojson::parse(planToJson(smallPlan()));
  edit(j);
  const std::string text = j.dump();
  return messageOf<std::invalid_argument>([&] { parsePlanJson(text, "mem.json"); });
}

TEST(PlanJson, TheSmallPlanParses) {
  // The error tests below start from this text: it must be valid, so each error is the edit's.
  const Plan back = parsePlanJson(planToJson(smallPlan()), "mem.json");
  EXPECT_EQ(back.waypoints().size(), 3u);
  EXPECT_EQ(back.targets.size(), 1u);
}

TEST(PlanJson, RejectsUnknownOrMissingSchema) {
  std::string m = errorAfter([](ojson& j) { j["schema"] = "clearstep-plan/2"; });
  expectContains(m,
                 "parsePlanJson(): mem.json: schema: unknown schema \"clearstep-plan/2\"; "
                 "expected \"clearstep-plan/1\"");
  m = errorAfter([](ojson& j) { j["schema"] = 1; });
  expectContains(m, "schema: unknown schema 1;");
  m = errorAfter([](ojson& j) { j.erase("schema"); });
  expectContains(m, "parsePlanJson(): mem.json: (top level): missing field \"schema\"");
}

TEST(PlanJson, RejectsUnknownFieldsAtEveryLevel) {
  expectContains(errorAfter([](ojson& j) { j["colour"] = "red"; }),
                 "parsePlanJson(): mem.json: colour: unknown field (value \"red\")");
  expectContains(errorAfter([](ojson& j) { j["waypoints"][1]["qq"] = 1; }),
                 "waypoints[1].qq: unknown field (value 1); expected one of t, base_position");
  expectContains(errorAfter([](ojson& j) { j["support_intervals"][0]["kind"] = 0; }),
                 "support_intervals[0].kind: unknown field");
  expectContains(errorAfter([](ojson& j) { j["obstacle"]["colour"] = 0; }),
                 "obstacle.colour: unknown field");
  expectContains(errorAfter([](ojson& j) { j["parameters"]["alpha4"] = 0; }),
                 "parameters.alpha4: unknown field");
  expectContains(errorAfter([](ojson& j) { j["log"][0]["why"] = ""; }),
                 "log[0].why: unknown field");
  expectContains(errorAfter([](ojson& j) { j["targets"][0]["poses"][1]["rpy"] = 0; }),
                 "targets[0].poses[1].rpy: unknown field");
}

TEST(PlanJson, RejectsMissingAndMistypedFields) {
  expectContains(errorAfter([](ojson& j) { j["waypoints"][2].erase("qdot"); }),
                 "waypoints[2]: missing field \"qdot\"");
  expectContains(errorAfter([](ojson& j) { j["waypoints"][2]["q"][1] = "0.5"; }),
                 "parsePlanJson(): mem.json: waypoints[2].q[1]: expected a number (rad), got "
                 "string \"0.5\"");
  expectContains(errorAfter([](ojson& j) { j["waypoints"][0]["t"] = nullptr; }),
                 "waypoints[0].t: expected a number (s), got null");
  expectContains(errorAfter([](ojson& j) { j["waypoints"][1]["base_velocity"][2] = "nan"; }),
                 "waypoints[1].base_velocity[2]: expected a number (m/s), got string \"nan\"");
  expectContains(errorAfter([](ojson& j) { j["obstacle_x"] = true; }),
                 "obstacle_x: expected a number (m), got boolean true");
  expectContains(errorAfter([](ojson& j) { j["parameters"].erase("waist_height"); }),
                 "parameters: missing field \"waist_height\"");
  expectContains(errorAfter([](ojson& j) {
                   j["parameters"]["p0"] = {1, 2};
                 }),
                 "parameters.p0: 2 values [1,2]; expected 3");
  expectContains(errorAfter([](ojson& j) { j["waypoints"] = ojson::object(); }),
                 "waypoints: expected an array, got object {}");
  expectContains(errorAfter([](ojson& j) { j["joint_names"][1] = 7; }),
                 "joint_names[1]: expected a string, got number 7");
}

TEST(PlanJson, RejectsNumbersBeyondTheDoubleRange) {
  ojson j = ojson::parse(planToJson(smallPlan()));
  j["waypoints"][1]["qdot"][0] = 12345.678;
  const std::string text = j.dump();
  const std::size_t at = text.find("12345.678");
  ASSERT_NE(at, std::string::npos);
  for (const std::string value : {"1e400", "-1e400"}) {
    std::string bad = text;
    bad.replace(at, 9, value);
    const std::string m = messageOf<std::invalid_argument>([&] { parsePlanJson(bad, "mem.json"); });
    expectContains(m, "parsePlanJson(): mem.json: waypoints[1].qdot[0]: value " + value +
                          " is not a finite double");
  }
}

TEST(PlanJson, RejectsNonMonotonicOrRepeatedTime) {
  expectContains(errorAfter([](ojson& j) { j["waypoints"][2]["t"] = 0.25; }),
                 "waypoints[2].t: 0.25 s is not after waypoints[1].t = 0.5 s: times must increase "
                 "strictly");
  expectContains(errorAfter([](ojson& j) { j["waypoints"][2]["t"] = 0.5; }),
                 "waypoints[2].t: 0.5 s is not after waypoints[1].t = 0.5 s");
  expectContains(errorAfter([](ojson& j) { j["targets"][0]["t"][1] = 0; }),
                 "targets[0].t[1]: 0 s is not after targets[0].t[0] = 0 s");
}

TEST(PlanJson, RejectsWrongJointCount) {
  expectContains(errorAfter([](ojson& j) { j["waypoints"][1]["q"].erase(1); }),
                 "waypoints[1].q: 1 values [0.25]; expected 2 (joint_names has 2)");
  expectContains(errorAfter([](ojson& j) { j["waypoints"][0]["qdot"].push_back(0); }),
                 "waypoints[0].qdot: 3 values [0.0,0.0,0]; expected 2 (joint_names has 2)");
  expectContains(errorAfter([](ojson& j) { j["joint_names"].push_back("c"); }),
                 "waypoints[0].q: 2 values [0.25,-0.25]; expected 3 (joint_names has 3)");
  expectContains(errorAfter([](ojson& j) { j["joint_names"][1] = "a"; }),
                 "joint_names[1]: joint \"a\" is listed twice");
}

TEST(PlanJson, RejectsBadOrientationsSupportAndObstacle) {
  expectContains(errorAfter([](ojson& j) {
                   j["waypoints"][1]["base_orientation_wxyz"] = {1, 0.1, 0, 0};
                 }),
                 "waypoints[1].base_orientation_wxyz: quaternion [1,0.1,0,0] has norm "
                 "1.004987562112089, not 1");
  expectContains(errorAfter([](ojson& j) {
                   j["targets"][0]["X_LF"]["wxyz"] = {0, 0, 0, 0};
                 }),
                 "targets[0].X_LF.wxyz: quaternion [0,0,0,0] has norm 0, not 1");
  expectContains(errorAfter([](ojson& j) { j["support_intervals"][0]["support"] = "middle"; }),
                 "support_intervals[0].support: \"middle\" is not one of \"double\", \"right\", "
                 "\"left\"");
  expectContains(errorAfter([](ojson& j) { j["support_intervals"][0]["t_end"] = 0.75; }),
                 "parsePlanJson(): mem.json: Plan(): support intervals cover [0, 0.75] s, not the "
                 "plan's [0, 1] s");
  expectContains(errorAfter([](ojson& j) { j["support_intervals"][0]["t_end"] = -1; }),
                 "support_intervals[0]: t_end = -1 s is not after t_begin = 0 s");
  expectContains(errorAfter([](ojson& j) { j["obstacle"]["depth"] = -0.1; }),
                 "obstacle: validateObstacle(): depth: value -0.1 m must be > 0");
  expectContains(errorAfter([](ojson& j) { j["targets"][0]["poses"].erase(1); }),
                 "targets[0]: 2 times but 1 poses");
  expectContains(errorAfter([](ojson& j) { j["waypoints"].erase(1), j["waypoints"].erase(1); }),
                 "Plan(): a plan needs at least 2 waypoints, got 1");
}

TEST(PlanJson, RejectsDuplicateFieldsAndBadSyntax) {
  const std::string text = planToJson(smallPlan());
  std::string dup = text;
  dup.insert(1, "\"robot\":\"other\",");
  expectContains(messageOf<std::invalid_argument>([&] { parsePlanJson(dup, "mem.json"); }),
                 "parsePlanJson(): mem.json: robot: field appears twice");
  std::string nested = text;
  const std::size_t at = nested.find("\"qdot\":");
  ASSERT_NE(at, std::string::npos);
  nested.insert(at, "\"qdot\":[0,0],");
  expectContains(messageOf<std::invalid_argument>([&] { parsePlanJson(nested, "mem.json"); }),
                 "waypoints[0].qdot: field appears twice");
  expectContains(messageOf<std::invalid_argument>(
                     [&] { parsePlanJson(text.substr(0, text.size() / 2), "mem.json"); }),
                 "parsePlanJson(): mem.json: not valid JSON");
  expectContains(messageOf<std::invalid_argument>([&] { parsePlanJson("[1, 2]", "mem.json"); }),
                 "(top level): expected an object, got array [1,2]");
  expectContains(messageOf<std::invalid_argument>([&] { parsePlanJson("", "mem.json"); }),
                 "parsePlanJson(): mem.json: not valid JSON");
}

TEST(PlanJson, EnforcesTheReadLimits) {
  const std::string text = planToJson(smallPlan());
  PlanReadLimits limits;
  limits.max_waypoints = 2;
  expectContains(messageOf<std::invalid_argument>([&] { parsePlanJson(text, "m", limits); }),
                 "waypoints: 3 waypoints exceed the limit of 2");
  limits = {};
  limits.max_joints = 1;
  expectContains(messageOf<std::invalid_argument>([&] { parsePlanJson(text, "m", limits); }),
                 "joint_names: 2 joints exceed the limit of 1");
  limits = {};
  limits.max_file_bytes = 100;
  expectContains(messageOf<std::invalid_argument>([&] { parsePlanJson(text, "m", limits); }),
                 "bytes exceed the limit of 100 bytes");
  ScratchDir dir;
  writeText(dir.file("p.json"), text);
  expectContains(messageOf<std::invalid_argument>([&] { readPlan(dir.file("p.json"), limits); }),
                 "readPlan(): " + dir.file("p.json") + ": " + std::to_string(text.size()) +
                     " bytes exceed the limit of 100 bytes");
}

TEST(PlanJson, ReadPlanNamesThePath) {
  ScratchDir dir;
  const std::string missing = dir.file("missing.json");
  expectContains(messageOf<std::runtime_error>([&] { readPlan(missing); }),
                 "readPlan(): " + missing + ": cannot read the file");
  ojson j = ojson::parse(planToJson(smallPlan()));
  j["waypoints"][2]["q"][0] = "x";
  writeText(dir.file("bad.json"), j.dump());
  expectContains(messageOf<std::invalid_argument>([&] { readPlan(dir.file("bad.json")); }),
                 "readPlan(): " + dir.file("bad.json") + ": waypoints[2].q[0]: expected a number");
}

TEST(PlanJson, WriterRefusesWhatTheFormatCannotHold) {
  Plan plan = smallPlan();
  plan.obstacle_x = std::nan("");
  expectContains(messageOf<std::invalid_argument>([&] { planToJson(plan); }),
                 "planToJson(): obstacle_x: value nan is not finite (JSON has no NaN or infinity)");
  plan = smallPlan();
  plan.parameters->front_foot = {Eigen::Vector3d(0, INFINITY, 0)};
  expectContains(messageOf<std::invalid_argument>([&] { planToJson(plan); }),
                 "planToJson(): parameters.front_foot[0][1]: value inf is not finite");
  plan = smallPlan();
  plan.targets[0].X_WF.pop_back();
  expectContains(messageOf<std::invalid_argument>([&] { planToJson(plan); }),
                 "planToJson(): targets[0]: 2 times but 1 poses");
  plan = smallPlan();
  plan.targets[0].X_WF[1].linear() *= 2.0;
  expectContains(messageOf<std::invalid_argument>([&] { planToJson(plan); }),
                 "planToJson(): targets[0].poses[1]: the linear part is not a rotation");
  plan = smallPlan();
  plan.log[0].outcome = "bad \xFF utf-8";
  expectContains(messageOf<std::invalid_argument>([&] { planToJson(plan); }),
                 "planToJson(): log[0]: cannot be written as JSON");
  plan = smallPlan();
  plan.obstacle->height = 0;
  expectContains(messageOf<std::invalid_argument>([&] { planToJson(plan); }),
                 "planToJson(): obstacle: validateObstacle(): height");
}

// ---------------------------------------------------------------------------------------------
// Atomic writes
// ---------------------------------------------------------------------------------------------

TEST(PlanWrite, ReplacesTheFileAndLeavesNoTemporaryFiles) {
  ScratchDir dir;
  const std::string path = dir.file("plan.json");
  Plan first = smallPlan();
  first.generator = "first";
  writePlan(first, path);
  EXPECT_EQ(readPlan(path).generator, "first");
  Plan second = smallPlan();
  second.generator = "second";
  writePlan(second, path);
  EXPECT_EQ(readText(path), planToJson(second));
  EXPECT_EQ(readPlan(path).generator, "second");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"plan.json"});
}

TEST(PlanWrite, APlanThatCannotBeWrittenLeavesTheOldFileIntact) {
  ScratchDir dir;
  const std::string path = dir.file("plan.json");
  writePlan(smallPlan(), path);
  const std::string before = readText(path);
  Plan bad = smallPlan();
  bad.obstacle_x = INFINITY;
  expectContains(messageOf<std::invalid_argument>([&] { writePlan(bad, path); }),
                 "planToJson(): obstacle_x");
  EXPECT_EQ(readText(path), before);
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"plan.json"});
}

TEST(PlanWrite, AFailedRenameRemovesTheTemporaryFile) {
  // The target is a non-empty directory: the temporary file is written, the rename fails.
  ScratchDir dir;
  const std::string path = dir.file("plan.json");
  fs::create_directory(path);
  writeText(path + "/keep.txt", "kept");
  expectContains(messageOf<std::runtime_error>([&] { writePlan(smallPlan(), path); }),
                 "writePlan(): " + path + ": cannot rename the temporary file " + path + ".tmp-");
  EXPECT_TRUE(fs::is_directory(path));
  EXPECT_EQ(readText(path + "/keep.txt"), "kept");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"plan.json"});
}

TEST(PlanWrite, AMissingDirectoryIsAnError) {
  ScratchDir dir;
  const std::string path = dir.file("no/such/dir/plan.json");
  expectContains(messageOf<std::runtime_error>([&] { writePlan(smallPlan(), path); }),
                 "writePlan(): " + path + ": cannot create the temporary file");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{});
}

TEST(PlanWrite, AFailedWriteLeavesTheOldFileIntact) {
  // A file-size limit (RLIMIT_FSIZE, which binds root too) makes write() of the temporary file
  // fail part-way with EFBIG; SIGXFSZ is ignored so that the error is returned, not raised.
  ScratchDir dir;
  const std::string path = dir.file("plan.json");
  writePlan(smallPlan(), path);
  const std::string before = readText(path);
  Plan big = smallPlan();
  big.log.assign(200, PlanAttempt{std::string(100, 'x'), "too big", ""});
  ASSERT_GT(planToJson(big).size(), 4096u);
  rlimit old_limit{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old_limit), 0);
  rlimit small = old_limit;
  small.rlim_cur = 1024;
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  std::string message;
  try {
    writePlan(big, path);
  } catch (const std::runtime_error& e) {
    message = e.what();
  }
  ::setrlimit(RLIMIT_FSIZE, &old_limit);
  std::signal(SIGXFSZ, old_handler);
  expectContains(message,
                 "writePlan(): " + path + ": cannot write the temporary file " + path + ".tmp-");
  EXPECT_EQ(readText(path), before);
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"plan.json"});
}

TEST(PlanWrite, AReadOnlyDirectoryLeavesTheOldFileIntact) {
  if (::geteuid() == 0) GTEST_SKIP() << "SKIPPED: running as root, permissions do not apply";
  ScratchDir dir;
  const fs::path sub = dir.path() / "ro";
  fs::create_directory(sub);
  const std::string path = (sub / "plan.json").string();
  writePlan(smallPlan(), path);
  const std::string before = readText(path);
  fs::permissions(sub, fs::perms::owner_read | fs::perms::owner_exec);
  Plan other = smallPlan();
  other.generator = "other";
  expectContains(messageOf<std::runtime_error>([&] { writePlan(other, path); }),
                 "cannot create the temporary file");
  fs::permissions(sub, fs::perms::owner_all);
  EXPECT_EQ(readText(path), before);
}

}  // namespace
}  // namespace clearstep
