// Step geometry: eq. (2), eq. (3) and the control-point formulas against values computed by
// hand with the paper's HRP-2 numbers, the toe/heel placement invariant checked with an
// independent rotation, limits of eq. (3), and input validation.
#include <clearstep/planner/step_geometry.h>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

namespace clearstep {
namespace {

// HRP-2 (paper, hrp2.md): d1 = 0.1356, d2 = 0.105, h_f = 0.105; the box w = 0.05, h = 0.15;
// h_max(0.05) = 0.2421 m.
FootGeometry hrp2Foot() {
  FootGeometry f;
  f.toe_length = 0.1356;
  f.heel_length = 0.105;
  f.ankle_height = 0.105;
  return f;
}
Obstacle box() { return Obstacle{0.05, 0.15, 1.0}; }
constexpr double kHmax = 0.2421;

// Hand computation (9 significant digits; the tolerance below covers the rounding):
//   eq. (2), s_vo1 = 0.42, s_vo2 = 0.72 (our choice), lambda = 0.1:
//     s_l = 0.42 + 0.1 (0.72 - 0.42) = 0.42 + 0.03 = 0.45 m
//   r_h = 0.15 / 0.2421 = 0.619578686
//   eq. (3): s_l - w - d1 - d2 = 0.45 - 0.05 - 0.1356 - 0.105 = 0.1594;
//     (1 + r_h) / 2 = 0.809789343;  x_o = 0.1356 + 0.1594 * 0.809789343
//                                       = 0.1356 + 0.129080421 = 0.264680421 m
//   l1 = sqrt(0.1356^2 + 0.105^2) = sqrt(0.01838736 + 0.011025) = sqrt(0.02941236) = 0.171500321
//   phi1 = atan(0.105 / 0.1356) = atan(0.774336283) = 0.658895274 rad (37.75 deg)
//   l2 = sqrt(2 * 0.105^2) = 0.148492424, phi2 = atan(1) = 0.785398163 rad
//   with alpha2 = -0.1, alpha3 = 0.15 rad (our choice) and delta = 0.02 m:
//     phi1 + alpha2 = 0.558895274: cos 0.847841409, sin 0.530249889
//     x2 = 0.264680421 - 0.171500321 * 0.847841409 - 0.02 = 0.264680421 - 0.145405073 - 0.02
//        = 0.099275348 m
//     z2 = 0.15 + 0.171500321 * 0.530249889 + 0.02 = 0.15 + 0.090938026 + 0.02 = 0.260938026 m
//     phi2 - alpha3 = 0.635398163: cos 0.804835451, sin 0.593498017
//     x3 = 0.264680421 + 0.05 + 0.148492424 * 0.804835451 + 0.02
//        = 0.264680421 + 0.05 + 0.119511968 + 0.02 = 0.454192389 m  > x4 = 0.45: clamped to 0.45
//     z3 = 0.15 + 0.148492424 * 0.593498017 + 0.02 = 0.15 + 0.088129959 + 0.02 = 0.258129959 m
//   start points: f2^0 = (0.264680421 - 0.1356, 0.15 + 0.105) = (0.129080421, 0.255),
//                 f3^0 = (0.264680421 + 0.05 + 0.105, 0.255) = (0.419680421, 0.255)
//   a longer step, s_l = 0.6, alpha2 = -0.1, alpha3 = 0:
//     s_l - w - d1 - d2 = 0.3094; x_o = 0.1356 + 0.3094 * 0.809789343 = 0.386148823 m
//     x2 = 0.386148823 - 0.145405073 - 0.02 = 0.220743750 m, z2 = 0.260938026 m (as above)
//     x3 = 0.386148823 + 0.05 + l2 cos(pi/4) (= d2 = 0.105) + 0.02 = 0.561148823 m < 0.6
//     z3 = 0.15 + l2 sin(pi/4) (= h_f = 0.105) + 0.02 = 0.275 m
constexpr double kHand = 2e-9;

TEST(StepGeometry, StepLengthEquationTwo) {
  EXPECT_NEAR(stepLength(0.42, 0.72), 0.45, 1e-15);
  EXPECT_NEAR(stepLength(0.42, 0.72, 0.5), 0.57, 1e-15);  // eq. (1)
  EXPECT_EQ(stepLength(0.42, 0.72, 0.0), 0.42);
  EXPECT_EQ(stepLength(0.42, 0.72, 1.0), 0.72);
  EXPECT_EQ(kDefaultStepLengthLambda, 0.1);
  EXPECT_THROW(stepLength(0.42, 0.72, 1.5), std::invalid_argument);
  EXPECT_THROW(stepLength(0.42, 0.72, std::nan("")), std::invalid_argument);
  EXPECT_THROW(stepLength(-0.42, 0.72), std::invalid_argument);
  EXPECT_THROW(stepLength(0.42, HUGE_VAL), std::invalid_argument);
}

TEST(StepGeometry, HeightRatioAndObstacleDistanceEquationThree) {
  const double r_h = heightRatio(0.15, kHmax);
  EXPECT_NEAR(r_h, 0.619578686, kHand);
  EXPECT_NEAR(obstacleDistance(0.45, 0.05, r_h, hrp2Foot()), 0.264680421, kHand);
  EXPECT_NEAR(obstacleDistance(0.6, 0.05, r_h, hrp2Foot()), 0.386148823, kHand);
  // r_h = 0: the box is centred between the rear toe (x = d1) and the front heel (s_l - d2).
  const double x0 = obstacleDistance(0.45, 0.05, 0.0, hrp2Foot());
  EXPECT_NEAR(x0 + 0.05 / 2, (0.1356 + 0.45 - 0.105) / 2, 1e-15);
  // r_h -> 1: x_o -> s_l - w - d2 (the paper's remark on VO1 / VO2).
  EXPECT_NEAR(obstacleDistance(0.45, 0.05, 1 - 1e-12, hrp2Foot()), 0.45 - 0.05 - 0.105, 1e-12);
  // Monotone in r_h.
  EXPECT_LT(obstacleDistance(0.45, 0.05, 0.2, hrp2Foot()),
            obstacleDistance(0.45, 0.05, 0.3, hrp2Foot()));
}

TEST(StepGeometry, HeightRatioAndObstacleDistanceRejectBadInput) {
  EXPECT_THROW(heightRatio(0.15, 0.0), std::invalid_argument);
  EXPECT_THROW(heightRatio(0.15, -0.2), std::invalid_argument);
  EXPECT_THROW(heightRatio(-0.01, kHmax), std::invalid_argument);
  EXPECT_THROW(heightRatio(std::nan(""), kHmax), std::invalid_argument);
  try {
    heightRatio(0.25, kHmax);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("heightRatio(): ", 0), 0u) << what;
    EXPECT_NE(what.find("0.25"), std::string::npos) << what;
    EXPECT_NE(what.find("0.2421"), std::string::npos) << what;
  }
  EXPECT_THROW(heightRatio(kHmax, kHmax), std::invalid_argument);  // r_h = 1 not allowed
  EXPECT_THROW(obstacleDistance(0.45, 0.05, 1.0, hrp2Foot()), std::invalid_argument);
  EXPECT_THROW(obstacleDistance(0.45, 0.05, -0.1, hrp2Foot()), std::invalid_argument);
  EXPECT_THROW(obstacleDistance(0.45, 0.0, 0.5, hrp2Foot()), std::invalid_argument);
  EXPECT_THROW(obstacleDistance(std::nan(""), 0.05, 0.5, hrp2Foot()), std::invalid_argument);
  // s_l = 0.25 < w + d1 + d2 = 0.2906: the box does not fit between the feet.
  try {
    obstacleDistance(0.25, 0.05, 0.5, hrp2Foot());
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("s_l = 0.25 m"), std::string::npos) << what;
    EXPECT_NE(what.find("w + d1 + d2 = 0.2905"), std::string::npos) << what;
  }
  FootGeometry bad = hrp2Foot();
  bad.heel_length = 0;
  EXPECT_THROW(obstacleDistance(0.45, 0.05, 0.5, bad), std::invalid_argument);
  EXPECT_THROW(validateFootGeometry(FootGeometry{}), std::invalid_argument);
  EXPECT_NO_THROW(validateFootGeometry(hrp2Foot()));
}

