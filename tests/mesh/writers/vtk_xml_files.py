#!/usr/bin/env python3
"""vtk_xml_files.py OUTDIR: .vti and .vtr files written by VTK's own
vtkXMLImageDataWriter and vtkXMLRectilinearGridWriter for vti_reader_test and
vtr_reader_test.

An ImageData with an extent not starting at 0, an origin, a negative spacing
and a Direction matrix (a rotation with a reflection), point arrays of several
types and components and a cell array; the same RectilinearGrid-wise with
uneven and decreasing coordinates. Each in every encoding of the writers
(ascii, base64 binary, appended raw and base64, zlib-compressed with small
blocks, UInt64 headers, big-endian), and VTK's wavelet source written as three
pieces. Positions are VTK's own GetPoint; values are VTK's arrays. See
common.py for the manifest."""
import os
import sys

from common import positions, require, samples, write_manifest

np, vtk = require(["numpy", "vtk"], "vtk_xml_files.py")
from vtk.util import numpy_support  # noqa: E402

out = sys.argv[1]
os.makedirs(out, exist_ok=True)
entries = []

ARRAYS = [("u8", "uint8", 1), ("i16", "int16", 1), ("f32x3", "float32", 3), ("f64", "float64", 1), ("u64", "uint64", 1)]


def fill(dataset):
    """Point arrays of ARRAYS and a cell array 'cells' (int32)."""
    n = dataset.GetNumberOfPoints()
    for name, dtype, comps in ARRAYS:
        a = numpy_support.numpy_to_vtk(samples(dtype, (n * comps, 1, 1), seed=len(name)).reshape(n, comps), deep=1)
        a.SetName(name)
        dataset.GetPointData().AddArray(a)
    c = numpy_support.numpy_to_vtk(samples("int32", (dataset.GetNumberOfCells(), 1, 1), seed=9).ravel(), deep=1)
    c.SetName("cells")
    dataset.GetCellData().AddArray(c)


def describe(dataset):
    arrays = []
    for data, location in ((dataset.GetPointData(), "vertex"), (dataset.GetCellData(), "cell")):
        for k in range(data.GetNumberOfArrays()):
            a = data.GetArray(k)
            v = numpy_support.vtk_to_numpy(a)
            arrays.append(dict(name=a.GetName(), location=location, components=a.GetNumberOfComponents(),
                               type=v.dtype.name, values=[x.item() for x in v.ravel()]))
    return dict(dims=list(dataset.GetDimensions()), arrays=arrays,
                positions=[list(dataset.GetPoint(i)) for i in range(dataset.GetNumberOfPoints())])


ENCODINGS = [  # name, data mode, zlib, encode appended, UInt64 header, big-endian, block size
    ("ascii", "ascii", False, False, False, False, None),
    ("binary", "binary", False, False, False, False, None),
    ("binary_zlib_blocks", "binary", True, False, False, False, 64),
    ("appended_raw", "appended", False, False, False, False, None),
    ("appended_raw_zlib_uint64_big", "appended", True, False, True, True, None),
    ("appended_base64", "appended", False, True, False, False, None),
    ("appended_base64_zlib_blocks_big", "appended", True, True, False, True, 48),
]


def write(writer, name, source, mode, zlib, encode, header64, big, block, pieces=1):
    w = writer()
    w.SetFileName(os.path.join(out, name))
    if isinstance(source, vtk.vtkAlgorithm):
        w.SetInputConnection(source.GetOutputPort())
    else:
        w.SetInputData(source)
    {"ascii": w.SetDataModeToAscii, "binary": w.SetDataModeToBinary, "appended": w.SetDataModeToAppended}[mode]()
    w.SetCompressorTypeToZLib() if zlib else w.SetCompressorTypeToNone()
    if block:
        w.SetBlockSize(block)
    w.SetEncodeAppendedData(1 if encode else 0)
    w.SetHeaderTypeToUInt64() if header64 else w.SetHeaderTypeToUInt32()
    w.SetByteOrderToBigEndian() if big else w.SetByteOrderToLittleEndian()
    w.SetNumberOfPieces(pieces)
    assert w.Write() == 1, name


image = vtk.vtkImageData()
image.SetExtent(2, 5, -1, 1, 3, 6)
image.SetOrigin(1.5, -2.0, 0.25)
image.SetSpacing(0.5, 2.0, -1.25)
image.SetDirectionMatrix(0, -1, 0, 1, 0, 0, 0, 0, -1)  # a rotation about z and a reflection of z
fill(image)
grid = vtk.vtkRectilinearGrid()
grid.SetExtent(-1, 2, 0, 2, 5, 6)
for axis, coords in zip((grid.SetXCoordinates, grid.SetYCoordinates, grid.SetZCoordinates),
                        ([0.0, 0.5, 2.0, 2.25], [3.0, 1.0, -4.5], [-1.0, 10.0])):  # y decreasing
    axis(numpy_support.numpy_to_vtk(np.array(coords, dtype=np.float64), deep=1))
fill(grid)
for enc in ENCODINGS:
    for writer, data, ext in ((vtk.vtkXMLImageDataWriter, image, "vti"), (vtk.vtkXMLRectilinearGridWriter, grid, "vtr")):
        name = f"{ext}_{enc[0]}.{ext}"
        write(writer, name, data, *enc[1:])
        entries.append(dict(path=name, **describe(data)))

# VTK's wavelet source, streamed by the writer as three pieces of one file.
wavelet = vtk.vtkRTAnalyticSource()
wavelet.SetWholeExtent(-2, 3, 0, 4, 1, 6)
write(vtk.vtkXMLImageDataWriter, "wavelet_pieces.vti", wavelet, "appended", True, False, False, False, None, 3)
whole = vtk.vtkRTAnalyticSource()  # the streamed source's output is its last piece: a fresh one, whole
whole.SetWholeExtent(-2, 3, 0, 4, 1, 6)
whole.Update()
entries.append(dict(path="wavelet_pieces.vti", **describe(whole.GetOutput())))
# A rectilinear grid written as two (whole, repeated) pieces: the pieces must agree.
write(vtk.vtkXMLRectilinearGridWriter, "vtr_two_pieces.vtr", grid, "ascii", False, False, False, False, None, 2)
entries.append(dict(path="vtr_two_pieces.vtr", **describe(grid)))
write_manifest(out, entries, vtk=vtk.vtkVersion.GetVTKVersion())
