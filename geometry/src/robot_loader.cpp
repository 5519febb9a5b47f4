// URDF loading through urdfdom; urdfdom, tinyxml and console_bridge types stay in this file.
#include <clearstep/geometry/robot_loader.h>

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>
#include <stdexcept>

namespace clearstep {

namespace {

namespace fs = std::filesystem;

/** Collects urdfdom's console_bridge messages while a parse runs, so that they can be put into
 *  the exception instead of being printed. console_bridge's handler is global: serialise. */
class CapturingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR)
      messages.push_back(text);
    else if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN)
      warnings.push_back(text);
  }
  std::vector<std::string> messages;  ///< errors
  std::vector<std::string> warnings;
};

std::mutex& parseMutex() {
  static std::mutex m;
  return m;
}

struct Context {
  std::string label;  // the URDF file (or label) for messages
  fs::path base_dir;
  const RobotLoadOptions& options;
  std::vector<fs::path> roots;  // canonical
  std::map<std::string, fs::path> packages;
  std::vector<std::string> warnings;
  std::map<std::string, std::shared_ptr<const TriangleMesh>> cache;
};

[[noreturn]] void fail(const Context& ctx, const std::string& what) {
  throw std::runtime_error("loadRobot(): " + ctx.label + ": " + what);
}

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

/** urdfdom 3.0 passes some error messages that quote the URDF's own text to printf as the
 *  format: `logError(e.what())` for a malformed <origin> xyz/rpy or <box size>, a stringstream
 *  with the value for a bad sphere/cylinder radius or length and a bad mass value, and the
 *  material name with its rgba (urdf_parser/src/pose.cpp, link.cpp). A '%' in one of those
 *  attributes is undefined behaviour there (the fuzzer crashed vfprintf with "%0.1"; "%n"
 *  writes through a garbage pointer). So those attributes are refused before urdfdom parses.
 *  They are numbers (a '%' makes them invalid anyway) except the material name. The document
 *  is parsed with urdfdom's own tinyxml, so it sees the same values (entities such as &#37;
 *  decoded); a document tinyxml cannot parse is left to urdfdom to report. */
void refuseFormatDirectives(const Context& ctx, const std::string& xml) {
  static const std::set<std::string> numeric = {"xyz",    "rpy",    "size", "rgba",
                                                "radius", "length", "value"};
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  if (doc.Error()) return;
  // Iterative pre-order walk: a deeply nested document must not overflow the stack here.
  const TiXmlNode* node = doc.FirstChildElement();
  while (node) {
    if (const TiXmlElement* e = node->ToElement())
      for (const TiXmlAttribute* a = e->FirstAttribute(); a; a = a->Next()) {
        const std::string value = a->ValueStr();
        if (value.find('%') == std::string::npos) continue;
        if (!numeric.count(a->NameTStr()) &&
            !(e->ValueStr() == "material" && a->NameTStr() == "name"))
          continue;
        std::string shown = value.size() > 60 ? value.substr(0, 60) + "..." : value;
        fail(ctx, "line " + std::to_string(e->Row()) + ": <" + e->ValueStr() + " " + a->NameTStr() +
                      "=\"" + shown +
                      "\">: '%' is not accepted in this attribute (urdfdom 3.0 would print it "
                      "as a printf format, which can crash)");
      }
    if (node->FirstChild()) {
      node = node->FirstChild();
      continue;
    }
    while (node && !node->NextSibling()) node = node->Parent();
    if (node) node = node->NextSibling();
  }
}

Eigen::Isometry3d toIsometry(const Context& ctx, const urdf::Pose& p, const std::string& where) {
  const double vals[7] = {p.position.x, p.position.y, p.position.z, p.rotation.x,
                          p.rotation.y, p.rotation.z, p.rotation.w};
  for (double v : vals)
    if (!std::isfinite(v)) fail(ctx, where + ": <origin> has a non-finite value " + fmt(v));
  Eigen::Quaterniond q(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z);
  if (q.norm() < 1e-12) fail(ctx, where + ": <origin> has a zero rotation");
  q.normalize();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = q.toRotationMatrix();
  X.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return X;
}

