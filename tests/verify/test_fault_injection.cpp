// Fail closed when FCL or libccd fails (issue 6): a distance query that throws, or returns a
// NaN, makes its pair undecided and the verdict Unknown, never CertifiedSafe. The failures are
// injected by the certifier's test-only hook (verify/src/fault_injection.h) into one query of
// a plan that is otherwise certified safe.
#include "fault_injection.h"
#include "plan_fixtures.h"

#include <clearstep/verify/verify.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>

namespace clearstep {
namespace {

using detail::DistanceQuery;

/** What the hook does to the first query of the chosen kind; it counts every query. Standing
 *  clear of the box, every pair the bounding spheres do not certify is certified by its hull
 *  bound; with g_no_hull_bound the hull bounds are 0 (a valid, useless lower bound), so those
 *  pairs need a mesh query each, one of which can then fail. */
enum class Fault { None, Throw, ThrowNonStd, NaN };
std::atomic<Fault> g_fault{Fault::None};
std::atomic<DistanceQuery> g_target{DistanceQuery::Mesh};
std::atomic<bool> g_no_hull_bound{false}, g_armed{false};
std::atomic<int> g_hull_queries{0}, g_mesh_queries{0}, g_injected{0};

void hook(DistanceQuery query, double& min_distance) {
  (query == DistanceQuery::Mesh ? g_mesh_queries : g_hull_queries)++;
  if (query == DistanceQuery::Hull && g_no_hull_bound) min_distance = 0;
  if (query != g_target.load() || !g_armed.exchange(false)) return;  // only the first one
  ++g_injected;
  switch (g_fault.load()) {
    case Fault::Throw:
      throw std::runtime_error("injected FCL failure");
    case Fault::ThrowNonStd:
      throw 42;
    case Fault::NaN:
      min_distance = std::numeric_limits<double>::quiet_NaN();
      return;
    case Fault::None:
      return;
  }
}

/** Installs the hook for one test and removes it afterwards, whatever happens. */
class FaultInjection : public ::testing::Test {
 protected:
  void SetUp() override {
    robot_ = test::loadBundledHrp2();
    ASSERT_TRUE(robot_) << "bundled HRP-2 missing";
    g_fault = Fault::None;
    g_no_hull_bound = g_armed = false;
    g_hull_queries = g_mesh_queries = g_injected = 0;
    detail::setDistanceFaultHook(&hook);
  }
  void TearDown() override { detail::setDistanceFaultHook(nullptr); }

  /** Standing 0.3 s in front of a box: certified safe when nothing fails. The sagittal
   *  cross-validation is off so that every distance query is the certifier's. */
  VerificationReport run(Fault fault, DistanceQuery target) {
    g_fault = fault;
    g_target = target;
    g_armed = fault != Fault::None;
    g_no_hull_bound = target == DistanceQuery::Mesh;
    VerifyOptions options;
    options.check_sagittal = false;
    return verify(test::standingPlan(*robot_, 0.3), robot_->model, robot_->profile,
                  test::boxAt(0.4, 0.05, 0.15), options);
  }

  static void expectFailedClosed(const VerificationReport& r, const std::string& what) {
    EXPECT_EQ(g_injected.load(), 1) << "the fault was not injected";
    EXPECT_EQ(r.verdict, Verdict::Unknown) << r.summary;
    EXPECT_NE(r.verdict, Verdict::CertifiedSafe);
    EXPECT_LT(r.certified_fraction, 1.0);
    EXPECT_TRUE(std::any_of(r.pairs.begin(), r.pairs.end(),
                            [](const PairResult& p) { return p.undecided; }));
    const auto failed =
        std::find_if(r.undecided.begin(), r.undecided.end(), [&](const Violation& v) {
          return v.detail.find("distance query failed") != std::string::npos &&
                 v.detail.find(what) != std::string::npos;
        });
    ASSERT_NE(failed, r.undecided.end()) << "no undecided entry naming '" << what << "'";
    const auto pair = std::find_if(r.pairs.begin(), r.pairs.end(), [&](const PairResult& p) {
      return p.a == failed->a && p.b == failed->b;
    });
    ASSERT_NE(pair, r.pairs.end());
    EXPECT_TRUE(pair->undecided);
    EXPECT_LT(pair->certified_fraction, 1.0);
  }

