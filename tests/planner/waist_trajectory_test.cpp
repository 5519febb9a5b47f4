// Waist trajectories: equal-ratio points (closed form), the single-support waist at the foot's
// knots, and the p0 variant's two quartics (10 conditions on random inputs, a closed form,
// symmetry, independent global-time solution).
#include <clearstep/planner/waist_trajectory.h>

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include <array>
#include <cmath>
#include <random>
#include <stdexcept>

namespace clearstep {
namespace {

TEST(EqualRatioWaistPoints, SegmentRatiosEqualTheFoots) {
  // Foot chords 5, 5, 10 (ratios 1 : 1 : 2): p2, p3 at 1/4 and 1/2 of p1 -> p4.
  const std::array<Eigen::Vector2d, 4> foot{Eigen::Vector2d(0, 0), Eigen::Vector2d(3, 4),
                                            Eigen::Vector2d(3, 9), Eigen::Vector2d(9, 17)};
  const Eigen::Vector3d p1(0.0, -0.1, 0.6), p4(0.2, -0.1, 0.6);
  const auto p = equalRatioWaistPoints(p1, p4, foot);
  EXPECT_EQ(p[0], p1);
  EXPECT_EQ(p[3], p4);
  EXPECT_NEAR((p[1] - Eigen::Vector3d(0.05, -0.1, 0.6)).norm(), 0, 1e-15);
  EXPECT_NEAR((p[2] - Eigen::Vector3d(0.10, -0.1, 0.6)).norm(), 0, 1e-15);
  // Invariant on a random foot polyline: |p1p2| : |p2p3| : |p3p4| = |f1f2| : |f2f3| : |f3f4|.
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 20; ++trial) {
    std::array<Eigen::Vector2d, 4> f;
    for (auto& x : f) x = Eigen::Vector2d(u(rng), u(rng));
    const Eigen::Vector3d a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng));
    const auto q = equalRatioWaistPoints(a, b, f);
    const double L = (f[1] - f[0]).norm() + (f[2] - f[1]).norm() + (f[3] - f[2]).norm();
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR((q[i + 1] - q[i]).norm() / (b - a).norm(), (f[i + 1] - f[i]).norm() / L, 1e-12);
    }
  }
  // Waist standing still: all four equal.
  const auto still = equalRatioWaistPoints(p1, p1, foot);
  for (const auto& x : still) EXPECT_EQ(x, p1);
  auto bad = foot;
  bad[1] = bad[0];
  EXPECT_THROW(equalRatioWaistPoints(p1, p4, bad), std::invalid_argument);
  EXPECT_THROW(equalRatioWaistPoints(Eigen::Vector3d(NAN, 0, 0), p4, foot), std::invalid_argument);
}

TEST(EqualRatioWaistTrajectory, UsesTheFootKnotsAndMovesInXOnly) {
  const std::array<SagittalPose, 4> f{SagittalPose{0, 0.105, 0}, SagittalPose{0.10, 0.26, -0.1},
                                      SagittalPose{0.42, 0.26, 0.15}, SagittalPose{0.45, 0.105, 0}};
  const FootTrajectory foot = makeFootTrajectory(f, 0.5, 3.0);
  const Eigen::Vector3d p1(0.0, -0.095, 0.59), p4(0.16, -0.095, 0.59);
  const WaistTrajectory w = makeEqualRatioWaistTrajectory(p1, p4, foot);
  ASSERT_EQ(w.knots.size(), 4u);
  ASSERT_EQ(w.control_points.size(), 4u);
  const auto expected = equalRatioWaistPoints(p1, p4, controlPolylineXZ(f));
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(w.knots[i], foot.knots[i]);
    EXPECT_EQ(w.x.knots()[i], foot.knots[i]);
    EXPECT_NEAR((w.at(foot.knots[i]) - expected[i]).norm(), 0, 1e-12);
  }
  for (int i = 0; i <= 100; ++i) {
    const double t = 0.5 + 3.0 * i / 100.0;
    EXPECT_NEAR(w.at(t).y(), -0.095, 1e-14);
    EXPECT_NEAR(w.at(t).z(), 0.59, 1e-14);
  }
  EXPECT_NEAR(w.at(0.5, 1).norm(), 0, 1e-9);
  EXPECT_NEAR(w.at(3.5, 2).norm(), 0, 1e-9);
  EXPECT_EQ(w.startTime(), 0.5);
  EXPECT_EQ(w.endTime(), 3.5);
}