bool isInside(const fs::path& p, const fs::path& root) {
  auto pi = p.begin();
  for (auto ri = root.begin(); ri != root.end(); ++ri, ++pi) {
    if (ri->empty()) continue;  // trailing separator
    if (pi == p.end() || *pi != *ri) return false;
  }
  return true;
}

fs::path canonicalOrEmpty(const fs::path& p) {
  std::error_code ec;
  fs::path c = fs::canonical(p, ec);
  return ec ? fs::path() : c;
}

/** Resolves a URDF mesh filename to a canonical path inside a root. */
fs::path resolveMesh(Context& ctx, const std::string& uri, const std::string& where) {
  fs::path raw;
  const std::string pkg_prefix = "package://", file_prefix = "file://";
  if (uri.rfind(pkg_prefix, 0) == 0) {
    const std::string rest = uri.substr(pkg_prefix.size());
    const auto slash = rest.find('/');
    const std::string name = rest.substr(0, slash);
    if (name.empty()) fail(ctx, where + ": mesh '" + uri + "' has an empty package name");
    auto it = ctx.packages.find(name);
    if (it == ctx.packages.end())
      fail(ctx, where + ": mesh '" + uri + "' names package '" + name +
                    "', which is not known (give --package " + name + "=DIR)");
    raw = it->second / (slash == std::string::npos ? std::string() : rest.substr(slash + 1));
  } else if (uri.rfind(file_prefix, 0) == 0) {
    raw = uri.substr(file_prefix.size());
    if (!raw.is_absolute()) raw = ctx.base_dir / raw;
  } else if (uri.find("://") != std::string::npos) {
    fail(ctx, where + ": mesh '" + uri + "' uses an unsupported URI scheme");
  } else {
    raw = fs::path(uri).is_absolute() ? fs::path(uri) : ctx.base_dir / uri;
  }
  const fs::path canon = canonicalOrEmpty(raw);
  if (canon.empty())
    fail(ctx, where + ": mesh '" + uri + "' not found (looked for " + raw.string() + ")");
  for (const fs::path& root : ctx.roots)
    if (isInside(canon, root)) return canon;
  std::string roots;
  for (const fs::path& r : ctx.roots) roots += (roots.empty() ? "" : ", ") + r.string();
  fail(ctx, where + ": mesh '" + uri + "' resolves to " + canon.string() +
                ", outside the allowed roots (" + roots + "); add a --package or search root");
}

std::shared_ptr<const TriangleMesh> meshFor(Context& ctx, const urdf::Geometry& geom,
                                            const std::string& where, std::string& source) {
  switch (geom.type) {
    case urdf::Geometry::BOX: {
      const auto& b = static_cast<const urdf::Box&>(geom);
      const Eigen::Vector3d size(b.dim.x, b.dim.y, b.dim.z);
      if (!size.allFinite() || (size.array() <= 0).any())
        fail(ctx, where + ": <box size> must be positive and finite");
      source = "box";
      return std::make_shared<const TriangleMesh>(makeBox(size));
    }
    case urdf::Geometry::CYLINDER: {
      const auto& c = static_cast<const urdf::Cylinder&>(geom);
      if (!(c.radius > 0) || !(c.length > 0) || !std::isfinite(c.radius) ||
          !std::isfinite(c.length))
        fail(ctx, where + ": <cylinder> radius and length must be positive and finite");
      source = "cylinder";
      return std::make_shared<const TriangleMesh>(makeCylinder(c.radius, c.length));
    }
    case urdf::Geometry::SPHERE: {
      const auto& s = static_cast<const urdf::Sphere&>(geom);
      if (!(s.radius > 0) || !std::isfinite(s.radius))
        fail(ctx, where + ": <sphere> radius must be positive and finite");
      source = "sphere";
      return std::make_shared<const TriangleMesh>(makeSphere(s.radius));
    }
    case urdf::Geometry::MESH: {
      const auto& m = static_cast<const urdf::Mesh&>(geom);
      const Eigen::Vector3d scale(m.scale.x, m.scale.y, m.scale.z);
      if (!scale.allFinite() || (scale.array() == 0).any())
        fail(ctx, where + ": mesh '" + m.filename + "' has scale " + fmt(scale.x()) + " " +
                      fmt(scale.y()) + " " + fmt(scale.z()) + " (must be finite and non-zero)");
      const fs::path path = resolveMesh(ctx, m.filename, where);
      source = path.string();
      const std::string key =
          source + "|" + fmt(scale.x()) + "," + fmt(scale.y()) + "," + fmt(scale.z());
      if (auto it = ctx.cache.find(key); it != ctx.cache.end()) return it->second;
      TriangleMesh mesh;
      try {
        mesh = loadMesh(source, ctx.options.mesh_limits, &ctx.warnings);
      } catch (const std::exception& e) {
        fail(ctx, where + ": " + e.what());
      }
      if (scale != Eigen::Vector3d::Ones()) mesh = scaled(mesh, scale);
      auto ptr = std::make_shared<const TriangleMesh>(std::move(mesh));
      ctx.cache.emplace(key, ptr);
      return ptr;
    }
  }
  fail(ctx, where + ": unknown geometry type");
}

