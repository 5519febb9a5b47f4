// Scenarios, sweeps, shards, merge and the safety map (sweep.h).
#include "text_format.h"

#include <clearstep/reports/sweep.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace clearstep {

namespace {

using reports_detail::csvField;
using reports_detail::escapeXml;
using reports_detail::formatFixed;
using reports_detail::formatNumber;

constexpr const char* kSchemaLine = "# clearstep-sweep/1";
const std::vector<std::string> kColumns = {
    "name",          "depth_m",        "height_m",     "width_m",         "outcome",
    "step_length_m", "waist_height_m", "obstacle_x_m", "min_clearance_m", "certified_fraction",
    "attempts",      "seconds",        "reason"};

std::string optionalNumber(double v) { return std::isnan(v) ? std::string() : formatNumber(v); }

/** Locale-independent full-string number parse (empty -> NaN when allowed). */
double parseNumber(const std::string& text, bool allow_empty, const std::string& where) {
  if (text.empty()) {
    if (allow_empty) return std::numeric_limits<double>::quiet_NaN();
    throw std::invalid_argument(where + ": empty number");
  }
  if (text == "inf") return std::numeric_limits<double>::infinity();
  if (text == "-inf") return -std::numeric_limits<double>::infinity();
  double v = 0;
  const char* end = text.data() + text.size();
  const auto r = std::from_chars(text.data(), end, v);
  if (r.ec != std::errc() || r.ptr != end)
    throw std::invalid_argument(where + ": '" + text + "' is not a number");
  return v;
}

/** Splits one RFC 4180 record starting at `pos` (advanced past its line end). */
std::vector<std::string> csvRecord(const std::string& text, std::size_t& pos,
                                   const std::string& where) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  while (pos < text.size()) {
    const char c = text[pos++];
    if (quoted) {
      if (c == '"') {
        if (pos < text.size() && text[pos] == '"') {
          fields.back() += '"';
          ++pos;
        } else {
          quoted = false;
        }
      } else {
        fields.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else if (c == '\n') {
      break;
    } else if (c != '\r') {
      fields.back() += c;
    }
  }
  if (quoted) throw std::invalid_argument(where + ": unterminated quoted field");
  return fields;
}

std::string mmText(double metres) { return formatFixed(metres * 1000, 1) + " mm"; }

}  // namespace

const char* toString(Outcome outcome) {
  switch (outcome) {
    case Outcome::CertifiedSafe:
      return "certified-safe";
    case Outcome::Infeasible:
      return "infeasible";
    case Outcome::Unknown:
      return "unknown";
    case Outcome::Unsafe:
      return "unsafe";
  }
  return "?";
}

Outcome outcomeFromString(const std::string& text) {
  for (Outcome o : {Outcome::CertifiedSafe, Outcome::Infeasible, Outcome::Unknown, Outcome::Unsafe})
    if (text == toString(o)) return o;
  throw std::invalid_argument("outcome '" + text +
                              "' is not certified-safe, infeasible, unknown or unsafe");
}

ScenarioResult runScenario(const Scenario& scenario, const RobotModel& model,
                           const RobotProfile& profile, const FeasibilityLookup& lookup,
                           const ScenarioOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  RepairOptions ro = options.repair;
  if (!options.repair_enabled) ro.max_attempts = 1;
  ro.on_attempt = nullptr;
  const RepairResult r = repair(scenario.obstacle, model, profile, lookup, ro);
  ScenarioResult s;
  s.name = scenario.name;
  s.obstacle = scenario.obstacle;
  s.attempts = static_cast<int>(r.attempts.size());
  if (!r.plan || !r.report) {
    s.outcome = Outcome::Infeasible;
    s.reason = r.attempts.empty() ? r.reason : r.attempts.back().planner_reason;
  } else {
    const RepairAttempt& last = r.attempts.back();
    s.outcome = r.report->verdict == Verdict::CertifiedSafe ? Outcome::CertifiedSafe
                : r.report->verdict == Verdict::Unsafe      ? Outcome::Unsafe
                                                            : Outcome::Unknown;
    s.step_length = last.step_length;
    s.waist_height = last.waist_height;
    s.obstacle_x = r.plan->obstacle_x.value_or(std::numeric_limits<double>::quiet_NaN());
    s.min_clearance = last.min_clearance;
    s.certified_fraction = r.report->certified_fraction;
    s.reason = r.report->summary;
    // A repair that ended because the planner found no plan after an uncertified one.
    if (!last.planned) s.reason = last.planner_reason + " (after: " + s.reason + ")";
  }
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return s;
}

std::vector<ScenarioResult> runScenarios(const std::vector<Scenario>& scenarios,
                                         const RobotModel& model, const RobotProfile& profile,
                                         const FeasibilityLookup& lookup,
                                         const ScenarioOptions& options) {
  if (options.jobs < 1)
    throw std::invalid_argument("runScenarios(): jobs = " + std::to_string(options.jobs) +
                                " must be >= 1");
  std::vector<ScenarioResult> results(scenarios.size());
  std::atomic<std::size_t> next{0};
  std::size_t done = 0;
  std::mutex mutex;
  std::exception_ptr error;
  auto worker = [&] {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= scenarios.size()) return;
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (error) return;
      }
      try {
        results[i] = runScenario(scenarios[i], model, profile, lookup, options);
        std::lock_guard<std::mutex> lock(mutex);
        ++done;
        if (options.progress) options.progress(done, scenarios.size(), results[i]);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
        return;
      }
    }
  };
  const std::size_t n =
      std::min<std::size_t>(static_cast<std::size_t>(options.jobs), scenarios.size());
  std::vector<std::thread> threads;
  for (std::size_t k = 1; k < n; ++k) threads.emplace_back(worker);
  worker();
  for (std::thread& t : threads) t.join();
  if (error) std::rethrow_exception(error);
  return results;
}

