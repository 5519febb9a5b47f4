#pragma once
/** @file The immutable robot model: links, joints, inertials and collision geometry. */
#include <clearstep/geometry/mesh.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace clearstep {

/** Kind of a joint, as in URDF. Floating and planar URDF joints are rejected at load time. */
enum class JointType { Revolute, Continuous, Prismatic, Fixed };

/** Name of a joint type as URDF spells it ("revolute", ...). */
const char* toString(JointType type);

/** Joint limits. Position in rad (m for prismatic); velocity in rad/s (m/s); effort in N m (N). */
struct JointLimits {
  bool has_position_limits = false;  ///< false for continuous joints
  double lower = 0;                  ///< rad or m
  double upper = 0;                  ///< rad or m
  double velocity = 0;               ///< rad/s or m/s; 0 when the URDF gives none
  double effort = 0;                 ///< N m or N
};

/** A joint between a parent link P and a child link C. The child frame C coincides with the
 *  joint frame J: X_PC(q) = X_PJ * motion(axis_J, q). */
struct Joint {
  std::string name;
  JointType type = JointType::Fixed;
  int parent_link = -1;                                    ///< index into RobotModel::links()
  int child_link = -1;                                     ///< index into RobotModel::links()
  Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();  ///< joint frame in parent link frame, m
  Eigen::Vector3d axis_J = Eigen::Vector3d::UnitX();       ///< unit axis in joint frame
  JointLimits limits;
  int q_index = -1;  ///< position in the configuration vector; -1 for fixed joints
  /** Set by RobotModel, like q_index: k (0, 1, 2) when the rotation of X_PJ is exactly the
   *  identity and axis_J is exactly +-e_k, else -1. Forward kinematics then multiplies only the
   *  parent's columns the rotation mixes (all joints of most URDFs are of this kind). */
  int aligned_axis = -1;
};

/** Inertia of a link, in the link frame L. */
struct Inertial {
  double mass = 0;                                   ///< kg
  Eigen::Vector3d p_LCm = Eigen::Vector3d::Zero();   ///< centre of mass in L, m
  Eigen::Matrix3d I_Cm_L = Eigen::Matrix3d::Zero();  ///< inertia about the CoM, axes of L, kg m^2
};

/** One collision or visual shape of a link: a mesh in its frame G placed at X_LG. */
struct LinkGeometry {
  std::shared_ptr<const TriangleMesh> mesh;                ///< scaled to metres; never null
  Eigen::Isometry3d X_LG = Eigen::Isometry3d::Identity();  ///< shape frame in link frame
  std::string source;  ///< resolved mesh path, or "box", "cylinder", "sphere"
  std::string hash;    ///< meshHash() of *mesh
};

/** A rigid body of the robot. */
struct Link {
  std::string name;
  int parent_joint = -1;          ///< index into RobotModel::joints(); -1 for the root
  std::vector<int> child_joints;  ///< indices into RobotModel::joints()
  Inertial inertial;
  std::vector<LinkGeometry> collision;
  std::vector<LinkGeometry> visual;
};

/** A kinematic tree, immutable after construction. Joints are stored in topological order
 *  (every joint after the joint of its parent link), so one forward pass computes all poses.
 *  The configuration vector q holds one entry per non-fixed joint, in joint order. */
class RobotModel {
 public:
  /** Builds and validates the tree: unique names, exactly one root, no cycle, finite origins,
   *  unit axes, non-negative masses, lower <= upper.
   *  @throws std::invalid_argument naming the offending link or joint. */
  RobotModel(std::string name, std::vector<Link> links, std::vector<Joint> joints,
             std::vector<std::string> warnings = {}, std::string source = {});

  const std::string& name() const { return name_; }
  const std::string& source() const { return source_; }  ///< the file it was loaded from, if any
  const std::vector<Link>& links() const { return links_; }
  const std::vector<Joint>& joints() const { return joints_; }
  int rootLink() const { return root_; }
  int nq() const { return nq_; }
  /** Joint index of configuration entry i. */
  int jointOfQ(int i) const { return q_joints_.at(static_cast<std::size_t>(i)); }

  /** Index of a link or joint by name. @throws std::out_of_range naming it when absent. */
  int linkIndex(const std::string& name) const;
  int jointIndex(const std::string& name) const;
  std::optional<int> findLink(const std::string& name) const;
  std::optional<int> findJoint(const std::string& name) const;

  /** Configuration index of a moving joint. @throws std::out_of_range when absent or fixed. */
  int qIndex(const std::string& joint_name) const;

  /** True when link `ancestor` is on the path from the root to `link` (or equal to it). */
  bool isAncestor(int ancestor, int link) const;

  double totalMass() const;  ///< kg
  const std::vector<std::string>& warnings() const { return warnings_; }

  /** The all-zero configuration. */
  Eigen::VectorXd zeroConfiguration() const { return Eigen::VectorXd::Zero(nq_); }

 private:
  std::string name_;
  std::string source_;
  std::vector<Link> links_;
  std::vector<Joint> joints_;
  std::vector<int> q_joints_;
  std::vector<std::string> warnings_;
  std::map<std::string, int> link_index_, joint_index_;
  int root_ = -1;
  int nq_ = 0;
};

}  // namespace clearstep
