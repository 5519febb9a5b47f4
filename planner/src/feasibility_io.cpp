// The feasibility table's JSON file format (feasibility.h); nlohmann_json stays in this file.
#include <clearstep/geometry/atomic_file.h>
#include <clearstep/planner/feasibility.h>

#include "format_number.h"
#include "json_text.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace clearstep {

namespace {

using detail::num;
using json = nlohmann::ordered_json;

constexpr const char* kSchema = "clearstep-feasibility/1";

// ---- writing ----

json point(const Point2& p) { return json::array({p.x(), p.y()}); }

json points(const std::vector<Point2>& ps) {
  json a = json::array();
  for (const Point2& p : ps) a.push_back(point(p));
  return a;
}

template <std::size_t N>
json array(const std::array<double, N>& v) {
  json a = json::array();
  for (double d : v) a.push_back(std::isfinite(d) ? json(d) : json(nullptr));
  return a;
}

json body(const SagittalBody& b) { return {{"mass", b.mass}, {"p_BCm", point(b.p_BCm)}}; }

json leg(const SagittalLegModel& l) {
  json j;
  j["name"] = l.name;
  j["joints"] = json::array({l.joints[0], l.joints[1], l.joints[2]});
  j["sign"] = array(l.sign);
  j["lower"] = array(l.lower);
  j["upper"] = array(l.upper);
  j["p_WH"] = point(l.p_WH);
  j["p_HK"] = point(l.p_HK);
  j["p_KA"] = point(l.p_KA);
  j["p_AS"] = point(l.p_AS);
  j["thigh"] = points(l.thigh);
  j["shank"] = points(l.shank);
  j["foot"] = points(l.foot);
  j["thigh_body"] = body(l.thigh_body);
  j["shank_body"] = body(l.shank_body);
  j["foot_body"] = body(l.foot_body);
  return j;
}

json optionsJson(const FeasibilityOptions& o) {
  json j;
  j["depths"] = o.depths;
  j["global_algorithm"] = o.global_algorithm;
  j["local_algorithm"] = o.local_algorithm;
  j["global_evaluations"] = o.global_evaluations;
  j["global_restarts"] = o.global_restarts;
  j["global_population"] = o.global_population;
  j["local_evaluations"] = o.local_evaluations;
  j["local_xtol_rel"] = o.local_xtol_rel;
  j["seed"] = o.seed;
  j["clearance"] = o.clearance;
  j["balance_margin"] = o.balance_margin;
  j["min_knee_flexion"] = o.min_knee_flexion;
  j["phase2_samples"] = o.phase2_samples;
  j["crossing_offsets"] = o.crossing_offsets;
  j["close_shank_gap"] = o.close_shank_gap;
  j["solve_phases_separately"] = o.solve_phases_separately;
  return j;
}

json snapshotJson(const FeasibilitySnapshot& s) {
  json j;
  j["name"] = s.name;
  j["phase"] = s.phase;
  j["support"] = toString(s.support);
  j["p_W_waist"] = point(s.p_W_waist);
  j["q_lead"] = array(s.q_lead);
  j["q_rear"] = array(s.q_rear);
  j["p_W_lead_ankle"] = point(s.p_W_lead_ankle);
  j["p_W_rear_ankle"] = point(s.p_W_rear_ankle);
  j["lead_sole_angle"] = s.lead_sole_angle;
  j["rear_sole_angle"] = s.rear_sole_angle;
  j["com_x"] = s.com_x;
  j["support_min_x"] = s.support_min_x;
  j["support_max_x"] = s.support_max_x;
  j["clearance"] = s.clearance;
  j["height_margin"] = std::isfinite(s.height_margin) ? json(s.height_margin) : json(nullptr);
  return j;
}

json rowJson(const FeasibilityRow& r) {
  json j;
  j["depth"] = r.depth;
  j["h_max"] = r.h_max;
  j["step_length"] = r.step_length;
  j["obstacle_distance"] = r.obstacle_distance;
  j["waist_x_end_phase1"] = r.waist_x_end_phase1;
  j["waist_z_end_phase1"] = r.waist_z_end_phase1;
  j["waist_x_start_phase3"] = r.waist_x_start_phase3;
  j["binding_phase"] = r.binding_phase;
  j["phase_height_margin"] = array(r.phase_height_margin);
  j["phase_h_max"] = array(r.phase_h_max);
  j["h_independent"] = r.h_independent;
  j["repaired"] = r.repaired;
  j["evaluations"] = r.evaluations;
  json snaps = json::array();
  for (const FeasibilitySnapshot& s : r.snapshots) snaps.push_back(snapshotJson(s));
  j["snapshots"] = snaps;
  return j;
}

// ---- reading ----

/** Field access with messages "FN(): LABEL: field 'F' ...". */
struct Reader {
  std::string prefix;  ///< "parseFeasibilityJson(): label: "

  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    throw std::invalid_argument(prefix + "field '" + field + "' " + what);
  }