std::vector<double> parseRange(const std::string& text, const std::string& option) {
  auto bad = [&](const std::string& why) {
    throw std::invalid_argument(
        option + " '" + text + "': " + why +
        " (expected FIRST:LAST:STEP in m, e.g. 0.01:0.30:0.01, or one value)");
  };
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (;;) {
    const std::size_t colon = text.find(':', start);
    parts.push_back(text.substr(start, colon - start));
    if (colon == std::string::npos) break;
    start = colon + 1;
  }
  std::vector<double> v;
  try {
    for (const std::string& p : parts) v.push_back(parseNumber(p, false, option));
  } catch (const std::invalid_argument& e) {
    bad(e.what());
  }
  for (double x : v)
    if (!std::isfinite(x)) bad("values must be finite");
  if (parts.size() == 1) return v;
  if (parts.size() != 3) bad("wrong number of ':' separated parts");
  const double first = v[0], last = v[1], step = v[2];
  if (!(step > 0)) bad("STEP must be > 0");
  if (last < first) bad("LAST < FIRST");
  const double count = std::floor((last - first) / step + 1e-9) + 1;
  if (count > 100000) bad("more than 100000 values");
  std::vector<double> out;
  for (int i = 0; i < static_cast<int>(count); ++i) {
    // Round to 1e-12 m so that 0.01 * 3 prints as 0.03, not 0.030000000000000002.
    const double x = first + i * step;
    out.push_back(std::round(x * 1e12) / 1e12);
  }
  return out;
}

std::vector<Scenario> obstacleGrid(const std::vector<double>& depths,
                                   const std::vector<double>& heights, double width) {
  std::vector<Scenario> grid;
  for (double w : depths)
    for (double h : heights) {
      char name[64];
      std::snprintf(name, sizeof name, "w%03ld_h%03ld", std::lround(w * 1000),
                    std::lround(h * 1000));
      grid.push_back({name, Obstacle{w, h, width}});
    }
  return grid;
}

std::pair<int, int> parseShard(const std::string& text) {
  const std::size_t slash = text.find('/');
  int i = 0, n = 0;
  bool ok = slash != std::string::npos;
  if (ok) {
    const char* b = text.data();
    const char* e = b + text.size();
    const auto r1 = std::from_chars(b, b + slash, i);
    const auto r2 = std::from_chars(b + slash + 1, e, n);
    ok = r1.ec == std::errc() && r1.ptr == b + slash && r2.ec == std::errc() && r2.ptr == e &&
         n >= 1 && i >= 1 && i <= n;
  }
  if (!ok)
    throw std::invalid_argument("--shard '" + text + "': expected i/N with 1 <= i <= N (e.g. 2/8)");
  return {i, n};
}

