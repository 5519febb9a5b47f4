// The feasibility analysis and its committed table (meshes/hrp2/feasibility.json).
//
// Oracles: the 3D forward kinematics, the model's CoM and the exact (CGAL) predicates re-check
// every committed configuration independently of the planar model that produced it; the
// separating-axis measure is compared with the exact predicates and a brute-force distance;
// invariants (h_max non-increasing, the containment behind the monotone repair, interpolation
// exact at the grid, w_max inverting h_max); determinism over thread counts; re-solving grid
// points against the committed golden rows (tolerance stated there); bad files.
#include <clearstep/geometry/kinematics.h>
#include <clearstep/geometry/predicates.h>
#include <clearstep/geometry/robot_loader.h>
#include <clearstep/planner/feasibility.h>

#include "../../planner/src/feasibility_internal.h"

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

const std::string kMeshes = CLEARSTEP_MESHES_DIR;
const std::string kTablePath = kMeshes + "/hrp2/feasibility.json";

/** The bundled HRP-2, its profile and the committed table, loaded once. */
struct Hrp2 {
  RobotModel model;
  RobotProfile profile;
  FeasibilityTable table;
};

const Hrp2& hrp2() {
  static const Hrp2 h = [] {
    RobotModel m = loadRobot(kMeshes + "/hrp2/hrp2.urdf");
    RobotProfile p = loadProfile(kMeshes + "/hrp2/hrp2_profile.json", m);
    FeasibilityTable t = readFeasibilityTable(kTablePath);
    return Hrp2{std::move(m), std::move(p), std::move(t)};
  }();
  return h;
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

Point2 xz(const Eigen::Vector3d& p) { return {p.x(), p.z()}; }

std::vector<Point2> project(const std::vector<Point2>& outline, const Eigen::Isometry3d& X_WF) {
  std::vector<Point2> out;
  for (const Point2& p : outline) out.push_back(xz(X_WF * Eigen::Vector3d(p.x(), 0.0, p.y())));
  return out;
}

bool hits(const std::vector<Point2>& part, const Rect2& r) {
  return part.size() == 2 ? segmentIntersectsRect(part[0], part[1], r, Arithmetic::Exact)
                          : polygonIntersectsRect(part, r, Arithmetic::Exact);
}

int childLink(const RobotModel& m, const std::string& joint) {
  return m.joints()[static_cast<std::size_t>(m.jointIndex(joint))].child_link;
}

/** What is wrong with one snapshot of a row, checked with the 3D model (feasibility.h's
 *  constraints; no planar code involved). Empty when it satisfies every constraint. */
std::vector<std::string> recheckSnapshot(const Hrp2& h, const FeasibilityRow& row,
                                         const FeasibilitySnapshot& s) {
  std::vector<std::string> problems;
  auto fail = [&](const std::string& what) { problems.push_back(s.name + ": " + what); };
  const RobotModel& m = h.model;
  const FeasibilityOptions& o = h.table.options;
  const SagittalRobotModel& sm = h.table.sagittal_model;
  Eigen::VectorXd q = standingConfiguration(h.profile, m);
  for (const LegProfile* leg : {&h.profile.right_leg, &h.profile.left_leg})
    for (const std::string& j : leg->joints) q[m.qIndex(j)] = 0.0;
  for (std::size_t k = 0; k < 3; ++k) {
    q[m.qIndex(sm.lead.joints[k])] = s.q_lead[k];
    q[m.qIndex(sm.rear.joints[k])] = s.q_rear[k];
  }
  // Joint ranges (the model's), and the knee bound of the options.
  for (const LegProfile* leg : {&h.profile.right_leg, &h.profile.left_leg})
    for (const std::string& name : leg->joints) {
      const Joint& j = m.joints()[static_cast<std::size_t>(m.jointIndex(name))];
      if (!(q[j.q_index] >= j.limits.lower && q[j.q_index] <= j.limits.upper))
        fail(name + " = " + std::to_string(q[j.q_index]) + " rad outside its range");
    }
  if (!(s.q_lead[1] * sm.lead.sign[1] >= o.min_knee_flexion)) fail("lead knee below the bound");
  if (!(s.q_rear[1] * sm.rear.sign[1] >= o.min_knee_flexion)) fail("rear knee below the bound");

  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.translation() = Eigen::Vector3d(s.p_W_waist.x(), 0.0, s.p_W_waist.y());
  const std::vector<Eigen::Isometry3d> X_WL = forwardKinematics(m, X_WB, q);

  const bool lead_swings = s.name.rfind("phase1_crossing", 0) == 0;
  const bool rear_swings = s.name.rfind("phase3_crossing", 0) == 0;
  const double x_o = row.obstacle_distance, w = row.depth, c = o.clearance;
  const Rect2 rect{x_o - c, 0.0, x_o + w + c, row.h_max + c};
  std::array<double, 2> sole_x{};
  for (int li = 0; li < 2; ++li) {
    const LegProfile& leg = li == 0 ? h.profile.right_leg : h.profile.left_leg;
    const SagittalLegModel& sleg = li == 0 ? sm.lead : sm.rear;
    const bool swings = li == 0 ? lead_swings : rear_swings;
    const auto pose = [&](int link) -> const Eigen::Isometry3d& {
      return X_WL[static_cast<std::size_t>(link)];
    };
    const Eigen::Vector3d knee = pose(childLink(m, sleg.joints[1])).translation();
    const Eigen::Vector3d ankle = pose(childLink(m, sleg.joints[2])).translation();
    std::vector<std::vector<Point2>> parts = {
        project(h.profile.outline.thigh, pose(m.linkIndex(leg.thigh_link))),
        project(h.profile.outline.shank, pose(m.linkIndex(leg.shank_link))),
        project(h.profile.outline.foot, pose(childLink(m, leg.joints.back())))};
    if (o.close_shank_gap) parts.push_back({xz(knee), xz(ankle)});
    for (std::size_t p = 0; p < parts.size(); ++p)
      if (hits(parts[p], rect))
        fail(leg.name + " part " + std::to_string(p) + " meets the obstacle");
    // The planar model's ankle agrees with the 3D kinematics.
    const Point2 planar_ankle = li == 0 ? s.p_W_lead_ankle : s.p_W_rear_ankle;
    if (!((xz(ankle) - planar_ankle).norm() < 1e-9)) fail(leg.name + " ankle differs from 3D FK");
    const Eigen::Isometry3d X_WS = pose(m.linkIndex(leg.foot_link)) * leg.X_FS;
    sole_x[static_cast<std::size_t>(li)] = X_WS.translation().x();
    if (swings) {
      for (const auto& part : parts)
        for (const Point2& p : part)
          if (!(p.y() >= 0.0)) fail(leg.name + " swing leg below the floor");
      // The crossing snapshot's ankle is at the obstacle's centre plus an offset.
      bool at_offset = false;
      for (double d : o.crossing_offsets)
        at_offset = at_offset || std::abs(ankle.x() - (x_o + 0.5 * w + d)) < 1e-9;
      if (!at_offset) fail(leg.name + " swing ankle x " + std::to_string(ankle.x()));
    } else {
      // Flat on the floor, at x = 0 or x = s.
      if (!(std::abs(X_WS.translation().z()) < 1e-9)) fail(leg.name + " sole off the floor");
      if (!(std::abs(X_WS.linear()(2, 2) - 1.0) < 1e-12)) fail(leg.name + " sole not flat");
      const double x = X_WS.translation().x();
      if (!(std::abs(x) < 1e-9 || std::abs(x - row.step_length) < 1e-9))
        fail(leg.name + " sole at x = " + std::to_string(x));
    }
  }
  // Static balance with the model's full mass distribution.
  const double com = centerOfMass(m, X_WL).x();
  if (!(std::abs(com - s.com_x) < 1e-9)) fail("planar CoM disagrees with the 3D model");
  const double d1 = h.profile.toe_length, d2 = h.profile.heel_length;
  double lo = 0, hi = 0;
  switch (s.support) {
    case SnapshotSupport::Front:
      lo = sole_x[0] - d2;
      hi = sole_x[0] + d1;
      break;
    case SnapshotSupport::Rear:
      lo = sole_x[1] - d2;
      hi = sole_x[1] + d1;
      break;
    case SnapshotSupport::Both:
      lo = std::min(sole_x[0], sole_x[1]) - d2;
      hi = std::max(sole_x[0], sole_x[1]) + d1;
      break;
  }
  if (!(com > lo + o.balance_margin && com < hi - o.balance_margin))
    fail("CoM x " + std::to_string(com) + " outside the support [" + std::to_string(lo) + ", " +
         std::to_string(hi) + "]");
  return problems;
}

std::vector<std::string> recheckRow(const Hrp2& h, const FeasibilityRow& row) {
  std::vector<std::string> all;
  for (const FeasibilitySnapshot& s : row.snapshots)
    for (std::string& p : recheckSnapshot(h, row, s)) all.push_back(std::move(p));
  return all;
}

std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (const std::string& s : v) out += "\n  " + s;
  return out;
}

