#!/usr/bin/python3
"""Writes bench/specs/: the benchmark scenes with transfer functions of many points.

    python3 bench/make_tf_specs.py

Each of specs/spx.json, specs/bluntfin.json, specs/loxpost.json and bench/ironprot.json
gets an 8-point transfer function over the same scalar range: evenly spaced points,
colours cycling blue, green, yellow, red, and the extinction of the original (four-point)
table at each point, alternately raised and lowered by 40 %, so the optical depth stays
near the original's while most tets of a fine mesh hold a breakpoint, and many hold
several (bench/RESULTS.md counts them). SPX also gets a perspective view, as the issue
that asked for these measured. Paths are rewritten relative to bench/specs/.
"""

import json
import os

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
OUT = os.path.join(HERE, "specs")
SCENES = {"spx": "specs/spx.json", "bluntfin": "specs/bluntfin.json", "loxpost": "specs/loxpost.json",
          "ironprot": "bench/ironprot.json"}
COLORS = [[0.1, 0.2, 0.9], [0.1, 0.8, 0.5], [0.95, 0.85, 0.2], [0.95, 0.2, 0.1]]
POINTS = 8


def extinction_at(points, s):
    """The table's extinction at s (linear between points, constant outside)."""
    if s <= points[0]["s"]:
        return points[0]["extinction"]
    for a, b in zip(points, points[1:]):
        if s <= b["s"]:
            t = (s - a["s"]) / (b["s"] - a["s"]) if b["s"] > a["s"] else 1.0
            return a["extinction"] + t * (b["extinction"] - a["extinction"])
    return points[-1]["extinction"]


def many_points(points):
    lo, hi = points[0]["s"], points[-1]["s"]
    out = []
    for i in range(POINTS):
        s = lo + (hi - lo) * i / (POINTS - 1)
        wiggle = 1.4 if i % 2 else 0.6
        out.append({"s": round(s, 6), "color": COLORS[i % len(COLORS)],
                    "extinction": round(extinction_at(points, s) * wiggle, 6)})
    return out


def write(name, spec):
    path = os.path.join(OUT, name + ".json")
    with open(path, "w") as f:
        json.dump(spec, f, indent=2)
        f.write("\n")
    print(path)


def main():
    os.makedirs(OUT, exist_ok=True)
    for name, rel in SCENES.items():
        src = os.path.join(ROOT, rel)
        with open(src) as f:
            spec = json.load(f)
        for grid in spec["dataset"]["grids"]:
            for key in ("path", "solution"):
                if key in grid:
                    absolute = os.path.normpath(os.path.join(os.path.dirname(src), grid[key]))
                    grid[key] = os.path.relpath(absolute, OUT)
        spec["transfer_function"]["points"] = many_points(spec["transfer_function"]["points"])
        spec["description"] = ("%s with an %d-point transfer function (bench/make_tf_specs.py)"
                               % (rel, POINTS))
        write(name + "_tf8", spec)
        if name == "spx":
            view = spec["view"]
            view["projection"] = "perspective"
            # The same framing at the look-at point: the window scales with the view-plane distance.
            eye, at = view["eye"], view["look_at"]
            distance = sum((e - a) ** 2 for e, a in zip(eye, at)) ** 0.5
            view["view_plane_distance"] = 1.0
            for key in ("left", "right", "bottom", "top"):
                view["window"][key] = round(view["window"][key] / distance, 6)
            spec["description"] += ", perspective"
            write(name + "_tf8_persp", spec)


if __name__ == "__main__":
    main()