  const json& at(const json& obj, const std::string& parent, const std::string& key) const {
    const std::string field = parent.empty() ? key : parent + "." + key;
    if (!obj.is_object()) fail(parent.empty() ? "(top level)" : parent, "must be an object");
    auto it = obj.find(key);
    if (it == obj.end()) fail(field, "is missing");
    return *it;
  }

  static std::string join(const std::string& parent, const std::string& key) {
    return parent.empty() ? key : parent + "." + key;
  }

  double number(const json& v, const std::string& field) const {
    if (!v.is_number()) fail(field, "must be a number, got " + detail::shortJsonText(v));
    const double d = v.get<double>();
    if (!std::isfinite(d)) fail(field, "is not finite: " + detail::shortJsonText(v));
    return d;
  }
  double number(const json& obj, const std::string& parent, const std::string& key) const {
    return number(at(obj, parent, key), join(parent, key));
  }
  /** A number or null (NaN). */
  double numberOrNull(const json& v, const std::string& field) const {
    if (v.is_null()) return std::numeric_limits<double>::quiet_NaN();
    return number(v, field);
  }
  /** A number or null (+inf). */
  double infinityIfNull(const json& v, const std::string& field) const {
    if (v.is_null()) return std::numeric_limits<double>::infinity();
    return number(v, field);
  }
  double positive(const json& obj, const std::string& parent, const std::string& key) const {
    const double d = number(obj, parent, key);
    if (!(d > 0)) fail(join(parent, key), "must be > 0, got " + num(d));
    return d;
  }
  long integer(const json& obj, const std::string& parent, const std::string& key) const {
    const json& v = at(obj, parent, key);
    if (!v.is_number_integer())
      fail(join(parent, key), "must be an integer, got " + detail::shortJsonText(v));
    return v.get<long>();
  }
  bool boolean(const json& obj, const std::string& parent, const std::string& key) const {
    const json& v = at(obj, parent, key);
    if (!v.is_boolean())
      fail(join(parent, key), "must be true or false, got " + detail::shortJsonText(v));
    return v.get<bool>();
  }
  std::string string(const json& obj, const std::string& parent, const std::string& key) const {
    const json& v = at(obj, parent, key);
    if (!v.is_string())
      fail(join(parent, key), "must be a string, got " + detail::shortJsonText(v));
    return v.get<std::string>();
  }
  const json& arrayOf(const json& obj, const std::string& parent, const std::string& key,
                      std::size_t min_size) const {
    const json& v = at(obj, parent, key);
    if (!v.is_array() || v.size() < min_size)
      fail(join(parent, key), "must be an array of at least " + std::to_string(min_size) +
                                  " elements, got " + detail::shortJsonText(v));
    return v;
  }
  std::vector<double> numbers(const json& obj, const std::string& parent,
                              const std::string& key) const {
    const json& a = arrayOf(obj, parent, key, 1);
    std::vector<double> out;
    for (std::size_t i = 0; i < a.size(); ++i)
      out.push_back(number(a[i], join(parent, key) + "[" + std::to_string(i) + "]"));
    return out;
  }
  std::array<double, 3> triple(const json& obj, const std::string& parent, const std::string& key,
                               bool allow_null = false) const {
    const json& a = at(obj, parent, key);
    const std::string f = join(parent, key);
    if (!a.is_array() || a.size() != 3)
      fail(f, "must be an array of 3 numbers, got " + detail::shortJsonText(a));
    std::array<double, 3> out{};
    for (std::size_t i = 0; i < 3; ++i) {
      const std::string fi = f + "[" + std::to_string(i) + "]";
      out[i] = allow_null ? numberOrNull(a[i], fi) : number(a[i], fi);
    }
    return out;
  }
  Point2 pointAt(const json& v, const std::string& f) const {
    if (!v.is_array() || v.size() != 2)
      fail(f, "must be an [x, z] pair, got " + detail::shortJsonText(v));
    return {number(v[0], f + "[0]"), number(v[1], f + "[1]")};
  }
  Point2 pointOf(const json& obj, const std::string& parent, const std::string& key) const {
    return pointAt(at(obj, parent, key), join(parent, key));
  }
  std::vector<Point2> pointsOf(const json& obj, const std::string& parent,
                               const std::string& key) const {
    const json& a = arrayOf(obj, parent, key, 2);
    std::vector<Point2> out;
    for (std::size_t i = 0; i < a.size(); ++i)
      out.push_back(pointAt(a[i], join(parent, key) + "[" + std::to_string(i) + "]"));
    return out;
  }
  SagittalBody bodyOf(const json& obj, const std::string& parent, const std::string& key) const {
    const json& b = at(obj, parent, key);
    const std::string f = join(parent, key);
    SagittalBody out;
    out.mass = number(b, f, "mass");
    if (out.mass < 0) fail(f + ".mass", "must be >= 0, got " + num(out.mass));
    out.p_BCm = pointOf(b, f, "p_BCm");
    return out;
  }
};

