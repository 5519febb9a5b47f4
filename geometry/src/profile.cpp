// Robot profile JSON reader; nlohmann_json stays in this file.
#include <clearstep/geometry/profile.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

namespace clearstep {

namespace {

using nlohmann::json;
constexpr const char* kSchema = "clearstep-profile/1";

struct Reader {
  std::string file;

  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    throw std::runtime_error("loadProfile(): " + file + ": field '" + field + "' " + what);
  }

  const json& at(const json& obj, const std::string& parent, const std::string& key) const {
    const std::string field = parent.empty() ? key : parent + "." + key;
    if (!obj.is_object()) fail(parent, "must be an object");
    auto it = obj.find(key);
    if (it == obj.end()) fail(field, "is missing");
    return *it;
  }

  double number(const json& v, const std::string& field) const {
    if (!v.is_number()) fail(field, "must be a number, got " + v.dump());
    const double d = v.get<double>();
    if (!std::isfinite(d)) fail(field, "is not finite: " + v.dump());
    return d;
  }

  double positive(const json& v, const std::string& field) const {
    const double d = number(v, field);
    if (!(d > 0) || d > 10) fail(field, "must be in (0, 10] m, got " + v.dump());
    return d;
  }

  std::string string(const json& v, const std::string& field) const {
    if (!v.is_string()) fail(field, "must be a string, got " + v.dump());
    return v.get<std::string>();
  }

  std::vector<Point2> points(const json& v, const std::string& field, std::size_t min_n) const {
    if (!v.is_array() || v.size() < min_n)
      fail(field, "must be an array of at least " + std::to_string(min_n) + " [x, z] points");
    std::vector<Point2> out;
    for (std::size_t i = 0; i < v.size(); ++i) {
      const std::string f = field + "[" + std::to_string(i) + "]";
      if (!v[i].is_array() || v[i].size() != 2)
        fail(f, "must be an [x, z] pair, got " + v[i].dump());
      out.emplace_back(number(v[i][0], f), number(v[i][1], f));
    }
    return out;
  }

  Eigen::Vector3d vec3(const json& v, const std::string& field) const {
    if (!v.is_array() || v.size() != 3) fail(field, "must be an array of 3 numbers");
    return {number(v[0], field), number(v[1], field), number(v[2], field)};
  }

  void requireLink(const RobotModel& model, const std::string& name,
                   const std::string& field) const {
    if (!model.findLink(name))
      fail(field, "names link '" + name + "', which model '" + model.name() + "' does not have");
  }

  int requireMovingJoint(const RobotModel& model, const std::string& name,
                         const std::string& field) const {
    auto j = model.findJoint(name);
    if (!j)
      fail(field, "names joint '" + name + "', which model '" + model.name() + "' does not have");
    if (model.joints()[static_cast<std::size_t>(*j)].q_index < 0)
      fail(field, "names joint '" + name + "', which is fixed");
    return *j;
  }

  LegProfile leg(const json& legs, const std::string& side, const RobotModel& model,
                 const std::string& waist) const {
    const std::string f = "legs." + side;
    const json& l = at(legs, "legs", side);
    LegProfile out;
    out.name = side;
    const json& joints = at(l, f, "joints");
    if (!joints.is_array() || joints.size() < 6)
      fail(f + ".joints", "must list at least 6 joint names, base to foot");
    for (std::size_t i = 0; i < joints.size(); ++i) {
      const std::string jf = f + ".joints[" + std::to_string(i) + "]";
      out.joints.push_back(string(joints[i], jf));
      requireMovingJoint(model, out.joints.back(), jf);
    }
    out.thigh_link = string(at(l, f, "thigh_link"), f + ".thigh_link");
    out.shank_link = string(at(l, f, "shank_link"), f + ".shank_link");
    out.foot_link = string(at(l, f, "foot_link"), f + ".foot_link");
    for (const auto* name : {&out.thigh_link, &out.shank_link, &out.foot_link})
      requireLink(model, *name, f);
    // The joints must be, in order, the moving joints on the path from the waist to the foot.
    const int foot = model.linkIndex(out.foot_link);
    std::vector<std::string> path;
    for (int li = foot; li >= 0 && model.links()[static_cast<std::size_t>(li)].name != waist;) {
      const int ji = model.links()[static_cast<std::size_t>(li)].parent_joint;
      if (ji < 0)
        fail(f + ".foot_link", "'" + out.foot_link + "' is not below waist link '" + waist + "'");
      const Joint& j = model.joints()[static_cast<std::size_t>(ji)];
      if (j.q_index >= 0) path.insert(path.begin(), j.name);
      li = j.parent_link;
    }
    if (path != out.joints) {
      std::string p;
      for (const auto& n : path) p += (p.empty() ? "" : ", ") + n;
      fail(f + ".joints", "must be the moving joints from '" + waist + "' to '" + out.foot_link +
                              "' in order: " + p);
    }
    const json& sole = at(l, f, "sole");
    Eigen::Vector3d xyz = vec3(at(sole, f + ".sole", "xyz"), f + ".sole.xyz");
    Eigen::Vector3d rpy = vec3(at(sole, f + ".sole", "rpy"), f + ".sole.rpy");
    out.X_FS = Eigen::Isometry3d::Identity();
    out.X_FS.translation() = xyz;
    out.X_FS.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                         Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                         Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                            .toRotationMatrix();
    return out;
  }
};

}  // namespace

