// CSV import: samples reproduced at the rows, no overshoot between them (monotone cubic
// Hermite), closed-form accuracy on smooth motions, support inferred from the sole corners of a
// crafted two-legged model, and error messages naming the file, row, column and value.
#include <clearstep/geometry/kinematics.h>
#include <clearstep/geometry/robot_loader.h>
#include <clearstep/planner/plan_io.h>

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace clearstep {
namespace {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------------
// A two-legged model built in code: waist W; per leg hip pitch (y) at (0, +-0.06, 0), knee (y)
// 0.3 m below, ankle pitch (y) 0.3 m below the knee, the sole 0.1 m below the ankle; a chest
// yaw joint and a fixed head. With all joints at 0 and the waist at z = 0.7 m both soles lie on
// the floor. Bending hip -a, knee 2a, ankle -a keeps the foot level and raises it by
// 0.6 (1 - cos a) straight up.
// ---------------------------------------------------------------------------------------------

constexpr double kLeg = 0.3, kAnkle = 0.1, kWaistHeight = 2 * kLeg + kAnkle;

Link link(const std::string& name) {
  Link l;
  l.name = name;
  l.inertial.mass = 1.0;
  return l;
}

Joint joint(const std::string& name, JointType type, int parent, int child,
            const Eigen::Vector3d& p, const Eigen::Vector3d& axis) {
  Joint j;
  j.name = name;
  j.type = type;
  j.parent_link = parent;
  j.child_link = child;
  j.X_PJ = Eigen::Isometry3d::Identity();
  j.X_PJ.translation() = p;
  j.axis_J = axis;
  if (type != JointType::Fixed) {
    j.limits.has_position_limits = true;
    j.limits.lower = -3;
    j.limits.upper = 3;
  }
  return j;
}

struct Biped {
  RobotModel model;
  RobotProfile profile;
};

Biped makeBiped() {
  const Eigen::Vector3d ey = Eigen::Vector3d::UnitY(), ez = Eigen::Vector3d::UnitZ();
  std::vector<Link> links = {link("WAIST"),  link("R_THIGH"), link("R_SHANK"),
                             link("R_FOOT"), link("L_THIGH"), link("L_SHANK"),
                             link("L_FOOT"), link("CHEST"),   link("HEAD")};
  const JointType R = JointType::Revolute;
  std::vector<Joint> joints = {joint("R_HIP", R, 0, 1, {0, -0.06, 0}, ey),
                               joint("R_KNEE", R, 1, 2, {0, 0, -kLeg}, ey),
                               joint("R_ANKLE", R, 2, 3, {0, 0, -kLeg}, ey),
                               joint("L_HIP", R, 0, 4, {0, 0.06, 0}, ey),
                               joint("L_KNEE", R, 4, 5, {0, 0, -kLeg}, ey),
                               joint("L_ANKLE", R, 5, 6, {0, 0, -kLeg}, ey),
                               joint("CHEST_YAW", R, 0, 7, {0, 0, 0.1}, ez),
                               joint("HEAD_FIXED", JointType::Fixed, 7, 8, {0, 0, 0.3}, ey)};
  RobotProfile profile;
  profile.robot_name = "biped";
  profile.waist_link = "WAIST";
  for (const char* side : {"R", "L"}) {
    LegProfile leg;
    leg.name = side[0] == 'R' ? "right" : "left";
    leg.joints = {std::string(side) + "_HIP", std::string(side) + "_KNEE",
                  std::string(side) + "_ANKLE"};
    leg.thigh_link = std::string(side) + "_THIGH";
    leg.shank_link = std::string(side) + "_SHANK";
    leg.foot_link = std::string(side) + "_FOOT";
    leg.X_FS.translation() = Eigen::Vector3d(0, 0, -kAnkle);
    (side[0] == 'R' ? profile.right_leg : profile.left_leg) = leg;
  }
  profile.toe_length = 0.13;
  profile.heel_length = 0.10;
  profile.sole_width = 0.14;
  profile.ankle_height = kAnkle;
  profile.standing_waist_height = kWaistHeight;
  return Biped{RobotModel("biped", std::move(links), std::move(joints)), std::move(profile)};
}

const Biped& biped() {
  static const Biped b = makeBiped();
  return b;
}

/** Joint names in the model's q order (the order of the imported plan). */
std::vector<std::string> qNames(const RobotModel& m) {
  std::vector<std::string> names;
  for (int i = 0; i < m.nq(); ++i) names.push_back(m.joints()[m.jointOfQ(i)].name);
  return names;
}

// ---------------------------------------------------------------------------------------------
// Writing test files
// ---------------------------------------------------------------------------------------------

/** Shortest round-trip text of v (std::to_chars), so the file holds exactly v. */
std::string text(double v) {
  char buffer[64];
  const auto r = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, r.ptr);
}

/** One row of samples, by column name. */
using Sample = std::map<std::string, double>;

class ScratchDir {
 public:
  ScratchDir() {
    std::random_device rd;
    path_ = fs::temp_directory_path() /
            ("clearstep_plan_csv_test_" + std::to_string(::getpid()) + "_" + std::to_string(rd()));
    fs::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  std::string write(const std::string& name, const std::string& content) const {
    const std::string p = (path_ / name).string();
    std::ofstream(p, std::ios::binary) << content;
    return p;
  }

 private:
  fs::path path_;
};

/** CSV text: header = columns, one row per sample; `support` (if not empty) adds a column. */
std::string csv(const std::vector<std::string>& columns, const std::vector<Sample>& rows,
                const std::vector<std::string>& support = {}) {
  std::string out;
  for (std::size_t c = 0; c < columns.size(); ++c) out += (c ? "," : "") + columns[c];
  if (!support.empty()) out += ",support";
  out += "\n";
  for (std::size_t k = 0; k < rows.size(); ++k) {
    for (std::size_t c = 0; c < columns.size(); ++c)
      out += (c ? "," : "") + text(rows[k].at(columns[c]));
    if (!support.empty()) out += "," + support[k];
    out += "\n";
  }
  return out;
}

std::vector<std::string> allColumns() {
  std::vector<std::string> c = {"t",       "base_x",  "base_y",  "base_z",
                                "base_qw", "base_qx", "base_qy", "base_qz"};
  for (const std::string& n : qNames(biped().model)) c.push_back(n);
  return c;
}

/** Standing: waist at (x, 0, 0.7), level, every joint 0. */
Sample standing(double t, double x = 0) {
  Sample s = {{"t", t},       {"base_x", x},  {"base_y", 0},  {"base_z", kWaistHeight},
              {"base_qw", 1}, {"base_qx", 0}, {"base_qy", 0}, {"base_qz", 0}};
  for (const std::string& n : qNames(biped().model)) s[n] = 0;
  return s;
}

/** Lifts one foot, level, straight up by `height` m (hip -a, knee 2a, ankle -a). */
Sample lift(Sample s, const std::string& side, double height) {
  const double a = std::acos(1 - height / (2 * kLeg));
  s[side + "_HIP"] = -a;
  s[side + "_KNEE"] = 2 * a;
  s[side + "_ANKLE"] = -a;
  return s;
}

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

Plan import(const std::string& path, const CsvImportOptions& options = {}) {
  return importPlanCsv(path, biped().model, biped().profile, options);
}

std::uint64_t bits(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

// ---------------------------------------------------------------------------------------------
// The model itself (so the support tests rest on a checked closed form)
// ---------------------------------------------------------------------------------------------

TEST(PlanCsvModel, LiftRaisesTheLevelSoleStraightUp) {
  const RobotModel& m = biped().model;
  const Sample s = lift(standing(0), "R", 0.05);
  Eigen::VectorXd q(m.nq());
  for (int i = 0; i < m.nq(); ++i) q[i] = s.at(qNames(m)[static_cast<std::size_t>(i)]);
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.translation() = Eigen::Vector3d(0, 0, kWaistHeight);
  const auto X_WL = forwardKinematics(m, X_WB, q);
  const Eigen::Isometry3d X_WS = X_WL[m.linkIndex("R_FOOT")] * biped().profile.right_leg.X_FS;
  EXPECT_NEAR(X_WS.translation().z(), 0.05, 1e-15);
  EXPECT_NEAR(X_WS.translation().x(), 0.0, 1e-15);
  EXPECT_LE((X_WS.linear() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-15);
  const Eigen::Isometry3d X_WS_left = X_WL[m.linkIndex("L_FOOT")] * biped().profile.left_leg.X_FS;
  EXPECT_NEAR(X_WS_left.translation().z(), 0.0, 1e-15);
}

// ---------------------------------------------------------------------------------------------
// Interpolation
// ---------------------------------------------------------------------------------------------

constexpr double kOmega = 2.0;
const double kAmplitude[7] = {0.5, -0.4, 0.3, 0.45, -0.35, 0.25, 0.6};
const double kPhase[7] = {0.0, 0.7, 1.4, 2.1, 2.8, 3.5, 4.2};

/** Rows sampled from q_i(t) = a_i sin(w t + phi_i), a drifting base and a yawing waist, at
 *  non-uniform times t_k = 0.05 k + 0.01 sin(k). */
std::vector<Sample> smoothRows(int count, std::vector<double>* yaw = nullptr) {
  std::vector<Sample> rows;
  const std::vector<std::string> names = qNames(biped().model);
  for (int k = 0; k < count; ++k) {
    const double t = 0.05 * k + 0.01 * std::sin(static_cast<double>(k));
    Sample s = standing(t);
    s["base_x"] = 0.2 * t + 0.01 * std::sin(3 * t);
    s["base_y"] = 0.02 * std::cos(2 * t);
    s["base_z"] = 0.69 + 0.01 * std::sin(t);
    const double psi = 0.2 * std::sin(t);
    if (yaw) yaw->push_back(psi);
    s["base_qw"] = std::cos(psi / 2);
    s["base_qz"] = std::sin(psi / 2);
    for (std::size_t i = 0; i < names.size(); ++i)
      s[names[i]] = kAmplitude[i] * std::sin(kOmega * t + kPhase[i]);
    rows.push_back(s);
  }
  return rows;
}

/** Coordinates of a plan state by column name. */
double coordinate(const PlanState& s, const std::vector<std::string>& names, const std::string& c) {
  if (c == "base_x") return s.X_WB.translation().x();
  if (c == "base_y") return s.X_WB.translation().y();
  if (c == "base_z") return s.X_WB.translation().z();
  const auto it = std::find(names.begin(), names.end(), c);
  return s.q[it - names.begin()];
}

TEST(PlanCsv, ReproducesTheSamplesAndNeverOvershoots) {
  ScratchDir dir;
  const std::vector<Sample> rows = smoothRows(60);
  const std::vector<std::string> support(rows.size(), "double");
  const std::string path = dir.write("smooth.csv", csv(allColumns(), rows, support));
  const Plan plan = import(path);
  const std::vector<std::string> names = qNames(biped().model);
  ASSERT_EQ(plan.jointNames(), names);
  EXPECT_EQ(plan.robot(), "biped");
  EXPECT_EQ(plan.generator, "csv import: " + path);
  ASSERT_EQ(plan.waypoints().size(), rows.size());
  std::vector<std::string> coords = {"base_x", "base_y", "base_z"};
  coords.insert(coords.end(), names.begin(), names.end());
  std::size_t checked = 0;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const PlanWaypoint& w = plan.waypoints()[k];
    EXPECT_EQ(bits(w.t), bits(rows[k].at("t")));
    for (std::size_t i = 0; i < names.size(); ++i)
      EXPECT_EQ(bits(w.q[static_cast<Eigen::Index>(i)]), bits(rows[k].at(names[i]))) << names[i];
    // The interpolant at the row: exact where the row starts a piece (local time 0), within
    // rounding at the last row (end of the last piece).
    const PlanState s = plan.state(rows[k].at("t"));
    const double tol = k + 1 < rows.size() ? 0.0 : 1e-12;
    for (const std::string& c : coords)
      EXPECT_NEAR(coordinate(s, names, c), rows[k].at(c), tol) << c;
  }
  // Between rows: inside the range of the two samples, and monotone (velocity of the sign of
  // the secant), at 40 times per interval.
  for (std::size_t k = 0; k + 1 < rows.size(); ++k) {
    const double ta = rows[k].at("t"), tb = rows[k + 1].at("t");
    for (int j = 1; j < 40; ++j) {
      const double t = ta + (tb - ta) * j / 40.0;
      const PlanState s = plan.state(t);
      for (const std::string& c : coords) {
        const double a = rows[k].at(c), b = rows[k + 1].at(c), v = coordinate(s, names, c);
        EXPECT_GE(v, std::min(a, b) - 1e-12) << c << " at t = " << t;
        EXPECT_LE(v, std::max(a, b) + 1e-12) << c << " at t = " << t;
        ++checked;
      }
      for (std::size_t i = 0; i < names.size(); ++i) {
        const double secant = rows[k + 1].at(names[i]) - rows[k].at(names[i]);
        EXPECT_GE(s.qdot[static_cast<Eigen::Index>(i)] * secant, -1e-12) << names[i] << " at " << t;
      }
    }
  }
  EXPECT_GT(checked, 20000u);
}

TEST(PlanCsv, ApproximatesTheSampledFunctions) {
  // Closed form: |interpolant - a sin(w t + phi)| is bounded by the cubic Hermite interpolation
  // error with first-order slopes, O(a w^2 h^2); a w^2 h_max^2 is a generous bound for h <= 0.07.
  ScratchDir dir;
  std::vector<double> yaw;
  const std::vector<Sample> rows = smoothRows(60, &yaw);
  const std::string path = dir.write(
      "smooth.csv", csv(allColumns(), rows, std::vector<std::string>(rows.size(), "double")));
  const Plan plan = import(path);
  const std::vector<std::string> names = qNames(biped().model);
  double worst = 0;
  for (double t = rows.front().at("t"); t <= rows.back().at("t"); t += 0.0037) {
    const PlanState s = plan.state(t);
    for (std::size_t i = 0; i < names.size(); ++i) {
      const double exact = kAmplitude[i] * std::sin(kOmega * t + kPhase[i]);
      const double bound = std::abs(kAmplitude[i]) * kOmega * kOmega * 0.07 * 0.07;
      EXPECT_NEAR(s.q[static_cast<Eigen::Index>(i)], exact, bound) << names[i] << " at " << t;
      worst = std::max(worst, std::abs(s.q[static_cast<Eigen::Index>(i)] - exact));
    }
    // The base yaw: slerp between samples of psi(t) = 0.2 sin t.
    const Eigen::AngleAxisd aa(s.X_WB.linear());
    // Slerp about a fixed axis interpolates the angle linearly: error <= h^2 / 8 max|psi''|
    // = 0.06^2 / 8 * 0.2 = 9e-5.
    EXPECT_NEAR(aa.angle() * aa.axis().z(), 0.2 * std::sin(t), 1e-4) << t;
    EXPECT_NEAR(s.X_WB.translation().x(), 0.2 * t + 0.01 * std::sin(3 * t), 1e-4) << t;
  }
  EXPECT_GT(worst, 0.0);  // it is an interpolation, not the function
}

TEST(PlanCsv, SlopesAreZeroAtLocalExtremaAndOnPlateaus) {
  // A step (the classic overshoot case of non-monotone splines), a plateau and a spike.
  ScratchDir dir;
  const double step[] = {0, 0, 0.05, 0.15, 0.15, 0.15, 0.1, 0.1, 0.19, 0.0};
  std::vector<Sample> rows;
  for (int k = 0; k < 10; ++k) {
    Sample s = standing(0.1 * k);
    s["CHEST_YAW"] = step[k];
    rows.push_back(s);
  }
  const Plan plan = import(dir.write("step.csv", csv(allColumns(), rows)));
  const std::vector<std::string> names = qNames(biped().model);
  const Eigen::Index chest = std::find(names.begin(), names.end(), "CHEST_YAW") - names.begin();
  for (int k = 0; k < 10; ++k) {
    const double v = plan.waypoints()[static_cast<std::size_t>(k)].qdot[chest];
    const bool extremum_or_flat =
        k == 1 || k == 3 || k == 4 || k == 5 || k == 6 || k == 7 || k == 8;
    if (extremum_or_flat) {
      EXPECT_EQ(v, 0.0) << "row " << k + 2;
    }
    if (k == 2) {
      EXPECT_GT(v, 0.0);
    }
  }
  for (double t = 0; t <= 0.9; t += 0.001) {
    const double v = plan.state(t).q[chest];
    EXPECT_GE(v, -1e-15) << t;
    EXPECT_LE(v, 0.19 + 1e-15) << t;
    if (t > 0.3 && t < 0.5) {
      EXPECT_NEAR(v, 0.15, 1e-15) << t;  // the plateau stays flat
    }
  }
  // Every other joint is constant: zero velocity everywhere.
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (static_cast<Eigen::Index>(i) != chest) {
      EXPECT_EQ(plan.maxJointSpeed(i, 0, 0.9), 0.0) << names[i];
    }
  }
}

TEST(PlanCsv, ColumnOrderDoesNotMatter) {
  // Metamorphic: the same samples with the columns reversed give the same plan, bit for bit.
  ScratchDir dir;
  const std::vector<Sample> rows = smoothRows(12);
  std::vector<std::string> columns = allColumns();
  const std::vector<std::string> support(rows.size(), "left");
  const Plan a = import(dir.write("a.csv", csv(columns, rows, support)));
  std::reverse(columns.begin(), columns.end());
  const Plan b = import(dir.write("b.csv", csv(columns, rows, support)));
  ASSERT_EQ(a.waypoints().size(), b.waypoints().size());
  for (std::size_t k = 0; k < a.waypoints().size(); ++k) {
    const PlanWaypoint &x = a.waypoints()[k], &y = b.waypoints()[k];
    EXPECT_EQ(x.q, y.q);
    EXPECT_EQ(x.qdot, y.qdot);
    EXPECT_EQ(x.p_WB, y.p_WB);
    EXPECT_EQ(x.v_WB, y.v_WB);
    EXPECT_EQ(x.R_WB.coeffs(), y.R_WB.coeffs());
  }
  ASSERT_EQ(a.support().size(), 1u);
  EXPECT_EQ(a.support()[0].support, Support::Left);
  EXPECT_EQ(a.support()[0].phase, "csv-left");
}

TEST(PlanCsv, QuaternionsAreNormalisedAndMadeSignContinuous) {
  ScratchDir dir;
  std::vector<double> yaw;
  std::vector<Sample> rows = smoothRows(12, &yaw);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const double scale = (k % 2 ? -1.0 : 1.0) * (1 + 5e-7);  // flipped sign, |q| off by 5e-7
    for (const char* c : {"base_qw", "base_qx", "base_qy", "base_qz"}) rows[k][c] *= scale;
  }
  const Plan plan = import(
      dir.write("q.csv", csv(allColumns(), rows, std::vector<std::string>(rows.size(), "double"))));
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const Eigen::Quaterniond& q = plan.waypoints()[k].R_WB;
    EXPECT_NEAR(q.norm(), 1.0, 1e-15);
    EXPECT_GT(q.w(), 0.0) << "row " << k + 2;  // the sign of the first row, kept throughout
    EXPECT_NEAR(q.z(), std::sin(yaw[k] / 2), 1e-15);
  }
  // Midway between rows the yaw is between the samples (no long way round through the flip).
  for (std::size_t k = 0; k + 1 < rows.size(); ++k) {
    const double t = 0.5 * (rows[k].at("t") + rows[k + 1].at("t"));
    const Eigen::AngleAxisd aa(plan.state(t).X_WB.linear());
    EXPECT_NEAR(aa.angle() * aa.axis().z(), 0.5 * (yaw[k] + yaw[k + 1]), 1e-12);
  }
}

