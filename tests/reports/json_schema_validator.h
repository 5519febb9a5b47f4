#pragma once
// A small JSON Schema validator for the tests: exactly the keywords report.schema.json uses.
// Validation keywords: type (string or array of: object, array, string, number, integer,
// boolean, null), enum, required, properties, additionalProperties (false or a schema), items
// (one schema), minItems, maxItems, minimum, maximum, oneOf, $ref (to "#/$defs/NAME" only).
// Annotations ignored: $schema, $id, title, description; $defs holds the referenced schemas.
// Any other keyword throws std::runtime_error, so the schema cannot use a keyword that is
// silently not checked.
#include <nlohmann/json.hpp>

#include <cmath>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace clearstep::test {

class JsonSchemaValidator {
 public:
  explicit JsonSchemaValidator(nlohmann::json schema) : root_(std::move(schema)) {}

  /** The errors of `doc` against the schema ("path: what"), empty when it validates. */
  std::vector<std::string> validate(const nlohmann::json& doc) const {
    std::vector<std::string> errors;
    check(root_, doc, "$", errors);
    return errors;
  }

 private:
  static bool hasType(const nlohmann::json& v, const std::string& t) {
    if (t == "object") return v.is_object();
    if (t == "array") return v.is_array();
    if (t == "string") return v.is_string();
    if (t == "boolean") return v.is_boolean();
    if (t == "null") return v.is_null();
    if (t == "number") return v.is_number();
    if (t == "integer")
      return v.is_number_integer() ||
             (v.is_number_float() && std::floor(v.get<double>()) == v.get<double>());
    throw std::runtime_error("JsonSchemaValidator: unknown type '" + t + "'");
  }

  const nlohmann::json& resolve(const std::string& ref) const {
    const std::string prefix = "#/$defs/";
    if (ref.rfind(prefix, 0) != 0)
      throw std::runtime_error("JsonSchemaValidator: unsupported $ref '" + ref + "'");
    return root_.at("$defs").at(ref.substr(prefix.size()));
  }

  void check(const nlohmann::json& s, const nlohmann::json& v, const std::string& path,
             std::vector<std::string>& errors) const {
    static const std::set<std::string> kKnown = {
        "$schema", "$id",      "title",    "description", "$defs",
        "type",    "enum",     "required", "properties",  "additionalProperties",
        "items",   "minItems", "maxItems", "minimum",     "maximum",
        "oneOf",   "$ref"};
    for (auto it = s.begin(); it != s.end(); ++it)
      if (!kKnown.count(it.key()))
        throw std::runtime_error("JsonSchemaValidator: unsupported keyword '" + it.key() + "' at " +
                                 path);
    if (s.contains("$ref")) check(resolve(s["$ref"].get<std::string>()), v, path, errors);
    if (s.contains("type")) {
      bool ok = false;
      if (s["type"].is_string()) {
        ok = hasType(v, s["type"].get<std::string>());
      } else {
        for (const auto& t : s["type"]) ok = ok || hasType(v, t.get<std::string>());
      }
      if (!ok) {
        errors.push_back(path + ": " + v.type_name() + " is not of type " + s["type"].dump());
        return;
      }
    }
    if (s.contains("enum")) {
      bool found = false;
      for (const auto& e : s["enum"]) found = found || e == v;
      if (!found) errors.push_back(path + ": " + v.dump() + " is not one of " + s["enum"].dump());
    }
    if (s.contains("oneOf")) {
      int matches = 0;
      for (const auto& sub : s["oneOf"]) {
        std::vector<std::string> e;
        check(sub, v, path, e);
        matches += e.empty();
      }
      if (matches != 1)
        errors.push_back(path + ": matches " + std::to_string(matches) +
                         " of the oneOf schemas, not exactly 1");
    }
    if (v.is_number()) {
      if (s.contains("minimum") && v.get<double>() < s["minimum"].get<double>())
        errors.push_back(path + ": " + v.dump() + " < minimum " + s["minimum"].dump());
      if (s.contains("maximum") && v.get<double>() > s["maximum"].get<double>())
        errors.push_back(path + ": " + v.dump() + " > maximum " + s["maximum"].dump());
    }
    if (v.is_object()) {
      if (s.contains("required"))
        for (const auto& r : s["required"])
          if (!v.contains(r.get<std::string>()))
            errors.push_back(path + ": missing required '" + r.get<std::string>() + "'");
      for (auto it = v.begin(); it != v.end(); ++it) {
        const std::string child = path + "." + it.key();
        if (s.contains("properties") && s["properties"].contains(it.key())) {
          check(s["properties"][it.key()], it.value(), child, errors);
        } else if (s.contains("additionalProperties")) {
          const auto& ap = s["additionalProperties"];
          if (ap.is_boolean()) {
            if (!ap.get<bool>()) errors.push_back(child + ": property not allowed");
          } else {
            check(ap, it.value(), child, errors);
          }
        }
      }
    }
    if (v.is_array()) {
      if (s.contains("minItems") && v.size() < s["minItems"].get<std::size_t>())
        errors.push_back(path + ": fewer than " + s["minItems"].dump() + " items");
      if (s.contains("maxItems") && v.size() > s["maxItems"].get<std::size_t>())
        errors.push_back(path + ": more than " + s["maxItems"].dump() + " items");
      if (s.contains("items"))
        for (std::size_t i = 0; i < v.size(); ++i)
          check(s["items"], v[i], path + "[" + std::to_string(i) + "]", errors);
    }
  }

  nlohmann::json root_;
};

}  // namespace clearstep::test