TEST(StepGeometry, LeversEndPointsAndStartPoints) {
  const FootLever toe = toeLever(hrp2Foot());
  const FootLever heel = heelLever(hrp2Foot());
  EXPECT_NEAR(toe.length, 0.171500321, kHand);
  EXPECT_NEAR(toe.angle, 0.658895274, kHand);
  EXPECT_NEAR(heel.length, 0.148492424, kHand);
  EXPECT_NEAR(heel.angle, 0.785398163, kHand);
  const SagittalPose f1 = liftOffPoint(hrp2Foot());
  EXPECT_EQ(f1.x, 0.0);
  EXPECT_EQ(f1.z, 0.105);
  EXPECT_EQ(f1.alpha, 0.0);
  const SagittalPose f4 = touchDownPoint(0.45, hrp2Foot());
  EXPECT_EQ(f4.x, 0.45);
  EXPECT_EQ(f4.z, 0.105);
  EXPECT_EQ(f4.alpha, 0.0);
  EXPECT_THROW(touchDownPoint(0.0, hrp2Foot()), std::invalid_argument);
  const InteriorPoints s = startInteriorPoints(0.264680421, box(), hrp2Foot());
  EXPECT_NEAR(s.f2.x, 0.129080421, kHand);
  EXPECT_NEAR(s.f2.z, 0.255, kHand);
  EXPECT_NEAR(s.f3.x, 0.419680421, kHand);
  EXPECT_NEAR(s.f3.z, 0.255, kHand);
  EXPECT_EQ(s.f2.alpha, 0.0);
  EXPECT_EQ(s.f3.alpha, 0.0);
  EXPECT_FALSE(s.f3_clamped);
  EXPECT_THROW(startInteriorPoints(std::nan(""), box(), hrp2Foot()), std::invalid_argument);
  EXPECT_THROW(startInteriorPoints(0.2, Obstacle{0.05, -0.15, 1.0}, hrp2Foot()),
               std::invalid_argument);
}