// ---------------------------------------------------------------------------------------------
// Support inference
// ---------------------------------------------------------------------------------------------

/** Rows at t = 0.1 k: standing, then one foot lifted through `heights` (m), then standing. */
std::vector<Sample> stepRows(const std::string& side, const std::vector<double>& heights,
                             int stand_before, int stand_after) {
  std::vector<Sample> rows;
  int k = 0;
  for (int i = 0; i < stand_before; ++i) rows.push_back(standing(0.1 * k++));
  for (double h : heights) rows.push_back(lift(standing(0.1 * k++), side, h));
  for (int i = 0; i < stand_after; ++i) rows.push_back(standing(0.1 * k++));
  return rows;
}

CsvImportOptions coarse() {
  CsvImportOptions o;
  o.max_jump = 1.0;  // the knee bends by up to 0.82 rad between rows in these crafted files
  return o;
}

void expectInterval(const SupportInterval& iv, double t0, double t1, Support s, const char* phase) {
  EXPECT_NEAR(iv.t_begin, t0, 1e-12);
  EXPECT_NEAR(iv.t_end, t1, 1e-12);
  EXPECT_EQ(iv.support, s);
  EXPECT_EQ(iv.phase, phase);
}

TEST(PlanCsv, InfersSupportFromTheSoleCorners) {
  // Rows (t = 0.1 k): k = 0..2 standing, 3..7 right foot at 1, 3, 5, 3, 1 cm, 8..10 standing.
  // Expected by the documented rule: double [0, 0.2] (lift-off at the last row the right foot
  // touched, t_2), left [0.2, 0.8] (touch-down at the first row it touches again, t_8), double
  // [0.8, 1.0].
  ScratchDir dir;
  const std::vector<Sample> rows = stepRows("R", {0.01, 0.03, 0.05, 0.03, 0.01}, 3, 3);
  const Plan plan = import(dir.write("step.csv", csv(allColumns(), rows)), coarse());
  ASSERT_EQ(plan.support().size(), 3u);
  expectInterval(plan.support()[0], 0.0, 0.2, Support::Double, "csv-double");
  expectInterval(plan.support()[1], 0.2, 0.8, Support::Left, "csv-left");
  expectInterval(plan.support()[2], 0.8, 1.0, Support::Double, "csv-double");
  // Mirror: the left foot lifted gives right support over the same times.
  const Plan mirror =
      import(dir.write("mirror.csv",
                       csv(allColumns(), stepRows("L", {0.01, 0.03, 0.05, 0.03, 0.01}, 3, 3))),
             coarse());
  ASSERT_EQ(mirror.support().size(), 3u);
  expectInterval(mirror.support()[1], 0.2, 0.8, Support::Right, "csv-right");
}

