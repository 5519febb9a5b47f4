#pragma once
// The bundled HRP-2's feasibility mappings for the step-over planner's tests and benchmark.
//
// The committed table meshes/hrp2/feasibility.json is used when it exists. Until it is committed,
// a stand-in: rows of a computeFeasibility() run on the bundled model (default options except
// jobs = 1 and solve_phases_separately = false; 2026-12-14, 184 s), copied here as data -- they
// are the planner's inputs, not expected results.
#include <clearstep/geometry/profile.h>
#include <clearstep/geometry/robot_loader.h>
#include <clearstep/planner/feasibility.h>
#include <clearstep/planner/feasibility_lookup.h>
#include <clearstep/planner/step_over_planner.h>

#include <array>
#include <filesystem>
#include <memory>
#include <string>

namespace clearstep::test {

/** The stand-in rows: depth, h_max, step length, obstacle distance, waist x end of Phase 1,
 *  waist z, waist x start of Phase 3 (m). */
inline FeasibilityTable hrp2StandInTable() {
  static const double rows[][7] = {
      {0.01, 0.254519, 0.384558, 0.269557, 0.088317, 0.620857, 0.296241},
      {0.02, 0.246021, 0.39079, 0.265789, 0.087944, 0.617006, 0.302847},
      {0.03, 0.237753, 0.396872, 0.261871, 0.087578, 0.613138, 0.309293},
      {0.04, 0.229705, 0.402813, 0.257812, 0.08722, 0.60925, 0.315593},
      {0.05, 0.22187, 0.408624, 0.253623, 0.086869, 0.60534, 0.321755},
      {0.06, 0.214242, 0.414314, 0.249313, 0.086525, 0.601408, 0.327789},
      {0.07, 0.206814, 0.419891, 0.24489, 0.086186, 0.597451, 0.333704},
      {0.08, 0.199581, 0.425361, 0.24036, 0.085853, 0.593468, 0.339508},
      {0.09, 0.192537, 0.430732, 0.235731, 0.085526, 0.589458, 0.345206},
      {0.1, 0.185679, 0.436009, 0.231008, 0.085203, 0.585418, 0.350806},
      {0.11, 0.179001, 0.441197, 0.226196, 0.084885, 0.581349, 0.356312},
      {0.12, 0.172501, 0.446302, 0.221301, 0.084571, 0.577247, 0.361731},
      {0.13, 0.166173, 0.451328, 0.216327, 0.084261, 0.573112, 0.367066},
      {0.14, 0.160016, 0.456279, 0.211278, 0.083955, 0.568942, 0.372323},
      {0.15, 0.154025, 0.461158, 0.206157, 0.083653, 0.564735, 0.377505},
      {0.16, 0.148199, 0.465971, 0.20097, 0.083354, 0.56049, 0.382617},
      {0.17, 0.142535, 0.47072, 0.195719, 0.083058, 0.556204, 0.387661},
      {0.18, 0.13703, 0.475408, 0.190407, 0.082766, 0.551877, 0.392642},
      {0.19, 0.131682, 0.480038, 0.185037, 0.082476, 0.547505, 0.397563},
      {0.2, 0.12649, 0.484614, 0.179613, 0.082188, 0.543087, 0.402426},
      {0.21, 0.121453, 0.489138, 0.174137, 0.081903, 0.53862, 0.407235},
      {0.22, 0.116568, 0.493612, 0.168611, 0.081621, 0.534103, 0.411991},
      {0.23, 0.111834, 0.498039, 0.163038, 0.08134, 0.529533, 0.416699},
      {0.24, 0.10725, 0.502422, 0.157421, 0.081062, 0.524907, 0.421361},
      {0.25, 0.102816, 0.506763, 0.151762, 0.080785, 0.520222, 0.425978},
      {0.26, 0.098521, 0.509585, 0.144584, 0.080605, 0.517119, 0.42898},
      {0.27, 0.094393, 0.515326, 0.140325, 0.080236, 0.510664, 0.43509},
      {0.28, 0.090399, 0.520602, 0.135601, 0.079897, 0.504557, 0.440705},
      {0.29, 0.086249, 0.531528, 0.136378, 0.079188, 0.491335, 0.45234},
      {0.3, 0.080767, 0.540602, 0.135601, 0.078864, 0.475861, 0.461738},
  };
  FeasibilityTable t;
  t.robot_name = "HRP2";
  t.generator = "test stand-in (computeFeasibility rows copied into the test)";
  for (const auto& r : rows) {
    FeasibilityRow row;
    row.depth = r[0];
    row.h_max = r[1];
    row.step_length = r[2];
    row.obstacle_distance = r[3];
    row.waist_x_end_phase1 = r[4];
    row.waist_z_end_phase1 = r[5];
    row.waist_x_start_phase3 = r[6];
    t.rows.push_back(row);
  }
  return t;
}

/** The bundled HRP-2 with its profile and feasibility lookup, loaded once. */
struct Hrp2Planning {
  RobotModel model;
  RobotProfile profile;
  FeasibilityLookup lookup;
  bool committed_table = false;  ///< the lookup is meshes/hrp2/feasibility.json, not the stand-in

