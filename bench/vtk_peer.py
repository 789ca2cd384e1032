#!/usr/bin/python3
"""vkvr's renderers against VTK's mappers on the same machine, run alternately.

    /usr/bin/python3 bench/vtk_peer.py --method exact --bench BUILD/bench/exact_bench \\
        [--sizes 512 1024] [--rounds 3] SPEC...
    /usr/bin/python3 bench/vtk_peer.py --method pt --bench BUILD/bench/pt_bench \\
        [--sizes 512 1024] [--rounds 3] SPEC...
    /usr/bin/python3 bench/vtk_peer.py --method exact|pt --cold BUILD/renderer/cmd/vkvr \\
        [--sizes 512 1024] [--rounds 3] SPEC...

For every spec and size it alternates, --rounds times, one vkvr frame and one
VTK frame, and prints the medians as one JSON line. Warm (--bench):
  exact: bench/exact_bench (all threads) against vtkUnstructuredGridVolumeRayCastMapper
    with vtkUnstructuredGridLinearRayIntegrator; vkvr's time includes building its
    boundary-face grid;
  pt: bench/pt_bench (one warm-up frame for pipeline compilation, then one timed
    frame: sort, classification, rasterization, read-back) against
    vtkProjectedTetrahedraMapper on Mesa llvmpipe.
VTK runs through tools/vtk_time.py on the same tets (tools/tet_split.py), view
and size, offscreen on a private Xvfb; its warm-up frame (which builds its
tables) is not timed. Cold (--cold VKVR_CLI), as a user meets it: one process
per image, spec in, EXR out, timed from start to exit: `vkvr render SPEC -o
OUT.exr --method METHOD` against tools/vtk_render.py (Python, VTK's import, the
mesh, the frame, the EXR). Both see one X server (Xvfb) started here for the
whole run, so neither pays for a display. Needs Debian's python3-vtk9
(/usr/bin/python3).
"""

import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time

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
    """A copy of the spec at size x size with its data and object paths made
    absolute (and structured points under linear interpolation made explicit,
    see as_structured_grid)."""
    with open(spec_file) as f:
        doc = json.load(f)
    base = os.path.dirname(os.path.abspath(spec_file))
    grids = doc["dataset"]["grids"] + [o["grid"] for o in doc.get("objects", []) if isinstance(o.get("grid"), dict)]
    for grid in grids:
        for key in ("path", "solution"):
            if key in grid:
                grid[key] = os.path.normpath(os.path.join(base, grid[key]))
        if grid.get("format") == "vtk" and grid.get("interpolation", "linear") == "linear":
            grid["path"] = as_structured_grid(grid["path"], folder)
    for obj in doc.get("objects", []):
        if "path" in obj:  # opaque meshes
            obj["path"] = os.path.normpath(os.path.join(base, obj["path"]))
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


def vkvr_frame(method, bench, spec, size):
    """One timed vkvr frame: {"seconds", "cpu_seconds" (exact only), "peak_rss_mb", "tets"}."""
    if method == "exact":
        return run_json([bench, spec, "--repeat", "1"])[0]
    run = subprocess.run([bench, "--runs", "1", "--sizes", str(size), spec], capture_output=True, text=True)
    if run.returncode != 0:
        sys.stderr.write("failed: %s\n%s" % (bench, run.stderr))
        sys.exit(1)
    # pt_bench prints a header line of column names, one row per size and,
    # indented below each row, notes.
    lines = run.stdout.splitlines()
    header = next(line.split() for line in lines if line.split()[:2] == ["spec", "size"])
    rows = [line.split() for line in lines if line and not line[0].isspace() and len(line.split()) == len(header)]
    row = dict(zip(header, rows[-1]))
    draws = re.search(r"; (\d+) runs of one pipeline in (\d+) draws$", run.stdout, re.M)
    return {"seconds": float(row["frame_ms"]) * 1e-3, "tets": int(row["tets"]), "peak_rss_mb": float(row["rss_MiB"]),
            "runs": int(draws.group(1)) if draws else None, "draws": int(draws.group(2)) if draws else None}


def timed_process(cmd):
    """Wall seconds of one process run to its end (exit 0 required)."""
    start = time.perf_counter()
    run = subprocess.run(cmd, capture_output=True, text=True)
    seconds = time.perf_counter() - start
    if run.returncode != 0:
        sys.stderr.write("failed: %s\n%s%s" % (" ".join(cmd), run.stdout, run.stderr))
        sys.exit(1)
    return seconds