// ---------------------------------------------------------------- sagittal model

TEST(SagittalModel, Hrp2DimensionsMassesAndLimits) {
  const Hrp2& h = hrp2();
  const SagittalRobotModel sm = makeSagittalRobotModel(h.model, h.profile);
  // hrp2.md: thigh 0.300, shank 0.300 along -z, sole 0.105 below the ankle, hip at the waist.
  for (const SagittalLegModel* leg : {&sm.lead, &sm.rear}) {
    EXPECT_NEAR((leg->p_HK - Point2(0, -0.3)).norm(), 0, 1e-12) << leg->name;
    EXPECT_NEAR((leg->p_KA - Point2(0, -0.3)).norm(), 0, 1e-12) << leg->name;
    EXPECT_NEAR((leg->p_AS - Point2(0, -0.105)).norm(), 0, 1e-12) << leg->name;
    EXPECT_NEAR(leg->p_WH.norm(), 0, 1e-12) << leg->name;
    EXPECT_NEAR(leg->lower[0], -125 * M_PI / 180, 1e-12);
    EXPECT_NEAR(leg->upper[1], 150 * M_PI / 180, 1e-12);
    EXPECT_NEAR(leg->lower[2], -75 * M_PI / 180, 1e-12);
    // Leg link masses of [M]: thigh LINK2, shank LINK3, foot LINK4 + LINK5.
    EXPECT_NEAR(leg->thigh_body.mass, 2.07632, 1e-9);
    EXPECT_NEAR(leg->shank_body.mass, 1.74762, 1e-9);
    EXPECT_NEAR(leg->foot_body.mass, 0.65375 + 1.63877, 1e-9);
  }
  EXPECT_EQ(sm.lead.joints[0], "RLEG_JOINT2");
  EXPECT_EQ(sm.rear.joints[2], "LLEG_JOINT4");
  EXPECT_NEAR(sm.total_mass, h.model.totalMass(), 1e-9);
  const double legs =
      2 * (sm.lead.thigh_body.mass + sm.lead.shank_body.mass + sm.lead.foot_body.mass);
  EXPECT_NEAR(sm.waist_body.mass + legs, sm.total_mass, 1e-9);
}

