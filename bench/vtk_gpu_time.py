#!/usr/bin/python3
"""VTK's vtkGPUVolumeRayCastMapper on the lattice of a vkvr spec, timed.

    /usr/bin/python3 bench/vtk_gpu_time.py RESOLVED_SPEC.json --step D --repeat N [--image OUT.png]

RESOLVED_SPEC.json is `vkvr spec resolve` output (every default explicit) of
a spec with one STRUCTURED_POINTS grid. The scene is VTK's, built from the
spec as tools/vtk_scene.py maps it (camera, window, colour and opacity
tables with ScalarOpacityUnitDistance 1 / max extinction): linear
interpolation, sample distance D world units with AutoAdjustSampleDistances
and jittering off, offscreen on Mesa llvmpipe through a private Xvfb.
Prints one JSON line:
  cold_seconds: from this script's start (before `import vtk`) to the first
    frame's pixels read back and written (--image), less the Xvfb start-up:
    a user's one render of one file;
  frames: the warm frames' seconds, each Render() + WaitForCompletion() (the
    3-D texture and tables already on the device).
"""

import argparse
import json
import os
import sys
import time

START = time.perf_counter()
HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "tools"))

import vtk  # noqa: E402

import vtk_scene  # noqa: E402
import xvfb  # noqa: E402


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("spec")
    p.add_argument("--step", type=float, required=True, help="sample distance in world units")
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--image", help="write the first frame here (PNG), as a user's render would")
    args = p.parse_args(argv)
    with open(args.spec) as f:
        spec = json.load(f)
    grid = spec["dataset"]["grids"][0]
    x0 = time.perf_counter()
    if not xvfb.start():
        sys.exit("vtk_gpu_time: no X display and no Xvfb (install xvfb: scripts/setup.sh)")
    xvfb_seconds = time.perf_counter() - x0

    reader = vtk.vtkStructuredPointsReader()
    reader.SetFileName(grid["path"])
    reader.Update()
    mapper = vtk.vtkOpenGLGPUVolumeRayCastMapper()
    mapper.SetInputConnection(reader.GetOutputPort())
    mapper.SetBlendModeToComposite()
    mapper.SetAutoAdjustSampleDistances(0)
    mapper.SetLockSampleDistanceToInputSpacing(0)
    mapper.SetSampleDistance(args.step)
    mapper.SetUseJittering(0)
    volume = vtk.vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(vtk_scene.volume_property(spec))  # linear interpolation, shading off
    renderer = vtk.vtkRenderer()
    renderer.SetBackground(*spec["background"]["color"])
    renderer.AddVolume(volume)
    renderer.SetActiveCamera(vtk_scene.make_camera(spec, "raycast"))
    renderer.AutomaticLightCreationOff()
    window = vtk.vtkRenderWindow()
    window.SetOffScreenRendering(1)
    window.SetMultiSamples(0)
    window.AddRenderer(renderer)
    window.SetSize(spec["image"]["width"], spec["image"]["height"])

    window.Render()
    window.WaitForCompletion()
    grab = vtk.vtkWindowToImageFilter()
    grab.SetInput(window)
    grab.Update()
    if args.image:
        writer = vtk.vtkPNGWriter()
        writer.SetFileName(args.image)
        writer.SetInputConnection(grab.GetOutputPort())
        writer.Write()
    cold = time.perf_counter() - START - xvfb_seconds

    frames = []
    for _ in range(args.repeat):
        t = time.perf_counter()
        window.Render()
        window.WaitForCompletion()
        frames.append(time.perf_counter() - t)
    caps = [line for line in window.ReportCapabilities().splitlines() if line.startswith("OpenGL renderer string")]
    print(json.dumps({"cold_seconds": cold, "frames": frames, "xvfb_seconds": xvfb_seconds,
                      "gl_renderer": caps[0].split(":", 1)[1].strip() if caps else "",
                      "vtk_version": vtk.vtkVersion.GetVTKVersion(),
                      "dims": reader.GetOutput().GetDimensions()}), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