std::vector<Scenario> shardOf(const std::vector<Scenario>& scenarios, int index, int count) {
  if (count < 1 || index < 1 || index > count)
    throw std::invalid_argument("shardOf(): shard " + std::to_string(index) + "/" +
                                std::to_string(count) + " is not 1 <= i <= N");
  std::vector<Scenario> out;
  for (std::size_t k = static_cast<std::size_t>(index - 1); k < scenarios.size();
       k += static_cast<std::size_t>(count))
    out.push_back(scenarios[k]);
  return out;
}

std::string sweepCsv(const std::vector<ScenarioResult>& results) {
  std::ostringstream out;
  out << kSchemaLine << "\n";
  for (std::size_t i = 0; i < kColumns.size(); ++i) out << (i ? "," : "") << kColumns[i];
  out << "\n";
  for (const ScenarioResult& r : results) {
    out << csvField(r.name) << "," << formatNumber(r.obstacle.depth) << ","
        << formatNumber(r.obstacle.height) << "," << formatNumber(r.obstacle.width) << ","
        << toString(r.outcome) << "," << optionalNumber(r.step_length) << ","
        << optionalNumber(r.waist_height) << "," << optionalNumber(r.obstacle_x) << ","
        << optionalNumber(r.min_clearance) << "," << optionalNumber(r.certified_fraction) << ","
        << r.attempts << "," << formatNumber(r.seconds) << "," << csvField(r.reason) << "\n";
  }
  return out.str();
}

std::vector<ScenarioResult> parseSweepCsv(const std::string& text, const std::string& label) {
  std::size_t pos = 0;
  const std::size_t eol = text.find('\n');
  std::string first = text.substr(0, eol);
  if (!first.empty() && first.back() == '\r') first.pop_back();
  if (first != kSchemaLine)
    throw std::invalid_argument("parseSweepCsv(): " + label + ": line 1: expected '" + kSchemaLine +
                                "', found '" + first.substr(0, 80) + "'");
  pos = eol == std::string::npos ? text.size() : eol + 1;
  if (csvRecord(text, pos, label) != kColumns)
    throw std::invalid_argument("parseSweepCsv(): " + label +
                                ": line 2: the header is not the clearstep-sweep/1 columns");
  std::vector<ScenarioResult> out;
  for (int line = 3; pos < text.size(); ++line) {
    const std::string where = "parseSweepCsv(): " + label + ": line " + std::to_string(line);
    const std::vector<std::string> f = csvRecord(text, pos, where);
    if (f.size() == 1 && f[0].empty()) continue;  // blank line
    if (f.size() != kColumns.size())
      throw std::invalid_argument(where + ": " + std::to_string(f.size()) + " fields, expected " +
                                  std::to_string(kColumns.size()));
    auto num = [&](std::size_t c, bool allow_empty) {
      return parseNumber(f[c], allow_empty, where + ", column " + kColumns[c]);
    };
    ScenarioResult r;
    r.name = f[0];
    r.obstacle = Obstacle{num(1, false), num(2, false), num(3, false)};
    try {
      r.outcome = outcomeFromString(f[4]);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(where + ", column outcome: " + e.what());
    }
    r.step_length = num(5, true);
    r.waist_height = num(6, true);
    r.obstacle_x = num(7, true);
    r.min_clearance = num(8, true);
    r.certified_fraction = num(9, true);
    const double attempts = num(10, false);
    if (attempts < 0 || attempts != std::floor(attempts) || attempts > 1e6)
      throw std::invalid_argument(where + ", column attempts: '" + f[10] + "' is not a count");
    r.attempts = static_cast<int>(attempts);
    r.seconds = num(11, false);
    r.reason = f[12];
    out.push_back(std::move(r));
  }
  return out;
}

std::vector<ScenarioResult> readSweepCsv(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("readSweepCsv(): " + path + ": cannot open the file");
  std::ostringstream s;
  s << in.rdbuf();
  return parseSweepCsv(s.str(), path);
}

