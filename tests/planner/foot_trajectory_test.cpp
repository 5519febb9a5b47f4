// The eq. (4) quartic-cubic-quartic curve: its 14 conditions on random inputs, a closed form,
// an independent implementation (the paper's global-time monomials), metamorphic moves
// (constant, shift, linearity, time scaling and reversal), chord-length knots and the
// FootTrajectory built from them.
#include <clearstep/planner/foot_trajectory.h>

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include <array>
#include <cmath>
#include <random>
#include <stdexcept>
#include <thread>

namespace clearstep {
namespace {

using Values = std::array<double, 4>;

/** Max |value| of the first and second derivative of piece i at both of its ends. */
double derivativeScale(const PiecewisePolynomial& f) {
  double s = 1;
  for (std::size_t i = 0; i < f.numPieces(); ++i) {
    const double h = f.knots()[i + 1] - f.knots()[i];
    for (int k = 1; k <= 2; ++k) {
      s = std::max({s, std::abs(f.pieces()[i].derivativeValue(0, k)),
                    std::abs(f.pieces()[i].derivativeValue(h, k))});
    }
  }
  return s;
}

/** Checks the 14 conditions of eq. (4) piece by piece; positions to `tol`, derivatives to
 *  tol relative to the curve's derivative scale. */
void expectFourteenConditions(const PiecewisePolynomial& f, const Values& c, const Values& t,
                              double tol) {
  ASSERT_EQ(f.numPieces(), 3u);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(f.knots()[i], t[i]);
  const auto& p = f.pieces();
  EXPECT_LE(p[0].degree(), 4);
  EXPECT_LE(p[1].degree(), 3);  // e2 = 0
  EXPECT_LE(p[2].degree(), 4);
  const double h[3] = {t[1] - t[0], t[2] - t[1], t[3] - t[2]};
  // (6) positions at both ends of each piece.
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(p[i].value(0), c[i], tol) << "piece " << i << " start";
    EXPECT_NEAR(p[i].value(h[i]), c[i + 1], tol) << "piece " << i << " end";
  }
  const double s = derivativeScale(f);
  // (4) C1 and C2 at t2 and t3.
  for (int j = 1; j <= 2; ++j) {
    for (int k = 1; k <= 2; ++k) {
      EXPECT_NEAR(p[j - 1].derivativeValue(h[j - 1], k), p[j].derivativeValue(0, k), tol * s)
          << "C" << k << " at t" << j + 1;
    }
  }
  // (4) rest at t1 and t4.
  for (int k = 1; k <= 2; ++k) {
    EXPECT_NEAR(p[0].derivativeValue(0, k), 0.0, tol * s) << "derivative " << k << " at t1";
    EXPECT_NEAR(p[2].derivativeValue(h[2], k), 0.0, tol * s) << "derivative " << k << " at t4";
  }
}

struct RandomCase {
  Values c, t;
};

RandomCase randomCase(std::mt19937& rng) {
  std::uniform_real_distribution<double> value(-1.0, 1.0), start(-5.0, 5.0), gap(0.05, 2.0);
  RandomCase r;
  for (double& x : r.c) x = value(rng);
  r.t[0] = start(rng);
  for (int i = 1; i < 4; ++i) r.t[i] = r.t[i - 1] + gap(rng);
  return r;
}

TEST(FitQuarticCubicQuartic, MeetsTheFourteenConditionsOnRandomInputs) {
  std::mt19937 rng(2005);
  for (int trial = 0; trial < 500; ++trial) {
    const RandomCase r = randomCase(rng);
    SCOPED_TRACE(testing::Message() << "trial " << trial);
    expectFourteenConditions(fitQuarticCubicQuartic(r.c, r.t), r.c, r.t, 1e-9);
  }
}

TEST(FitQuarticCubicQuartic, ACachedFactorizationGivesTheFreshFit) {
  // Independent computation: the fit factorizes its matrix once per knot set and thread. A fit
  // made after others on the same and on different knots must equal, bit for bit, the same
  // fit in a new thread (an empty cache): a cache that ignored the knots would hand it b's.
  std::mt19937 rng(17);
  for (int trial = 0; trial < 50; ++trial) {
    const RandomCase a = randomCase(rng), b = randomCase(rng);
    Values c2 = a.c;
    for (double& x : c2) x = -0.5 * x + 0.25;
    fitQuarticCubicQuartic(a.c, a.t);
    fitQuarticCubicQuartic(b.c, b.t);
    const PiecewisePolynomial warm = fitQuarticCubicQuartic(c2, a.t);
    PiecewisePolynomial cold;
    std::thread([&] { cold = fitQuarticCubicQuartic(c2, a.t); }).join();
    ASSERT_EQ(warm.numPieces(), cold.numPieces());
    for (std::size_t i = 0; i < warm.numPieces(); ++i) {
      const auto w = warm.pieces()[i].coefficients(), c = cold.pieces()[i].coefficients();
      ASSERT_EQ(w.size(), c.size());
      for (std::size_t k = 0; k < w.size(); ++k) EXPECT_EQ(w[k], c[k]) << trial << " " << i;
    }
  }
}

TEST(FitQuarticCubicQuartic, MatchesAClosedForm) {
  // Values (0, 1/4, 3/4, 1) at knots (0, 1/4, 3/4, 1): symmetric under t -> 1 - t, F -> 1 - F,
  // so the cubic is 1/2 + b u + d u^3 (u = t - 1/2) and, resting at 0, piece 1 is
  // d1 t^3 + e1 t^4. The four remaining conditions at t = 1/4 (u = -1/4):
  //   cubic = 1/4:      1/2 - b/4 - d/64 = 1/4          -> b = 1 - d/16
  //   piece 1 = 1/4:    d1/64 + e1/256 = 1/4            -> 4 d1 + e1 = 64
  //   C2:               6 d1/4 + 12 e1/16 = 6 d (-1/4)  -> e1 = -2 d - 2 d1
  //   C1:               3 d1/16 + 4 e1/64 = b + 3 d/16  -> 3 d1 + e1 = 16 b + 3 d
  // give d1 = 32 + d and d1 = 16 + 4 d, so d = 16/3, d1 = 112/3, e1 = -256/3, b = 2/3.
  const PiecewisePolynomial f = fitQuarticCubicQuartic({0, 0.25, 0.75, 1}, {0, 0.25, 0.75, 1});
  auto piece1 = [](double t) { return 112.0 / 3 * t * t * t - 256.0 / 3 * t * t * t * t; };
  auto cubic = [](double t) {
    const double u = t - 0.5;
    return 0.5 + 2.0 / 3 * u + 16.0 / 3 * u * u * u;
  };
  for (int i = 0; i <= 100; ++i) {
    const double t = i / 100.0;
    double expected;
    if (t < 0.25) {
      expected = piece1(t);
    } else if (t < 0.75) {
      expected = cubic(t);
    } else {
      expected = 1 - piece1(1 - t);
    }
    EXPECT_NEAR(f.value(t), expected, 1e-12) << "t " << t;
  }
}

/** Independent implementation: the paper's form, F_i(t) = a_i + b_i t + ... + e_i t^4 in the
 *  global time, e2 = 0, 14 equations solved by Householder QR. Returns F at t. */
double globalTimeReference(const Values& c, const Values& t, double at) {
  // Unknowns: piece 0 coefficients 0..4, piece 1 coefficients 5..8, piece 2 coefficients 9..13.
  const int offset[3] = {0, 5, 9};
  const int degree[3] = {4, 3, 4};
  auto basis = [](int k, int r, double x) {
    if (r > k) return 0.0;
    double f = 1;
    for (int j = 0; j < r; ++j) f *= k - j;
    return f * std::pow(x, k - r);
  };
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(14, 14);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(14);
  int row = 0;
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k <= degree[i]; ++k) {
      A(row, offset[i] + k) = basis(k, 0, t[i]);
      A(row + 1, offset[i] + k) = basis(k, 0, t[i + 1]);
    }
    b(row) = c[i];
    b(row + 1) = c[i + 1];
    row += 2;
  }
  for (int j = 1; j <= 2; ++j) {
    for (int r = 1; r <= 2; ++r) {
      for (int k = 0; k <= degree[j - 1]; ++k) A(row, offset[j - 1] + k) = basis(k, r, t[j]);
      for (int k = 0; k <= degree[j]; ++k) A(row, offset[j] + k) -= basis(k, r, t[j]);
      ++row;
    }
  }
  for (int r = 1; r <= 2; ++r) {
    for (int k = 0; k <= 4; ++k) A(row, k) = basis(k, r, t[0]);
    ++row;
    for (int k = 0; k <= 4; ++k) A(row, 9 + k) = basis(k, r, t[3]);
    ++row;
  }
  const Eigen::VectorXd x = A.householderQr().solve(b);
  const int piece = at < t[1] ? 0 : (at < t[2] ? 1 : 2);
  double v = 0;
  for (int k = 0; k <= degree[piece]; ++k) v += x(offset[piece] + k) * std::pow(at, k);
  return v;
}

