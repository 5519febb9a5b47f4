// URDF and mesh loading: real third-party model, unit/up-axis handling, and clear errors.
#include <clearstep/geometry/kinematics.h>
#include <clearstep/geometry/mesh_io.h>
#include <clearstep/geometry/model_summary.h>
#include <clearstep/geometry/robot_loader.h>

#include "test_support.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

namespace clearstep {
namespace {

using test::ScratchDir;
using test::writeFile;
using ::testing::HasSubstr;

// A COLLADA box with corners (0,0,0) and (a,b,c) written by hand (independent of writeCollada).
std::string colladaBox(double a, double b, double c, const std::string& up,
                       const std::string& unit_meter) {
  std::string pos;
  for (int i = 0; i < 8; ++i)
    pos += std::to_string((i & 1) ? a : 0.0) + " " + std::to_string((i & 2) ? b : 0.0) + " " +
           std::to_string((i & 4) ? c : 0.0) + " ";
  // 12 triangles over the 8 corners (winding irrelevant for the size checks).
  const std::string idx = "0 2 1 1 2 3 4 5 6 5 7 6 0 1 4 1 5 4 2 6 3 3 6 7 0 4 2 2 4 6 1 3 5 3 7 5";
  return R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="u" meter=")" +
         unit_meter + R"("/><up_axis>)" + up + R"(</up_axis></asset>
  <library_geometries><geometry id="g" name="g"><mesh>
    <source id="p"><float_array id="pa" count="24">)" +
         pos + R"(</float_array>
      <technique_common><accessor source="#pa" count="8" stride="3">
        <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
      </accessor></technique_common></source>
    <vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
    <triangles count="12"><input semantic="VERTEX" source="#v" offset="0"/><p>)" +
         idx + R"(</p></triangles>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="s"><node id="n" name="n">
    <instance_geometry url="#g"/></node></visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>
)";
}

std::string urdfWithMesh(const std::string& filename, const std::string& scale = "1 1 1",
                         const std::string& origin = "0 0 0") {
  return R"(<?xml version="1.0"?>
<robot name="r">
  <link name="base">
    <inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <collision><origin xyz=")" +
         origin + R"(" rpy="0 0 0"/><geometry><mesh filename=")" + filename + R"(" scale=")" +
         scale + R"("/></geometry></collision>
  </link>
</robot>
)";
}

Eigen::AlignedBox3d baseBox(const RobotModel& m) {
  return collisionBoundingBox(
      m, forwardKinematics(m, Eigen::Isometry3d::Identity(), m.zeroConfiguration()));
}

// Debian's assimp stores coordinates as float (ai_real = float), and binary STL is float32:
// loaded vertices carry a relative error of about 6e-8.
constexpr double kFloatTol = 1e-7;

void expectSize(const Eigen::AlignedBox3d& box, const Eigen::Vector3d& size) {
  EXPECT_NEAR(box.sizes().x(), size.x(), kFloatTol);
  EXPECT_NEAR(box.sizes().y(), size.y(), kFloatTol);
  EXPECT_NEAR(box.sizes().z(), size.z(), kFloatTol);
}

TEST(MeshLoader, ZUpColladaKeepsItsCoordinates) {
  ScratchDir dir("zup");
  writeFile(dir.file("box.dae"), colladaBox(0.1, 0.2, 0.3, "Z_UP", "1"));
  const TriangleMesh m = loadMesh(dir.file("box.dae"));
  EXPECT_EQ(m.vertices.size(), 8u);
  EXPECT_EQ(m.triangles.size(), 12u);
  expectSize(boundingBox(m), {0.1, 0.2, 0.3});
}

TEST(MeshLoader, UpAxisIsIgnoredLikeRosTools) {
  // Same vertex data declared Y_UP: assimp would rotate it; the cleared root transform keeps the
  // file's coordinates, as rviz does.
  ScratchDir dir("yup");
  writeFile(dir.file("box.dae"), colladaBox(0.1, 0.2, 0.3, "Y_UP", "1"));
  expectSize(boundingBox(loadMesh(dir.file("box.dae"))), {0.1, 0.2, 0.3});
}

