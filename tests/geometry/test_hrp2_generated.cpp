// Tests of the generated HRP-2 model in meshes/hrp2/ (written by clearstep_make_hrp2 from
// meshes/hrp2/hrp2_parameters.json). Oracles: the generator itself (golden files, byte for
// byte), the published numbers of ../shared/hrp2.md (masses, placements, half-sitting), mesh
// invariants (closed, outward, positive volume), an exact silhouette construction for the
// shank, and the brute-force mesh distance (mesh_distance.h) for self-collision clearance.
#include <clearstep/geometry/kinematics.h>
#include <clearstep/geometry/mesh.h>
#include <clearstep/geometry/mesh_distance.h>
#include <clearstep/geometry/mesh_io.h>
#include <clearstep/geometry/profile.h>
#include <clearstep/geometry/robot_loader.h>

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <sys/wait.h>

#include "test_support.h"

namespace clearstep {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = 3.14159265358979323846;
constexpr double kClearance = 0.010;  // m, required between non-adjacent links

double rad(double deg) { return deg * kPi / 180.0; }

fs::path modelDir() { return fs::path(CLEARSTEP_MESHES_DIR) / "hrp2"; }
fs::path generatorBinary() {
  return fs::path(CLEARSTEP_BINARY_DIR) / "geometry" / "clearstep_make_hrp2";
}

std::string readBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

/** Runs the generator; returns its exit code, stderr in `err`. */
int runGenerator(const fs::path& params, const fs::path& out, std::string* err) {
  const fs::path err_file = out.parent_path() / (out.filename().string() + ".stderr");
  const std::string cmd = quoted(generatorBinary()) + " --params " + quoted(params) + " --out " +
                          quoted(out) + " > /dev/null 2> " + quoted(err_file);
  const int status = std::system(cmd.c_str());
  if (err) *err = readBytes(err_file);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/** Relative paths of every regular file under dir. */
std::set<std::string> filesUnder(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) out.insert(fs::relative(e.path(), dir).generic_string());
  return out;
}

/** The mesh of a COLLADA file written by writeCollada(), read with full double precision
 *  (assimp, behind loadMesh, reads single precision). */
TriangleMesh readColladaExact(const fs::path& path) {
  const std::string s = readBytes(path);
  auto body = [&](const std::string& open_tag) {
    const std::size_t at = s.find(open_tag);
    if (at == std::string::npos) throw std::runtime_error(path.string() + ": no " + open_tag);
    const std::size_t start = s.find('>', at) + 1;
    return std::istringstream(s.substr(start, s.find('<', start) - start));
  };
  TriangleMesh m;
  std::istringstream floats = body("<float_array");
  for (std::string x, y, z; floats >> x >> y >> z;)
    m.vertices.emplace_back(std::strtod(x.c_str(), nullptr), std::strtod(y.c_str(), nullptr),
                            std::strtod(z.c_str(), nullptr));
  std::istringstream idx = body("<p>");
  for (int a, b, c; idx >> a >> b >> c;) m.triangles.push_back({a, b, c});
  return m;
}

// ------------------------------------------------------------------------------------------
// (1) Golden: the committed files are exactly the generator's output.

TEST(Hrp2Generated, FilesMatchGenerator) {
  ASSERT_TRUE(fs::exists(generatorBinary()))
      << "the generator " << generatorBinary() << " is not built (target clearstep_make_hrp2)";
  test::ScratchDir tmp("hrp2-golden");
  const fs::path out = tmp.path() / "out";
  std::string err;
  ASSERT_EQ(runGenerator(modelDir() / "hrp2_parameters.json", out, &err), 0) << err;
  const std::set<std::string> generated = filesUnder(out);
  ASSERT_GE(generated.size(), 65u);  // 31 links x 2 meshes, URDF, profile, README
  for (const std::string& rel : generated) {
    const fs::path committed = modelDir() / rel;
    if (!fs::exists(committed)) {
      ADD_FAILURE()
          << "meshes/hrp2/" << rel << " is generated but not committed: regenerate with "
          << "clearstep_make_hrp2 --params meshes/hrp2/hrp2_parameters.json --out meshes/hrp2";
      continue;
    }
    EXPECT_TRUE(readBytes(committed) == readBytes(out / rel))
        << "meshes/hrp2/" << rel << " differs from the generator's output: regenerate with "
        << "clearstep_make_hrp2 --params meshes/hrp2/hrp2_parameters.json --out meshes/hrp2";
  }
  // No stale mesh files: everything in meshes/hrp2/meshes/ comes from the generator.
  for (const std::string& rel : filesUnder(modelDir() / "meshes"))
    EXPECT_TRUE(generated.count("meshes/" + rel))
        << "meshes/hrp2/meshes/" << rel << " is not generated (stale?)";
  // Deterministic: a second run gives the same bytes.
  const fs::path again = tmp.path() / "again";
  ASSERT_EQ(runGenerator(modelDir() / "hrp2_parameters.json", again, &err), 0) << err;
  for (const std::string& rel : generated)
    EXPECT_TRUE(readBytes(again / rel) == readBytes(out / rel))
        << rel << " differs between two runs";
}

/** Writes a copy of the parameter file with `edit` applied and runs the generator on it. */
std::string refusal(const std::function<void(nlohmann::ordered_json&)>& edit, int* code) {
  test::ScratchDir tmp("hrp2-bad");
  nlohmann::ordered_json j =
      nlohmann::ordered_json::parse(readBytes(modelDir() / "hrp2_parameters.json"));
  edit(j);
  const fs::path params = tmp.path() / "bad.json";
  test::writeFile(params.string(), j.dump(2));
  std::string err;
  *code = runGenerator(params, tmp.path() / "out", &err);
  return err;
}

TEST(Hrp2Generated, GeneratorRefusesBadParametersNamingTheField) {
  ASSERT_TRUE(fs::exists(generatorBinary())) << "the generator is not built";
  int code = 0;
  std::string err = refusal([](auto& j) { j["legs"]["thigh_length"]["value"] = -0.3; }, &code);
  EXPECT_EQ(code, 2);
  EXPECT_NE(err.find("legs.thigh_length"), std::string::npos) << err;
  err = refusal([](auto& j) { j["masses"]["BODY"]["unit"] = "g"; }, &code);
  EXPECT_EQ(code, 2);
  EXPECT_NE(err.find("masses.BODY.unit"), std::string::npos) << err;
  err = refusal([](auto& j) { j["foot"].erase("toe_length"); }, &code);
  EXPECT_EQ(code, 2);
  EXPECT_NE(err.find("foot.toe_length"), std::string::npos) << err;
  err = refusal([](auto& j) { j["legs"]["step_width"] = 0.19; }, &code);  // a bare number
  EXPECT_EQ(code, 2);
  EXPECT_NE(err.find("legs.step_width"), std::string::npos) << err;
  err = refusal([](auto& j) { j["foot"]["sole_width"]["status"] = "guessed"; }, &code);
  EXPECT_EQ(code, 2);
  EXPECT_NE(err.find("foot.sole_width.status"), std::string::npos) << err;
  err = refusal([](auto& j) { j["masses"]["BODY"]["value"] = 16.0; },
                &code);  // total no longer 56.87
  EXPECT_EQ(code, 2);
  EXPECT_NE(err.find("whole_body.link_mass_total"), std::string::npos) << err;
  err = refusal([](auto& j) { j["legs"]["half_sitting_waist_height"]["value"] = 0.65; }, &code);
  EXPECT_EQ(code, 2);
  EXPECT_NE(err.find("legs.half_sitting_waist_height"), std::string::npos) << err;
}

// ------------------------------------------------------------------------------------------
// The loaded model, shared by the tests below.

class Hrp2Model : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    model_ = std::make_unique<RobotModel>(loadRobot(test::hrp2Urdf()));
    profile_ = std::make_unique<RobotProfile>(loadProfile(test::hrp2Profile(), *model_));
  }
  static void TearDownTestSuite() {
    profile_.reset();
    model_.reset();
  }

  const RobotModel& model() const { return *model_; }
  const RobotProfile& profile() const { return *profile_; }
  const TriangleMesh& collision(int link) const {
    return *model().links()[static_cast<std::size_t>(link)].collision.at(0).mesh;
  }
  int link(const std::string& name) const { return model().linkIndex(name); }

  /** True when links a and b are parent and child in the tree. */
  bool adjacent(int a, int b) const {
    for (const Joint& j : model().joints())
      if ((j.parent_link == a && j.child_link == b) || (j.parent_link == b && j.child_link == a))
        return true;
    return false;
  }

  Eigen::Isometry3d standingBase() const {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation().z() = profile().standing_waist_height;
    return X;
  }

  /** Distance between the collision meshes of links a and b at poses X (brute force), with a
   *  quick exit when their boxes are already farther apart than `enough`. */
  double clearance(int a, int b, const std::vector<Eigen::Isometry3d>& X, double enough) const {
    const auto& la = model().links()[static_cast<std::size_t>(a)].collision.at(0);
    const auto& lb = model().links()[static_cast<std::size_t>(b)].collision.at(0);
    const Eigen::Isometry3d X_WA = X[static_cast<std::size_t>(a)] * la.X_LG;
    const Eigen::Isometry3d X_WB = X[static_cast<std::size_t>(b)] * lb.X_LG;
    const Eigen::AlignedBox3d ba = boundingBox(*la.mesh, X_WA), bb = boundingBox(*lb.mesh, X_WB);
    const Eigen::Vector3d gap = (ba.min() - bb.max()).cwiseMax(bb.min() - ba.max()).cwiseMax(0.0);
    if (gap.norm() > enough) return gap.norm();  // a lower bound, already enough
    return meshDistance(*la.mesh, X_WA, *lb.mesh, X_WB).distance;
  }

  /** Minimum clearance over the non-adjacent pairs that involve at least one link of `moving`
   *  (all pairs when empty); the worst pair is named in `worst`. */
  double minClearance(const Eigen::VectorXd& q, const std::set<int>& moving,
                      std::string* worst) const {
    const auto X = forwardKinematics(model(), standingBase(), q);
    double best = 1e300;
    const int n = static_cast<int>(model().links().size());
    for (int a = 0; a < n; ++a)
      for (int b = a + 1; b < n; ++b) {
        if (adjacent(a, b)) continue;
        if (!moving.empty() && !moving.count(a) && !moving.count(b)) continue;
        const double d = clearance(a, b, X, 0.05);
        if (d < best) {
          best = d;
          if (worst)
            *worst = model().links()[static_cast<std::size_t>(a)].name + " / " +
                     model().links()[static_cast<std::size_t>(b)].name;
        }
      }
    return best;
  }

  static std::unique_ptr<RobotModel> model_;
  static std::unique_ptr<RobotProfile> profile_;
};

