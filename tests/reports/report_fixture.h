#pragma once
// A report built in code for the report writers' tests: a small biped with box collision
// meshes (built in code, no files), a 2 s plan that steps its right then left foot, the scene of
// the plan's obstacle, and a VerificationReport filled by hand (not by verify(): the writers
// are tested on known values).
#include <clearstep/geometry/kinematics.h>
#include <clearstep/geometry/mesh.h>
#include <clearstep/geometry/profile.h>
#include <clearstep/geometry/robot_model.h>
#include <clearstep/planner/plan.h>
#include <clearstep/verify/report.h>
#include <clearstep/verify/scene.h>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <sys/wait.h>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace clearstep::test {

inline constexpr double kPi = 3.14159265358979323846;

/** Names that the fixture lets a test replace (for the escaping test). */
struct FixtureNames {
  std::string waist = "WAIST";
  std::string chest_joint = "CHEST_JOINT";
  std::string violation_detail = "interval [0.74, 0.76] s, \"deepest\" at 0.75 s";
};

struct ReportFixture {
  RobotProfile profile;
  RobotModel model;
  Plan plan;
  Scene scene;
  VerificationReport report;
};

namespace fixture_detail {

inline Eigen::Isometry3d translation(double x, double y, double z) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

/** A link with a box inertia and, when `box` is non-zero, that box as collision mesh at p_LG. */
inline Link link(const std::string& name, double mass, const Eigen::Vector3d& p_LG,
                 const Eigen::Vector3d& box, bool collision) {
  Link l;
  l.name = name;
  l.inertial.mass = mass;
  l.inertial.p_LCm = p_LG;
  l.inertial.I_Cm_L =
      (mass / 12.0 *
       Eigen::Vector3d(box.y() * box.y() + box.z() * box.z(), box.x() * box.x() + box.z() * box.z(),
                       box.x() * box.x() + box.y() * box.y()))
          .asDiagonal();
  if (collision) {
    LinkGeometry g;
    g.mesh = std::make_shared<const TriangleMesh>(makeBox(box));
    g.X_LG = translation(p_LG.x(), p_LG.y(), p_LG.z());
    g.source = "box";
    g.hash = meshHash(*g.mesh);
    l.collision.push_back(g);
  }
  return l;
}

inline Joint joint(const std::string& name, int parent, int child, const Eigen::Isometry3d& X_PJ,
                   const Eigen::Vector3d& axis, double lower, double upper, double velocity) {
  Joint j;
  j.name = name;
  j.type = JointType::Revolute;
  j.parent_link = parent;
  j.child_link = child;
  j.X_PJ = X_PJ;
  j.axis_J = axis;
  j.limits.has_position_limits = true;
  j.limits.lower = lower;
  j.limits.upper = upper;
  j.limits.velocity = velocity;
  j.limits.effort = 100;
  return j;
}

/** sin^2 bump on [a, b] (0 outside) and its derivative. */
inline double bump(double t, double a, double b) {
  if (t <= a || t >= b) return 0;
  const double s = std::sin(kPi * (t - a) / (b - a));
  return s * s;
}
inline double bumpRate(double t, double a, double b) {
  if (t <= a || t >= b) return 0;
  const double u = kPi * (t - a) / (b - a);
  return 2 * std::sin(u) * std::cos(u) * kPi / (b - a);
}

}  // namespace fixture_detail

/** The biped "report_biped": root `names.waist` (15 kg, box collision), chest (20 kg) on a
 *  pitch joint, and two 6-joint legs (hip yaw, roll, pitch, knee, ankle pitch, roll; thigh and
 *  shank 0.3 m; box collision meshes on thigh LINK2, shank LINK3 and foot LINK5). Total mass
 *  35 + 2 x 7.2 = 49.4 kg, legs 14.4 kg, so the upper body is 35 / 49.4 = 70.85 %. */