TEST(SagittalModel, CommittedTableWasMadeForTheBundledModelAndTheDefaults) {
  // Golden: the table must be regenerated (clearstep feasibility) when the model or the
  // default options change.
  const Hrp2& h = hrp2();
  FeasibilityTable now{h.table.robot_name,
                       h.table.generator,
                       FeasibilityOptions{},
                       makeSagittalRobotModel(h.model, h.profile),
                       {}};
  FeasibilityTable committed = h.table;
  committed.rows.clear();
  EXPECT_EQ(feasibilityToJson(committed), feasibilityToJson(now));
  EXPECT_EQ(h.table.robot_name, h.model.name());
}

// ---------------------------------------------------------------- separation measure

TEST(SeparationMeasure, SignAgreesWithExactPredicatesAndBoundsTheDistance) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int separated = 0, overlapping = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const detail::Box box{-0.2, 0.2, 0.3};
    const Rect2 rect{box.x0, 0.0, box.x1, box.h};
    std::vector<Point2> piece;
    const int n = trial % 2 == 0 ? 2 : 3;
    for (int i = 0; i < n; ++i) piece.emplace_back(u(rng), 0.15 + 0.6 * u(rng));
    if (n == 3 && signedArea2(piece[0], piece[1], piece[2]) < 0) std::swap(piece[1], piece[2]);
    if (n == 3 && std::abs(signedArea2(piece[0], piece[1], piece[2])) < 1e-6) continue;
    const double sep = detail::separation(piece, box);
    const bool hit = hits(piece, rect);
    if (sep > 1e-12) {
      EXPECT_FALSE(hit) << trial;
      ++separated;
      // A lower bound of the Euclidean distance: every rectangle corner and edge point is at
      // least sep away from the piece's vertices (brute force on a fine sampling of both).
      double dist = 1e9;
      const std::array<Point2, 4> corners = {Point2(box.x0, 0), Point2(box.x1, 0),
                                             Point2(box.x1, box.h), Point2(box.x0, box.h)};
      for (std::size_t i = 0; i < piece.size(); ++i)
        for (std::size_t k = 0; k < 4; ++k)
          for (int a = 0; a <= 50; ++a)
            for (int b = 0; b <= 50; ++b) {
              const Point2 p = piece[i] + (piece[(i + 1) % piece.size()] - piece[i]) * (a / 50.0);
              const Point2 r = corners[k] + (corners[(k + 1) % 4] - corners[k]) * (b / 50.0);
              dist = std::min(dist, (p - r).norm());
            }
      EXPECT_LE(sep, dist + 1e-12) << trial;
    } else if (sep < -1e-12) {
      EXPECT_TRUE(hit) << trial;
      ++overlapping;
    }
  }
  EXPECT_GT(separated, 500);
  EXPECT_GT(overlapping, 500);
}