TEST(FitQuarticCubicQuartic, AgreesWithThePapersGlobalTimeForm) {
  // The paper's normalised time t in [0, 1]: random interior knots, random values.
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> value(-1.0, 1.0), knot(0.1, 0.9);
  for (int trial = 0; trial < 100; ++trial) {
    Values c, t{0, knot(rng), knot(rng), 1};
    if (t[1] > t[2]) std::swap(t[1], t[2]);
    if (t[2] - t[1] < 0.05) continue;
    for (double& x : c) x = value(rng);
    const PiecewisePolynomial f = fitQuarticCubicQuartic(c, t);
    for (int i = 0; i <= 50; ++i) {
      const double at = i / 50.0;
      EXPECT_NEAR(f.value(at), globalTimeReference(c, t, at), 1e-8)
          << "trial " << trial << " t " << at;
    }
  }
}

TEST(FitQuarticCubicQuartic, ConstantInputGivesConstantTrajectory) {
  const PiecewisePolynomial f = fitQuarticCubicQuartic({0.7, 0.7, 0.7, 0.7}, {1, 1.3, 2.9, 3.1});
  for (int i = 0; i <= 200; ++i) {
    const double t = 1 + 2.1 * i / 200.0;
    EXPECT_NEAR(f.value(t), 0.7, 1e-14);
    EXPECT_NEAR(f.derivativeValue(t, 1), 0.0, 1e-12);
  }
}

