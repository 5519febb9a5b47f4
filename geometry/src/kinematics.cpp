#include <clearstep/geometry/kinematics.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace clearstep {

namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

void checkConfiguration(const char* fn, const RobotModel& model, const Eigen::Isometry3d& X_WB,
                        const Eigen::VectorXd& q) {
  if (q.size() != model.nq()) {
    std::ostringstream s;
    s << fn << "(): q has " << q.size() << " entries; model '" << model.name() << "' has "
      << model.nq() << " moving joints";
    throw std::invalid_argument(s.str());
  }
  for (Eigen::Index i = 0; i < q.size(); ++i)
    if (!std::isfinite(q[i]))
      throw std::invalid_argument(
          std::string(fn) + "(): q[" + std::to_string(i) + "] (joint '" +
          model.joints()[static_cast<std::size_t>(model.jointOfQ(static_cast<int>(i)))].name +
          "') is not finite");
  if (!X_WB.matrix().allFinite())
    throw std::invalid_argument(std::string(fn) + "(): the base pose is not finite");
}

/** The translation and bottom row of M = P X_PC once M's rotation is written: P p_PC + p_P. */
void poseRest(const Eigen::Matrix4d& P, const Eigen::Vector3d& p_PC, Eigen::Matrix4d& M) {
  for (int r = 0; r < 3; ++r) {
    M(r, 3) = P(r, 0) * p_PC[0] + P(r, 1) * p_PC[1] + P(r, 2) * p_PC[2] + P(r, 3);
    M(3, r) = 0.0;
  }
  M(3, 3) = 1.0;
}

/** X_WC = X_WP * X_PJ * motion(j, q), in plain scalar arithmetic on the 3x3 rotations and
 *  translations (the same products as the Isometry3d expression, which Eigen evaluates through
 *  4x4 blocks and, at -O2, out-of-line calls: this is about 3 times faster). */
void childPose(const Eigen::Isometry3d& X_WP, const Joint& j, double q, Eigen::Isometry3d& X_WC) {
  // X_WC = X_WP X_PC, each entry written once (X_WP is another link's pose: no aliasing).
  const Eigen::Matrix4d& P = X_WP.matrix();
  Eigen::Matrix4d& M = X_WC.matrix();
  const Eigen::Matrix3d& R_PJ = j.X_PJ.linear();
  Eigen::Matrix3d R_PC;                         // R_PJ * R(q)
  Eigen::Vector3d p_PC = j.X_PJ.translation();  // p_PJ (+ R_PJ a q for a prismatic joint)
  if (j.type == JointType::Revolute || j.type == JointType::Continuous) {
    // Rodrigues: R(q) = c I + s [a]x + (1 - c) a a^T.
    const double c = std::cos(q), s = std::sin(q), v = 1.0 - c;
    const Eigen::Vector3d& a = j.axis_J;
    // The axis is often +-e_k with R_PJ exactly the identity (URDF joints without rpy; the
    // model marks them, Joint::aligned_axis): R(q) then has two zero entries per column, and
    // the product with the parent's rotation needs four of its nine columns' products. The
    // same values as the general path below (the products with R's zero entries add only
    // signed zeros, and Rodrigues' diagonal entry on the axis is c + (1 - c), not always
    // exactly 1), up to the sign of a zero.
    if (j.aligned_axis >= 0) {
      // About e_k (k = aligned_axis), with (k, i, j) cyclic: R e_k = e_k, R e_i = c e_i + s' e_j,
      // R e_j = c e_j - s' e_i, where s' = a_k s.
      const int k = j.aligned_axis, i = (k + 1) % 3, jj = (k + 2) % 3;
      const double sk = a[k] * s, one = c + v * a[k] * a[k];
      for (int r = 0; r < 3; ++r) {
        M(r, k) = P(r, k) * one;
        M(r, i) = P(r, i) * c + P(r, jj) * sk;
        M(r, jj) = P(r, jj) * c - P(r, i) * sk;
      }
      poseRest(P, p_PC, M);
      return;
    }
    // R_PJ exactly the identity: the product is R itself (1 r + 0 s + 0 u = r in floating point
    // up to the sign of a zero).
    const bool identity = R_PJ(0, 0) == 1.0 && R_PJ(1, 1) == 1.0 && R_PJ(2, 2) == 1.0 &&
                          R_PJ(0, 1) == 0.0 && R_PJ(0, 2) == 0.0 && R_PJ(1, 0) == 0.0 &&
                          R_PJ(1, 2) == 0.0 && R_PJ(2, 0) == 0.0 && R_PJ(2, 1) == 0.0;
    double R[3][3];
    R[0][0] = c + v * a.x() * a.x();
    R[1][1] = c + v * a.y() * a.y();
    R[2][2] = c + v * a.z() * a.z();
    R[0][1] = v * a.x() * a.y() - s * a.z();
    R[1][0] = v * a.x() * a.y() + s * a.z();
    R[0][2] = v * a.x() * a.z() + s * a.y();
    R[2][0] = v * a.x() * a.z() - s * a.y();
    R[1][2] = v * a.y() * a.z() - s * a.x();
    R[2][1] = v * a.y() * a.z() + s * a.x();
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k)
        R_PC(r, k) =
            identity ? R[r][k] : R_PJ(r, 0) * R[0][k] + R_PJ(r, 1) * R[1][k] + R_PJ(r, 2) * R[2][k];
  } else {
    R_PC = R_PJ;
    if (j.type == JointType::Prismatic) p_PC += R_PJ * (j.axis_J * q);
  }
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k)
      M(r, k) = P(r, 0) * R_PC(0, k) + P(r, 1) * R_PC(1, k) + P(r, 2) * R_PC(2, k);
  poseRest(P, p_PC, M);
}

}  // namespace

