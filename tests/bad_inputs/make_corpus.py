#!/usr/bin/env python3
"""Writes the bad-input corpus (tests/bad_inputs/) and its manifest cases.json.

Run from anywhere: python3 tests/bad_inputs/make_corpus.py. The files are committed; this script
documents how each was made and regenerates them. Every case is run by
tests/verify/test_bad_inputs.cpp through the `clearstep` binary (no shell): it checks the exit
code, that the output names the file, the element or field and the value, that the process was
not killed by a signal, that it ended within the hang guard, and that a requested output file
(pre-filled with a sentinel) is left intact with no temporary file beside it.

Placeholders in args and expect: {corpus} = this directory (canonical), {hrp2} = the bundled
meshes/hrp2 directory, {out} = a fresh scratch directory per case.
"""
import json
import os
import struct

HERE = os.path.dirname(os.path.abspath(__file__))
cases = []


def write(rel, data, mode="w"):
    path = os.path.join(HERE, rel)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "wb" if isinstance(data, bytes) else "w") as f:
        f.write(data)
    return rel


def case(name, args, expect, exit=2, output=None, note=""):
    c = {"name": name, "args": args, "exit": exit, "expect": expect}
    if output:
        c["output"] = output
    if note:
        c["note"] = note
    cases.append(c)


# ------------------------------------------------------------------------------------------
# Meshes (read through a URDF: `clearstep model --robot urdf/mesh_*.urdf`)
# ------------------------------------------------------------------------------------------

BOX_V = [(x, y, z) for z in (0, 0.1) for y in (0, 0.1) for x in (0, 0.1)]
BOX_T = [(0, 2, 1), (1, 2, 3), (4, 5, 6), (5, 7, 6), (0, 1, 4), (1, 5, 4),
         (2, 6, 3), (3, 6, 7), (0, 4, 2), (2, 4, 6), (1, 3, 5), (3, 7, 5)]


def ascii_stl(tris, name="m"):
    out = ["solid " + name]
    for t in tris:
        out.append("  facet normal 0 0 0\n    outer loop")
        for v in t:
            out.append("      vertex %s %s %s" % tuple(str(c) for c in v))
        out.append("    endloop\n  endfacet")
    out.append("endsolid " + name)
    return "\n".join(out) + "\n"


def binary_stl(tris, claimed=None):
    data = b"clearstep bad-input corpus".ljust(80, b" ")
    data += struct.pack("<I", len(tris) if claimed is None else claimed)
    for t in tris:
        data += struct.pack("<3f", 0, 0, 0)
        for v in t:
            data += struct.pack("<3f", *v)
        data += b"\0\0"
    return data


box_tris = [tuple(BOX_V[i] for i in t) for t in BOX_T]
write("urdf/meshes/box.stl", ascii_stl(box_tris, "box"))
write("urdf/meshes/truncated.stl", binary_stl(box_tris)[: 84 + 50 * 5 + 17])
write("urdf/meshes/truncated_ascii.stl", ascii_stl(box_tris, "box")[:700])
# Deterministic garbage (an LCG), 1000 bytes.
g, x = bytearray(), 12345
for _ in range(1000):
    x = (1103515245 * x + 12345) % (1 << 31)
    g.append((x >> 16) & 0xFF)
write("urdf/meshes/garbage.stl", bytes(g))
write("urdf/meshes/garbage.dae", bytes(g))
write("urdf/meshes/empty.stl", b"")
write("urdf/meshes/no_triangles.stl", "solid empty\nendsolid empty\n")
write("urdf/meshes/points.xyz", "0 0 0\n1 0 0\n0 1 0\n")
write("urdf/meshes/nan_vertex.stl",
      ascii_stl(box_tris[:11] + [((0.1, 0, 0.1), (0.1, 0.1, float("nan")), (0.1, 0, 0))], "nan"))
write("urdf/meshes/open.stl", ascii_stl(box_tris[:10], "open"))  # two faces missing
write("urdf/meshes/nonmanifold.stl",
      ascii_stl(box_tris + [((0, 0, 0), (0.1, 0, 0), (0.05, -0.1, 0.05))], "fin"))
write("urdf/meshes/degenerate.stl",
      ascii_stl(box_tris + [((0, 0, 0), (0, 0, 0), (0.1, 0, 0))], "degenerate"))
write("urdf/meshes/collada_bad_unit.dae", """<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="u" meter="-1"/><up_axis>Z_UP</up_axis></asset>
</COLLADA>
""")
write("outside/secret.stl", ascii_stl(box_tris, "secret"))


def urdf(body, name="r"):
    return '<?xml version="1.0"?>\n<robot name="%s">\n%s</robot>\n' % (name, body)