TEST(EqualRatioWaistTrajectory, ZLiftRaisesThePointsAndLeavesXAndYAlone) {
  const std::array<SagittalPose, 4> f{SagittalPose{0, 0.105, 0}, SagittalPose{0.10, 0.26, -0.1},
                                      SagittalPose{0.42, 0.26, 0.15}, SagittalPose{0.45, 0.105, 0}};
  const FootTrajectory foot = makeFootTrajectory(f, 0.5, 3.0);
  const Eigen::Vector3d p1(0.0, -0.095, 0.59), p4(0.16, -0.095, 0.59);
  const std::array<double, 4> lift{0.0, 0.06, 0.06, 0.06};  // the Phase 3 form
  const WaistTrajectory flat = makeEqualRatioWaistTrajectory(p1, p4, foot);
  const WaistTrajectory w = makeEqualRatioWaistTrajectory(p1, p4, foot, lift);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(w.control_points[i].z(), 0.59 + lift[i], 1e-15);
    EXPECT_NEAR(w.at(foot.knots[i]).z(), 0.59 + lift[i], 1e-12);
  }
  double z_prev = 0.59;
  for (int i = 0; i <= 300; ++i) {
    const double t = 0.5 + 3.0 * i / 300.0;
    // Oracle: the flat trajectory's x and y; z stays within [0.59, 0.59 + lift] up to the
    // fit's overshoot and never falls below the waist line.
    EXPECT_NEAR(w.at(t).x(), flat.at(t).x(), 1e-14);
    EXPECT_NEAR(w.at(t).y(), flat.at(t).y(), 1e-14);
    EXPECT_GE(w.at(t).z(), 0.59 - 1e-12);
    z_prev = std::max(z_prev, w.at(t).z());
  }
  EXPECT_GT(z_prev, 0.59 + 0.05);
  EXPECT_NEAR(w.at(0.5, 1).norm(), 0, 1e-9);
  EXPECT_NEAR(w.at(3.5, 1).norm(), 0, 1e-9);
  EXPECT_THROW(makeEqualRatioWaistTrajectory(p1, p4, foot, {0.0, NAN, 0.0, 0.0}),
               std::invalid_argument);
}

/** The 10 conditions of the two-quartic curve. */
void expectTenConditions(const PiecewisePolynomial& f, const std::array<double, 3>& c,
                         const std::array<double, 3>& t, double tol) {
  ASSERT_EQ(f.numPieces(), 2u);
  const auto& p = f.pieces();
  EXPECT_LE(p[0].degree(), 4);
  EXPECT_LE(p[1].degree(), 4);
  const double h0 = t[1] - t[0], h1 = t[2] - t[1];
  double s = 1;
  for (int k = 1; k <= 2; ++k) {
    s = std::max({s, std::abs(p[0].derivativeValue(h0, k)), std::abs(p[1].derivativeValue(0, k))});
  }
  EXPECT_NEAR(p[0].value(0), c[0], tol);
  EXPECT_NEAR(p[0].value(h0), c[1], tol);
  EXPECT_NEAR(p[1].value(0), c[1], tol);
  EXPECT_NEAR(p[1].value(h1), c[2], tol);
  for (int k = 1; k <= 2; ++k) {
    EXPECT_NEAR(p[0].derivativeValue(h0, k), p[1].derivativeValue(0, k), tol * s) << "C" << k;
    EXPECT_NEAR(p[0].derivativeValue(0, k), 0, tol * s) << "start, derivative " << k;
    EXPECT_NEAR(p[1].derivativeValue(h1, k), 0, tol * s) << "end, derivative " << k;
  }
}

