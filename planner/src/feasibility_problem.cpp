// The optimisation model of one depth: variables, snapshots and constraints (feasibility.h).
#include "feasibility_internal.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace clearstep::detail {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;

enum Var { kH = 0, kS = 1, kR = 2, kZ = 3, kA = 4, kC = 5, kRaise = 6, kCrossing = 7 };

}  // namespace

double raiseProfile(double t) { return 16.0 * t * t * (1.0 - t) * (1.0 - t); }

FeasibilityModel::FeasibilityModel(const SagittalRobotModel& robot, double depth,
                                   const FeasibilityOptions& options, std::array<bool, 3> phases)
    : robot_(robot),
      w_(depth),
      offsets_(options.crossing_offsets),
      phase2_samples_(options.phase2_samples),
      clearance_(options.clearance),
      balance_margin_(options.balance_margin),
      knee_min_(options.min_knee_flexion),
      gap_(options.clearance + kFootGap),
      phases_(phases),
      lead_outline_(makeLegOutline(robot.lead, options.close_shank_gap)),
      rear_outline_(makeLegOutline(robot.rear, options.close_shank_gap)) {
  const std::size_t K = offsets_.size();
  using Kind = SnapshotKind;
  auto add = [this](std::string name, Kind kind, int phase, std::array<bool, 3> in,
                    SnapshotSupport support) {
    specs_.push_back({std::move(name), kind, phase, in, support});
  };
  add("phase1_start", Kind::Phase1Start, 1, {true, false, false}, SnapshotSupport::Both);
  for (std::size_t k = 0; k < K; ++k)
    add("phase1_crossing_" + std::to_string(k), Kind::Phase1Crossing, 1, {true, false, false},
        SnapshotSupport::Rear);
  add("phase2_start", Kind::Phase2Start, 2, {true, true, false}, SnapshotSupport::Rear);
  for (int j = 0; j < phase2_samples_; ++j)
    add("phase2_sample_" + std::to_string(j), Kind::Phase2Sample, 2, {false, true, false},
        SnapshotSupport::Both);
  add("phase2_end", Kind::Phase2End, 2, {false, true, true}, SnapshotSupport::Front);
  for (std::size_t k = 0; k < K; ++k)
    add("phase3_crossing_" + std::to_string(k), Kind::Phase3Crossing, 3, {false, false, true},
        SnapshotSupport::Front);
  add("phase3_end", Kind::Phase3End, 3, {false, false, true}, SnapshotSupport::Both);
  for (std::size_t i = 0; i < specs_.size(); ++i) {
    bool in = false;
    for (std::size_t p = 0; p < 3; ++p) in = in || (phases_[p] && specs_[i].in_phase[p]);
    if (in) active_.push_back(static_cast<int>(i));
    included_.push_back(in);
  }

  ankle_z_ = -robot.lead.p_AS.y();
  const double L = robot.lead.p_HK.norm() + robot.lead.p_KA.norm();
  const double d1 = robot.toe_length, d2 = robot.heel_length;
  const double z_lo = ankle_z_ - robot.lead.p_WH.y();
  lb_ = {0.0, w_ + d1 + d2 + 2 * gap_, 0.0, z_lo, 0.0, 0.0, 0.0};
  ub_ = {ankle_z_ + L, 2 * L, 1.0, z_lo + L, 1.0, 1.0, L};
  for (std::size_t k = 0; k < 2 * K; ++k) {
    lb_.insert(lb_.end(), {0.0, 0.0, -kPi / 2});
    ub_.insert(ub_.end(), {1.0, z_lo + L, kPi / 2});
  }
}