INERTIA = '<inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/>'


def link(name, mass="1", geom='<mesh filename="meshes/box.stl"/>', origin="0 0 0"):
    g = ('    <collision><origin xyz="%s" rpy="0 0 0"/><geometry>%s</geometry></collision>\n'
         % (origin, geom)) if geom else ""
    return ('  <link name="%s">\n    <inertial><mass value="%s"/>%s</inertial>\n%s  </link>\n'
            % (name, mass, INERTIA, g))


def joint(name, parent, child, jtype="revolute", axis="0 1 0", xyz="0 0 0.2", rpy="0 0 0",
          limit='<limit lower="-1" upper="1" velocity="1" effort="10"/>'):
    a = '<axis xyz="%s"/>' % axis if axis is not None else ""
    return ('  <joint name="%s" type="%s"><parent link="%s"/><child link="%s"/>'
            '<origin xyz="%s" rpy="%s"/>%s%s</joint>\n'
            % (name, jtype, parent, child, xyz, rpy, a, limit))


def two_links(**j):
    return urdf(link("base") + link("arm") + joint("shoulder", "base", "arm", **j))


def model_case(name, text, expect, extra=(), exit=2, note=""):
    rel = write("urdf/%s.urdf" % name, text)
    case("urdf_" + name, ["model", "--robot", "{corpus}/" + rel] + list(extra),
         ["{corpus}/" + rel] + expect, exit=exit, note=note)


model_case("not_xml", "this is not XML at all {]\n", ["not a valid URDF"])
model_case("empty", "", ["not a valid URDF"])
model_case("not_urdf", "<html><body>hello</body></html>\n", ["not a valid URDF"])
model_case("truncated_xml", two_links()[:120], ["not a valid URDF"])
model_case("missing_child_link",
           urdf(link("base") + joint("shoulder", "base", "arm")), ["arm"],
           note="urdfdom reports the missing link")
model_case("missing_parent_link",
           urdf(link("arm") + joint("shoulder", "base", "arm")), ["base"])
model_case("joint_cycle",
           urdf(link("a") + link("b") + link("c") + joint("ab", "a", "b") + joint("bc", "b", "c")
                + joint("ca", "c", "a")), ["not a valid URDF"],
           note="every link has a parent: no root")
model_case("two_parents",
           urdf(link("a") + link("b") + link("c") + joint("ac", "a", "c") + joint("bc", "b", "c")),
           ["not a valid URDF", "c"])
model_case("zero_axis", two_links(axis="0 0 0"), ["joint 'shoulder'", "<axis", "is zero"])
model_case("nan_axis", two_links(axis="nan 0 1"), ["joint [shoulder]", "axis", "[nan]"])
model_case("inf_axis", two_links(axis="0 inf 0"), ["joint [shoulder]", "axis", "[inf]"])
model_case("nan_origin", two_links(xyz="0 nan 0.2"), ["joint [shoulder]", "origin", "[nan]"])
model_case("inf_origin", two_links(xyz="0 0 inf"), ["joint [shoulder]", "origin", "[inf]"])
model_case("nan_rpy", two_links(rpy="0 nan 0"), ["joint [shoulder]", "origin", "[nan]"])
model_case("collision_nan_origin",
           urdf(link("base", origin="nan 0 0")), ["collision element for Link [base]", "[nan]"],
           note="urdfdom dropped this <collision> and still returned a model (fixed)")
model_case("negative_mass", urdf(link("base", mass="-2.5")), ["link 'base'", "<mass", "-2.5"])
model_case("nan_mass", urdf(link("base", mass="nan")),
           ["inertial element for Link [base]", "mass [nan]"],
           note="urdfdom dropped the inertial and the geometry and still returned a model (fixed)")
model_case("limit_lower_above_upper",
           two_links(limit='<limit lower="1" upper="-1" velocity="1" effort="10"/>'),
           ["joint 'shoulder'", "lower=\"1\"", "upper=\"-1\""])
model_case("limit_nan",
           two_links(limit='<limit lower="nan" upper="1" velocity="1" effort="10"/>'),
           ["limit element for joint [shoulder]", "lower value (nan)"])
model_case("floating_joint", two_links(jtype="floating", axis=None, limit=""),
           ["joint 'shoulder'", "not supported"])
# urdfdom 3.0 prints these attribute values as a printf format (found by .ci/fuzz: "%0.1" in an
# <origin> crashed vfprintf); the loader refuses a '%' there before urdfdom parses.
model_case("origin_format_directive", two_links(xyz="0 %n%n%n%n 0.2"),
           ["line 11", '<origin xyz="0 %n%n%n%n 0.2">', "'%' is not accepted"])
