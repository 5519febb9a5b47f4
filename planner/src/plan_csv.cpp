// CSV import of plans made elsewhere: rows of base poses and joint positions, velocities by
// monotone piecewise-cubic (Fritsch–Carlson) slopes, support from the sole heights. The format
// is documented in planner/README.md.
#include <clearstep/geometry/kinematics.h>
#include <clearstep/planner/plan_io.h>

#include "format_number.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace clearstep {
namespace {

using detail::num;

constexpr const char* kDecimalComma =
    "decimal comma: the file must use '.' as the decimal separator";
/** |1 - |q|| above this is refused: the file does not hold unit quaternions. */
constexpr double kQuaternionTolerance = 1e-6;

/** Fixed (non-joint) columns, in their documented order. */
constexpr std::array<const char*, 8> kBaseColumns = {"t",       "base_x",  "base_y",  "base_z",
                                                     "base_qw", "base_qx", "base_qy", "base_qz"};

std::string_view trim(std::string_view s) {
  const auto not_space = [](char c) { return c != ' ' && c != '\t' && c != '\r' && c != '\n'; };
  while (!s.empty() && !not_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && !not_space(s.back())) s.remove_suffix(1);
  return s;
}

/** Error messages: "importPlanCsv(): FILE: row R, column 'C': ...". */
class Errors {
 public:
  explicit Errors(const std::string& path) : prefix_("importPlanCsv(): " + path + ": ") {}
  [[noreturn]] void fail(const std::string& what) const {
    throw std::invalid_argument(prefix_ + what);
  }
  [[noreturn]] void row(std::size_t row, const std::string& what) const {
    fail("row " + std::to_string(row) + ": " + what);
  }
  [[noreturn]] void cell(std::size_t row, const std::string& column,
                         const std::string& what) const {
    fail("row " + std::to_string(row) + ", column '" + column + "': " + what);
  }
  const std::string& prefix() const { return prefix_; }

 private:
  std::string prefix_;
};

/** Splits one line at ',' (RFC 4180 quotes allowed: "a,b" is one field, "" is a quote);
 *  unquoted fields are trimmed of blanks. */
std::vector<std::string> splitFields(std::string_view line, std::size_t row, const Errors& errors) {
  std::vector<std::string> fields;
  std::size_t i = 0;
  while (true) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    std::string field;
    if (i < line.size() && line[i] == '"') {
      ++i;
      bool closed = false;
      while (i < line.size()) {
        if (line[i] == '"') {
          if (i + 1 < line.size() && line[i + 1] == '"') {
            field += '"';
            i += 2;
            continue;
          }
          closed = true;
          ++i;
          break;
        }
        field += line[i++];
      }
      if (!closed) errors.row(row, "a quoted field is not closed");
      while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
      if (i < line.size() && line[i] != ',')
        errors.row(row, "unexpected text after the quoted field \"" + field + "\"");
    } else {
      const std::size_t end = std::min(line.find(',', i), line.size());
      field = std::string(trim(line.substr(i, end - i)));
      i = end;
    }
    fields.push_back(std::move(field));
    if (i >= line.size()) break;
    ++i;  // the ','
  }
  return fields;
}

