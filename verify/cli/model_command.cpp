// `clearstep model`: a robot's summary.
#include "model_command.h"

#include "robot_options.h"

#include <clearstep/geometry/model_summary.h>

#include <nlohmann/json.hpp>

#include <iomanip>
#include <iostream>
#include <memory>

namespace clearstep::cli {

namespace {

nlohmann::json boxJson(const Eigen::AlignedBox3d& b) {
  if (b.isEmpty()) return nullptr;  // no collision geometry
  return {{"min", {b.min().x(), b.min().y(), b.min().z()}},
          {"max", {b.max().x(), b.max().y(), b.max().z()}},
          {"size", {b.sizes().x(), b.sizes().y(), b.sizes().z()}}};
}

void printBox(std::ostream& out, const char* label, const Eigen::AlignedBox3d& b) {
  if (b.isEmpty()) {
    out << "  " << label << ": none (no collision geometry)\n";
    return;
  }
  out << std::fixed << std::setprecision(4) << "  " << label << ": x [" << b.min().x() << ", "
      << b.max().x() << "]  y [" << b.min().y() << ", " << b.max().y() << "]  z [" << b.min().z()
      << ", " << b.max().z() << "] m  (size " << b.sizes().x() << " x " << b.sizes().y() << " x "
      << b.sizes().z() << ")\n";
}

void printText(const LoadedRobot& robot, const ModelSummary& s) {
  std::ostream& out = std::cout;
  const RobotModel& m = robot.model;
  out << "robot " << s.name << "  (" << s.source << ")\n";
  if (robot.profile) out << "profile " << robot.profile->source << "\n";
  out << s.links << " links, " << s.moving_joints << " moving joints, " << s.fixed_joints
      << " fixed joints\n";
  out << std::fixed << std::setprecision(3) << "total mass " << s.total_mass << " kg";
  if (s.share_outside_legs)
    out << "; legs " << *s.leg_mass << " kg; share outside the legs " << std::setprecision(1)
        << 100 * *s.share_outside_legs << " %";
  out << "\n\njoints (name, type, parent -> child, limits):\n";
  for (const Joint& j : m.joints()) {
    out << "  " << std::left << std::setw(22) << j.name << std::setw(11) << toString(j.type)
        << m.links()[static_cast<std::size_t>(j.parent_link)].name << " -> "
        << m.links()[static_cast<std::size_t>(j.child_link)].name;
    if (j.limits.has_position_limits)
      out << std::setprecision(1) << "  [" << j.limits.lower * 180 / M_PI << ", "
          << j.limits.upper * 180 / M_PI << "] deg";
    out << std::right << "\n";
  }
  out << "\nmeshes (link, role, triangles, source):\n";
  for (const MeshSummary& ms : s.meshes)
    out << "  " << std::left << std::setw(22) << ms.link << std::setw(10) << ms.role << std::right
        << std::setw(7) << ms.triangles << "  " << ms.source << "\n";
  out << "collision triangles in all: " << s.collision_triangles << "\n\n";
  out << "bounding box of the collision geometry:\n";
  printBox(out, "zero posture, base at origin", s.bbox_zero);
  if (s.bbox_standing) printBox(out, "standing posture, feet on floor", *s.bbox_standing);
  out << "\n" << s.warnings.size() << " warning(s)\n";
  for (const std::string& w : s.warnings) out << "  warning: " << w << "\n";
}

void printJson(const LoadedRobot& robot, const ModelSummary& s) {
  nlohmann::json j;
  j["robot"] = s.name;
  j["source"] = s.source;
  j["profile"] = robot.profile ? nlohmann::json(robot.profile->source) : nlohmann::json(nullptr);
  j["links"] = s.links;
  j["moving_joints"] = s.moving_joints;
  j["fixed_joints"] = s.fixed_joints;
  j["total_mass_kg"] = s.total_mass;
  j["leg_mass_kg"] = s.leg_mass ? nlohmann::json(*s.leg_mass) : nlohmann::json(nullptr);
  j["share_outside_legs"] =
      s.share_outside_legs ? nlohmann::json(*s.share_outside_legs) : nlohmann::json(nullptr);
  nlohmann::json joints = nlohmann::json::array();
  for (const Joint& jt : robot.model.joints()) {
    nlohmann::json e{{"name", jt.name},
                     {"type", toString(jt.type)},
                     {"parent", robot.model.links()[static_cast<std::size_t>(jt.parent_link)].name},
                     {"child", robot.model.links()[static_cast<std::size_t>(jt.child_link)].name}};
    if (jt.limits.has_position_limits) e["limits_rad"] = {jt.limits.lower, jt.limits.upper};
    e["velocity_limit"] = jt.limits.velocity;
    joints.push_back(e);
  }
  j["joints"] = joints;
  nlohmann::json meshes = nlohmann::json::array();
  for (const MeshSummary& ms : s.meshes)
    meshes.push_back({{"link", ms.link},
                      {"role", ms.role},
                      {"source", ms.source},
                      {"triangles", ms.triangles},
                      {"hash", ms.hash}});
  j["meshes"] = meshes;
  j["collision_triangles"] = s.collision_triangles;
  j["bbox_zero_posture_m"] = boxJson(s.bbox_zero);
  j["bbox_standing_m"] = s.bbox_standing ? boxJson(*s.bbox_standing) : nlohmann::json(nullptr);
  j["warnings"] = s.warnings;
  std::cout << j.dump(2) << "\n";
}

}  // namespace

void addModelCommand(CLI::App& app, int* exit_code) {
  auto options = std::make_shared<RobotOptions>();
  auto json = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand(
      "model",
      "Print a robot's summary: links, joints, masses, meshes with triangle counts, bounding "
      "boxes at zero and standing posture, and every warning. Without --robot: the bundled HRP-2.");
  addRobotOptions(*cmd, *options);
  cmd->add_flag("--json", *json, "Print the summary as JSON");
  cmd->callback([options, json, exit_code] {
    const LoadedRobot robot = loadSelectedRobot(*options);
    const ModelSummary s = summarize(robot.model, robot.profile ? &*robot.profile : nullptr);
    if (*json)
      printJson(robot, s);
    else
      printText(robot, s);
    *exit_code = kSafe;
  });
}

}  // namespace clearstep::cli
