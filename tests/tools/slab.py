"""A homogeneous slab: the one volume whose image is known in closed form.

A box [cx - h, cx + h] x [cy - h, cy + h] x [z0, z0 + L] split into five
tetrahedra (a central one and four corner ones), written as VTK legacy
ASCII. That split has no interior edge and no interior face containing the
z direction, so face-on rays cross every interior face transversally (a
split with faces along the rays, like Kuhn's six, makes rays run inside
faces, which ray casters treat inconsistently); the centre offset keeps
pixel centres off the top face's diagonals. Seen face-on along -z every ray inside the face crosses thickness L,
so with constant colour c and extinction tau the williams_max image is
    I = c (1 - exp(-tau L)) + background exp(-tau L).
"""

import json

_CORNERS = [(x, y, z) for z in (0, 1) for y in (0, 1) for x in (0, 1)]  # index x + 2y + 4z
# The central tet has the corners of even parity; each corner tet one odd corner and its 3 neighbours.
_TETS = [(0, 3, 6, 5), (1, 0, 5, 3), (2, 0, 3, 6), (4, 0, 6, 5), (7, 3, 5, 6)]  # positive volumes


def write_slab_vtk(path, half_width, z0, thickness, scalar=0.5, center=(0.013, 0.037), cell_data=False):
    write_box_vtk(path, (center[0] - half_width, center[1] - half_width, z0),
                  (center[0] + half_width, center[1] + half_width, z0 + thickness), scalar, cell_data)


def write_box_vtk(path, lo, hi, scalar=0.5, cell_data=False):
    """The box [lo, hi] as five tets with one scalar everywhere (per vertex, or per cell)."""
    lines = ["# vtk DataFile Version 3.0", "homogeneous box", "ASCII", "DATASET UNSTRUCTURED_GRID",
             "POINTS 8 double"]
    for corner in _CORNERS:
        lines.append("%.17g %.17g %.17g" % tuple(l if c == 0 else h for c, l, h in zip(corner, lo, hi)))
    tets = _TETS
    lines.append("CELLS %d %d" % (len(tets), 5 * len(tets)))
    lines += ["4 %d %d %d %d" % tuple(t) for t in tets]
    lines.append("CELL_TYPES %d" % len(tets))
    lines += ["10"] * len(tets)
    count = len(tets) if cell_data else 8
    lines += ["%s %d" % ("CELL_DATA" if cell_data else "POINT_DATA", count), "SCALARS s double 1",
              "LOOKUP_TABLE default"]
    lines += ["%.17g" % scalar] * count
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def slab_spec(mesh_file, color, extinction, background, size=16, window=0.5, **overrides):
    """Face-on orthographic view of the slab; the window lies inside the slab's face."""
    spec = {
        "spec_version": 1,
        "dataset": {"grids": [{"path": mesh_file, "format": "vtk", "field": "s", "location": "vertex"}]},
        "transfer_function": {"color_model": "rgb", "points": [
            {"s": 0.0, "color": list(color), "extinction": extinction},
            {"s": 1.0, "color": list(color), "extinction": extinction}]},
        "background": {"type": "solid", "color": list(background)},
        "view": {"projection": "orthographic", "eye": [0, 0, 5], "look_at": [0, 0, 0], "up": [0, 1, 0],
                 "window": {"left": -window, "right": window, "bottom": -window, "top": window},
                 "near": 0.01, "far": 100.0},
        "optical_model": {"model": "absorption_emission", "glow": "williams_max"},
        "image": {"width": size, "height": size},
    }
    for key, value in overrides.items():
        spec[key] = value
    return spec


def write_spec(path, spec):
    with open(path, "w") as f:
        json.dump(spec, f, indent=1)


def write_box_image_vtk(path, lo, hi, dims=(5, 5, 4), scalar=0.5):
    """The box [lo, hi] as STRUCTURED_POINTS (dims samples per axis), one scalar everywhere."""
    spacing = [(h - l) / (n - 1) for l, h, n in zip(lo, hi, dims)]
    count = dims[0] * dims[1] * dims[2]
    lines = ["# vtk DataFile Version 3.0", "homogeneous box, image data", "ASCII", "DATASET STRUCTURED_POINTS",
             "DIMENSIONS %d %d %d" % tuple(dims), "ORIGIN %.17g %.17g %.17g" % tuple(lo),
             "SPACING %.17g %.17g %.17g" % tuple(spacing), "POINT_DATA %d" % count, "SCALARS s double 1",
             "LOOKUP_TABLE default"]
    lines += ["%.17g" % scalar] * count
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