TEST(PlanCsv, SupportAtTheEndsAndSingleRowDoubleSupport) {
  ScratchDir dir;
  // Starts with the right foot up: left [0, 0.2] (touch-down at row t_2), double [0.2, 0.4].
  Plan plan =
      import(dir.write("a.csv", csv(allColumns(), stepRows("R", {0.05, 0.03}, 0, 3))), coarse());
  ASSERT_EQ(plan.support().size(), 2u);
  expectInterval(plan.support()[0], 0.0, 0.2, Support::Left, "csv-left");
  expectInterval(plan.support()[1], 0.2, 0.4, Support::Double, "csv-double");
  // One standing row, then the foot lifts: the double interval [t_0, t_0] is empty and
  // dropped; the plan is left support throughout.
  plan = import(dir.write("b.csv", csv(allColumns(), stepRows("R", {0.02, 0.05}, 1, 0))), coarse());
  ASSERT_EQ(plan.support().size(), 1u);
  expectInterval(plan.support()[0], 0.0, 0.2, Support::Left, "csv-left");
  // Right foot up, one standing row at t = 0.2, left foot up: left [0, 0.2], right [0.2, 0.4].
  std::vector<Sample> rows = stepRows("R", {0.05, 0.02}, 0, 1);
  rows.push_back(lift(standing(0.3), "L", 0.02));
  rows.push_back(lift(standing(0.4), "L", 0.05));
  plan = import(dir.write("c.csv", csv(allColumns(), rows)), coarse());
  ASSERT_EQ(plan.support().size(), 2u);
  expectInterval(plan.support()[0], 0.0, 0.2, Support::Left, "csv-left");
  expectInterval(plan.support()[1], 0.2, 0.4, Support::Right, "csv-right");
  // Right foot up straight to left foot up: the boundary is the midpoint of the two rows.
  rows = {lift(standing(0.0), "R", 0.05), lift(standing(0.1), "R", 0.03),
          lift(standing(0.2), "L", 0.03)};
  plan = import(dir.write("d.csv", csv(allColumns(), rows)), coarse());
  ASSERT_EQ(plan.support().size(), 2u);
  expectInterval(plan.support()[0], 0.0, 0.15, Support::Left, "csv-left");
  expectInterval(plan.support()[1], 0.15, 0.2, Support::Right, "csv-right");
}

