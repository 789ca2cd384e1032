#!/usr/bin/env python3
"""Measures every (scene, setting) pair and writes tests/thresholds.json.

    python3 tests/regression/make_thresholds.py BUILD_DIR [--jobs 2] [--scenes NAME ...]

For each scene it renders the benchmark at the scene's test size (the exact
integrator, or the scene's "benchmark" method), then the image of the scene's
method (projected tetrahedra, or the ray marcher) for each of that method's
settings, runs `harness compare` and reads the combined-channel metrics. With
--scenes only those scenes are measured; the other scenes' cases are kept. Each gate is set to MARGIN times the measured value, but
never below the floor for that metric (the level below which a difference means
nothing: float32 round-off for the all-exact setting). The file records the measured
value beside every threshold, so a reviewer sees the margin.
"""
import argparse
import concurrent.futures
import json
import pathlib
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parents[2]

# Test sizes keep the whole regression suite to a few minutes on 2 cores.
SCENES = {
    "spx": ("specs/spx.json", 128),
    "bluntfin": ("specs/bluntfin.json", 96),
    "loxpost": ("specs/loxpost.json", 96),
    "post": ("specs/post.json", 128),
    "torus": ("specs/torus.json", 128),
    "cube_ortho": ("tests/data/regression/cube_ortho.json", 128),
    "cube_persp": ("tests/data/regression/cube_persp.json", 128),
    "spx_lit": ("tests/data/regression/spx_lit.json", 128),
    "blobs_raymarch": ("tests/data/regression/blobs_raymarch.json", 128),
    "ironprot_raymarch": ("specs/ironprot.json", 96),
    "blobs_lit": ("tests/data/regression/blobs_lit.json", 64),
    "cube_objects": ("tests/data/regression/cube_objects.json", 96),
    "cube_split_iso": ("tests/data/regression/cube_split_iso.json", 96),
}
# The ray-marcher scenes: their variants are method raymarch (the benchmark,
# as for every scene, the exact integrator's).
METHODS = {"blobs_raymarch": "raymarch", "ironprot_raymarch": "raymarch", "blobs_lit": "raymarch"}
BENCHMARKS = {}

# One approximation at a time against the all-exact default, plus VTK's combination.
SETTINGS = {
    "exact": "",
    "psi16": "integration=psi:16",
    "psi64": "integration=psi:64",
    "average": "integration=average",
    "gouraud": "integration=gouraud",
    "tf_pre": "tf=pre",
    "interp_screen": "interp=screen",
    "rgba16f": "framebuffer=rgba16f",
    "rgba8": "framebuffer=rgba8",
    "opacity_linear": "opacity=linear",
    "sort_centroid": "sort=centroid",
    "sort_none": "sort=none",
    "vtk": "preset=vtk",
    "depth_test": "objects=depth_test",
    "isosurface_split": "isosurface=split",
}

# The ray marcher's: one approximation at a time against the all-exact
# step=cells (the fixed-step ones at one voxel, so that each changes one thing from VTK's way of
# sampling), plus VTK's combination.
RAYMARCH_SETTINGS = {
    "cells": "",
    "step1": "step=1vox",
    "step025": "step=0.25vox",
    "view_planes": "step=1vox,origin=view_planes",
    "jitter_blue": "step=1vox,jitter=blue",
    "jitter_white": "step=1vox,jitter=white",
    "trapezoid": "step=1vox,integration=trapezoid",
    "preint256": "step=1vox,integration=preint:256",
    "opacity_linear": "step=1vox,opacity=linear",
    "no_correction": "step=0.5vox,correction=off",
    "tf64": "tf_table=64",
    "hardware": "step=0.25vox,filter=hardware",
    "nearest": "step=0.25vox,filter=nearest",
    "r16": "volume=r16",
    "r8": "volume=r8",
    "early_termination": "early_termination=0.9",
    "vtk_gpu": "preset=vtk_gpu",
    "gradient_central": "gradient=central",
    "gradient_sobel": "gradient=sobel",
    "per_voxel": "gradient=central,shading=per_voxel",
}

# Scenes measured under a few settings only: the shading and object approximations, which
# need a lit spec or objects (each scene's exact default included, where it renders). Those
# settings are measured on these scenes only; every other scene gets the rest of its method's.
SCENE_SETTINGS = {
    "blobs_lit": ["cells", "gradient_central", "gradient_sobel", "per_voxel"],
    "cube_objects": ["exact", "depth_test"],
    "cube_split_iso": ["isosurface_split"],  # the exact default refuses a trilinear grid's isosurface
}
SCENE_ONLY = {t for ts in SCENE_SETTINGS.values() for t in ts} - {"exact", "cells"}


def settings_of(scene):
    if scene in SCENE_SETTINGS:
        return SCENE_SETTINGS[scene]
    table = RAYMARCH_SETTINGS if METHODS.get(scene, "pt") == "raymarch" else SETTINGS
    return [t for t in table if t not in SCENE_ONLY]