TEST(SeparationMeasure, LowestPointInSlabIsTheExactHeightLimit) {
  // Metamorphic: an obstacle just below the lowest point of a piece within its slab misses it,
  // one just above meets it (exact predicates).
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  int checked = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::vector<Point2> piece;
    const int n = trial % 2 == 0 ? 2 : 3;
    for (int i = 0; i < n; ++i) piece.emplace_back(u(rng), 0.3 + u(rng));
    if (n == 3 && signedArea2(piece[0], piece[1], piece[2]) < 0) std::swap(piece[1], piece[2]);
    if (n == 3 && std::abs(signedArea2(piece[0], piece[1], piece[2])) < 1e-6) continue;
    const double x0 = -0.1, x1 = 0.05;
    const double low = detail::lowestInSlab(piece, x0, x1);
    if (!std::isfinite(low)) {
      EXPECT_FALSE(hits(piece, Rect2{x0, 0.0, x1, 10.0})) << trial;
      continue;
    }
    if (low < 1e-6) continue;
    EXPECT_FALSE(hits(piece, Rect2{x0, 0.0, x1, low - 1e-9})) << trial;
    EXPECT_TRUE(hits(piece, Rect2{x0, 0.0, x1, low + 1e-9})) << trial;
    ++checked;
  }
  EXPECT_GT(checked, 300);
}

// ---------------------------------------------------------------- the committed table

TEST(FeasibilityTableFile, EveryRowIsFeasibleByAnIndependentCheck) {
  const Hrp2& h = hrp2();
  ASSERT_EQ(h.table.rows.size(), FeasibilityOptions::defaultDepths().size());
  std::size_t snapshots = 0;
  for (const FeasibilityRow& row : h.table.rows) {
    ASSERT_FALSE(row.snapshots.empty());
    snapshots += row.snapshots.size();
    const std::vector<std::string> problems = recheckRow(h, row);
    EXPECT_TRUE(problems.empty()) << "depth " << row.depth << ":" << join(problems);
    // Tight: 0.1 mm higher, the same configuration meets the obstacle (the checker can fail,
    // and h_max is the configuration's own limit, not a conservative value).
    FeasibilityRow higher = row;
    higher.h_max += 1e-4;
    const std::vector<std::string> higher_problems = recheckRow(h, higher);
    EXPECT_FALSE(higher_problems.empty()) << "depth " << row.depth;
    for (const std::string& p : higher_problems)
      EXPECT_NE(p.find("meets the obstacle"), std::string::npos) << p;
    // The obstacle lies between the rear toe and the front heel.
    EXPECT_GE(row.obstacle_distance, h.profile.toe_length);
    EXPECT_LE(row.obstacle_distance + row.depth, row.step_length - h.profile.heel_length);
  }
  EXPECT_EQ(snapshots,
            h.table.rows.size() * (4 + 2 * h.table.options.crossing_offsets.size() +
                                   static_cast<std::size_t>(h.table.options.phase2_samples)));
}