template <class Elem>
std::vector<LinkGeometry> geometries(Context& ctx, const std::vector<std::shared_ptr<Elem>>& elems,
                                     const std::string& where) {
  std::vector<LinkGeometry> out;
  for (std::size_t i = 0; i < elems.size(); ++i) {
    const std::string w = where + " " + std::to_string(i);
    if (!elems[i] || !elems[i]->geometry) fail(ctx, w + ": has no <geometry>");
    LinkGeometry g;
    g.X_LG = toIsometry(ctx, elems[i]->origin, w);
    g.mesh = meshFor(ctx, *elems[i]->geometry, w, g.source);
    g.hash = meshHash(*g.mesh);
    out.push_back(std::move(g));
  }
  return out;
}

Inertial inertialOf(const Context& ctx, const urdf::Link& link) {
  Inertial in;
  if (!link.inertial) return in;
  const urdf::Inertial& u = *link.inertial;
  const std::string where = "link '" + link.name + "' <inertial>";
  if (!std::isfinite(u.mass) || u.mass < 0)
    fail(ctx, where + ": <mass value=\"" + fmt(u.mass) + "\"> must be finite and >= 0");
  const Eigen::Isometry3d X_LI = toIsometry(ctx, u.origin, where);
  Eigen::Matrix3d I;
  I << u.ixx, u.ixy, u.ixz, u.ixy, u.iyy, u.iyz, u.ixz, u.iyz, u.izz;
  if (!I.allFinite()) fail(ctx, where + ": <inertia> has a non-finite value");
  in.mass = u.mass;
  in.p_LCm = X_LI.translation();
  in.I_Cm_L = X_LI.linear() * I * X_LI.linear().transpose();
  return in;
}

}  // namespace

std::pair<std::string, std::string> parsePackageArgument(const std::string& arg) {
  const auto eq = arg.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == arg.size())
    throw std::invalid_argument("parsePackageArgument(): '" + arg +
                                "' is not of the form NAME=DIR");
  return {arg.substr(0, eq), arg.substr(eq + 1)};
}