TEST(PlanCsv, ContactToleranceIsOnTheAbsoluteHeightOfEveryCorner) {
  ScratchDir dir;
  std::vector<Sample> rows = {standing(0), standing(0.1), standing(0.2)};
  // Both feet 0.5 mm above the floor at row 3: within the 1 mm tolerance.
  rows[1]["base_z"] = kWaistHeight + 0.0005;
  EXPECT_EQ(import(dir.write("a.csv", csv(allColumns(), rows))).support().size(), 1u);
  // 2 mm above, or 2 mm below the floor: neither foot is in contact.
  for (double dz : {0.002, -0.002}) {
    rows[1]["base_z"] = kWaistHeight + dz;
    const std::string path = dir.write("b.csv", csv(allColumns(), rows));
    const std::string m = messageOf<std::invalid_argument>([&] { import(path); });
    expectContains(
        m, "importPlanCsv(): " + path + ": row 3: (t = 0.1 s) neither foot is on the floor");
    expectContains(m, "contact needs every corner within 0.001 m of z = 0");
  }
  // A larger tolerance accepts it (metamorphic: the same file, the option changed).
  CsvImportOptions loose;
  loose.contact_tolerance = 0.003;
  EXPECT_EQ(import(dir.write("c.csv", csv(allColumns(), rows)), loose).support().size(), 1u);
  // A foot pitched by 0.05 rad about its ankle at t = 0.2: its toe corners sink 6.4 mm and its
  // heel corners rise 4.7 mm (beyond tolerance) while the ankle stays put: that foot is not in
  // contact at that row, so double [0, 0.1], left [0.1, 0.3], double [0.3, 0.4].
  rows = {standing(0), standing(0.1), standing(0.2), standing(0.3), standing(0.4)};
  rows[2]["R_ANKLE"] = 0.05;
  const Plan plan = import(dir.write("d.csv", csv(allColumns(), rows)));
  ASSERT_EQ(plan.support().size(), 3u);
  expectInterval(plan.support()[0], 0.0, 0.1, Support::Double, "csv-double");
  expectInterval(plan.support()[1], 0.1, 0.3, Support::Left, "csv-left");
  expectInterval(plan.support()[2], 0.3, 0.4, Support::Double, "csv-double");
}