TEST(StepGeometry, InteriorPointsHandComputed) {
  const double x_o = obstacleDistance(0.45, 0.05, heightRatio(0.15, kHmax), hrp2Foot());
  const InteriorPoints p = interiorPoints(x_o, 0.45, box(), -0.1, 0.15, hrp2Foot());
  EXPECT_NEAR(p.f2.x, 0.099275348, kHand);
  EXPECT_NEAR(p.f2.z, 0.260938026, kHand);
  EXPECT_EQ(p.f2.alpha, -0.1);
  EXPECT_NEAR(p.x3_unclamped, 0.454192389, kHand);
  EXPECT_TRUE(p.f3_clamped);
  EXPECT_EQ(p.f3.x, 0.45);
  EXPECT_NEAR(p.f3.z, 0.258129959, kHand);
  EXPECT_EQ(p.f3.alpha, 0.15);
  // The clamp margin option: x3 <= x4 - 0.01.
  InteriorPointOptions opt;
  opt.landing_clamp_margin = 0.01;
  const InteriorPoints m = interiorPoints(x_o, 0.45, box(), -0.1, 0.15, hrp2Foot(), opt);
  EXPECT_TRUE(m.f3_clamped);
  EXPECT_NEAR(m.f3.x, 0.44, 1e-15);
  // The longer step is not clamped.
  const double x_o6 = obstacleDistance(0.6, 0.05, heightRatio(0.15, kHmax), hrp2Foot());
  const InteriorPoints q = interiorPoints(x_o6, 0.6, box(), -0.1, 0.0, hrp2Foot());
  EXPECT_NEAR(q.f2.x, 0.220743750, kHand);
  EXPECT_NEAR(q.f2.z, 0.260938026, kHand);
  EXPECT_NEAR(q.f3.x, 0.561148823, kHand);
  EXPECT_NEAR(q.f3.z, 0.275, kHand);
  EXPECT_FALSE(q.f3_clamped);
  EXPECT_EQ(q.f3.x, q.x3_unclamped);
  // Margin defaults (method.md step 8).
  const InteriorPointOptions d;
  EXPECT_EQ(d.delta_x, 0.02);
  EXPECT_EQ(d.delta_z, 0.02);
  EXPECT_EQ(d.delta_x_far, 0.02);
  EXPECT_EQ(d.delta_z_far, 0.02);
  EXPECT_EQ(d.landing_clamp_margin, 0.0);
  EXPECT_NEAR(minimumStepLength(0.05, hrp2Foot()), 0.3306, 1e-15);
}