std::unique_ptr<RobotModel> Hrp2Model::model_;
std::unique_ptr<RobotProfile> Hrp2Model::profile_;

// ------------------------------------------------------------------------------------------
// (2) Meshes

TEST_F(Hrp2Model, EveryMeshIsClosedOutwardAndOfModerateSize) {
  ASSERT_EQ(model().links().size(), 31u);
  ASSERT_EQ(model().nq(), 30);
  for (const Link& l : model().links()) {
    ASSERT_EQ(l.collision.size(), 1u) << l.name;
    ASSERT_EQ(l.visual.size(), 1u) << l.name;
    for (const LinkGeometry* g : {&l.collision[0], &l.visual[0]}) {
      const TriangleMesh& m = *g->mesh;
      const MeshTopology t = analyzeTopology(m);
      EXPECT_TRUE(t.closed()) << g->source << ": " << t.boundary_edges << " boundary, "
                              << t.nonmanifold_edges << " non-manifold edges";
      EXPECT_TRUE(t.consistentlyOriented())
          << g->source << ": " << t.misoriented_edges << " misoriented edges";
      EXPECT_EQ(t.degenerate_triangles, 0u) << g->source;
      EXPECT_GT(signedVolume(m), 0) << g->source;
      EXPECT_GE(m.triangles.size(), 200u) << g->source;
      EXPECT_LE(m.triangles.size(), 5000u) << g->source;
      EXPECT_TRUE(g->X_LG.isApprox(Eigen::Isometry3d::Identity())) << g->source;
    }
    // The STL is the COLLADA mesh in single precision: same triangles, vertices rounded.
    const TriangleMesh& stl = *l.collision[0].mesh;
    const TriangleMesh dae = readColladaExact(l.visual[0].source);
    EXPECT_EQ(dae.vertices.size(), l.visual[0].mesh->vertices.size()) << l.name;
    const TriangleMesh& loaded = *l.visual[0].mesh;  // through assimp, in single precision
    ASSERT_EQ(loaded.triangles.size(), dae.triangles.size()) << l.name;
    std::size_t loader_mismatches = 0;
    for (std::size_t t = 0; t < dae.triangles.size(); ++t)
      for (std::size_t c = 0; c < 3; ++c)
        for (int i = 0; i < 3; ++i)
          if (loaded.vertices[static_cast<std::size_t>(loaded.triangles[t][c])][i] !=
              static_cast<double>(static_cast<float>(
                  dae.vertices[static_cast<std::size_t>(dae.triangles[t][c])][i])))
            ++loader_mismatches;
    EXPECT_EQ(loader_mismatches, 0u) << l.name << ": the loader must read what was written";
    EXPECT_NE(l.collision[0].source.find(".stl"), std::string::npos);
    EXPECT_NE(l.visual[0].source.find(".dae"), std::string::npos);
    ASSERT_EQ(stl.triangles.size(), dae.triangles.size()) << l.name;
    std::size_t mismatches = 0;
    for (std::size_t t = 0; t < stl.triangles.size(); ++t)
      for (std::size_t c = 0; c < 3; ++c) {
        const Eigen::Vector3d& ps = stl.vertices[static_cast<std::size_t>(stl.triangles[t][c])];
        const Eigen::Vector3d& pd = dae.vertices[static_cast<std::size_t>(dae.triangles[t][c])];
        for (int i = 0; i < 3; ++i)
          if (ps[i] != static_cast<double>(static_cast<float>(pd[i]))) ++mismatches;
      }
    EXPECT_EQ(mismatches, 0u) << l.name;
  }
}