TEST(MeshLoader, ColladaUnitIsApplied) {
  ScratchDir dir("mm");
  writeFile(dir.file("box.dae"), colladaBox(100, 200, 300, "Z_UP", "0.001"));
  expectSize(boundingBox(loadMesh(dir.file("box.dae"))), {0.1, 0.2, 0.3});
}

TEST(RobotLoader, MillimetreStlWithUrdfScale) {
  ScratchDir dir("stl");
  std::filesystem::create_directories(dir.path() / "meshes");
  writeStl(scaled(makeBox({0.1, 0.2, 0.3}), Eigen::Vector3d::Constant(1000.0)),
           dir.file("meshes/box_mm.stl"), "box");
  writeFile(dir.file("r.urdf"), urdfWithMesh("meshes/box_mm.stl", "0.001 0.001 0.001"));
  const RobotModel m = loadRobot(dir.file("r.urdf"));
  ASSERT_EQ(m.links().size(), 1u);
  ASSERT_EQ(m.links()[0].collision.size(), 1u);
  expectSize(baseBox(m), {0.1, 0.2, 0.3});
}

TEST(RobotLoader, CollisionOriginIsApplied) {
  ScratchDir dir("origin");
  writeFile(dir.file("box.dae"), colladaBox(0.1, 0.2, 0.3, "Z_UP", "1"));
  writeFile(dir.file("r.urdf"), urdfWithMesh("box.dae", "1 1 1", "1 2 3"));
  const Eigen::AlignedBox3d box = baseBox(loadRobot(dir.file("r.urdf")));
  EXPECT_NEAR(box.min().x(), 1.0, kFloatTol);
  EXPECT_NEAR(box.min().y(), 2.0, kFloatTol);
  EXPECT_NEAR(box.min().z(), 3.0, kFloatTol);
}

TEST(RobotLoader, PackageUriResolvesThroughPackageMap) {
  ScratchDir dir("pkg");
  writeFile(dir.file("pkgroot/meshes/box.dae"), colladaBox(0.1, 0.1, 0.1, "Z_UP", "1"));
  writeFile(dir.file("urdf/r.urdf"), urdfWithMesh("package://mypkg/meshes/box.dae"));
  RobotLoadOptions opt;
  EXPECT_THAT([&] { loadRobot(dir.file("urdf/r.urdf"), opt); },
              ::testing::ThrowsMessage<std::runtime_error>(HasSubstr("package 'mypkg'")));
  opt.packages["mypkg"] = dir.file("pkgroot");
  const RobotModel m = loadRobot(dir.file("urdf/r.urdf"), opt);
  EXPECT_EQ(m.links()[0].collision.size(), 1u);
}

// ---- errors: each names the file and the element -------------------------------------------

std::string loadError(const std::string& urdf_text, const ScratchDir& dir) {
  writeFile(dir.file("bad.urdf"), urdf_text);
  try {
    loadRobot(dir.file("bad.urdf"));
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(no error)";
}

std::string twoLinks(const std::string& joint) {
  return R"(<?xml version="1.0"?><robot name="r">
  <link name="a"/><link name="b"/>)" +
         joint + "</robot>";
}

TEST(RobotLoaderErrors, MissingMeshNamesFileLinkAndUri) {
  ScratchDir dir("missing");
  const std::string e = loadError(urdfWithMesh("meshes/nothere.stl"), dir);
  EXPECT_THAT(e, HasSubstr("bad.urdf"));
  EXPECT_THAT(e, HasSubstr("link 'base' <collision> 0"));
  EXPECT_THAT(e, HasSubstr("meshes/nothere.stl"));
  EXPECT_THAT(e, HasSubstr("not found"));
}

TEST(RobotLoaderErrors, ZeroAxisNamesJoint) {
  ScratchDir dir("axis");
  const std::string e =
      loadError(twoLinks(R"(<joint name="j" type="revolute"><parent link="a"/><child link="b"/>
        <axis xyz="0 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>)"),
                dir);
  EXPECT_THAT(e, HasSubstr("bad.urdf"));
  EXPECT_THAT(e, HasSubstr("joint 'j'"));
  EXPECT_THAT(e, HasSubstr("is zero"));
}