SagittalLegModel readLeg(const Reader& r, const json& j, const std::string& f) {
  SagittalLegModel l;
  l.name = r.string(j, f, "name");
  const json& joints = r.at(j, f, "joints");
  if (!joints.is_array() || joints.size() != 3)
    r.fail(f + ".joints", "must be an array of 3 joint names");
  for (std::size_t i = 0; i < 3; ++i) {
    if (!joints[i].is_string())
      r.fail(f + ".joints[" + std::to_string(i) + "]", "must be a string");
    l.joints[i] = joints[i].get<std::string>();
  }
  l.sign = r.triple(j, f, "sign");
  for (std::size_t i = 0; i < 3; ++i)
    if (std::abs(l.sign[i]) != 1.0)
      r.fail(f + ".sign[" + std::to_string(i) + "]", "must be 1 or -1, got " + num(l.sign[i]));
  l.lower = r.triple(j, f, "lower");
  l.upper = r.triple(j, f, "upper");
  for (std::size_t i = 0; i < 3; ++i)
    if (l.lower[i] > l.upper[i])
      r.fail(f + ".lower[" + std::to_string(i) + "]",
             "= " + num(l.lower[i]) + " is above upper " + num(l.upper[i]));
  l.p_WH = r.pointOf(j, f, "p_WH");
  l.p_HK = r.pointOf(j, f, "p_HK");
  l.p_KA = r.pointOf(j, f, "p_KA");
  l.p_AS = r.pointOf(j, f, "p_AS");
  l.thigh = r.pointsOf(j, f, "thigh");
  l.shank = r.pointsOf(j, f, "shank");
  l.foot = r.pointsOf(j, f, "foot");
  l.thigh_body = r.bodyOf(j, f, "thigh_body");
  l.shank_body = r.bodyOf(j, f, "shank_body");
  l.foot_body = r.bodyOf(j, f, "foot_body");
  return l;
}