TEST_F(Hrp2Model, MassesAreTheHrp2ListAndInertiasComeFromTheMeshes) {
  // ../shared/hrp2.md, [M] hrp2_14; the hand link carries its finger masses.
  const double fingers = 0.0633 + 0.0776 + 0.2057 + 0.0746 + 0.0710;
  std::map<std::string, double> expected = {{"BODY", 15.0295},
                                            {"CHEST_LINK0", 0.786369},
                                            {"CHEST_LINK1", 11.5246},
                                            {"HEAD_LINK0", 0.374766},
                                            {"HEAD_LINK1", 0.993355}};
  const double arm[7] = {0.810076,           1.03448, 1.59929, 0.77725, 0.554669, 0.573818,
                         0.0804856 + fingers};
  const double leg[6] = {1.23548, 0.80553, 2.07632, 1.74762, 0.65375, 1.63877};
  for (const char* side : {"R", "L"}) {
    for (int i = 0; i < 7; ++i)
      expected[std::string(side) + "ARM_LINK" + std::to_string(i)] = arm[i];
    for (int i = 0; i < 6; ++i)
      expected[std::string(side) + "LEG_LINK" + std::to_string(i)] = leg[i];
  }
  ASSERT_EQ(expected.size(), model().links().size());
  double total = 0, legs = 0;
  for (const Link& l : model().links()) {
    ASSERT_TRUE(expected.count(l.name)) << "unexpected link " << l.name;
    EXPECT_NEAR(l.inertial.mass, expected.at(l.name), 1e-12) << l.name;
    total += l.inertial.mass;
    if (l.name.find("LEG_") != std::string::npos) legs += l.inertial.mass;
    // Centre of mass and inertia: the mesh's at uniform density (the COLLADA doubles; the URDF
    // rounds the centre to 1e-9 m and the inertia to 9 digits).
    const MassProperties p =
        uniformMassProperties(readColladaExact(l.visual[0].source), l.inertial.mass);
    EXPECT_LT((p.p_GCm - l.inertial.p_LCm).norm(), 1e-9) << l.name;
    EXPECT_LT((p.I_Cm_G - l.inertial.I_Cm_L).norm(), 1e-12 + 1e-8 * p.I_Cm_G.norm()) << l.name;
    // A valid inertia: symmetric positive definite with the triangle inequality.
    const Eigen::Vector3d ev =
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(l.inertial.I_Cm_L).eigenvalues();
    EXPECT_GT(ev.minCoeff(), 0) << l.name;
    EXPECT_LE(ev.maxCoeff(), ev.sum() - ev.maxCoeff() + 1e-12) << l.name;
  }
  EXPECT_NEAR(total, 56.87, 0.1);
  EXPECT_NEAR(model().totalMass(), total, 1e-9);
  const double share = 100 * (total - legs) / total;
  EXPECT_NEAR(share, 71.3, 1.0);
  EXPECT_NEAR(legs / 2, 8.157, 0.001);
}