std::vector<double> FeasibilityModel::initialGuess() const {
  const double L = robot_.lead.p_HK.norm() + robot_.lead.p_KA.norm();
  const double d1 = robot_.toe_length, d2 = robot_.heel_length;
  std::vector<double> x = {0.02, w_ + d1 + d2 + 0.1, 0.5, ankle_z_ + 0.8 * L, 0.2, 0.8, 0.0};
  for (std::size_t k = 0; k < 2 * offsets_.size(); ++k)
    x.insert(x.end(), {0.5, 0.02 + 2 * ankle_z_ + 0.05, 0.0});
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = std::max(lb_[i], std::min(ub_[i], x[i]));
  return x;
}

std::pair<double, double> FeasibilityModel::waistHeightRange() const {
  const SagittalLegModel& leg = robot_.lead;
  const double L1 = leg.p_HK.norm(), L2 = leg.p_KA.norm();
  auto reach = [&](double flexion) {
    return std::sqrt(L1 * L1 + L2 * L2 + 2 * L1 * L2 * std::cos(flexion));
  };
  const double knee_max = leg.upper[1] * leg.sign[1] > leg.lower[1] * leg.sign[1]
                              ? leg.upper[1] * leg.sign[1]
                              : leg.lower[1] * leg.sign[1];
  const double base = ankle_z_ - leg.p_WH.y();
  return {base + reach(std::min(knee_max, kPi)), base + reach(std::max(0.0, knee_min_))};
}

double FeasibilityModel::obstacleDistance(const double* x) const {
  const double d1 = robot_.toe_length, d2 = robot_.heel_length;
  return d1 + gap_ + x[kR] * (x[kS] - w_ - d1 - d2 - 2 * gap_);
}

std::vector<SnapshotState> FeasibilityModel::buildStates(const double* x, bool all) const {
  const double s = x[kS], z = x[kZ];
  const double x_o = obstacleDistance(x);
  const double centre = x_o + 0.5 * w_;
  const double x_p4 = x[kA] * s;
  const double x_p1 = x_p4 + x[kC] * (s - x_p4);
  const double d1 = robot_.toe_length, d2 = robot_.heel_length;
  const std::size_t K = offsets_.size();
  const double az_lead = -robot_.lead.p_AS.y(), az_rear = -robot_.rear.p_AS.y();

  std::vector<SnapshotState> out;
  std::size_t crossing1 = 0, crossing3 = 0, sample = 0;
  double waist1 = 0.0, waist3 = x_p1;  // running waist x of the crossings
  for (std::size_t i = 0; i < specs_.size(); ++i) {
    const SnapshotSpec& spec = specs_[i];
    SnapshotState st;
    st.spec = &spec;
    st.lead_ankle = {0.0, az_lead};
    st.rear_ankle = {0.0, az_rear};
    double wx = 0.0, wz = z;
    const SnapshotKind kind = spec.kind;
    if (kind == SnapshotKind::Phase1Start) {
      wx = 0.0;
    } else if (kind == SnapshotKind::Phase1Crossing) {
      const double* v = x + kCrossing + 3 * crossing1;
      wx = waist1 + v[0] * (x_p4 - waist1);
      waist1 = wx;
      st.lead_ankle = {centre + offsets_[crossing1], v[1]};
      st.lead_alpha = v[2];
      st.swing = 0;
      ++crossing1;
    } else if (kind == SnapshotKind::Phase2Start) {
      wx = x_p4;
      st.lead_ankle = {s, az_lead};
    } else if (kind == SnapshotKind::Phase2Sample) {
      ++sample;
      const double t = static_cast<double>(sample) / (phase2_samples_ + 1);
      wx = x_p4 + t * (x_p1 - x_p4);
      wz = z + x[kRaise] * raiseProfile(t);
      st.lead_ankle = {s, az_lead};
    } else if (kind == SnapshotKind::Phase2End) {
      wx = x_p1;
      st.lead_ankle = {s, az_lead};
    } else if (kind == SnapshotKind::Phase3Crossing) {
      const double* v = x + kCrossing + 3 * (K + crossing3);
      wx = waist3 + v[0] * (s - waist3);
      waist3 = wx;
      st.lead_ankle = {s, az_lead};
      st.rear_ankle = {centre + offsets_[crossing3], v[1]};
      st.rear_alpha = v[2];
      st.swing = 1;
      ++crossing3;
    } else {  // phase3_end
      wx = s;
      st.lead_ankle = {s, az_lead};
      st.rear_ankle = {s, az_rear};
    }
    if (!all && !included_[i]) continue;
    st.waist = {wx, wz};
    st.lead =
        planarLegIk(robot_.lead, st.waist, st.lead_ankle, st.lead_alpha, knee_min_, kInnerMargin);
    st.rear =
        planarLegIk(robot_.rear, st.waist, st.rear_ankle, st.rear_alpha, knee_min_, kInnerMargin);
    st.com_x = comX(robot_, st.waist, st.lead, st.rear);
    switch (spec.support) {
      case SnapshotSupport::Rear:
        st.support_min = st.rear_ankle.x() - d2;
        st.support_max = st.rear_ankle.x() + d1;
        break;
      case SnapshotSupport::Front:
        st.support_min = st.lead_ankle.x() - d2;
        st.support_max = st.lead_ankle.x() + d1;
        break;
      case SnapshotSupport::Both:
        st.support_min = std::min(st.lead_ankle.x(), st.rear_ankle.x()) - d2;
        st.support_max = std::max(st.lead_ankle.x(), st.rear_ankle.x()) + d1;
        break;
    }
    out.push_back(std::move(st));
  }
  return out;
}