FeasibilityOptions readOptions(const Reader& r, const json& j) {
  const std::string f = "options";
  FeasibilityOptions o;
  o.depths = r.numbers(j, f, "depths");
  o.global_algorithm = r.string(j, f, "global_algorithm");
  o.local_algorithm = r.string(j, f, "local_algorithm");
  o.global_evaluations = static_cast<int>(r.integer(j, f, "global_evaluations"));
  o.global_restarts = static_cast<int>(r.integer(j, f, "global_restarts"));
  o.global_population = static_cast<int>(r.integer(j, f, "global_population"));
  o.local_evaluations = static_cast<int>(r.integer(j, f, "local_evaluations"));
  o.local_xtol_rel = r.number(j, f, "local_xtol_rel");
  const long seed = r.integer(j, f, "seed");
  if (seed < 0 || seed > static_cast<long>(std::numeric_limits<unsigned>::max()))
    r.fail("options.seed", "must be in [0, 2^32), got " + std::to_string(seed));
  o.seed = static_cast<unsigned>(seed);
  o.clearance = r.number(j, f, "clearance");
  o.balance_margin = r.number(j, f, "balance_margin");
  o.min_knee_flexion = r.number(j, f, "min_knee_flexion");
  o.phase2_samples = static_cast<int>(r.integer(j, f, "phase2_samples"));
  o.crossing_offsets = r.numbers(j, f, "crossing_offsets");
  o.close_shank_gap = r.boolean(j, f, "close_shank_gap");
  o.solve_phases_separately = r.boolean(j, f, "solve_phases_separately");
  try {
    validateFeasibilityOptions(o);
  } catch (const std::invalid_argument& e) {
    r.fail("options", std::string("is invalid: ") + e.what());
  }
  return o;
}

SnapshotSupport readSupport(const Reader& r, const json& j, const std::string& f) {
  const std::string s = r.string(j, f, "support");
  if (s == "rear") return SnapshotSupport::Rear;
  if (s == "front") return SnapshotSupport::Front;
  if (s == "both") return SnapshotSupport::Both;
  r.fail(f + ".support", "must be \"rear\", \"front\" or \"both\", got \"" + s + "\"");
}

FeasibilitySnapshot readSnapshot(const Reader& r, const json& j, const std::string& f) {
  FeasibilitySnapshot s;
  s.name = r.string(j, f, "name");
  s.phase = static_cast<int>(r.integer(j, f, "phase"));
  if (s.phase < 1 || s.phase > 3)
    r.fail(f + ".phase", "must be 1, 2 or 3, got " + std::to_string(s.phase));
  s.support = readSupport(r, j, f);
  s.p_W_waist = r.pointOf(j, f, "p_W_waist");
  s.q_lead = r.triple(j, f, "q_lead");
  s.q_rear = r.triple(j, f, "q_rear");
  s.p_W_lead_ankle = r.pointOf(j, f, "p_W_lead_ankle");
  s.p_W_rear_ankle = r.pointOf(j, f, "p_W_rear_ankle");
  s.lead_sole_angle = r.number(j, f, "lead_sole_angle");
  s.rear_sole_angle = r.number(j, f, "rear_sole_angle");
  s.com_x = r.number(j, f, "com_x");
  s.support_min_x = r.number(j, f, "support_min_x");
  s.support_max_x = r.number(j, f, "support_max_x");
  s.clearance = r.number(j, f, "clearance");
  s.height_margin = r.infinityIfNull(r.at(j, f, "height_margin"), f + ".height_margin");
  return s;
}

FeasibilityRow readRow(const Reader& r, const json& j, const std::string& f) {
  FeasibilityRow row;
  row.depth = r.positive(j, f, "depth");
  row.h_max = r.positive(j, f, "h_max");
  row.step_length = r.positive(j, f, "step_length");
  row.obstacle_distance = r.number(j, f, "obstacle_distance");
  row.waist_x_end_phase1 = r.number(j, f, "waist_x_end_phase1");
  row.waist_z_end_phase1 = r.positive(j, f, "waist_z_end_phase1");
  row.waist_x_start_phase3 = r.number(j, f, "waist_x_start_phase3");
  row.binding_phase = static_cast<int>(r.integer(j, f, "binding_phase"));
  if (row.binding_phase < 1 || row.binding_phase > 3)
    r.fail(f + ".binding_phase", "must be 1, 2 or 3, got " + std::to_string(row.binding_phase));
  row.phase_height_margin = r.triple(j, f, "phase_height_margin", true);
  for (double& m : row.phase_height_margin)
    if (std::isnan(m)) m = std::numeric_limits<double>::infinity();
  row.phase_h_max = r.triple(j, f, "phase_h_max", true);
  row.h_independent = r.positive(j, f, "h_independent");
  row.repaired = r.boolean(j, f, "repaired");
  row.evaluations = r.integer(j, f, "evaluations");
  const json& snaps = r.arrayOf(j, f, "snapshots", 1);
  for (std::size_t i = 0; i < snaps.size(); ++i)
    row.snapshots.push_back(readSnapshot(r, snaps[i], f + ".snapshots[" + std::to_string(i) + "]"));
  return row;
}