// ---------------------------------------------------------------------------------------------
// The bundled HRP-2, when present: its standing posture stands on both feet, and a right foot
// lifted 5 cm by planar two-link IK of the pitch joints (hip, knee, ankle) gives left support.
// ---------------------------------------------------------------------------------------------

TEST(PlanCsvHrp2, StandingAndALiftedFootGiveTheExpectedSupport) {
  const std::string urdf = std::string(CLEARSTEP_MESHES_DIR) + "/hrp2/hrp2.urdf";
  const std::string profile_path = std::string(CLEARSTEP_MESHES_DIR) + "/hrp2/hrp2_profile.json";
  if (!fs::exists(urdf) || !fs::exists(profile_path))
    GTEST_SKIP() << "SKIPPED: the bundled HRP-2 model is not in " << CLEARSTEP_MESHES_DIR;
  RobotLoadOptions load;
  load.load_visual = false;
  const RobotModel model = loadRobot(urdf, load);
  const RobotProfile profile = loadProfile(profile_path, model);
  const Eigen::VectorXd q0 = standingConfiguration(profile, model);
  const std::vector<std::string> names = qNames(model);
  const LegProfile& leg = profile.right_leg;
  ASSERT_GE(leg.joints.size(), 5u);
  const int hip = model.qIndex(leg.joints[2]), knee = model.qIndex(leg.joints[3]),
            ankle = model.qIndex(leg.joints[4]);
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.translation() = Eigen::Vector3d(0, 0, profile.standing_waist_height);
  // Pitch-joint positions in W (x, z) for a configuration.
  auto pitchPoints = [&](const Eigen::VectorXd& q) {
    const auto X_WL = forwardKinematics(model, X_WB, q);
    std::array<Eigen::Vector2d, 3> p;
    for (int i = 0; i < 3; ++i) {
      const Joint& j =
          model.joints()[model.jointIndex(leg.joints[static_cast<std::size_t>(2 + i)])];
      const Eigen::Vector3d w = X_WL[j.child_link].translation();
      p[static_cast<std::size_t>(i)] = Eigen::Vector2d(w.x(), w.z());
    }
    return p;
  };
  const auto p_zero = pitchPoints(model.zeroConfiguration());
  const double L1 = (p_zero[1] - p_zero[0]).norm(), L2 = (p_zero[2] - p_zero[1]).norm();
  // Rows: a posture with the right ankle raised by `height` from its standing place, foot level.
  const auto p_stand = pitchPoints(q0);
  auto lifted = [&](double height) {
    const Eigen::Vector2d d = p_stand[2] + Eigen::Vector2d(0, height) - p_stand[0];  // hip -> ankle
    // Rotation about +y by a maps (0, -L) to (-L sin a, -L cos a) in (x, z).
    const double c2 = (d.squaredNorm() - L1 * L1 - L2 * L2) / (2 * L1 * L2);
    const double t2 = std::acos(std::clamp(c2, -1.0, 1.0));  // knee flexed
    const double phi = std::atan2(-d.x(), -d.y());           // direction of d from straight down
    const double t1 = phi - std::atan2(L2 * std::sin(t2), L1 + L2 * std::cos(t2));
    Eigen::VectorXd q = q0;
    q[hip] = t1;
    q[knee] = t2;
    q[ankle] = q0[hip] + q0[knee] + q0[ankle] - t1 - t2;  // same sole pitch as standing
    return q;
  };
  // Precondition (closed form of the construction): FK puts the right sole 5 cm up, level.
  {
    const auto X_WL = forwardKinematics(model, X_WB, lifted(0.05));
    const auto X_WL0 = forwardKinematics(model, X_WB, q0);
    const int foot = model.linkIndex(leg.foot_link);
    const Eigen::Isometry3d X_WS = X_WL[foot] * leg.X_FS, X_WS0 = X_WL0[foot] * leg.X_FS;
    ASSERT_NEAR(X_WS.translation().z() - X_WS0.translation().z(), 0.05, 1e-12);
    ASSERT_NEAR(X_WS.translation().x() - X_WS0.translation().x(), 0.0, 1e-12);
    ASSERT_LE((X_WS.linear() - X_WS0.linear()).cwiseAbs().maxCoeff(), 1e-12);
  }
  std::vector<std::string> columns = {"t",       "base_x",  "base_y",  "base_z",
                                      "base_qw", "base_qx", "base_qy", "base_qz"};
  columns.insert(columns.end(), names.begin(), names.end());
  std::vector<Sample> rows;
  const double heights[] = {0, 0, 0, 0.01, 0.03, 0.05, 0.03, 0.01, 0, 0, 0};
  for (int k = 0; k < 11; ++k) {
    Sample s = {
        {"t", 0.1 * k}, {"base_x", 0},  {"base_y", 0},  {"base_z", profile.standing_waist_height},
        {"base_qw", 1}, {"base_qx", 0}, {"base_qy", 0}, {"base_qz", 0}};
    const Eigen::VectorXd q = heights[k] > 0 ? lifted(heights[k]) : q0;
    for (std::size_t i = 0; i < names.size(); ++i) s[names[i]] = q[static_cast<Eigen::Index>(i)];
    rows.push_back(s);
  }
  ScratchDir dir;
  const Plan plan =
      importPlanCsv(dir.write("hrp2.csv", csv(columns, rows)), model, profile, coarse());
  EXPECT_EQ(plan.robot(), model.name());
  ASSERT_EQ(plan.support().size(), 3u);
  expectInterval(plan.support()[0], 0.0, 0.2, Support::Double, "csv-double");
  expectInterval(plan.support()[1], 0.2, 0.8, Support::Left, "csv-left");
  expectInterval(plan.support()[2], 0.8, 1.0, Support::Double, "csv-double");
}

