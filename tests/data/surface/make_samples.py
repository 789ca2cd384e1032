#!/usr/bin/python3
"""Writes the surface-reader samples of this folder with VTK's own writers
(an independent implementation of each format) and states what they hold.

    /usr/bin/python3 tests/data/surface/make_samples.py     (Debian's python3-vtk9)

A unit sphere from vtkSphereSource (theta 10, phi 6: 80 triangles, 42 points,
normals at the points), written as PLY (ascii, binary little- and big-endian,
with normals), STL (ascii and binary; STL repeats each vertex per facet),
OBJ (with vn), and by hand as OFF and NOFF; sphere.json lists the points, the
triangles and the point normals as VTK holds them. tests/mesh/triangle_mesh_test
reads every file and compares.
"""
import json
import os

import vtk
from vtk.util.numpy_support import vtk_to_numpy

HERE = os.path.dirname(os.path.abspath(__file__))


def sphere():
    s = vtk.vtkSphereSource()
    s.SetThetaResolution(10)
    s.SetPhiResolution(6)
    s.SetRadius(1.0)
    s.Update()
    return s.GetOutput()


def main():
    poly = sphere()
    points = vtk_to_numpy(poly.GetPoints().GetData()).astype(float)
    normals = vtk_to_numpy(poly.GetPointData().GetNormals()).astype(float)
    polys = vtk_to_numpy(poly.GetPolys().GetConnectivityArray()).reshape(-1, 3)
    for name, ascii_, big in (("sphere_ascii.ply", True, False), ("sphere_le.ply", False, False),
                              ("sphere_be.ply", False, True)):
        w = vtk.vtkPLYWriter()
        w.SetFileName(os.path.join(HERE, name))
        w.SetInputData(poly)
        w.SetFileTypeToASCII() if ascii_ else w.SetFileTypeToBinary()
        w.SetDataByteOrderToBigEndian() if big else w.SetDataByteOrderToLittleEndian()
        w.Write()
    for name, ascii_ in (("sphere_ascii.stl", True), ("sphere_binary.stl", False)):
        w = vtk.vtkSTLWriter()
        w.SetFileName(os.path.join(HERE, name))
        w.SetInputData(poly)
        w.SetFileTypeToASCII() if ascii_ else w.SetFileTypeToBinary()
        w.Write()
    w = vtk.vtkOBJWriter()
    w.SetFileName(os.path.join(HERE, "sphere.obj"))
    w.SetInputData(poly)
    w.Write()
    with open(os.path.join(HERE, "sphere.off"), "w") as f:
        f.write("OFF\n# vtkSphereSource, theta 10, phi 6\n%d %d 0\n" % (len(points), len(polys)))
        f.writelines("%.17g %.17g %.17g\n" % tuple(p) for p in points)
        f.writelines("3 %d %d %d\n" % tuple(t) for t in polys)
    with open(os.path.join(HERE, "sphere_normals.off"), "w") as f:
        f.write("NOFF\n%d %d 0\n" % (len(points), len(polys)))
        f.writelines("%.17g %.17g %.17g %.17g %.17g %.17g\n" % (tuple(p) + tuple(n)) for p, n in zip(points, normals))
        f.writelines("3 %d %d %d\n" % tuple(t) for t in polys)
    with open(os.path.join(HERE, "sphere.json"), "w") as f:
        json.dump({"points": points.tolist(), "triangles": polys.tolist(), "normals": normals.tolist()}, f)
        f.write("\n")


if __name__ == "__main__":
    main()
