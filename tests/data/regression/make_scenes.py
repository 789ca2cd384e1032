#!/usr/bin/env python3
"""Writes the constructed regression scenes' meshes (deterministic; rerun to regenerate).

cube.vtk: a 7x7x7-point STRUCTURED_GRID on [-1, 1]^3 (216 hexes -> conforming tets) with
s = x + 0.5 y^2 + 0.25 z, smooth and with a known range, so transfer-function breakpoints
cut it along curved iso-surfaces.
"""
import pathlib

here = pathlib.Path(__file__).resolve().parent
n = 7
pts = []
vals = []
for k in range(n):
    for j in range(n):
        for i in range(n):
            x, y, z = (-1 + 2 * i / (n - 1), -1 + 2 * j / (n - 1), -1 + 2 * k / (n - 1))
            pts.append((x, y, z))
            vals.append(x + 0.5 * y * y + 0.25 * z)
lines = ["# vtk DataFile Version 3.0", "vkvr regression scene: cube, s = x + 0.5 y^2 + 0.25 z", "ASCII",
         "DATASET STRUCTURED_GRID", f"DIMENSIONS {n} {n} {n}", f"POINTS {n**3} double"]
lines += [f"{x:.17g} {y:.17g} {z:.17g}" for x, y, z in pts]
lines += [f"POINT_DATA {n**3}", "SCALARS s double 1", "LOOKUP_TABLE default"]
lines += [f"{v:.17g}" for v in vals]
(here / "cube.vtk").write_text("\n".join(lines) + "\n")
