// clearstep_make_hrp2: generates the bundled HRP-2 model (URDF, link meshes as COLLADA and STL,
// the robot profile and the provenance README) from meshes/hrp2/hrp2_parameters.json.
//
//   clearstep_make_hrp2 --params meshes/hrp2/hrp2_parameters.json --out DIR
//
// The output is deterministic: the same parameter file gives byte-identical files on every run
// (no timestamps; vertices rounded to 1e-9 m; numbers printed in a fixed way). Exit codes: 0 done,
// 2 usage or parameter error (the message names the field), 4 internal error (a generated mesh
// or model failed its own checks).
#include <clearstep/geometry/mesh.h>
#include <clearstep/geometry/mesh_io.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;
using clearstep::TriangleMesh;
using Eigen::Vector2d;
using Eigen::Vector3d;
using Polygon = std::vector<Vector2d>;

constexpr double kPi = 3.14159265358979323846;
constexpr const char* kTool = "clearstep_make_hrp2";
constexpr const char* kParamSchema = "clearstep-hrp2-parameters/1";

double deg(double d) { return d * kPi / 180.0; }

/** Bad parameters: exit code 2. */
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
/** A generated part failed its own checks: exit code 4. */
struct InternalError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/** Shortest decimal that reads back to the same double (at most 17 significant digits), in
 *  plain notation unless the magnitude needs an exponent. */
std::string num(double v) {
  if (v == 0) return "0";  // also folds -0
  const bool plain = std::abs(v) >= 1e-4 && std::abs(v) < 1e15;
  char buf[40];
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, v);
    if (std::strtod(buf, nullptr) == v && (!plain || !std::strchr(buf, 'e'))) return buf;
  }
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

/** Fixed significant digits, for computed quantities (robust to last-bit differences). */
std::string sig(double v, int digits) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  const double back = std::strtod(buf, nullptr);
  return back == 0 ? "0" : num(back);
}

std::string vec3(const Vector3d& v) { return num(v.x()) + " " + num(v.y()) + " " + num(v.z()); }

// ------------------------------------------------------------------------------------------
// Parameter file

const std::set<std::string> kStatuses = {"stated", "derived", "assumed"};

/** One row of the provenance table. */
struct ParamRow {
  std::string path, value, unit, status, source, note;
};

/** Access to the parameter file: every number is an entry {value, unit, status, source[, note]}
 *  and is read through a dotted path that error messages name. */
class Params {
 public:
  Params(json root, std::string file) : root_(std::move(root)), file_(std::move(file)) {
    if (!root_.is_object()) fail("", "the file must hold a JSON object");
    if (!root_.contains("schema") || root_["schema"] != kParamSchema)
      fail("schema", std::string("must be \"") + kParamSchema + "\"");
    if (!root_.contains("sources") || !root_["sources"].is_object() || root_["sources"].empty())
      fail("sources", "must be an object naming every source");
    for (const auto& [key, value] : root_["sources"].items())
      if (!value.is_string() || value.get<std::string>().empty())
        fail("sources." + key, "must be a non-empty description");
    walk(root_, "");
  }

  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    throw InputError(std::string(kTool) + ": " + file_ + ": field '" + field + "' " + what);
  }

  const json& node(const std::string& path) const {
    const json* at = &root_;
    std::string sofar;
    std::size_t start = 0;
    while (start <= path.size()) {
      const std::size_t dot = path.find('.', start);
      const std::string key =
          path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
      sofar += (sofar.empty() ? "" : ".") + key;
      if (!at->is_object() || !at->contains(key)) fail(sofar, "is missing");
      at = &(*at)[key];
      if (dot == std::string::npos) break;
      start = dot + 1;
    }
    return *at;
  }

  std::string text(const std::string& path) const {
    const json& v = node(path);
    if (!v.is_string() || v.get<std::string>().empty()) fail(path, "must be a non-empty string");
    return v.get<std::string>();
  }

  bool flag(const std::string& path) const {
    const json& v = node(path);
    if (!v.is_boolean()) fail(path, "must be true or false, got " + v.dump());
    return v.get<bool>();
  }

  const json& value(const std::string& path, const std::string& unit) const {
    const json& e = node(path);
    if (!e.is_object() || !e.contains("value"))
      fail(path, "must be an entry with value, unit, status, source");
    if (e["unit"] != unit)
      fail(path + ".unit", "must be \"" + unit + "\", got " + e["unit"].dump());
    return e["value"];
  }

  double number(const std::string& path, const std::string& unit) const {
    const json& v = value(path, unit);
    if (!v.is_number()) fail(path + ".value", "must be a number, got " + v.dump());
    return v.get<double>();
  }

  double positive(const std::string& path, const std::string& unit, double max = 10) const {
    const double v = number(path, unit);
    if (!(v > 0) || v > max)
      fail(path + ".value", "must be in (0, " + num(max) + "] " + unit + ", got " + num(v));
    return v;
  }

  int count(const std::string& path, int min, int max) const {
    const double v = number(path, "1");
    if (v != std::floor(v) || v < min || v > max)
      fail(path + ".value", "must be an integer in [" + std::to_string(min) + ", " +
                                std::to_string(max) + "], got " + num(v));
    return static_cast<int>(v);
  }

  std::vector<double> numbers(const std::string& path, const std::string& unit,
                              std::size_t n) const {
    const json& v = value(path, unit);
    if (!v.is_array() || v.size() != n)
      fail(path + ".value",
           "must be an array of " + std::to_string(n) + " numbers, got " + v.dump());
    std::vector<double> out;
    for (std::size_t i = 0; i < n; ++i) {
      if (!v[i].is_number()) fail(path + ".value[" + std::to_string(i) + "]", "must be a number");
      out.push_back(v[i].get<double>());
    }
    return out;
  }

  /** A [lo, hi] pair with lo < hi. */
  std::pair<double, double> range(const std::string& path, const std::string& unit) const {
    const std::vector<double> r = numbers(path, unit, 2);
    if (!(r[0] < r[1]))
      fail(path + ".value",
           "must be [low, high] with low < high, got [" + num(r[0]) + ", " + num(r[1]) + "]");
    return {r[0], r[1]};
  }

  Vector3d vector3(const std::string& path, const std::string& unit) const {
    const std::vector<double> v = numbers(path, unit, 3);
    return {v[0], v[1], v[2]};
  }

  /** An array of rows of `width` numbers. */
  std::vector<std::vector<double>> rows(const std::string& path, const std::string& unit,
                                        std::size_t width, std::size_t min_rows) const {
    const json& v = value(path, unit);
    if (!v.is_array() || v.size() < min_rows)
      fail(path + ".value", "must be an array of at least " + std::to_string(min_rows) + " rows");
    std::vector<std::vector<double>> out;
    for (std::size_t i = 0; i < v.size(); ++i) {
      const std::string f = path + ".value[" + std::to_string(i) + "]";
      if (!v[i].is_array() || v[i].size() != width)
        fail(f, "must be an array of " + std::to_string(width) + " numbers, got " + v[i].dump());
      std::vector<double> row;
      for (const auto& x : v[i]) {
        if (!x.is_number()) fail(f, "must hold numbers only, got " + v[i].dump());
        row.push_back(x.get<double>());
      }
      out.push_back(row);
    }
    return out;
  }

  const std::vector<ParamRow>& provenance() const { return rows_; }
  const json& root() const { return root_; }

 private:
  /** Every number of the file must sit in an entry; every entry must be complete. */
  void walk(const json& j, const std::string& path) {
    if (j.is_object() && j.contains("value")) {
      checkEntry(j, path);
      return;
    }
    if (j.is_number())
      fail(path, "is a bare number; every number needs value, unit, status and source");
    if (j.is_object())
      for (const auto& [key, value] : j.items()) walk(value, path.empty() ? key : path + "." + key);
    if (j.is_array())
      for (std::size_t i = 0; i < j.size(); ++i) walk(j[i], path + "[" + std::to_string(i) + "]");
  }

  void checkFinite(const json& v, const std::string& path) const {
    if (v.is_array()) {
      if (v.empty()) fail(path, "must not be empty");
      for (std::size_t i = 0; i < v.size(); ++i)
        checkFinite(v[i], path + "[" + std::to_string(i) + "]");
      return;
    }
    if (!v.is_number()) fail(path, "must be a number or an array of numbers, got " + v.dump());
    if (!std::isfinite(v.get<double>())) fail(path, "must be finite");
  }

  void checkEntry(const json& e, const std::string& path) {
    for (const auto& [key, value] : e.items())
      if (key != "value" && key != "unit" && key != "status" && key != "source" && key != "note")
        fail(path + "." + key, "is not an entry field (value, unit, status, source, note)");
    checkFinite(e["value"], path + ".value");
    if (!e.contains("unit") || !e["unit"].is_string() || e["unit"].get<std::string>().empty())
      fail(path + ".unit", "must be a non-empty string");
    if (!e.contains("status") || !e["status"].is_string() ||
        !kStatuses.count(e["status"].get<std::string>()))
      fail(path + ".status", "must be \"stated\", \"derived\" or \"assumed\"");
    if (!e.contains("source") || !e["source"].is_string() || e["source"].get<std::string>().empty())
      fail(path + ".source", "must name at least one source, e.g. \"[WG]\"");
    if (e.contains("note") && !e["note"].is_string()) fail(path + ".note", "must be a string");
    // Every [KEY] of the source must be defined in "sources".
    const std::string src = e["source"].get<std::string>();
    std::size_t found = 0, at = 0;
    while ((at = src.find('[', at)) != std::string::npos) {
      const std::size_t close = src.find(']', at);
      if (close == std::string::npos) fail(path + ".source", "has an unclosed '['");
      const std::string key = src.substr(at + 1, close - at - 1);
      if (!root_["sources"].contains(key))
        fail(path + ".source", "names [" + key + "], which \"sources\" does not define");
      ++found;
      at = close;
    }
    if (found == 0) fail(path + ".source", "must name sources as [KEY], got \"" + src + "\"");
    ParamRow row;
    row.path = path;
    row.value = formatValue(e["value"]);
    row.unit = e["unit"].get<std::string>();
    row.status = e["status"].get<std::string>();
    row.source = src;
    row.note = e.contains("note") ? e["note"].get<std::string>() : "";
    rows_.push_back(row);
  }

  static std::string formatValue(const json& v) {
    if (!v.is_array()) return num(v.get<double>());
    std::string s = "[";
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + formatValue(v[i]);
    return s + "]";
  }

  json root_;
  std::string file_;
  std::vector<ParamRow> rows_;
};