// ------------------------------------------------------------------------------------------
// Kinematics: placements, half-sitting, overall size.

TEST_F(Hrp2Model, JointPlacementsAndLimitsAreHrp2s) {
  auto joint = [&](const std::string& n) -> const Joint& {
    return model().joints()[static_cast<std::size_t>(model().jointIndex(n))];
  };
  const Eigen::Vector3d ex = Eigen::Vector3d::UnitX(), ey = Eigen::Vector3d::UnitY(),
                        ez = Eigen::Vector3d::UnitZ();
  struct Row {
    const char* name;
    Eigen::Vector3d xyz, axis;
    double lo, hi;  // deg (rad for the hand)
  };
  const std::vector<Row> rows = {{"RLEG_JOINT0", {0, -0.06, 0}, ez, -45, 30},
                                 {"RLEG_JOINT1", {0, 0, 0}, ex, -35, 20},
                                 {"RLEG_JOINT2", {0, 0, 0}, ey, -125, 42},
                                 {"RLEG_JOINT3", {0, -0.035, -0.3}, ey, -2, 150},
                                 {"RLEG_JOINT4", {0, 0, -0.3}, ey, -75, 42},
                                 {"RLEG_JOINT5", {0, 0, 0}, ex, -20, 35},
                                 {"LLEG_JOINT0", {0, 0.06, 0}, ez, -30, 45},
                                 {"LLEG_JOINT1", {0, 0, 0}, ex, -20, 35},
                                 {"LLEG_JOINT3", {0, 0.035, -0.3}, ey, -2, 150},
                                 {"LLEG_JOINT5", {0, 0, 0}, ex, -35, 20},
                                 {"CHEST_JOINT0", {0, 0, 0.35}, ez, -45, 45},
                                 {"CHEST_JOINT1", {0, 0, 0}, ey, -5, 60},
                                 {"HEAD_JOINT0", {0, 0, 0.2}, ez, -45, 45},
                                 {"HEAD_JOINT1", {0, 0, 0}, ey, -30, 45},
                                 {"RARM_JOINT0", {0, -0.25, 0.1}, ey, -180, 60},
                                 {"RARM_JOINT1", {0, 0, 0}, ex, -95, 10},
                                 {"LARM_JOINT1", {0, 0, 0}, ex, -10, 95},
                                 {"RARM_JOINT2", {0, 0, 0}, ez, -92, 92},
                                 {"RARM_JOINT3", {0, 0, -0.25}, ey, -137, 2},
                                 {"RARM_JOINT4", {0, 0, 0}, ez, -92, 92},
                                 {"RARM_JOINT5", {0, 0, -0.25}, ey, -92, 92},
                                 {"LARM_JOINT0", {0, 0.25, 0.1}, ey, -180, 60}};
  for (const Row& r : rows) {
    const Joint& j = joint(r.name);
    EXPECT_EQ(j.type, JointType::Revolute) << r.name;
    EXPECT_LT((j.X_PJ.translation() - r.xyz).norm(), 1e-12) << r.name;
    EXPECT_TRUE(j.X_PJ.linear().isIdentity(1e-12)) << r.name;
    EXPECT_LT((j.axis_J - r.axis).norm(), 1e-12) << r.name;
    EXPECT_NEAR(j.limits.lower, rad(r.lo), 1e-12) << r.name;
    EXPECT_NEAR(j.limits.upper, rad(r.hi), 1e-12) << r.name;
    EXPECT_GT(j.limits.velocity, 0) << r.name;
    EXPECT_GT(j.limits.effort, 0) << r.name;
  }
  EXPECT_NEAR(joint("RARM_JOINT6").limits.lower, -1, 1e-12);
  EXPECT_NEAR(joint("LARM_JOINT6").limits.upper, 1, 1e-12);
}

