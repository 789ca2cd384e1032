#!/usr/bin/env python3
"""vtk_read.py OUTDIR FILE...: reads each FILE with VTK's own reader for its
extension (.slc: vtkSLCReader; .vtk: vtkStructuredPointsReader), for the tests
that compare vkvr's readers with VTK's. Writes OUTDIR/N.f64 (file N's scalars,
float64, i fastest) and OUTDIR/manifest.json: per file its dimensions, spacing,
origin, the positions of its first and last sample and its scalar type."""
import json
import os
import sys

from common import require

np, vtk = require(["numpy", "vtk"], "vtk_read.py")
from vtk.util import numpy_support  # noqa: E402

out, files = sys.argv[1], sys.argv[2:]
report = []
for n, path in enumerate(files):
    reader = vtk.vtkSLCReader() if path.endswith(".slc") else vtk.vtkStructuredPointsReader()
    reader.SetFileName(path)
    reader.Update()
    image = reader.GetOutput()
    scalars = image.GetPointData().GetScalars()
    if scalars is None:
        sys.exit(f"vtk_read.py: VTK read no scalars from {path}")
    values = numpy_support.vtk_to_numpy(scalars)
    values.astype("<f8").tofile(os.path.join(out, f"{n}.f64"))
    report.append(dict(path=path, dims=list(image.GetDimensions()), spacing=list(image.GetSpacing()),
                       origin=list(image.GetOrigin()), first=list(image.GetPoint(0)),
                       last=list(image.GetPoint(image.GetNumberOfPoints() - 1)), type=values.dtype.name))
with open(os.path.join(out, "manifest.json"), "w") as f:
    json.dump(dict(files=report, vtk=vtk.vtkVersion.GetVTKVersion()), f)