model_case("box_size_format_entity", urdf(link("base", geom='<box size="0.1 &#37;s 0.1"/>')),
           ['<box size="0.1 %s 0.1">', "'%' is not accepted"],
           note="the entity &#37; is decoded before the check, as urdfdom's tinyxml decodes it")
model_case("material_name_format_directive",
           urdf('  <material name="red%s%s%s%n"><color rgba="1 0 2 1"/></material>\n' + link("base")),
           ['<material name="red%s%s%s%n">', "'%' is not accepted"],
           note="the rgba component 2 is out of range: urdfdom would log the name in a format")
model_case("negative_box", urdf(link("base", geom='<box size="0.1 -0.2 0.1"/>')),
           ["link 'base' <collision>", "<box size>"])
model_case("zero_scale",
           urdf(link("base", geom='<mesh filename="meshes/box.stl" scale="1 0 1"/>')),
           ["link 'base' <collision>", "meshes/box.stl", "scale 1 0 1"])
model_case("missing_mesh",
           urdf(link("base", geom='<mesh filename="meshes/no_such_mesh.stl"/>')),
           ["link 'base' <collision>", "meshes/no_such_mesh.stl", "not found"])
model_case("mesh_dotdot",
           urdf(link("base", geom='<mesh filename="../outside/secret.stl"/>')),
           ["link 'base' <collision>", "../outside/secret.stl", "outside the allowed roots"])
model_case("mesh_absolute",
           urdf(link("base", geom='<mesh filename="/etc/passwd"/>')),
           ["link 'base' <collision>", "/etc/passwd", "outside the allowed roots"])
model_case("mesh_file_uri",
           urdf(link("base", geom='<mesh filename="file:///etc/passwd"/>')),
           ["link 'base' <collision>", "file:///etc/passwd", "outside the allowed roots"])
model_case("mesh_file_uri_dotdot",
           urdf(link("base", geom='<mesh filename="file://../outside/secret.stl"/>')),
           ["link 'base' <collision>", "file://../outside/secret.stl", "outside the allowed roots"])
model_case("mesh_http_uri",
           urdf(link("base", geom='<mesh filename="http://example.com/box.stl"/>')),
           ["link 'base' <collision>", "http://example.com/box.stl", "unsupported URI scheme"])
model_case("mesh_unknown_package",
           urdf(link("base", geom='<mesh filename="package://nowhere/box.stl"/>')),
           ["link 'base' <collision>", "package://nowhere/box.stl", "'nowhere'", "not known"])
model_case("mesh_symlink_out",
           urdf(link("base", geom='<mesh filename="meshes/link_out.stl"/>')),
           ["link 'base' <collision>", "meshes/link_out.stl", "outside the allowed roots"],
           note="meshes/link_out.stl is a committed symlink to ../../outside/secret.stl")
model_case("mesh_directory",
           urdf(link("base", geom='<mesh filename="meshes"/>')),
           ["link 'base' <collision>", "not a regular file"])
model_case("mesh_unsupported_format",
           urdf(link("base", geom='<mesh filename="meshes/points.xyz"/>')),
           ["link 'base' <collision>", "meshes/points.xyz", "unsupported mesh format '.xyz'"])
write("urdf/meshes/hang.ply", open(os.path.join(HERE, "..", "fuzz", "corpus", "mesh",
                                                "regression_ply_hang"), "rb").read()[1:])
model_case("mesh_ply_refused",
           urdf(link("base", geom='<mesh filename="meshes/hang.ply"/>')),
           ["link 'base' <collision>", "meshes/hang.ply", "unsupported mesh format '.ply'"],
           note="assimp's PLY importer hangs on this file (found by fuzz_mesh): PLY is refused")
hang = open(os.path.join(HERE, "..", "fuzz", "corpus", "mesh", "regression_collada_hang"),
            "rb").read()[1:]
write("urdf/meshes/collada_bad_byte.dae", hang.replace(b'count="12"', b'count="24"'))
write("urdf/meshes/collada_bad_count.dae", hang.replace(b"7\xba5", b"7 5"))
model_case("mesh_collada_bad_byte",
           urdf(link("base", geom='<mesh filename="meshes/collada_bad_byte.dae"/>')),
           ["link 'base' <collision>", "meshes/collada_bad_byte.dae", "COLLADA <p>",
            "not part of a number"],
           note="assimp looped allocating 2.4 GB on this 1 kB file (found by fuzz_mesh)")
model_case("mesh_collada_bad_count",
           urdf(link("base", geom='<mesh filename="meshes/collada_bad_count.dae"/>')),
           ["link 'base' <collision>", "meshes/collada_bad_count.dae",
            "<float_array count=\"12\"> holds 24 numbers"],
           note="assimp looped allocating gigabytes on this file (found by fuzz_mesh)")