TEST_F(Hrp2Model, HalfSittingPutsTheSolesFlatOnTheFloor) {
  EXPECT_NEAR(profile().standing_waist_height, 0.648702, 1e-12);
  // The stated waist height equals the leg geometry (to its 6 published decimals).
  EXPECT_NEAR(0.3 * std::cos(rad(26)) + 0.3 * std::cos(rad(24)) + 0.105, 0.648702, 1e-6);
  const Eigen::VectorXd q = standingConfiguration(profile(), model());
  EXPECT_NEAR(q[model().qIndex("RLEG_JOINT2")], rad(-26), 1e-12);
  EXPECT_NEAR(q[model().qIndex("LLEG_JOINT3")], rad(50), 1e-12);
  EXPECT_NEAR(q[model().qIndex("RLEG_JOINT4")], rad(-24), 1e-12);
  EXPECT_NEAR(q[model().qIndex("RARM_JOINT1")], rad(-10), 1e-12);
  EXPECT_NEAR(q[model().qIndex("LARM_JOINT1")], rad(10), 1e-12);
  EXPECT_NEAR(q[model().qIndex("RARM_JOINT3")], rad(-30), 1e-12);
  EXPECT_NEAR(q[model().qIndex("LARM_JOINT6")], 0.1, 1e-12);
  const auto X = forwardKinematics(model(), standingBase(), q);
  for (const LegProfile* leg : {&profile().right_leg, &profile().left_leg}) {
    const Eigen::Isometry3d X_WS = X[static_cast<std::size_t>(link(leg->foot_link))] * leg->X_FS;
    EXPECT_NEAR(X_WS.translation().z(), 0, 1e-6) << leg->name;
    EXPECT_NEAR(X_WS.translation().y(), leg->name == "right" ? -0.095 : 0.095, 1e-12) << leg->name;
    EXPECT_TRUE(X_WS.linear().isIdentity(1e-12)) << leg->name << " sole must be flat";
    // The sole plate's underside lies on the floor.
    const Eigen::AlignedBox3d b = boundingBox(collision(link(leg->foot_link)),
                                              X[static_cast<std::size_t>(link(leg->foot_link))]);
    EXPECT_NEAR(b.min().z(), 0, 1e-6) << leg->name;
    EXPECT_NEAR(b.sizes().x(), 0.1356 + 0.105, 1e-6) << leg->name;
    EXPECT_NEAR(b.sizes().y(), 0.138, 1e-6) << leg->name;
  }
}

TEST_F(Hrp2Model, ZeroPostureHasHrp2sOverallSize) {
  const auto X =
      forwardKinematics(model(), Eigen::Isometry3d::Identity(), model().zeroConfiguration());
  Eigen::AlignedBox3d box;
  for (std::size_t l = 0; l < model().links().size(); ++l)
    box.extend(boundingBox(collision(static_cast<int>(l)), X[l]));
  // [K04]: 1539 x 621 x 355 mm (height, width, depth).
  EXPECT_NEAR(box.sizes().z(), 1.539, 1e-6);
  EXPECT_NEAR(box.sizes().y(), 0.621, 0.003);
  EXPECT_NEAR(box.sizes().x(), 0.355, 0.003);
  EXPECT_NEAR(box.min().z(), -0.705, 1e-6) << "soles 0.3 + 0.3 + 0.105 m below the waist origin";
}

// ------------------------------------------------------------------------------------------
// Profile

