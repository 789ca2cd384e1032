#!/usr/bin/python3
"""Frame times of VTK's volume mappers on a vkvr generation spec.

    tools/vtk_time.py SPEC --mapper projected|raycast|zsweep|gpu|fixed [--integrator ...] --repeat N

Loads the mesh and builds the scene once (not timed), then renders N frames
of the spec's view and prints one JSON line per frame:
    {"frame": i, "seconds": t, "mapper": ..., "integrator": ..., ...}
Each time is vtkRenderWindow::Render() followed by WaitForCompletion()
(glFinish), so it covers sorting, projection or ray casting and compositing,
and excludes file reading and pixel read-back; cpu_seconds is the process's
CPU time over the frame, all threads (Mesa llvmpipe rasterises in threads of
this process). Frame 0 after the warm-up is
reported like the others; the warm-up frame itself (VTK's first frame, which
builds tables and uploads buffers) is not timed. Benchmarks alternate these
runs with vkvr's and quote medians.
"""

import json
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import vtk  # noqa: E402

import vtk_render  # noqa: E402


def main(argv):
    parser = vtk_render.parse_args(argv, __doc__.split("\n\n")[0])
    parser.add_argument("--repeat", type=int, default=5, help="frames to time (default 5)")
    args = parser.parse_args(argv)
    if args.repeat < 1:
        parser.error("--repeat must be >= 1")
    spec = vtk_render.prepare(args, "vtk_time")
    scene = vtk_render.build_scene(spec, args, "vtk_time")
    common = {"mapper": args.mapper, "integrator": scene.integrator, "spec": os.path.abspath(args.spec),
              ("cells" if scene.image_data else "tets"): scene.cells(), "width": scene.width,
              "height": scene.height, "vtk_version": vtk.vtkVersion.GetVTKVersion()}
    for frame in range(args.repeat):
        start, cpu = time.perf_counter(), time.process_time()
        scene.render()
        seconds, cpu = time.perf_counter() - start, time.process_time() - cpu
        print(json.dumps(dict(common, frame=frame, seconds=seconds, cpu_seconds=cpu), sort_keys=True), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