def fuzz_mesh_case(name, seed, expected, note):
    """A model case whose only mesh is the fuzz_mesh regression seed `seed` (its first byte, the
    fuzzer's extension pick, dropped), written as urdf/meshes/NAME.dae."""
    mesh = "meshes/%s.dae" % name
    write("urdf/" + mesh,
          open(os.path.join(HERE, "..", "fuzz", "corpus", "mesh", seed), "rb").read()[1:])
    model_case("mesh_" + name, urdf(link("base", geom='<mesh filename="%s"/>' % mesh)),
               ["link 'base' <collision>", mesh] + expected, note=note)


fuzz_mesh_case("collada_lone_point", "regression_collada_lone_point",
               ["COLLADA <p> holds '.'", "not part of a number list (integers only)"],
               "a lone '.' among the <p> indices: assimp asked for 2.4 GB (fuzz_mesh, seed 1)")
fuzz_mesh_case("collada_no_count", "regression_collada_no_count",
               ["COLLADA <float_array>", "has no count attribute"],
               "assimp read through a null pointer on this file (found by fuzz_mesh)")
model_case("no_collision_geometry", urdf(link("base", geom="")),
           ["none (no collision geometry)"], exit=0,
           note="the summary printed +-1.8e308 bounds for an empty box (fixed)")
model_case("mesh_empty",
           urdf(link("base", geom='<mesh filename="meshes/empty.stl"/>')),
           ["link 'base' <collision>", "meshes/empty.stl", "empty"])
model_case("mesh_no_triangles",
           urdf(link("base", geom='<mesh filename="meshes/no_triangles.stl"/>')),
           ["link 'base' <collision>", "meshes/no_triangles.stl"])
model_case("mesh_truncated_binary_stl",
           urdf(link("base", geom='<mesh filename="meshes/truncated.stl"/>')),
           ["link 'base' <collision>", "meshes/truncated.stl"])
model_case("mesh_truncated_ascii_stl",
           urdf(link("base", geom='<mesh filename="meshes/truncated_ascii.stl"/>')),
           ["link 'base' <collision>", "meshes/truncated_ascii.stl"])
model_case("mesh_garbage_stl",
           urdf(link("base", geom='<mesh filename="meshes/garbage.stl"/>')),
           ["link 'base' <collision>", "meshes/garbage.stl"])
model_case("mesh_garbage_dae",
           urdf(link("base", geom='<mesh filename="meshes/garbage.dae"/>')),
           ["link 'base' <collision>", "meshes/garbage.dae", "cannot be read as a mesh"])
model_case("mesh_nan_vertex",
           urdf(link("base", geom='<mesh filename="meshes/nan_vertex.stl"/>')),
           ["link 'base' <collision>", "meshes/nan_vertex.stl", "not finite"])
model_case("mesh_collada_bad_unit",
           urdf(link("base", geom='<mesh filename="meshes/collada_bad_unit.dae"/>')),
           ["link 'base' <collision>", "meshes/collada_bad_unit.dae"])
model_case("mesh_over_byte_limit",
           urdf(link("base", geom='<mesh filename="meshes/box.stl"/>')),
           ["link 'base' <collision>", "meshes/box.stl", "exceeds the limit of 100",
            "--max-mesh-bytes"], extra=["--max-mesh-bytes", "100"])
model_case("mesh_over_triangle_limit",
           urdf(link("base", geom='<mesh filename="meshes/box.stl"/>')),
           ["link 'base' <collision>", "meshes/box.stl", "more than 4 triangles",
            "--max-triangles"], extra=["--max-triangles", "4"])
model_case("over_joint_limit", two_links(), ["1 joints exceeds the limit of 0", "--max-joints"],
           extra=["--max-joints", "0"])
model_case("over_urdf_byte_limit", two_links(), ["exceeds the limit of 64", "--max-urdf-bytes"],
           extra=["--max-urdf-bytes", "64"])
model_case("billion_laughs",
           '<?xml version="1.0"?>\n<!DOCTYPE lolz [\n <!ENTITY lol "lol">\n'
           + "".join(' <!ENTITY lol%d "%s">\n' % (i, ("&lol%s;" % ("" if i == 1 else i - 1)) * 10)
                     for i in range(1, 10))
           + ']>\n<robot name="&lol9;">\n' + link("base") + "</robot>\n",
           ["not a valid URDF"], note="entity expansion must not blow up")
# Warned, not rejected (documented in geometry/include/clearstep/geometry/mesh_io.h).
model_case("mesh_open_warned",
           urdf(link("base", geom='<mesh filename="meshes/open.stl"/>')),
           ["meshes/open.stl", "not closed", "4 boundary edges"], exit=0)
