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

# blobs.vtk: a 41x41x41 STRUCTURED_POINTS lattice on [-1, 1]^3 (BINARY, float32), for the
# ray marcher under trilinear interpolation: three Gaussian blobs over a gentle ramp,
#   s = 0.3 + 0.15 x + sum_b a_b exp(-|p - c_b|^2 / (2 r_b^2)),
# smooth, so that a narrow transfer-function band makes thin iso-shells (where fixed
# steps make wood grain) and a narrow peak is missed by a coarse table.
import struct

blobs = [((-0.35, -0.2, 0.1), 0.35, 0.55), ((0.4, 0.25, -0.2), 0.3, 0.45), ((0.05, 0.45, 0.45), 0.2, 0.35)]


def write_blobs(n, name):
    data = bytearray()
    for k in range(n):
        for j in range(n):
            for i in range(n):
                x, y, z = (-1 + 2 * i / (n - 1), -1 + 2 * j / (n - 1), -1 + 2 * k / (n - 1))
                s = 0.3 + 0.15 * x
                for (cx, cy, cz), r, a in blobs:
                    s += a * 2.718281828459045 ** (-((x - cx) ** 2 + (y - cy) ** 2 + (z - cz) ** 2) / (2 * r * r))
                data += struct.pack(">f", s)
    header = ("# vtk DataFile Version 3.0\nvkvr regression scene: three Gaussian blobs over a ramp (make_scenes.py)\n"
              f"BINARY\nDATASET STRUCTURED_POINTS\nDIMENSIONS {n} {n} {n}\nORIGIN -1 -1 -1\n"
              f"SPACING {2 / (n - 1)} {2 / (n - 1)} {2 / (n - 1)}\nPOINT_DATA {n ** 3}\nSCALARS s float 1\n"
              "LOOKUP_TABLE default\n")
    (here / name).write_bytes(header.encode("ascii") + bytes(data) + b"\n")


write_blobs(41, "blobs.vtk")
# blobs17.vtk: the same field on a 17^3 lattice, for the lit ray-marcher scene (blobs_lit.json):
# the shaded march costs per cell, and a coarse lattice keeps that regression case cheap.
write_blobs(17, "blobs17.vtk")