  explicit Hrp2Planning(const std::string& meshes)
      : model(loadRobot(meshes + "/hrp2/hrp2.urdf")),
        profile(loadProfile(meshes + "/hrp2/hrp2_profile.json", model)) {
    const std::string table = meshes + "/hrp2/feasibility.json";
    committed_table = std::filesystem::exists(table);
    lookup = feasibilityLookup(committed_table ? readFeasibilityTable(table) : hrp2StandInTable());
  }
};

/** The paper's method as written: the 2D check on the profile's planar sagittal outline only,
 *  the waist above the stance sole and at constant height in Phases 1 and 3. Its 50 x 150 mm
 *  plan on the bundled HRP-2 passes the method's own checks but not the verifier (the rear shank
 *  sweeps within 10 mm of the near top edge as the rear foot lifts); these tests check the
 *  method's properties on the plan the method itself makes. tests/verify/test_verify_planned.cpp
 *  covers the defaults. */
inline StepOverOptions paperOptions() {
  StepOverOptions o;
  o.sagittal_meshes = false;
  o.single_support_com_margin = 0.0;
  o.phase3_waist_lift = 0.0;
  o.phase3_lift_follows_foot = false;
  o.swing_fold_max_raise = 0.0;
  o.shank_collision_max_raise = 0.0;
  // Step 7's margin as it was chosen for the constant-height waist: the default 30 deg is tuned
  // together with the Phase-3 lift (StepOverOptions::ankle_limit_margin), and without that lift
  // 25 deg or more leaves this box without a plan.
  o.ankle_limit_margin = 20.0 * 3.14159265358979323846 / 180.0;
  o.waist_yaw = 0.0;  // the paper's waist keeps its orientation
  return o;
}

/** The options with which the paper's Fig. 8 box (50 x 200 mm) plans on the bundled HRP-2
 *  (found by a random search over the planner's options, 6 of 120 combinations planned; this
 *  is the shortest of the working sets): the pelvis turned 20 deg toward the swing hip
 *  (StepOverOptions::waist_yaw), a 5 mm sagittal clearance, 10 mm step-8 margins and an 80 mm
 *  Phase-3 lift. The clearance cannot be the default 10 mm: eq. (3) puts the landing heel
 *  (s_l - w - d1 - d2)(1 - r_h)/2 = 5.9 mm from the far face at r_h = 0.90. */
inline StepOverOptions fig8Options() {
  StepOverOptions o;
  o.waist_yaw = 20.0 * 3.14159265358979323846 / 180.0;
  o.sagittal_clearance = 0.005;
  o.interior.delta_x = o.interior.delta_z = o.interior.delta_x_far = o.interior.delta_z_far = 0.01;
  o.phase3_waist_lift = 0.08;
  return o;
}

}  // namespace clearstep::test