TEST_F(Hrp2Model, ProfileMatchesTheModelAndThePublishedOutline) {
  EXPECT_EQ(profile().robot_name, model().name());
  EXPECT_EQ(profile().waist_link, "BODY");
  EXPECT_EQ(model().links()[static_cast<std::size_t>(model().rootLink())].name, "BODY");
  EXPECT_NEAR(profile().toe_length, 0.1356, 1e-15);
  EXPECT_NEAR(profile().heel_length, 0.105, 1e-15);
  EXPECT_NEAR(profile().ankle_height, 0.105, 1e-15);
  EXPECT_NEAR(profile().sole_width, 0.138, 1e-15);
  // Shank outline of hrp2.md (knee frame): knee arc r = 0.118 at 60, 30, 0 deg; shin; calf.
  const std::vector<Point2> published = {{0.118 * std::cos(rad(60)), 0.118 * std::sin(rad(60))},
                                         {0.118 * std::cos(rad(30)), 0.118 * std::sin(rad(30))},
                                         {0.118, 0},
                                         {0.0772, -0.2253},
                                         {-0.0772, -0.2492},
                                         {-0.0163, -0.0939},
                                         {-0.0322, -0.0183}};
  ASSERT_EQ(profile().outline.shank.size(), published.size());
  for (std::size_t i = 0; i < published.size(); ++i)
    EXPECT_LT((profile().outline.shank[i] - published[i]).norm(), 1e-9) << "point " << i;
  ASSERT_EQ(profile().outline.thigh.size(), 2u);
  EXPECT_LT((profile().outline.thigh[1] - Point2(0, -0.3)).norm(), 1e-15);
  ASSERT_EQ(profile().outline.foot.size(), 3u);
  EXPECT_LT((profile().outline.foot[1] - Point2(0.1356, -0.105)).norm(), 1e-15);
  EXPECT_LT((profile().outline.foot[2] - Point2(-0.105, -0.105)).norm(), 1e-15);
  // Exclusions: exactly the parent-child pairs, each with its joint as the reason.
  EXPECT_EQ(profile().self_collision_exclusions.size(), model().joints().size());
  for (const Joint& j : model().joints()) {
    const std::string& p = model().links()[static_cast<std::size_t>(j.parent_link)].name;
    const std::string& c = model().links()[static_cast<std::size_t>(j.child_link)].name;
    EXPECT_TRUE(isExcludedPair(profile(), p, c)) << p << " / " << c;
  }
  for (const CollisionExclusion& e : profile().self_collision_exclusions) {
    EXPECT_TRUE(adjacent(link(e.link_a), link(e.link_b)))
        << e.link_a << " / " << e.link_b << " is not parent-child";
    EXPECT_NE(e.reason.find("adjacent: joint "), std::string::npos) << e.reason;
  }
  // Leg chains and upper-body joints.
  for (const LegProfile* leg : {&profile().right_leg, &profile().left_leg}) {
    ASSERT_EQ(leg->joints.size(), 6u);
    EXPECT_TRUE(leg->X_FS.linear().isIdentity(1e-15));
    EXPECT_LT((leg->X_FS.translation() - Eigen::Vector3d(0, 0, -0.105)).norm(), 1e-15);
  }
  EXPECT_EQ(profile().upper_body_joints.size(), 16u);  // chest 2 + arms 2 x 7
}

/** Distance from p to the closed polygon's boundary, and whether p is inside (even-odd). */
std::pair<double, bool> polygonDistance(const Point2& p, const std::vector<Point2>& poly) {
  double d = 1e300;
  bool inside = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Point2 a = poly[j], b = poly[i];
    const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
    d = std::min(d, (a + t * (b - a) - p).norm());
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y()))
      inside = !inside;
  }
  return {d, inside};
}