def cold_rounds(args, spec, vtk_mapper, folder):
    """(vkvr seconds, VTK seconds) per round, alternating, one process each."""
    out = os.path.join(folder, "cold.exr")
    vkvr, vtk = [], []
    for _ in range(args.rounds):
        vkvr.append(timed_process([args.cold, "render", spec, "-o", out, "--method", args.method]))
        vtk.append(timed_process(["/usr/bin/python3", os.path.join(TOOLS, "vtk_render.py"), spec, "-o", out,
                                  "--vkvr", ""] + vtk_mapper))
        print("  cold round: vkvr %.3f s, VTK %.3f s" % (vkvr[-1], vtk[-1]), file=sys.stderr, flush=True)
    return vkvr, vtk


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("specs", nargs="+")
    p.add_argument("--method", choices=["exact", "pt"], required=True)
    mode = p.add_mutually_exclusive_group(required=True)
    mode.add_argument("--bench", help="warm frames: bench/exact_bench or bench/pt_bench of a Release build")
    mode.add_argument("--cold", help="cold processes: the vkvr CLI of a Release build")
    p.add_argument("--sizes", type=int, nargs="+", default=[512, 1024])
    p.add_argument("--rounds", type=int, default=3)
    args = p.parse_args(argv)
    vtk_mapper = ["--mapper", "raycast", "--integrator", "linear"] if args.method == "exact" else ["--mapper", "projected"]
    sys.path.insert(0, TOOLS)
    import xvfb
    if not xvfb.start(persistent=True):
        sys.exit("vtk_peer: VTK needs an X display; install xvfb")
    with tempfile.TemporaryDirectory() as folder:
        for spec_file in args.specs:
            for size in args.sizes:
                spec = sized_spec(spec_file, size, folder)
                if args.cold:
                    vkvr, vtk = cold_rounds(args, spec, vtk_mapper, folder)
                    print(json.dumps({"mode": "cold", "method": args.method, "spec": os.path.basename(spec_file),
                                      "size": size, "rounds": args.rounds,
                                      "vkvr_seconds": statistics.median(vkvr), "vtk_seconds": statistics.median(vtk),
                                      "vtk_over_vkvr": statistics.median(vtk) / statistics.median(vkvr)}), flush=True)
                    continue
                vkvr, vtk = [], []
                for _ in range(args.rounds):
                    vkvr.append(vkvr_frame(args.method, args.bench, spec, size))
                    vtk += run_json(["/usr/bin/python3", os.path.join(TOOLS, "vtk_time.py"), spec] + vtk_mapper +
                                    ["--repeat", "1"])
                    print("  round: vkvr %.3f s, VTK %.3f s" % (vkvr[-1]["seconds"], vtk[-1]["seconds"]),
                          file=sys.stderr, flush=True)
                med = lambda rows, key: statistics.median(r[key] for r in rows)
                rays = size * size
                out = {"mode": "warm", "method": args.method, "spec": os.path.basename(spec_file), "size": size,
                       "rounds": args.rounds, "tets_vkvr": vkvr[0]["tets"], "tets_vtk": vtk[0]["tets"],
                       "vkvr_seconds": med(vkvr, "seconds"),
                       "vkvr_peak_rss_mb": max(r["peak_rss_mb"] for r in vkvr),
                       "vtk_seconds": med(vtk, "seconds"),
                       "vtk_over_vkvr": med(vtk, "seconds") / med(vkvr, "seconds")}
                if args.method == "exact":
                    out["vkvr_cpu_seconds"] = med(vkvr, "cpu_seconds")
                    out["vkvr_mrays_per_s"] = rays / med(vkvr, "seconds") * 1e-6
                    out["vtk_mrays_per_s"] = rays / med(vtk, "seconds") * 1e-6
                else:
                    out["vkvr_tets_per_s"] = vkvr[0]["tets"] / med(vkvr, "seconds")
                    out["vtk_tets_per_s"] = vtk[0]["tets"] / med(vtk, "seconds")
                    out["vkvr_runs"], out["vkvr_draws"] = vkvr[0]["runs"], vkvr[0]["draws"]
                print(json.dumps(out), flush=True)
    xvfb.stop()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