TEST(FitTwoQuartics, MeetsTheTenConditionsOnRandomInputs) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> value(-1, 1), start(-5, 5), gap(0.05, 3);
  for (int trial = 0; trial < 500; ++trial) {
    const std::array<double, 3> c{value(rng), value(rng), value(rng)};
    std::array<double, 3> t{start(rng), 0, 0};
    t[1] = t[0] + gap(rng);
    t[2] = t[1] + gap(rng);
    SCOPED_TRACE(testing::Message() << "trial " << trial);
    expectTenConditions(fitTwoQuartics(c, t), c, t, 1e-9);
  }
}

TEST(FitTwoQuartics, MatchesAClosedForm) {
  // Values (0, 1/2, 1) at knots (0, 1/2, 1): antisymmetric about (1/2, 1/2), so F''(1/2) = 0.
  // Resting at 0, piece 1 is d t^3 + e t^4 with
  //   F(1/2) = d/8 + e/16 = 1/2 and F''(1/2) = 3 d + 3 e = 0,
  // so e = -d, d/16 = 1/2: d = 8, e = -8, and F'(1/2) = 24/4 - 32/8 = 2.
  const PiecewisePolynomial f = fitTwoQuartics({0, 0.5, 1}, {0, 0.5, 1});
  for (int i = 0; i <= 100; ++i) {
    const double t = i / 100.0;
    const double expected = t < 0.5 ? 8 * std::pow(t, 3) - 8 * std::pow(t, 4)
                                    : 1 - (8 * std::pow(1 - t, 3) - 8 * std::pow(1 - t, 4));
    EXPECT_NEAR(f.value(t), expected, 1e-12) << "t " << t;
  }
  EXPECT_NEAR(f.derivativeValue(0.5, 1), 2.0, 1e-12);
}

TEST(FitTwoQuartics, SymmetricRaiseIsSymmetricAndPeaksAtP0) {
  // Equal ends and a raised middle at the middle time: F(t) = F(2 t_mid - t), max at p0.
  const PiecewisePolynomial f = fitTwoQuartics({0.54, 0.56, 0.54}, {2, 3, 4});
  for (int i = 0; i <= 50; ++i) {
    const double tau = i / 50.0;
    EXPECT_NEAR(f.value(3 - tau), f.value(3 + tau), 1e-13);
  }
  const Extrema e = f.extrema(2, 4);
  EXPECT_NEAR(e.max, 0.56, 1e-13);
  EXPECT_NEAR(e.t_max, 3.0, 1e-7);
  EXPECT_NEAR(e.min, 0.54, 1e-13);
}

TEST(FitTwoQuartics, AgreesWithAGlobalTimeSolution) {
  // Independent implementation: monomials in global t on [0, 1], QR.
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> value(-1, 1), mid(0.15, 0.85);
  for (int trial = 0; trial < 100; ++trial) {
    const std::array<double, 3> c{value(rng), value(rng), value(rng)};
    const std::array<double, 3> t{0, mid(rng), 1};
    auto basis = [](int k, int r, double x) {
      if (r > k) return 0.0;
      double f = 1;
      for (int j = 0; j < r; ++j) f *= k - j;
      return f * std::pow(x, k - r);
    };
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(10, 10);
    Eigen::VectorXd b = Eigen::VectorXd::Zero(10);
    for (int k = 0; k <= 4; ++k) {
      A(0, k) = basis(k, 0, t[0]);
      A(1, k) = basis(k, 0, t[1]);
      A(2, 5 + k) = basis(k, 0, t[1]);
      A(3, 5 + k) = basis(k, 0, t[2]);
      A(4, k) = basis(k, 1, t[1]);
      A(4, 5 + k) = -basis(k, 1, t[1]);
      A(5, k) = basis(k, 2, t[1]);
      A(5, 5 + k) = -basis(k, 2, t[1]);
      A(6, k) = basis(k, 1, t[0]);
      A(7, k) = basis(k, 2, t[0]);
      A(8, 5 + k) = basis(k, 1, t[2]);
      A(9, 5 + k) = basis(k, 2, t[2]);
    }
    b << c[0], c[1], c[1], c[2], 0, 0, 0, 0, 0, 0;
    const Eigen::VectorXd x = A.householderQr().solve(b);
    const PiecewisePolynomial f = fitTwoQuartics(c, t);
    for (int i = 0; i <= 40; ++i) {
      const double at = i / 40.0;
      const int o = at < t[1] ? 0 : 5;
      double v = 0;
      for (int k = 0; k <= 4; ++k) v += x(o + k) * std::pow(at, k);
      EXPECT_NEAR(f.value(at), v, 1e-9) << "trial " << trial << " t " << at;
    }
  }
}