model_case("mesh_nonmanifold_warned",
           urdf(link("base", geom='<mesh filename="meshes/nonmanifold.stl"/>')),
           ["meshes/nonmanifold.stl", "not closed", "non-manifold"], exit=0)
model_case("mesh_degenerate_warned",
           urdf(link("base", geom='<mesh filename="meshes/degenerate.stl"/>')),
           ["meshes/degenerate.stl", "dropped 1 degenerate triangles"], exit=0)

# A missing file and a directory given as the robot.
case("urdf_missing_file", ["model", "--robot", "{corpus}/urdf/does_not_exist.urdf"],
     ["{corpus}/urdf/does_not_exist.urdf", "file not found"])
case("urdf_is_directory", ["model", "--robot", "{corpus}/urdf"],
     ["{corpus}/urdf", "file not found"])

# ------------------------------------------------------------------------------------------
# Obstacles (`clearstep plan --obstacle FILE -o OUT`)
# ------------------------------------------------------------------------------------------


def obstacle_case(name, text, expect):
    rel = write("obstacle/%s.json" % name, text)
    case("obstacle_" + name, ["plan", "--obstacle", "{corpus}/" + rel, "-o", "{out}/plan.json"],
         ["readObstacle()", "{corpus}/" + rel] + expect, output="plan.json")


S = '"schema": "clearstep-obstacle/1"'
obstacle_case("not_json", "depth = 0.05\n", ["not valid JSON"])
obstacle_case("empty", "", ["not valid JSON"])
obstacle_case("negative_depth", '{%s, "depth": -0.05, "height": 0.15}\n' % S,
              ["field \"depth\"", "-0.05", "must be > 0"])
obstacle_case("zero_height", '{%s, "depth": 0.05, "height": 0}\n' % S,
              ["field \"height\"", "value 0 m must be > 0"])
obstacle_case("zero_width", '{%s, "depth": 0.05, "height": 0.1, "width": 0}\n' % S,
              ["field \"width\"", "value 0 m must be > 0"])
obstacle_case("nan_literal", '{%s, "depth": NaN, "height": 0.15}\n' % S, ["not valid JSON"])
obstacle_case("nan_string", '{%s, "depth": "nan", "height": 0.15}\n' % S,
              ["field \"depth\"", "\"nan\""])
obstacle_case("overflow", '{%s, "depth": 0.05, "height": 1e400}\n' % S,
              ["field \"height\"", "1e400", "not a finite double"])
obstacle_case("absurdly_large", '{%s, "depth": 50, "height": 0.15}\n' % S,
              ["field \"depth\"", "50", "exceeds the 10 m limit"])
obstacle_case("wrong_schema", '{"schema": "clearstep-obstacle/9", "depth": 0.05, "height": 0.1}\n',
              ["field \"schema\"", "clearstep-obstacle/9"])
obstacle_case("unknown_field", '{%s, "depth": 0.05, "height": 0.1, "hieght": 0.2}\n' % S,
              ["unknown field \"hieght\""])
obstacle_case("missing_height", '{%s, "depth": 0.05}\n' % S, ["missing field \"height\""])
obstacle_case("deep_nesting", "[" * 10000 + "]" * 10000 + "\n", ["not an object"])
case("obstacle_cli_negative_depth",
     ["plan", "--depth", "-0.05", "--height", "0.1", "-o", "{out}/plan.json"],
     ["depth", "-0.05", "must be > 0"], output="plan.json")
case("obstacle_cli_nan_height",
     ["plan", "--depth", "0.05", "--height", "nan", "-o", "{out}/plan.json"],
     ["--height"], output="plan.json")
case("plan_cli_waist_yaw_out_of_range",
     ["plan", "--depth", "0.05", "--height", "0.1", "--waist-yaw", "50", "-o", "{out}/plan.json"],
     ["--waist-yaw", "50", "45"], output="plan.json")

# ------------------------------------------------------------------------------------------
# Plans (`clearstep verify PLAN --json OUT`, against the bundled HRP-2)
# ------------------------------------------------------------------------------------------

JOINTS = (["RLEG_JOINT%d" % i for i in range(6)] + ["LLEG_JOINT%d" % i for i in range(6)]
          + ["CHEST_JOINT0", "CHEST_JOINT1", "HEAD_JOINT0", "HEAD_JOINT1"]
          + ["RARM_JOINT%d" % i for i in range(7)] + ["LARM_JOINT%d" % i for i in range(7)])