MARGIN = 1.25
# Floors per gated metric of the combined channel, per non-background pixel where the
# metric is a sum (scaled by the pixel count). 1e-4 is the PT-vs-exact bound of issue 4.
FLOORS = {"aggregate.max": 1e-4, "aggregate.rms": 1e-5, "noise.M_noise": 1e-5, "structured.M_struc": 1e-5}
SUMS = {"noise.M_noise", "structured.M_struc"}


def run(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode not in (0, 1):
        sys.exit(f"failed ({r.returncode}): {' '.join(map(str, cmd))}\n{r.stderr}")
    return r


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("build", type=pathlib.Path)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--scenes", nargs="+", choices=list(SCENES), help="measure only these; keep the others' cases")
    args = ap.parse_args()
    measured_scenes = args.scenes or list(SCENES)
    vkvr = args.build / "renderer/cmd/vkvr"
    harness = args.build / "harness/harness"
    tmp = pathlib.Path(tempfile.mkdtemp(prefix="vkvr-thresholds-"))

    def bench(scene):
        spec, size = SCENES[scene]
        out = tmp / f"{scene}_benchmark.exr"
        run([vkvr, "render", ROOT / spec, "-o", out, "--method", BENCHMARKS.get(scene, "exact"), "--width", str(size),
             "--height", str(size)])
        return out

    def case(scene, setting):
        spec, size = SCENES[scene]
        img = tmp / f"{scene}_{setting}.exr"
        method = METHODS.get(scene, "pt")
        approx = (RAYMARCH_SETTINGS if method == "raymarch" else SETTINGS)[setting]
        cmd = [vkvr, "render", ROOT / spec, "-o", img, "--method", method, "--width", str(size), "--height", str(size)]
        if approx:
            cmd += ["--approx", approx]
        run(cmd)
        js = tmp / f"{scene}_{setting}.json"
        run([harness, "compare", img, tmp / f"{scene}_benchmark.exr", "--spec", ROOT / spec, "--json", js])
        d = json.loads(js.read_text())
        c = d["channels"]["combined"]
        measured = {k: c[k.split(".")[0]][k.split(".")[1]] for k in FLOORS}
        label = c["structured"].get("alignment", {}).get("label") if isinstance(c["structured"].get("alignment"), dict) else None
        return scene, setting, d["nonbackground_pixels"], measured, c["dominant"], label

    with concurrent.futures.ThreadPoolExecutor(args.jobs) as ex:
        list(ex.map(bench, measured_scenes))
        pairs = [(s, t) for s in measured_scenes for t in settings_of(s)]
        results = list(ex.map(lambda p: case(*p), pairs))

    old = json.loads((ROOT / "tests/thresholds.json").read_text()) if args.scenes else {"cases": []}
    cases = [c for c in old["cases"] if c["scene"] not in measured_scenes]
    for scene, setting, n, measured, dominant, label in results:
        gates, why = {}, []
        for key, value in measured.items():
            floor = FLOORS[key] * (n if key in SUMS else 1)
            gate = max(MARGIN * value, floor)
            gates[f"channels.combined.{key}"] = float(f"{gate:.3g}")
            why.append(f"{key} measured {value:.3g}" + (" (floor)" if gate == floor else ""))
        cases.append({"scene": scene, "setting": setting, "max": gates,
                      "measured": {k: float(f"{v:.4g}") for k, v in measured.items()},
                      "dominant": dominant if isinstance(dominant, str) else dominant.get("class", str(dominant)),
                      "alignment": label,
                      "why": f"{MARGIN}x the value measured by make_thresholds.py, floors {FLOORS} "
                             f"(sums scaled by the {n} non-background pixels): " + "; ".join(why)})
        print(f"{scene:11s} {setting:15s} " + " ".join(f"{k}={v:.3g}" for k, v in measured.items()))

    doc = {
        "about": "Regression thresholds: ctest renders each scene's benchmark (exact, or the scene's "
                 "benchmark method) and each setting's image by the scene's method (pt unless named), then "
                 "gates `harness compare` on these combined-channel metrics. Regenerate with "
                 "tests/regression/make_thresholds.py BUILD_DIR [--scenes ...] after an intended change, "
                 "and review the diff.",
        "margin": MARGIN,
        "floors": FLOORS,
        "scenes": {k: dict({"spec": v[0], "size": v[1]},
                           **({"method": METHODS[k]} if k in METHODS else {}),
                           **({"benchmark": BENCHMARKS[k]} if k in BENCHMARKS else {}))
                   for k, v in SCENES.items()},
        "settings": SETTINGS,
        "raymarch_settings": RAYMARCH_SETTINGS,
        "cases": cases,
    }
    (ROOT / "tests/thresholds.json").write_text(json.dumps(doc, indent=1) + "\n")
    print(f"wrote {ROOT / 'tests/thresholds.json'} ({len(cases)} cases)")


if __name__ == "__main__":
    main()