std::vector<ScenarioResult> mergeSweeps(const std::vector<std::vector<ScenarioResult>>& parts) {
  std::map<std::string, ScenarioResult> by_name;
  for (const auto& part : parts)
    for (const ScenarioResult& r : part) {
      const auto [it, inserted] = by_name.emplace(r.name, r);
      if (inserted) continue;
      const ScenarioResult& old = it->second;
      const bool same = old.outcome == r.outcome && old.obstacle.depth == r.obstacle.depth &&
                        old.obstacle.height == r.obstacle.height &&
                        old.obstacle.width == r.obstacle.width &&
                        (old.min_clearance == r.min_clearance ||
                         (std::isnan(old.min_clearance) && std::isnan(r.min_clearance)));
      if (!same)
        throw std::invalid_argument("mergeSweeps(): scenario " + r.name +
                                    " appears in two parts with different results (" +
                                    toString(old.outcome) + " vs " + toString(r.outcome) + ")");
    }
  std::vector<ScenarioResult> out;
  for (auto& [name, r] : by_name) out.push_back(r);
  std::sort(out.begin(), out.end(), [](const ScenarioResult& a, const ScenarioResult& b) {
    if (a.obstacle.depth != b.obstacle.depth) return a.obstacle.depth < b.obstacle.depth;
    if (a.obstacle.height != b.obstacle.height) return a.obstacle.height < b.obstacle.height;
    return a.name < b.name;
  });
  return out;
}