// ------------------------------------------------------------------------------------------
// 2D outlines. Every outline is a closed list of points; outlines lofted together have the
// same number of points, in corresponding order.

/** Number of pieces for a straight run of `length`, at least 1. */
int piecesFor(double length, double max_edge) {
  return std::max(1, static_cast<int>(std::ceil(length / max_edge - 1e-9)));
}

/** Appends `n` points from a (included) towards b (excluded). */
void addLine(Polygon& out, const Vector2d& a, const Vector2d& b, int n) {
  for (int k = 0; k < n; ++k) out.push_back(a + (b - a) * (static_cast<double>(k) / n));
}

/** Appends `n` points of the arc of centre c and radius r from angle a0 (included) to a1
 *  (excluded), sweeping a1 - a0 (either sign). */
void addArc(Polygon& out, const Vector2d& c, double r, double a0, double a1, int n) {
  for (int k = 0; k < n; ++k) {
    const double a = a0 + (a1 - a0) * (static_cast<double>(k) / n);
    out.push_back(c + r * Vector2d(std::cos(a), std::sin(a)));
  }
}

double cross2(const Vector2d& a, const Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

double signedArea(const Polygon& p) {
  double a = 0;
  for (std::size_t i = 0; i < p.size(); ++i) a += cross2(p[i], p[(i + 1) % p.size()]);
  return 0.5 * a;
}

/** The polygon with every edge moved inwards by d (miter joins); works for reflex vertices. */
Polygon insetPolygon(const Polygon& p, double d) {
  const double orient = signedArea(p) > 0 ? 1.0 : -1.0;  // inward normal = orient * left normal
  const std::size_t n = p.size();
  Polygon out;
  for (std::size_t i = 0; i < n; ++i) {
    const Vector2d& prev = p[(i + n - 1) % n];
    const Vector2d& cur = p[i];
    const Vector2d& next = p[(i + 1) % n];
    const Vector2d e1 = (cur - prev).normalized(), e2 = (next - cur).normalized();
    const Vector2d n1 = orient * Vector2d(-e1.y(), e1.x()), n2 = orient * Vector2d(-e2.y(), e2.x());
    const Vector2d m = n1 + n2;
    out.push_back(cur + d * m / (1 + n1.dot(n2)));
  }
  return out;
}

/** Edge subdivision counts of a sharp polygon. */
std::vector<int> edgeCounts(const Polygon& p, double max_edge) {
  std::vector<int> c;
  for (std::size_t i = 0; i < p.size(); ++i)
    c.push_back(piecesFor((p[(i + 1) % p.size()] - p[i]).norm(), max_edge));
  return c;
}

/** The polygon with its vertices kept exactly and edge i split into counts[i] pieces. */
Polygon subdivided(const Polygon& p, const std::vector<int>& counts) {
  Polygon out;
  for (std::size_t i = 0; i < p.size(); ++i) addLine(out, p[i], p[(i + 1) % p.size()], counts[i]);
  return out;
}

/** Fillet geometry of vertex i of a convex polygon: the two tangent points and the centre
 *  (a sharp vertex, radius 0, has both tangent points at the vertex). */
struct Fillet {
  Vector2d t_in, t_out, centre;
  double r = 0;
  double a_in = 0,
         a_out = 0;  // angles of the tangent points about the centre, a_out - a_in in (-pi, pi)
};

std::vector<Fillet> fillets(const Polygon& p, const std::vector<double>& radii,
                            const std::string& what) {
  const std::size_t n = p.size();
  std::vector<Fillet> out;
  for (std::size_t i = 0; i < n; ++i) {
    const Vector2d& prev = p[(i + n - 1) % n];
    const Vector2d& cur = p[i];
    const Vector2d& next = p[(i + 1) % n];
    Fillet f;
    f.r = radii[i];
    f.t_in = f.t_out = f.centre = cur;
    if (f.r > 0) {
      const Vector2d u1 = (prev - cur).normalized(), u2 = (next - cur).normalized();
      const double theta = std::acos(std::clamp(u1.dot(u2), -1.0, 1.0));
      const double t = f.r / std::tan(theta / 2);
      if (t > 0.5 * (prev - cur).norm() + 1e-12 || t > 0.5 * (next - cur).norm() + 1e-12)
        throw InputError(std::string(kTool) + ": " + what + ": fillet radius " + num(f.r) +
                         " m is too large for the corner at (" + num(cur.x()) + ", " +
                         num(cur.y()) + ")");
      f.t_in = cur + t * u1;
      f.t_out = cur + t * u2;
      f.centre = cur + (f.r / std::sin(theta / 2)) * (u1 + u2).normalized();
      f.a_in = std::atan2(f.t_in.y() - f.centre.y(), f.t_in.x() - f.centre.x());
      f.a_out = std::atan2(f.t_out.y() - f.centre.y(), f.t_out.x() - f.centre.x());
      double d = f.a_out - f.a_in;
      while (d > kPi) d -= 2 * kPi;
      while (d <= -kPi) d += 2 * kPi;
      f.a_out = f.a_in + d;
    }
    out.push_back(f);
  }
  return out;
}

/** Straight-run counts of a filleted polygon. */
std::vector<int> filletCounts(const Polygon& p, const std::vector<double>& radii, double max_edge,
                              const std::string& what) {
  const std::vector<Fillet> f = fillets(p, radii, what);
  std::vector<int> c;
  for (std::size_t i = 0; i < p.size(); ++i)
    c.push_back(piecesFor((f[(i + 1) % p.size()].t_in - f[i].t_out).norm(), max_edge));
  return c;
}

/** A convex polygon with rounded corners (radius radii[i] at vertex i, 0 for a sharp one):
 *  arc_n pieces per rounded corner, counts[i] pieces on the straight run after vertex i. */
Polygon filleted(const Polygon& p, const std::vector<double>& radii, int arc_n,
                 const std::vector<int>& counts, const std::string& what) {
  const std::vector<Fillet> f = fillets(p, radii, what);
  Polygon out;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (f[i].r > 0) addArc(out, f[i].centre, f[i].r, f[i].a_in, f[i].a_out, arc_n);
    addLine(out, f[i].t_out, f[(i + 1) % p.size()].t_in, counts[i]);
  }
  return out;
}

std::vector<double> uniform(const Polygon& p, double r) { return std::vector<double>(p.size(), r); }

/** Radii reduced by d (sharp corners stay sharp). */
std::vector<double> shrunk(std::vector<double> radii, double d) {
  for (double& r : radii)
    if (r > 0) r -= d;
  return radii;
}

/** Fails unless the polygon is counter-clockwise and strictly convex. */
void requireConvex(const Params& P, const Polygon& poly, const std::string& field);

Polygon rectangle(double x0, double x1, double y0, double y1) {
  return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

Polygon circle(const Vector2d& c, double r, int n) {
  Polygon out;
  addArc(out, c, r, 0, 2 * kPi, n);
  return out;
}

int circlePoints(double r, double max_edge, int min_points) {
  const int n = std::max(min_points, piecesFor(2 * kPi * r, max_edge));
  return (n + 3) / 4 * 4;  // a multiple of 4: the extreme points along both axes are on it
}

void requireConvex(const Params& P, const Polygon& poly, const std::string& field) {
  if (signedArea(poly) <= 0) P.fail(field, "must be counter-clockwise (x forward, z up)");
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vector2d& a = poly[i];
    const Vector2d& b = poly[(i + 1) % poly.size()];
    const Vector2d& c = poly[(i + 2) % poly.size()];
    if (cross2(b - a, c - b) <= 0)
      P.fail(field, "must be strictly convex (corner at (" + num(b.x()) + ", " + num(b.y()) + "))");
  }
}

// ------------------------------------------------------------------------------------------
// Lofts: closed meshes from a stack of corresponding outlines.

enum class Axis { X, Y, Z };

/** The 3D point of outline point p on the plane `axis` = s: for Y the outline is (x, z), for
 *  Z it is (x, y), for X it is (y, z). */
Vector3d lift(const Vector2d& p, Axis axis, double s) {
  switch (axis) {
    case Axis::X:
      return {s, p.x(), p.y()};
    case Axis::Y:
      return {p.x(), s, p.y()};
    case Axis::Z:
      return {p.x(), p.y(), s};
  }
  return {};
}

struct Section {
  double s = 0;  // position along the loft axis, m
  Polygon outline;
};

/** A point from which every point of the outline is visible with a margin (so that a fan of
 *  triangles from it covers the outline without folds): the outline's mean if it works, else
 *  the best point of a grid over the outline's box. @throws InternalError when none. */
