// report.json: validates against reports/report.schema.json (with the small validator of
// json_schema_validator.h: its keyword subset is listed there), the validator rejects broken
// documents, golden file compared field by field, and values round-trip.
#include <clearstep/reports/json_report.h>

#include "json_schema_validator.h"
#include "report_fixture.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <functional>

namespace clearstep::test {
namespace {

using nlohmann::json;

std::string schemaPath() { return repoPath("reports/report.schema.json"); }

JsonSchemaValidator loadValidator() {
  return JsonSchemaValidator(json::parse(readText(schemaPath())));
}

std::string joined(const std::vector<std::string>& errors) {
  std::string s;
  for (const std::string& e : errors) s += e + "\n";
  return s;
}

TEST(JsonReport, SchemaIsVersionedAndMatchesTheWriter) {
  const json schema = json::parse(readText(schemaPath()));
  EXPECT_EQ(schema.at("$id"), kReportSchema);
  EXPECT_EQ(schema.at("properties").at("schema").at("enum"), json::array({kReportSchema}));
}

TEST(JsonReport, FixtureReportValidates) {
  const ReportFixture f = makeReportFixture();
  const json doc = json::parse(reportToJson(f.report));
  const std::vector<std::string> errors = loadValidator().validate(doc);
  EXPECT_TRUE(errors.empty()) << joined(errors);
}

TEST(JsonReport, DefaultAndSafeReportsValidate) {
  for (const VerificationReport& r :
       {VerificationReport{}, verdictOnly(Verdict::CertifiedSafe, "all pairs certified")}) {
    const std::vector<std::string> errors = loadValidator().validate(json::parse(reportToJson(r)));
    EXPECT_TRUE(errors.empty()) << joined(errors);
  }
}

TEST(JsonReport, NonFiniteNumbersBecomeNullAndStillValidate) {
  ReportFixture f = makeReportFixture();
  f.report.pairs[0].min_distance = HUGE_VAL;
  f.report.min_com_margin = -HUGE_VAL;
  const json doc = json::parse(reportToJson(f.report));
  EXPECT_TRUE(doc["pairs"][0]["min_distance_m"].is_null());
  EXPECT_TRUE(doc["min_com_margin_m"].is_null());
  const std::vector<std::string> errors = loadValidator().validate(doc);
  EXPECT_TRUE(errors.empty()) << joined(errors);
}

TEST(JsonReport, ValidatorRejectsBrokenDocuments) {
  const ReportFixture f = makeReportFixture();
  const json good = json::parse(reportToJson(f.report));
  const JsonSchemaValidator v = loadValidator();
  ASSERT_TRUE(v.validate(good).empty());
  struct Case {
    const char* what;
    std::function<void(json&)> mutate;
  };
  const std::vector<Case> cases = {
      {"bad verdict", [](json& j) { j["verdict"] = "maybe"; }},
      {"missing pairs", [](json& j) { j.erase("pairs"); }},
      {"unknown member", [](json& j) { j["extra"] = 1; }},
      {"string for number", [](json& j) { j["duration_s"] = "2.0"; }},
      {"fraction above 1", [](json& j) { j["certified_fraction"] = 1.5; }},
      {"negative count", [](json& j) { j["samples"] = -1; }},
      {"non-integer count", [](json& j) { j["exact"]["queries"] = 1.5; }},
      {"2-vector as 3",
       [](json& j) {
         j["balance"][0]["com_xy_m"] = json::array({1, 2, 3});
       }},
      {"violation kind", [](json& j) { j["violations"][0]["kind"] = "teleport"; }},
      {"worst violation not an object", [](json& j) { j["worst_violation"] = 3; }},
      {"pair member missing", [](json& j) { j["pairs"][1].erase("margin_m"); }},
      {"settings value not a string", [](json& j) { j["settings"]["x"] = 1; }},
      {"schema version", [](json& j) { j["schema"] = "clearstep-report/2"; }},
  };
  for (const Case& c : cases) {
    json bad = good;
    c.mutate(bad);
    EXPECT_FALSE(v.validate(bad).empty()) << c.what;
  }
}

TEST(JsonReport, ValidatorRefusesKeywordsItDoesNotImplement) {
  const JsonSchemaValidator v(json::parse(R"({"type": "string", "pattern": "^a"})"));
  EXPECT_THROW(v.validate(json("abc")), std::runtime_error);
}

/** Field-by-field comparison: same members and array lengths; numbers within
 *  1e-12 max(1, |b|); strings, booleans and nulls equal. */
void compareJson(const json& got, const json& want, const std::string& path) {
  if (want.is_number() && got.is_number()) {
    const double a = got.get<double>(), b = want.get<double>();
    EXPECT_LE(std::abs(a - b), 1e-12 * std::max(1.0, std::abs(b))) << path;
    return;
  }
  ASSERT_EQ(got.type_name(), std::string(want.type_name())) << path;
  if (want.is_object()) {
    for (auto it = want.begin(); it != want.end(); ++it) {
      ASSERT_TRUE(got.contains(it.key())) << path << "." << it.key() << " missing";
      compareJson(got[it.key()], it.value(), path + "." + it.key());
    }
    for (auto it = got.begin(); it != got.end(); ++it)
      EXPECT_TRUE(want.contains(it.key())) << path << "." << it.key() << " not in the golden";
  } else if (want.is_array()) {
    ASSERT_EQ(got.size(), want.size()) << path;
    for (std::size_t i = 0; i < want.size(); ++i)
      compareJson(got[i], want[i], path + "[" + std::to_string(i) + "]");
  } else {
    EXPECT_EQ(got, want) << path;
  }
}

TEST(JsonReport, MatchesGolden) {
  const ReportFixture f = makeReportFixture();
  const std::string text = reportToJson(f.report);
  const std::string path = goldenPath("report.json");
  if (updateGolden()) {
    writeText(path, text);
    GTEST_SKIP() << "rewrote " << path << ": review it by hand before committing";
  }
  compareJson(json::parse(text), json::parse(readText(path)), "$");
}

TEST(JsonReport, ValuesRoundTrip) {
  const ReportFixture f = makeReportFixture();
  const json j = json::parse(reportToJson(f.report));
  EXPECT_EQ(j["verdict"], "unsafe");
  EXPECT_EQ(j["violations"].size(), f.report.violations.size());
  EXPECT_EQ(j["worst_violation"]["signed_distance_m"].get<double>(),
            f.report.worst_violation->signed_distance);
  EXPECT_EQ(j["worst_violation"]["p_WB_m"][2].get<double>(), f.report.worst_violation->p_WB.z());
  EXPECT_EQ(j["balance"].size(), f.report.balance.size());
  EXPECT_EQ(j["balance"][3]["zmp_xy_m"][1].get<double>(), f.report.balance[3].zmp_xy.y());
  EXPECT_EQ(j["clearance"][4]["clearance_m"].get<double>(), f.report.clearance[4].clearance);
  EXPECT_EQ(j["sagittal"][1]["miss_times_s"].size(), 6u);
  EXPECT_EQ(j["mesh_hashes"].size(), f.report.mesh_hashes.size());
}

}  // namespace
}  // namespace clearstep::test
