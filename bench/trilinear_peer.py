#!/usr/bin/python3
"""vkvr's exact trilinear image against VTK's GPU ray caster on the same machine, alternating.

    /usr/bin/python3 bench/trilinear_peer.py --vkvr BUILD/renderer/cmd/vkvr --bench BUILD/bench/exact_bench \\
        [--size 512] [--samples 200] [--rounds 3] [--mapper gpu]

The volume: ironProt (68^3, ../shared/data) resampled to SAMPLES^3 over the
same extent, spacing 67 / (SAMPLES - 1), by vtkImageReslice with cubic
interpolation, rounded to unsigned char: a real electron-density volume at a
medical-CT-like size (200^3: 7.9 M cells, two thirds of them below 20,
i.e. clear under specs/ironprot_trilinear.json's table, which with this
path and --size is the spec rendered). It is written to a temporary folder
as legacy binary STRUCTURED_POINTS and removed afterwards.

Each round runs, one after the other, so that changes of the machine's load
hit both:
  cold: one process rendering one file, as users meet it, timed from start
    to exit by wall clock: `vkvr render SPEC -o OUT.exr --method exact`
    (load, walk, integrate, write) and `tools/vtk_render.py SPEC -o OUT.exr
    --mapper gpu` (load, X server and OpenGL context, one frame, read-back,
    write); peak RSS of each process (wait4);
  warm: bench/exact_bench --repeat 3 (volume loaded once; each render's time,
    all threads) and tools/vtk_time.py --repeat 3 (scene built once; one
    untimed first frame, then each frame's Render + glFinish).
Prints one JSON line per round, then the medians as a Markdown table for
bench/RESULTS.md (Mrays/s = pixels / s; cells/s: the lattice cells the
rays walk one by one per second, clear ones included but not those inside
clear bricks stepped over at once, and the volume's cells per second).
Needs Debian's python3-vtk9 and xvfb.
"""

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(HERE)
TOOLS = os.path.join(SOURCE, "tools")
IRONPROT = os.path.join(SOURCE, "..", "shared", "data", "ironprot_pt_reference", "ironProt.vtk")


def resampled_ironprot(samples, path):
    """ironProt resampled to samples^3 over its own extent (cubic), unsigned char, legacy binary."""
    import vtk
    reader = vtk.vtkStructuredPointsReader()
    reader.SetFileName(IRONPROT)
    reslice = vtk.vtkImageReslice()
    reslice.SetInputConnection(reader.GetOutputPort())
    reslice.SetOutputOrigin(0.0, 0.0, 0.0)
    reslice.SetOutputSpacing(*([67.0 / (samples - 1)] * 3))
    reslice.SetOutputExtent(0, samples - 1, 0, samples - 1, 0, samples - 1)
    reslice.SetInterpolationModeToCubic()  # interpolating (Catmull-Rom-like), not a smoothing spline
    clamp = vtk.vtkImageShiftScale()
    clamp.SetInputConnection(reslice.GetOutputPort())
    clamp.SetOutputScalarTypeToUnsignedChar()
    clamp.ClampOverflowOn()
    clamp.Update()
    image = clamp.GetOutput()
    # Written here rather than by vtkStructuredPointsWriter, which stores
    # unsigned char as COLOR_SCALARS and the spacing to six digits.
    from vtk.util.numpy_support import vtk_to_numpy
    values = vtk_to_numpy(image.GetPointData().GetScalars())
    with open(path, "wb") as f:
        f.write(("# vtk DataFile Version 3.0\nironProt resampled to %d^3 (bench/trilinear_peer.py)\nBINARY\n"
                 "DATASET STRUCTURED_POINTS\nDIMENSIONS %d %d %d\nORIGIN 0 0 0\nSPACING %.17g %.17g %.17g\n"
                 "POINT_DATA %d\nSCALARS scalars unsigned_char 1\nLOOKUP_TABLE default\n"
                 % ((samples,) + image.GetDimensions() + image.GetSpacing() + (values.size,))).encode("ascii"))
        f.write(values.astype("u1").tobytes())
        f.write(b"\n")
    return image.GetDimensions(), image.GetSpacing(), image.GetScalarRange()


def timed_process(cmd):
    """(wall seconds, peak RSS MB) of one process run to its exit."""
    start = time.perf_counter()
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    _, status, usage = os.wait4(proc.pid, 0)
    seconds = time.perf_counter() - start
    out, err = proc.stdout.read(), proc.stderr.read()
    proc.returncode = os.waitstatus_to_exitcode(status)
    if proc.returncode != 0:
        sys.exit("failed: %s\n%s%s" % (" ".join(cmd), out, err))
    return seconds, usage.ru_maxrss / 1024.0