Vector2d fanCentre(const Polygon& p, const std::string& what) {
  const double orient = signedArea(p) > 0 ? 1.0 : -1.0;
  auto margin = [&](const Vector2d& c) {
    double worst = 1e300;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const Vector2d a = p[i] - c, b = p[(i + 1) % p.size()] - c;
      const double len = (p[(i + 1) % p.size()] - p[i]).norm();
      worst = std::min(worst, orient * cross2(a, b) / std::max(len, 1e-300));
    }
    return worst;  // the smallest distance from c to an edge line, signed
  };
  Vector2d mean = Vector2d::Zero();
  for (const Vector2d& q : p) mean += q;
  mean /= static_cast<double>(p.size());
  if (margin(mean) > 1e-4) return mean;
  Vector2d lo = p[0], hi = p[0];
  for (const Vector2d& q : p) {
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  Vector2d best = mean;
  double best_margin = margin(mean);
  const int n = 200;
  for (int i = 1; i < n; ++i)
    for (int j = 1; j < n; ++j) {
      const Vector2d c(lo.x() + (hi.x() - lo.x()) * i / n, lo.y() + (hi.y() - lo.y()) * j / n);
      const double m = margin(c);
      if (m > best_margin) {
        best_margin = m;
        best = c;
      }
    }
  if (!(best_margin > 1e-4))
    throw InternalError(std::string(kTool) + ": " + what +
                        ": an end outline is not star-shaped enough for a cap");
  return best;
}

TriangleMesh loft(const std::vector<Section>& sections, Axis axis, const std::string& what) {
  if (sections.size() < 2)
    throw InternalError(std::string(kTool) + ": " + what + ": a loft needs two sections");
  const std::size_t n = sections.front().outline.size();
  for (const Section& s : sections)
    if (s.outline.size() != n)
      throw InternalError(std::string(kTool) + ": " + what + ": sections differ in size");
  TriangleMesh m;
  for (const Section& s : sections)
    for (const Vector2d& p : s.outline) m.vertices.push_back(lift(p, axis, s.s));
  auto at = [n](std::size_t k, std::size_t i) { return static_cast<int>(k * n + i % n); };
  for (std::size_t k = 0; k + 1 < sections.size(); ++k)
    for (std::size_t i = 0; i < n; ++i) {
      m.triangles.push_back({at(k, i), at(k, i + 1), at(k + 1, i + 1)});
      m.triangles.push_back({at(k, i), at(k + 1, i + 1), at(k + 1, i)});
    }
  const std::size_t last = sections.size() - 1;
  const int c0 = static_cast<int>(m.vertices.size());
  m.vertices.push_back(lift(fanCentre(sections.front().outline, what), axis, sections.front().s));
  const int c1 = static_cast<int>(m.vertices.size());
  m.vertices.push_back(lift(fanCentre(sections.back().outline, what), axis, sections.back().s));
  for (std::size_t i = 0; i < n; ++i) {
    m.triangles.push_back({c0, at(0, i + 1), at(0, i)});
    m.triangles.push_back({c1, at(last, i), at(last, i + 1)});
  }
  if (clearstep::signedVolume(m) < 0)
    for (auto& t : m.triangles) std::swap(t[1], t[2]);
  return m;
}

/** An outline extruded along `axis` over [lo, hi], the end faces inset by `bevel`. */
TriangleMesh bevelledExtrusion(const Polygon& full, const Polygon& inset, Axis axis, double lo,
                               double hi, double bevel, const std::string& what) {
  if (!(hi - lo > 2 * bevel) || !(bevel > 0))
    throw InputError(std::string(kTool) + ": " + what + ": extent " + num(hi - lo) +
                     " m must exceed twice the bevel " + num(bevel) +
                     " m (and the bevel must be positive)");
  return loft({{lo, inset}, {lo + bevel, full}, {hi - bevel, full}, {hi, inset}}, axis, what);
}

/** A cylinder of radius r along `axis` over [lo, hi], bevelled ends. */
TriangleMesh bevelledCylinder(double r, Axis axis, double lo, double hi, double bevel,
                              double max_edge, int min_points, const std::string& what) {
  if (!(r > bevel))
    throw InputError(std::string(kTool) + ": " + what + ": radius must exceed the bevel");
  const int n = circlePoints(r, max_edge, min_points);
  return bevelledExtrusion(circle({0, 0}, r, n), circle({0, 0}, r - bevel, n), axis, lo, hi, bevel,
                           what);
}

/** Rounds every coordinate to 1e-9 m, so that last-bit differences in sin/cos cannot change
 *  the files. */
void quantize(TriangleMesh& m) {
  for (Vector3d& p : m.vertices)
    for (int i = 0; i < 3; ++i) p[i] = std::round(p[i] * 1e9) / 1e9;
}

// ------------------------------------------------------------------------------------------
// The model

struct JointSpec {
  std::string name, parent, child;
  Vector3d xyz = Vector3d::Zero();  // joint frame origin in the parent link frame, m
  char axis = 'z';
  double lower = 0, upper = 0;      // rad
  double velocity = 0, effort = 0;  // rad/s, N m
  double half_sitting = 0;          // rad
};

struct LinkSpec {
  std::string name;
  double mass = 0;
  TriangleMesh mesh;
  clearstep::MassProperties inertial;
  clearstep::MeshTopology topology;
};

struct Model {
  std::string robot;
  std::vector<LinkSpec> links;
  std::vector<JointSpec> joints;
  // Outline data for the profile.
  double thigh_length = 0, shank_length = 0, ankle_height = 0, toe = 0, heel = 0, sole_width = 0;
  double waist_height = 0;
  Polygon shank_outline;
  std::vector<std::string> checks;  // human-readable results of the generator's own checks
};

Vector3d axisVector(char a) {
  return a == 'x' ? Vector3d::UnitX() : a == 'y' ? Vector3d::UnitY() : Vector3d::UnitZ();
}

/** Link poses in the world for joint positions `q` (by joint name; others 0), waist at X_WB. */
std::map<std::string, Eigen::Isometry3d> linkPoses(const Model& m, const Eigen::Isometry3d& X_WB,
                                                   const std::map<std::string, double>& q) {
  std::map<std::string, Eigen::Isometry3d> X;
  X[m.links.front().name] = X_WB;
  for (const JointSpec& j : m.joints) {  // topological order
    const auto it = q.find(j.name);
    const double angle = it == q.end() ? 0.0 : it->second;
    Eigen::Isometry3d X_PC = Eigen::Isometry3d::Identity();
    X_PC.translation() = j.xyz;
    X_PC.linear() = Eigen::AngleAxisd(angle, axisVector(j.axis)).toRotationMatrix();
    X[j.child] = X.at(j.parent) * X_PC;
  }
  return X;
}

void check(Model& m, bool ok, const std::string& what) {
  if (!ok) throw InternalError(std::string(kTool) + ": check failed: " + what);
  m.checks.push_back(what);
}

void checkInput(const Params& P, bool ok, const std::string& field, const std::string& what) {
  if (!ok) P.fail(field, what);
}

/** Builds all link meshes of the right side (and the centre); the left side mirrors them. */
class Shapes {
 public:
  explicit Shapes(const Params& P) : P_(P) {
    max_edge_ = P.positive("shapes.max_edge", "m", 0.1);
    min_points_ = P.count("shapes.min_circle_points", 8, 512);
    arc_n_ = P.count("shapes.arc_points", 1, 64);
  }

  double r(const std::string& path) const { return P_.positive(path, "m", 1.0); }

  /** A bevelled cylinder (housing, drum) along `axis` over the range `range_key`. */
  TriangleMesh cylinder(const std::string& base, Axis axis, const std::string& range_key) const {
    const auto [lo, hi] = P_.range(base + "." + range_key, "m");
    return bevelledCylinder(r(base + ".radius"), axis, lo, hi, r(base + ".bevel"), max_edge_,
                            min_points_, base);
  }

  /** y-extrusion of a filleted convex outline (the waist). */
  TriangleMesh body() const {
    const std::string b = "shapes.BODY";
    Polygon profile;
    for (const auto& row : P_.rows(b + ".profile_xz", "m", 2, 3))
      profile.emplace_back(row[0], row[1]);
    requireConvex(P_, profile, b + ".profile_xz");
    const double fr = r(b + ".fillet_radius"), bevel = r(b + ".bevel"), hw = r(b + ".half_width");
    checkInput(P_, fr > bevel, b + ".fillet_radius", "must exceed the bevel");
    const std::vector<double> radii = uniform(profile, fr);
    const std::vector<int> counts = filletCounts(profile, radii, max_edge_, b);
    const Polygon full = filleted(profile, radii, arc_n_, counts, b);
    const Polygon inset =
        filleted(insetPolygon(profile, bevel), shrunk(radii, bevel), arc_n_, counts, b);
    return bevelledExtrusion(full, inset, Axis::Y, -hw, hw, bevel, b);
  }