std::vector<SnapshotState> FeasibilityModel::states(const double* x) const {
  return buildStates(x, false);
}

std::vector<SnapshotState> FeasibilityModel::allStates(const double* x) const {
  return buildStates(x, true);
}

double FeasibilityModel::legSeparation(const PlanarLegPose& pose, const LegOutline& outline,
                                       const Box& box) const {
  thread_local std::vector<Point2> placed;
  double sep = kInf;
  for (const OutlinePiece& piece : outline.pieces)
    sep = std::min(sep, pieceSeparation(piece, pose, box, sep, placed));
  return sep;
}

double FeasibilityModel::clearanceOf(const double* x, const SnapshotState& st) const {
  const double x_o = obstacleDistance(x);
  const Box box{x_o, x_o + w_, std::max(0.0, x[kH])};
  return std::min(legSeparation(st.lead, lead_outline_, box),
                  legSeparation(st.rear, rear_outline_, box));
}

double FeasibilityModel::heightMarginOf(const double* x, const SnapshotState& st) const {
  const double x_o = obstacleDistance(x);
  double h = kInf;
  thread_local std::vector<Point2> placed;
  for (int leg = 0; leg < 2; ++leg) {
    const PlanarLegPose& pose = leg == 0 ? st.lead : st.rear;
    for (const OutlinePiece& piece : outline(leg).pieces) {
      placePoints(piece.points, pose, piece.body, placed);
      h = std::min(h, lowestInSlab(placed, x_o - clearance_, x_o + w_ + clearance_) - clearance_);
    }
  }
  return h - x[kH];
}

void FeasibilityModel::evaluate(const double* x, const SnapshotState& st, double* g) const {
  const double x_o = obstacleDistance(x);
  const Box box{x_o, x_o + w_, std::max(0.0, x[kH])};
  g[0] = clearance_ - legSeparation(st.lead, lead_outline_, box);
  g[1] = clearance_ - legSeparation(st.rear, rear_outline_, box);
  evaluateKinematics(st, g);
}

