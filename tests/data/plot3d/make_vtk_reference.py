#!/usr/bin/python3
"""Reference values from VTK's own PLOT3D reader (vtkMultiBlockPLOT3DReader,
Debian python3-vtk9; run with /usr/bin/python3), for plot3d_reader_test.

1. Writes two small PLOT3D grid/solution pairs here, in layouts VTK is told
   explicitly (so VTK, not vkvr's detection, fixes their meaning):
   multi_le_markers_iblank.{xyz,q}: 2 grids, little-endian, Fortran record
   markers, IBLANK (values 1, 0, -1, 2), float32;
   single_be_f64.{xyz,q}: 1 grid, big-endian, no markers, float64.
2. Stores in vtk_reference.json what VTK reads from them (points, IBlank,
   q, its functions 110 pressure, 120 temperature, 130 enthalpy, 144 kinetic
   energy, 153 velocity magnitude, 170 entropy, 112 Mach number, and the
   cells it hides for blanking), and the same functions at sampled points of
   the real blunt fin (../../../../shared/data, when present).
"""
import json
import math
import os
import struct

import vtk

HERE = os.path.dirname(os.path.abspath(__file__))
FUNCTIONS = {110: "Pressure", 120: "Temperature", 130: "Enthalpy", 144: "KineticEnergy",
             153: "VelocityMagnitude", 170: "Entropy", 112: "MachNumber"}


def grids_for(multi):
    grids = [(3, 2, 2), (2, 3, 4)] if multi else [(4, 3, 2)]
    return grids


def point(g, dims, i):
    ni, nj, _ = dims
    a, b, c = i % ni, (i // ni) % nj, i // (ni * nj)
    return (a + 0.25 * b + 10.0 * g, 2.0 * b + 0.1 * a * c, 3.0 * c + 0.5 * a)


def iblank(g, i):
    return [1, 0, -1, 2][(i * 7 + g) % 4] if i % 3 == 0 else 1


def conserved(g, i):
    rho = 1.0 + 0.125 * i + g
    v = (0.5, -0.25 + 0.03125 * i, 0.125 * g)
    p = (1 / 1.4) * (1.0 + 0.0625 * i)
    e = p / 0.4 + 0.5 * rho * sum(x * x for x in v)
    return rho, [rho * x for x in v], e


def write(name, multi, little, markers, blank, f64):
    end = "<" if little else ">"
    real = "d" if f64 else "f"
    grids = grids_for(multi)

    def rec(out, payload):
        if markers:
            out += struct.pack(end + "i", len(payload))
        out += payload
        if markers:
            out += struct.pack(end + "i", len(payload))

    xyz, q = bytearray(), bytearray()
    for out in (xyz, q):
        if multi:
            rec(out, struct.pack(end + "i", len(grids)))
        rec(out, b"".join(struct.pack(end + "3i", *d) for d in grids))
    for g, d in enumerate(grids):
        n = d[0] * d[1] * d[2]
        pts = [point(g, d, i) for i in range(n)]
        body = b"".join(struct.pack(end + "%d%s" % (n, real), *[p[a] for p in pts]) for a in range(3))
        if blank:
            body += struct.pack(end + "%di" % n, *[iblank(g, i) for i in range(n)])
        rec(xyz, body)
        rec(q, struct.pack(end + "4" + real, 0.8, 2.0, 5e5, 0.25 * (g + 1)))
        qs = [conserved(g, i) for i in range(n)]
        body = struct.pack(end + "%d%s" % (n, real), *[s[0] for s in qs])
        for a in range(3):
            body += struct.pack(end + "%d%s" % (n, real), *[s[1][a] for s in qs])
        body += struct.pack(end + "%d%s" % (n, real), *[s[2] for s in qs])
        rec(q, body)
    open(os.path.join(HERE, name + ".xyz"), "wb").write(xyz)
    open(os.path.join(HERE, name + ".q"), "wb").write(q)
    return dict(MultiGrid=multi, ByteOrder=little, HasByteCount=markers, IBlanking=blank, DoublePrecision=f64)


def vtk_read(xyz, q, multi, little, markers, blank, f64):
    r = vtk.vtkMultiBlockPLOT3DReader()
    r.SetXYZFileName(xyz)
    r.SetQFileName(q)
    r.SetBinaryFile(1)
    r.SetMultiGrid(int(multi))
    r.SetHasByteCount(int(markers))
    r.SetIBlanking(int(blank))
    r.SetDoublePrecision(int(f64))
    r.SetByteOrderToLittleEndian() if little else r.SetByteOrderToBigEndian()
    r.SetGamma(1.4)
    for f in FUNCTIONS:
        r.AddFunction(f)
    r.Update()
    return r.GetOutput()


def array(data, name):
    a = data.GetArray(name)
    c = a.GetNumberOfComponents()
    return [None if math.isnan(v) else v for i in range(a.GetNumberOfTuples()) for v in a.GetTuple(i)][: a.GetNumberOfTuples() * c]


reference = {"small": {}}
for name, args in [("multi_le_markers_iblank", (True, True, True, True, False)),
                   ("single_be_f64", (False, False, False, False, True))]:
    write(name, *args)
    out = vtk_read(os.path.join(HERE, name + ".xyz"), os.path.join(HERE, name + ".q"), *args)
    grids = []
    for b in range(out.GetNumberOfBlocks()):
        g = out.GetBlock(b)
        pd = g.GetPointData()
        entry = {"dims": list(g.GetDimensions()),
                 "points": [v for i in range(g.GetNumberOfPoints()) for v in g.GetPoint(i)],
                 "hidden_cells": [c for c in range(g.GetNumberOfCells()) if not g.IsCellVisible(c)]}
        for a in ["Density", "Momentum", "StagnationEnergy"] + list(FUNCTIONS.values()) + (["IBlank"] if args[3] else []):
            entry[a] = array(pd, a)
        grids.append(entry)
    reference["small"][name] = grids

D = os.path.join(HERE, "../../../../shared/data/bluntfin_plot3d/")
if os.path.exists(D):
    out = vtk_read(D + "bluntfinxyz.bin", D + "bluntfinq.bin", False, False, False, False, False).GetBlock(0)
    pd = out.GetPointData()
    sample = list(range(0, out.GetNumberOfPoints(), 997))
    reference["bluntfin"] = {"sample": sample}
    for a in FUNCTIONS.values():
        arr = pd.GetArray(a)
        reference["bluntfin"][a] = [arr.GetValue(i) for i in sample]
        reference["bluntfin"][a + "_range"] = list(arr.GetRange())

json.dump(reference, open(os.path.join(HERE, "vtk_reference.json"), "w"), indent=0)