TEST(FitQuarticCubicQuartic, MetamorphicShiftScaleTimeAndReversal) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    const RandomCase r = randomCase(rng);
    const RandomCase q = randomCase(rng);
    const PiecewisePolynomial f = fitQuarticCubicQuartic(r.c, r.t);
    // Shift: c + k gives F + k.
    const double k = 3.25;
    Values shifted = r.c;
    for (double& x : shifted) x += k;
    const PiecewisePolynomial g = fitQuarticCubicQuartic(shifted, r.t);
    // Linearity: a c + b d gives a F + b G.
    const double a = -1.5, b = 0.75;
    const PiecewisePolynomial fq = fitQuarticCubicQuartic(q.c, r.t);
    Values mixed;
    for (int i = 0; i < 4; ++i) mixed[i] = a * r.c[i] + b * q.c[i];
    const PiecewisePolynomial m = fitQuarticCubicQuartic(mixed, r.t);
    // Time: knots t' = t0' + s (t - t0) give F'(t0' + s tau) = F(t0 + tau), the k-th derivative
    // divided by s^k.
    const double s = 2.5, t0p = -1.0;
    Values scaled;
    for (int i = 0; i < 4; ++i) scaled[i] = t0p + s * (r.t[i] - r.t[0]);
    const PiecewisePolynomial fs = fitQuarticCubicQuartic(r.c, scaled);
    // Reversal: reversed values at mirrored knots give F(t0 + t3 - t).
    const Values rv{r.c[3], r.c[2], r.c[1], r.c[0]};
    const double T = r.t[0] + r.t[3];
    const Values rt{T - r.t[3], T - r.t[2], T - r.t[1], T - r.t[0]};
    const PiecewisePolynomial fr = fitQuarticCubicQuartic(rv, rt);
    for (int i = 0; i <= 100; ++i) {
      const double tau = (r.t[3] - r.t[0]) * i / 100.0;
      const double t = r.t[0] + tau;
      EXPECT_NEAR(g.value(t), f.value(t) + k, 1e-11);
      EXPECT_NEAR(m.value(t), a * f.value(t) + b * fq.value(t), 1e-10);
      EXPECT_NEAR(fs.value(t0p + s * tau), f.value(t), 1e-10);
      EXPECT_NEAR(fs.derivativeValue(t0p + s * tau, 1) * s, f.derivativeValue(t, 1),
                  1e-9 * derivativeScale(f));
      EXPECT_NEAR(fs.derivativeValue(t0p + s * tau, 2) * s * s, f.derivativeValue(t, 2),
                  1e-9 * derivativeScale(f));
      EXPECT_NEAR(fr.value(T - t), f.value(t), 1e-10);
    }
  }
}