TEST(FeasibilityTableFile, RecheckCatchesEachKindOfViolation) {
  // The re-check used above must be able to fail on each constraint it claims to check.
  const Hrp2& h = hrp2();
  const FeasibilityRow& row = h.table.rows[4];
  auto problemsWith = [&](auto edit) {
    FeasibilityRow r = row;
    edit(r);
    return join(recheckRow(h, r));
  };
  expectContains(problemsWith([](FeasibilityRow& r) { r.snapshots[0].q_lead[1] = 2.7; }),
                 "RLEG_JOINT3");
  expectContains(problemsWith([](FeasibilityRow& r) { r.snapshots[0].p_W_waist.y() += 0.01; }),
                 "sole off the floor");
  expectContains(problemsWith([](FeasibilityRow& r) {
                   for (FeasibilitySnapshot& s : r.snapshots)  // CoM over the front sole
                     if (s.name == "phase2_end") s.support = SnapshotSupport::Rear;
                 }),
                 "phase2_end: CoM x");
  expectContains(problemsWith([](FeasibilityRow& r) { r.obstacle_distance = 0.0; }),
                 "meets the obstacle");
}

TEST(FeasibilityTableFile, HeightIsNonIncreasingInDepth) {
  // Physics: an obstacle of depth w contains one of depth w' < w centred at the same x, so
  // h_max(w') >= h_max(w). The table holds it by the monotone repair; the next test checks
  // the premise of the repair.
  const auto& rows = hrp2().table.rows;
  for (std::size_t i = 1; i < rows.size(); ++i)
    EXPECT_LE(rows[i].h_max, rows[i - 1].h_max) << "at depth " << rows[i].depth;
  // And it does decrease overall: 1 cm deep is much easier than 30 cm deep.
  EXPECT_GT(rows.front().h_max, rows.back().h_max + 0.05);
}

TEST(FeasibilityTableFile, DeeperSolutionClearsEveryNarrowerCentredObstacle) {
  const Hrp2& h = hrp2();
  const auto& rows = h.table.rows;
  for (std::size_t i = 1; i < rows.size(); i += 7) {
    FeasibilityRow narrower = rows[i];
    narrower.depth = rows[i - 1].depth;
    narrower.obstacle_distance += 0.5 * (rows[i].depth - narrower.depth);
    // The crossing offsets refer to the same centre, so the whole re-check applies.
    const std::vector<std::string> problems = recheckRow(h, narrower);
    EXPECT_TRUE(problems.empty()) << "depth " << narrower.depth << ":" << join(problems);
  }
}

TEST(FeasibilityTableFile, InterpolationIsExactAtTheGridAndInvertible) {
  const FeasibilityTable& t = hrp2().table;
  for (const FeasibilityRow& r : t.rows) {
    EXPECT_EQ(t.hMax(r.depth), r.h_max);
    EXPECT_EQ(t.stepLength(r.depth), r.step_length);
    EXPECT_EQ(t.obstacleDistance(r.depth), r.obstacle_distance);
    EXPECT_EQ(t.waistEndPhase1(r.depth),
              Eigen::Vector2d(r.waist_x_end_phase1, r.waist_z_end_phase1));
  }
  for (std::size_t i = 0; i + 1 < t.rows.size(); ++i) {
    const FeasibilityRow &a = t.rows[i], &b = t.rows[i + 1];
    const double w = 0.5 * (a.depth + b.depth);
    EXPECT_NEAR(t.hMax(w), 0.5 * (a.h_max + b.h_max), 1e-15);
    if (a.h_max > b.h_max) {  // strictly decreasing segment: w_max inverts h_max
      EXPECT_NEAR(t.wMax(t.hMax(w)), w, 1e-12) << w;
      if (i == 0 || t.rows[i - 1].h_max > a.h_max) {
        EXPECT_NEAR(t.wMax(a.h_max), a.depth, 1e-12);
      }
    }
  }
}

TEST(FeasibilityTableFile, RoundTripsExactly) {
  const FeasibilityTable& t = hrp2().table;
  const std::string text = feasibilityToJson(t);
  EXPECT_EQ(feasibilityToJson(parseFeasibilityJson(text, "round trip")), text);
  std::ifstream in(kTablePath, std::ios::binary);
  const std::string file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, file) << "the committed file is not in the writer's canonical form";
}