TEST(RobotLoaderErrors, NanOriginNamesJoint) {
  ScratchDir dir("nan");
  const std::string e =
      loadError(twoLinks(R"(<joint name="j" type="fixed"><parent link="a"/><child link="b"/>
        <origin xyz="0 nan 0" rpy="0 0 0"/></joint>)"),
                dir);
  EXPECT_THAT(e, HasSubstr("bad.urdf"));
  // urdfdom refuses "nan" while parsing, or we refuse the parsed value: either way the joint
  // and the offending value are named.
  EXPECT_THAT(e, ::testing::AnyOf(HasSubstr("joint 'j'"), HasSubstr("j")));
  EXPECT_THAT(e, ::testing::AnyOf(HasSubstr("nan"), HasSubstr("non-finite")));
}

TEST(RobotLoaderErrors, CycleIsReported) {
  ScratchDir dir("cycle");
  const std::string e = loadError(R"(<?xml version="1.0"?><robot name="r">
    <link name="a"/><link name="b"/>
    <joint name="ab" type="fixed"><parent link="a"/><child link="b"/></joint>
    <joint name="ba" type="fixed"><parent link="b"/><child link="a"/></joint></robot>)",
                                  dir);
  EXPECT_THAT(e, HasSubstr("bad.urdf"));
  EXPECT_THAT(e, ::testing::AnyOf(HasSubstr("cycle"), HasSubstr("root")));
}

TEST(RobotLoaderErrors, MissingChildLink) {
  ScratchDir dir("child");
  const std::string e = loadError(
      twoLinks(R"(<joint name="j" type="fixed"><parent link="a"/><child link="zz"/></joint>)"),
      dir);
  EXPECT_THAT(e, HasSubstr("bad.urdf"));
  EXPECT_THAT(e, HasSubstr("zz"));
}

TEST(RobotLoaderErrors, NotXml) {
  ScratchDir dir("xml");
  const std::string e = loadError("this is not xml <<<", dir);
  EXPECT_THAT(e, HasSubstr("bad.urdf"));
  EXPECT_THAT(e, HasSubstr("not a valid URDF"));
}

TEST(RobotLoaderErrors, NegativeMassNamesLinkAndValue) {
  ScratchDir dir("mass");
  const std::string e = loadError(R"(<?xml version="1.0"?><robot name="r"><link name="a">
    <inertial><mass value="-2"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    </link></robot>)",
                                  dir);
  EXPECT_THAT(e, HasSubstr("bad.urdf"));
  EXPECT_THAT(e, HasSubstr("link 'a'"));
  EXPECT_THAT(e, HasSubstr("-2"));
}

TEST(RobotLoaderErrors, MeshOutsideRootsIsRefused) {
  ScratchDir dir("escape");
  writeFile(dir.file("outside/box.dae"), colladaBox(0.1, 0.1, 0.1, "Z_UP", "1"));
  writeFile(dir.file("model/r.urdf"), urdfWithMesh("../outside/box.dae"));
  for (const std::string& uri : {std::string("../outside/box.dae"), dir.file("outside/box.dae"),
                                 "file://" + dir.file("outside/box.dae")}) {
    writeFile(dir.file("model/r.urdf"), urdfWithMesh(uri));
    try {
      loadRobot(dir.file("model/r.urdf"));
      ADD_FAILURE() << uri << " was accepted";
    } catch (const std::runtime_error& e) {
      EXPECT_THAT(e.what(), HasSubstr("outside the allowed roots")) << uri;
    }
  }
  // A symlink inside the root pointing out of it is refused too.
  std::filesystem::create_symlink(dir.file("outside/box.dae"), dir.file("model/link.dae"));
  writeFile(dir.file("model/r.urdf"), urdfWithMesh("link.dae"));
  EXPECT_THAT([&] { loadRobot(dir.file("model/r.urdf")); },
              ::testing::ThrowsMessage<std::runtime_error>(HasSubstr("outside the allowed roots")));
  // Declared as a search root, the same mesh is accepted.
  RobotLoadOptions opt;
  opt.search_roots.push_back(dir.file("outside"));
  EXPECT_NO_THROW(loadRobot(dir.file("model/r.urdf"), opt));
}