TEST(FitQuarticCubicQuartic, RejectsBadInput) {
  EXPECT_THROW(fitQuarticCubicQuartic({0, std::nan(""), 1, 2}, {0, 1, 2, 3}),
               std::invalid_argument);
  EXPECT_THROW(fitQuarticCubicQuartic({0, 1, 1, 2}, {0, 1, 1, 3}), std::invalid_argument);
  EXPECT_THROW(fitQuarticCubicQuartic({0, 1, 1, 2}, {0, 2, 1, 3}), std::invalid_argument);
  EXPECT_THROW(fitQuarticCubicQuartic({0, 1, 1, 2}, {0, 1, 2, HUGE_VAL}), std::invalid_argument);
  try {
    fitQuarticCubicQuartic({0, 1, 1, 2}, {0, 2, 1, 3});
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("fitQuarticCubicQuartic(): "), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("[0, 2, 1, 3]"), std::string::npos) << e.what();
  }
}

TEST(ChordLengthKnots, FractionsOfThePolyline) {
  // Chords 5 (3-4-5), 5 (straight up) and 10 (6-8-10): fractions 0, 1/4, 1/2, 1.
  const std::array<Eigen::Vector2d, 4> p{Eigen::Vector2d(0, 0), Eigen::Vector2d(3, 4),
                                         Eigen::Vector2d(3, 9), Eigen::Vector2d(9, 17)};
  const auto t = chordLengthKnots(p, 2.0, 4.0);
  EXPECT_EQ(t[0], 2.0);
  EXPECT_DOUBLE_EQ(t[1], 3.0);
  EXPECT_DOUBLE_EQ(t[2], 4.0);
  EXPECT_EQ(t[3], 6.0);
  auto coincident = p;
  coincident[2] = coincident[1];
  EXPECT_THROW(chordLengthKnots(coincident, 0, 1), std::invalid_argument);
  EXPECT_THROW(chordLengthKnots(p, 0, 0), std::invalid_argument);
  EXPECT_THROW(chordLengthKnots(p, 0, -1), std::invalid_argument);
  EXPECT_THROW(chordLengthKnots(p, std::nan(""), 1), std::invalid_argument);
  auto bad = p;
  bad[3].x() = std::nan("");
  EXPECT_THROW(chordLengthKnots(bad, 0, 1), std::invalid_argument);
}

TEST(PolylineKnots, CentripetalAndUniformSpacing) {
  // Chords 5, 5, 10. Centripetal weights sqrt(5), sqrt(5), sqrt(10) = sqrt(5) (1, 1, sqrt(2)):
  // fractions 1 / (2 + sqrt(2)) and 2 / (2 + sqrt(2)). Uniform: 1/3 and 2/3.
  const std::array<Eigen::Vector2d, 4> p{Eigen::Vector2d(0, 0), Eigen::Vector2d(3, 4),
                                         Eigen::Vector2d(3, 9), Eigen::Vector2d(9, 17)};
  const auto c = polylineKnots(p, 0.0, 1.0, KnotSpacing::Centripetal);
  EXPECT_NEAR(c[1], 1 / (2 + std::sqrt(2.0)), 1e-15);
  EXPECT_NEAR(c[2], 2 / (2 + std::sqrt(2.0)), 1e-15);
  EXPECT_EQ(c[3], 1.0);
  const auto u = polylineKnots(p, 1.0, 3.0, KnotSpacing::Uniform);
  EXPECT_NEAR(u[1], 2.0, 1e-15);
  EXPECT_NEAR(u[2], 3.0, 1e-15);
  EXPECT_EQ(u[3], 4.0);
  const auto d = polylineKnots(p, 0.0, 1.0, KnotSpacing::ChordLength);
  EXPECT_EQ(d, chordLengthKnots(p, 0.0, 1.0));
  auto coincident = p;
  coincident[3] = coincident[2];
  EXPECT_THROW(polylineKnots(coincident, 0, 1, KnotSpacing::Uniform), std::invalid_argument);
  // The option reaches the trajectory; the default is chord length.
  std::array<SagittalPose, 4> f;
  for (int i = 0; i < 4; ++i) f[i] = SagittalPose{p[i].x(), p[i].y(), 0.0};
  FootTrajectoryOptions opt;
  EXPECT_EQ(opt.knot_spacing, KnotSpacing::ChordLength);
  EXPECT_EQ(makeFootTrajectory(f, 0.0, 1.0).knots, chordLengthKnots(p, 0.0, 1.0));
  opt.knot_spacing = KnotSpacing::Uniform;
  const FootTrajectory t = makeFootTrajectory(f, 1.0, 3.0, opt);
  EXPECT_EQ(t.knots, u);
  EXPECT_NEAR(t.at(2.0).x, 3.0, 1e-12);
}