def plan_dict(n_wp=3):
    wps = []
    for k in range(n_wp):
        wps.append({"t": 0.5 * k, "base_position": [0.0, 0.0, 0.6],
                    "base_orientation_wxyz": [1.0, 0.0, 0.0, 0.0],
                    "base_velocity": [0.0, 0.0, 0.0],
                    "q": [0.0] * len(JOINTS), "qdot": [0.0] * len(JOINTS)})
    return {"schema": "clearstep-plan/1", "robot": "HRP2", "generator": "bad-input corpus",
            "joint_names": list(JOINTS), "waypoints": wps,
            "support_intervals": [{"t_begin": 0.0, "t_end": 0.5 * (n_wp - 1),
                                   "support": "double", "phase": "stand"}],
            "obstacle": {"depth": 0.05, "height": 0.1, "width": 1.0}, "obstacle_x": 0.3}


def plan_case(name, text, expect, fn="readPlan()"):
    if not isinstance(text, str):
        text = json.dumps(text, indent=1) + "\n"
    rel = write("plan/%s.json" % name, text)
    case("plan_" + name, ["verify", "{corpus}/" + rel, "--json", "{out}/report.json"],
         ([fn] if fn else []) + ["{corpus}/" + rel] + expect, output="report.json")


plan_case("not_json", "waypoints: [1, 2, 3]\n", ["not valid JSON"])
plan_case("empty", "", ["not valid JSON"])
plan_case("top_level_array", "[1, 2]\n", ["expected an object"])
p = plan_dict(); p["schema"] = "clearstep-plan/2"
plan_case("unknown_schema", p, ["schema", "\"clearstep-plan/2\"", "clearstep-plan/1"])
p = plan_dict(); del p["schema"]
plan_case("missing_schema", p, ["missing field \"schema\""])
p = plan_dict(); p["waypoints"][2]["t"] = 0.25
plan_case("non_monotonic_time", p, ["waypoints[2].t", "0.25", "times must increase strictly"])
p = plan_dict(); p["waypoints"][1]["t"] = 0.0
plan_case("repeated_time", p, ["waypoints[1].t", "0 s is not after", "times must increase"])
p = json.dumps(plan_dict(), indent=1).replace('"t": 0.5', '"t": NaN', 1)
plan_case("nan_literal", p, ["not valid JSON"])
p = plan_dict(); p["waypoints"][1]["q"][3] = "nan"
plan_case("nan_string", p, ["waypoints[1].q[3]", "expected a number", "\"nan\""])
p = json.dumps(plan_dict(), indent=1).replace('"obstacle_x": 0.3', '"obstacle_x": 1e999')
plan_case("overflow", p, ["obstacle_x", "1e999", "not a finite double"])
p = plan_dict(); p["waypoints"][1]["q"] = [0.0] * (len(JOINTS) - 1)
plan_case("wrong_joint_count", p, ["waypoints[1].q", "29 values", "expected 30"])
p = plan_dict(); p["joint_names"][4] = "RLEG_JOINT9"
plan_case("unknown_joint_name", p, ["'RLEG_JOINT9'", "not a joint of model 'HRP2'"], fn="")
p = plan_dict(); p["joint_names"].remove("LARM_JOINT6")
for w in p["waypoints"]:
    w["q"].pop(); w["qdot"].pop()
plan_case("missing_joint", p, ["29 joints", "model 'HRP2'", "LARM_JOINT6",
                               "--allow-missing-joints"], fn="")