std::string safetyMapHtml(const std::vector<ScenarioResult>& results,
                          const std::vector<std::pair<double, double>>& boundary,
                          const std::string& title) {
  std::set<double> depth_set, height_set;
  for (const ScenarioResult& r : results) {
    depth_set.insert(r.obstacle.depth);
    height_set.insert(r.obstacle.height);
  }
  const std::vector<double> depths(depth_set.begin(), depth_set.end());
  const std::vector<double> heights(height_set.begin(), height_set.end());
  auto step = [](const std::vector<double>& v) {
    double s = 0.01;
    for (std::size_t i = 1; i < v.size(); ++i) s = std::min(s, v[i] - v[i - 1]);
    return s;
  };
  const double dw = step(depths), dh = step(heights);
  const double w0 = depths.empty() ? 0 : depths.front() - dw / 2;
  const double w1 = depths.empty() ? 0.3 : depths.back() + dw / 2;
  const double h0 = 0;
  double h1 = heights.empty() ? 0.3 : heights.back() + dh / 2;
  for (const auto& [w, h] : boundary) h1 = std::max(h1, h + dh);
  const double W = 720, H = 480, L = 70, B = 50, T = 20, R = 20;
  auto X = [&](double w) { return L + (w - w0) / (w1 - w0) * (W - L - R); };
  auto Y = [&](double h) { return H - B - (h - h0) / (h1 - h0) * (H - B - T); };
  auto colour = [](Outcome o) {
    switch (o) {
      case Outcome::CertifiedSafe:
        return "#2e7d32";
      case Outcome::Infeasible:
        return "#9e9e9e";
      case Outcome::Unknown:
        return "#f9a825";
      case Outcome::Unsafe:
        return "#c62828";
    }
    return "#000";
  };
  std::map<Outcome, int> counts;
  std::ostringstream svg;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H
      << "\" role=\"img\" aria-label=\"safety map\">\n";
  for (const ScenarioResult& r : results) {
    ++counts[r.outcome];
    const double x = X(r.obstacle.depth - dw / 2), y = Y(r.obstacle.height + dh / 2);
    const double cw = X(r.obstacle.depth + dw / 2) - x, ch = Y(r.obstacle.height - dh / 2) - y;
    svg << "<rect x=\"" << formatFixed(x, 2) << "\" y=\"" << formatFixed(y, 2) << "\" width=\""
        << formatFixed(cw, 2) << "\" height=\"" << formatFixed(ch, 2) << "\" fill=\""
        << colour(r.outcome) << "\" stroke=\"#fff\" stroke-width=\"0.5\"><title>"
        << escapeXml(r.name) << ": " << toString(r.outcome);
    if (!std::isnan(r.min_clearance))
      svg << ", min clearance beyond margin " << mmText(r.min_clearance);
    svg << "</title></rect>\n";
  }
  if (!boundary.empty()) {
    svg << "<polyline fill=\"none\" stroke=\"#1565c0\" stroke-width=\"2.5\" points=\"";
    for (const auto& [w, h] : boundary)
      if (w >= w0 && w <= w1) svg << formatFixed(X(w), 2) << "," << formatFixed(Y(h), 2) << " ";
    svg << "\"><title>feasibility boundary h_max(w)</title></polyline>\n";
  }
  svg << "<line x1=\"" << L << "\" y1=\"" << H - B << "\" x2=\"" << W - R << "\" y2=\"" << H - B
      << "\" stroke=\"#000\"/>\n<line x1=\"" << L << "\" y1=\"" << T << "\" x2=\"" << L
      << "\" y2=\"" << H - B << "\" stroke=\"#000\"/>\n";
  for (double w = std::ceil(w0 * 20) / 20; w <= w1 + 1e-9; w += 0.05)
    svg << "<text x=\"" << formatFixed(X(w), 1) << "\" y=\"" << H - B + 18
        << "\" text-anchor=\"middle\" font-size=\"12\">" << formatFixed(w * 1000, 0) << "</text>\n";
  for (double h = 0; h <= h1 + 1e-9; h += 0.05)
    svg << "<text x=\"" << L - 6 << "\" y=\"" << formatFixed(Y(h) + 4, 1)
        << "\" text-anchor=\"end\" font-size=\"12\">" << formatFixed(h * 1000, 0) << "</text>\n";
  svg << "<text x=\"" << (L + W - R) / 2 << "\" y=\"" << H - 10
      << "\" text-anchor=\"middle\" font-size=\"13\">obstacle depth w, mm</text>\n"
      << "<text transform=\"translate(16," << (T + H - B) / 2
      << ") rotate(-90)\" text-anchor=\"middle\" font-size=\"13\">obstacle height h, mm</text>\n"
      << "</svg>\n";

  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>"
       << escapeXml(title)
       << "</title>\n<style>body{font-family:sans-serif;margin:2em;max-width:1000px}"
          "table{border-collapse:collapse;font-size:13px}td,th{border:1px solid #ccc;"
          "padding:2px 6px}.k{display:inline-block;width:12px;height:12px;margin:0 4px}"
          "</style></head><body>\n<h1>"
       << escapeXml(title) << "</h1>\n<p>" << results.size() << " scenarios:";
  for (Outcome o : {Outcome::CertifiedSafe, Outcome::Unsafe, Outcome::Unknown, Outcome::Infeasible})
    html << " <span class=\"k\" style=\"background:" << colour(o) << "\"></span>" << toString(o)
         << " " << counts[o];
  html << ". The blue line is the feasibility boundary h<sub>max</sub>(w) of the robot's "
          "table (the analogue of Fig. 2(a) of Guan, Neo, Yokoi 2005).</p>\n"
       << svg.str() << "<h2>Scenarios</h2>\n<table><tr><th>name</th><th>depth mm</th>"
       << "<th>height mm</th><th>outcome</th><th>s_l mm</th><th>waist mm</th>"
       << "<th>min clearance beyond margin mm</th><th>attempts</th><th>reason</th></tr>\n";
  for (const ScenarioResult& r : results) {
    auto cell = [](double v) { return std::isnan(v) ? std::string() : formatFixed(v * 1000, 1); };
    html << "<tr><td>" << escapeXml(r.name) << "</td><td>" << cell(r.obstacle.depth) << "</td><td>"
         << cell(r.obstacle.height) << "</td><td style=\"color:" << colour(r.outcome) << "\">"
         << toString(r.outcome) << "</td><td>" << cell(r.step_length) << "</td><td>"
         << cell(r.waist_height) << "</td><td>" << cell(r.min_clearance) << "</td><td>"
         << r.attempts << "</td><td>" << escapeXml(r.reason) << "</td></tr>\n";
  }
  html << "</table>\n</body></html>\n";
  return html.str();
}

}  // namespace clearstep
