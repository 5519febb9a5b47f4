#include <clearstep/planner/obstacle.h>

#include "format_number.h"
#include "json_text.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace clearstep {
namespace {

using detail::num;
using nlohmann::json;

constexpr const char* kSchema = "clearstep-obstacle/1";

/** "" when `value` is an acceptable size, else why not. */
std::string sizeProblem(double value) {
  if (!std::isfinite(value)) return "value " + num(value) + " m is not finite";
  if (!(value > 0)) return "value " + num(value) + " m must be > 0";
  if (value > kMaxObstacleSize) {
    return "value " + num(value) + " m exceeds the " + num(kMaxObstacleSize) + " m limit";
  }
  return "";
}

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

/** First pass over the text: finds syntax errors and number overflows and which top-level
 *  field they occur in, and duplicate top-level fields (which nlohmann would silently
 *  collapse). */
class FieldTracker : public nlohmann::json_sax<json> {
 public:
  std::string error;                           ///< empty when the text parsed
  std::string duplicate;                       ///< a top-level field that appears twice
  std::map<std::string, std::string> written;  ///< top-level floating fields as written

  bool null() override { return value(); }
  bool boolean(bool) override { return value(); }
  bool number_integer(number_integer_t) override { return value(); }
  bool number_unsigned(number_unsigned_t) override { return value(); }
  bool number_float(number_float_t, const string_t& text) override {
    if (stack_.size() == 1 && pending_) written[key_] = text;
    return value();
  }
  bool string(string_t&) override { return value(); }
  bool binary(binary_t&) override { return value(); }
  bool start_object(std::size_t) override {
    stack_.push_back(true);
    return true;
  }
  bool key(string_t& k) override {
    if (stack_.size() == 1) {
      if (!seen_.insert(k).second && duplicate.empty()) duplicate = k;
      key_ = k;
      pending_ = true;
    }
    return true;
  }
  bool end_object() override { return end(); }
  bool start_array(std::size_t) override {
    stack_.push_back(false);
    return true;
  }
  bool end_array() override { return end(); }
  bool parse_error(std::size_t, const std::string& last_token,
                   const nlohmann::detail::exception& ex) override {
    const std::string what = stripPrefix(ex.what());
    if (ex.id == 406) {  // number overflow: the value is beyond the double range
      error = "value " + last_token + " is not a finite double (" + what + ")";
    } else {
      error = "not valid JSON: " + what;
    }
    if (pending_ && stack_.size() == 1) error = "field \"" + key_ + "\": " + error;
    return false;
  }

 private:
  bool value() {
    if (stack_.size() == 1) pending_ = false;
    return true;
  }
  bool end() {
    stack_.pop_back();
    if (stack_.size() == 1) pending_ = false;
    return true;
  }
  std::vector<bool> stack_;  // true: object
  std::set<std::string> seen_;
  std::string key_;
  bool pending_ = false;
};

Obstacle parse(const std::string& text, const std::string& label, const char* fn) {
  const std::string prefix = std::string(fn) + "(): " + label + ": ";
  auto fail = [&](const std::string& what) { throw std::invalid_argument(prefix + what); };

  FieldTracker tracker;
  if (!json::sax_parse(text, &tracker) || !tracker.error.empty()) {
    fail(tracker.error.empty() ? std::string("not valid JSON") : tracker.error);
  }
  if (!tracker.duplicate.empty()) fail("field \"" + tracker.duplicate + "\" appears twice");
  const json j = json::parse(text);
  if (!j.is_object()) {
    fail("the top level is " + std::string(j.type_name()) + " " + shortDump(j) + ", not an object");
  }
  for (const auto& item : j.items()) {
    const std::string& k = item.key();
    if (k != "schema" && k != "depth" && k != "height" && k != "width") {
      fail("unknown field \"" + k + "\" (value " + shortDump(item.value()) +
           "); expected schema, depth, height, width");
    }
  }
  if (!j.contains("schema"))
    fail("missing field \"schema\" (expected \"" + std::string(kSchema) + "\")");
  const json& schema = j.at("schema");
  if (!schema.is_string()) {
    fail("field \"schema\" must be a string, got " + std::string(schema.type_name()) + " " +
         shortDump(schema));
  }
  if (schema.get<std::string>() != kSchema) {
    fail("field \"schema\": unknown schema " + shortDump(schema) + "; expected \"" +
         std::string(kSchema) + "\"");
  }
  auto size = [&](const char* field, bool required, double fallback) {
    if (!j.contains(field)) {
      if (required) fail(std::string("missing field \"") + field + "\" (m)");
      return fallback;
    }
    const json& v = j.at(field);
    if (!v.is_number()) {
      fail(std::string("field \"") + field + "\" must be a number (m), got " +
           std::string(v.type_name()) + " " + shortDump(v));
    }
    const double value = v.get<double>();
    std::string problem = sizeProblem(value);
    if (!problem.empty()) {
      const auto w = tracker.written.find(field);
      if (w != tracker.written.end() && w->second != num(value)) {
        problem += " (written " + w->second + ")";
      }
      fail(std::string("field \"") + field + "\": " + problem);
    }
    return value;
  };
  Obstacle o;
  o.depth = size("depth", true, 0.0);
  o.height = size("height", true, 0.0);
  o.width = size("width", false, Obstacle{}.width);
  return o;
}

void validate(const Obstacle& o, const char* fn) {
  const std::pair<const char*, double> fields[] = {
      {"depth", o.depth}, {"height", o.height}, {"width", o.width}};
  for (const auto& [name, value] : fields) {
    const std::string problem = sizeProblem(value);
    if (!problem.empty()) {
      throw std::invalid_argument(std::string(fn) + "(): " + name + ": " + problem);
    }
  }
}

}  // namespace

void validateObstacle(const Obstacle& obstacle) { validate(obstacle, "validateObstacle"); }

Obstacle readObstacle(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("readObstacle(): " + path + ": cannot open the file");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw std::runtime_error("readObstacle(): " + path + ": read error");
  return parse(buffer.str(), path, "readObstacle");
}

Obstacle parseObstacleJson(const std::string& text, const std::string& label) {
  return parse(text, label, "parseObstacleJson");
}

std::string obstacleToJson(const Obstacle& obstacle) {
  validate(obstacle, "obstacleToJson");
  nlohmann::ordered_json j;
  j["schema"] = kSchema;
  j["depth"] = obstacle.depth;
  j["height"] = obstacle.height;
  j["width"] = obstacle.width;
  return j.dump();
}

}  // namespace clearstep