p = plan_dict(); p["joint_names"][1] = "RLEG_JOINT0"
plan_case("duplicate_joint_name", p, ["joint_names[1]", "\"RLEG_JOINT0\" is listed twice"])
p = plan_dict(); p["robot"] = "HRP4C"
plan_case("wrong_robot", p, ["'HRP4C'", "'HRP2'"], fn="")
p = plan_dict(); p["waypoints"][0]["base_orientation_wxyz"] = [1.0, 0.5, 0.0, 0.0]
plan_case("non_unit_quaternion", p, ["waypoints[0].base_orientation_wxyz", "not 1"])
p = plan_dict(); p["waypoints"] = p["waypoints"][:1]; p["support_intervals"][0]["t_end"] = 0.0
plan_case("one_waypoint", p, ["support_intervals[0]", "t_end = 0 s is not after"])
p = plan_dict(); p["waypoints"] = p["waypoints"][:1]; p["support_intervals"][0]["t_end"] = 1.0
plan_case("one_waypoint_only", p, ["at least 2 waypoints, got 1"])
p = plan_dict(); p["support_intervals"][0]["t_end"] = 0.5
plan_case("support_gap", p, ["support intervals cover [0, 0.5] s", "[0, 1] s"])
p = plan_dict(); p["support_intervals"][0]["support"] = "both"
plan_case("bad_support", p, ["support_intervals[0].support", "\"both\""])
p = plan_dict(); del p["waypoints"][1]["qdot"]
plan_case("missing_qdot", p, ["waypoints[1]", "missing field \"qdot\""])
p = plan_dict(); p["waypoints"][0]["tt"] = 1
plan_case("unknown_field", p, ["waypoints[0].tt", "unknown field"])
p = json.dumps(plan_dict()).replace('"robot": "HRP2"', '"robot": "HRP2", "robot": "X"')
plan_case("duplicate_field", p, ["robot", "field appears twice"])
p = plan_dict(); p["obstacle"]["height"] = -0.1
plan_case("negative_obstacle", p, ["obstacle", "height", "-0.1"])
p = plan_dict(); del p["obstacle"]; del p["obstacle_x"]
plan_case("no_obstacle", p, ["sceneFromPlan()", "records no obstacle"], fn="")
plan_case("deep_nesting", "[" * 10000 + "]" * 10000 + "\n", ["expected an object"])
p = plan_dict(); p["waypoints"][2]["t"] = 1e7; p["support_intervals"][0]["t_end"] = 1e7
plan_case("too_many_samples", p, ["10000000 s", "samples, more than max_samples"], fn="")
# Command-line values given explicitly are checked, never ignored.
case("plan_obstacle_x_nan",
     ["verify", "{corpus}/plan/valid_static.json", "--obstacle-x", "nan", "--json",
      "{out}/report.json"], ["--obstacle-x", "nan", "finite"], output="report.json")
case("plan_obstacle_x_inf",
     ["verify", "{corpus}/plan/valid_static.json", "--obstacle-x", "inf", "--json",
      "{out}/report.json"], ["--obstacle-x", "inf", "finite"], output="report.json")
case("plan_bad_obstacle_override",
     ["verify", "{corpus}/plan/valid_static.json", "--obstacle",
      "{corpus}/obstacle/negative_depth.json", "--json", "{out}/report.json"],
     ["{corpus}/obstacle/negative_depth.json", "depth", "-0.05"], output="report.json")
case("plan_negative_margin",
     ["verify", "{corpus}/plan/valid_static.json", "--margin", "-0.01", "--json",
      "{out}/report.json"], ["obstacle_margin_m", "-0.01", ">= 0"], output="report.json")
case("plan_missing_file",
     ["verify", "{corpus}/plan/does_not_exist.json", "--json", "{out}/report.json"],
     ["{corpus}/plan/does_not_exist.json", "cannot read"], output="report.json")
write("plan/valid_static.json", json.dumps(plan_dict(), indent=1) + "\n")

# ------------------------------------------------------------------------------------------
# Feasibility tables (`clearstep plan --depth 0.05 --height 0.1 --feasibility FILE -o OUT`): the
# header and options of the committed HRP-2 table with one bad value; the message shows the value
# cut short, never the whole input.
# ------------------------------------------------------------------------------------------

with open(os.path.join(HERE, "..", "..", "meshes", "hrp2", "feasibility.json")) as f:
    TABLE = json.load(f)


def feasibility_case(name, options_change, expect):
    t = {k: TABLE[k] for k in ("schema", "robot", "generator")}
    t["options"] = dict(TABLE["options"], **options_change)
    text = json.dumps(t, indent=1) + "\n"
    text = text.replace('"@NESTED@"', "[" * 5000 + "]" * 5000)
    rel = write("feasibility/%s.json" % name, text)
    case("feasibility_" + name,
         ["plan", "--depth", "0.05", "--height", "0.1", "--feasibility", "{corpus}/" + rel, "-o",
          "{out}/plan.json"], ["readFeasibilityTable()", "{corpus}/" + rel] + expect,
         output="plan.json")


feasibility_case("nested_integer", {"global_evaluations": "@NESTED@"},
                 ["'options.global_evaluations'", "must be an integer", "[[[[[[[[[...]]]]]]]]]"])
feasibility_case("string_integer", {"global_restarts": "6"},
                 ["'options.global_restarts'", "must be an integer", '"6"'])
case("feasibility_clearance_out_of_range",
     ["feasibility", "--depths", "0.05", "--clearance", "0.5", "--out", "{out}/table.json"],
     ["validateFeasibilityOptions()", "clearance = 0.5", "[0, 0.1]"], output="table.json")
case("feasibility_phase2_samples_out_of_range",
     ["feasibility", "--depths", "0.05", "--phase2-samples", "101", "--out", "{out}/table.json"],
     ["validateFeasibilityOptions()", "phase2_samples = 101", "[0, 100]"], output="table.json")

