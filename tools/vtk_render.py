#!/usr/bin/python3
"""Renders a vkvr generation spec with VTK's volume mappers.

    tools/vtk_render.py SPEC -o OUT.exr --mapper projected|raycast|zsweep|gpu|fixed
                        [--integrator linear|partial|preintegration|homogeneous]

projected, raycast, zsweep: VTK's unstructured-grid mappers, on vkvr's tet
split (interpolation "linear"); gpu, fixed: vtkGPUVolumeRayCastMapper and
vtkFixedPointVolumeRayCastMapper on image data (STRUCTURED_POINTS,
interpolation "trilinear"), linear interpolation set explicitly, adaptive
sample distances off, sample distance half the smallest spacing.

Objects (opaque meshes, isosurfaces) become VTK polydata actors lit by the
spec's lights and material; volumes are drawn unshaded.

Writes an RGBA float EXR carrying the resolved spec ("vkvr.spec") and VTK's
settings ("vkvr.renderer"). Specs VTK cannot represent are refused with the
parameter named, exit status 2. Needs Debian's python3-vtk9 (run with
/usr/bin/python3); without an X display it starts a private Xvfb.
docs/peers.md documents the mapping.
"""

import argparse
import json
import os
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import vkvr_spec  # noqa: E402
import vtk_scene  # noqa: E402
from exr_write import write_exr  # noqa: E402


def parse_args(argv, description):
    p = argparse.ArgumentParser(description=description)
    p.add_argument("spec", help="vkvr generation spec (JSON)")
    p.add_argument("--mapper", required=True, choices=vtk_scene.MAPPERS)
    p.add_argument("--integrator", choices=vtk_scene.INTEGRATORS,
                   help="ray integrator of the raycast and zsweep mappers (default: VTK's own choice)")
    p.add_argument("--vkvr", default=default_vkvr(),
                   help="vkvr CLI, whose 'spec resolve' checks the spec and gives the stored spec "
                        "(default: $VKVR_CLI if built, else vkvr on PATH; without it the spec is resolved here)")
    return p


def default_vkvr():
    cli = os.environ.get("VKVR_CLI")
    return cli if cli and os.path.isfile(cli) else shutil.which("vkvr")


def resolved_spec_text(args, spec, prog):
    """(JSON text for vkvr.spec, who resolved it): vkvr's own resolution where the CLI is at hand.

    Storing exactly what vkvr stores lets the harness's spec diff show only
    real parameter differences between a VTK image and a vkvr one.
    """
    if not args.vkvr:
        return json.dumps(spec, sort_keys=True, separators=(",", ":")), "tools/vkvr_spec.py"
    try:
        run = subprocess.run([args.vkvr, "spec", "resolve", args.spec], capture_output=True, text=True)
    except OSError as e:
        sys.stderr.write("%s: --vkvr %s: %s\n" % (prog, args.vkvr, e.strerror))
        sys.exit(2)
    if run.returncode != 0:
        sys.stderr.write("%s: %s: vkvr spec resolve refused it:\n%s" % (prog, args.spec, run.stderr))
        sys.exit(2)
    doc = json.loads(run.stdout)
    return json.dumps(doc, sort_keys=True, separators=(",", ":"), ensure_ascii=False), "vkvr spec resolve"


def prepare(args, prog):
    """The resolved spec, or exit 2 with the refused parameter named."""
    try:
        if args.mapper in ("projected", "gpu", "fixed") and args.integrator is not None:
            raise vkvr_spec.Refusal("--integrator", "the %s mapper has no choice of ray integrator" % args.mapper)
        spec = vkvr_spec.load(args.spec)
        vkvr_spec.check_vtk_representable(spec)
        return spec
    except vkvr_spec.Refusal as e:
        sys.stderr.write("%s: %s: %s\n" % (prog, args.spec, e))
        sys.exit(2)


def build_scene(spec, args, prog):
    try:
        return vtk_scene.Scene(spec, args.mapper, args.integrator)
    except vkvr_spec.Refusal as e:
        sys.stderr.write("%s: %s: %s\n" % (prog, args.spec, e))
        sys.exit(2)
    except RuntimeError as e:  # no display
        sys.stderr.write("%s: %s\n" % (prog, e))
        sys.exit(1)


def main(argv):
    parser = parse_args(argv, __doc__.split("\n\n")[0])
    parser.add_argument("-o", "--output", required=True, help="output EXR file")
    args = parser.parse_args(argv)
    spec = prepare(args, "vtk_render")
    spec_text, resolver = resolved_spec_text(args, spec, "vtk_render")
    scene = build_scene(spec, args, "vtk_render")
    scene.render()
    settings = dict(scene.settings(), spec_resolved_by=resolver)
    attributes = {
        "vkvr.spec": spec_text,
        "vkvr.renderer": json.dumps(settings, sort_keys=True, separators=(",", ":")),
    }
    write_exr(args.output, scene.pixels(), attributes)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