  /** Chest: a y-loft of the torso side outline ending in two shoulder stubs coaxial with the
   *  shoulder pitch axes (outlines sampled at the same polar angles about the shoulder axis so
   *  that the transition does not fold). The torso's underside is an arc about the chest pitch
   *  axis with tangent chamfers, so that pitching the chest keeps it clear of the waist. */
  TriangleMesh chest(const Vector3d& shoulder) const {
    const std::string b = "shapes.CHEST_LINK1";
    const double rho = r(b + ".bottom_arc_radius");
    const auto [a0, a1] = P_.range(b + ".bottom_arc_angles", "deg");
    const int arc_pieces = P_.count(b + ".bottom_arc_pieces", 1, 64);
    const double fr = r(b + ".fillet_radius"), bevel = r(b + ".bevel"), hw = r(b + ".half_width");
    const double sr = r(b + ".shoulder_radius"), send = r(b + ".shoulder_end");
    Polygon outline;
    std::vector<double> radii;
    for (int k = 0; k <= arc_pieces; ++k) {
      const double a = (a0 + (a1 - a0) * k / arc_pieces) * kPi / 180;
      outline.emplace_back(rho * std::cos(a), rho * std::sin(a));
      radii.push_back(0);
    }
    for (const auto& row : P_.rows(b + ".profile_xz", "m", 2, 2)) {
      outline.emplace_back(row[0], row[1]);
      radii.push_back(fr);
    }
    requireConvex(P_, outline, b + ".profile_xz");
    checkInput(P_, fr > bevel, b + ".fillet_radius", "must exceed the bevel");
    const Vector2d c(shoulder.x(), shoulder.z());
    const Polygon inner = insetPolygon(outline, bevel + sr);
    for (std::size_t i = 0; i < inner.size(); ++i) {
      const Vector2d e = inner[(i + 1) % inner.size()] - inner[i];
      checkInput(P_, cross2(e, c - inner[i]) > 0, b + ".shoulder_radius",
                 "the shoulder stub (about the shoulder axis) must lie inside the torso outline");
    }
    checkInput(P_, send > hw + 0.01 + 0.5 * bevel, b + ".shoulder_end",
               "must exceed half_width + 0.01 m + bevel/2");
    const std::vector<int> counts = filletCounts(outline, radii, max_edge_, b);
    const Polygon torso = filleted(outline, radii, arc_n_, counts, b);
    const Polygon torso_in =
        filleted(insetPolygon(outline, bevel), shrunk(radii, bevel), arc_n_, counts, b);
    auto stub = [&](double radius) {
      Polygon out;
      for (const Vector2d& p : torso) {
        const double a = std::atan2(p.y() - c.y(), p.x() - c.x());
        out.push_back(c + radius * Vector2d(std::cos(a), std::sin(a)));
      }
      return out;
    };
    const double sb = 0.5 * bevel;
    return loft({{-send, stub(sr - sb)},
                 {-send + sb, stub(sr)},
                 {-hw - 0.01, stub(sr)},
                 {-hw, torso_in},
                 {-hw + bevel, torso},
                 {hw - bevel, torso},
                 {hw, torso_in},
                 {hw + 0.01, stub(sr)},
                 {send - sb, stub(sr)},
                 {send, stub(sr - sb)}},
                Axis::Y, b);
  }

  /** A z-loft of rounded rectangles [z, x_min, x_max, half width, corner radius]. */
  TriangleMesh roundedStack(const std::string& path, double z_offset = 0) const {
    const auto rows = P_.rows(path, "m", 5, 2);
    double max_dx = 0, max_dy = 0;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const auto& s = rows[i];
      const std::string f = path + ".value[" + std::to_string(i) + "]";
      checkInput(P_, s[2] - s[1] > 2 * s[4] + 1e-4 && 2 * s[3] > 2 * s[4] + 1e-4 && s[4] > 0, f,
                 "needs 0 < corner radius < half of each side (minus 0.05 mm)");
      if (i > 0)
        checkInput(P_, s[0] != rows[i - 1][0], f, "z must differ from the previous section");
      max_dx = std::max(max_dx, s[2] - s[1] - 2 * s[4]);
      max_dy = std::max(max_dy, 2 * s[3] - 2 * s[4]);
    }
    const std::vector<int> counts = {piecesFor(max_dx, max_edge_), piecesFor(max_dy, max_edge_),
                                     piecesFor(max_dx, max_edge_), piecesFor(max_dy, max_edge_)};
    std::vector<Section> sections;
    for (const auto& s : rows)
      sections.push_back(
          {s[0] + z_offset, filleted(rectangle(s[1], s[2], -s[3], s[3]),
                                     uniform(rectangle(0, 1, 0, 1), s[4]), arc_n_, counts, path)});
    if (sections.front().s > sections.back().s) std::reverse(sections.begin(), sections.end());
    for (std::size_t i = 1; i < sections.size(); ++i)
      checkInput(P_, sections[i].s > sections[i - 1].s, path, "sections must be ordered in z");
    return loft(sections, Axis::Z, path);
  }

  /** A z-loft of circles [z, radius] with bevelled ends. */
  TriangleMesh circleStack(const std::string& base, double z_offset = 0) const {
    const auto rows = P_.rows(base + ".sections", "m", 2, 2);
    const double bevel = r(base + ".bevel");
    double rmax = 0;
    for (const auto& s : rows) rmax = std::max(rmax, s[1]);
    const int n = circlePoints(rmax, max_edge_, min_points_);
    std::vector<Section> sec;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      checkInput(P_, rows[i][1] > bevel, base + ".sections.value[" + std::to_string(i) + "]",
                 "radius must exceed the bevel");
      if (i > 0)
        checkInput(P_, std::abs(rows[i][0] - rows[i - 1][0]) > 2 * bevel, base + ".sections",
                   "sections closer than two bevels");
    }
    const bool down = rows.back()[0] < rows.front()[0];
    const double dir = down ? -1 : 1;  // from the first section towards the last
    sec.push_back({rows.front()[0] + z_offset, circle({0, 0}, rows.front()[1] - bevel, n)});
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const double shift = i == 0 ? dir * bevel : i + 1 == rows.size() ? -dir * bevel : 0;
      sec.push_back({rows[i][0] + shift + z_offset, circle({0, 0}, rows[i][1], n)});
    }
    sec.push_back({rows.back()[0] + z_offset, circle({0, 0}, rows.back()[1] - bevel, n)});
    if (down) std::reverse(sec.begin(), sec.end());
    return loft(sec, Axis::Z, base);
  }

  /** Thigh: y-extrusion of the hull of a circle about the hip pitch axis and one about the knee. */
  TriangleMesh thigh(double length) const {
    const std::string b = "shapes.leg.LINK2";
    const double r1 = r(b + ".hip_radius"), r2 = r(b + ".knee_radius"), bevel = r(b + ".bevel");
    const auto [y0, y1] = P_.range(b + ".y_range", "m");
    checkInput(P_, r1 >= r2 && r1 - r2 < length, b + ".hip_radius",
               "must be >= knee_radius and within the thigh length");
    checkInput(P_, r2 > bevel, b + ".knee_radius", "must exceed the bevel");
    const double alpha = std::asin((r1 - r2) / length);
    const int n1 = piecesFor(r1 * (kPi - 2 * alpha), max_edge_);
    const int n3 = piecesFor(r2 * (kPi + 2 * alpha), max_edge_);
    const int n2 = piecesFor(length, max_edge_);
    auto outline = [&](double d) {
      const double a = r1 - d, c = r2 - d;
      const Vector2d hip(0, 0), knee(0, -length);
      Polygon o;
      addArc(o, hip, a, alpha, kPi - alpha, n1);
      addLine(o, hip + a * Vector2d(std::cos(kPi - alpha), std::sin(kPi - alpha)),
              knee + c * Vector2d(std::cos(kPi - alpha), std::sin(kPi - alpha)), n2);
      addArc(o, knee, c, kPi - alpha, 2 * kPi + alpha, n3);
      addLine(o, knee + c * Vector2d(std::cos(alpha), std::sin(alpha)),
              hip + a * Vector2d(std::cos(alpha), std::sin(alpha)), n2);
      return o;
    };
    return bevelledExtrusion(outline(0), outline(bevel), Axis::Y, y0, y1, bevel, b);
  }

  /** Shank: y-extrusion of the published outline, vertices exact (its x-z silhouette). */
  TriangleMesh shank(const Polygon& outline) const {
    const std::string b = "shapes.leg.LINK3";
    const double hw = r(b + ".half_width"), bevel = r(b + ".bevel");
    const std::vector<int> counts = edgeCounts(outline, max_edge_);
    return bevelledExtrusion(subdivided(outline, counts),
                             subdivided(insetPolygon(outline, bevel), counts), Axis::Y, -hw, hw,
                             bevel, b);
  }

  /** Foot: sole plate with an ankle housing (a half cylinder coaxial with the ankle pitch axis
   *  on a block down to the plate), one y-loft whose end outlines are the plate only. */
  TriangleMesh foot(double toe, double heel, double ankle_height, double sole_width) const {
    const std::string b = "shapes.leg.LINK5";
    const double t = r(b + ".plate_thickness"), R = r(b + ".housing_radius"),
                 H = r(b + ".housing_half_width");
    const double bevel = r(b + ".bevel"), hb = r(b + ".housing_bevel");
    const double W = 0.5 * sole_width;
    checkInput(P_, t < ankle_height - R, b + ".plate_thickness",
               "the plate must stay below the housing arc");
    checkInput(P_, R + bevel < std::min(toe, heel), b + ".housing_radius",
               "must leave plate in front and behind");
    checkInput(P_, H + 2 * bevel < W && H > 2 * hb + 0.002, b + ".housing_half_width",
               "must fit inside the sole width");
    checkInput(P_, R > 2 * hb, b + ".housing_bevel", "must be small against housing_radius");
    const double z_sole = -ankle_height, z_top = -ankle_height + t;
    const int nb = piecesFor(toe + heel, max_edge_), nt = piecesFor(t, max_edge_);
    const int nf1 = piecesFor(toe - R, max_edge_), nf2 = piecesFor(heel - R, max_edge_);
    const int ns = piecesFor(-z_top, max_edge_), na = piecesFor(kPi * R, max_edge_);
    // inset: of the plate (ends); radius: housing radius, 0 for the flat top (no housing).
    auto outline = [&](double inset, double radius) {
      const double x0 = -heel + inset, x1 = toe - inset, z0 = z_sole + inset, z1 = z_top - inset;
      const double rb = radius > 0 ? radius : R;  // where the housing meets the plate
      Polygon o;
      addLine(o, {x0, z0}, {x1, z0}, nb);
      addLine(o, {x1, z0}, {x1, z1}, nt);
      addLine(o, {x1, z1}, {rb, z1}, nf1);
      if (radius > 0) {
        addLine(o, {radius, z1}, {radius, 0}, ns);
        addArc(o, {0, 0}, radius, 0, kPi, na);
        addLine(o, {-radius, 0}, {-radius, z1}, ns);
      } else {
        addLine(o, {rb, z1}, {-rb, z1}, 2 * ns + na);
      }
      addLine(o, {-rb, z1}, {x0, z1}, nf2);
      addLine(o, {x0, z1}, {x0, z0}, nt);
      return o;
    };
    const Polygon plate_in = outline(bevel, 0), plate = outline(0, 0);
    const Polygon housing_in = outline(0, R - hb), housing = outline(0, R);
    return loft({{-W, plate_in},
                 {-W + bevel, plate},
                 {-H, plate},
                 {-H + hb, housing_in},
                 {-H + 2 * hb, housing},
                 {H - 2 * hb, housing},
                 {H - hb, housing_in},
                 {H, plate},
                 {W - bevel, plate},
                 {W, plate_in}},
                Axis::Y, b);
  }

 private:
  const Params& P_;
  double max_edge_ = 0.01;
  int min_points_ = 48;
  int arc_n_ = 8;
};

