#pragma once
/** @file The verification report: plain aggregates, no pointers into geometry.
 *
 * Sign conventions: `signed_distance < 0` means penetration; `normal` is a unit vector pointing
 * from body A to body B; witness points satisfy p_WB − p_WA = signed_distance · normal when the
 * bodies are apart. Times in s, distances in m, angles in rad, frames: world W.
 */
#include <Eigen/Core>

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace clearstep {

/** Three-way verdict; fail closed: anything undecided is Unknown, never CertifiedSafe. */
enum class Verdict { CertifiedSafe, Unsafe, Unknown };

/** "certified-safe", "unsafe", "unknown". */
const char* toString(Verdict verdict);

/** What a violation or pair is about. */
enum class CheckKind {
  Obstacle,       ///< robot link vs an obstacle
  SelfCollision,  ///< robot link vs robot link
  Floor,          ///< robot link vs the floor
  JointPosition,  ///< a joint beyond its position limits
  JointVelocity,  ///< a joint beyond its velocity limit
  Balance,        ///< CoM or ZMP outside the support polygon
  Stance,         ///< a stance sole not flat, lifted or sliding
  Kinematics,     ///< FK of the joints does not reproduce the planned frames
  Sagittal        ///< the planner's own 2D check fails
};
const char* toString(CheckKind kind);

/** One violation (or, for collisions, an undecided contact when `undecided` is true). */
struct Violation {
  CheckKind kind = CheckKind::Obstacle;
  double t = 0;                ///< s
  std::string a, b;            ///< link/obstacle names, or the joint name in a
  double signed_distance = 0;  ///< m, collisions (negative: penetration depth lower bound)
  double amount = 0;           ///< how far beyond the limit: rad, rad/s or m
  Eigen::Vector3d p_WA = Eigen::Vector3d::Zero(), p_WB = Eigen::Vector3d::Zero();  ///< witnesses
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();                                ///< from A to B
  int triangle_a = -1, triangle_b = -1;  ///< triangle ids in the link meshes
  bool decided_exactly = false;          ///< the exact (CGAL) check decided it
  std::string detail;
};

/** Result for one checked pair over the whole plan. */
struct PairResult {
  CheckKind kind = CheckKind::Obstacle;  ///< Obstacle, SelfCollision or Floor
  std::string a, b;
  double margin = 0;  ///< required clearance, m
  /** Smallest mesh distance seen at a queried instant, m (FCL's; at the closest-instant
   *  measurement also the hulls' when their nearest points lie on both meshes, within 1 um of
   *  it). With no mesh distance measured (queries == 0) it is a lower bound instead: the
   *  pair's smallest hull distance at a queried instant (pairs whose hulls stay more than 3 cm
   *  beyond their margin are not measured), or certified_lower_bound when no hull was queried
   *  either (certified by bounding spheres alone). */
  double min_distance = 0;
  double t_min = 0;                  ///< when, s
  double certified_lower_bound = 0;  ///< min over certified intervals of (distance − motion), m
  double certified_fraction = 0;     ///< fraction of the checked time span certified, [0, 1]
  double checked_duration = 0;       ///< s (less than the plan for excluded stance intervals)
  std::size_t queries = 0;           ///< distance queries made
  bool violated = false, undecided = false;
};

/** One point of the clearance profile: the smallest distance−margin over all pairs at t. */
struct ClearanceSample {
  double t = 0;
  double clearance = 0;  ///< min over pairs of (distance − margin), m
  std::string a, b;      ///< the pair attaining it
};

/** Counts of the exact tie-break. */
struct ExactCheckStats {
  std::size_t queries = 0;        ///< queries re-decided exactly
  std::size_t confirmed = 0;      ///< FCL and CGAL agree
  std::size_t disagreements = 0;  ///< FCL and CGAL disagree (CGAL's answer is used)
  std::vector<std::string>
      disagreement_list;  ///< "t=3.412 RLEG_LINK5/obstacle: FCL 1e-7, CGAL touching"
};

/** 2D (sagittal signed-area) against 3D, per leg part, over the samples. */
struct SagittalConfusion {
  std::string part;  ///< e.g. "RLEG thigh", "LLEG shank", "RLEG foot"
  std::size_t both_safe = 0, both_unsafe = 0;
  std::size_t safe2d_unsafe3d = 0;  ///< dangerous misses of the 2D check
  std::size_t unsafe2d_safe3d = 0;  ///< false alarms of the 2D check
  std::vector<double> miss_times;   ///< times of the dangerous misses, s (first 100)
};

/** Balance at one sample. */
struct BalanceSample {
  double t = 0;
  Eigen::Vector2d com_xy = Eigen::Vector2d::Zero();  ///< CoM ground projection, m
  Eigen::Vector2d zmp_xy = Eigen::Vector2d::Zero();  ///< multibody ZMP, m
  double com_margin =
      0;  ///< signed distance of the CoM projection inside the polygon, m (< 0 outside)
  double zmp_margin = 0;  ///< same for the ZMP
};

/** The full result of verify(). */
struct VerificationReport {
  Verdict verdict = Verdict::Unknown;
  std::string summary;  ///< one line: why this verdict
  std::optional<Violation> first_violation, worst_violation;
  std::vector<Violation> violations;  ///< all found (collisions: one per pair and interval)
  std::vector<Violation> undecided;   ///< what made the verdict Unknown
  std::vector<PairResult> pairs;
  std::vector<ClearanceSample> clearance;  ///< at the queried instants, sorted by t
  double certified_fraction = 0;           ///< min over pairs of certified_fraction
  ExactCheckStats exact;
  std::vector<SagittalConfusion> sagittal;
  std::vector<BalanceSample> balance;
  double min_com_margin = 0, min_zmp_margin = 0;  ///< m
  std::size_t samples = 0;                      ///< sampled instants (limits, balance, stance, 2D)
  double duration = 0;                          ///< plan duration, s
  std::map<std::string, std::string> settings;  ///< every option, as text
  std::map<std::string, std::string> versions;  ///< clearstep, FCL, CGAL, assimp, Eigen
  std::map<std::string, std::string> mesh_hashes;  ///< link -> hash of its collision meshes
  std::vector<std::string> certified, sampled;     ///< what was certified / only sampled
};

}  // namespace clearstep
