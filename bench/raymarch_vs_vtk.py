#!/usr/bin/python3
"""The ray marcher against VTK's vtkGPUVolumeRayCastMapper on the same machine, alternating.

    /usr/bin/python3 bench/raymarch_vs_vtk.py --build BUILD [--sizes 512 1024] [--rounds 3] [--step-vox 0.5]

The volume: ironProt (../shared/data, 68^3 unsigned char) resampled to 200^3 by
trilinear interpolation (vtkImageReslice, unsigned char, the same world box), the
transfer function and view of specs/ironprot.json. Both renderers take the same
fixed step (--step-vox times the lattice spacing, in world units), linear
interpolation, no jitter, samples from one step past the entry and VTK's early
termination (1 - 1/255). For every size it alternates --rounds times:
  vkvr cold   `vkvr render SPEC -o OUT.exr` (one process: read, upload, compile, march, write);
  vkvr warm   bench/raymarch_bench (a fresh renderer's first frame, then the median of 3);
  VTK         bench/vtk_gpu_time.py (cold: one process to the first frame written, less
              the Xvfb start; warm: the median of 3 Render() + WaitForCompletion());
for two vkvr settings: its defaults at that step (trilinear interpolation in float,
the transfer function exactly) and VTK's choices of those two (filter=hardware,
tf_table=1024). Samples/s is the samples vkvr counts (the same steps, the same
termination) over each renderer's time; vkvr counts, but does not fetch, the
samples in bricks where the table is zero (samples_in_empty_bricks; the image is
the same to the bit). Then the step=cells frame beside the CPU
exact integrator's (bench/exact_bench), where it integrates trilinear cells.
Prints one JSON line per size and setting; medians over the rounds.
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.join(HERE, "..")
IRONPROT = os.path.join(ROOT, "..", "shared", "data", "ironprot_pt_reference", "ironProt.vtk")
SAMPLES = 200
EARLY = "0.996078431372549"  # 1 - 1/255, VTK's


def resampled_volume(folder):
    """ironProt on a 200^3 lattice over the same box [0, 67]^3, unsigned char."""
    import vtk
    reader = vtk.vtkStructuredPointsReader()
    reader.SetFileName(IRONPROT)
    reader.Update()
    spacing = 67.0 / (SAMPLES - 1)
    reslice = vtk.vtkImageReslice()
    reslice.SetInputConnection(reader.GetOutputPort())
    reslice.SetInterpolationModeToLinear()
    reslice.SetOutputSpacing(spacing, spacing, spacing)
    reslice.SetOutputOrigin(0, 0, 0)
    reslice.SetOutputExtent(0, SAMPLES - 1, 0, SAMPLES - 1, 0, SAMPLES - 1)
    reslice.Update()
    image = reslice.GetOutput()
    image.GetPointData().GetScalars().SetName("scalars")  # the field specs/ironprot.json names
    out = os.path.join(folder, "ironprot200.vtk")
    writer = vtk.vtkStructuredPointsWriter()
    writer.SetInputData(image)
    writer.SetFileTypeToBinary()
    writer.SetFileName(out)
    writer.Write()
    # vtkStructuredPointsWriter stores a one-component unsigned char array as
    # COLOR_SCALARS, which the legacy format defines as colours in [0, 1]
    # (vkvr's reader divides by 255; VTK's own reader keeps 0..255): the two
    # renderers would see different volumes, vkvr's all below the table's
    # first point (an empty image). Declared as the plain scalars they are;
    # the binary bytes are the same.
    with open(out, "rb") as f:
        data = f.read()
    header = b"COLOR_SCALARS scalars 1\n"
    if data.count(header) != 1:
        sys.exit("%s: expected one %r line from vtkStructuredPointsWriter" % (out, header))
    with open(out, "wb") as f:
        f.write(data.replace(header, b"SCALARS scalars unsigned_char 1\nLOOKUP_TABLE default\n"))
    return out, spacing


def run(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit("failed (%d): %s\n%s" % (r.returncode, " ".join(cmd), r.stderr))
    return r.stdout


def timed(cmd):
    t = time.perf_counter()
    run(cmd)
    return time.perf_counter() - t


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--build", required=True, help="a Release build folder")
    p.add_argument("--sizes", type=int, nargs="+", default=[512, 1024])
    p.add_argument("--rounds", type=int, default=3)
    p.add_argument("--step-vox", type=float, default=0.5)
    args = p.parse_args(argv)
    vkvr = os.path.join(args.build, "renderer", "cmd", "vkvr")
    bench = os.path.join(args.build, "bench", "raymarch_bench")
    exact_bench = os.path.join(args.build, "bench", "exact_bench")
    with tempfile.TemporaryDirectory() as folder:
        volume, spacing = resampled_volume(folder)
        step = args.step_vox * spacing
        with open(os.path.join(ROOT, "specs", "ironprot.json")) as f:
            doc = json.load(f)
        doc["dataset"]["grids"][0]["path"] = volume
        doc["description"] = "bench/raymarch_vs_vtk.py: ironProt resampled to 200^3"
        settings = {"defaults": "step=%r,early_termination=%s" % (step, EARLY),
                    "vtk_filter_and_tables": "step=%r,early_termination=%s,filter=hardware,tf_table=1024" % (step, EARLY)}
        for size in args.sizes:
            doc["image"]["width"] = doc["image"]["height"] = size
            spec = os.path.join(folder, "ironprot200_%d.json" % size)
            with open(spec, "w") as f:
                json.dump(doc, f)
            resolved = os.path.join(folder, "resolved_%d.json" % size)
            with open(resolved, "w") as f:
                f.write(run([vkvr, "spec", "resolve", spec]))
            rows = {name: {"cold": [], "warm": [], "first": []} for name in settings}
            vtk_cold, vtk_warm = [], []
            samples, skipped = {}, {}
            for r in range(args.rounds):
                for name, approx in settings.items():
                    rows[name]["cold"].append(timed([vkvr, "render", spec, "-o", os.path.join(folder, "v.exr"),
                                                     "--approx", approx]))
                    line = json.loads(run([bench, "--runs", "3", "--sizes", str(size), "--approx", approx, spec]))
                    rows[name]["warm"].append(line["frame_ms"] * 1e-3)
                    rows[name]["first"].append(line["first_frame_ms"] * 1e-3)
                    samples[name] = line["samples"]
                    skipped[name] = line["samples_skipped"]
                v = json.loads(run(["/usr/bin/python3", os.path.join(HERE, "vtk_gpu_time.py"), resolved, "--step",
                                    repr(step), "--repeat", "3", "--image", os.path.join(folder, "vtk.png")]))
                vtk_cold.append(v["cold_seconds"])
                vtk_warm.append(statistics.median(v["frames"]))
                print("  %d^2 round %d: vkvr cold %s warm %s; VTK cold %.2f s warm %.2f s" % (
                    size, r, " ".join("%.2f" % rows[n]["cold"][-1] for n in settings),
                    " ".join("%.2f" % rows[n]["warm"][-1] for n in settings), vtk_cold[-1], vtk_warm[-1]),
                    file=sys.stderr, flush=True)
            for name in settings:
                med = {k: statistics.median(v) for k, v in rows[name].items()}
                vc, vw = statistics.median(vtk_cold), statistics.median(vtk_warm)
                n = samples[name]
                print(json.dumps({
                    "size": size, "setting": name, "approx": settings[name], "rounds": args.rounds,
                    "lattice": [SAMPLES] * 3, "step_world": step, "samples": n,
                    "samples_in_empty_bricks": skipped[name],
                    "vkvr_cold_s": med["cold"], "vkvr_first_frame_s": med["first"], "vkvr_warm_s": med["warm"],
                    "vtk_cold_s": vc, "vtk_warm_s": vw,
                    "vkvr_warm_samples_per_s": n / med["warm"], "vtk_warm_samples_per_s": n / vw,
                    "warm_ratio_vkvr_over_vtk": vw / med["warm"], "cold_ratio_vkvr_over_vtk": vc / med["cold"],
                    "gl_renderer": v["gl_renderer"]}), flush=True)
            # step=cells beside the CPU exact integrator (where it integrates trilinear cells).
            cells = json.loads(run([bench, "--runs", "1", "--sizes", str(size), spec]))
            exact = subprocess.run([exact_bench, spec, "--repeat", "1"], capture_output=True, text=True)
            exact_line = next((json.loads(l) for l in exact.stdout.splitlines() if l.startswith("{")), None)
            print(json.dumps({"size": size, "setting": "step=cells", "vkvr_frame_s": cells["frame_ms"] * 1e-3,
                              "cell_segments": cells["cells"],
                              "exact_cpu_s": exact_line["seconds"] if exact_line else None,
                              "exact_note": None if exact_line else (exact.stderr.strip().splitlines() or ["failed"])[-1]}),
                  flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