void FeasibilityModel::evaluateKinematics(const SnapshotState& st, double* g) const {
  g[2] = st.lead.joint_violation;
  g[3] = st.rear.joint_violation;
  g[4] = st.lead.reach_violation + kInnerMargin;
  g[5] = st.rear.reach_violation + kInnerMargin;
  const double lo = st.support_min + balance_margin_ + kInnerMargin;
  const double hi = st.support_max - balance_margin_ - kInnerMargin;
  g[6] = std::max(lo - st.com_x, st.com_x - hi);
  g[7] = -1.0;
  if (st.swing >= 0) {
    thread_local std::vector<Point2> placed;
    const PlanarLegPose& pose = st.swing == 0 ? st.lead : st.rear;
    const LegOutline& outline = st.swing == 0 ? lead_outline_ : rear_outline_;
    double min_z = kInf;
    for (const OutlinePiece& piece : outline.pieces) {
      placePoints(piece.points, pose, piece.body, placed);
      for (const Point2& p : placed) min_z = std::min(min_z, p.y());
    }
    g[7] = kInnerMargin - min_z;
  }
}

void FeasibilityModel::constraints(const double* x, double* g) const {
  const std::vector<SnapshotState> st = states(x);
  for (std::size_t i = 0; i < st.size(); ++i) evaluate(x, st[i], g + 8 * i);
}

double FeasibilityModel::penalised(const double* x, double penalty) const {
  thread_local std::vector<double> g;
  g.resize(8);
  double excess = 0, h = kInf;
  for (const SnapshotState& st : states(x)) {
    evaluateKinematics(st, g.data());
    for (std::size_t i = 2; i < 8; ++i) excess += std::max(0.0, g[i]);
    h = std::min(h, heightMarginOf(x, st) + x[kH]);
  }
  if (!std::isfinite(h)) h = ub_[kH];
  return std::min(h, ub_[kH]) - penalty * excess;
}

bool FeasibilityModel::kinematicallyFeasible(const double* x) const {
  std::vector<double> g(static_cast<std::size_t>(constraintCount()));
  constraints(x, g.data());
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (i % 8 < 2) continue;  // collision: certified separately
    if (!(g[i] <= 0)) return false;
  }
  return true;
}

double FeasibilityModel::clearedHeight(const double* x) const {
  const double x_o = obstacleDistance(x);
  double h = kInf;
  thread_local std::vector<Point2> placed;
  for (const SnapshotState& st : states(x)) {
    for (int leg = 0; leg < 2; ++leg) {
      const PlanarLegPose& pose = leg == 0 ? st.lead : st.rear;
      for (const OutlinePiece& piece : outline(leg).pieces) {
        placePoints(piece.points, pose, piece.body, placed);
        h = std::min(h, lowestInSlab(placed, x_o - clearance_, x_o + w_ + clearance_) - clearance_);
      }
    }
  }
  return h;
}

bool FeasibilityModel::exactClear(const double* x, double h) const {
  const double x_o = obstacleDistance(x);
  const Rect2 rect{x_o - clearance_, 0.0, x_o + w_ + clearance_, h + clearance_};
  std::vector<Point2> placed;
  for (const SnapshotState& st : states(x)) {
    for (int leg = 0; leg < 2; ++leg) {
      const PlanarLegPose& pose = leg == 0 ? st.lead : st.rear;
      for (const LegOutline::Part& part : outline(leg).parts) {
        placePoints(part.points, pose, part.body, placed);
        const bool hit = placed.size() == 2
                             ? segmentIntersectsRect(placed[0], placed[1], rect, Arithmetic::Exact)
                             : polygonIntersectsRect(placed, rect, Arithmetic::Exact);
        if (hit) return false;
      }
    }
  }
  return true;
}

std::vector<double> FeasibilityModel::mapFromDeeper(const std::vector<double>& x,
                                                    double from_depth) const {
  std::vector<double> y = x;
  const double d1 = robot_.toe_length, d2 = robot_.heel_length;
  const double s = x[kS];
  const double x_o = d1 + gap_ + x[kR] * (s - from_depth - d1 - d2 - 2 * gap_);
  const double x_o_new = x_o + 0.5 * (from_depth - w_);
  const double room = s - w_ - d1 - d2 - 2 * gap_;
  y[kR] = room > 0 ? std::max(0.0, std::min(1.0, (x_o_new - d1 - gap_) / room)) : 0.0;
  return y;
}

}  // namespace clearstep::detail