# ------------------------------------------------------------------------------------------
# CSV import (`clearstep verify FILE --csv --obstacle OBST --obstacle-x 0.3 --json OUT`)
# ------------------------------------------------------------------------------------------

write("csv/obstacle.json", '{%s, "depth": 0.05, "height": 0.1}\n' % S)
HEADER = ["t", "base_x", "base_y", "base_z", "base_qw", "base_qx", "base_qy", "base_qz"] + JOINTS


def csv_rows(n=3, z=0.6):
    return [[0.1 * k, 0, 0, z, 1, 0, 0, 0] + [0] * len(JOINTS) for k in range(n)]


def csv_text(rows, header=HEADER, sep=","):
    return "\n".join(sep.join(str(v) for v in r) for r in [header] + rows) + "\n"


def csv_case(name, text, expect):
    rel = write("csv/%s.csv" % name, text)
    case("csv_" + name, ["verify", "{corpus}/" + rel, "--csv", "--obstacle",
                         "{corpus}/csv/obstacle.json", "--obstacle-x", "0.3", "--json",
                         "{out}/report.json"],
         ["importPlanCsv()", "{corpus}/" + rel] + expect, output="report.json")


r = csv_rows(); r[1] = r[1][:-1]
csv_case("ragged_short_row", csv_text(r), ["row 3", "37 fields", "header (row 1) has 38"])
r = csv_rows(); r[2].append(0)
csv_case("ragged_long_row", csv_text(r), ["row 4", "39 fields"])
csv_case("decimal_comma_semicolon", csv_text([[str(v).replace(".", ",") for v in row]
                                              for row in csv_rows()], sep=";"),
         ["decimal comma", "';'"])
r = [[str(v).replace(".", ",") if isinstance(v, float) else v for v in row] for row in csv_rows()]
csv_case("decimal_comma", csv_text(r), ["row 2", "decimal comma"])
r = csv_rows(); r[1][10] = "nan"
csv_case("nan", csv_text(r), ["row 3", "column 'RLEG_JOINT2'", "'nan' is not finite"])
r = csv_rows(); r[1][3] = "inf"
csv_case("inf", csv_text(r), ["row 3", "column 'base_z'", "'inf' is not finite"])
r = csv_rows(); r[1][3] = "1e999"
csv_case("overflow", csv_text(r), ["row 3", "column 'base_z'", "outside the range of a double"])
r = csv_rows(); r[2][0] = 0.05
csv_case("non_monotonic_time", csv_text(r), ["row 4", "column 't'", "0.05 s is not after 0.1"])
r = csv_rows(); r[2][0] = 0.1
csv_case("repeated_time", csv_text(r), ["row 4", "column 't'", "time must increase strictly"])
r = csv_rows(); r[2][8] = 1.5
csv_case("jump_over_bound", csv_text(r), ["row 4", "column 'RLEG_JOINT0'", "jumps by 1.5",
                                          "max_jump = 0.2"])
r = csv_rows(); r[1][4] = 2
csv_case("non_unit_quaternion", csv_text(r), ["row 3", "base_qw", "has norm"])
h = list(HEADER); h[10] = "RLEG_JOINT9"
csv_case("unknown_column", csv_text(csv_rows(), header=h), ["row 1", "'RLEG_JOINT9'", "unknown"])
h = HEADER[:-1]
csv_case("missing_column", csv_text([row[:-1] for row in csv_rows()], header=h),
         ["row 1", "1 missing column", "'LARM_JOINT6'"])
h = list(HEADER); h[9] = "RLEG_JOINT0"
csv_case("duplicate_column", csv_text(csv_rows(), header=h), ["'RLEG_JOINT0' appears twice"])
csv_case("header_only", csv_text([]), ["at least 2 data rows, got 0"])
csv_case("empty", "", ["row 1", "header row is empty"])
csv_case("not_csv", "\x00\x01\x02 binary \xff\xfe\n", ["row 1"])
r = csv_rows(z=5.0)
csv_case("feet_in_air", csv_text(r), ["row 2", "neither foot is on the floor"])
r = csv_rows(); r[1][9] = "abc"
csv_case("not_a_number", csv_text(r), ["row 3", "column 'RLEG_JOINT1'", "'abc' is not a number"])
r = csv_rows(); r[1][9] = '"0.1'
csv_case("unclosed_quote", csv_text(r), ["row 3", "quoted field is not closed"])

with open(os.path.join(HERE, "cases.json"), "w") as f:
    json.dump({"schema": "clearstep-bad-inputs/1", "cases": cases}, f, indent=1)
    f.write("\n")
link_path = os.path.join(HERE, "urdf/meshes/link_out.stl")
if not os.path.islink(link_path):
    os.symlink("../../outside/secret.stl", link_path)
print(len(cases), "cases")