FeasibilityTable parse(const std::string& text, const std::string& prefix) {
  const Reader r{prefix};
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::parse_error& e) {
    throw std::invalid_argument(prefix + "not valid JSON: " + e.what());
  }
  if (!doc.is_object()) throw std::invalid_argument(prefix + "the top level must be an object");
  const std::string schema = r.string(doc, "", "schema");
  if (schema != kSchema) r.fail("schema", "is \"" + schema + "\"; expected \"" + kSchema + "\"");
  FeasibilityTable t;
  t.robot_name = r.string(doc, "", "robot");
  t.generator = r.string(doc, "", "generator");
  t.options = readOptions(r, r.at(doc, "", "options"));
  const json& sm = r.at(doc, "", "sagittal_model");
  const std::string f = "sagittal_model";
  t.sagittal_model.robot_name = r.string(sm, f, "robot_name");
  t.sagittal_model.lead = readLeg(r, r.at(sm, f, "lead"), f + ".lead");
  t.sagittal_model.rear = readLeg(r, r.at(sm, f, "rear"), f + ".rear");
  t.sagittal_model.waist_body = r.bodyOf(sm, f, "waist_body");
  t.sagittal_model.total_mass = r.positive(sm, f, "total_mass");
  t.sagittal_model.toe_length = r.positive(sm, f, "toe_length");
  t.sagittal_model.heel_length = r.positive(sm, f, "heel_length");
  t.sagittal_model.ankle_height = r.positive(sm, f, "ankle_height");
  const json& rows = r.arrayOf(doc, "", "rows", 1);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const std::string rf = "rows[" + std::to_string(i) + "]";
    t.rows.push_back(readRow(r, rows[i], rf));
    if (i > 0 && !(t.rows[i].depth > t.rows[i - 1].depth))
      r.fail(rf + ".depth", "= " + num(t.rows[i].depth) + " m does not increase (previous " +
                                num(t.rows[i - 1].depth) + " m)");
  }
  if (t.rows.size() != t.options.depths.size())
    r.fail("rows", "has " + std::to_string(t.rows.size()) + " rows but options.depths has " +
                       std::to_string(t.options.depths.size()) + " depths");
  for (std::size_t i = 0; i < t.rows.size(); ++i)
    if (t.rows[i].depth != t.options.depths[i])
      r.fail("rows[" + std::to_string(i) + "].depth",
             "= " + num(t.rows[i].depth) + " m differs from options.depths[" + std::to_string(i) +
                 "] = " + num(t.options.depths[i]) + " m");
  return t;
}

}  // namespace

std::string feasibilityToJson(const FeasibilityTable& table) {
  json j;
  j["schema"] = kSchema;
  j["robot"] = table.robot_name;
  j["generator"] = table.generator;
  j["options"] = optionsJson(table.options);
  const SagittalRobotModel& m = table.sagittal_model;
  json sm;
  sm["robot_name"] = m.robot_name;
  sm["lead"] = leg(m.lead);
  sm["rear"] = leg(m.rear);
  sm["waist_body"] = body(m.waist_body);
  sm["total_mass"] = m.total_mass;
  sm["toe_length"] = m.toe_length;
  sm["heel_length"] = m.heel_length;
  sm["ankle_height"] = m.ankle_height;
  j["sagittal_model"] = sm;
  json rows = json::array();
  for (const FeasibilityRow& r : table.rows) rows.push_back(rowJson(r));
  j["rows"] = rows;
  return j.dump(1) + "\n";
}

FeasibilityTable parseFeasibilityJson(const std::string& text, const std::string& label) {
  return parse(text, "parseFeasibilityJson(): " + label + ": ");
}

FeasibilityTable readFeasibilityTable(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("readFeasibilityTable(): " + path + ": cannot be opened");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw std::runtime_error("readFeasibilityTable(): " + path + ": read error");
  return parse(text.str(), "readFeasibilityTable(): " + path + ": ");
}

void writeFeasibilityTable(const FeasibilityTable& table, const std::string& path) {
  writeFileAtomically(path, feasibilityToJson(table));
}

}  // namespace clearstep
