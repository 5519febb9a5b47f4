#include <clearstep/reports/json_report.h>

#include <nlohmann/json.hpp>

#include <cmath>

namespace clearstep {

namespace {

using nlohmann::json;

json vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }
json vec(const Eigen::Vector2d& v) { return json::array({v.x(), v.y()}); }

/** JSON has no infinity: unbounded values are written as null. */
json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json violationJson(const Violation& v) {
  return {{"kind", toString(v.kind)},
          {"t_s", v.t},
          {"a", v.a},
          {"b", v.b},
          {"signed_distance_m", number(v.signed_distance)},
          {"amount", number(v.amount)},
          {"p_WA_m", vec(v.p_WA)},
          {"p_WB_m", vec(v.p_WB)},
          {"normal", vec(v.normal)},
          {"triangle_a", v.triangle_a},
          {"triangle_b", v.triangle_b},
          {"decided_exactly", v.decided_exactly},
          {"detail", v.detail}};
}

}  // namespace

std::string reportToJson(const VerificationReport& r) {
  json j;
  j["schema"] = kReportSchema;
  j["verdict"] = toString(r.verdict);
  j["summary"] = r.summary;
  j["duration_s"] = r.duration;
  j["samples"] = r.samples;
  j["certified_fraction"] = r.certified_fraction;
  j["first_violation"] = r.first_violation ? violationJson(*r.first_violation) : json(nullptr);
  j["worst_violation"] = r.worst_violation ? violationJson(*r.worst_violation) : json(nullptr);
  j["violations"] = json::array();
  for (const Violation& v : r.violations) j["violations"].push_back(violationJson(v));
  j["undecided"] = json::array();
  for (const Violation& v : r.undecided) j["undecided"].push_back(violationJson(v));
  j["pairs"] = json::array();
  for (const PairResult& p : r.pairs)
    j["pairs"].push_back({{"kind", toString(p.kind)},
                          {"a", p.a},
                          {"b", p.b},
                          {"margin_m", p.margin},
                          {"min_distance_m", number(p.min_distance)},
                          {"t_min_s", p.t_min},
                          {"certified_lower_bound_m", number(p.certified_lower_bound)},
                          {"certified_fraction", p.certified_fraction},
                          {"checked_duration_s", p.checked_duration},
                          {"queries", p.queries},
                          {"violated", p.violated},
                          {"undecided", p.undecided}});
  j["clearance"] = json::array();
  for (const ClearanceSample& c : r.clearance)
    j["clearance"].push_back({{"t_s", c.t}, {"clearance_m", c.clearance}, {"a", c.a}, {"b", c.b}});
  j["exact"] = {{"queries", r.exact.queries},
                {"confirmed", r.exact.confirmed},
                {"disagreements", r.exact.disagreements},
                {"disagreement_list", r.exact.disagreement_list}};
  j["sagittal"] = json::array();
  for (const SagittalConfusion& s : r.sagittal)
    j["sagittal"].push_back({{"part", s.part},
                             {"both_safe", s.both_safe},
                             {"both_unsafe", s.both_unsafe},
                             {"safe2d_unsafe3d", s.safe2d_unsafe3d},
                             {"unsafe2d_safe3d", s.unsafe2d_safe3d},
                             {"miss_times_s", s.miss_times}});
  j["balance"] = json::array();
  for (const BalanceSample& b : r.balance)
    j["balance"].push_back({{"t_s", b.t},
                            {"com_xy_m", vec(b.com_xy)},
                            {"zmp_xy_m", vec(b.zmp_xy)},
                            {"com_margin_m", b.com_margin},
                            {"zmp_margin_m", b.zmp_margin}});
  j["min_com_margin_m"] = number(r.min_com_margin);
  j["min_zmp_margin_m"] = number(r.min_zmp_margin);
  j["settings"] = r.settings;
  j["versions"] = r.versions;
  j["mesh_hashes"] = r.mesh_hashes;
  j["certified"] = r.certified;
  j["sampled"] = r.sampled;
  return j.dump(1);
}

}  // namespace clearstep
