#include <clearstep/geometry/kinematics.h>
#include <clearstep/geometry/model_summary.h>

namespace clearstep {

Eigen::AlignedBox3d collisionBoundingBox(const RobotModel& model,
                                         const std::vector<Eigen::Isometry3d>& X_WL) {
  Eigen::AlignedBox3d box;  // empty
  for (std::size_t l = 0; l < model.links().size(); ++l)
    for (const LinkGeometry& g : model.links()[l].collision)
      box.extend(boundingBox(*g.mesh, X_WL.at(l) * g.X_LG));
  return box;
}

std::vector<int> legLinks(const RobotModel& model, const RobotProfile& profile) {
  std::vector<int> out;
  for (const LegProfile* leg : {&profile.right_leg, &profile.left_leg}) {
    const int first =
        model.joints()[static_cast<std::size_t>(model.jointIndex(leg->joints.front()))].child_link;
    for (int l : subtreeLinks(model, first)) out.push_back(l);
  }
  return out;
}

Eigen::Isometry3d standingBasePose(const RobotModel& model, const RobotProfile& profile) {
  const auto X_WL = forwardKinematics(model, Eigen::Isometry3d::Identity(),
                                      standingConfiguration(profile, model));
  double z = 0;
  for (const LegProfile* leg : {&profile.right_leg, &profile.left_leg})
    z += (X_WL[static_cast<std::size_t>(model.linkIndex(leg->foot_link))] * leg->X_FS)
             .translation()
             .z();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation().z() = -0.5 * z;
  return X;
}

ModelSummary summarize(const RobotModel& model, const RobotProfile* profile) {
  ModelSummary s;
  s.name = model.name();
  s.source = model.source();
  s.links = model.links().size();
  s.moving_joints = static_cast<std::size_t>(model.nq());
  s.fixed_joints = model.joints().size() - s.moving_joints;
  s.total_mass = model.totalMass();
  for (const Link& l : model.links()) {
    for (const auto& [role, geoms] :
         {std::pair<const char*, const std::vector<LinkGeometry>*>{"collision", &l.collision},
          {"visual", &l.visual}})
      for (const LinkGeometry& g : *geoms) {
        s.meshes.push_back({l.name, role, g.source, g.mesh->triangles.size(), g.hash});
        if (std::string(role) == "collision") s.collision_triangles += g.mesh->triangles.size();
      }
  }
  s.bbox_zero = collisionBoundingBox(
      model, forwardKinematics(model, Eigen::Isometry3d::Identity(), model.zeroConfiguration()));
  if (profile) {
    double leg_mass = 0;
    for (int l : legLinks(model, *profile))
      leg_mass += model.links()[static_cast<std::size_t>(l)].inertial.mass;
    s.leg_mass = leg_mass;
    if (s.total_mass > 0) s.share_outside_legs = (s.total_mass - leg_mass) / s.total_mass;
    s.bbox_standing =
        collisionBoundingBox(model, forwardKinematics(model, standingBasePose(model, *profile),
                                                      standingConfiguration(*profile, model)));
  }
  s.warnings = model.warnings();
  return s;
}

}  // namespace clearstep