Model buildModel(const Params& P) {
  Model m;
  m.robot = P.text("robot_name");
  // ---- numbers
  const Vector3d hip = P.vector3("legs.hip_offset", "m");
  m.thigh_length = P.positive("legs.thigh_length", "m", 2);
  m.shank_length = P.positive("legs.shank_length", "m", 2);
  const double knee_y = P.positive("legs.knee_lateral_offset", "m", 1);
  const double step_width = P.positive("legs.step_width", "m", 2);
  m.ankle_height = P.positive("foot.ankle_height", "m", 1);
  m.toe = P.positive("foot.toe_length", "m", 1);
  m.heel = P.positive("foot.heel_length", "m", 1);
  m.sole_width = P.positive("foot.sole_width", "m", 1);
  checkInput(P, hip.y() < 0, "legs.hip_offset", "y must be negative (the right hip)");

  const Vector3d chest = P.vector3("upper_body.chest_joint_offset", "m");
  const Vector3d head = P.vector3("upper_body.head_joint_offset", "m");
  const Vector3d shoulder = P.vector3("upper_body.shoulder_offset", "m");
  checkInput(P, shoulder.y() < 0, "upper_body.shoulder_offset",
             "y must be negative (the right shoulder)");
  const double upper_arm = P.positive("upper_body.upper_arm_length", "m", 2);
  const double forearm = P.positive("upper_body.forearm_length", "m", 2);
  const double wrist_yaw = P.number("upper_body.wrist_yaw_offset", "m");
  checkInput(P, wrist_yaw >= 0 && wrist_yaw < forearm, "upper_body.wrist_yaw_offset",
             "must be in [0, forearm_length)");
  const double hand_offset = P.positive("upper_body.hand_joint_offset", "m", 1);

  // Shank outline, knee frame (x forward, z up): the knee arc points, shin, calf.
  {
    const double kr = P.positive("shank_outline.knee_arc_radius", "m", 1);
    for (double a : P.numbers("shank_outline.knee_arc_angles", "deg", 3))
      m.shank_outline.emplace_back(kr * std::cos(deg(a)), kr * std::sin(deg(a)));
    const auto shin = P.numbers("shank_outline.shin", "m", 2);
    m.shank_outline.emplace_back(shin[0], shin[1]);
    for (const auto& row : P.rows("shank_outline.calf", "m", 2, 1))
      m.shank_outline.emplace_back(row[0], row[1]);
    // Rounded to 1e-9 like every generated coordinate, so the profile and the mesh agree exactly.
    for (Vector2d& p : m.shank_outline)
      for (int i = 0; i < 2; ++i) p[i] = std::round(p[i] * 1e9) / 1e9;
    if (std::abs(signedArea(m.shank_outline)) < 1e-4)
      P.fail("shank_outline", "the outline encloses almost no area");
  }

  // ---- masses
  const double m_body = P.positive("masses.BODY", "kg", 100),
               m_c0 = P.positive("masses.CHEST_LINK0", "kg", 100);
  const double m_c1 = P.positive("masses.CHEST_LINK1", "kg", 100),
               m_h0 = P.positive("masses.HEAD_LINK0", "kg", 100);
  const double m_h1 = P.positive("masses.HEAD_LINK1", "kg", 100);
  std::vector<double> m_arm = P.numbers("masses.arm", "kg", 7),
                      m_leg = P.numbers("masses.leg", "kg", 6);
  const std::vector<double> fingers = P.numbers("masses.fingers", "kg", 5);
  for (std::size_t i = 0; i < 7; ++i)
    checkInput(P, m_arm[i] > 0, "masses.arm", "masses must be positive");
  for (std::size_t i = 0; i < 6; ++i)
    checkInput(P, m_leg[i] > 0, "masses.leg", "masses must be positive");
  double finger_sum = 0;
  for (double f : fingers) {
    checkInput(P, f > 0, "masses.fingers", "masses must be positive");
    finger_sum += f;
  }
  const double hand_mass = P.positive("masses.hand_link_with_fingers", "kg", 100);
  checkInput(P, std::abs(hand_mass - (m_arm[6] + finger_sum)) < 1e-9,
             "masses.hand_link_with_fingers",
             "must equal masses.arm[6] + the finger masses = " + num(m_arm[6] + finger_sum));
  m_arm[6] = hand_mass;

  // ---- shapes (right side and centre)
  const Shapes S(P);
  std::map<std::string, TriangleMesh> mesh;
  mesh["BODY"] = S.body();
  mesh["CHEST_LINK0"] = S.cylinder("shapes.CHEST_LINK0", Axis::Z, "z_range");
  mesh["CHEST_LINK1"] = S.chest(shoulder);
  mesh["HEAD_LINK0"] = S.cylinder("shapes.HEAD_LINK0", Axis::Z, "z_range");
  const double head_top = P.positive("shapes.HEAD_LINK1.top", "m", 1);
  {
    const double height = P.positive("whole_body.height", "m", 5);
    const double expect =
        height - (m.thigh_length + m.shank_length + m.ankle_height) - chest.z() - head.z();
    checkInput(P, std::abs(head_top - expect) < 1e-9, "shapes.HEAD_LINK1.top",
               "must equal whole_body.height - leg length - chest and head joint heights = " +
                   num(expect));
    const auto rows = P.rows("shapes.HEAD_LINK1.sections", "m", 5, 2);
    checkInput(P, rows.back()[0] == head_top, "shapes.HEAD_LINK1.sections",
               "the last section must be at the head top " + num(head_top));
  }
  mesh["HEAD_LINK1"] = S.roundedStack("shapes.HEAD_LINK1.sections");
  mesh["RLEG_LINK0"] = S.cylinder("shapes.leg.LINK0", Axis::Z, "z_range");
  mesh["RLEG_LINK1"] = S.cylinder("shapes.leg.LINK1", Axis::X, "x_range");
  mesh["RLEG_LINK2"] = S.thigh(m.thigh_length);
  mesh["RLEG_LINK3"] = S.shank(m.shank_outline);
  mesh["RLEG_LINK4"] = S.cylinder("shapes.leg.LINK4", Axis::X, "x_range");
  mesh["RLEG_LINK5"] = S.foot(m.toe, m.heel, m.ankle_height, m.sole_width);
  mesh["RARM_LINK0"] = S.cylinder("shapes.arm.LINK0", Axis::Y, "y_range");
  mesh["RARM_LINK1"] = S.cylinder("shapes.arm.LINK1", Axis::X, "x_range");
  mesh["RARM_LINK2"] = S.circleStack("shapes.arm.LINK2");
  mesh["RARM_LINK3"] = S.cylinder("shapes.arm.LINK3", Axis::Y, "y_range");
  mesh["RARM_LINK4"] =
      S.circleStack("shapes.arm.LINK4", wrist_yaw);  // sections are below the elbow
  mesh["RARM_LINK5"] = S.cylinder("shapes.arm.LINK5", Axis::Y, "y_range");
  mesh["RARM_LINK6"] = S.roundedStack("shapes.arm.LINK6.sections");
  for (int i = 0; i < 7; ++i) {
    if (i < 6)
      mesh["LLEG_LINK" + std::to_string(i)] =
          clearstep::scaled(mesh["RLEG_LINK" + std::to_string(i)], {1, -1, 1});
    mesh["LARM_LINK" + std::to_string(i)] =
        clearstep::scaled(mesh["RARM_LINK" + std::to_string(i)], {1, -1, 1});
  }

  // ---- links, in tree order
  auto addLink = [&](const std::string& name, double mass) {
    LinkSpec l;
    l.name = name;
    l.mass = mass;
    l.mesh = mesh.at(name);
    quantize(l.mesh);
    m.links.push_back(std::move(l));
  };
  auto limitsOf = [&](const std::string& base, bool left, const std::string& unit) {
    auto [lo, hi] = P.range(base + ".limits", unit);
    if (left && P.flag(base + ".mirror_limits_for_left"))
      std::tie(lo, hi) = std::make_pair(-hi, -lo);
    return unit == "deg" ? std::make_pair(deg(lo), deg(hi)) : std::make_pair(lo, hi);
  };
  auto axisOf = [&](const std::string& base) {
    const std::string a = P.text(base + ".axis");
    if (a != "x" && a != "y" && a != "z") P.fail(base + ".axis", "must be \"x\", \"y\" or \"z\"");
    return a[0];
  };
  auto addJoint = [&](const std::string& name, const std::string& parent, const std::string& child,
                      const Vector3d& xyz, const std::string& base, bool left, double half_sitting,
                      const std::string& unit = "deg") {
    JointSpec j;
    j.name = name;
    j.parent = parent;
    j.child = child;
    j.xyz = xyz;
    j.axis = axisOf(base);
    std::tie(j.lower, j.upper) = limitsOf(base, left, unit);
    j.velocity = P.positive(base + ".velocity_limit", "rad/s", 100);
    j.effort = P.positive(base + ".effort_limit", "N m", 10000);
    j.half_sitting = half_sitting;
    if (half_sitting < j.lower || half_sitting > j.upper)
      P.fail(base + ".limits", "joint " + name + ": half-sitting " + num(half_sitting) +
                                   " rad is outside the limits");
    m.joints.push_back(j);
  };

  addLink("BODY", m_body);
  const std::vector<double> leg_hs = P.numbers("legs.half_sitting", "deg", 6);
  const char* leg_keys[6] = {"hip_yaw", "hip_roll",    "hip_pitch",
                             "knee",    "ankle_pitch", "ankle_roll"};
  for (const bool left : {false, true}) {
    const std::string side = left ? "LLEG" : "RLEG";
    const double s = left ? -1 : 1;
    for (int i = 0; i < 6; ++i) {
      const std::string base = std::string("legs.joints.") + leg_keys[i];
      const std::string suffix = P.text(base + ".joint");
      if (suffix != "JOINT" + std::to_string(i))
        P.fail(base + ".joint", "must be \"JOINT" + std::to_string(i) + "\"");
      Vector3d xyz = Vector3d::Zero();
      if (i == 0) xyz = Vector3d(hip.x(), s * hip.y(), hip.z());
      if (i == 3) xyz = Vector3d(0, -s * knee_y, -m.thigh_length);
      if (i == 4) xyz = Vector3d(0, 0, -m.shank_length);
      const std::string parent = i == 0 ? "BODY" : side + "_LINK" + std::to_string(i - 1);
      addLink(side + "_LINK" + std::to_string(i), m_leg[static_cast<std::size_t>(i)]);
      addJoint(side + "_" + suffix, parent, side + "_LINK" + std::to_string(i), xyz, base, left,
               deg(leg_hs[static_cast<std::size_t>(i)]));
    }
  }
  addLink("CHEST_LINK0", m_c0);
  addJoint(P.text("upper_body.joints.chest_yaw.joint"), "BODY", "CHEST_LINK0", chest,
           "upper_body.joints.chest_yaw", false, 0);
  addLink("CHEST_LINK1", m_c1);
  addJoint(P.text("upper_body.joints.chest_pitch.joint"), "CHEST_LINK0", "CHEST_LINK1",
           Vector3d::Zero(), "upper_body.joints.chest_pitch", false, 0);
  addLink("HEAD_LINK0", m_h0);
  addJoint(P.text("upper_body.joints.head_yaw.joint"), "CHEST_LINK1", "HEAD_LINK0", head,
           "upper_body.joints.head_yaw", false, 0);
  addLink("HEAD_LINK1", m_h1);
  addJoint(P.text("upper_body.joints.head_pitch.joint"), "HEAD_LINK0", "HEAD_LINK1",
           Vector3d::Zero(), "upper_body.joints.head_pitch", false, 0);
  const std::vector<double> arm_hs = P.numbers("upper_body.arm_half_sitting", "deg", 6);
  const double hand_hs = P.number("upper_body.hand_half_sitting", "rad");
  const char* arm_keys[7] = {"shoulder_pitch", "shoulder_roll", "shoulder_yaw", "elbow",
                             "wrist_yaw",      "wrist_pitch",   "hand"};
  for (const bool left : {false, true}) {
    const std::string side = left ? "LARM" : "RARM";
    const double s = left ? -1 : 1;
    for (int i = 0; i < 7; ++i) {
      const std::string base = std::string("upper_body.joints.") + arm_keys[i];
      const std::string suffix = P.text(base + ".joint");
      if (suffix != "JOINT" + std::to_string(i))
        P.fail(base + ".joint", "must be \"JOINT" + std::to_string(i) + "\"");
      Vector3d xyz = Vector3d::Zero();
      if (i == 0) xyz = Vector3d(shoulder.x(), s * shoulder.y(), shoulder.z());
      if (i == 3) xyz = Vector3d(0, 0, -upper_arm);
      if (i == 4) xyz = Vector3d(0, 0, -wrist_yaw);
      if (i == 5) xyz = Vector3d(0, 0, -(forearm - wrist_yaw));
      if (i == 6) xyz = Vector3d(0, 0, -hand_offset);
      double hs = i < 6 ? deg(arm_hs[static_cast<std::size_t>(i)]) : hand_hs;
      if (left && i == 1) hs = -hs;  // the left arm mirrors the roll
      const std::string parent = i == 0 ? "CHEST_LINK1" : side + "_LINK" + std::to_string(i - 1);
      addLink(side + "_LINK" + std::to_string(i), m_arm[static_cast<std::size_t>(i)]);
      addJoint(side + "_" + suffix, parent, side + "_LINK" + std::to_string(i), xyz, base, left, hs,
               i == 6 ? "rad" : "deg");
    }
  }

  // ---- mass properties and mesh checks
  for (LinkSpec& l : m.links) {
    l.topology = clearstep::analyzeTopology(l.mesh);
    const std::size_t n = l.mesh.triangles.size();
    if (!l.topology.consistentlyOriented() || l.topology.degenerate_triangles > 0 || n < 200 ||
        n > 5000)
      throw InternalError(std::string(kTool) + ": the mesh of " + l.name +
                          " fails its checks: " + std::to_string(n) + " triangles, " +
                          std::to_string(l.topology.boundary_edges) + " boundary, " +
                          std::to_string(l.topology.nonmanifold_edges) + " non-manifold, " +
                          std::to_string(l.topology.misoriented_edges) + " misoriented edges, " +
                          std::to_string(l.topology.degenerate_triangles) +
                          " degenerate triangles");
    l.inertial = clearstep::uniformMassProperties(l.mesh, l.mass);
  }
  check(m, m.links.size() == 31 && m.joints.size() == 30, "31 links and 30 revolute joints");

  // ---- derived-value checks
  double total = 0, legs = 0;
  for (const LinkSpec& l : m.links) {
    total += l.mass;
    if (l.name.find("LEG_") != std::string::npos) legs += l.mass;
  }
  const double listed = P.positive("whole_body.link_mass_total", "kg", 1000);
  checkInput(P, std::abs(total - listed) < 0.01, "whole_body.link_mass_total",
             "is " + num(listed) + " kg but the link masses sum to " + num(total) + " kg");
  const double share = 100 * (total - legs) / total;
  const double listed_share = P.positive("whole_body.mass_share_outside_legs", "%", 100);
  checkInput(P, std::abs(share - listed_share) < 0.05, "whole_body.mass_share_outside_legs",
             "is " + num(listed_share) + " % but the masses give " + sig(share, 4) + " %");
  m.checks.push_back("total mass " + sig(total, 6) + " kg (listed " + num(listed) +
                     " kg); share outside the legs " + sig(share, 4) + " % (listed " +
                     num(listed_share) + " %)");
  checkInput(P, std::abs(-hip.y() + knee_y - 0.5 * step_width) < 1e-9, "legs.knee_lateral_offset",
             "hip y " + num(-hip.y()) + " + knee offset " + num(knee_y) +
                 " must equal half the step width " + num(0.5 * step_width));
  m.checks.push_back("feet at y = +-" + num(-hip.y() + knee_y) + " m: half the step width " +
                     num(step_width) + " m");

  // Half-sitting: waist height from the leg angles, soles flat on the floor.
  m.waist_height = P.positive("legs.half_sitting_waist_height", "m", 5);
  {
    const double hp = deg(leg_hs[2]), kn = deg(leg_hs[3]);
    const double computed =
        m.thigh_length * std::cos(hp) + m.shank_length * std::cos(hp + kn) + m.ankle_height;
    checkInput(P, std::abs(computed - m.waist_height) < 1e-6, "legs.half_sitting_waist_height",
               "is " + num(m.waist_height) + " m but the leg angles give " + num(computed) + " m");
    m.checks.push_back("half-sitting waist height " + num(m.waist_height) +
                       " m = thigh cos(hip pitch) + shank cos(hip pitch + knee) + ankle height = " +
                       sig(computed, 9) + " m");
  }
  std::map<std::string, double> hs;
  for (const JointSpec& j : m.joints) hs[j.name] = j.half_sitting;
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.translation().z() = m.waist_height;
  const auto X_hs = linkPoses(m, X_WB, hs);
  for (const char* foot : {"RLEG_LINK5", "LLEG_LINK5"}) {
    const Eigen::Isometry3d X_WS = X_hs.at(foot) * Eigen::Translation3d(0, 0, -m.ankle_height);
    const double y_expect = (foot[0] == 'R' ? -1 : 1) * 0.5 * step_width;
    const double tilt = Eigen::AngleAxisd(X_WS.linear()).angle();
    check(m,
          std::abs(X_WS.translation().z()) < 1e-6 &&
              std::abs(X_WS.translation().y() - y_expect) < 1e-9 && tilt < 1e-9,
          std::string("half-sitting ") + foot + " sole at z = " + sig(X_WS.translation().z(), 3) +
              " m, y = " + num(y_expect) + " m, flat");
  }
  // Zero posture: overall dimensions against the stated height, width and depth.
  {
    const auto X0 = linkPoses(m, Eigen::Isometry3d::Identity(), {});
    Eigen::AlignedBox3d box;
    for (const LinkSpec& l : m.links) box.extend(clearstep::boundingBox(l.mesh, X0.at(l.name)));
    const Vector3d size = box.sizes();
    const double height = P.positive("whole_body.height", "m", 5),
                 width = P.positive("whole_body.width", "m", 5);
    const double depth = P.positive("whole_body.depth", "m", 5);
    check(m, std::abs(size.z() - height) < 1e-6,
          "zero-posture height " + sig(size.z(), 6) + " m (stated " + num(height) + " m)");
    check(m, std::abs(size.y() - width) < 0.002,
          "zero-posture width " + sig(size.y(), 6) + " m (stated " + num(width) + " m)");
    check(m, std::abs(size.x() - depth) < 0.002,
          "zero-posture depth " + sig(size.x(), 6) + " m (stated " + num(depth) + " m)");
  }
  return m;
}