inline ReportFixture makeReportFixture(const FixtureNames& names = {}) {
  using namespace fixture_detail;
  const Eigen::Vector3d ex = Eigen::Vector3d::UnitX(), ey = Eigen::Vector3d::UnitY(),
                        ez = Eigen::Vector3d::UnitZ();
  std::vector<Link> links;
  std::vector<Joint> joints;
  links.push_back(link(names.waist, 15.0, {0, 0, 0.05}, {0.2, 0.3, 0.15}, true));
  links.push_back(link("CHEST", 20.0, {0, 0, 0.2}, {0.25, 0.35, 0.35}, true));
  joints.push_back(joint(names.chest_joint, 0, 1, translation(0, 0, 0.15), ey, -0.1, 1.0, 2.0));
  RobotProfile profile;
  profile.robot_name = "report_biped";
  profile.waist_link = names.waist;
  const double masses[6] = {0.5, 0.5, 2.5, 2.0, 0.4, 1.3};
  for (int side = 0; side < 2; ++side) {
    const bool right = side == 0;
    const double sy = right ? -1.0 : 1.0;
    const std::string prefix = right ? "RLEG_" : "LLEG_";
    const Eigen::Isometry3d places[6] = {
        translation(0, sy * 0.08, -0.05), Eigen::Isometry3d::Identity(),
        Eigen::Isometry3d::Identity(),    translation(0, 0, -0.3),
        translation(0, 0, -0.3),          Eigen::Isometry3d::Identity()};
    const Eigen::Vector3d axes[6] = {ez, ex, ey, ey, ey, ex};
    const double lim[6][2] = {{-0.7, 0.5},    {-0.5, 0.5}, {-2.1, 0.7},
                              {-0.03, 2.618}, {-1.3, 0.7}, {-0.35, 0.6}};
    const Eigen::Vector3d boxes[6] = {{0, 0, 0},          {0, 0, 0}, {0.1, 0.1, 0.26},
                                      {0.09, 0.09, 0.26}, {0, 0, 0}, {0.24, 0.138, 0.02}};
    const Eigen::Vector3d offsets[6] = {{0, 0, 0},     {0, 0, 0}, {0, 0, -0.15},
                                        {0, 0, -0.15}, {0, 0, 0}, {0.015, 0, -0.095}};
    LegProfile leg;
    leg.name = right ? "right" : "left";
    int parent = 0;
    for (int k = 0; k < 6; ++k) {
      const bool has_mesh = boxes[k].x() > 0;
      links.push_back(link(prefix + "LINK" + std::to_string(k), masses[k], offsets[k],
                           has_mesh ? boxes[k] : Eigen::Vector3d(0.05, 0.05, 0.05), has_mesh));
      const int child = static_cast<int>(links.size()) - 1;
      joints.push_back(joint(prefix + "JOINT" + std::to_string(k), parent, child, places[k],
                             axes[k], lim[k][0], lim[k][1], 4.0));
      leg.joints.push_back(joints.back().name);
      parent = child;
    }
    leg.thigh_link = prefix + "LINK2";
    leg.shank_link = prefix + "LINK3";
    leg.foot_link = prefix + "LINK5";
    leg.X_FS = translation(0, 0, -0.105);
    (right ? profile.right_leg : profile.left_leg) = leg;
  }
  profile.toe_length = 0.1356;
  profile.heel_length = 0.105;
  profile.ankle_height = 0.105;
  profile.sole_width = 0.138;
  profile.outline.thigh = {Point2(0, 0), Point2(0, -0.3)};
  profile.outline.shank = {Point2(0.05, 0.05), Point2(0.06, -0.25), Point2(-0.06, -0.25),
                           Point2(-0.05, 0.05)};
  profile.outline.foot = {Point2(0, 0), Point2(0.1356, -0.105), Point2(-0.105, -0.105)};
  profile.upper_body_joints = {names.chest_joint};
  profile.standing_waist_height = 0.6;
  RobotModel model("report_biped", std::move(links), std::move(joints));

  // The plan: the base moves forward 0.1 m/s at z = 0.728 (the ankles at h_f = 0.105 m above
  // the floor in the bent-knee posture: 0.728 - 0.05 - 2 x 0.3 cos 0.3 = 0.105); the right leg
  // swings in phase1 (0.5-1.0 s), the left in phase3 (1.5-2.0 s): hip pitch -0.5, knee +1.0, ankle
  // -0.5 rad at the middle of the swing, on top of a bent-knee posture (-0.3, 0.6, -0.3).
  std::vector<std::string> joint_names;
  for (int i = 0; i < model.nq(); ++i)
    joint_names.push_back(model.joints()[static_cast<std::size_t>(model.jointOfQ(i))].name);
  const auto qAt = [&](double t, bool rate) {
    Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nq());
    const double rb = rate ? bumpRate(t, 0.5, 1.0) : bump(t, 0.5, 1.0);
    const double lb = rate ? bumpRate(t, 1.5, 2.0) : bump(t, 1.5, 2.0);
    const double base[3] = {-0.3, 0.6, -0.3}, swing[3] = {-0.5, 1.0, -0.5};
    for (int k = 0; k < 3; ++k) {
      q[model.qIndex("RLEG_JOINT" + std::to_string(k + 2))] = (rate ? 0 : base[k]) + swing[k] * rb;
      q[model.qIndex("LLEG_JOINT" + std::to_string(k + 2))] = (rate ? 0 : base[k]) + swing[k] * lb;
    }
    q[model.qIndex(names.chest_joint)] = rate ? 0.2 : 0.2 * t;
    return q;
  };
  std::vector<PlanWaypoint> waypoints;
  for (int k = 0; k <= 16; ++k) {
    const double t = 0.125 * k;
    PlanWaypoint w;
    w.t = t;
    w.p_WB = Eigen::Vector3d(0.1 * t, 0, 0.728);
    w.v_WB = Eigen::Vector3d(0.1, 0, 0);
    w.q = qAt(t, false);
    w.qdot = qAt(t, true);
    waypoints.push_back(w);
  }
  std::vector<SupportInterval> support = {{0.0, 0.5, Support::Double, "approach"},
                                          {0.5, 1.0, Support::Left, "phase1"},
                                          {1.0, 1.5, Support::Double, "phase2"},
                                          {1.5, 2.0, Support::Right, "phase3"}};
  Plan plan("report_biped", joint_names, std::move(waypoints), std::move(support));
  plan.obstacle = Obstacle{0.05, 0.15, 1.0};
  plan.obstacle_x = 0.25;
  plan.generator = "report fixture (tests/reports/report_fixture.h)";
  StepOverParameters p;
  p.step_length = 0.4;
  p.obstacle_distance = 0.2;
  p.alpha2 = -0.1;
  p.alpha3 = 0.15;
  p.front_foot = {{0, 0.105, 0}, {0.05, 0.3, -0.1}, {0.35, 0.3, 0.15}, {0.4, 0.105, 0}};
  p.rear_foot = {{0, 0.105, 0}, {0.06, 0.28, 0.05}, {0.34, 0.29, 0.12}, {0.4, 0.105, 0}};
  p.waist_height = 0.728;
  plan.parameters = p;
  plan.log = {{"s_l = 0.420 m, waist 0.728 m", "sagittal collision: right shank", "s_l -= 0.020 m"},
              {"s_l = 0.400 m, waist 0.728 m", "ok", ""}};
  Scene scene = sceneFromPlan(plan);

  VerificationReport r;
  r.verdict = Verdict::Unsafe;
  r.summary = "2 violation(s); first: obstacle RLEG_LINK3 / obstacle at t = 0.75 s";
  Violation hit;
  hit.kind = CheckKind::Obstacle;
  hit.t = 0.75;
  hit.a = "RLEG_LINK3";
  hit.b = "obstacle";
  hit.signed_distance = -0.0021;
  hit.amount = 0.0121;
  hit.p_WA = Eigen::Vector3d(0.262, -0.08, 0.148);
  hit.p_WB = Eigen::Vector3d(0.262, -0.08, 0.1501);
  hit.normal = Eigen::Vector3d(0, 0, 1);
  hit.triangle_a = 4;
  hit.triangle_b = 7;
  hit.decided_exactly = true;
  hit.detail = names.violation_detail;
  Violation limit;
  limit.kind = CheckKind::JointPosition;
  limit.t = 1.8;
  limit.a = "LLEG_JOINT3";
  limit.amount = 0.012;
  limit.detail = "q = 2.630 rad > upper 2.618 rad, over [1.79, 1.81] s";
  r.violations = {hit, limit};
  r.first_violation = hit;
  r.worst_violation = hit;
  Violation undecided;
  undecided.kind = CheckKind::SelfCollision;
  undecided.t = 1.2;
  undecided.a = "RLEG_LINK2";
  undecided.b = "LLEG_LINK2";
  undecided.signed_distance = 0.0049999;
  undecided.p_WA = Eigen::Vector3d(0.12, -0.03, 0.4);
  undecided.p_WB = Eigen::Vector3d(0.12, 0.03, 0.4);
  undecided.normal = Eigen::Vector3d(0, 1, 0);
  undecided.detail = "bisection depth limit 30 reached";
  r.undecided = {undecided};
  const auto pair = [](CheckKind kind, const std::string& a, const std::string& b, double margin,
                       double dmin, double tmin, double lower, double fraction, std::size_t queries,
                       bool violated, bool und) {
    PairResult pr;
    pr.kind = kind;
    pr.a = a;
    pr.b = b;
    pr.margin = margin;
    pr.min_distance = dmin;
    pr.t_min = tmin;
    pr.certified_lower_bound = lower;
    pr.certified_fraction = fraction;
    pr.checked_duration = 2.0;
    pr.queries = queries;
    pr.violated = violated;
    pr.undecided = und;
    return pr;
  };
  r.pairs = {pair(CheckKind::Obstacle, "RLEG_LINK3", "obstacle", 0.01, -0.0021, 0.75, -0.004, 0.97,
                  812, true, false),
             pair(CheckKind::Obstacle, "RLEG_LINK5", "obstacle", 0.01, 0.0312, 0.7, 0.0301, 1.0, 95,
                  false, false),
             pair(CheckKind::Obstacle, "LLEG_LINK3", "obstacle", 0.01, 0.041, 1.75, 0.039, 1.0, 120,
                  false, false),
             pair(CheckKind::SelfCollision, "RLEG_LINK2", "LLEG_LINK2", 0.005, 0.0049999, 1.2,
                  0.0049, 0.98, 4000, false, true),
             pair(CheckKind::Floor, "RLEG_LINK5", "floor", -0.001, 0.0, 0.0, -0.0005, 1.0, 60,
                  false, false)};
  for (int k = 0; k <= 8; ++k) {
    ClearanceSample c;
    c.t = 0.25 * k;
    const bool swing_right = c.t > 0.5 && c.t < 1.0;
    c.a = swing_right ? "RLEG_LINK3" : (c.t > 1.0 ? "RLEG_LINK2" : "RLEG_LINK5");
    c.b = swing_right ? "obstacle" : (c.t > 1.0 ? "LLEG_LINK2" : "floor");
    c.clearance = swing_right ? -0.0121 : 0.001 * (k + 1);
    r.clearance.push_back(c);
  }
  r.certified_fraction = 0.97;
  r.exact.queries = 12;
  r.exact.confirmed = 11;
  r.exact.disagreements = 1;
  r.exact.disagreement_list = {"t=0.750 RLEG_LINK3/obstacle: FCL 1e-7, CGAL touching"};
  SagittalConfusion thigh;
  thigh.part = "RLEG thigh";
  thigh.both_safe = 1990;
  thigh.both_unsafe = 0;
  thigh.safe2d_unsafe3d = 0;
  thigh.unsafe2d_safe3d = 11;
  SagittalConfusion shank;
  shank.part = "RLEG shank";
  shank.both_safe = 1980;
  shank.both_unsafe = 15;
  shank.safe2d_unsafe3d = 6;
  shank.unsafe2d_safe3d = 0;
  shank.miss_times = {0.744, 0.745, 0.746, 0.754, 0.755, 0.756};
  r.sagittal = {thigh, shank};
  std::vector<double> balance_times;
  for (int k = 0; k <= 20; ++k) balance_times.push_back(0.1 * k);
  balance_times.insert(balance_times.begin() + 2, 0.125);  // halfway between clearance samples
  for (double t : balance_times) {
    BalanceSample b;
    b.t = t;
    b.com_xy = Eigen::Vector2d(0.1 * t + 0.01, 0.04 * std::sin(kPi * t));
    b.zmp_xy = Eigen::Vector2d(0.1 * t + 0.015, 0.05 * std::sin(kPi * t));
    b.com_margin = 0.03 - 0.01 * std::abs(std::sin(kPi * t));
    b.zmp_margin = 0.025 - 0.012 * std::abs(std::sin(kPi * t));
    r.balance.push_back(b);
  }
  r.min_com_margin = 0.02;
  r.min_zmp_margin = 0.013;
  r.samples = 2001;
  r.duration = 2.0;
  r.settings = {{"obstacle_margin_m", "0.01"},
                {"self_margin_m", "0.005"},
                {"balance_margin_m", "0"},
                {"sample_period_s", "0.001"}};
  r.versions = {{"clearstep", "0.1.0"}, {"fcl", "0.7.0"}, {"cgal", "5.5.1"}};
  for (const Link& l : model.links())
    if (!l.collision.empty()) r.mesh_hashes[l.name] = l.collision.front().hash;
  r.certified = {"collision: 5 pairs (obstacle, self, floor) in continuous time"};
  r.sampled = {"joint limits: at samples and at the extrema of the polynomial pieces",
               "balance (CoM, ZMP): at samples"};
  return ReportFixture{std::move(profile), std::move(model), std::move(plan), std::move(scene),
                       std::move(r)};
}