def json_lines(cmd):
    run = subprocess.run(cmd, capture_output=True, text=True)
    if run.returncode != 0:
        sys.exit("failed: %s\n%s" % (" ".join(cmd), run.stderr))
    return [json.loads(line) for line in run.stdout.splitlines() if line.startswith("{")]


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--vkvr", required=True, help="the vkvr CLI of a Release build")
    p.add_argument("--bench", required=True, help="bench/exact_bench of the same build")
    p.add_argument("--size", type=int, default=512)
    p.add_argument("--samples", type=int, default=200)
    p.add_argument("--rounds", type=int, default=3)
    p.add_argument("--mapper", default="gpu", choices=["gpu", "fixed"])
    args = p.parse_args(argv)
    folder = tempfile.mkdtemp(prefix="vkvr_trilinear_peer_")
    try:
        volume = os.path.join(folder, "ironprot%d.vtk" % args.samples)
        dims, spacing, value_range = resampled_ironprot(args.samples, volume)
        with open(os.path.join(SOURCE, "specs", "ironprot_trilinear.json")) as f:
            doc = json.load(f)
        doc["description"] = "bench/trilinear_peer.py: ironProt resampled to %d^3" % args.samples
        doc["dataset"]["grids"][0]["path"] = volume
        doc["image"]["width"] = doc["image"]["height"] = args.size
        spec = os.path.join(folder, "spec.json")
        with open(spec, "w") as f:
            json.dump(doc, f)
        cells = (dims[0] - 1) * (dims[1] - 1) * (dims[2] - 1)
        print("volume %s, spacing %.4f, values %s, %d cells; %d^2 pixels"
              % ("x".join(map(str, dims)), spacing[0], value_range, cells, args.size), file=sys.stderr, flush=True)
        rounds = []
        for r in range(args.rounds):
            row = {}
            row["vkvr_cold_s"], row["vkvr_cold_rss_mb"] = timed_process(
                [args.vkvr, "render", spec, "-o", os.path.join(folder, "vkvr.exr"), "--method", "exact"])
            row["vtk_cold_s"], row["vtk_cold_rss_mb"] = timed_process(
                ["/usr/bin/python3", os.path.join(TOOLS, "vtk_render.py"), spec, "-o",
                 os.path.join(folder, "vtk.exr"), "--mapper", args.mapper, "--vkvr", args.vkvr])
            warm = json_lines([args.bench, spec, "--repeat", "3"])
            row["vkvr_warm_s"] = statistics.median(w["seconds"] for w in warm)
            row["vkvr_warm_rss_mb"] = max(w["peak_rss_mb"] for w in warm)
            row["lattice_cells"] = warm[0]["lattice_cells"]
            row["clear_cells"] = warm[0]["clear_cells"]
            row["clear_bricks"] = warm[0]["clear_bricks"]
            frames = json_lines(["/usr/bin/python3", os.path.join(TOOLS, "vtk_time.py"), spec, "--mapper",
                                 args.mapper, "--repeat", "3", "--vkvr", args.vkvr])
            row["vtk_warm_s"] = statistics.median(f["seconds"] for f in frames)
            print(json.dumps(dict(row, round=r)), flush=True)
            rounds.append(row)
        med = {k: statistics.median(row[k] for row in rounds) for k in rounds[0]}
        rays = args.size * args.size
        print("\n| %d^3 ironProt, %d^2 | vkvr exact s | VTK %s s | vkvr / VTK | vkvr Mrays/s | VTK Mrays/s "
              "| vkvr cells walked/s | vkvr volume cells/s | vkvr peak RSS | VTK peak RSS |"
              % (args.samples, args.size, args.mapper))
        print("|---|---|---|---|---|---|---|---|---|---|")
        for mode in ("cold", "warm"):
            v, k = med["vkvr_%s_s" % mode], med["vtk_%s_s" % mode]
            rss_v = med["vkvr_%s_rss_mb" % mode]
            rss_k = "%.0f MB" % med["vtk_cold_rss_mb"] if mode == "cold" else "(as cold)"
            print("| %s | %.3f | %.3f | %.2f | %.3f | %.3f | %.3g | %.3g | %.0f MB | %s |"
                  % (mode, v, k, v / k, rays / v * 1e-6, rays / k * 1e-6, med["lattice_cells"] / v, cells / v,
                     rss_v, rss_k))
        print("\ncells walked per frame %d (%d of them clear, stepped over), %d clear bricks skipped; medians of %d "
              "rounds" % (med["lattice_cells"], med["clear_cells"], med["clear_bricks"], args.rounds))
    finally:
        shutil.rmtree(folder)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