// ------------------------------------------------------------------------------------------
// Output

void writeText(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw InputError(std::string(kTool) + ": cannot write " + path.string());
  out << text;
  if (!out) throw InputError(std::string(kTool) + ": writing " + path.string() + " failed");
}

std::string urdf(const Model& m) {
  std::ostringstream s;
  s << "<?xml version=\"1.0\"?>\n";
  s << "<!-- Generated by clearstep_make_hrp2 from hrp2_parameters.json: do not edit, regenerate\n";
  s << "     (see README.md). HRP-2-dimensioned model; link shapes and inertias are clearstep's. "
       "-->\n";
  s << "<robot name=\"" << m.robot << "\">\n";
  s << "  <material name=\"clearstep_grey\">\n    <color rgba=\"0.7 0.7 0.72 1\"/>\n  "
       "</material>\n";
  for (const LinkSpec& l : m.links) {
    const auto& I = l.inertial.I_Cm_G;
    Vector3d com = l.inertial.p_GCm;
    for (int i = 0; i < 3; ++i) com[i] = std::round(com[i] * 1e9) / 1e9;
    s << "  <link name=\"" << l.name << "\">\n";
    s << "    <inertial>\n";
    s << "      <origin xyz=\"" << vec3(com) << "\" rpy=\"0 0 0\"/>\n";
    s << "      <mass value=\"" << num(l.mass) << "\"/>\n";
    s << "      <inertia ixx=\"" << sig(I(0, 0), 9) << "\" ixy=\"" << sig(I(0, 1), 9) << "\" ixz=\""
      << sig(I(0, 2), 9) << "\" iyy=\"" << sig(I(1, 1), 9) << "\" iyz=\"" << sig(I(1, 2), 9)
      << "\" izz=\"" << sig(I(2, 2), 9) << "\"/>\n";
    s << "    </inertial>\n";
    s << "    <visual>\n      <origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>\n";
    s << "      <geometry>\n        <mesh filename=\"meshes/" << l.name
      << ".dae\"/>\n      </geometry>\n";
    s << "      <material name=\"clearstep_grey\"/>\n    </visual>\n";
    s << "    <collision>\n      <origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>\n";
    s << "      <geometry>\n        <mesh filename=\"meshes/" << l.name
      << ".stl\"/>\n      </geometry>\n";
    s << "    </collision>\n";
    s << "  </link>\n";
  }
  for (const JointSpec& j : m.joints) {
    const Vector3d a = axisVector(j.axis);
    s << "  <joint name=\"" << j.name << "\" type=\"revolute\">\n";
    s << "    <parent link=\"" << j.parent << "\"/>\n";
    s << "    <child link=\"" << j.child << "\"/>\n";
    s << "    <origin xyz=\"" << vec3(j.xyz) << "\" rpy=\"0 0 0\"/>\n";
    s << "    <axis xyz=\"" << vec3(a) << "\"/>\n";
    s << "    <limit lower=\"" << num(j.lower) << "\" upper=\"" << num(j.upper) << "\" velocity=\""
      << num(j.velocity) << "\" effort=\"" << num(j.effort) << "\"/>\n";
    s << "  </joint>\n";
  }
  s << "</robot>\n";
  return s.str();
}

