#!/usr/bin/env python3
"""gaussian_cube.vtk: a 14 x 14 x 14-point STRUCTURED_GRID on [-1, 1]^3 (13^3 hexes, which
vkvr's split and tools/tet_split.py cut into 13,182 tets) carrying the sum of two Gaussian
blobs, s = exp(-|p - c1|^2 / (2 0.32^2)) + 0.75 exp(-|p - c2|^2 / (2 0.28^2)), with
c1 = (-0.3, -0.25, 0.15) and c2 = (0.38, 0.3, -0.2): smooth, near 0 on the cube's surface, so
the volume fades out towards its silhouette. For the alignment tests on real renders
(docs/alignment.md, gaussian_cube.json): the kind of scene (a lattice mesh, a smooth field, a
multi-point transfer function, perspective) on which VTK's projected tetrahedra show grid- and
tf-aligned structure. Deterministic; rerun to regenerate:

    python3 tests/data/alignment/make_gaussian_cube.py

With N and OUT, an N x N x N-point lattice of the same field to OUT instead (bench/alignment_bench.cpp's
large case: N = 36, 35^3 hexes, 257,250 tets):

    python3 tests/data/alignment/make_gaussian_cube.py 36 /tmp/gaussian_cube_36.vtk
"""
import math
import pathlib
import sys

here = pathlib.Path(__file__).resolve().parent
n = int(sys.argv[1]) if len(sys.argv) > 1 else 14
out = pathlib.Path(sys.argv[2]) if len(sys.argv) > 2 else here / "gaussian_cube.vtk"
blobs = [((-0.3, -0.25, 0.15), 0.32, 1.0), ((0.38, 0.3, -0.2), 0.28, 0.75)]


def field(p):
    return sum(a * math.exp(-sum((x - c) ** 2 for x, c in zip(p, centre)) / (2 * r * r)) for centre, r, a in blobs)


lines = ["# vtk DataFile Version 3.0", "vkvr alignment scene: two Gaussian blobs in a 13^3 cube lattice", "ASCII",
         "DATASET STRUCTURED_GRID", f"DIMENSIONS {n} {n} {n}", f"POINTS {n**3} double"]
points = [tuple(-1 + 2 * q / (n - 1) for q in (i, j, k)) for k in range(n) for j in range(n) for i in range(n)]
lines += ["%.9g %.9g %.9g" % p for p in points]
lines += [f"POINT_DATA {n**3}", "SCALARS s double 1", "LOOKUP_TABLE default"]
lines += ["%.9g" % field(p) for p in points]
out.write_text("\n".join(lines) + "\n")
