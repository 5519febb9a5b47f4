// The CI gate: suite and baseline files, the comparison, JUnit output (gate.h).
#include "text_format.h"

#include <clearstep/reports/gate.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

namespace clearstep {

namespace {

using nlohmann::json;
using reports_detail::escapeXml;
using reports_detail::formatFixed;
using reports_detail::formatNumber;

json readJson(const std::string& path, const char* fn) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument(std::string(fn) + ": " + path + ": cannot open the file");
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    throw std::invalid_argument(std::string(fn) + ": " + path + ": not JSON: " + e.what());
  }
}

[[noreturn]] void bad(const char* fn, const std::string& path, const std::string& field,
                      const std::string& why) {
  throw std::invalid_argument(std::string(fn) + ": " + path + ": " + field + ": " + why);
}

void checkSchema(const json& j, const char* fn, const std::string& path, const char* schema) {
  if (!j.is_object()) bad(fn, path, "document", "must be a JSON object");
  if (!j.contains("schema") || !j["schema"].is_string())
    bad(fn, path, "schema", std::string("missing; expected \"") + schema + "\"");
  if (j["schema"].get<std::string>() != schema)
    bad(fn, path, "schema", "\"" + j["schema"].get<std::string>() + "\" is not \"" + schema + "\"");
}

double number(const json& j, const char* key, const char* fn, const std::string& path,
              const std::string& where) {
  if (!j.contains(key) || !j[key].is_number()) bad(fn, path, where + "." + key, "missing number");
  const double v = j[key].get<double>();
  if (!std::isfinite(v)) bad(fn, path, where + "." + key, "must be finite");
  return v;
}

int rank(Outcome o) {
  switch (o) {
    case Outcome::CertifiedSafe:
      return 3;
    case Outcome::Infeasible:
      return 2;
    case Outcome::Unknown:
      return 1;
    case Outcome::Unsafe:
      return 0;
  }
  return 0;
}

std::string mm(double metres) { return formatFixed(metres * 1000, 2) + " mm"; }

}  // namespace

GateSuite readGateSuite(const std::string& path) {
  constexpr const char* fn = "readGateSuite()";
  const json j = readJson(path, fn);
  checkSchema(j, fn, path, "clearstep-gate-suite/1");
  GateSuite s;
  if (j.contains("clearance_drop_threshold_m")) {
    s.clearance_drop_threshold_m = number(j, "clearance_drop_threshold_m", fn, path, "suite");
    if (s.clearance_drop_threshold_m < 0)
      bad(fn, path, "clearance_drop_threshold_m", "must be >= 0");
  }
  if (j.contains("repair")) {
    if (!j["repair"].is_boolean()) bad(fn, path, "repair", "must be true or false");
    s.repair = j["repair"].get<bool>();
  }
  if (!j.contains("scenarios") || !j["scenarios"].is_array() || j["scenarios"].empty())
    bad(fn, path, "scenarios", "must be a non-empty array");
  std::set<std::string> names;
  for (std::size_t i = 0; i < j["scenarios"].size(); ++i) {
    const json& e = j["scenarios"][i];
    const std::string where = "scenarios[" + std::to_string(i) + "]";
    if (!e.is_object()) bad(fn, path, where, "must be an object");
    if (!e.contains("name") || !e["name"].is_string() || e["name"].get<std::string>().empty())
      bad(fn, path, where + ".name", "missing or empty");
    Scenario sc;
    sc.name = e["name"].get<std::string>();
    if (!names.insert(sc.name).second)
      bad(fn, path, where + ".name", "duplicate \"" + sc.name + "\"");
    sc.obstacle.depth = number(e, "depth", fn, path, where);
    sc.obstacle.height = number(e, "height", fn, path, where);
    sc.obstacle.width = e.contains("width") ? number(e, "width", fn, path, where) : 1.0;
    try {
      validateObstacle(sc.obstacle);
    } catch (const std::invalid_argument& err) {
      bad(fn, path, where, err.what());
    }
    s.scenarios.push_back(sc);
    s.why.push_back(e.contains("why") && e["why"].is_string() ? e["why"].get<std::string>() : "");
  }
  return s;
}

std::vector<GateBaselineEntry> readGateBaseline(const std::string& path) {
  constexpr const char* fn = "readGateBaseline()";
  const json j = readJson(path, fn);
  checkSchema(j, fn, path, "clearstep-gate-baseline/1");
  if (!j.contains("results") || !j["results"].is_array())
    bad(fn, path, "results", "must be an array");
  std::vector<GateBaselineEntry> out;
  std::set<std::string> names;
  for (std::size_t i = 0; i < j["results"].size(); ++i) {
    const json& e = j["results"][i];
    const std::string where = "results[" + std::to_string(i) + "]";
    if (!e.is_object() || !e.contains("name") || !e["name"].is_string())
      bad(fn, path, where + ".name", "missing");
    GateBaselineEntry b;
    b.name = e["name"].get<std::string>();
    if (!names.insert(b.name).second)
      bad(fn, path, where + ".name", "duplicate \"" + b.name + "\"");
    if (!e.contains("outcome") || !e["outcome"].is_string())
      bad(fn, path, where + ".outcome", "missing");
    try {
      b.outcome = outcomeFromString(e["outcome"].get<std::string>());
    } catch (const std::invalid_argument& err) {
      bad(fn, path, where + ".outcome", err.what());
    }
    if (!e.contains("min_clearance_m") || e["min_clearance_m"].is_null())
      b.min_clearance = std::nan("");
    else
      b.min_clearance = number(e, "min_clearance_m", fn, path, where);
    out.push_back(b);
  }
  return out;
}