TEST(StepGeometry, ToeAndHeelSitAtTheMarginsIndependentRotation) {
  // Invariant: the toe at f2 is at (x_o - delta_x, h + delta_z), the heel at f3 at
  // (x_o + w + delta'_x, h + delta'_z), for any sole angles. The toe and heel are computed here
  // by rotating the flat foot's (d1, -h_f) and (-d2, -h_f) by -alpha (toe-down positive is
  // clockwise in the x-z view).
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> angle(-0.6, 0.6), pos(0.15, 0.4), margin(0.0, 0.05);
  const FootGeometry foot = hrp2Foot();
  for (int trial = 0; trial < 200; ++trial) {
    InteriorPointOptions opt;
    opt.delta_x = margin(rng);
    opt.delta_z = margin(rng);
    opt.delta_x_far = margin(rng);
    opt.delta_z_far = margin(rng);
    const double x_o = pos(rng), a2 = angle(rng), a3 = angle(rng);
    const Obstacle o{0.05 + margin(rng), 0.1 + margin(rng), 1.0};
    const InteriorPoints p = interiorPoints(x_o, 5.0, o, a2, a3, foot, opt);  // never clamped
    ASSERT_FALSE(p.f3_clamped);
    const Eigen::Vector2d toe =
        Eigen::Vector2d(p.f2.x, p.f2.z) + Eigen::Rotation2Dd(-a2) * Eigen::Vector2d(0.1356, -0.105);
    const Eigen::Vector2d heel =
        Eigen::Vector2d(p.f3.x, p.f3.z) + Eigen::Rotation2Dd(-a3) * Eigen::Vector2d(-0.105, -0.105);
    EXPECT_NEAR(toe.x(), x_o - opt.delta_x, 1e-12);
    EXPECT_NEAR(toe.y(), o.height + opt.delta_z, 1e-12);
    EXPECT_NEAR(heel.x(), x_o + o.depth + opt.delta_x_far, 1e-12);
    EXPECT_NEAR(heel.y(), o.height + opt.delta_z_far, 1e-12);
    EXPECT_NEAR((toePoint(p.f2, foot) - toe).norm(), 0, 1e-12);
    EXPECT_NEAR((heelPoint(p.f3, foot) - heel).norm(), 0, 1e-12);
  }
}

TEST(StepGeometry, InteriorPointsRejectBadInput) {
  const FootGeometry f = hrp2Foot();
  EXPECT_THROW(interiorPoints(0.26, 0.45, box(), 1.6, 0.1, f), std::invalid_argument);
  EXPECT_THROW(interiorPoints(0.26, 0.45, box(), 0.1, std::nan(""), f), std::invalid_argument);
  EXPECT_THROW(interiorPoints(std::nan(""), 0.45, box(), 0.1, 0.1, f), std::invalid_argument);
  EXPECT_THROW(interiorPoints(0.26, -0.45, box(), 0.1, 0.1, f), std::invalid_argument);
  EXPECT_THROW(interiorPoints(0.26, 0.45, Obstacle{0.0, 0.15, 1.0}, 0.1, 0.1, f),
               std::invalid_argument);
  InteriorPointOptions opt;
  opt.delta_z_far = -0.01;
  try {
    interiorPoints(0.26, 0.45, box(), 0.1, 0.1, f, opt);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("interiorPoints(): ", 0), 0u) << what;
    EXPECT_NE(what.find("delta_z_far = -0.01"), std::string::npos) << what;
  }
  EXPECT_THROW(minimumStepLength(0.05, f, opt), std::invalid_argument);
}

}  // namespace
}  // namespace clearstep
