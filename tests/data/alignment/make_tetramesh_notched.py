#!/usr/bin/python3
"""tetramesh_notched.vtk: VTK's tetraMesh.vtk (../shared/data/vtk_tetramesh_small) without
the tets whose centroid lies above the middle of its bounding box in both x and y, a notch
that makes the mesh non-convex (tetraMesh itself is convex). For the alignment tests
(docs/alignment.md): sort=centroid on a non-convex mesh. Needs Debian's python3-vtk9.

    /usr/bin/python3 tests/data/alignment/make_tetramesh_notched.py ../shared/data/vtk_tetramesh_small/tetraMesh.vtk \\
        tests/data/alignment/tetramesh_notched.vtk
"""
import sys

import vtk

reader = vtk.vtkUnstructuredGridReader()
reader.SetFileName(sys.argv[1])
reader.Update()
grid = reader.GetOutput()
xmin, xmax, ymin, ymax, _, _ = grid.GetBounds()
cx, cy = (xmin + xmax) / 2, (ymin + ymax) / 2
out = vtk.vtkUnstructuredGrid()
out.SetPoints(grid.GetPoints())
out.GetPointData().ShallowCopy(grid.GetPointData())
out.Allocate()
for i in range(grid.GetNumberOfCells()):
    cell = grid.GetCell(i)
    corners = [cell.GetPoints().GetPoint(k) for k in range(4)]
    if sum(p[0] for p in corners) / 4 > cx and sum(p[1] for p in corners) / 4 > cy:
        continue
    out.InsertNextCell(grid.GetCellType(i), cell.GetPointIds())
writer = vtk.vtkUnstructuredGridWriter()
writer.SetFileName(sys.argv[2])
writer.SetInputData(out)
writer.Write()
print(f"{out.GetNumberOfCells()} of {grid.GetNumberOfCells()} tets kept")