/** Optional sign then digits only ("12", "-0"): what a decimal comma splits numbers into. */
bool integerLike(std::string_view s) {
  if (!s.empty() && (s.front() == '-' || s.front() == '+')) s.remove_prefix(1);
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

/** Reads a whole field as a double; "" on success, else why not. */
std::string parseNumber(std::string_view s, double& out) {
  if (s.empty()) return "the value is empty";
  std::string_view body = s;
  if (body.size() > 1 && body.front() == '+' && body[1] != '-' && body[1] != '+')
    body.remove_prefix(1);
  const auto result = std::from_chars(body.data(), body.data() + body.size(), out);
  if (result.ec == std::errc() && result.ptr == body.data() + body.size()) {
    if (!std::isfinite(out)) return "value '" + std::string(s) + "' is not finite";
    return "";
  }
  if (result.ec == std::errc::result_out_of_range && result.ptr == body.data() + body.size())
    return "value '" + std::string(s) + "' is outside the range of a double";
  const std::size_t comma = s.find(',');
  if (comma != std::string_view::npos && s.find(',', comma + 1) == std::string_view::npos) {
    std::string dotted(s);
    dotted[comma] = '.';
    double ignored = 0;
    if (parseNumber(dotted, ignored).empty())
      return "value '" + std::string(s) + "': " + kDecimalComma;
  }
  return "value '" + std::string(s) + "' is not a number";
}

/** Fritsch–Carlson end slope (three-point, shape-preserving). */
double endSlope(double h0, double h1, double d0, double d1) {
  const auto sign = [](double v) { return (v > 0) - (v < 0); };
  double m = ((2 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
  if (sign(m) != sign(d0)) {
    m = 0;
  } else if (sign(d0) != sign(d1) && std::abs(m) > 3 * std::abs(d0)) {
    m = 3 * d0;
  }
  return m;
}

/** Monotone piecewise-cubic Hermite slopes (Fritsch–Carlson, with the weighted harmonic mean
 *  of Fritsch and Butland at interior points, as in PCHIP): zero at local extrema and on flat
 *  pieces, so that the Hermite cubic of every interval is monotone between its two samples. */
std::vector<double> monotoneSlopes(const std::vector<double>& t, const std::vector<double>& y) {
  const std::size_t n = t.size();
  std::vector<double> h(n - 1), d(n - 1), m(n, 0.0);
  for (std::size_t k = 0; k + 1 < n; ++k) {
    h[k] = t[k + 1] - t[k];
    d[k] = (y[k + 1] - y[k]) / h[k];
  }
  if (n == 2) {
    m[0] = m[1] = d[0];
    return m;
  }
  for (std::size_t k = 1; k + 1 < n; ++k) {
    if (d[k - 1] == 0 || d[k] == 0 || (d[k - 1] > 0) != (d[k] > 0)) continue;
    const double w1 = 2 * h[k] + h[k - 1], w2 = h[k] + 2 * h[k - 1];
    m[k] = (w1 + w2) / (w1 / d[k - 1] + w2 / d[k]);
  }
  m[0] = endSlope(h[0], h[1], d[0], d[1]);
  m[n - 1] = endSlope(h[n - 2], h[n - 3], d[n - 2], d[n - 3]);
  return m;
}

int feet(Support s) { return s == Support::Double ? 2 : 1; }

const char* phaseName(Support s) {
  switch (s) {
    case Support::Double:
      return "csv-double";
    case Support::Right:
      return "csv-right";
    case Support::Left:
      return "csv-left";
  }
  return "csv-double";
}

/** Support intervals from one classification per row (see planner/README.md): a lift-off
 *  boundary at the last row where the lifting foot was in contact, a touch-down boundary at the
 *  first row where the landing foot is, the midpoint for a direct right/left swap; intervals
 *  that become empty are dropped and equal neighbours merged. */
std::vector<SupportInterval> supportIntervals(const std::vector<double>& t,
                                              const std::vector<Support>& rows) {
  std::vector<SupportInterval> out;
  double begin = t.front();
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const bool last = k + 1 == rows.size();
    if (!last && rows[k + 1] == rows[k]) continue;
    double end = t.back();
    if (!last) {
      const int before = feet(rows[k]), after = feet(rows[k + 1]);
      end = after < before ? t[k] : after > before ? t[k + 1] : 0.5 * (t[k] + t[k + 1]);
    }
    if (end > begin) {
      if (!out.empty() && out.back().support == rows[k]) {
        out.back().t_end = end;
      } else {
        out.push_back(SupportInterval{begin, end, rows[k], phaseName(rows[k])});
      }
      begin = end;
    }
  }
  return out;
}

std::string readWhole(const std::string& path, const PlanReadLimits& limits, const Errors& errors) {
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) throw std::runtime_error(errors.prefix() + "cannot read the file: " + ec.message());
  if (size > limits.max_file_bytes)
    errors.fail(std::to_string(size) + " bytes exceed the limit of " +
                std::to_string(limits.max_file_bytes) + " bytes");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(errors.prefix() + "cannot open the file");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw std::runtime_error(errors.prefix() + "read error");
  return buffer.str();
}

}  // namespace