TEST(FootTrajectory, PassesThroughItsControlPointsAndRests) {
  // An HRP-2-sized step: f1 = (0, h_f), f4 = (0.45, h_f), interior points over a 0.15 m box.
  const std::array<SagittalPose, 4> f{SagittalPose{0, 0.105, 0}, SagittalPose{0.10, 0.26, -0.1},
                                      SagittalPose{0.44, 0.26, 0.15}, SagittalPose{0.45, 0.105, 0}};
  const FootTrajectory traj = makeFootTrajectory(f, 1.0, 3.0);
  EXPECT_EQ(traj.startTime(), 1.0);
  EXPECT_EQ(traj.endTime(), 4.0);
  const auto knots = chordLengthKnots(controlPolylineXZ(f), 1.0, 3.0);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(traj.knots[i], knots[i]);
    EXPECT_EQ(traj.x.knots()[i], knots[i]);
    EXPECT_EQ(traj.z.knots()[i], knots[i]);
    EXPECT_EQ(traj.alpha.knots()[i], knots[i]);
    const SagittalPose at = traj.at(knots[i]);
    EXPECT_NEAR(at.x, f[i].x, 1e-12);
    EXPECT_NEAR(at.z, f[i].z, 1e-12);
    EXPECT_NEAR(at.alpha, f[i].alpha, 1e-12);
  }
  for (int k = 1; k <= 2; ++k) {
    for (double t : {1.0, 4.0}) {
      const SagittalPose d = traj.at(t, k);
      EXPECT_NEAR(d.x, 0, 1e-9);
      EXPECT_NEAR(d.z, 0, 1e-9);
      EXPECT_NEAR(d.alpha, 0, 1e-9);
    }
  }
  // Held outside the phase.
  EXPECT_EQ(traj.at(0.0).x, traj.at(1.0).x);
  EXPECT_EQ(traj.at(9.0).z, traj.at(4.0).z);
  EXPECT_EQ(traj.at(9.0, 1).x, 0.0);
  // The same as fitting each coordinate directly.
  const PiecewisePolynomial z = fitQuarticCubicQuartic({f[0].z, f[1].z, f[2].z, f[3].z}, knots);
  EXPECT_EQ(traj.z.value(2.2), z.value(2.2));
}

TEST(FootTrajectory, RejectsBadControlPoints) {
  std::array<SagittalPose, 4> f{SagittalPose{0, 0.105, 0}, SagittalPose{0.1, 0.26, 0},
                                SagittalPose{0.44, 0.26, 0}, SagittalPose{0.45, 0.105, 0}};
  EXPECT_THROW(makeFootTrajectory(f, 0, 0), std::invalid_argument);
  auto g = f;
  g[1].alpha = std::nan("");
  EXPECT_THROW(makeFootTrajectory(g, 0, 1), std::invalid_argument);
  g = f;
  g[2] = SagittalPose{g[1].x, g[1].z, 0.3};  // same (x, z), different alpha: zero chord
  EXPECT_THROW(makeFootTrajectory(g, 0, 1), std::invalid_argument);
}

}  // namespace
}  // namespace clearstep