TEST(RobotLoaderErrors, UnreadableMeshNamesIt) {
  ScratchDir dir("garbage");
  writeFile(dir.file("junk.stl"), std::string(10, '\x01'));
  const std::string e = loadError(urdfWithMesh("junk.stl"), dir);
  EXPECT_THAT(e, HasSubstr("junk.stl"));
  EXPECT_THAT(e, HasSubstr("link 'base'"));
}

TEST(RobotLoaderErrors, MeshOverTriangleLimit) {
  ScratchDir dir("limit");
  writeStl(makeSphere(1.0, 16, 32), dir.file("s.stl"), "s");
  writeFile(dir.file("r.urdf"), urdfWithMesh("s.stl"));
  RobotLoadOptions opt;
  opt.mesh_limits.max_triangles = 100;
  EXPECT_THAT([&] { loadRobot(dir.file("r.urdf"), opt); },
              ::testing::ThrowsMessage<std::runtime_error>(HasSubstr("max_triangles")));
}

// ---- the real third-party humanoid --------------------------------------------------------

TEST(Hrp4c, AllLinksAndMeshesLoadWithPlausibleSize) {
  CLEARSTEP_REQUIRE_SHARED_MODELS();
  const std::string dir = test::hrp4cDir();
  RobotLoadOptions opt;
  opt.packages["hrp4c_description"] = dir;
  const RobotModel m = loadRobot(dir + "/urdf/HRP4Cmain.urdf", opt);
  EXPECT_EQ(m.links().size(), 43u);
  std::size_t meshes = 0;
  for (const Link& l : m.links())
    for (const LinkGeometry& g : l.collision) {
      EXPECT_TRUE(std::filesystem::exists(g.source)) << g.source;
      EXPECT_GT(g.mesh->triangles.size(), 0u) << l.name;
      ++meshes;
    }
  EXPECT_EQ(meshes, 43u);
  const auto X_WL = forwardKinematics(m, Eigen::Isometry3d::Identity(), m.zeroConfiguration());
  const Eigen::AlignedBox3d box = collisionBoundingBox(m, X_WL);
  EXPECT_GT(box.sizes().z(), 1.45);
  EXPECT_LT(box.sizes().z(), 1.75);
  EXPECT_LT(box.sizes().x(), 0.6);
  EXPECT_LT(box.sizes().y(), 0.8);
  // Feet at the bottom: the lowest collision geometry belongs to an ankle link, and the head
  // links are near the top.
  double lowest = 1e9;
  std::string lowest_link;
  for (std::size_t l = 0; l < m.links().size(); ++l)
    for (const LinkGeometry& g : m.links()[l].collision) {
      const double z = boundingBox(*g.mesh, X_WL[l] * g.X_LG).min().z();
      if (z < lowest) lowest = z, lowest_link = m.links()[l].name;
    }
  EXPECT_THAT(lowest_link, HasSubstr("ANKLE"));
  EXPECT_NEAR(lowest, box.min().z(), 1e-12);
  const int neck = m.linkIndex("NECK_P_LINK");
  EXPECT_GT(X_WL[static_cast<std::size_t>(neck)].translation().z(), box.min().z() + 1.2);
}

TEST(Hrp4c, PackageFoundByDirectoryNameWithWarning) {
  CLEARSTEP_REQUIRE_SHARED_MODELS();
  const RobotModel m = loadRobot(test::hrp4cDir() + "/urdf/HRP4Cmain.urdf");
  EXPECT_EQ(m.links().size(), 43u);
  bool warned = false;
  for (const std::string& w : m.warnings())
    warned |= w.find("package 'hrp4c_description'") != std::string::npos;
  EXPECT_TRUE(warned);
}

}  // namespace
}  // namespace clearstep