TEST(FeasibilityTableFile, ResolvedGridPointsMatchTheCommittedRows) {
  // Golden comparison. Each depth is solved on its own with the recorded options and its own
  // seed, so re-solving reproduces the committed first-pass result; tolerance 1 mm on h (and
  // 1 cm on s, x_o), for other compilers or flags that change rounding and so the search path.
  // The committed h_max may only be higher (the monotone repair never lowers a row).
  const Hrp2& h = hrp2();
  FeasibilityOptions o = h.table.options;
  o.depths = {0.05, 0.16, 0.27};
  o.jobs = 2;
  const FeasibilityTable again = computeFeasibility(h.model, h.profile, o);
  for (const FeasibilityRow& r : again.rows) {
    const FeasibilityRow* committed = nullptr;
    for (const FeasibilityRow& c : h.table.rows)
      if (c.depth == r.depth) committed = &c;
    ASSERT_NE(committed, nullptr) << r.depth;
    EXPECT_NEAR(r.h_independent, committed->h_independent, 1e-3) << r.depth;
    EXPECT_GE(committed->h_max, r.h_max - 1e-3) << r.depth;
    if (!committed->repaired) {
      EXPECT_NEAR(r.step_length, committed->step_length, 1e-2) << r.depth;
      EXPECT_NEAR(r.obstacle_distance, committed->obstacle_distance, 1e-2) << r.depth;
    }
  }
}

// ---------------------------------------------------------------- computation

TEST(ComputeFeasibility, ResultsDoNotDependOnTheThreadCount) {
  const Hrp2& h = hrp2();
  FeasibilityOptions o;
  o.depths = {0.04, 0.05, 0.2};
  o.global_evaluations = 3000;
  o.global_restarts = 1;
  o.local_evaluations = 2000;
  o.solve_phases_separately = false;
  o.jobs = 1;
  const std::string one = feasibilityToJson(computeFeasibility(h.model, h.profile, o));
  o.jobs = 3;
  const std::string three = feasibilityToJson(computeFeasibility(h.model, h.profile, o));
  // jobs is not recorded, so the whole files must be equal.
  EXPECT_EQ(one, three);
}

TEST(ComputeFeasibility, ReportsProgressForEveryDepthAndRejectsBadOptions) {
  const Hrp2& h = hrp2();
  FeasibilityOptions o;
  o.depths = {0.1, 0.2};
  o.global_evaluations = 500;
  o.global_restarts = 1;
  o.local_evaluations = 500;
  o.solve_phases_separately = false;
  int calls = 0;
  computeFeasibility(h.model, h.profile, o, [&calls](const FeasibilityProgress& p) {
    ++calls;
    EXPECT_EQ(p.total, 2);
    EXPECT_EQ(p.completed, calls);
  });
  EXPECT_EQ(calls, 2);

  FeasibilityOptions bad;
  bad.depths = {0.1, 0.05};
  expectContains(messageOf<std::invalid_argument>([&] { validateFeasibilityOptions(bad); }),
                 "validateFeasibilityOptions(): depths[1] = 0.05 m does not increase");
  bad = {};
  bad.global_algorithm = "LD_MMA";
  expectContains(
      messageOf<std::invalid_argument>([&] { computeFeasibility(h.model, h.profile, bad); }),
      "global_algorithm 'LD_MMA'");
  bad = {};
  bad.crossing_offsets = {0.1, 0.0};
  expectContains(messageOf<std::invalid_argument>([&] { validateFeasibilityOptions(bad); }),
                 "crossing_offsets[1] = 0 m does not increase");
}

// ---------------------------------------------------------------- interpolation

FeasibilityTable syntheticTable(std::vector<std::pair<double, double>> wh) {
  FeasibilityTable t;
  for (const auto& [w, h] : wh) {
    FeasibilityRow r;
    r.depth = w;
    r.h_max = h;
    r.step_length = 0.3 + w;
    r.obstacle_distance = 0.2 - w;
    r.waist_x_end_phase1 = 0.1;
    r.waist_z_end_phase1 = 0.6 - w;
    t.rows.push_back(r);
  }
  return t;
}