void forwardKinematics(const RobotModel& model, const Eigen::Isometry3d& X_WB,
                       const Eigen::VectorXd& q, std::vector<Eigen::Isometry3d>& X_WL) {
  checkConfiguration("forwardKinematics", model, X_WB, q);
  X_WL.resize(model.links().size());
  X_WL[static_cast<std::size_t>(model.rootLink())] = X_WB;
  for (const Joint& j : model.joints()) {
    const double qj = j.q_index >= 0 ? q[j.q_index] : 0.0;
    childPose(X_WL[static_cast<std::size_t>(j.parent_link)], j, qj,
              X_WL[static_cast<std::size_t>(j.child_link)]);
  }
}

std::vector<int> jointsPosing(const RobotModel& model, const std::vector<int>& links) {
  std::vector<char> needed(model.joints().size(), 0);
  for (int l : links)
    for (int j = model.links().at(static_cast<std::size_t>(l)).parent_joint; j >= 0;
         j = model
                 .links()[static_cast<std::size_t>(
                     model.joints()[static_cast<std::size_t>(j)].parent_link)]
                 .parent_joint)
      needed[static_cast<std::size_t>(j)] = 1;
  std::vector<int> out;
  for (std::size_t j = 0; j < needed.size(); ++j)
    if (needed[j]) out.push_back(static_cast<int>(j));
  return out;
}

void forwardKinematics(const RobotModel& model, const Eigen::Isometry3d& X_WB,
                       const Eigen::VectorXd& q, std::vector<Eigen::Isometry3d>& X_WL,
                       const std::vector<int>& joints) {
  checkConfiguration("forwardKinematics", model, X_WB, q);
  X_WL.resize(model.links().size());
  X_WL[static_cast<std::size_t>(model.rootLink())] = X_WB;
  for (std::size_t k = 0; k < joints.size(); ++k) {
    const int ji = joints[k];
    if (ji < 0 || static_cast<std::size_t>(ji) >= model.joints().size() ||
        (k > 0 && ji <= joints[k - 1]))
      throw std::invalid_argument("forwardKinematics(): joint list entry " + std::to_string(k) +
                                  " = " + std::to_string(ji) +
                                  " is out of range or not in model order");
    const Joint& j = model.joints()[static_cast<std::size_t>(ji)];
    const int pj = model.links()[static_cast<std::size_t>(j.parent_link)].parent_joint;
    if (pj >= 0 && !std::binary_search(joints.begin(), joints.begin() + static_cast<long>(k), pj))
      throw std::invalid_argument(
          "forwardKinematics(): joint '" + j.name + "' is listed but not the joint '" +
          model.joints()[static_cast<std::size_t>(pj)].name + "' that poses its parent link");
    const double qj = j.q_index >= 0 ? q[j.q_index] : 0.0;
    childPose(X_WL[static_cast<std::size_t>(j.parent_link)], j, qj,
              X_WL[static_cast<std::size_t>(j.child_link)]);
  }
}

std::vector<Eigen::Isometry3d> forwardKinematics(const RobotModel& model,
                                                 const Eigen::Isometry3d& X_WB,
                                                 const Eigen::VectorXd& q) {
  std::vector<Eigen::Isometry3d> X_WL;
  forwardKinematics(model, X_WB, q, X_WL);
  return X_WL;
}