// ---------------------------------------------------------------------------------------------
// Errors
// ---------------------------------------------------------------------------------------------

/** A valid file (header row 1, rows 2..5 standing at t = 0, 0.1, 0.2, 0.3) as lines. */
std::vector<std::string> validLines() {
  std::vector<Sample> rows = {standing(0), standing(0.1), standing(0.2), standing(0.3)};
  std::vector<std::string> lines;
  std::string all = csv(allColumns(), rows);
  for (std::size_t start = 0; start < all.size();) {
    const std::size_t nl = all.find('\n', start);
    lines.push_back(all.substr(start, nl - start));
    start = nl + 1;
  }
  return lines;
}

std::string join(const std::vector<std::string>& lines) {
  std::string out;
  for (const std::string& l : lines) out += l + "\n";
  return out;
}

/** Replaces field `column` (0-based) of line `line` (0-based, header = 0). */
std::vector<std::string> withField(std::vector<std::string> lines, std::size_t line,
                                   std::size_t column, const std::string& value) {
  std::vector<std::string> fields;
  std::string& l = lines[line];
  for (std::size_t start = 0;;) {
    const std::size_t comma = l.find(',', start);
    fields.push_back(
        l.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  fields.at(column) = value;
  l.clear();
  for (std::size_t c = 0; c < fields.size(); ++c) l += (c ? "," : "") + fields[c];
  return lines;
}

std::size_t columnIndex(const std::string& name) {
  const std::vector<std::string> c = allColumns();
  return static_cast<std::size_t>(std::find(c.begin(), c.end(), name) - c.begin());
}

class PlanCsvErrors : public testing::Test {
 protected:
  /** Writes the lines to a file and returns the import's invalid_argument message, which must
   *  start with "importPlanCsv(): PATH: ". */
  std::string error(const std::vector<std::string>& lines, const CsvImportOptions& options = {}) {
    const std::string path = dir_.write("bad.csv", join(lines));
    const std::string m = messageOf<std::invalid_argument>([&] { import(path, options); });
    expectContains(m, "importPlanCsv(): " + path + ": ");
    return m;
  }
  ScratchDir dir_;
};

TEST_F(PlanCsvErrors, TheBaseFileIsValid) {
  const Plan plan = import(dir_.write("ok.csv", join(validLines())));
  EXPECT_EQ(plan.waypoints().size(), 4u);
}

TEST_F(PlanCsvErrors, RaggedRows) {
  std::vector<std::string> lines = validLines();
  lines[2] += ",0";
  expectContains(error(lines), "row 3: the row has 16 fields; the header (row 1) has 15");
  lines = validLines();
  lines[3] = lines[3].substr(0, lines[3].rfind(','));
  expectContains(error(lines), "row 4: the row has 14 fields; the header (row 1) has 15");
}

TEST_F(PlanCsvErrors, UnknownMissingAndDuplicateColumns) {
  expectContains(error(withField(validLines(), 0, 9, "R_KNEEE")),
                 "row 1: column 10 'R_KNEEE' is unknown: expected t, base_x");
  expectContains(error(withField(validLines(), 0, 9, "HEAD_FIXED")),
                 "row 1: column 10 'HEAD_FIXED' is a fixed joint of model 'biped': only moving "
                 "joints have columns");
  expectContains(error(withField(validLines(), 0, columnIndex("L_KNEE"), "base_x")),
                 "row 1: column 'base_x' appears twice (columns 2 and " +
                     std::to_string(columnIndex("L_KNEE") + 1) + ")");
  // Missing: drop the L_KNEE column from every line.
  std::vector<std::string> lines = validLines();
  const std::size_t c = columnIndex("L_KNEE");
  for (std::string& l : lines) {
    std::size_t start = 0;
    for (std::size_t i = 0; i < c; ++i) start = l.find(',', start) + 1;
    const std::size_t end = l.find(',', start);
    l.erase(start - 1, end - start + 1);
  }
  expectContains(error(lines), "row 1: 1 missing column 'L_KNEE'");
}

TEST_F(PlanCsvErrors, UnparsableAndNonFiniteNumbers) {
  const std::size_t knee = columnIndex("R_KNEE");
  expectContains(error(withField(validLines(), 3, knee, "abc")),
                 "row 4, column 'R_KNEE': value 'abc' is not a number");
  expectContains(error(withField(validLines(), 3, knee, "")),
                 "row 4, column 'R_KNEE': the value is empty");
  expectContains(error(withField(validLines(), 2, knee, "nan")),
                 "row 3, column 'R_KNEE': value 'nan' is not finite");
  expectContains(error(withField(validLines(), 2, 1, "-inf")),
                 "row 3, column 'base_x': value '-inf' is not finite");
  expectContains(error(withField(validLines(), 2, 1, "1e400")),
                 "row 3, column 'base_x': value '1e400' is outside the range of a double");
  expectContains(error(withField(validLines(), 2, 1, "0x10")),
                 "row 3, column 'base_x': value '0x10' is not a number");
}

TEST_F(PlanCsvErrors, DecimalCommas) {
  const std::string message = "decimal comma: the file must use '.' as the decimal separator";
  // Unquoted: "0,5" splits into two fields, and every field of the row is an integer.
  std::vector<std::string> lines = validLines();
  lines[1] = "0,5";
  for (std::size_t c = 1; c < allColumns().size(); ++c) lines[1] += c == 3 ? ",0,7" : ",0";
  const std::string m = error(lines);
  expectContains(m, "row 2: " + message);
  // Quoted, as spreadsheets write them.
  expectContains(error(withField(validLines(), 2, 0, "\"0,1\"")),
                 "row 3, column 't': value '0,1': " + message);
  // A ';'-separated file from a decimal-comma locale.
  lines = validLines();
  for (std::string& l : lines) std::replace(l.begin(), l.end(), ',', ';');
  lines[1] =
      lines[1].substr(0, lines[1].find(';')) + ";0,25" + lines[1].substr(lines[1].find(';', 2));
  expectContains(error(lines), "row 2: " + message);
  lines = validLines();
  for (std::string& l : lines) std::replace(l.begin(), l.end(), ',', ';');
  expectContains(error(lines), "row 1: the header 't;base_x;");
  expectContains(error(lines), "fields must be separated by ','");
}

TEST_F(PlanCsvErrors, TimeMustIncreaseStrictly) {
  expectContains(error(withField(validLines(), 3, 0, "0.05")),
                 "row 4, column 't': value 0.05 s is not after 0.1 s (row 3): time must increase "
                 "strictly");
  expectContains(error(withField(validLines(), 3, 0, "0.1")),
                 "row 4, column 't': value 0.1 s is not after 0.1 s (row 3)");
  // Blank lines are skipped; row numbers stay line numbers.
  std::vector<std::string> lines = withField(validLines(), 3, 0, "0.05");
  lines.insert(lines.begin() + 2, "");
  expectContains(error(lines), "row 5, column 't': value 0.05 s is not after 0.1 s (row 4)");
}

TEST_F(PlanCsvErrors, JumpsBeyondMaxJump) {
  expectContains(error(withField(validLines(), 3, columnIndex("R_KNEE"), "0.5")),
                 "row 4, column 'R_KNEE': value 0.5 rad jumps by 0.5 from 0 (row 3), more than "
                 "max_jump = 0.2");
  expectContains(error(withField(validLines(), 2, columnIndex("base_y"), "-0.25")),
                 "row 3, column 'base_y': value -0.25 m jumps by -0.25 from 0 (row 2), more than "
                 "max_jump = 0.2");
  // A 0.3 rad base yaw between rows.
  std::vector<std::string> lines =
      withField(validLines(), 4, columnIndex("base_qw"), text(std::cos(0.15)));
  lines = withField(lines, 4, columnIndex("base_qz"), text(std::sin(0.15)));
  expectContains(error(lines),
                 "row 5: columns 'base_qw', 'base_qx', 'base_qy', 'base_qz': the base "
                 "turns by 0.3");
  // Just below the limit is accepted (metamorphic: the same file with a larger max_jump).
  CsvImportOptions wide;
  wide.max_jump = 0.6;
  EXPECT_NO_THROW(import(
      dir_.write("ok.csv", join(withField(validLines(), 3, columnIndex("R_KNEE"), "0.5"))), wide));
}

TEST_F(PlanCsvErrors, QuaternionNormAndSupportValues) {
  expectContains(error(withField(validLines(), 2, columnIndex("base_qw"), "1.00001")),
                 "row 3: columns 'base_qw', 'base_qx', 'base_qy', 'base_qz': quaternion (1.00001, "
                 "0, 0, 0) has norm 1.00001, not 1 (|1 - |q|| must be <= 1e-06)");
  std::vector<std::string> lines = validLines();
  lines[0] += ",support";
  for (std::size_t k = 1; k < lines.size(); ++k) lines[k] += k == 3 ? ",both" : ",double";
  expectContains(error(lines),
                 "row 4, column 'support': value 'both' is not one of \"double\", "
                 "\"right\", \"left\"");
}

TEST_F(PlanCsvErrors, RowCountFileAndOptions) {
  std::vector<std::string> lines = validLines();
  lines.resize(2);
  expectContains(error(lines), "a plan needs at least 2 data rows, got 1");
  expectContains(error({""}), "row 1: the header row is empty");
  CsvImportOptions limited;
  limited.limits.max_waypoints = 2;
  expectContains(error(validLines(), limited), "more than 2 data rows (the limit)");
  CsvImportOptions bad;
  bad.max_jump = 0;
  expectContains(error(validLines(), bad), "options.max_jump = 0 must be > 0");
  bad = {};
  bad.contact_tolerance = -1;
  expectContains(error(validLines(), bad),
                 "options.contact_tolerance = -1 m must be finite and >= 0");
  const std::string missing = (fs::temp_directory_path() / "clearstep-no-such-file.csv").string();
  expectContains(messageOf<std::runtime_error>([&] { import(missing); }),
                 "importPlanCsv(): " + missing + ": cannot read the file");
}

TEST_F(PlanCsvErrors, CrLfBomAndQuotesAreAccepted) {
  // The same file with Windows line ends, a UTF-8 byte-order mark and quoted header names
  // imports to the same plan (metamorphic).
  const Plan a = import(dir_.write("a.csv", join(validLines())));
  std::vector<std::string> lines = validLines();
  std::string crlf = "\xEF\xBB\xBF";
  for (std::size_t k = 0; k < lines.size(); ++k) {
    std::string l = lines[k];
    if (k == 0) l = "\"t\"" + l.substr(1);
    crlf += l + "\r\n";
  }
  const Plan b = import(dir_.write("b.csv", crlf));
  ASSERT_EQ(a.waypoints().size(), b.waypoints().size());
  for (std::size_t k = 0; k < a.waypoints().size(); ++k)
    EXPECT_EQ(a.waypoints()[k].t, b.waypoints()[k].t);
}

}  // namespace
}  // namespace clearstep