  std::optional<test::TestRobot> robot_;
};

TEST_F(FaultInjection, WithoutAFaultThePlanIsCertifiedSafeByHullOrByMeshQueries) {
  // The premise of the tests below: the same plan is certified with its hull bounds, and
  // without them (then by mesh queries).
  VerificationReport r = run(Fault::None, DistanceQuery::Hull);
  EXPECT_EQ(r.verdict, Verdict::CertifiedSafe) << r.summary;
  EXPECT_GT(g_hull_queries.load(), 0);
  g_hull_queries = g_mesh_queries = 0;
  r = run(Fault::None, DistanceQuery::Mesh);
  EXPECT_EQ(r.verdict, Verdict::CertifiedSafe) << r.summary;
  EXPECT_GT(g_hull_queries.load(), 0);
  EXPECT_GT(g_mesh_queries.load(), 0);
  EXPECT_EQ(g_injected.load(), 0);
}

TEST_F(FaultInjection, ExceptionInAMeshDistanceQueryMakesTheVerdictUnknown) {
  expectFailedClosed(run(Fault::Throw, DistanceQuery::Mesh), "injected FCL failure");
}

TEST_F(FaultInjection, NonStandardExceptionInAMeshDistanceQueryMakesTheVerdictUnknown) {
  expectFailedClosed(run(Fault::ThrowNonStd, DistanceQuery::Mesh), "unknown exception");
}

TEST_F(FaultInjection, NaNMeshDistanceMakesTheVerdictUnknown) {
  // Unchecked, std::max(0, NaN) would read as contact and bisection could then certify around
  // the bad instant; a NaN is no distance, so the pair stays undecided there.
  expectFailedClosed(run(Fault::NaN, DistanceQuery::Mesh), "nan");
}

TEST_F(FaultInjection, ExceptionInAHullDistanceQueryMakesTheVerdictUnknown) {
  expectFailedClosed(run(Fault::Throw, DistanceQuery::Hull), "injected FCL failure");
}

TEST_F(FaultInjection, NaNHullDistanceIsNoBoundAndTheMeshQueryDecides) {
  VerificationReport r = run(Fault::None, DistanceQuery::Hull);
  ASSERT_EQ(r.verdict, Verdict::CertifiedSafe) << r.summary;
  const int queries_without_fault = g_hull_queries.load() + g_mesh_queries.load();
  // A NaN hull distance is taken as no bound (0), not as clear: that pair's node is then
  // certified by a mesh query or bisected into nodes that need queries of their own (the plan
  // is clear, so CertifiedSafe is right here). Taken as clear, the NaN would certify the node
  // with no further query: the same count as without the fault.
  g_hull_queries = g_mesh_queries = 0;
  r = run(Fault::NaN, DistanceQuery::Hull);
  EXPECT_EQ(g_injected.load(), 1);
  EXPECT_EQ(r.verdict, Verdict::CertifiedSafe) << r.summary;
  EXPECT_GT(g_hull_queries.load() + g_mesh_queries.load(), queries_without_fault)
      << "the NaN hull distance certified its pair";
}

TEST_F(FaultInjection, ASpentWorkBudgetLeavesTheRestUndecidedNeverCertified) {
  VerifyOptions options;
  options.check_sagittal = false;
  const Plan plan = test::standingPlan(*robot_, 0.3);
  const Scene scene = test::boxAt(0.4, 0.05, 0.15);
  const VerificationReport full = verify(plan, robot_->model, robot_->profile, scene, options);
  ASSERT_EQ(full.verdict, Verdict::CertifiedSafe) << full.summary;
  const int needed = g_hull_queries.load() + g_mesh_queries.load();
  ASSERT_GT(needed, 10);
  options.max_queries = 10;
  const VerificationReport cut = verify(plan, robot_->model, robot_->profile, scene, options);
  EXPECT_EQ(cut.verdict, Verdict::Unknown) << cut.summary;
  EXPECT_LT(cut.certified_fraction, 1.0);
  ASSERT_FALSE(cut.undecided.empty());
  EXPECT_NE(cut.undecided.front().detail.find("max_queries"), std::string::npos)
      << cut.undecided.front().detail;
  options.max_queries = 0;
  EXPECT_THROW(verify(plan, robot_->model, robot_->profile, scene, options), std::invalid_argument);
}

}  // namespace
}  // namespace clearstep