TEST_F(Hrp2Model, ShankSilhouetteIsExactlyTheSagittalOutline) {
  const std::vector<Point2>& poly = profile().outline.shank;
  for (const char* name : {"RLEG_LINK3", "LLEG_LINK3"}) {
    const TriangleMesh m =
        readColladaExact(model().links()[static_cast<std::size_t>(link(name))].visual[0].source);
    // Every vertex projects into the closed polygon (within the 1e-9 m rounding of generated
    // coordinates), so the silhouette is inside it ...
    for (const Eigen::Vector3d& v : m.vertices) {
      const auto [d, inside] = polygonDistance({v.x(), v.z()}, poly);
      EXPECT_TRUE(inside || d < 2e-9)
          << name << ": vertex (" << v.x() << ", " << v.z() << ") outside by " << d;
    }
    // ... and the cross-section at y = 0 has the polygon's area, so it fills it.
    double twice_area = 0;
    for (const auto& t : m.triangles) {
      const Eigen::Vector3d p[3] = {m.vertices[static_cast<std::size_t>(t[0])],
                                    m.vertices[static_cast<std::size_t>(t[1])],
                                    m.vertices[static_cast<std::size_t>(t[2])]};
      std::vector<Eigen::Vector3d> cut;
      for (int e = 0; e < 3; ++e) {
        const Eigen::Vector3d& a = p[e];
        const Eigen::Vector3d& b = p[(e + 1) % 3];
        if ((a.y() < 0) != (b.y() < 0)) cut.push_back(a + (b - a) * (a.y() / (a.y() - b.y())));
      }
      if (cut.size() != 2) continue;
      // Orient the segment along n x e_y, the same rule for every triangle.
      const Eigen::Vector3d n = (p[1] - p[0]).cross(p[2] - p[0]);
      Eigen::Vector3d d = cut[1] - cut[0];
      if (d.dot(n.cross(Eigen::Vector3d::UnitY())) < 0) std::swap(cut[0], cut[1]);
      twice_area += cut[0].x() * cut[1].z() - cut[1].x() * cut[0].z();
    }
    double poly2 = 0;
    for (std::size_t i = 0; i < poly.size(); ++i)
      poly2 += poly[i].x() * poly[(i + 1) % poly.size()].y() -
               poly[(i + 1) % poly.size()].x() * poly[i].y();
    EXPECT_NEAR(std::abs(twice_area) / 2, std::abs(poly2) / 2, 1e-9) << name;
    EXPECT_GT(std::abs(poly2) / 2, 0.02);
    // The lateral width is about 0.11 m.
    const Eigen::AlignedBox3d b = boundingBox(m);
    EXPECT_NEAR(b.sizes().y(), 0.11, 0.01) << name;
  }
}

// ------------------------------------------------------------------------------------------
// (4) Self-collision clearance

TEST_F(Hrp2Model, NonAdjacentLinksKeepClearanceAtHalfSitting) {
  const Eigen::VectorXd q = standingConfiguration(profile(), model());
  const auto X = forwardKinematics(model(), standingBase(), q);
  const int n = static_cast<int>(model().links().size());
  int pairs = 0;
  double worst = 1e300;
  std::string worst_pair;
  for (int a = 0; a < n; ++a)
    for (int b = a + 1; b < n; ++b) {
      if (adjacent(a, b)) continue;
      const std::string na = model().links()[static_cast<std::size_t>(a)].name;
      const std::string nb = model().links()[static_cast<std::size_t>(b)].name;
      EXPECT_FALSE(isExcludedPair(profile(), na, nb)) << na << " / " << nb;
      ++pairs;
      const double d = clearance(a, b, X, 0.05);
      EXPECT_GE(d, kClearance) << na << " / " << nb;
      if (d < worst) {
        worst = d;
        worst_pair = na + " / " + nb;
      }
    }
  EXPECT_EQ(pairs, 31 * 30 / 2 - 30);
  std::cout << "[ info ] half-sitting: " << pairs << " non-adjacent pairs, smallest clearance "
            << worst * 1000 << " mm (" << worst_pair << ")\n";
}

TEST_F(Hrp2Model, LegsKeepClearanceOverTheStepOverRange) {
  // Hip pitch -100...+30 deg, knee 0...130 deg, ankle pitch -60...+40 deg; other joints at
  // half-sitting. Each leg moves in turn; all pairs involving its links are checked.
  const Eigen::VectorXd q0 = standingConfiguration(profile(), model());
  for (const LegProfile* leg : {&profile().right_leg, &profile().left_leg}) {
    std::set<int> moving;
    for (int l : subtreeLinks(model(), link(leg->thigh_link))) moving.insert(l);
    double worst = 1e300;
    std::string worst_at;
    for (double hip : {-100.0, -65.0, -30.0, 0.0, 30.0})
      for (double knee : {0.0, 45.0, 90.0, 130.0})
        for (double ankle : {-60.0, -10.0, 40.0}) {
          Eigen::VectorXd q = q0;
          q[model().qIndex(leg->joints[2])] = rad(hip);
          q[model().qIndex(leg->joints[3])] = rad(knee);
          q[model().qIndex(leg->joints[4])] = rad(ankle);
          std::string pair;
          const double d = minClearance(q, moving, &pair);
          EXPECT_GE(d, kClearance)
              << leg->name << " leg at hip " << hip << ", knee " << knee << ", ankle " << ankle
              << ": " << pair << " at " << d * 1000 << " mm";
          if (d < worst) {
            worst = d;
            std::ostringstream s;
            s << pair << " at hip " << hip << ", knee " << knee << ", ankle " << ankle;
            worst_at = s.str();
          }
        }
    std::cout << "[ info ] " << leg->name << " leg over the step-over grid: smallest clearance "
              << worst * 1000 << " mm (" << worst_at << ")\n";
  }
}