RobotModel loadRobotFromString(const std::string& urdf_xml, const std::string& base_dir,
                               const std::string& label, const RobotLoadOptions& options) {
  Context ctx{label, fs::path(base_dir), options, {}, {}, {}, {}};
  if (urdf_xml.size() > options.max_urdf_bytes)
    fail(ctx, std::to_string(urdf_xml.size()) + " bytes exceeds the limit of " +
                  std::to_string(options.max_urdf_bytes) + " (RobotLoadOptions::max_urdf_bytes)");
  auto addRoot = [&](const fs::path& p, const std::string& what) {
    const fs::path c = canonicalOrEmpty(p);
    if (c.empty()) fail(ctx, what + " '" + p.string() + "' does not exist");
    ctx.roots.push_back(c);
    return c;
  };
  addRoot(ctx.base_dir.empty() ? fs::path(".") : ctx.base_dir, "model directory");
  for (const auto& [name, dir] : options.packages)
    ctx.packages[name] = addRoot(dir, "package '" + name + "' directory");
  for (const std::string& r : options.search_roots) addRoot(r, "search root");

  refuseFormatDirectives(ctx, urdf_xml);
  urdf::ModelInterfaceSharedPtr urdf;
  std::vector<std::string> parse_messages, parse_warnings;
  {
    std::lock_guard<std::mutex> lock(parseMutex());
    CapturingHandler handler;
    console_bridge::OutputHandler* previous = console_bridge::getOutputHandler();
    console_bridge::useOutputHandler(&handler);
    try {
      urdf = urdf::parseURDF(urdf_xml);
    } catch (const std::exception& e) {
      handler.messages.push_back(e.what());
    }
    console_bridge::useOutputHandler(previous);
    parse_messages = std::move(handler.messages);
    parse_warnings = std::move(handler.warnings);
  }
  // urdfdom logs some malformed elements as errors and still returns a model without them (a
  // <collision> whose <origin> has "nan" is dropped, a link whose <inertial> does not parse loses
  // its geometry): any error is fatal, or a link could silently lose its collision geometry.
  if (!urdf || !parse_messages.empty()) {
    std::string why;
    for (const std::string& m : parse_messages) why += (why.empty() ? "" : "; ") + m;
    fail(ctx, "not a valid URDF" + (why.empty() ? std::string() : ": " + why));
  }
  for (const std::string& w : parse_warnings) ctx.warnings.push_back("urdfdom: " + w);
  // Packages not given explicitly: a directory of that name above the URDF (ROS layout).
  // Resolved lazily below by scanning mesh URIs.
  std::vector<urdf::GeometrySharedPtr> all_geometry;
  for (const auto& [lname, link] : urdf->links_) {
    for (const auto& c : link->collision_array)
      if (c) all_geometry.push_back(c->geometry);
    for (const auto& v : link->visual_array)
      if (v) all_geometry.push_back(v->geometry);
  }
  for (const auto& g : all_geometry)
    if (g && g->type == urdf::Geometry::MESH) {
      const std::string& f = static_cast<const urdf::Mesh&>(*g).filename;
      if (f.rfind("package://", 0) != 0) continue;
      const std::string name = f.substr(10, f.find('/', 10) - 10);
      if (name.empty() || ctx.packages.count(name)) continue;
      for (fs::path d = canonicalOrEmpty(ctx.base_dir); !d.empty() && d != d.root_path();
           d = d.parent_path())
        if (d.filename() == name) {
          ctx.packages[name] = d;
          ctx.roots.push_back(d);
          ctx.warnings.push_back("package '" + name + "' resolved to " + d.string() +
                                 " (the URDF's enclosing directory of that name)");
          break;
        }
    }

  if (urdf->joints_.size() > options.max_joints)
    fail(ctx, std::to_string(urdf->joints_.size()) + " joints exceeds the limit of " +
                  std::to_string(options.max_joints) + " (RobotLoadOptions::max_joints)");

  std::vector<Link> links;
  std::map<std::string, int> link_index;
  for (const auto& [lname, ulink] : urdf->links_) {
    Link l;
    l.name = lname;
    l.inertial = inertialOf(ctx, *ulink);
    l.collision = geometries(ctx, ulink->collision_array, "link '" + lname + "' <collision>");
    if (options.load_visual)
      l.visual = geometries(ctx, ulink->visual_array, "link '" + lname + "' <visual>");
    if (l.inertial.mass == 0 && !l.collision.empty())
      ctx.warnings.push_back("link '" + lname + "' has collision geometry but no mass");
    link_index[lname] = static_cast<int>(links.size());
    links.push_back(std::move(l));
  }
  std::vector<Joint> joints;
  for (const auto& [jname, uj] : urdf->joints_) {
    const std::string where = "joint '" + jname + "'";
    Joint j;
    j.name = jname;
    switch (uj->type) {
      case urdf::Joint::REVOLUTE:
        j.type = JointType::Revolute;
        break;
      case urdf::Joint::CONTINUOUS:
        j.type = JointType::Continuous;
        break;
      case urdf::Joint::PRISMATIC:
        j.type = JointType::Prismatic;
        break;
      case urdf::Joint::FIXED:
        j.type = JointType::Fixed;
        break;
      default:
        fail(ctx, where + ": type (floating, planar or unknown) is not supported");
    }
    auto p = link_index.find(uj->parent_link_name);
    auto c = link_index.find(uj->child_link_name);
    if (p == link_index.end())
      fail(ctx, where + ": parent link '" + uj->parent_link_name + "' does not exist");
    if (c == link_index.end())
      fail(ctx, where + ": child link '" + uj->child_link_name + "' does not exist");
    j.parent_link = p->second;
    j.child_link = c->second;
    j.X_PJ = toIsometry(ctx, uj->parent_to_joint_origin_transform, where);
    if (j.type != JointType::Fixed) {
      const Eigen::Vector3d axis(uj->axis.x, uj->axis.y, uj->axis.z);
      if (!axis.allFinite()) fail(ctx, where + ": <axis xyz> has a non-finite value");
      const double n = axis.norm();
      if (n < 1e-9)
        fail(ctx, where + ": <axis xyz=\"" + fmt(axis.x()) + " " + fmt(axis.y()) + " " +
                      fmt(axis.z()) + "\"> is zero");
      if (std::abs(n - 1) > 1e-6)
        ctx.warnings.push_back(where + ": axis of length " + fmt(n) + " normalised");
      j.axis_J = axis / n;
    }
    if (uj->limits) {
      const urdf::JointLimits& ul = *uj->limits;
      for (double v : {ul.lower, ul.upper, ul.velocity, ul.effort})
        if (!std::isfinite(v)) fail(ctx, where + ": <limit> has a non-finite value " + fmt(v));
      j.limits.velocity = ul.velocity;
      j.limits.effort = ul.effort;
      if (j.type == JointType::Revolute || j.type == JointType::Prismatic) {
        j.limits.has_position_limits = true;
        j.limits.lower = ul.lower;
        j.limits.upper = ul.upper;
        if (ul.lower > ul.upper)
          fail(ctx, where + ": <limit lower=\"" + fmt(ul.lower) + "\" upper=\"" + fmt(ul.upper) +
                        "\"> has lower > upper");
      }
      if (ul.velocity <= 0 && j.type != JointType::Fixed)
        ctx.warnings.push_back(where + ": no velocity limit");
    }
    if (uj->mimic) ctx.warnings.push_back(where + ": <mimic> ignored (treated as independent)");
    joints.push_back(std::move(j));
  }
  try {
    return RobotModel(urdf->getName(), std::move(links), std::move(joints), std::move(ctx.warnings),
                      label);
  } catch (const std::invalid_argument& e) {
    fail(ctx, e.what());
  }
}

RobotModel loadRobot(const std::string& urdf_path, const RobotLoadOptions& options) {
  const std::string label = urdf_path;
  std::error_code ec;
  if (!fs::is_regular_file(urdf_path, ec))
    throw std::runtime_error("loadRobot(): " + urdf_path + ": file not found");
  const std::uintmax_t bytes = fs::file_size(urdf_path, ec);
  if (ec || bytes > options.max_urdf_bytes)
    throw std::runtime_error("loadRobot(): " + urdf_path + ": " + std::to_string(bytes) +
                             " bytes exceeds the limit of " +
                             std::to_string(options.max_urdf_bytes) +
                             " (RobotLoadOptions::max_urdf_bytes)");
  std::ifstream in(urdf_path, std::ios::binary);
  if (!in) throw std::runtime_error("loadRobot(): " + urdf_path + ": cannot be opened");
  std::ostringstream text;
  text << in.rdbuf();
  fs::path dir = fs::path(urdf_path).parent_path();
  if (dir.empty()) dir = ".";
  return loadRobotFromString(text.str(), dir.string(), label, options);
}

}  // namespace clearstep