Eigen::Vector3d centerOfMass(const RobotModel& model, const std::vector<Eigen::Isometry3d>& X_WL,
                             const std::vector<int>& links, double* mass) {
  if (X_WL.size() != model.links().size()) {
    std::ostringstream s;
    s << "centerOfMass(): " << X_WL.size() << " link poses for a model with "
      << model.links().size() << " links";
    throw std::invalid_argument(s.str());
  }
  double m = 0;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int l : links) {
    const Inertial& in = model.links().at(static_cast<std::size_t>(l)).inertial;
    m += in.mass;
    sum += in.mass * (X_WL[static_cast<std::size_t>(l)] * in.p_LCm);
  }
  if (mass) *mass = m;
  if (m <= 0) throw std::invalid_argument("centerOfMass(): the links have zero total mass");
  return sum / m;
}

Eigen::Vector3d centerOfMass(const RobotModel& model, const std::vector<Eigen::Isometry3d>& X_WL) {
  std::vector<int> all(model.links().size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  return centerOfMass(model, X_WL, all);
}

std::vector<int> jointPath(const RobotModel& model, int link) {
  std::vector<int> path;
  for (int l = link; l >= 0;) {
    const int j = model.links().at(static_cast<std::size_t>(l)).parent_joint;
    if (j < 0) break;
    if (model.joints()[static_cast<std::size_t>(j)].q_index >= 0) path.push_back(j);
    l = model.joints()[static_cast<std::size_t>(j)].parent_link;
  }
  std::reverse(path.begin(), path.end());
  return path;
}

std::vector<int> subtreeLinks(const RobotModel& model, int link) {
  std::vector<int> out;
  for (std::size_t l = 0; l < model.links().size(); ++l)
    if (model.isAncestor(link, static_cast<int>(l))) out.push_back(static_cast<int>(l));
  return out;
}

namespace {

/** Linear-velocity (and optionally angular) Jacobian of point p_WP fixed to `link`, given poses. */
void addPointJacobian(const RobotModel& model, const std::vector<Eigen::Isometry3d>& X_WL, int link,
                      const Eigen::Vector3d& p_WP, double weight, Eigen::MatrixXd& J,
                      bool angular) {
  const Eigen::Vector3d p_WBo = X_WL[static_cast<std::size_t>(model.rootLink())].translation();
  J.block<3, 3>(0, 0) += weight * Eigen::Matrix3d::Identity();
  J.block<3, 3>(0, 3) += -weight * skew(p_WP - p_WBo);
  if (angular) J.block<3, 3>(3, 3) += weight * Eigen::Matrix3d::Identity();
  for (int ji : jointPath(model, link)) {
    const Joint& j = model.joints()[static_cast<std::size_t>(ji)];
    const Eigen::Isometry3d& X_WJ = X_WL[static_cast<std::size_t>(j.child_link)];
    const Eigen::Vector3d a_W = X_WJ.linear() * j.axis_J;
    const Eigen::Index c = 6 + j.q_index;
    if (j.type == JointType::Prismatic) {
      J.block<3, 1>(0, c) += weight * a_W;
    } else {
      J.block<3, 1>(0, c) += weight * a_W.cross(p_WP - X_WJ.translation());
      if (angular) J.block<3, 1>(3, c) += weight * a_W;
    }
  }
}

}  // namespace

Eigen::MatrixXd frameJacobian(const RobotModel& model, const Eigen::Isometry3d& X_WB,
                              const Eigen::VectorXd& q, int link, const Eigen::Vector3d& p_LP) {
  if (link < 0 || static_cast<std::size_t>(link) >= model.links().size())
    throw std::invalid_argument("frameJacobian(): link index " + std::to_string(link) +
                                " out of range");
  const auto X_WL = forwardKinematics(model, X_WB, q);
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(6, 6 + model.nq());
  addPointJacobian(model, X_WL, link, X_WL[static_cast<std::size_t>(link)] * p_LP, 1.0, J, true);
  return J;
}

Eigen::MatrixXd comJacobian(const RobotModel& model, const Eigen::Isometry3d& X_WB,
                            const Eigen::VectorXd& q) {
  const auto X_WL = forwardKinematics(model, X_WB, q);
  const double M = model.totalMass();
  if (M <= 0) throw std::invalid_argument("comJacobian(): the model has zero total mass");
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(6, 6 + model.nq());
  for (std::size_t l = 0; l < model.links().size(); ++l) {
    const Inertial& in = model.links()[l].inertial;
    if (in.mass == 0) continue;
    addPointJacobian(model, X_WL, static_cast<int>(l), X_WL[l] * in.p_LCm, in.mass / M, J, false);
  }
  return J.topRows(3);
}

}  // namespace clearstep