TEST_F(Hrp2Model, WaistUndersideClearsTheThighOverHipPitchAndRoll) {
  // The design rule behind the waist chamfers: the thigh swept over hip pitch -125...42 deg
  // and hip roll +-20 deg stays clear of the waist (and of the hip-yaw housing inside it).
  const Eigen::VectorXd q0 = standingConfiguration(profile(), model());
  for (const LegProfile* leg : {&profile().right_leg, &profile().left_leg}) {
    const int thigh = link(leg->thigh_link);
    const int yaw_link =
        model().joints()[static_cast<std::size_t>(model().jointIndex(leg->joints[0]))].child_link;
    double worst = 1e300;
    for (double pitch = -125; pitch <= 42; pitch += 167.0 / 12)
      for (double roll : {-20.0, 0.0, 20.0}) {
        Eigen::VectorXd q = q0;
        q[model().qIndex(leg->joints[1])] = rad(roll);
        q[model().qIndex(leg->joints[2])] = rad(pitch);
        q[model().qIndex(leg->joints[3])] = 0;
        const auto X = forwardKinematics(model(), standingBase(), q);
        for (int other : {link("BODY"), yaw_link}) {
          const double d = clearance(thigh, other, X, 0.05);
          EXPECT_GE(d, kClearance)
              << leg->name << " thigh vs " << model().links()[static_cast<std::size_t>(other)].name
              << " at hip pitch " << pitch << ", roll " << roll;
          worst = std::min(worst, d);
        }
      }
    std::cout << "[ info ] " << leg->name
              << " thigh vs waist over pitch and roll: smallest clearance " << worst * 1000
              << " mm\n";
  }
}

TEST_F(Hrp2Model, FootClearsTheShankOverTheAnklePitchRange) {
  // The shank's lowest edge keeps 0.062 m from the ankle pitch axis; the ankle housing stays
  // within 0.045 m of it: clear over the whole limit range -75...42 deg.
  const Eigen::VectorXd q0 = standingConfiguration(profile(), model());
  const LegProfile& leg = profile().right_leg;
  double worst = 1e300;
  for (double ankle = -75; ankle <= 42; ankle += 117.0 / 13) {
    Eigen::VectorXd q = q0;
    q[model().qIndex(leg.joints[4])] = rad(ankle);
    const auto X = forwardKinematics(model(), standingBase(), q);
    const double d = clearance(link(leg.shank_link), link(leg.foot_link), X, 0.05);
    EXPECT_GE(d, kClearance) << "ankle pitch " << ankle;
    worst = std::min(worst, d);
  }
  std::cout << "[ info ] shank vs foot over ankle pitch -75...42 deg: smallest clearance "
            << worst * 1000 << " mm\n";
}

TEST_F(Hrp2Model, FootClearsTheShankOverTheAnkleRollRange) {
  // The ankle housing's top stays within 0.046 m of the ankle point: clear under roll too.
  const Eigen::VectorXd q0 = standingConfiguration(profile(), model());
  for (const LegProfile* leg : {&profile().right_leg, &profile().left_leg}) {
    const Joint& roll =
        model().joints()[static_cast<std::size_t>(model().jointIndex(leg->joints[5]))];
    for (double pitch : {-60.0, 0.0, 40.0})
      for (int k = 0; k <= 6; ++k) {
        Eigen::VectorXd q = q0;
        q[model().qIndex(leg->joints[4])] = rad(pitch);
        q[roll.q_index] = roll.limits.lower + (roll.limits.upper - roll.limits.lower) * k / 6;
        const auto X = forwardKinematics(model(), standingBase(), q);
        EXPECT_GE(clearance(link(leg->shank_link), link(leg->foot_link), X, 0.05), kClearance)
            << leg->name << " ankle pitch " << pitch << ", roll " << q[roll.q_index];
      }
  }
}

TEST_F(Hrp2Model, ChestPitchAndYawKeepClearance) {
  // The chest's underside is an arc about the chest pitch axis with tangent chamfers: chest
  // pitch -5...30 deg (of its -5...60 deg range) and yaw -45...45 deg keep every non-adjacent
  // pair clear, the arms and head moving with the chest at their half-sitting angles.
  const Eigen::VectorXd q0 = standingConfiguration(profile(), model());
  std::set<int> moving;
  for (int l : subtreeLinks(model(), link("CHEST_LINK1"))) moving.insert(l);
  double worst = 1e300;
  std::string worst_at;
  for (double pitch : {-5.0, 5.0, 15.0, 22.0, 30.0})
    for (double yaw : {-45.0, 0.0, 45.0}) {
      Eigen::VectorXd q = q0;
      q[model().qIndex("CHEST_JOINT0")] = rad(yaw);
      q[model().qIndex("CHEST_JOINT1")] = rad(pitch);
      std::string pair;
      const double d = minClearance(q, moving, &pair);
      EXPECT_GE(d, kClearance) << "chest pitch " << pitch << ", yaw " << yaw << ": " << pair;
      if (d < worst) {
        worst = d;
        worst_at = pair + " at pitch " + std::to_string(pitch) + ", yaw " + std::to_string(yaw);
      }
    }
  std::cout << "[ info ] chest pitch and yaw: smallest clearance " << worst * 1000 << " mm ("
            << worst_at << ")\n";
}

}  // namespace
}  // namespace clearstep
