#!/usr/bin/python3
"""8-bit PNG previews of EXR files, for docs only (clamped, A dropped; never compared).

    tools/png_preview.py IN.exr OUT.png [--scale K]

Reads the EXR files exr_write.py writes (tools/exr_read.py); --scale K
shrinks by an integer factor (box filter) to keep committed pictures small.
"""

import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import numpy as np  # noqa: E402
import vtk  # noqa: E402
from vtk.util import numpy_support  # noqa: E402

from exr_read import read_exr  # noqa: E402


def write_png(path, rgb):
    """rgb: H x W x 3 floats in [0, 1] (clamped), row 0 at the top."""
    h, w = rgb.shape[:2]
    pixels = (np.clip(rgb, 0.0, 1.0) * 255.0 + 0.5).astype(np.uint8)[::-1].reshape(-1, 3)
    image = vtk.vtkImageData()
    image.SetDimensions(w, h, 1)
    image.GetPointData().SetScalars(numpy_support.numpy_to_vtk(pixels.copy(), deep=True))
    writer = vtk.vtkPNGWriter()
    writer.SetFileName(path)
    writer.SetInputData(image)
    writer.Write()


def read_png(path):
    """H x W x 3 floats in [0, 1], row 0 at the top."""
    reader = vtk.vtkPNGReader()
    reader.SetFileName(path)
    reader.Update()
    image = reader.GetOutput()
    w, h, _ = image.GetDimensions()
    pixels = numpy_support.vtk_to_numpy(image.GetPointData().GetScalars()).reshape(h, w, -1)[::-1]
    if pixels.shape[2] < 3:  # grey (+ alpha)
        pixels = np.repeat(pixels[:, :, :1], 3, axis=2)
    return pixels[:, :, :3].astype(np.float32) / 255.0


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("input")
    p.add_argument("output")
    p.add_argument("--scale", type=int, default=1)
    args = p.parse_args(argv)
    rgb = read_exr(args.input)[0][:, :, :3]
    k = args.scale
    if k > 1:
        h, w = rgb.shape[0] // k * k, rgb.shape[1] // k * k
        rgb = rgb[:h, :w].reshape(h // k, k, w // k, k, 3).mean(axis=(1, 3))
    write_png(args.output, rgb)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
