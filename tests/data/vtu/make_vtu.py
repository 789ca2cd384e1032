#!/usr/bin/python3
"""Writes the reference .vtu files of this folder with VTK's own
vtkXMLUnstructuredGridWriter (Debian python3-vtk9, run with /usr/bin/python3),
so that vtu_reader_test checks readVtu against an independent writer.

The mesh is the one vtu_reader_test builds by hand (mixedPiece): a unit-cube
hexahedron, a wedge sharing its x = 1 face, a pyramid on its z = 1 face and a
separate tetrahedron, with point data temperature = x + 2y + 3z (Float64),
velocity = (x, -y, 2z) (Float32) and cell data material = 7..10 (Int32),
pair = (c+1, -(c+1)) (Int16, 2 components).
"""
import os
import vtk

HERE = os.path.dirname(os.path.abspath(__file__))

pts = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1),
       (2, 0, 0), (2, 0, 1), (0.5, 0.5, 1.5), (3, 0, 0), (4, 0, 0), (3, 1, 0), (3, 0, 1)]
cells = [(vtk.VTK_HEXAHEDRON, [0, 1, 2, 3, 4, 5, 6, 7]), (vtk.VTK_WEDGE, [1, 2, 8, 5, 6, 9]),
         (vtk.VTK_PYRAMID, [4, 5, 6, 7, 10]), (vtk.VTK_TETRA, [11, 12, 13, 14])]

grid = vtk.vtkUnstructuredGrid()
points = vtk.vtkPoints()
points.SetDataTypeToDouble()
temp = vtk.vtkDoubleArray(); temp.SetName("temperature")
vel = vtk.vtkFloatArray(); vel.SetName("velocity"); vel.SetNumberOfComponents(3)
for x, y, z in pts:
    points.InsertNextPoint(x, y, z)
    temp.InsertNextValue(x + 2 * y + 3 * z)
    vel.InsertNextTuple3(x, -y, 2 * z)
grid.SetPoints(points)
grid.GetPointData().AddArray(temp)
grid.GetPointData().AddArray(vel)
mat = vtk.vtkIntArray(); mat.SetName("material")
pair = vtk.vtkShortArray(); pair.SetName("pair"); pair.SetNumberOfComponents(2)
for c, (kind, ids) in enumerate(cells):
    idl = vtk.vtkIdList()
    for i in ids:
        idl.InsertNextId(i)
    grid.InsertNextCell(kind, idl)
    mat.InsertNextValue(7 + c)
    pair.InsertNextTuple2(c + 1, -(c + 1))
grid.GetCellData().AddArray(mat)
grid.GetCellData().AddArray(pair)


def write(name, mode, compress=False, encode=False, header64=False, big=False, block=None, data=grid):
    w = vtk.vtkXMLUnstructuredGridWriter()
    w.SetFileName(os.path.join(HERE, name))
    w.SetInputData(data)
    {"ascii": w.SetDataModeToAscii, "binary": w.SetDataModeToBinary, "appended": w.SetDataModeToAppended}[mode]()
    if compress:
        w.SetCompressorTypeToZLib()
    else:
        w.SetCompressorTypeToNone()
    if block:
        w.SetBlockSize(block)
    w.SetEncodeAppendedData(1 if encode else 0)
    w.SetHeaderTypeToUInt64() if header64 else w.SetHeaderTypeToUInt32()
    w.SetByteOrderToBigEndian() if big else w.SetByteOrderToLittleEndian()
    assert w.Write() == 1


write("mixed_ascii.vtu", "ascii")
write("mixed_binary.vtu", "binary")
write("mixed_binary_zlib_blocks.vtu", "binary", compress=True, block=64)
write("mixed_appended_raw.vtu", "appended")
write("mixed_appended_raw_zlib_uint64_big.vtu", "appended", compress=True, header64=True, big=True)
write("mixed_appended_base64_zlib.vtu", "appended", compress=True, encode=True, block=48)

# VTK's post.vtk (../shared/data, VTKData, BSD-style) rewritten by VTK as
# appended raw zlib .vtu: a real mesh from an independent writer.
POST = os.path.join(HERE, "../../../../shared/data/lox_post_tets_vtk/post.vtk")
if os.path.exists(POST):
    r = vtk.vtkUnstructuredGridReader()
    r.SetFileName(POST)
    r.ReadAllFieldsOn()
    r.ReadAllScalarsOn()
    r.Update()
    w = vtk.vtkXMLUnstructuredGridWriter()
    w.SetFileName(os.path.join(HERE, "post_vtk_appended_zlib.vtu"))
    w.SetInputData(r.GetOutput())
    w.SetDataModeToAppended()
    w.SetCompressorTypeToZLib()
    w.SetCompressionLevel(9)
    assert w.Write() == 1