json point2(const Vector2d& p) { return json::array({p.x(), p.y()}); }

json profile(const Model& m) {
  json j;
  j["schema"] = "clearstep-profile/1";
  j["robot"] = m.robot;
  j["waist_link"] = "BODY";
  json legs;
  for (const char* side : {"right", "left"}) {
    const std::string pre = std::string(side) == "right" ? "RLEG" : "LLEG";
    json leg;
    json names = json::array();
    for (int i = 0; i < 6; ++i) names.push_back(pre + "_JOINT" + std::to_string(i));
    leg["joints"] = names;
    leg["thigh_link"] = pre + "_LINK2";
    leg["shank_link"] = pre + "_LINK3";
    leg["foot_link"] = pre + "_LINK5";
    leg["sole"] = {{"xyz", json::array({0.0, 0.0, -m.ankle_height})},
                   {"rpy", json::array({0.0, 0.0, 0.0})}};
    legs[side] = leg;
  }
  j["legs"] = legs;
  j["foot"] = {{"toe_length", m.toe},
               {"heel_length", m.heel},
               {"ankle_height", m.ankle_height},
               {"sole_width", m.sole_width}};
  json outline;
  outline["thigh"] = json::array({point2({0, 0}), point2({0, -m.thigh_length})});
  json shank = json::array();
  for (const Vector2d& p : m.shank_outline) shank.push_back(point2(p));
  outline["shank"] = shank;
  outline["foot"] = json::array(
      {point2({0, 0}), point2({m.toe, -m.ankle_height}), point2({-m.heel, -m.ankle_height})});
  j["sagittal_outline"] = outline;
  json posture;
  posture["waist_height"] = m.waist_height;
  json angles;
  for (const JointSpec& jt : m.joints)
    angles[jt.name] = std::stod(sig(jt.half_sitting * 180.0 / kPi, 15));
  posture["joints_deg"] = angles;
  j["standing_posture"] = posture;
  json upper = json::array();
  for (const JointSpec& jt : m.joints)
    if (jt.name.rfind("CHEST_", 0) == 0 || jt.name.find("ARM_") != std::string::npos)
      upper.push_back(jt.name);
  j["upper_body_joints"] = upper;
  json excl = json::array();
  for (const JointSpec& jt : m.joints)
    excl.push_back(
        {{"pair", json::array({jt.parent, jt.child})}, {"reason", "adjacent: joint " + jt.name}});
  j["self_collision_exclusions"] = excl;
  return j;
}

std::string mdEscape(std::string s) {
  std::string out;
  for (char c : s) {
    if (c == '|')
      out += "\\|";
    else
      out += c;
  }
  return out;
}

