#!/usr/bin/python3
"""The exact integrator against VTK's ray-cast mapper, run alternately.

    /usr/bin/python3 bench/vtk_raycast_peer.py --exact-bench BUILD/bench/exact_bench \\
        [--sizes 512 1024] [--rounds 3] SPEC...

For every spec and size it alternates, --rounds times, one vkvr exact render
(bench/exact_bench, all threads) and one VTK frame of
vtkUnstructuredGridVolumeRayCastMapper with vtkUnstructuredGridLinearRayIntegrator
(tools/vtk_time.py --mapper raycast --integrator linear: same tets as vkvr by
tools/tet_split.py, same view, same size, offscreen on a private Xvfb), and
prints the medians. VTK's warm-up frame (which builds its tables) is not
timed; vkvr's time includes building its boundary-face grid. Needs Debian's
python3-vtk9 (/usr/bin/python3, not a pyenv python).
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
TOOLS = os.path.join(HERE, "..", "tools")


def as_structured_grid(path, folder):
    """STRUCTURED_POINTS as an explicit STRUCTURED_GRID file (same points, same
    field), which tools/vtk_scene.py reads; both renderers then split the
    same hexahedra by the same rule."""
    import vtk
    reader = vtk.vtkStructuredPointsReader()
    reader.SetFileName(path)
    if not reader.IsFileStructuredPoints():
        return path
    grid = vtk.vtkImageDataToPointSet()
    grid.SetInputConnection(reader.GetOutputPort())
    out = os.path.join(folder, os.path.splitext(os.path.basename(path))[0] + "_grid.vtk")
    writer = vtk.vtkStructuredGridWriter()
    writer.SetInputConnection(grid.GetOutputPort())
    writer.SetFileTypeToBinary()
    writer.SetFileName(out)
    writer.Write()
    return out


def sized_spec(spec_file, size, folder):
    """A copy of the spec at size x size with its data paths made absolute
    (and structured points made explicit, see as_structured_grid)."""
    with open(spec_file) as f:
        doc = json.load(f)
    base = os.path.dirname(os.path.abspath(spec_file))
    for grid in doc["dataset"]["grids"]:
        for key in ("path", "solution"):
            if key in grid:
                grid[key] = os.path.normpath(os.path.join(base, grid[key]))
        if grid.get("format") == "vtk":
            grid["path"] = as_structured_grid(grid["path"], folder)
    doc["image"]["width"] = doc["image"]["height"] = size
    out = os.path.join(folder, "%s_%d.json" % (os.path.splitext(os.path.basename(spec_file))[0], size))
    with open(out, "w") as f:
        json.dump(doc, f)
    return out


def run_json(cmd):
    run = subprocess.run(cmd, capture_output=True, text=True)
    if run.returncode != 0:
        sys.stderr.write("failed: %s\n%s" % (" ".join(cmd), run.stderr))
        sys.exit(1)
    return [json.loads(line) for line in run.stdout.splitlines() if line.startswith("{")]


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("specs", nargs="+")
    p.add_argument("--exact-bench", required=True)
    p.add_argument("--sizes", type=int, nargs="+", default=[512, 1024])
    p.add_argument("--rounds", type=int, default=3)
    args = p.parse_args(argv)
    with tempfile.TemporaryDirectory() as folder:
        for spec_file in args.specs:
            for size in args.sizes:
                spec = sized_spec(spec_file, size, folder)
                vkvr, vtk = [], []
                for _ in range(args.rounds):
                    vkvr += run_json([args.exact_bench, spec, "--repeat", "1"])
                    vtk += run_json(["/usr/bin/python3", os.path.join(TOOLS, "vtk_time.py"), spec,
                                     "--mapper", "raycast", "--integrator", "linear", "--repeat", "1"])
                med = lambda rows, key: statistics.median(r[key] for r in rows)
                rays = size * size
                print(json.dumps({
                    "spec": os.path.basename(spec_file), "size": size, "rounds": args.rounds,
                    "tets_vkvr": vkvr[0]["tets"], "tets_vtk": vtk[0]["tets"],
                    "vkvr_seconds": med(vkvr, "seconds"), "vkvr_cpu_seconds": med(vkvr, "cpu_seconds"),
                    "vkvr_mrays_per_s": rays / med(vkvr, "seconds") * 1e-6,
                    "vkvr_peak_rss_mb": max(r["peak_rss_mb"] for r in vkvr),
                    "vtk_seconds": med(vtk, "seconds"), "vtk_mrays_per_s": rays / med(vtk, "seconds") * 1e-6,
                    "vtk_over_vkvr": med(vtk, "seconds") / med(vkvr, "seconds")}), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