TEST(FeasibilityTableInterpolation, ClosedFormsPlateausAndRanges) {
  const FeasibilityTable t = syntheticTable({{0.1, 0.3}, {0.2, 0.2}, {0.3, 0.2}, {0.4, 0.1}});
  EXPECT_NEAR(t.hMax(0.15), 0.25, 1e-15);
  EXPECT_NEAR(t.stepLength(0.35), 0.65, 1e-15);
  EXPECT_NEAR(t.waistEndPhase1(0.25).y(), 0.35, 1e-15);
  EXPECT_NEAR(t.wMax(0.25), 0.15, 1e-15);
  EXPECT_EQ(t.wMax(0.2), 0.3);  // plateau: its deep end
  EXPECT_NEAR(t.wMax(0.15), 0.35, 1e-15);
  EXPECT_EQ(t.wMax(0.05), 0.4);  // below the deepest h_max: clamped to the last depth
  EXPECT_FALSE(t.coversHeight(0.05));
  EXPECT_TRUE(t.coversHeight(0.15));
  expectContains(
      messageOf<std::invalid_argument>([&] { t.hMax(0.45); }),
      "FeasibilityTable::hMax(): depth 0.45 m is outside the table's range [0.1, 0.4] m");
  expectContains(messageOf<std::invalid_argument>([&] { t.wMax(0.31); }),
                 "FeasibilityTable::wMax(): height 0.31 m is above h_max 0.3 m");
  expectContains(messageOf<std::invalid_argument>([&] { t.hMax(std::nan("")); }), "depth nan m");
  expectContains(messageOf<std::invalid_argument>([&] { FeasibilityTable{}.wMax(0.1); }),
                 "the table is empty");
}

// ---------------------------------------------------------------- bad files

class FeasibilityBadFile : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("clearstep_feasibility_test_" + std::to_string(static_cast<long>(::getpid())));
    fs::create_directories(dir_);
    std::ifstream in(kTablePath, std::ios::binary);
    good_.assign((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  /** The committed file with the first occurrence of `from` replaced by `to`. */
  std::string variant(const std::string& from, const std::string& to) {
    std::string text = good_;
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    const fs::path p = dir_ / "table.json";
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
  std::string readError(const std::string& path) {
    return messageOf<std::invalid_argument>([&] { readFeasibilityTable(path); });
  }
  fs::path dir_;
  std::string good_;
};

TEST_F(FeasibilityBadFile, MessagesNameTheFileTheFieldAndTheValue) {
  std::string p =
      variant("\"schema\": \"clearstep-feasibility/1\"", "\"schema\": \"clearstep-feasibility/9\"");
  std::string e = readError(p);
  expectContains(
      e, "readFeasibilityTable(): " + p + ": field 'schema' is \"clearstep-feasibility/9\"");

  const std::string h0 = "\"h_max\": " + [&] {
    const std::size_t at = good_.find("\"h_max\": ") + 9;
    return good_.substr(at, good_.find_first_of(",\n", at) - at);
  }();
  e = readError(variant(h0, "\"h_max\": -0.5"));
  expectContains(e, "field 'rows[0].h_max' must be > 0, got -0.5");
  e = readError(variant(h0, "\"h_max\": \"high\""));
  expectContains(e, "field 'rows[0].h_max' must be a number, got \"high\"");
  e = readError(variant(h0, "\"h_maximum\": 0.2"));
  expectContains(e, "field 'rows[0].h_max' is missing");
  e = readError(variant("\"support\": \"both\"", "\"support\": \"none\""));
  expectContains(
      e,
      "field 'rows[0].snapshots[0].support' must be \"rear\", \"front\" or \"both\", got \"none\"");
  e = readError(variant("\"global_algorithm\": \"GN_ISRES\"", "\"global_algorithm\": \"GN_FOO\""));
  expectContains(
      e, "field 'options' is invalid: validateFeasibilityOptions(): global_algorithm 'GN_FOO'");
  e = readError(variant("\"depth\": 0.02", "\"depth\": 0.005"));
  expectContains(e, "field 'rows[1].depth' = 0.005 m does not increase (previous 0.01 m)");
  e = readError(variant("{", "["));
  expectContains(e, "not valid JSON");

  const std::string missing = (dir_ / "absent.json").string();
  expectContains(messageOf<std::runtime_error>([&] { readFeasibilityTable(missing); }),
                 "readFeasibilityTable(): " + missing + ": cannot be opened");
  expectContains(messageOf<std::invalid_argument>([&] { parseFeasibilityJson("{}", "inline"); }),
                 "parseFeasibilityJson(): inline: field 'schema' is missing");
}

TEST_F(FeasibilityBadFile, WriteIsAtomicAndReadable) {
  const std::string p = (dir_ / "written.json").string();
  writeFeasibilityTable(hrp2().table, p);
  EXPECT_EQ(feasibilityToJson(readFeasibilityTable(p)), feasibilityToJson(hrp2().table));
  expectContains(messageOf<std::runtime_error>([&] {
                   writeFeasibilityTable(hrp2().table, (dir_ / "no/such/dir/t.json").string());
                 }),
                 "no/such/dir/t.json");
}

}  // namespace
}  // namespace clearstep
