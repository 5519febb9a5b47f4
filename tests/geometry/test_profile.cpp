// Robot profile reader: the bundled HRP-2 profile, the HRP-4C profile, and clear errors.
#include <clearstep/geometry/kinematics.h>
#include <clearstep/geometry/leg_ik.h>
#include <clearstep/geometry/model_summary.h>
#include <clearstep/geometry/profile.h>
#include <clearstep/geometry/robot_loader.h>

#include "test_support.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>

namespace clearstep {
namespace {

using ::testing::HasSubstr;

nlohmann::json readJson(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

class Hrp2Profile : public ::testing::Test {
 protected:
  void SetUp() override { model_ = std::make_unique<RobotModel>(loadRobot(test::hrp2Urdf())); }

  std::string errorFor(const nlohmann::json& doc) {
    test::ScratchDir dir("profile");
    test::writeFile(dir.file("p.json"), doc.dump());
    try {
      loadProfile(dir.file("p.json"), *model_);
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "(no error)";
  }
  std::unique_ptr<RobotModel> model_;
};

TEST_F(Hrp2Profile, LoadsAndNamesEverything) {
  const RobotProfile p = loadProfile(test::hrp2Profile(), *model_);
  EXPECT_EQ(p.robot_name, "HRP2");
  EXPECT_EQ(p.right_leg.joints.size(), 6u);
  EXPECT_NEAR(p.toe_length + p.heel_length, 0.2406, 1e-12);
  EXPECT_NEAR(p.ankle_height, 0.105, 1e-12);
  EXPECT_NEAR(p.sole_width, 0.138, 1e-12);
  // Exclusions are exactly the parent-child pairs, each with a reason.
  EXPECT_EQ(p.self_collision_exclusions.size(), model_->joints().size());
  for (const Joint& j : model_->joints())
    EXPECT_TRUE(isExcludedPair(p, model_->links()[static_cast<std::size_t>(j.parent_link)].name,
                               model_->links()[static_cast<std::size_t>(j.child_link)].name))
        << j.name;
  EXPECT_FALSE(isExcludedPair(p, "RLEG_LINK5", "LLEG_LINK5"));
  for (const LegProfile* leg : {&p.right_leg, &p.left_leg})
    EXPECT_TRUE(makeLegChain(*model_, p, *leg).analytic) << leg->name;
}

TEST_F(Hrp2Profile, ErrorsNameFileFieldAndValue) {
  const nlohmann::json good = readJson(test::hrp2Profile());
  auto with = [&](auto edit) {
    nlohmann::json d = good;
    edit(d);
    return errorFor(d);
  };
  EXPECT_THAT(with([](auto& d) { d["schema"] = "clearstep-profile/9"; }),
              HasSubstr("field 'schema' is 'clearstep-profile/9'"));
  EXPECT_THAT(with([](auto& d) { d["legs"]["right"]["joints"][3] = "NOPE"; }),
              HasSubstr("legs.right.joints[3]' names joint 'NOPE'"));
  EXPECT_THAT(with([](auto& d) {
                std::swap(d["legs"]["left"]["joints"][0], d["legs"]["left"]["joints"][1]);
              }),
              HasSubstr("legs.left.joints' must be the moving joints"));
  EXPECT_THAT(with([](auto& d) { d["foot"]["toe_length"] = -0.1; }),
              HasSubstr("field 'foot.toe_length' must be in (0, 10] m, got -0.1"));
  EXPECT_THAT(with([](auto& d) { d["foot"].erase("sole_width"); }),
              HasSubstr("field 'foot.sole_width' is missing"));
  EXPECT_THAT(with([](auto& d) { d["robot"] = "HRP3"; }), HasSubstr("URDF robot is 'HRP2'"));
  EXPECT_THAT(with([](auto& d) { d["standing_posture"]["joints_deg"]["RLEG_JOINT3"] = 170.0; }),
              HasSubstr("outside the joint's limits"));
  EXPECT_THAT(with([](auto& d) {
                d["sagittal_outline"]["shank"] = nlohmann::json::array({{0, 0}});
              }),
              HasSubstr("sagittal_outline.shank"));
  const std::string e = with([](auto& d) { d["waist_link"] = "RLEG_LINK0"; });
  EXPECT_THAT(e, HasSubstr("p.json"));
  EXPECT_THAT(e, HasSubstr("root link"));
}

TEST(Hrp4cProfile, LoadsAndItsLegsAreAnalytic) {
  CLEARSTEP_REQUIRE_SHARED_MODELS();
  RobotLoadOptions opt;
  opt.packages["hrp4c_description"] = test::hrp4cDir();
  const RobotModel m = loadRobot(test::hrp4cDir() + "/urdf/HRP4Cmain.urdf", opt);
  const RobotProfile p =
      loadProfile(std::string(CLEARSTEP_MESHES_DIR) + "/hrp4c/hrp4c_profile.json", m);
  for (const LegProfile* leg : {&p.right_leg, &p.left_leg})
    EXPECT_TRUE(makeLegChain(m, p, *leg).analytic) << leg->name;
  // Standing: both soles on the floor at the stated waist height (computed to 1e-6).
  const Eigen::Isometry3d X_WB = standingBasePose(m, p);
  EXPECT_NEAR(X_WB.translation().z(), p.standing_waist_height, 1e-6);
  const auto X = forwardKinematics(m, X_WB, standingConfiguration(p, m));
  for (const LegProfile* leg : {&p.right_leg, &p.left_leg})
    EXPECT_NEAR(
        (X[static_cast<std::size_t>(m.linkIndex(leg->foot_link))] * leg->X_FS).translation().z(),
        0.0, 1e-9);
  // The foot meshes rest on the floor: the lowest collision point is within 1 mm of z = 0.
  EXPECT_NEAR(collisionBoundingBox(m, X).min().z(), 0.0, 1e-3);
  const ModelSummary s = summarize(m, &p);
  ASSERT_TRUE(s.share_outside_legs.has_value());
  EXPECT_GT(*s.share_outside_legs, 0.4);
  EXPECT_LT(*s.share_outside_legs, 0.8);
}

}  // namespace
}  // namespace clearstep
