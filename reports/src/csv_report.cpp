// The report's tables as RFC 4180 CSV: samples, pairs, violations.
#include <clearstep/reports/csv_report.h>

#include "text_format.h"

#include <algorithm>
#include <cstddef>
#include <string>
#include <vector>

namespace clearstep {

namespace {

using reports_detail::csvField;
using reports_detail::formatNumber;

/** Builds one CSV text: fields separated by commas, records ended by CRLF. */
class CsvWriter {
 public:
  explicit CsvWriter(const std::vector<const char*>& header) {
    for (const char* h : header) text(h);
    endRow();
  }
  CsvWriter& text(const std::string& s) {
    separate();
    out_ += csvField(s);
    return *this;
  }
  CsvWriter& number(double v) {
    separate();
    out_ += formatNumber(v);
    return *this;
  }
  CsvWriter& count(std::size_t n) {
    separate();
    out_ += std::to_string(n);
    return *this;
  }
  CsvWriter& integer(long long n) {
    separate();
    out_ += std::to_string(n);
    return *this;
  }
  CsvWriter& boolean(bool b) { return text(b ? "true" : "false"); }
  CsvWriter& empty() {
    separate();
    return *this;
  }
  void endRow() {
    out_ += "\r\n";
    first_ = true;
  }
  const std::string& str() const { return out_; }

 private:
  void separate() {
    if (!first_) out_ += ',';
    first_ = false;
  }
  std::string out_;
  bool first_ = true;
};

const char* stanceFoot(Support s) {
  switch (s) {
    case Support::Right:
      return "right";
    case Support::Left:
      return "left";
    case Support::Double:
      return "both";
  }
  return "both";
}

/** Index of the clearance sample nearest to t (ties: the earlier); clearance is sorted by t. */
std::size_t nearestClearance(const std::vector<ClearanceSample>& c, double t) {
  const auto it = std::lower_bound(c.begin(), c.end(), t,
                                   [](const ClearanceSample& s, double x) { return s.t < x; });
  const std::size_t hi = static_cast<std::size_t>(it - c.begin());
  if (hi == 0) return 0;
  if (hi == c.size()) return c.size() - 1;
  return (t - c[hi - 1].t <= c[hi].t - t) ? hi - 1 : hi;
}

void clearanceFields(CsvWriter& w, const std::vector<ClearanceSample>& c, double t) {
  if (c.empty()) {
    w.empty().empty().empty().empty();
    return;
  }
  const ClearanceSample& s = c[nearestClearance(c, t)];
  w.number(s.clearance).number(s.t).text(s.a).text(s.b);
}

void supportFields(CsvWriter& w, const Plan& plan, double t) {
  const SupportInterval& s = plan.support().at(plan.supportIndexAt(t));
  w.text(s.phase).text(stanceFoot(s.support));
}

}  // namespace

std::string samplesCsv(const VerificationReport& report, const Plan& plan) {
  CsvWriter w({"t_s", "phase", "stance_foot", "min_clearance_m", "clearance_t_s", "clearance_a",
               "clearance_b", "com_x_m", "com_y_m", "zmp_x_m", "zmp_y_m", "com_margin_m",
               "zmp_margin_m"});
  if (!report.balance.empty()) {
    for (const BalanceSample& b : report.balance) {
      w.number(b.t);
      supportFields(w, plan, b.t);
      clearanceFields(w, report.clearance, b.t);
      w.number(b.com_xy.x()).number(b.com_xy.y()).number(b.zmp_xy.x()).number(b.zmp_xy.y());
      w.number(b.com_margin).number(b.zmp_margin);
      w.endRow();
    }
  } else {
    for (const ClearanceSample& c : report.clearance) {
      w.number(c.t);
      supportFields(w, plan, c.t);
      w.number(c.clearance).number(c.t).text(c.a).text(c.b);
      w.empty().empty().empty().empty().empty().empty();
      w.endRow();
    }
  }
  return w.str();
}

std::string pairsCsv(const VerificationReport& report) {
  CsvWriter w({"kind", "a", "b", "margin_m", "min_distance_m", "clearance_m", "t_min_s",
               "certified_lower_bound_m", "certified_fraction", "checked_duration_s", "queries",
               "violated", "undecided"});
  for (const PairResult& p : report.pairs) {
    w.text(toString(p.kind)).text(p.a).text(p.b).number(p.margin).number(p.min_distance);
    w.number(p.min_distance - p.margin).number(p.t_min).number(p.certified_lower_bound);
    w.number(p.certified_fraction).number(p.checked_duration).count(p.queries);
    w.boolean(p.violated).boolean(p.undecided);
    w.endRow();
  }
  return w.str();
}

std::string violationsCsv(const VerificationReport& report) {
  CsvWriter w(
      {"status",          "kind",     "t_s",      "a",        "b",          "signed_distance_m",
       "amount",          "p_WA_x_m", "p_WA_y_m", "p_WA_z_m", "p_WB_x_m",   "p_WB_y_m",
       "p_WB_z_m",        "normal_x", "normal_y", "normal_z", "triangle_a", "triangle_b",
       "decided_exactly", "detail"});
  const auto row = [&w](const char* status, const Violation& v) {
    w.text(status).text(toString(v.kind)).number(v.t).text(v.a).text(v.b);
    w.number(v.signed_distance).number(v.amount);
    for (int i = 0; i < 3; ++i) w.number(v.p_WA[i]);
    for (int i = 0; i < 3; ++i) w.number(v.p_WB[i]);
    for (int i = 0; i < 3; ++i) w.number(v.normal[i]);
    w.integer(v.triangle_a).integer(v.triangle_b).boolean(v.decided_exactly).text(v.detail);
    w.endRow();
  };
  for (const Violation& v : report.violations) row("violation", v);
  for (const Violation& v : report.undecided) row("undecided", v);
  return w.str();
}

}  // namespace clearstep
