#include <clearstep/geometry/robot_model.h>

#include <cmath>
#include <functional>
#include <sstream>
#include <stdexcept>

namespace clearstep {

const char* toString(JointType type) {
  switch (type) {
    case JointType::Revolute:
      return "revolute";
    case JointType::Continuous:
      return "continuous";
    case JointType::Prismatic:
      return "prismatic";
    case JointType::Fixed:
      return "fixed";
  }
  return "unknown";
}

namespace {

[[noreturn]] void fail(const std::string& what) {
  throw std::invalid_argument("RobotModel(): " + what);
}

bool finite(const Eigen::Isometry3d& X) { return X.matrix().allFinite(); }

void checkJoint(const Joint& j, std::size_t n_links) {
  if (j.name.empty()) fail("a joint has an empty name");
  if (j.parent_link < 0 || static_cast<std::size_t>(j.parent_link) >= n_links)
    fail("joint '" + j.name + "' has parent link index " + std::to_string(j.parent_link));
  if (j.child_link < 0 || static_cast<std::size_t>(j.child_link) >= n_links)
    fail("joint '" + j.name + "' has child link index " + std::to_string(j.child_link));
  if (!finite(j.X_PJ)) fail("joint '" + j.name + "' has a non-finite origin");
  const Eigen::Matrix3d R = j.X_PJ.linear();
  if (((R.transpose() * R) - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-9)
    fail("joint '" + j.name + "' origin rotation is not orthonormal");
  if (j.type != JointType::Fixed) {
    const double n = j.axis_J.norm();
    if (!j.axis_J.allFinite() || std::abs(n - 1.0) > 1e-9) {
      std::ostringstream s;
      s << "joint '" << j.name << "' axis (" << j.axis_J.transpose() << ") is not a unit vector";
      fail(s.str());
    }
  }
  const JointLimits& l = j.limits;
  if (!std::isfinite(l.velocity) || l.velocity < 0 || !std::isfinite(l.effort) || l.effort < 0)
    fail("joint '" + j.name + "' has a negative or non-finite velocity/effort limit");
  if (l.has_position_limits) {
    if (!std::isfinite(l.lower) || !std::isfinite(l.upper) || l.lower > l.upper) {
      std::ostringstream s;
      s << "joint '" << j.name << "' limits lower " << l.lower << " > upper " << l.upper
        << " or not finite";
      fail(s.str());
    }
  }
}

void checkLink(const Link& link) {
  if (link.name.empty()) fail("a link has an empty name");
  const Inertial& in = link.inertial;
  if (!std::isfinite(in.mass) || in.mass < 0) {
    std::ostringstream s;
    s << "link '" << link.name << "' has mass " << in.mass << " (must be finite and >= 0)";
    fail(s.str());
  }
  if (!in.p_LCm.allFinite() || !in.I_Cm_L.allFinite())
    fail("link '" + link.name + "' has a non-finite inertial");
  for (const auto* geoms : {&link.collision, &link.visual})
    for (const LinkGeometry& g : *geoms) {
      if (!g.mesh) fail("link '" + link.name + "' has a geometry without a mesh");
      if (!finite(g.X_LG)) fail("link '" + link.name + "' has a non-finite geometry origin");
    }
}

}  // namespace

RobotModel::RobotModel(std::string name, std::vector<Link> links, std::vector<Joint> joints,
                       std::vector<std::string> warnings, std::string source)
    : name_(std::move(name)), source_(std::move(source)), warnings_(std::move(warnings)) {
  if (links.empty()) fail("model '" + name_ + "' has no links");
  if (links.size() > 1'000'000 || joints.size() > 1'000'000) fail("too many links or joints");
  for (std::size_t i = 0; i < links.size(); ++i) {
    checkLink(links[i]);
    if (!link_index_.emplace(links[i].name, static_cast<int>(i)).second)
      fail("duplicate link name '" + links[i].name + "'");
    links[i].parent_joint = -1;
    links[i].child_joints.clear();
  }
  std::map<std::string, int> joint_names;
  for (std::size_t i = 0; i < joints.size(); ++i) {
    checkJoint(joints[i], links.size());
    if (!joint_names.emplace(joints[i].name, static_cast<int>(i)).second)
      fail("duplicate joint name '" + joints[i].name + "'");
    Link& child = links[static_cast<std::size_t>(joints[i].child_link)];
    if (child.parent_joint >= 0)
      fail("link '" + child.name + "' is the child of two joints, '" +
           joints[static_cast<std::size_t>(child.parent_joint)].name + "' and '" + joints[i].name +
           "'");
    child.parent_joint = static_cast<int>(i);
  }
  std::vector<int> roots;
  for (std::size_t i = 0; i < links.size(); ++i)
    if (links[i].parent_joint < 0) roots.push_back(static_cast<int>(i));
  if (roots.size() != 1) {
    std::ostringstream s;
    s << "model '" << name_ << "' must have exactly one root link, found " << roots.size();
    if (roots.empty()) s << " (the joints form a cycle)";
    for (int r : roots) s << " '" << links[static_cast<std::size_t>(r)].name << "'";
    fail(s.str());
  }
  // Order joints breadth-first from the root; links not reached are on a cycle.
  std::vector<std::vector<int>> children(links.size());
  for (std::size_t i = 0; i < joints.size(); ++i)
    children[static_cast<std::size_t>(joints[i].parent_link)].push_back(static_cast<int>(i));
  std::vector<int> order;
  std::vector<int> frontier{roots.front()};
  std::vector<bool> reached(links.size(), false);
  reached[static_cast<std::size_t>(roots.front())] = true;
  while (!frontier.empty()) {
    std::vector<int> next;
    for (int l : frontier)
      for (int j : children[static_cast<std::size_t>(l)]) {
        order.push_back(j);
        const int c = joints[static_cast<std::size_t>(j)].child_link;
        reached[static_cast<std::size_t>(c)] = true;
        next.push_back(c);
      }
    frontier = std::move(next);
  }
  if (order.size() != joints.size()) {
    for (std::size_t i = 0; i < links.size(); ++i)
      if (!reached[i]) fail("link '" + links[i].name + "' is on a kinematic cycle");
    fail("the joints form a cycle");
  }
  // Re-index joints in topological order.
  std::vector<int> new_index(joints.size());
  for (std::size_t k = 0; k < order.size(); ++k)
    new_index[static_cast<std::size_t>(order[k])] = static_cast<int>(k);
  joints_.reserve(joints.size());
  for (int j : order) joints_.push_back(std::move(joints[static_cast<std::size_t>(j)]));
  for (Link& l : links) l.parent_joint = -1;
  for (std::size_t k = 0; k < joints_.size(); ++k) {
    Joint& j = joints_[k];
    links[static_cast<std::size_t>(j.child_link)].parent_joint = static_cast<int>(k);
    links[static_cast<std::size_t>(j.parent_link)].child_joints.push_back(static_cast<int>(k));
    joint_index_.emplace(j.name, static_cast<int>(k));
    const Eigen::Matrix3d& R = j.X_PJ.linear();
    const Eigen::Vector3d& a = j.axis_J;
    j.aligned_axis = -1;
    if (R == Eigen::Matrix3d::Identity())
      for (int e = 0; e < 3; ++e)
        if (std::abs(a[e]) == 1.0 && a[(e + 1) % 3] == 0.0 && a[(e + 2) % 3] == 0.0)
          j.aligned_axis = e;
    if (j.type == JointType::Fixed) {
      j.q_index = -1;
    } else {
      j.q_index = nq_++;
      q_joints_.push_back(static_cast<int>(k));
    }
  }
  links_ = std::move(links);
  root_ = roots.front();
}

std::optional<int> RobotModel::findLink(const std::string& name) const {
  auto it = link_index_.find(name);
  if (it == link_index_.end()) return std::nullopt;
  return it->second;
}

std::optional<int> RobotModel::findJoint(const std::string& name) const {
  auto it = joint_index_.find(name);
  if (it == joint_index_.end()) return std::nullopt;
  return it->second;
}

int RobotModel::linkIndex(const std::string& name) const {
  if (auto i = findLink(name)) return *i;
  throw std::out_of_range("RobotModel::linkIndex(): no link named '" + name + "' in model '" +
                          name_ + "'");
}

int RobotModel::jointIndex(const std::string& name) const {
  if (auto i = findJoint(name)) return *i;
  throw std::out_of_range("RobotModel::jointIndex(): no joint named '" + name + "' in model '" +
                          name_ + "'");
}

int RobotModel::qIndex(const std::string& joint_name) const {
  const Joint& j = joints_[static_cast<std::size_t>(jointIndex(joint_name))];
  if (j.q_index < 0)
    throw std::out_of_range("RobotModel::qIndex(): joint '" + joint_name + "' is fixed");
  return j.q_index;
}

bool RobotModel::isAncestor(int ancestor, int link) const {
  for (int l = link; l >= 0;) {
    if (l == ancestor) return true;
    const int j = links_.at(static_cast<std::size_t>(l)).parent_joint;
    l = j < 0 ? -1 : joints_[static_cast<std::size_t>(j)].parent_link;
  }
  return false;
}

double RobotModel::totalMass() const {
  double m = 0;
  for (const Link& l : links_) m += l.inertial.mass;
  return m;
}

}  // namespace clearstep