TEST(P0WaistTrajectory, ThreePointsRaisedMidpointAndOptions) {
  const Eigen::Vector3d p4(0.16, -0.095, 0.54), p1p(0.30, 0.095, 0.54);
  const Eigen::Vector3d p0 = raisedMidpoint(p4, p1p, 0.015);
  EXPECT_NEAR((p0 - Eigen::Vector3d(0.23, 0.0, 0.555)).norm(), 0, 1e-15);
  const WaistTrajectory w = makeP0WaistTrajectory(p4, p0, p1p, 3.0, 2.0);
  ASSERT_EQ(w.knots.size(), 3u);
  EXPECT_EQ(w.knots[0], 3.0);
  EXPECT_EQ(w.knots[1], 4.0);  // p0_time_fraction 0.5
  EXPECT_EQ(w.knots[2], 5.0);
  EXPECT_NEAR((w.at(3.0) - p4).norm(), 0, 1e-12);
  EXPECT_NEAR((w.at(4.0) - p0).norm(), 0, 1e-12);
  EXPECT_NEAR((w.at(5.0) - p1p).norm(), 0, 1e-12);
  for (int k = 1; k <= 2; ++k) {
    EXPECT_NEAR(w.at(3.0, k).norm(), 0, 1e-9);
    EXPECT_NEAR(w.at(5.0, k).norm(), 0, 1e-9);
  }
  // Each coordinate is fitTwoQuartics of its values.
  const PiecewisePolynomial y = fitTwoQuartics({p4.y(), p0.y(), p1p.y()}, {3, 4, 5});
  EXPECT_EQ(w.y.value(3.7), y.value(3.7));
  P0WaistOptions opt;
  opt.p0_time_fraction = 0.25;
  EXPECT_EQ(makeP0WaistTrajectory(p4, p0, p1p, 3.0, 2.0, opt).knots[1], 3.5);
  opt.p0_time_fraction = 1.0;
  EXPECT_THROW(makeP0WaistTrajectory(p4, p0, p1p, 3.0, 2.0, opt), std::invalid_argument);
  EXPECT_THROW(makeP0WaistTrajectory(p4, p0, p1p, 3.0, 0.0), std::invalid_argument);
  EXPECT_THROW(makeP0WaistTrajectory(p4, Eigen::Vector3d(0, NAN, 0), p1p, 3.0, 1.0),
               std::invalid_argument);
  EXPECT_THROW(fitTwoQuartics({0, 1, 2}, {0, 0, 1}), std::invalid_argument);
  EXPECT_THROW(raisedMidpoint(p4, p1p, NAN), std::invalid_argument);
}