std::string gateBaselineJson(const std::vector<ScenarioResult>& results) {
  json j;
  j["schema"] = "clearstep-gate-baseline/1";
  j["results"] = json::array();
  for (const ScenarioResult& r : results) {
    json e;
    e["name"] = r.name;
    e["outcome"] = toString(r.outcome);
    e["min_clearance_m"] = std::isfinite(r.min_clearance) ? json(r.min_clearance) : json(nullptr);
    j["results"].push_back(e);
  }
  return j.dump(2) + "\n";
}

std::vector<GateFinding> compareWithBaseline(const std::vector<ScenarioResult>& results,
                                             const std::vector<GateBaselineEntry>& baseline,
                                             double threshold) {
  std::map<std::string, const GateBaselineEntry*> by_name;
  for (const GateBaselineEntry& b : baseline) by_name[b.name] = &b;
  std::vector<GateFinding> findings;
  for (const ScenarioResult& r : results) {
    GateFinding f;
    f.name = r.name;
    const auto it = by_name.find(r.name);
    if (it == by_name.end()) {
      f.fails = true;
      f.message = "not in the baseline (outcome " + std::string(toString(r.outcome)) +
                  "); run with --update-baseline to add it";
      findings.push_back(f);
      continue;
    }
    const GateBaselineEntry& b = *it->second;
    std::vector<std::string> notes;
    if (r.outcome != b.outcome) {
      const bool worse = rank(r.outcome) < rank(b.outcome);
      const bool new_unknown = r.outcome == Outcome::Unknown;
      f.fails = f.fails || worse || new_unknown;
      notes.push_back(std::string("outcome ") + toString(b.outcome) + " -> " + toString(r.outcome) +
                      (worse         ? " (worse)"
                       : new_unknown ? " (new unknown)"
                                     : " (better)"));
    }
    if (std::isfinite(r.min_clearance) && std::isfinite(b.min_clearance)) {
      const double drop = b.min_clearance - r.min_clearance;
      if (drop > threshold) {
        f.fails = true;
        notes.push_back("min clearance " + mm(b.min_clearance) + " -> " + mm(r.min_clearance) +
                        " (dropped " + mm(drop) + " > threshold " + mm(threshold) + ")");
      } else if (std::abs(drop) > 1e-9) {
        notes.push_back("min clearance " + mm(b.min_clearance) + " -> " + mm(r.min_clearance));
      }
    }
    for (std::size_t i = 0; i < notes.size(); ++i) f.message += (i ? "; " : "") + notes[i];
    findings.push_back(f);
  }
  return findings;
}

std::string gateJunitXml(const std::vector<ScenarioResult>& results,
                         const std::vector<GateFinding>& findings) {
  std::map<std::string, const GateFinding*> by_name;
  for (const GateFinding& f : findings) by_name[f.name] = &f;
  std::size_t failures = 0, errors = 0;
  double total = 0;
  std::ostringstream cases;
  for (const ScenarioResult& r : results) {
    total += r.seconds;
    const auto it = by_name.find(r.name);
    const GateFinding* f = it == by_name.end() ? nullptr : it->second;
    cases << "    <testcase classname=\"clearstep.gate\" name=\"" << escapeXml(r.name)
          << "\" time=\"" << formatFixed(r.seconds, 3) << "\">\n";
    cases << "      <properties>\n        <property name=\"outcome\" value=\""
          << toString(r.outcome) << "\"/>\n        <property name=\"min_clearance_m\" value=\""
          << (std::isfinite(r.min_clearance) ? formatNumber(r.min_clearance) : "")
          << "\"/>\n      </properties>\n";
    if (f && f->fails) {
      const bool error = r.outcome == Outcome::Unknown;
      (error ? errors : failures) += 1;
      const char* tag = error ? "error" : "failure";
      cases << "      <" << tag << " type=\"" << (error ? "unknown" : "regression")
            << "\" message=\"" << escapeXml(f->message) << "\">" << escapeXml(r.reason) << "</"
            << tag << ">\n";
    }
    cases << "      <system-out>"
          << escapeXml(std::string(toString(r.outcome)) + ": " + r.reason +
                       (f && !f->message.empty() ? " [" + f->message + "]" : ""))
          << "</system-out>\n    </testcase>\n";
  }
  std::ostringstream out;
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites>\n  <testsuite name=\"clearstep "
         "gate\" tests=\""
      << results.size() << "\" failures=\"" << failures << "\" errors=\"" << errors << "\" time=\""
      << formatFixed(total, 3) << "\">\n"
      << cases.str() << "  </testsuite>\n</testsuites>\n";
  return out.str();
}

}  // namespace clearstep