Plan importPlanCsv(const std::string& path, const RobotModel& model, const RobotProfile& profile,
                   const CsvImportOptions& options) {
  const Errors errors(path);
  if (!(options.max_jump > 0))  // +inf disables the check
    errors.fail("options.max_jump = " + num(options.max_jump) + " must be > 0");
  if (!std::isfinite(options.contact_tolerance) || options.contact_tolerance < 0)
    errors.fail("options.contact_tolerance = " + num(options.contact_tolerance) +
                " m must be finite and >= 0");
  const std::string text = readWhole(path, options.limits, errors);

  // Lines; row number = line number (header = row 1); blank lines are skipped.
  std::vector<std::pair<std::size_t, std::string_view>> lines;
  {
    std::string_view rest(text);
    std::size_t number = 0;
    while (!rest.empty()) {
      const std::size_t nl = rest.find('\n');
      std::string_view line = rest.substr(0, nl);
      rest = nl == std::string_view::npos ? std::string_view() : rest.substr(nl + 1);
      ++number;
      if (number == 1 && line.substr(0, 3) == "\xEF\xBB\xBF") line.remove_prefix(3);
      if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
      if (number == 1 || !trim(line).empty()) lines.emplace_back(number, line);
      if (lines.size() > options.limits.max_waypoints + 1)
        errors.fail("more than " + std::to_string(options.limits.max_waypoints) +
                    " data rows (the limit)");
    }
  }
  if (lines.empty() || trim(lines.front().second).empty())
    errors.row(1, "the header row is empty (expected column names t, base_x, ...)");

  // Header.
  const std::vector<std::string> header = splitFields(lines.front().second, 1, errors);
  if (header.size() == 1 && header[0].find(';') != std::string::npos) {
    std::string what = "the header '" + header[0] +
                       "' has no ',' but ';' separators: fields must be separated by ','";
    if (lines.size() > 1) {
      std::string_view row2 = lines[1].second;
      for (std::size_t start = 0; start <= row2.size();) {
        const std::size_t end = std::min(row2.find(';', start), row2.size());
        const std::string_view f = trim(row2.substr(start, end - start));
        const std::size_t comma = f.find(',');
        if (comma != std::string_view::npos && integerLike(f.substr(0, comma)) &&
            integerLike(f.substr(comma + 1)))
          errors.row(lines[1].first, std::string(kDecimalComma) +
                                         " (and ',' as the field "
                                         "separator, not ';'); found '" +
                                         std::string(f) + "'");
        start = end + 1;
      }
    }
    errors.row(1, what);
  }
  if (header.size() > options.limits.max_joints + kBaseColumns.size() + 1)
    errors.row(1, std::to_string(header.size()) + " columns exceed the limit of " +
                      std::to_string(options.limits.max_joints) + " joints");
  const int nq = model.nq();
  // Column roles: 0..7 the base columns, 8 support, 9 + i joint with q index i.
  constexpr int kSupport = 8, kJoint0 = 9;
  std::vector<int> role(header.size(), -1);
  std::vector<int> column_of(static_cast<std::size_t>(kJoint0 + nq), -1);
  for (std::size_t c = 0; c < header.size(); ++c) {
    const std::string& name = header[c];
    const std::string at = "column " + std::to_string(c + 1) + " '" + name + "'";
    if (name.empty()) errors.row(1, "column " + std::to_string(c + 1) + " has an empty name");
    int r = -1;
    for (std::size_t b = 0; b < kBaseColumns.size(); ++b)
      if (name == kBaseColumns[b]) r = static_cast<int>(b);
    if (name == "support") r = kSupport;
    if (r < 0) {
      const std::optional<int> joint = model.findJoint(name);
      if (joint && model.joints()[static_cast<std::size_t>(*joint)].q_index >= 0) {
        r = kJoint0 + model.joints()[static_cast<std::size_t>(*joint)].q_index;
      } else if (joint) {
        errors.row(1, at + " is a fixed joint of model '" + model.name() +
                          "': only moving joints have columns");
      } else {
        errors.row(1, at +
                          " is unknown: expected t, base_x, base_y, base_z, base_qw, base_qx, "
                          "base_qy, base_qz, support or a moving joint of model '" +
                          model.name() + "'");
      }
    }
    int& slot = column_of[static_cast<std::size_t>(r)];
    if (slot >= 0)
      errors.row(1, "column '" + name + "' appears twice (columns " + std::to_string(slot + 1) +
                        " and " + std::to_string(c + 1) + ")");
    slot = static_cast<int>(c);
    role[c] = r;
  }
  {
    std::vector<std::string> missing;
    for (std::size_t r = 0; r < column_of.size(); ++r) {
      if (static_cast<int>(r) == kSupport || column_of[r] >= 0) continue;
      missing.push_back(r < kBaseColumns.size()
                            ? std::string(kBaseColumns[r])
                            : model
                                  .joints()[static_cast<std::size_t>(
                                      model.jointOfQ(static_cast<int>(r) - kJoint0))]
                                  .name);
    }
    if (!missing.empty()) {
      std::string list;
      for (std::size_t i = 0; i < missing.size() && i < 8; ++i)
        list += (i ? ", '" : "'") + missing[i] + "'";
      if (missing.size() > 8) list += ", ...";
      errors.row(1, std::to_string(missing.size()) + " missing column" +
                        (missing.size() > 1 ? "s " : " ") + list);
    }
  }
  const bool has_support = column_of[kSupport] >= 0;
  auto columnName = [&](int r) {
    return header[static_cast<std::size_t>(column_of[static_cast<std::size_t>(r)])];
  };

  // Rows.
  const std::size_t rows = lines.size() - 1;
  if (rows < 2) errors.fail("a plan needs at least 2 data rows, got " + std::to_string(rows));
  std::vector<double> t(rows);
  std::array<std::vector<double>, 3> base;
  for (auto& b : base) b.resize(rows);
  std::vector<Eigen::Quaterniond> R(rows);
  std::vector<std::vector<double>> q(static_cast<std::size_t>(nq), std::vector<double>(rows));
  std::vector<Support> support(rows, Support::Double);
  for (std::size_t k = 0; k < rows; ++k) {
    const std::size_t row = lines[k + 1].first;
    const std::vector<std::string> fields = splitFields(lines[k + 1].second, row, errors);
    if (fields.size() != header.size()) {
      if (fields.size() > header.size()) {
        const bool no_dot = lines[k + 1].second.find('.') == std::string_view::npos;
        const std::size_t integers = static_cast<std::size_t>(std::count_if(
            fields.begin(), fields.end(), [](const std::string& f) { return integerLike(f); }));
        if (no_dot && integers + (has_support ? 1 : 0) >= fields.size())
          errors.row(row, std::string(kDecimalComma) + " (the row has " +
                              std::to_string(fields.size()) + " fields, the header has " +
                              std::to_string(header.size()) + ")");
      }
      errors.row(row, "the row has " + std::to_string(fields.size()) +
                          " fields; the header (row 1) has " + std::to_string(header.size()));
    }
    std::array<double, 8> b{};
    for (std::size_t c = 0; c < fields.size(); ++c) {
      const int r = role[c];
      if (r == kSupport) {
        try {
          support[k] = supportFromString(fields[c]);
        } catch (const std::invalid_argument&) {
          errors.cell(row, header[c],
                      "value '" + fields[c] + "' is not one of \"double\", \"right\", \"left\"");
        }
        continue;
      }
      double v = 0;
      const std::string problem = parseNumber(fields[c], v);
      if (!problem.empty()) errors.cell(row, header[c], problem);
      if (r < kSupport) {
        b[static_cast<std::size_t>(r)] = v;
      } else {
        q[static_cast<std::size_t>(r - kJoint0)][k] = v;
      }
    }
    t[k] = b[0];
    for (std::size_t c = 0; c < 3; ++c) base[c][k] = b[c + 1];
    const std::size_t prev_row = k > 0 ? lines[k].first : 0;
    if (k > 0 && !(t[k] > t[k - 1]))
      errors.cell(row, "t",
                  "value " + num(t[k]) + " s is not after " + num(t[k - 1]) + " s (row " +
                      std::to_string(prev_row) + "): time must increase strictly");
    Eigen::Quaterniond quat(b[4], b[5], b[6], b[7]);
    const double norm = quat.norm();
    if (!(std::abs(norm - 1.0) <= kQuaternionTolerance))
      errors.row(row, "columns 'base_qw', 'base_qx', 'base_qy', 'base_qz': quaternion (" +
                          num(b[4]) + ", " + num(b[5]) + ", " + num(b[6]) + ", " + num(b[7]) +
                          ") has norm " + num(norm) +
                          ", not 1 (|1 - |q|| must be <= " + num(kQuaternionTolerance) + ")");
    quat.coeffs() /= norm;
    if (k > 0 && quat.dot(R[k - 1]) < 0) quat.coeffs() = -quat.coeffs();  // sign continuity
    R[k] = quat;
    if (k == 0) continue;
    auto jump = [&](int r, double now, double before, const char* unit) {
      if (!(std::abs(now - before) <= options.max_jump))
        errors.cell(row, columnName(r),
                    "value " + num(now) + " " + unit + " jumps by " + num(now - before) + " from " +
                        num(before) + " (row " + std::to_string(prev_row) +
                        "), more than max_jump = " + num(options.max_jump));
    };
    for (int c = 0; c < 3; ++c)
      jump(1 + c, base[static_cast<std::size_t>(c)][k], base[static_cast<std::size_t>(c)][k - 1],
           "m");
    const double angle = R[k].angularDistance(R[k - 1]);
    if (!(angle <= options.max_jump))
      errors.row(row, "columns 'base_qw', 'base_qx', 'base_qy', 'base_qz': the base turns by " +
                          num(angle) + " rad from row " + std::to_string(prev_row) +
                          ", more than max_jump = " + num(options.max_jump));
    for (int i = 0; i < nq; ++i)
      jump(kJoint0 + i, q[static_cast<std::size_t>(i)][k], q[static_cast<std::size_t>(i)][k - 1],
           "rad");
  }

  // Support inferred from the sole corners.
  if (!has_support) {
    auto footLink = [&](const LegProfile& leg) {
      const std::optional<int> link = model.findLink(leg.foot_link);
      if (!link)
        errors.fail("the profile's " + leg.name + " foot link '" + leg.foot_link +
                    "' is not a link of model '" + model.name() + "'");
      return static_cast<std::size_t>(*link);
    };
    const std::size_t right_foot = footLink(profile.right_leg),
                      left_foot = footLink(profile.left_leg);
    if (!(profile.sole_width > 0) || !(profile.toe_length + profile.heel_length > 0))
      errors.fail("the profile's sole (toe_length " + num(profile.toe_length) + " m, heel_length " +
                  num(profile.heel_length) + " m, sole_width " + num(profile.sole_width) +
                  " m) has no area: support cannot be inferred");
    std::array<Eigen::Vector3d, 4> corners_S;
    for (int i = 0; i < 4; ++i)
      corners_S[static_cast<std::size_t>(i)] =
          Eigen::Vector3d(i < 2 ? -profile.heel_length : profile.toe_length,
                          (i % 2 ? 0.5 : -0.5) * profile.sole_width, 0.0);
    std::vector<Eigen::Isometry3d> X_WL;
    Eigen::VectorXd qk(nq);
    for (std::size_t k = 0; k < rows; ++k) {
      for (int i = 0; i < nq; ++i) qk[i] = q[static_cast<std::size_t>(i)][k];
      Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
      X_WB.linear() = R[k].toRotationMatrix();
      X_WB.translation() = Eigen::Vector3d(base[0][k], base[1][k], base[2][k]);
      forwardKinematics(model, X_WB, qk, X_WL);
      auto soleHeights = [&](std::size_t link, const LegProfile& leg) {
        const Eigen::Isometry3d X_WS = X_WL[link] * leg.X_FS;
        double lo = INFINITY, hi = -INFINITY, worst = 0;
        for (const Eigen::Vector3d& c : corners_S) {
          const double z = (X_WS * c).z();
          lo = std::min(lo, z);
          hi = std::max(hi, z);
          worst = std::max(worst, std::abs(z));
        }
        return std::array<double, 3>{lo, hi, worst};
      };
      const auto right = soleHeights(right_foot, profile.right_leg);
      const auto left = soleHeights(left_foot, profile.left_leg);
      const bool r_on = right[2] <= options.contact_tolerance;
      const bool l_on = left[2] <= options.contact_tolerance;
      if (!r_on && !l_on)
        errors.row(lines[k + 1].first,
                   "(t = " + num(t[k]) +
                       " s) neither foot is on the floor: right sole corners at z in [" +
                       num(right[0]) + ", " + num(right[1]) + "] m, left at z in [" + num(left[0]) +
                       ", " + num(left[1]) + "] m; contact needs every corner within " +
                       num(options.contact_tolerance) + " m of z = 0");
      support[k] = r_on && l_on ? Support::Double : r_on ? Support::Right : Support::Left;
    }
  }

  // Waypoints with monotone slopes.
  std::vector<std::vector<double>> qdot(static_cast<std::size_t>(nq));
  for (int i = 0; i < nq; ++i)
    qdot[static_cast<std::size_t>(i)] = monotoneSlopes(t, q[static_cast<std::size_t>(i)]);
  std::array<std::vector<double>, 3> vbase;
  for (std::size_t c = 0; c < 3; ++c) vbase[c] = monotoneSlopes(t, base[c]);
  std::vector<PlanWaypoint> waypoints(rows);
  for (std::size_t k = 0; k < rows; ++k) {
    PlanWaypoint& w = waypoints[k];
    w.t = t[k];
    w.p_WB = Eigen::Vector3d(base[0][k], base[1][k], base[2][k]);
    w.v_WB = Eigen::Vector3d(vbase[0][k], vbase[1][k], vbase[2][k]);
    w.R_WB = R[k];
    w.q.resize(nq);
    w.qdot.resize(nq);
    for (int i = 0; i < nq; ++i) {
      w.q[i] = q[static_cast<std::size_t>(i)][k];
      w.qdot[i] = qdot[static_cast<std::size_t>(i)][k];
    }
  }
  std::vector<std::string> names;
  for (int i = 0; i < nq; ++i)
    names.push_back(model.joints()[static_cast<std::size_t>(model.jointOfQ(i))].name);
  try {
    Plan plan(model.name(), std::move(names), std::move(waypoints), supportIntervals(t, support));
    plan.generator = "csv import: " + path;
    return plan;
  } catch (const std::invalid_argument& e) {
    errors.fail(e.what());
  }
}

}  // namespace clearstep