TEST(LiftFollowingAnkle, RisesWithTheAnkleThenHoldsTheLiftC2) {
  // The rear foot of the 50 x 150 mm plan's Phase 3, roughly: f2 high and close behind.
  const std::array<SagittalPose, 4> f{SagittalPose{0, 0.105, 0}, SagittalPose{0.15, 0.335, 0.47},
                                      SagittalPose{0.39, 0.306, -0.23},
                                      SagittalPose{0.41, 0.105, 0}};
  const FootTrajectory foot = makeFootTrajectory(f, 6.5, 3.0);
  const double z0 = 0.59, lift = 0.06;
  const auto z = liftFollowingAnkle(foot.z, z0, lift, foot.endTime());
  ASSERT_TRUE(z.has_value());
  const auto& k = z->knots();
  ASSERT_EQ(k.size(), 4u);
  EXPECT_EQ(k.front(), foot.startTime());
  EXPECT_EQ(k.back(), foot.endTime());
  // The follow piece is the ankle's own rise, exactly; it ends at half the lift.
  for (double t = k[0]; t <= k[1]; t += 0.001)
    EXPECT_NEAR(z->value(t) - z0, foot.z.value(t) - 0.105, 1e-12) << t;
  EXPECT_NEAR(z->value(k[1]) - z0, 0.5 * lift, 1e-9);
  // C2 at both interior knots (one-sided derivatives from the two pieces agree).
  for (std::size_t j = 1; j <= 2; ++j) {
    const Polynomial& left = z->pieces()[j - 1];
    const Polynomial& right = z->pieces()[j];
    const double h = k[j] - k[j - 1];
    for (int d = 0; d <= 2; ++d)
      EXPECT_NEAR(left.derivativeValue(h, d), right.derivativeValue(0.0, d), 1e-8)
          << "knot " << j << ", derivative " << d;
  }
  // Then the full lift, held to the end; never above it, never falling, never above the
  // ankle's rise (1 ms samples, stricter than the construction's 101 points per blend).
  EXPECT_NEAR(z->value(k[2]) - z0, lift, 1e-12);
  EXPECT_NEAR(z->value(foot.endTime()) - z0, lift, 1e-12);
  double last = -1;
  for (double t = k[0]; t <= foot.endTime(); t += 0.001) {
    const double L = z->value(t) - z0;
    EXPECT_GE(L, last - 1e-12) << t;
    EXPECT_LE(L, lift + 1e-12) << t;
    if (t <= k[2]) {
      EXPECT_LE(L, foot.z.value(t) - 0.105 + 1e-9) << t;
    }
    last = L;
  }
  // Earlier than the equal-ratio spline through (0, lift, lift, lift), which is the point: half
  // a second into the phase the hip is higher.
  const WaistTrajectory spline = makeEqualRatioWaistTrajectory(
      Eigen::Vector3d(0.33, 0, z0), Eigen::Vector3d(0.41, 0, z0), foot, {0.0, lift, lift, lift});
  EXPECT_GT(z->value(7.0), spline.z.value(7.0) + 0.005);
}

TEST(LiftFollowingAnkle, NoFitAndBadInputs) {
  const std::array<SagittalPose, 4> f{SagittalPose{0, 0.105, 0}, SagittalPose{0.15, 0.2, 0.1},
                                      SagittalPose{0.39, 0.2, -0.1}, SagittalPose{0.41, 0.105, 0}};
  const FootTrajectory foot = makeFootTrajectory(f, 0.0, 3.0);
  // The ankle rises 95 mm on its first piece: a lift of 0.25 m (half of it 125 mm) has no fit.
  EXPECT_FALSE(liftFollowingAnkle(foot.z, 0.6, 0.25, foot.endTime()).has_value());
  EXPECT_TRUE(liftFollowingAnkle(foot.z, 0.6, 0.05, foot.endTime()).has_value());
  EXPECT_THROW(liftFollowingAnkle(foot.z, 0.6, 0.0, foot.endTime()), std::invalid_argument);
  EXPECT_THROW(liftFollowingAnkle(foot.z, 0.6, NAN, foot.endTime()), std::invalid_argument);
  EXPECT_THROW(liftFollowingAnkle(foot.z, 0.6, 0.05, foot.startTime()), std::invalid_argument);
}

}  // namespace
}  // namespace clearstep
