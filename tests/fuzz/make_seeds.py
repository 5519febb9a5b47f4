#!/usr/bin/env python3
"""Writes the small seed corpora of the libFuzzer targets (tests/fuzz/corpus/<target>/)."""
import json
import os
import struct
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.dont_write_bytecode = True
sys.path.insert(0, os.path.join(HERE, "..", "bad_inputs"))


def write(target, name, data):
    d = os.path.join(HERE, "corpus", target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


wp = lambda t, q: {"t": t, "base_position": [0, 0, 0.6], "base_orientation_wxyz": [1, 0, 0, 0],
                   "base_velocity": [0.1, 0, 0], "q": q, "qdot": [0.0] * len(q)}
plan = {"schema": "clearstep-plan/1", "robot": "HRP2", "generator": "seed",
        "joint_names": ["RLEG_JOINT2", "RLEG_JOINT3"],
        "waypoints": [wp(0, [0, 0.1]), wp(0.5, [-0.2, 0.4]), wp(1.0, [0, 0.1])],
        "support_intervals": [{"t_begin": 0, "t_end": 0.4, "support": "double", "phase": "a"},
                              {"t_begin": 0.4, "t_end": 1.0, "support": "left", "phase": "b"}],
        "obstacle": {"depth": 0.05, "height": 0.15, "width": 1.0}, "obstacle_x": 0.3,
        "parameters": {"step_length": 0.3, "obstacle_distance": 0.1, "alpha2": 0.1,
                       "alpha3": -0.1, "front_foot": [[0, 0, 0]], "rear_foot": [[0, 0, 0]],
                       "waist_phase1": [[0, 0, 0.6]], "waist_phase3": [[0, 0, 0.6]],
                       "p0": [0.1, 0, 0.62], "waist_height": 0.6},
        "log": [{"tried": "x", "outcome": "y", "change": "z"}],
        "targets": [{"link": "RLEG_LINK5", "X_LF": {"xyz": [0, 0, -0.1], "wxyz": [1, 0, 0, 0]},
                     "t": [0, 1], "poses": [{"xyz": [0, 0, 0], "wxyz": [1, 0, 0, 0]},
                                            {"xyz": [0.3, 0, 0], "wxyz": [0, 0, 0, 1]}]}]}
write("plan_json", "full.json", json.dumps(plan))
small = dict(plan)
for k in ("parameters", "log", "targets", "obstacle", "obstacle_x", "generator"):
    small.pop(k)
write("plan_json", "minimal.json", json.dumps(small, indent=1))

write("obstacle_json", "box.json",
      '{"schema": "clearstep-obstacle/1", "depth": 0.05, "height": 0.15, "width": 1.0}\n')
write("obstacle_json", "no_width.json",
      '{"schema":"clearstep-obstacle/1","height":1e-3,"depth":9.5}')

import make_corpus as corpus  # noqa: E402  (regenerates the bad-input corpus as a side effect)

rows = corpus.csv_rows(3)
write("plan_csv", "support.csv",
      corpus.csv_text([r + ["double"] for r in rows], header=corpus.HEADER + ["support"]))
write("plan_csv", "inferred.csv", corpus.csv_text(rows))

with open(os.path.join(HERE, "..", "bad_inputs", "urdf", "mesh_degenerate_warned.urdf")) as f:
    write("urdf", "mesh.urdf", f.read())
# The CI fuzz run of 2026-12-18 crashed urdfdom's vfprintf with "%0.1" in an <origin>: keep '%'
# and malformed numbers in the seeds, so the fuzzer starts next to that path.
with open(os.path.join(HERE, "..", "bad_inputs", "urdf", "origin_format_directive.urdf")) as f:
    write("urdf", "origin_percent.urdf", f.read())
write("urdf", "primitives.urdf", corpus.urdf(
    corpus.link("base", geom='<box size="0.1 0.2 0.3"/>')
    + corpus.link("arm", geom='<cylinder radius="0.05" length="0.3"/>')
    + corpus.link("hand", geom='<sphere radius="0.04"/>', origin="0 0 0.1")
    + corpus.joint("shoulder", "base", "arm", rpy="0.1 0.2 0.3")
    + corpus.joint("wrist", "arm", "hand", jtype="prismatic", axis="0 0 2")
    + corpus.joint("fixed", "hand", "tip", jtype="fixed", axis=None, limit="")
    + corpus.link("tip", geom="")))

tris = [tuple(corpus.BOX_V[i] for i in t) for t in corpus.BOX_T]
write("mesh", "box_ascii_stl", b"\x00" + corpus.ascii_stl(tris).encode())
write("mesh", "box_binary_stl", b"\x00" + corpus.binary_stl(tris))
write("mesh", "tetra_obj", b"\x02" + b"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
      b"f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n")
write("mesh", "tetra_ply", b"\x03" + b"ply\nformat ascii 1.0\nelement vertex 4\n"
      b"property float x\nproperty float y\nproperty float z\nelement face 4\n"
      b"property list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
      b"3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n")
pos = " ".join("%g %g %g" % v for v in corpus.BOX_V)
idx = " ".join(str(i) for t in corpus.BOX_T for i in t)
write("mesh", "box_dae", b"\x01" + ("""<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="mm" meter="0.001"/><up_axis>Y_UP</up_axis></asset>
  <library_geometries><geometry id="g" name="g"><mesh>
    <source id="p"><float_array id="pa" count="24">%s</float_array>
      <technique_common><accessor source="#pa" count="8" stride="3">
        <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
      </accessor></technique_common></source>
    <vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
    <triangles count="12"><input semantic="VERTEX" source="#v" offset="0"/><p>%s</p></triangles>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="s"><node id="n" name="n">
    <matrix>1 0 0 0.5 0 1 0 0 0 0 1 0 0 0 0 1</matrix>
    <instance_geometry url="#g"/></node></visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>
""" % (pos, idx)).encode())
print("seeds written")