RobotProfile loadProfile(const std::string& path, const RobotModel& model) {
  Reader r{path};
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("loadProfile(): " + path + ": cannot be opened");
  json doc;
  try {
    doc = json::parse(in);
  } catch (const json::parse_error& e) {
    throw std::runtime_error("loadProfile(): " + path + ": not valid JSON: " + e.what());
  }
  const std::string schema = r.string(r.at(doc, "", "schema"), "schema");
  if (schema != kSchema) r.fail("schema", "is '" + schema + "'; expected '" + kSchema + "'");
  RobotProfile p;
  p.source = path;
  p.robot_name = r.string(r.at(doc, "", "robot"), "robot");
  if (p.robot_name != model.name())
    r.fail("robot", "is '" + p.robot_name + "' but the URDF robot is '" + model.name() + "'");
  p.waist_link = r.string(r.at(doc, "", "waist_link"), "waist_link");
  r.requireLink(model, p.waist_link, "waist_link");
  if (model.linkIndex(p.waist_link) != model.rootLink())
    r.fail("waist_link", "'" + p.waist_link + "' must be the URDF's root link '" +
                             model.links()[static_cast<std::size_t>(model.rootLink())].name + "'");
  const json& legs = r.at(doc, "", "legs");
  p.right_leg = r.leg(legs, "right", model, p.waist_link);
  p.left_leg = r.leg(legs, "left", model, p.waist_link);

  const json& foot = r.at(doc, "", "foot");
  p.toe_length = r.positive(r.at(foot, "foot", "toe_length"), "foot.toe_length");
  p.heel_length = r.positive(r.at(foot, "foot", "heel_length"), "foot.heel_length");
  p.ankle_height = r.positive(r.at(foot, "foot", "ankle_height"), "foot.ankle_height");
  p.sole_width = r.positive(r.at(foot, "foot", "sole_width"), "foot.sole_width");

  const json& outline = r.at(doc, "", "sagittal_outline");
  p.outline.thigh =
      r.points(r.at(outline, "sagittal_outline", "thigh"), "sagittal_outline.thigh", 2);
  p.outline.shank =
      r.points(r.at(outline, "sagittal_outline", "shank"), "sagittal_outline.shank", 3);
  p.outline.foot = r.points(r.at(outline, "sagittal_outline", "foot"), "sagittal_outline.foot", 3);

  const json& stand = r.at(doc, "", "standing_posture");
  p.standing_waist_height =
      r.positive(r.at(stand, "standing_posture", "waist_height"), "standing_posture.waist_height");
  const json& sj = r.at(stand, "standing_posture", "joints_deg");
  if (!sj.is_object()) r.fail("standing_posture.joints_deg", "must be an object {joint: degrees}");
  for (const auto& [name, value] : sj.items()) {
    const std::string f = "standing_posture.joints_deg." + name;
    const int ji = r.requireMovingJoint(model, name, f);
    const double deg = r.number(value, f);
    const double rad = deg * M_PI / 180.0;
    const JointLimits& lim = model.joints()[static_cast<std::size_t>(ji)].limits;
    if (lim.has_position_limits && (rad < lim.lower - 1e-12 || rad > lim.upper + 1e-12))
      r.fail(f, "= " + value.dump() + " deg is outside the joint's limits");
    p.standing_posture[name] = rad;
  }

  const json& ub = r.at(doc, "", "upper_body_joints");
  if (!ub.is_array()) r.fail("upper_body_joints", "must be an array of joint names");
  for (std::size_t i = 0; i < ub.size(); ++i) {
    const std::string f = "upper_body_joints[" + std::to_string(i) + "]";
    p.upper_body_joints.push_back(r.string(ub[i], f));
    r.requireMovingJoint(model, p.upper_body_joints.back(), f);
  }

  const json& ex = r.at(doc, "", "self_collision_exclusions");
  if (!ex.is_array()) r.fail("self_collision_exclusions", "must be an array");
  for (std::size_t i = 0; i < ex.size(); ++i) {
    const std::string f = "self_collision_exclusions[" + std::to_string(i) + "]";
    const json& pair = r.at(ex[i], f, "pair");
    if (!pair.is_array() || pair.size() != 2) r.fail(f + ".pair", "must be [link, link]");
    CollisionExclusion e{r.string(pair[0], f + ".pair"), r.string(pair[1], f + ".pair"),
                         r.string(r.at(ex[i], f, "reason"), f + ".reason")};
    r.requireLink(model, e.link_a, f + ".pair");
    r.requireLink(model, e.link_b, f + ".pair");
    if (e.reason.empty()) r.fail(f + ".reason", "must not be empty");
    p.self_collision_exclusions.push_back(std::move(e));
  }
  return p;
}

Eigen::VectorXd standingConfiguration(const RobotProfile& profile, const RobotModel& model) {
  Eigen::VectorXd q = model.zeroConfiguration();
  for (const auto& [name, value] : profile.standing_posture) q[model.qIndex(name)] = value;
  return q;
}

bool isExcludedPair(const RobotProfile& profile, const std::string& a, const std::string& b) {
  for (const CollisionExclusion& e : profile.self_collision_exclusions)
    if ((e.link_a == a && e.link_b == b) || (e.link_a == b && e.link_b == a)) return true;
  return false;
}

}  // namespace clearstep
