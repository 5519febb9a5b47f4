// Plan files: the versioned JSON format "clearstep-plan/1" (documented in planner/README.md),
// read with field-path error messages and written atomically.
#include <clearstep/planner/plan_io.h>

#include <clearstep/geometry/atomic_file.h>

#include "format_number.h"
#include "json_text.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace clearstep {
namespace {

using detail::num;
using nlohmann::json;
using ojson = nlohmann::ordered_json;

/** Rotation tolerance of the poses in `targets`: |R^T R - I| and |1 - |q|| bound. */
constexpr double kRotationTolerance = 1e-9;

std::string indexed(const std::string& path, std::size_t i) {
  return path + "[" + std::to_string(i) + "]";
}
std::string member(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

// ------------------------------------------------------------------------------------------
// Writing
// ------------------------------------------------------------------------------------------

[[noreturn]] void writeFail(const std::string& path, const std::string& what) {
  throw std::invalid_argument("planToJson(): " + path + ": " + what);
}

double finite(double v, const std::string& path) {
  if (!std::isfinite(v))
    writeFail(path, "value " + num(v) + " is not finite (JSON has no NaN or infinity)");
  return v;
}

ojson vec(const Eigen::Ref<const Eigen::VectorXd>& v, const std::string& path) {
  ojson a = ojson::array();
  for (Eigen::Index i = 0; i < v.size(); ++i)
    a.push_back(finite(v[i], indexed(path, static_cast<std::size_t>(i))));
  return a;
}

ojson quatWxyz(const Eigen::Quaterniond& q, const std::string& path) {
  return vec(Eigen::Vector4d(q.w(), q.x(), q.y(), q.z()), path);
}

/** A rigid pose as {"xyz": [...], "wxyz": [...]}, rotation as a unit quaternion with w >= 0. */
ojson pose(const Eigen::Isometry3d& X, const std::string& path) {
  const Eigen::Matrix3d R = X.linear();
  if (!R.allFinite()) writeFail(path, "the rotation is not finite");
  const double orthogonality =
      (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (orthogonality > kRotationTolerance || !(R.determinant() > 0))
    writeFail(path, "the linear part is not a rotation (|R^T R - I| = " + num(orthogonality) +
                        ", det = " + num(R.determinant()) + ")");
  Eigen::Quaterniond q(R);
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  ojson j;
  j["xyz"] = vec(X.translation(), member(path, "xyz"));
  j["wxyz"] = quatWxyz(q, member(path, "wxyz"));
  return j;
}

ojson points(const std::vector<Eigen::Vector3d>& list, const std::string& path) {
  ojson a = ojson::array();
  for (std::size_t i = 0; i < list.size(); ++i) a.push_back(vec(list[i], indexed(path, i)));
  return a;
}

ojson parametersJson(const StepOverParameters& p) {
  const std::string path = "parameters";
  ojson j;
  j["step_length"] = finite(p.step_length, member(path, "step_length"));
  j["obstacle_distance"] = finite(p.obstacle_distance, member(path, "obstacle_distance"));
  j["alpha2"] = finite(p.alpha2, member(path, "alpha2"));
  j["alpha3"] = finite(p.alpha3, member(path, "alpha3"));
  j["front_foot"] = points(p.front_foot, member(path, "front_foot"));
  j["rear_foot"] = points(p.rear_foot, member(path, "rear_foot"));
  j["waist_phase1"] = points(p.waist_phase1, member(path, "waist_phase1"));
  j["waist_phase3"] = points(p.waist_phase3, member(path, "waist_phase3"));
  if (p.p0) j["p0"] = vec(*p.p0, member(path, "p0"));
  j["waist_height"] = finite(p.waist_height, member(path, "waist_height"));
  return j;
}

ojson targetJson(const FrameTrack& track, const std::string& path) {
  if (track.link.empty()) writeFail(member(path, "link"), "the link name is empty");
  if (track.t.size() != track.X_WF.size())
    writeFail(path, std::to_string(track.t.size()) + " times but " +
                        std::to_string(track.X_WF.size()) + " poses");
  ojson j;
  j["link"] = track.link;
  j["X_LF"] = pose(track.X_LF, member(path, "X_LF"));
  ojson t = ojson::array();
  for (std::size_t k = 0; k < track.t.size(); ++k) {
    const std::string at = indexed(member(path, "t"), k);
    finite(track.t[k], at);
    if (k > 0 && !(track.t[k] > track.t[k - 1]))
      writeFail(at, num(track.t[k]) + " s is not after " + num(track.t[k - 1]) +
                        " s: times must increase strictly");
    t.push_back(track.t[k]);
  }
  j["t"] = std::move(t);
  ojson poses = ojson::array();
  for (std::size_t k = 0; k < track.X_WF.size(); ++k)
    poses.push_back(pose(track.X_WF[k], indexed(member(path, "poses"), k)));
  j["poses"] = std::move(poses);
  return j;
}

/** Compact JSON text of `j`; invalid UTF-8 in a string becomes an error naming `path`. */
std::string dumpField(const ojson& j, const std::string& path) {
  try {
    return j.dump();
  } catch (const json::exception& e) {
    writeFail(path, std::string("cannot be written as JSON: ") + e.what());
  }
}

// ------------------------------------------------------------------------------------------
// Reading
// ------------------------------------------------------------------------------------------

/** Drops nlohmann's "[json.exception.parse_error.101] " prefix. */
std::string stripPrefix(const std::string& what) {
  if (!what.empty() && what[0] == '[') {
    const auto close = what.find("] ");
    if (close != std::string::npos) return what.substr(close + 2);
  }
  return what;
}

/** A JSON value as short text for a message (bounded in depth: see shortJsonText()). */
std::string shortDump(const json& j) { return detail::shortJsonText(j); }

/** First pass over the text, tracking the path of every value: finds syntax errors, number
 *  overflows (1e400) and duplicate members (which nlohmann would silently collapse), and says
 *  where they are. */
class PathTracker : public nlohmann::json_sax<json> {
 public:
  std::string error;  ///< "path: what"; empty when the text is acceptable

  bool null() override { return value(); }
  bool boolean(bool) override { return value(); }
  bool number_integer(number_integer_t) override { return value(); }
  bool number_unsigned(number_unsigned_t) override { return value(); }
  bool number_float(number_float_t, const string_t&) override { return value(); }
  bool string(string_t&) override { return value(); }
  bool binary(binary_t&) override { return value(); }
  bool start_object(std::size_t) override {
    frames_.push_back(Frame{true, {}, 0, {}});
    return true;
  }
  bool key(string_t& k) override {
    Frame& f = frames_.back();
    f.key = k;
    if (!f.keys.insert(k).second) {
      error = where() + ": field appears twice";
      return false;
    }
    return true;
  }
  bool end_object() override {
    frames_.pop_back();
    return value();
  }
  bool start_array(std::size_t) override {
    frames_.push_back(Frame{false, {}, 0, {}});
    return true;
  }
  bool end_array() override {
    frames_.pop_back();
    return value();
  }
  bool parse_error(std::size_t, const std::string& last_token,
                   const nlohmann::detail::exception& ex) override {
    const std::string what = stripPrefix(ex.what());
    if (ex.id == 406) {  // number overflow: beyond the double range
      error = where() + ": value " + last_token + " is not a finite double (" + what + ")";
    } else {
      error = "not valid JSON" + (frames_.empty() ? std::string() : " (in " + where() + ")") +
              ": " + what;
    }
    return false;
  }

 private:
  struct Frame {
    bool object;
    std::string key;
    std::size_t index;
    std::set<std::string> keys;
  };
  bool value() {
    if (!frames_.empty() && !frames_.back().object) ++frames_.back().index;
    return true;
  }
  /** Path of the value being read. */
  std::string where() const {
    std::string p;
    for (const Frame& f : frames_) p = f.object ? member(p, f.key) : indexed(p, f.index);
    return p.empty() ? std::string("(top level)") : p;
  }
  std::vector<Frame> frames_;
};

/** Walks the parsed document, naming the field path in every error. */
class Reader {
 public:
  explicit Reader(std::string prefix) : prefix_(std::move(prefix)) {}
  /** "FN(): LABEL: ", the start of every message. */
  const std::string& prefix() const { return prefix_; }

  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    throw std::invalid_argument(prefix_ + (path.empty() ? "(top level)" : path) + ": " + what);
  }

  const json& object(const json& v, const std::string& path) const {
    if (!v.is_object()) fail(path, "expected an object, got " + describe(v));
    return v;
  }
  const json& array(const json& v, const std::string& path) const {
    if (!v.is_array()) fail(path, "expected an array, got " + describe(v));
    return v;
  }
  /** Fails on any member not in `allowed`. */
  void onlyFields(const json& obj, const std::string& path,
                  std::initializer_list<const char*> allowed) const {
    for (const auto& item : obj.items()) {
      bool known = false;
      for (const char* a : allowed) known = known || item.key() == a;
      if (!known) {
        std::string list;
        for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
        fail(member(path, item.key()),
             "unknown field (value " + shortDump(item.value()) + "); expected one of " + list);
      }
    }
  }
  const json& required(const json& obj, const std::string& path, const char* key) const {
    const auto it = obj.find(key);
    if (it == obj.end()) fail(path, std::string("missing field \"") + key + "\"");
    return *it;
  }
  const json* optional(const json& obj, const char* key) const {
    const auto it = obj.find(key);
    return it == obj.end() ? nullptr : &*it;
  }
  double number(const json& v, const std::string& path, const char* unit) const {
    if (!v.is_number())
      fail(path, std::string("expected a number (") + unit + "), got " + describe(v));
    const double d = v.get<double>();
    if (!std::isfinite(d)) fail(path, "value " + shortDump(v) + " is not finite");
    return d;
  }
  std::string text(const json& v, const std::string& path) const {
    if (!v.is_string()) fail(path, "expected a string, got " + describe(v));
    return v.get<std::string>();
  }
  /** An array of exactly n numbers (n < 0: any length). */
  Eigen::VectorXd numbers(const json& v, const std::string& path, long n, const char* unit,
                          const std::string& count_reason = {}) const {
    array(v, path);
    if (n >= 0 && v.size() != static_cast<std::size_t>(n))
      fail(path, std::to_string(v.size()) + " values " + shortDump(v) + "; expected " +
                     std::to_string(n) + (count_reason.empty() ? "" : " (" + count_reason + ")"));
    Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
    for (std::size_t i = 0; i < v.size(); ++i)
      out[static_cast<Eigen::Index>(i)] = number(v[i], indexed(path, i), unit);
    return out;
  }
  Eigen::Vector3d vec3(const json& v, const std::string& path, const char* unit) const {
    return numbers(v, path, 3, unit);
  }
  /** A unit quaternion [w, x, y, z] (|1 - |q|| <= tolerance). */
  Eigen::Quaterniond quaternion(const json& v, const std::string& path, double tolerance) const {
    const Eigen::VectorXd c = numbers(v, path, 4, "1", "w, x, y, z");
    const Eigen::Quaterniond q(c[0], c[1], c[2], c[3]);
    if (!(std::abs(q.norm() - 1.0) <= tolerance))
      fail(path, "quaternion " + shortDump(v) + " has norm " + num(q.norm()) +
                     ", not 1 (|1 - |q|| must be <= " + num(tolerance) + ")");
    return q;
  }
  Eigen::Isometry3d pose(const json& v, const std::string& path) const {
    object(v, path);
    onlyFields(v, path, {"xyz", "wxyz"});
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = vec3(required(v, path, "xyz"), member(path, "xyz"), "m");
    X.linear() = quaternion(required(v, path, "wxyz"), member(path, "wxyz"), kRotationTolerance)
                     .normalized()
                     .toRotationMatrix();
    return X;
  }
  std::vector<Eigen::Vector3d> points(const json& v, const std::string& path,
                                      const char* unit) const {
    array(v, path);
    std::vector<Eigen::Vector3d> out;
    for (std::size_t i = 0; i < v.size(); ++i) out.push_back(vec3(v[i], indexed(path, i), unit));
    return out;
  }

 private:
  static std::string describe(const json& v) {
    return v.is_null() ? std::string("null") : std::string(v.type_name()) + " " + shortDump(v);
  }
  std::string prefix_;
};

StepOverParameters readParameters(const Reader& r, const json& j) {
  const std::string path = "parameters";
  r.object(j, path);
  r.onlyFields(j, path,
               {"step_length", "obstacle_distance", "alpha2", "alpha3", "front_foot", "rear_foot",
                "waist_phase1", "waist_phase3", "p0", "waist_height"});
  auto number = [&](const char* key, const char* unit) {
    return r.number(r.required(j, path, key), member(path, key), unit);
  };
  auto points = [&](const char* key, const char* unit) {
    return r.points(r.required(j, path, key), member(path, key), unit);
  };
  StepOverParameters p;
  p.step_length = number("step_length", "m");
  p.obstacle_distance = number("obstacle_distance", "m");
  p.alpha2 = number("alpha2", "rad");
  p.alpha3 = number("alpha3", "rad");
  p.front_foot = points("front_foot", "m, m, rad");
  p.rear_foot = points("rear_foot", "m, m, rad");
  p.waist_phase1 = points("waist_phase1", "m");
  p.waist_phase3 = points("waist_phase3", "m");
  if (const json* p0 = r.optional(j, "p0")) p.p0 = r.vec3(*p0, member(path, "p0"), "m");
  p.waist_height = number("waist_height", "m");
  return p;
}

Obstacle readObstacleField(const Reader& r, const json& j) {
  const std::string path = "obstacle";
  r.object(j, path);
  r.onlyFields(j, path, {"depth", "height", "width"});
  Obstacle o;
  o.depth = r.number(r.required(j, path, "depth"), member(path, "depth"), "m");
  o.height = r.number(r.required(j, path, "height"), member(path, "height"), "m");
  if (const json* w = r.optional(j, "width")) o.width = r.number(*w, member(path, "width"), "m");
  try {
    validateObstacle(o);
  } catch (const std::invalid_argument& e) {
    r.fail(path, e.what());
  }
  return o;
}

FrameTrack readTarget(const Reader& r, const json& j, const std::string& path,
                      const PlanReadLimits& limits) {
  r.object(j, path);
  r.onlyFields(j, path, {"link", "X_LF", "t", "poses"});
  FrameTrack track;
  track.link = r.text(r.required(j, path, "link"), member(path, "link"));
  if (track.link.empty()) r.fail(member(path, "link"), "the link name is empty");
  track.X_LF = r.pose(r.required(j, path, "X_LF"), member(path, "X_LF"));
  const std::string tpath = member(path, "t"), ppath = member(path, "poses");
  const json& t = r.array(r.required(j, path, "t"), tpath);
  const json& poses = r.array(r.required(j, path, "poses"), ppath);
  if (t.size() > limits.max_waypoints)
    r.fail(tpath, std::to_string(t.size()) + " samples exceed the limit of " +
                      std::to_string(limits.max_waypoints));
  if (t.size() != poses.size())
    r.fail(path,
           std::to_string(t.size()) + " times but " + std::to_string(poses.size()) + " poses");
  for (std::size_t k = 0; k < t.size(); ++k) {
    const std::string at = indexed(tpath, k);
    track.t.push_back(r.number(t[k], at, "s"));
    if (k > 0 && !(track.t[k] > track.t[k - 1]))
      r.fail(at, num(track.t[k]) + " s is not after " + indexed(tpath, k - 1) + " = " +
                     num(track.t[k - 1]) + " s: times must increase strictly");
  }
  for (std::size_t k = 0; k < poses.size(); ++k)
    track.X_WF.push_back(r.pose(poses[k], indexed(ppath, k)));
  return track;
}

Plan parse(const std::string& text, const std::string& label, const char* fn,
           const PlanReadLimits& limits) {
  const Reader r(std::string(fn) + "(): " + label + ": ");
  if (text.size() > limits.max_file_bytes)
    r.fail("", std::to_string(text.size()) + " bytes exceed the limit of " +
                   std::to_string(limits.max_file_bytes) + " bytes");
  {
    PathTracker tracker;
    if (!json::sax_parse(text, &tracker) || !tracker.error.empty())
      throw std::invalid_argument(r.prefix() +
                                  (tracker.error.empty() ? "not valid JSON" : tracker.error));
  }
  const json j = json::parse(text);
  r.object(j, "");
  r.onlyFields(j, "",
               {"schema", "robot", "generator", "joint_names", "waypoints", "support_intervals",
                "obstacle", "obstacle_x", "parameters", "log", "targets"});
  const json& schema = r.required(j, "", "schema");
  if (!schema.is_string() || schema.get<std::string>() != kPlanSchema)
    r.fail("schema", "unknown schema " + shortDump(schema) + "; expected \"" +
                         std::string(kPlanSchema) + "\"");
  const std::string robot = r.text(r.required(j, "", "robot"), "robot");

  const json& names_json = r.array(r.required(j, "", "joint_names"), "joint_names");
  if (names_json.size() > limits.max_joints)
    r.fail("joint_names", std::to_string(names_json.size()) + " joints exceed the limit of " +
                              std::to_string(limits.max_joints));
  std::vector<std::string> joint_names;
  std::set<std::string> seen;
  for (std::size_t i = 0; i < names_json.size(); ++i) {
    const std::string path = indexed("joint_names", i);
    joint_names.push_back(r.text(names_json[i], path));
    if (joint_names.back().empty()) r.fail(path, "a joint name is empty");
    if (!seen.insert(joint_names.back()).second)
      r.fail(path, "joint \"" + joint_names.back() + "\" is listed twice");
  }
  const long n = static_cast<long>(joint_names.size());
  const std::string count_reason = "joint_names has " + std::to_string(n);

  const json& wps = r.array(r.required(j, "", "waypoints"), "waypoints");
  if (wps.size() > limits.max_waypoints)
    r.fail("waypoints", std::to_string(wps.size()) + " waypoints exceed the limit of " +
                            std::to_string(limits.max_waypoints));
  std::vector<PlanWaypoint> waypoints;
  waypoints.reserve(wps.size());
  for (std::size_t k = 0; k < wps.size(); ++k) {
    const std::string path = indexed("waypoints", k);
    const json& w = r.object(wps[k], path);
    r.onlyFields(w, path,
                 {"t", "base_position", "base_orientation_wxyz", "base_velocity", "q", "qdot"});
    PlanWaypoint p;
    p.t = r.number(r.required(w, path, "t"), member(path, "t"), "s");
    if (k > 0 && !(p.t > waypoints.back().t))
      r.fail(member(path, "t"), num(p.t) + " s is not after " +
                                    member(indexed("waypoints", k - 1), "t") + " = " +
                                    num(waypoints.back().t) + " s: times must increase strictly");
    p.p_WB = r.vec3(r.required(w, path, "base_position"), member(path, "base_position"), "m");
    p.R_WB = r.quaternion(r.required(w, path, "base_orientation_wxyz"),
                          member(path, "base_orientation_wxyz"), 1e-9);
    p.v_WB = r.vec3(r.required(w, path, "base_velocity"), member(path, "base_velocity"), "m/s");
    p.q = r.numbers(r.required(w, path, "q"), member(path, "q"), n, "rad", count_reason);
    p.qdot = r.numbers(r.required(w, path, "qdot"), member(path, "qdot"), n, "rad/s", count_reason);
    waypoints.push_back(std::move(p));
  }

  const json& ivs = r.array(r.required(j, "", "support_intervals"), "support_intervals");
  std::vector<SupportInterval> support;
  for (std::size_t s = 0; s < ivs.size(); ++s) {
    const std::string path = indexed("support_intervals", s);
    const json& iv = r.object(ivs[s], path);
    r.onlyFields(iv, path, {"t_begin", "t_end", "support", "phase"});
    SupportInterval out;
    out.t_begin = r.number(r.required(iv, path, "t_begin"), member(path, "t_begin"), "s");
    out.t_end = r.number(r.required(iv, path, "t_end"), member(path, "t_end"), "s");
    if (!(out.t_end > out.t_begin))
      r.fail(path,
             "t_end = " + num(out.t_end) + " s is not after t_begin = " + num(out.t_begin) + " s");
    const std::string kind = r.text(r.required(iv, path, "support"), member(path, "support"));
    try {
      out.support = supportFromString(kind);
    } catch (const std::invalid_argument&) {
      r.fail(member(path, "support"),
             "\"" + kind + "\" is not one of \"double\", \"right\", \"left\"");
    }
    out.phase = r.text(r.required(iv, path, "phase"), member(path, "phase"));
    support.push_back(std::move(out));
  }

  std::optional<Plan> plan;
  try {
    plan.emplace(robot, std::move(joint_names), std::move(waypoints), std::move(support));
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(r.prefix() + e.what());
  }

  if (const json* g = r.optional(j, "generator")) plan->generator = r.text(*g, "generator");
  if (const json* o = r.optional(j, "obstacle")) plan->obstacle = readObstacleField(r, *o);
  if (const json* x = r.optional(j, "obstacle_x"))
    plan->obstacle_x = r.number(*x, "obstacle_x", "m");
  if (const json* p = r.optional(j, "parameters")) plan->parameters = readParameters(r, *p);
  if (const json* log = r.optional(j, "log")) {
    r.array(*log, "log");
    for (std::size_t i = 0; i < log->size(); ++i) {
      const std::string path = indexed("log", i);
      const json& a = r.object((*log)[i], path);
      r.onlyFields(a, path, {"tried", "outcome", "change"});
      PlanAttempt attempt;
      attempt.tried = r.text(r.required(a, path, "tried"), member(path, "tried"));
      attempt.outcome = r.text(r.required(a, path, "outcome"), member(path, "outcome"));
      attempt.change = r.text(r.required(a, path, "change"), member(path, "change"));
      plan->log.push_back(std::move(attempt));
    }
  }
  if (const json* targets = r.optional(j, "targets")) {
    r.array(*targets, "targets");
    for (std::size_t i = 0; i < targets->size(); ++i)
      plan->targets.push_back(readTarget(r, (*targets)[i], indexed("targets", i), limits));
  }
  return std::move(*plan);
}

}  // namespace

std::string planToJson(const Plan& plan) {
  // Every piece is built (and checked) before anything is emitted, so a plan that cannot be
  // represented throws without partial output.
  std::string out = "{\"schema\":" + ojson(kPlanSchema).dump();
  auto field = [&](const char* key, const std::string& value_text) {
    out += ",\n" + ojson(key).dump() + ":" + value_text;
  };
  field("robot", dumpField(ojson(plan.robot()), "robot"));
  field("generator", dumpField(ojson(plan.generator), "generator"));
  field("joint_names", dumpField(ojson(plan.jointNames()), "joint_names"));

  std::string wps = "[";
  const auto& waypoints = plan.waypoints();
  for (std::size_t k = 0; k < waypoints.size(); ++k) {
    const PlanWaypoint& w = waypoints[k];
    const std::string path = indexed("waypoints", k);
    ojson j;
    j["t"] = finite(w.t, member(path, "t"));
    j["base_position"] = vec(w.p_WB, member(path, "base_position"));
    j["base_orientation_wxyz"] = quatWxyz(w.R_WB, member(path, "base_orientation_wxyz"));
    j["base_velocity"] = vec(w.v_WB, member(path, "base_velocity"));
    j["q"] = vec(w.q, member(path, "q"));
    j["qdot"] = vec(w.qdot, member(path, "qdot"));
    wps += (k == 0 ? "\n" : ",\n") + dumpField(j, path);
  }
  field("waypoints", wps + "]");

  std::string ivs = "[";
  for (std::size_t s = 0; s < plan.support().size(); ++s) {
    const SupportInterval& iv = plan.support()[s];
    const std::string path = indexed("support_intervals", s);
    ojson j;
    j["t_begin"] = finite(iv.t_begin, member(path, "t_begin"));
    j["t_end"] = finite(iv.t_end, member(path, "t_end"));
    j["support"] = toString(iv.support);
    j["phase"] = iv.phase;
    ivs += (s == 0 ? "\n" : ",\n") + dumpField(j, path);
  }
  field("support_intervals", ivs + "]");

  if (plan.obstacle) {
    try {
      validateObstacle(*plan.obstacle);
    } catch (const std::invalid_argument& e) {
      writeFail("obstacle", e.what());
    }
    ojson j;
    j["depth"] = plan.obstacle->depth;
    j["height"] = plan.obstacle->height;
    j["width"] = plan.obstacle->width;
    field("obstacle", j.dump());
  }
  if (plan.obstacle_x) field("obstacle_x", ojson(finite(*plan.obstacle_x, "obstacle_x")).dump());
  if (plan.parameters) field("parameters", parametersJson(*plan.parameters).dump());

  std::string log = "[";
  for (std::size_t i = 0; i < plan.log.size(); ++i) {
    const PlanAttempt& a = plan.log[i];
    ojson j;
    j["tried"] = a.tried;
    j["outcome"] = a.outcome;
    j["change"] = a.change;
    log += (i == 0 ? "\n" : ",\n") + dumpField(j, indexed("log", i));
  }
  field("log", log + "]");

  std::string targets = "[";
  for (std::size_t i = 0; i < plan.targets.size(); ++i) {
    const std::string path = indexed("targets", i);
    targets += (i == 0 ? "\n" : ",\n") + dumpField(targetJson(plan.targets[i], path), path);
  }
  field("targets", targets + "]");
  return out + "}\n";
}

Plan parsePlanJson(const std::string& text, const std::string& label,
                   const PlanReadLimits& limits) {
  return parse(text, label, "parsePlanJson", limits);
}

Plan readPlan(const std::string& path, const PlanReadLimits& limits) {
  const std::string prefix = "readPlan(): " + path + ": ";
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) throw std::runtime_error(prefix + "cannot read the file: " + ec.message());
  if (size > limits.max_file_bytes)
    throw std::invalid_argument(prefix + std::to_string(size) + " bytes exceed the limit of " +
                                std::to_string(limits.max_file_bytes) + " bytes");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(prefix + "cannot open the file");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw std::runtime_error(prefix + "read error");
  return parse(buffer.str(), path, "readPlan", limits);
}

void writePlan(const Plan& plan, const std::string& path) {
  const std::string text = planToJson(plan);  // throws before any file is touched
  writeFileAtomically(path, text, "writePlan");
}

}  // namespace clearstep
