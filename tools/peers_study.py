#!/usr/bin/python3
"""VTK's mappers against vkvr's exact image: harness classification, previews, frame times.

    tools/peers_study.py --vkvr VKVR --harness HARNESS --out DIR [--img DIR] [--rounds N]
                         SPEC:VARIANT,VARIANT,... ...

VARIANT is a mapper or mapper/integrator (projected, raycast/linear, zsweep/preintegration ...).
For each spec: renders vkvr's exact image and each VTK variant, runs
`harness compare VTK.exr EXACT.exr --spec SPEC --json --report`, then times
N rounds, alternating one vkvr exact render (its own reported render time)
with one vtk_time.py frame per variant (render only, after a warm-up frame).
Prints Markdown tables for docs/peers.md and writes DIR/study.json; --img
writes small PNG previews for the docs: peers_NAME.png (exact, then each
variant) and peers_NAME_diff.png (each variant's VTK - exact from the
harness report: red where VTK is brighter, blue darker, full at 0.05).
"""

import argparse
import json
import os
import re
import statistics
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

import numpy as np  # noqa: E402

from exr_read import read_exr  # noqa: E402
from png_preview import read_png, write_png  # noqa: E402


def run(cmd):
    out = subprocess.run(cmd, capture_output=True, text=True)
    if out.returncode != 0:
        raise SystemExit("failed (%d): %s\n%s" % (out.returncode, " ".join(cmd), out.stderr))
    return out.stdout


def vkvr_exact(args, spec, exr, png=None):
    """Renders the exact image; returns vkvr's reported render seconds."""
    text = run([args.vkvr, "render", spec, "-o", exr, "--method", "exact"] + (["--png", png] if png else []))
    return float(re.search(r"([0-9.]+) s\s*$", text.strip()).group(1))


def vtk_cmd(tool, spec, variant):
    mapper, _, integrator = variant.partition("/")
    cmd = [sys.executable, os.path.join(HERE, tool), spec, "--mapper", mapper]
    return cmd + (["--integrator", integrator] if integrator else [])


def classify(args, spec, vtk_exr, exact_exr, name):
    report = os.path.join(args.out, name + "_report")
    result = os.path.join(args.out, name + ".json")
    run([args.harness, "compare", vtk_exr, exact_exr, "--spec", spec, "--json", result, "--report", report])
    d = json.load(open(result))
    c = d["channels"]["combined"]
    blobs = c["structured"].get("blobs", [])
    return {
        "rms": c["aggregate"]["rms"], "max": c["aggregate"]["max"],
        "M_noise": c["noise"]["M_noise"], "M_bias": c["bias"]["M_bias"], "M_struc": c["structured"]["M_struc"],
        "dominant": c["dominant"], "shares": c["shares"],
        "alignment": c["structured"].get("alignment", {}),
        "blobs": {str(b.get("threshold")): b.get("count") for b in blobs},
        "delta_e_mean": d["color"]["delta_e"]["mean"], "report": report,
    }


def diff_strip(reports, png, k):
    """Side by side, each harness report's combined D = A - B: red A brighter, blue darker, full at 0.05."""
    diffs = []
    for report in reports:
        grey = read_png(os.path.join(report, "combined_diff_scaled.png"))[:, :, 0]
        d = (grey - 0.5) * 0.5  # the report shows D / 0.5 + 0.5
        rgb = np.stack([np.clip(d / 0.05, 0, 1), np.zeros_like(d), np.clip(-d / 0.05, 0, 1)], axis=-1)
        diffs.append(rgb.reshape(rgb.shape[0] // k, k, rgb.shape[1] // k, k, 3).mean(axis=(1, 3)))
    write_png(png, np.hstack(diffs))


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--vkvr", required=True)
    p.add_argument("--harness", required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--img", help="folder for PNG previews")
    p.add_argument("--scale", type=int, default=2, help="preview shrink factor")
    p.add_argument("--rounds", type=int, default=3)
    p.add_argument("cases", nargs="+", help="SPEC:VARIANT,VARIANT,...")
    args = p.parse_args(argv)
    os.makedirs(args.out, exist_ok=True)
    study = {}
    for case in args.cases:
        spec, _, variants = case.partition(":")
        variants = variants.split(",")
        name = os.path.splitext(os.path.basename(spec))[0]
        exact = os.path.join(args.out, name + "_exact.exr")
        exact_png = os.path.join(args.out, name + "_exact.png")  # vkvr writes compressed EXR
        vkvr_exact(args, spec, exact, exact_png)
        entry = {"variants": {}, "vkvr_exact_seconds": []}
        images = [read_png(exact_png)]
        for v in variants:
            tag = name + "_" + v.replace("/", "-")
            exr = os.path.join(args.out, tag + ".exr")
            run(vtk_cmd("vtk_render.py", spec, v) + ["-o", exr, "--vkvr", args.vkvr])
            entry["variants"][v] = dict(classify(args, spec, exr, exact, tag), seconds=[])
            images.append(np.clip(read_exr(exr)[0][:, :, :3], 0.0, 1.0))
        for _ in range(args.rounds):  # alternate vkvr and VTK so load changes hit both
            entry["vkvr_exact_seconds"].append(vkvr_exact(args, spec, exact))
            for v in variants:
                lines = run(vtk_cmd("vtk_time.py", spec, v) + ["--repeat", "1"]).splitlines()
                entry["variants"][v]["seconds"].append(json.loads(lines[-1])["seconds"])
        if args.img:
            os.makedirs(args.img, exist_ok=True)
            k = args.scale
            small = [im.reshape(im.shape[0] // k, k, im.shape[1] // k, k, 3).mean(axis=(1, 3)) for im in images]
            write_png(os.path.join(args.img, "peers_%s.png" % name), np.hstack(small))
            diff_strip([entry["variants"][v]["report"] for v in variants],
                       os.path.join(args.img, "peers_%s_diff.png" % name), k)
        study[name] = entry
    with open(os.path.join(args.out, "study.json"), "w") as f:
        json.dump(study, f, indent=1)

    for name, entry in study.items():
        t_exact = statistics.median(entry["vkvr_exact_seconds"])
        print("\n### %s (vkvr exact: median %.3f s over %d renders)\n" % (name, t_exact, len(entry["vkvr_exact_seconds"])))
        print("| VTK variant | dominant (shares noise/bias/struct) | M_noise | M_bias | M_struc | rms | max "
              "| mean dE | blobs per threshold | frame s (median) | / vkvr exact |")
        print("|---|---|---|---|---|---|---|---|---|---|---|")
        for v, r in entry["variants"].items():
            s = r["shares"]
            t = statistics.median(r["seconds"])
            print("| %s | %s (%.2f/%.2f/%.2f) | %.2f | %.4f | %.2f | %.4f | %.3f | %.2f | %s | %.3f | %.2f |" % (
                v, r["dominant"], s["noise"], s["bias"], s["structured"], r["M_noise"], r["M_bias"],
                r["M_struc"], r["rms"], r["max"], r["delta_e_mean"],
                " ".join("%s" % r["blobs"][k] for k in sorted(r["blobs"])), t, t / t_exact))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
