// Many plans verified in parallel against ONE shared RobotModel and profile (DESIGN.md: the
// model is immutable, scratch lives per call): the parallel reports equal the sequential ones
// field by field. .ci/sanitize runs this test under ThreadSanitizer.
#include "plan_fixtures.h"

#include <clearstep/verify/verify.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <thread>
#include <vector>

namespace clearstep {
namespace {

using test::boxAt;

struct Job {
  Plan plan;
  Scene scene;
  VerifyOptions options;
};

/** Short plans with different outcomes: safe standing, a box through a foot, a swinging arm,
 *  an elbow past its limit; one uses verify()'s own worker threads as well. */
std::vector<Job> jobs(const test::TestRobot& robot) {
  const RobotModel& m = robot.model;
  const Eigen::VectorXd stand = standingConfiguration(robot.profile, m);
  const Eigen::Isometry3d X_WB = test::standingBasePose(robot.profile);
  std::vector<Job> out;
  out.push_back({test::standingPlan(robot, 0.3), boxAt(0.4, 0.05, 0.15), {}});
  out.push_back({test::standingPlan(robot, 0.3), boxAt(0.10, 0.02, 0.03), {}});
  const int shoulder = m.qIndex("RARM_JOINT0"), elbow = m.qIndex("RARM_JOINT3");
  out.push_back({test::planFromFunction(m, test::linspace(0, 0.4, 9),
                                        [&](double t) {
                                          Eigen::VectorXd q = stand;
                                          q[shoulder] -= 2.0 * t * (0.4 - t);
                                          return test::FixturePose{X_WB, q};
                                        }),
                 boxAt(0.4, 0.05, 0.15),
                 {}});
  const double upper = m.joints()[static_cast<std::size_t>(m.jointOfQ(elbow))].limits.upper;
  out.push_back({test::planFromFunction(m, test::linspace(0, 0.3, 7),
                                        [&](double t) {
                                          Eigen::VectorXd q = stand;
                                          q[elbow] = upper - 0.05 + t;
                                          return test::FixturePose{X_WB, q};
                                        }),
                 boxAt(0.4, 0.05, 0.15),
                 {}});
  Job threaded = out.front();
  threaded.options.threads = 2;
  out.push_back(threaded);
  return out;
}

void expectSameReport(const VerificationReport& a, const VerificationReport& b) {
  EXPECT_EQ(a.verdict, b.verdict);
  EXPECT_EQ(a.summary, b.summary);
  EXPECT_EQ(a.certified_fraction, b.certified_fraction);
  EXPECT_EQ(a.samples, b.samples);
  ASSERT_EQ(a.pairs.size(), b.pairs.size());
  for (std::size_t i = 0; i < a.pairs.size(); ++i) {
    const PairResult &p = a.pairs[i], &q = b.pairs[i];
    SCOPED_TRACE(p.a + " / " + p.b);
    EXPECT_EQ(p.a, q.a);
    EXPECT_EQ(p.b, q.b);
    EXPECT_EQ(p.min_distance, q.min_distance);
    EXPECT_EQ(p.t_min, q.t_min);
    EXPECT_EQ(p.certified_lower_bound, q.certified_lower_bound);
    EXPECT_EQ(p.certified_fraction, q.certified_fraction);
    EXPECT_EQ(p.queries, q.queries);
    EXPECT_EQ(p.violated, q.violated);
    EXPECT_EQ(p.undecided, q.undecided);
  }
  ASSERT_EQ(a.violations.size(), b.violations.size());
  for (std::size_t i = 0; i < a.violations.size(); ++i) {
    EXPECT_EQ(a.violations[i].kind, b.violations[i].kind);
    EXPECT_EQ(a.violations[i].a, b.violations[i].a);
    EXPECT_EQ(a.violations[i].b, b.violations[i].b);
    EXPECT_EQ(a.violations[i].t, b.violations[i].t);
  }
  EXPECT_EQ(a.undecided.size(), b.undecided.size());
}

TEST(ConcurrentVerify, ParallelReportsEqualSequentialOnOneSharedModel) {
  const std::optional<test::TestRobot> robot = test::loadBundledHrp2();
  ASSERT_TRUE(robot) << "bundled HRP-2 missing";
  const std::vector<Job> work = jobs(*robot);
  std::vector<VerificationReport> sequential;
  for (const Job& j : work)
    sequential.push_back(verify(j.plan, robot->model, robot->profile, j.scene, j.options));
  // The outcomes differ, so a mix-up between threads would show.
  EXPECT_EQ(sequential[0].verdict, Verdict::CertifiedSafe) << sequential[0].summary;
  EXPECT_EQ(sequential[1].verdict, Verdict::Unsafe) << sequential[1].summary;
  EXPECT_EQ(sequential[3].verdict, Verdict::Unsafe) << sequential[3].summary;

  // Two rounds of every job at once, all threads reading the same model and profile.
  const std::size_t n = 2 * work.size();
  std::vector<VerificationReport> parallel(n);
  std::vector<std::string> errors(n);
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < n; ++i)
    threads.emplace_back([&, i] {
      const Job& j = work[i % work.size()];
      try {
        parallel[i] = verify(j.plan, robot->model, robot->profile, j.scene, j.options);
      } catch (const std::exception& e) {
        errors[i] = e.what();
      }
    });
  for (std::thread& t : threads) t.join();
  for (std::size_t i = 0; i < n; ++i) {
    SCOPED_TRACE("job " + std::to_string(i % work.size()) + ", thread " + std::to_string(i));
    EXPECT_EQ(errors[i], "");
    expectSameReport(parallel[i], sequential[i % work.size()]);
  }
}

}  // namespace
}  // namespace clearstep