std::string readme(const Model& m, const Params& P, const std::string& params_name) {
  std::ostringstream s;
  s << "# HRP-2 model for clearstep (generated)\n\n";
  s << "<!-- Generated by clearstep_make_hrp2 from " << params_name
    << ": do not edit, edit the parameter file and regenerate. -->\n\n";
  s << "HRP-2's official model (OpenHRP VRML `hrp2_14`) is licensed and not public. This is "
       "clearstep's own\n"
       "HRP-2-dimensioned model: the kinematics, joint limits and link masses are HRP-2's as "
       "published in public\n"
       "sources; the link shapes, and therefore the link centres of mass and inertias, are ours, "
       "made to those\n"
       "dimensions. Every number comes from `"
    << params_name
    << "`, where each carries its unit, source and status:\n\n"
       "- **stated**: found in a public source;\n- **derived**: computed from stated values;\n"
       "- **assumed**: clearstep's choice where no public source exists.\n\n";
  s << "## Files\n\n"
       "| file | content |\n|---|---|\n"
       "| `hrp2.urdf` | robot `"
    << m.robot << "`: " << m.links.size() << " links, " << m.joints.size()
    << " revolute joints; visual meshes COLLADA, collision meshes STL |\n"
       "| `meshes/<LINK>.dae` | link mesh, COLLADA 1.4.1, `Z_UP`, metres, in the link frame |\n"
       "| `meshes/<LINK>.stl` | the same mesh, binary STL (single precision) |\n"
       "| `hrp2_profile.json` | what clearstep needs beyond the URDF (format below) |\n"
       "| `"
    << params_name
    << "` | the one parameter file (input) |\n"
       "| `README.md` | this file (generated) |\n\n";
  s << "## Regenerating\n\n"
       "```\nclearstep_make_hrp2 --params meshes/hrp2/"
    << params_name
    << " --out meshes/hrp2\n```\n\n"
       "The output is deterministic (byte-identical on every run). The test "
       "`Hrp2Generated.FilesMatchGenerator`\n"
       "(tests/geometry/test_hrp2_generated.cpp) regenerates the model into a temporary directory "
       "and fails,\n"
       "naming the file, when a committed file differs. The generator refuses bad parameters with "
       "a message\n"
       "naming the field, and checks its own output (below).\n\n";

  for (const std::string status : {"stated", "derived", "assumed"}) {
    const std::string title = status == "stated" ? "Stated: HRP-2's published numbers"
                              : status == "derived"
                                  ? "Derived: computed from stated numbers"
                                  : "Assumed: clearstep's choices (no public source)";
    s << "## " << title
      << "\n\n| parameter | value | unit | source | note |\n|---|---|---|---|---|\n";
    for (const ParamRow& r : P.provenance())
      if (r.status == status)
        s << "| `" << r.path << "` | " << r.value << " | " << r.unit << " | " << r.source << " | "
          << mdEscape(r.note) << " |\n";
    s << "\n";
  }
  s << "Also assumed: " << mdEscape(P.text("inertia.density_model"))
    << ". The velocity and effort limits are placeholders for the URDF, not HRP-2 data.\n\n";
  s << "Sources:\n\n";
  for (const auto& [key, value] : P.root()["sources"].items())
    s << "- [" << key << "] " << value.get<std::string>() << "\n";
  s << "\n";

  s << "## Kinematic tree\n\nAll joint frames are parallel to the waist frame at zero posture (x "
       "forward, y left, z up);\n"
       "the child link frame is the joint frame. Limits in degrees (the hands in radians).\n\n"
       "| joint | parent | child | origin in parent (m) | axis | limits | half-sitting "
       "|\n|---|---|---|---|---|---|---|\n";
  for (const JointSpec& j : m.joints) {
    const bool hand = j.name.find("JOINT6") != std::string::npos;
    const double f = hand ? 1.0 : 180.0 / kPi;
    s << "| " << j.name << " | " << j.parent << " | " << j.child << " | (" << num(j.xyz.x()) << ", "
      << num(j.xyz.y()) << ", " << num(j.xyz.z()) << ") | " << j.axis << " | "
      << sig(j.lower * f, 6) << " ... " << sig(j.upper * f, 6) << (hand ? " rad" : "") << " | "
      << sig(j.half_sitting * f, 6) << (hand ? " rad" : "") << " |\n";
  }
  s << "\n## Links\n\nMass stated [M] (the hand link carries the finger masses, derived); volume, "
       "centre of mass and\n"
       "inertia from the mesh at uniform density (assumed). `hash` is `meshHash()` of the mesh as "
       "generated\n"
       "(the COLLADA file holds these doubles exactly; the STL file rounds them to single "
       "precision).\n\n"
       "| link | mass (kg) | triangles | volume (m^3) | CoM in link frame (m) | hash "
       "|\n|---|---|---|---|---|---|\n";
  for (const LinkSpec& l : m.links) {
    const Vector3d c = l.inertial.p_GCm;
    s << "| " << l.name << " | " << num(l.mass) << " | " << l.mesh.triangles.size() << " | "
      << sig(l.inertial.volume, 6) << " | (" << sig(c.x(), 4) << ", " << sig(c.y(), 4) << ", "
      << sig(c.z(), 4) << ") | `" << clearstep::meshHash(l.mesh) << "` |\n";
  }
  s << "\n## Checks done by the generator\n\n";
  for (const std::string& c : m.checks) s << "- " << c << "\n";
  s << "\nEvery mesh is closed, consistently oriented (outward), has no degenerate triangle and "
       "has 200 to 5000\n"
       "triangles. The tests also check >= 10 mm clearance between every non-adjacent pair of "
       "links at\n"
       "half-sitting and for the legs over a grid of the step-over range, and that the shank "
       "mesh's x-z\n"
       "silhouette is exactly `sagittal_outline.shank`.\n\n";

  s << "## Link shapes\n\n";
  s << "Closed triangle meshes lofted from cross-sections (bevelled extrusions, rounded\n";
  s << "rectangles, circles), one mesh per link in the link frame; the left side mirrors the "
       "right\n";
  s << "in y. Where a part turns about a joint axis relative to a non-adjacent link, it is made\n";
  s << "rotation-invariant about that axis or kept inside a safe radius:\n\n";
  s << "- the thigh's hip end is a circle about the hip pitch axis and the hip-roll link a drum "
       "on\n";
  s << "  the roll axis; the waist's underside is chamfered clear of the thigh swept over hip "
       "pitch\n";
  s << "  -125...42 deg and hip roll +-20 deg, and clear of the rear foot over the step-over "
       "range;\n";
  s << "- the shank is an extrusion of the published sagittal outline (its x-z silhouette is "
       "exactly\n";
  s << "  `sagittal_outline.shank`), so the planner's 2D check and the 3D check see the same "
       "shank;\n";
  s << "  its lowest edge keeps 0.062 m from the ankle, and the foot's ankle housing stays "
       "within\n";
  s << "  0.046 m of the ankle point, so the foot clears the shank over all ankle pitch and "
       "roll;\n";
  s << "- the chest's underside is an arc about the chest pitch axis with tangent chamfers: "
       "chest\n";
  s << "  pitch -5...30 deg (of its -5...60 deg range) and any chest yaw keep it clear of the "
       "waist.\n";
  s << "- the hip-yaw housing (LINK0 of each leg) lies inside the waist, out of the thigh's "
       "way.\n\n";
  s << "Not clear by 10 mm (single-joint sweeps from half-sitting with the parameters as\n";
  s << "committed; the verifier reports such contacts): the two feet meet under large hip yaw or\n";
  s << "roll (as on the real robot); elbow flexion beyond about 100 deg brings the forearm "
       "within\n";
  s << "10 mm of the upper arm (contact beyond about 107 deg); chest pitch beyond about 34 deg\n";
  s << "brings the chest within 10 mm of the waist (contact at 40 deg); shoulder roll +10 deg\n";
  s << "(inwards) brings the hand to about 6 mm from the thigh.\n\n";
  s << "## Profile format (`hrp2_profile.json`)\n\n"
       "A JSON object read by `clearstep::loadProfile()`; lengths in metres, frames as in the "
       "URDF.\n\n"
       "| field | meaning |\n|---|---|\n"
       "| `schema` | `\"clearstep-profile/1\"` |\n"
       "| `robot` | the URDF robot name; must match the model |\n"
       "| `waist_link` | the floating base link |\n"
       "| `legs.right`, `legs.left` | `joints`: the six leg joints from the waist to the foot (hip "
       "yaw, hip roll, hip pitch, knee, ankle pitch, ankle roll); `thigh_link`, `shank_link`, "
       "`foot_link`; `sole`: the sole frame in the foot link frame, `xyz` (m) and `rpy` (rad), "
       "origin on the sole plane below the ankle, x forward, z up |\n"
       "| `foot` | `toe_length` d1 and `heel_length` d2 (ankle to toe / heel along x), "
       "`ankle_height` h_f (ankle above the sole plane), `sole_width` (along y) |\n"
       "| `sagittal_outline.thigh` | the thigh segment, hip point then knee point, (x, z) in the "
       "hip-pitch frame |\n"
       "| `sagittal_outline.shank` | the shank polygon, (x, z) in the knee frame |\n"
       "| `sagittal_outline.foot` | the foot triangle ankle, toe, heel, (x, z) in the ankle frame "
       "|\n"
       "| `standing_posture` | `waist_height`: waist origin above the floor (m); `joints_deg`: "
       "joint positions in degrees (joints not listed are 0) |\n"
       "| `upper_body_joints` | the joints used for balance (chest and arms; the head is kept "
       "fixed) |\n"
       "| `self_collision_exclusions` | pairs of links never checked against each other, each "
       "`{\"pair\": [a, b], \"reason\": ...}`; here exactly the parent-child pairs of the tree |\n";
  return s.str();
}

int run(int argc, char** argv) {
  std::string params_path, out_dir;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if ((a == "--params" || a == "--out") && i + 1 < argc) {
      (a == "--params" ? params_path : out_dir) = argv[++i];
    } else if (a == "--help" || a == "-h") {
      std::cout << "usage: " << kTool << " --params hrp2_parameters.json --out DIR\n";
      return 0;
    } else {
      std::cerr << kTool << ": unexpected argument '" << a << "'\nusage: " << kTool
                << " --params hrp2_parameters.json --out DIR\n";
      return 2;
    }
  }
  if (params_path.empty() || out_dir.empty()) {
    std::cerr << "usage: " << kTool << " --params hrp2_parameters.json --out DIR\n";
    return 2;
  }
  std::ifstream in(params_path, std::ios::binary);
  if (!in) throw InputError(std::string(kTool) + ": cannot read the parameter file " + params_path);
  json root;
  try {
    root = json::parse(in);
  } catch (const json::parse_error& e) {
    throw InputError(std::string(kTool) + ": " + params_path + " is not valid JSON: " + e.what());
  }
  const Params P(std::move(root), params_path);
  const Model m = buildModel(P);

  const fs::path out(out_dir);
  std::error_code ec;
  fs::create_directories(out / "meshes", ec);
  if (ec)
    throw InputError(std::string(kTool) + ": cannot create " + (out / "meshes").string() + ": " +
                     ec.message());
  for (const LinkSpec& l : m.links) {
    clearstep::writeCollada(l.mesh, (out / "meshes" / (l.name + ".dae")).string(), l.name);
    clearstep::writeStl(l.mesh, (out / "meshes" / (l.name + ".stl")).string(), l.name);
  }
  writeText(out / "hrp2.urdf", urdf(m));
  writeText(out / "hrp2_profile.json", profile(m).dump(2) + "\n");
  writeText(out / "README.md", readme(m, P, fs::path(params_path).filename().string()));
  std::cout << kTool << ": wrote " << m.links.size() << " links (" << 2 * m.links.size()
            << " mesh files), hrp2.urdf, hrp2_profile.json and README.md to " << out.string()
            << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const InputError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 4;
  }
}