/** A report with a given verdict and nothing else (for the banner and JUnit tests). */
inline VerificationReport verdictOnly(Verdict v, const std::string& summary) {
  VerificationReport r;
  r.verdict = v;
  r.summary = summary;
  r.certified_fraction = v == Verdict::CertifiedSafe ? 1.0 : 0.5;
  return r;
}

/** A fresh directory under the system temp dir, removed when the object dies. */
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& tag) {
    static std::mt19937_64 rng(std::random_device{}());
    path_ = std::filesystem::temp_directory_path() /
            ("clearstep-reports-" + tag + "-" + std::to_string(rng()));
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

inline std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void writeText(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

/** A path in the source tree (the parent of meshes/). */
inline std::string repoPath(const std::string& relative) {
  return (std::filesystem::path(CLEARSTEP_MESHES_DIR).parent_path() / relative).string();
}

inline std::string goldenPath(const std::string& name) {
  return std::string(CLEARSTEP_TEST_DATA_DIR) + "/reports/" + name;
}

/** With CLEARSTEP_UPDATE_GOLDEN=1 a golden test rewrites its file instead of comparing (then
 *  the new file must be reviewed by hand before it is committed). */
inline bool updateGolden() {
  const char* v = std::getenv("CLEARSTEP_UPDATE_GOLDEN");
  return v && std::string(v) == "1";
}

/** Runs a shell command, returning its exit status and (stdout + stderr) text. */
inline int runCommand(const std::string& command, std::string* output = nullptr) {
  ScratchDir dir("cmd");
  const std::string out = dir.file("out.txt");
  const int status = std::system((command + " >" + out + " 2>&1").c_str());
  if (output) *output = readText(out);
  if (status == -1) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

inline bool haveProgram(const std::string& name) { return runCommand("command -v " + name) == 0; }

}  // namespace clearstep::test
