#!/usr/bin/env python3
"""Writes the mesh benchmark scene: a mesh2 of at least a million triangles
(a rippled height grid with per-vertex normals) under two lights.

Usage: bench/make_mesh.py [OUT.pov] [GRID]   (defaults: /tmp/mesh_bench.pov, 710)
A GRID x GRID vertex grid has 2 (GRID-1)^2 triangles: 710 gives 1,005,362.
Render it as the issue asks, for example:
  /usr/bin/time -v target/release/strahl +I/tmp/mesh_bench.pov +O/tmp/s.png +W640 +H480 -A +WT2
  /usr/bin/time -v povray +I/tmp/mesh_bench.pov +O/tmp/p.png +W640 +H480 -A +WT2 -D
"""
import math
import sys

out = sys.argv[1] if len(sys.argv) > 1 else "/tmp/mesh_bench.pov"
n = int(sys.argv[2]) if len(sys.argv) > 2 else 710


def height(x, z):
    r = math.hypot(x, z)
    return 0.15 * math.sin(12 * r) / (1 + 3 * r) + 0.05 * math.sin(7 * x) * math.cos(5 * z)


with open(out, "w") as f:
    w = f.write
    w("// Mesh benchmark: %d triangles (bench/make_mesh.py).\n" % (2 * (n - 1) ** 2))
    w("#version 3.7;\nglobal_settings { assumed_gamma 1.0 }\n")
    w("camera { location <0, 1.6, -2.2> look_at <0, 0, 0> angle 50 }\n")
    w("light_source { <-3, 5, -4> color rgb 1 }\n")
    w("light_source { <4, 3, -1> color rgb 0.4 }\n")
    w("background { color rgb <0.2, 0.25, 0.3> }\n")
    w("mesh2 {\n  vertex_vectors { %d,\n" % (n * n))
    coords = [-1 + 2 * i / (n - 1) for i in range(n)]
    e = 1e-4
    for z in coords:
        w("".join("<%.5f,%.5f,%.5f>,\n" % (x, height(x, z), z) for x in coords))
    w("  }\n  normal_vectors { %d,\n" % (n * n))
    for z in coords:
        rows = []
        for x in coords:
            dx = (height(x + e, z) - height(x - e, z)) / (2 * e)
            dz = (height(x, z + e) - height(x, z - e)) / (2 * e)
            rows.append("<%.4f,1,%.4f>,\n" % (-dx, -dz))
        w("".join(rows))
    w("  }\n  face_indices { %d,\n" % (2 * (n - 1) ** 2))
    for j in range(n - 1):
        rows = []
        for i in range(n - 1):
            a = j * n + i
            rows.append("<%d,%d,%d>,<%d,%d,%d>,\n" % (a, a + 1, a + n + 1, a, a + n + 1, a + n))
        w("".join(rows))
    w("  }\n  pigment { color rgb <0.8, 0.6, 0.3> }\n  finish { phong 0.5 phong_size 40 }\n}\n")
    w("plane { y, -0.4 pigment { checker color rgb 0.9 color rgb 0.4 } }\n")
print(out)
