"""A vkvr generation spec as a VTK scene: mesh or image, volume property, camera, window.

Shared by vtk_render.py (one image to EXR) and vtk_time.py (frame times).
docs/peers.md states the mapping and its assumptions; in short:
- extinction tau (per world unit) -> VTK scalar opacity tau * U with
  ScalarOpacityUnitDistance U = 1 / max(tau), so every opacity lies in [0, 1]
  (VTK's projected-tetrahedra mapper stores it in 8 bits) and VTK's
  attenuation opacity / U equals tau; for the image-data mappers (gpu, fixed),
  which read opacity as that of a slab of thickness U, opacity 1 - e^{-tau U};
- colour kappa (williams_max) -> VTK colour: VTK emits colour x attenuation;
- window -> parallel scale / view angle plus vtkCamera window centre;
- near/far -> the clipping range, and refused where they cut the data.
"""

import math

import numpy as np
import vtk
from vtk.util import numpy_support

import tet_split
import xvfb
from vkvr_spec import Refusal

MAPPERS = ["projected", "raycast", "zsweep", "gpu", "fixed"]
# VTK's image-data mappers, for lattices under trilinear interpolation: the
# GPU ray caster (what ParaView and most VTK applications use for image
# data) and the CPU fixed-point ray caster.
IMAGE_MAPPERS = ("gpu", "fixed")
INTEGRATORS = ["linear", "partial", "preintegration", "homogeneous"]

# vkvr's PLOT3D field names (renderer/mesh/derived_fields.h) -> VTK reader
# function number and the array it produces.
PLOT3D_FIELDS = {
    "density": (100, "Density"),
    "energy": (163, "StagnationEnergy"),
    "pressure": (110, "Pressure"),
    "temperature": (120, "Temperature"),
    "mach": (112, "MachNumber"),
    "enthalpy": (130, "Enthalpy"),
    "entropy": (170, "Entropy"),
    "kinetic_energy": (144, "KineticEnergy"),
    "velocity_magnitude": (153, "VelocityMagnitude"),
}


# ---------------------------------------------------------------- the mesh

def _read_grid(grid, path):
    fmt, field = grid["format"], grid["derived"] or grid["field"]
    if fmt == "vtk":
        reader = vtk.vtkDataSetReader()
        reader.SetFileName(grid["path"])
        reader.ReadAllScalarsOn()
        reader.ReadAllFieldsOn()
    elif fmt == "vtu":
        reader = vtk.vtkXMLUnstructuredGridReader()
        reader.SetFileName(grid["path"])
    elif fmt == "ucd":
        reader = vtk.vtkAVSucdReader()
        reader.SetFileName(grid["path"])
    elif fmt == "off":
        return _read_off(grid["path"], path)
    elif fmt == "slc":
        reader = vtk.vtkSLCReader()
        reader.SetFileName(grid["path"])
        reader.Update()
        data = reader.GetOutput()
        if data is None or data.GetNumberOfPoints() == 0:
            raise Refusal(path + "/path", "VTK read no points from %s" % grid["path"])
        data.GetPointData().GetScalars().SetName(field)  # vkvr calls an SLC's one field "scalar"
        return data, field
    else:  # plot3d
        if field not in PLOT3D_FIELDS:
            raise Refusal(path + ("/derived" if grid["derived"] else "/field"),
                          "PLOT3D field '%s' not mapped (known: %s)" % (field, ", ".join(PLOT3D_FIELDS)))
        reader = vtk.vtkMultiBlockPLOT3DReader()
        reader.SetXYZFileName(grid["path"])
        reader.SetQFileName(grid["solution"])
        reader.AutoDetectFormatOn()
        opts = grid["reader_options"]
        if "gamma" in opts:
            reader.SetGamma(float(opts["gamma"]))
        if opts.get("iblank") in ("yes", "no"):
            reader.SetIBlanking(opts["iblank"] == "yes")
        if opts.get("multigrid") in ("yes", "no"):
            reader.SetMultiGrid(opts["multigrid"] == "yes")
        reader.AddFunction(PLOT3D_FIELDS[field][0])
    reader.Update()
    data = reader.GetOutputDataObject(0)
    if fmt == "plot3d":
        append = vtk.vtkAppendFilter()
        it = data.NewIterator()
        it.InitTraversal()
        while not it.IsDoneWithTraversal():
            append.AddInputData(it.GetCurrentDataObject())
            it.GoToNextItem()
        append.Update()
        data, field = append.GetOutput(), PLOT3D_FIELDS[field][1]
    if data is None or data.GetNumberOfPoints() == 0:
        raise Refusal(path + "/path", "VTK read no points from %s" % grid["path"])
    return data, field


def _read_off(file, path):
    """The classic tetrahedral OFF: counts, 'x y z s' per vertex, 4 indices per tet."""
    try:
        tokens = open(file, encoding="ascii").read().split()
        nv, nt = int(tokens[0]), int(tokens[1])
        values = np.array(tokens[2:2 + 4 * nv], dtype=float).reshape(nv, 4)
        tets = np.array(tokens[2 + 4 * nv:2 + 4 * nv + 4 * nt], dtype=np.int64).reshape(nt, 4)
    except (ValueError, IndexError, UnicodeDecodeError) as e:
        raise Refusal(path + "/path", "malformed OFF file %s: %s" % (file, e))
    if tets.size and (tets.min() < 0 or tets.max() >= nv):
        raise Refusal(path + "/path", "OFF file %s: tet index out of range" % file)
    ug = vtk.vtkUnstructuredGrid()
    points = vtk.vtkPoints()
    points.SetData(numpy_support.numpy_to_vtk(values[:, :3].copy(), deep=True))
    ug.SetPoints(points)
    cells = vtk.vtkCellArray()
    conn = np.hstack([np.full((nt, 1), 4, np.int64), tets]).ravel()
    cells.SetCells(nt, numpy_support.numpy_to_vtkIdTypeArray(conn, deep=True))
    ug.SetCells(vtk.VTK_TETRA, cells)
    scalar = numpy_support.numpy_to_vtk(values[:, 3].copy(), deep=True)
    scalar.SetName("scalar")
    ug.GetPointData().AddArray(scalar)
    return ug, "scalar"


def _cells_by_type(data, path):
    """{VTK cell type: m x n point ids} of any VTK data set (ids as in its file)."""
    if not data.IsA("vtkUnstructuredGrid"):
        append = vtk.vtkAppendFilter()  # one input: ids kept; blanked cells become empty cells
        append.AddInputData(data)
        append.Update()
        data = append.GetOutput()
    cells = data.GetCells()
    offsets = numpy_support.vtk_to_numpy(cells.GetOffsetsArray()).astype(np.int64)
    conn = numpy_support.vtk_to_numpy(cells.GetConnectivityArray()).astype(np.int64)
    types = numpy_support.vtk_to_numpy(data.GetCellTypesArray())
    iblank = data.GetPointData().GetArray("IBlank")  # VTK's PLOT3D reader with IBlanking on
    hole = None if iblank is None else numpy_support.vtk_to_numpy(iblank) == 0
    out = {}
    for t in np.unique(types):
        rows = np.nonzero(types == t)[0]
        if t == tet_split.VTK_EMPTY_CELL:
            continue
        if t not in tet_split.VERTEX_COUNT:
            raise Refusal(path + "/path", "%d cells of VTK type %d, which vkvr does not split into tets"
                          % (len(rows), t))
        n = tet_split.VERTEX_COUNT[t]
        ids = conn[offsets[rows][:, None] + np.arange(n)]
        if hole is not None:  # as vkvr: only IBLANK 0 is a hole; cells touching one are left out
            keep = ~hole[ids].any(axis=1)
            ids, rows = ids[keep], rows[keep]
        out[int(t)] = (ids, rows)
    return out


def _grid_pieces(grid, path):
    """(points, {type: (ids, source rows)}, field values, field location) per copy of the grid."""
    data, name = _read_grid(grid, path)
    if not hasattr(data, "GetPoints"):  # image data: as an unstructured grid of voxels, ids kept
        append = vtk.vtkAppendFilter()
        append.AddInputData(data)
        append.Update()
        data = append.GetOutput()
    attrs = data.GetPointData() if grid["location"] == "vertex" else data.GetCellData()
    array = attrs.GetArray(name)
    if array is None:
        have = [attrs.GetArrayName(k) for k in range(attrs.GetNumberOfArrays())]
        raise Refusal(path + "/field", "no %s field '%s' in %s (have: %s)"
                      % (grid["location"], name, grid["path"], ", ".join(have) or "none"))
    if array.GetNumberOfComponents() != 1:
        raise Refusal(path + "/field", "field '%s' has %d components; a scalar is needed"
                      % (name, array.GetNumberOfComponents()))
    values = numpy_support.vtk_to_numpy(array).astype(np.float64)
    bad = ~np.isfinite(values)
    if bad.any():
        if grid["nonfinite"] == "error":
            raise Refusal(path + "/nonfinite", "%d non-finite values in field '%s'" % (int(bad.sum()), name))
        values[bad] = 0.0
    points = numpy_support.vtk_to_numpy(data.GetPoints().GetData()).astype(np.float64)
    m = np.array(grid["transform"]).reshape(4, 4)  # world = M * grid, row-major
    points = points @ m[:3, :3].T + m[:3, 3]
    cells = _cells_by_type(data, path)
    pieces = [points]
    for mirror in grid.get("symmetry", []):
        axis = "xyz".index(mirror["mirror"])
        for p in list(pieces):
            q = p.copy()
            q[:, axis] = 2.0 * mirror["offset"] - q[:, axis]
            pieces.append(q)
    return [(p, cells, values) for p in pieces]


def load_mesh(spec):
    """(tetrahedral vtkUnstructuredGrid with the field as active scalars, location, degenerate tets dropped).

    Cells are split by vkvr's rule (tet_split.py), so VTK renders the tets vkvr renders.
    """
    locations = {g["location"] for g in spec["dataset"]["grids"]}
    if len(locations) > 1:
        raise Refusal("/dataset/grids", "grids mix vertex and cell data")
    location = locations.pop()
    all_points, all_tets, all_values, dropped, base = [], [], [], 0, 0
    for i, grid in enumerate(spec["dataset"]["grids"]):
        for points, cells, values in _grid_pieces(grid, "/dataset/grids/%d" % i):
            for cell_type, (ids, rows) in cells.items():
                tets, source, lost = tet_split.split_cells(points, cell_type, ids)
                all_tets.append(tets + base)
                dropped += lost
                if location == "cell":
                    all_values.append(values[rows[source]])
            if location == "vertex":
                all_values.append(values)
            all_points.append(points)
            base += len(points)
    tets = np.concatenate(all_tets) if all_tets else np.zeros((0, 4), np.int64)
    if len(tets) == 0:
        raise Refusal("/dataset/grids", "no tetrahedra left after splitting and dropping degenerate cells")
    if len(tets) > spec["limits"]["max_cells"]:
        raise Refusal("/limits/max_cells", "%d tets exceed the limit" % len(tets))

    return tet_grid(np.concatenate(all_points), tets, np.concatenate(all_values), location), location, dropped


def tet_grid(points, tets, values, location="vertex"):
    """A vtkUnstructuredGrid of tets (m x 4 point ids) with values as its active point or cell scalars."""
    mesh = vtk.vtkUnstructuredGrid()
    vtk_points = vtk.vtkPoints()
    vtk_points.SetData(numpy_support.numpy_to_vtk(points, deep=True))
    mesh.SetPoints(vtk_points)
    cells = vtk.vtkCellArray()
    cells.SetData(numpy_support.numpy_to_vtkIdTypeArray(np.arange(0, 4 * len(tets) + 1, 4, dtype=np.int64), deep=True),
                  numpy_support.numpy_to_vtkIdTypeArray(tets.ravel().astype(np.int64), deep=True))
    mesh.SetCells(vtk.VTK_TETRA, cells)
    scalars = numpy_support.numpy_to_vtk(values, deep=True)
    scalars.SetName("vkvr_scalar")
    (mesh.GetPointData() if location == "vertex" else mesh.GetCellData()).SetScalars(scalars)
    return mesh


def load_image(spec):
    """(vtkImageData with the field as its only, active point scalars; vtkMatrix4x4 placing it in world space).

    For the image-data mappers: one grid, a legacy STRUCTURED_POINTS file,
    vertex data, interpolation "trilinear" (what these mappers do), no
    mirror copies; the spec's transform becomes the volume's user matrix.
    """
    grids = spec["dataset"]["grids"]
    if len(grids) != 1:
        raise Refusal("/dataset/grids", "VTK's image-data mappers render one grid; the spec has %d" % len(grids))
    grid, path = grids[0], "/dataset/grids/0"
    if grid["interpolation"] != "trilinear":
        raise Refusal(path + "/interpolation", "VTK's image-data mappers interpolate trilinearly, the spec asks for "
                      "\"%s\" (its tet split: use --mapper projected, raycast or zsweep)" % grid["interpolation"])
    if grid["format"] != "vtk":
        raise Refusal(path + "/format", "only legacy VTK STRUCTURED_POINTS files are mapped for image data")
    if grid["location"] != "vertex":
        raise Refusal(path + "/location", "cell data are not mapped for VTK's image-data mappers")
    if grid["symmetry"]:
        raise Refusal(path + "/symmetry", "mirror copies are not mapped for VTK's image-data mappers (one volume)")
    reader = vtk.vtkStructuredPointsReader()
    reader.SetFileName(grid["path"])
    if not reader.IsFileStructuredPoints():
        raise Refusal(path + "/path", "%s is not STRUCTURED_POINTS: VTK's image-data mappers need equally "
                      "spaced samples" % grid["path"])
    reader.ReadAllScalarsOn()
    reader.Update()
    data = reader.GetOutput()
    spacing = data.GetSpacing()
    if min(spacing) <= 0:
        raise Refusal(path + "/path", "spacing %s: VTK's image-data mappers need positive spacing" % (spacing,))
    array = data.GetPointData().GetArray(grid["field"])
    if array is None:
        raise Refusal(path + "/field", "no point field '%s' in %s" % (grid["field"], grid["path"]))
    if array.GetNumberOfComponents() != 1:
        raise Refusal(path + "/field", "field '%s' has %d components; a scalar is needed"
                      % (grid["field"], array.GetNumberOfComponents()))
    values = numpy_support.vtk_to_numpy(array)
    if values.dtype.kind == "f" and not np.isfinite(values).all():
        if grid["nonfinite"] == "error":
            raise Refusal(path + "/nonfinite", "%d non-finite values in field '%s'"
                          % (int((~np.isfinite(values)).sum()), grid["field"]))
        values = np.where(np.isfinite(values), values, 0.0)
    image = vtk.vtkImageData()
    image.SetDimensions(data.GetDimensions())
    image.SetSpacing(spacing)
    image.SetOrigin(data.GetOrigin())
    scalars = numpy_support.numpy_to_vtk(np.ascontiguousarray(values), deep=True)
    scalars.SetName("vkvr_scalar")
    image.GetPointData().SetScalars(scalars)
    matrix = vtk.vtkMatrix4x4()
    m = grid["transform"]  # row-major, world = M * grid
    for r in range(4):
        for c in range(4):
            matrix.SetElement(r, c, m[4 * r + c])
    return image, matrix


def image_corners(image, matrix):
    """The 8 corners of the image's box in world space (N x 3)."""
    b = image.GetBounds()
    out = []
    for x in b[0:2]:
        for y in b[2:4]:
            for z in b[4:6]:
                out.append(matrix.MultiplyPoint((x, y, z, 1.0))[:3])
    return np.array(out)


# ----------------------------------------------------- transfer function

def opacity_unit_distance(spec):
    """U = 1 / max tau: the largest extinction becomes VTK opacity 1."""
    tau_max = max(p["extinction"] for p in spec["transfer_function"]["points"])
    return 1.0 / tau_max if tau_max > 0 else 1.0


# Points per table segment for the image mappers' opacity, 1 - e^{-tau U}, which
# is not linear in s where tau is: VTK interpolates its points linearly.
IMAGE_OPACITY_POINTS = 64


def volume_property(spec, image_mapper=False):
    """The table as VTK's colour and opacity functions.

    Unstructured-grid mappers attenuate by opacity / U per unit length, so
    opacity tau U. The image-data mappers take opacity a as that of a slab of
    thickness U and correct it to their sample length d as 1 - (1 - a)^(d/U)
    (vtkVolumeProperty, ScalarOpacityUnitDistance), so a = 1 - e^{-tau U}
    gives every sample 1 - e^{-tau d}: the exact attenuation of a
    homogeneous sample. That a is not linear in s, so between entries it is
    written at IMAGE_OPACITY_POINTS points per segment.
    """
    unit = opacity_unit_distance(spec)
    black = spec["optical_model"]["model"] == "absorption_only"  # g = 0: emit nothing
    color = vtk.vtkColorTransferFunction()
    color.SetColorSpaceToRGB()
    color.ClampingOn()
    opacity = vtk.vtkPiecewiseFunction()
    opacity.ClampingOn()
    points = spec["transfer_function"]["points"]
    for i, p in enumerate(points):
        c = [0.0, 0.0, 0.0] if black else p["color"]
        color.AddRGBPoint(p["s"], c[0], c[1], c[2])
        if not image_mapper:
            opacity.AddPoint(p["s"], p["extinction"] * unit)
            continue
        opacity.AddPoint(p["s"], -math.expm1(-p["extinction"] * unit))
        if i + 1 < len(points):
            q = points[i + 1]
            for k in range(1, IMAGE_OPACITY_POINTS):
                f = k / IMAGE_OPACITY_POINTS
                tau = p["extinction"] + f * (q["extinction"] - p["extinction"])
                opacity.AddPoint(p["s"] + f * (q["s"] - p["s"]), -math.expm1(-tau * unit))
    prop = vtk.vtkVolumeProperty()
    prop.SetColor(color)
    prop.SetScalarOpacity(opacity)
    prop.SetScalarOpacityUnitDistance(unit)
    prop.ShadeOff()
    prop.SetInterpolationTypeToLinear()
    prop.IndependentComponentsOn()
    return prop


# ---------------------------------------------------------------- mappers

def default_integrator(location):
    """What VTK's ray-cast mappers pick by themselves (vtkUnstructuredGridVolumeRayCastMapper.cxx)."""
    return "homogeneous" if location == "cell" else "preintegration"


def sample_distance(image, matrix):
    """Half the smallest spacing, in world units (the spacing scaled by the transform's columns)."""
    scale = [math.sqrt(sum(matrix.GetElement(r, c) ** 2 for r in range(3))) for c in range(3)]
    return 0.5 * min(h * k for h, k in zip(image.GetSpacing(), scale))


def make_image_mapper(name, image, matrix):
    """VTK's image-data mappers, every adaptive setting off: full-resolution rays, a fixed sample distance."""
    mapper = vtk.vtkGPUVolumeRayCastMapper() if name == "gpu" else vtk.vtkFixedPointVolumeRayCastMapper()
    mapper.SetAutoAdjustSampleDistances(0)
    mapper.SetLockSampleDistanceToInputSpacing(0)
    mapper.SetSampleDistance(sample_distance(image, matrix))
    mapper.SetImageSampleDistance(1.0)
    if name == "fixed":
        mapper.SetInteractiveSampleDistance(sample_distance(image, matrix))
    mapper.SetBlendModeToComposite()
    mapper.SetInputData(image)
    return mapper


def make_mapper(name, integrator, mesh):
    if name == "projected":
        mapper = vtk.vtkProjectedTetrahedraMapper()
    elif name == "raycast":
        mapper = vtk.vtkUnstructuredGridVolumeRayCastMapper()
    else:
        mapper = vtk.vtkUnstructuredGridVolumeZSweepMapper()
    if name != "projected":
        mapper.SetImageSampleDistance(1.0)  # one ray per pixel, no adaptive coarsening
        mapper.SetAutoAdjustSampleDistances(0)
        mapper.SetRayIntegrator({
            "linear": vtk.vtkUnstructuredGridLinearRayIntegrator,
            "partial": vtk.vtkUnstructuredGridPartialPreIntegration,
            "preintegration": vtk.vtkUnstructuredGridPreIntegration,
            "homogeneous": vtk.vtkUnstructuredGridHomogeneousRayIntegrator,
        }[integrator]())
    mapper.SetInputData(mesh)
    return mapper


# ----------------------------------------------------------------- camera

def check_depth_range(spec, points):
    """Refuses near/far planes that cut the data.

    VTK's clipping range cannot stand for them: its ray casters ignore it,
    its projected-tetrahedra mapper drops every cell with a vertex in front
    of the near plane (per its source), and mapper clipping planes (tried)
    blank the image.
    The depth dot(p - eye, -w) of the mesh points (N x 3: a mesh's points,
    an image's box corners) bounds every cell's.
    """
    view = spec["view"]
    eye, look = np.array(view["eye"]), np.array(view["look_at"])
    forward = (look - eye) / np.linalg.norm(look - eye)
    depth = (points - eye) @ forward
    if depth.min() < view["near"]:
        raise Refusal("/view/near", "%g cuts the data (depths %g to %g): VTK's mappers do not clip "
                      "at the near plane" % (view["near"], depth.min(), depth.max()))
    if depth.max() > view["far"]:
        raise Refusal("/view/far", "%g cuts the data (depths %g to %g): VTK's mappers do not clip "
                      "at the far plane" % (view["far"], depth.min(), depth.max()))


# Where each mapper samples a pixel of the window it is given, in pixels from
# the pixel's centre (x right, y up). OpenGL rasterisation (projected
# tetrahedra) and ZSweep sample the centre; VTK 9.1's ray caster samples the
# lower-left corner (tests/tools: CameraMappingTest measures the centroid of
# a box's coverage; its silhouettes are also blurred over about a pixel,
# which is VTK's and is not corrected).
SAMPLE_OFFSET = {"projected": (0.0, 0.0), "zsweep": (0.0, 0.0), "raycast": (-0.5, -0.5), "gpu": (0.0, 0.0),
                 "fixed": (0.0, 0.0)}


def camera_window(spec, mapper):
    """(left, right, bottom, top, mirror_x): the window to give VTK's camera.

    The window is shifted so that the mapper's sample points land on the
    spec's: its pixel centres ('center') or grid corners ('corner', half a
    pixel left of and above the centres). A left-handed view (u mirrored) is
    the right-handed image of the window (-right, -left), mirrored left to
    right afterwards, so its horizontal shifts change sign.
    """
    win, image = spec["view"]["window"], spec["image"]
    left, right, bottom, top = win["left"], win["right"], win["bottom"], win["top"]
    mirror = spec["view"]["handedness"] == "left"
    if mirror:
        left, right = -right, -left
    n = image["samples_per_pixel"]
    dx, dy = (right - left) / (image["width"] * n), (top - bottom) / (image["height"] * n)
    want_x, want_y = (-0.5, 0.5) if image["sample"] == "corner" else (0.0, 0.0)
    if mirror:
        want_x = -want_x
    have_x, have_y = SAMPLE_OFFSET[mapper]
    left, right = left + (want_x - have_x) * dx, right + (want_x - have_x) * dx
    bottom, top = bottom + (want_y - have_y) * dy, top + (want_y - have_y) * dy
    return left, right, bottom, top, mirror


def make_camera(spec, mapper):
    view = spec["view"]
    left, right, bottom, top, _ = camera_window(spec, mapper)
    half_w, half_h = 0.5 * (right - left), 0.5 * (top - bottom)
    cam = vtk.vtkCamera()
    cam.SetPosition(*view["eye"])
    cam.SetFocalPoint(*view["look_at"])
    cam.SetViewUp(*view["up"])
    cam.OrthogonalizeViewUp()
    # vtkCamera: x range (WindowCenter.x -/+ 1) * half width, likewise y.
    cam.SetWindowCenter(0.5 * (left + right) / half_w, 0.5 * (bottom + top) / half_h)
    if view["projection"] == "orthographic":
        cam.ParallelProjectionOn()
        cam.SetParallelScale(half_h)
    else:
        cam.ParallelProjectionOff()
        cam.UseHorizontalViewAngleOff()
        cam.SetViewAngle(math.degrees(2.0 * math.atan(half_h / view["view_plane_distance"])))
    cam.SetClippingRange(max(view["near"], 1e-6 * view["far"]), view["far"])
    return cam


# ------------------------------------------------------ lighting and objects

def make_lights(spec):
    """The spec's lights as vtkLights: headlight, directional (scene light at infinity), point."""
    lights = []
    for l in spec["lighting"]["lights"] if spec["lighting"]["model"] != "none" else []:
        light = vtk.vtkLight()
        light.SetColor(*l["color"])
        light.SetIntensity(1.0)
        if l["type"] == "headlight":
            light.SetLightTypeToHeadlight()
        else:
            light.SetLightTypeToSceneLight()
            if l["type"] == "directional":  # travels along direction: from -direction towards the origin
                light.SetPositional(False)
                light.SetPosition(*[-d for d in l["direction"]])
                light.SetFocalPoint(0.0, 0.0, 0.0)
            else:
                light.SetPositional(True)
                light.SetPosition(*l["position"])
                light.SetConeAngle(180.0)  # no spot cone: a point light
                light.SetAttenuationValues(1.0, 0.0, 0.0)
        lights.append(light)
    return lights


def _user_matrix(row_major):
    m = vtk.vtkMatrix4x4()
    for k, v in enumerate(row_major):
        m.SetElement(k // 4, k % 4, v)
    return m


def _read_surface_off(file, path):
    """Geomview OFF / NOFF: counts, vertices (with normals for NOFF), polygons fanned from their first corner."""
    try:
        with open(file, encoding="ascii") as f:
            words = [w for line in f for w in line.split("#", 1)[0].split()]
        header, words = words[0], words[1:]
        if header not in ("OFF", "NOFF"):
            raise ValueError("header %r, expected OFF or NOFF" % header)
        nv, nf = int(words[0]), int(words[1])
        per = 6 if header == "NOFF" else 3
        verts = np.array(words[3:3 + per * nv], dtype=float).reshape(nv, per)
        rest, tris = words[3 + per * nv:], []
        for _ in range(nf):
            n = int(rest[0])
            ids = [int(w) for w in rest[1:1 + n]]
            rest = rest[1 + n:]
            tris += [(ids[0], ids[k], ids[k + 1]) for k in range(1, n - 1)]
    except (ValueError, IndexError, UnicodeDecodeError) as e:
        raise Refusal(path + "/path", "malformed OFF file %s: %s" % (file, e))
    poly = vtk.vtkPolyData()
    points = vtk.vtkPoints()
    points.SetData(numpy_support.numpy_to_vtk(verts[:, :3].copy(), deep=True))
    poly.SetPoints(points)
    cells = vtk.vtkCellArray()
    for t in tris:
        cells.InsertNextCell(3, t)
    poly.SetPolys(cells)
    if header == "NOFF":
        normals = numpy_support.numpy_to_vtk(verts[:, 3:].copy(), deep=True)
        normals.SetName("Normals")
        poly.GetPointData().SetNormals(normals)
    return poly


def _mesh_polydata(obj, path):
    fmt = obj["format"]
    if fmt == "off":
        return _read_surface_off(obj["path"], path)
    reader = {"ply": vtk.vtkPLYReader, "obj": vtk.vtkOBJReader, "stl": vtk.vtkSTLReader}[fmt]()
    reader.SetFileName(obj["path"])
    reader.Update()
    poly = reader.GetOutput()
    if poly is None or poly.GetNumberOfPolys() == 0:
        raise Refusal(path + "/path", "VTK read no triangles from %s" % obj["path"])
    return poly


def _isosurface_polydata(spec, obj, path):
    """VTK's contour of the isosurface's grid: on the tet split (linear; planar in each tet, as vkvr's) or,
    for a trilinear lattice, on the image data itself (VTK's marching cubes, which approximates the
    trilinear interpolant's surface); placed by the grid's transform."""
    grid = obj["grid"] if isinstance(obj["grid"], dict) else dict(spec["dataset"]["grids"][obj["grid"]])
    gpath = path + "/grid" if isinstance(obj["grid"], dict) else "/dataset/grids/%d" % obj["grid"]
    if obj["field"]:
        grid["field"] = obj["field"]
    data, name = _read_grid(grid, gpath)
    if grid["interpolation"] == "trilinear":
        if not data.IsA("vtkImageData"):
            raise Refusal(gpath + "/interpolation", "trilinear isosurfaces are mapped for image data only")
        data.GetPointData().SetActiveScalars(name)
        source = data
    else:
        points, cells, values = _grid_pieces(grid, gpath)[0]
        tets = np.concatenate([tet_split.split_cells(points, t, ids)[0] for t, (ids, _) in cells.items()])
        source = tet_grid(points, tets, values)
    contour = vtk.vtkContourFilter()
    contour.SetInputData(source)
    contour.SetValue(0, obj["value"])
    contour.Update()
    poly = contour.GetOutput()
    if grid["interpolation"] == "trilinear":  # the image's points are in grid coordinates
        transform = vtk.vtkTransform()
        transform.SetMatrix(_user_matrix(grid["transform"]))
        moved = vtk.vtkTransformPolyDataFilter()
        moved.SetInputData(poly)
        moved.SetTransform(transform)
        moved.Update()
        poly = moved.GetOutput()
    return poly


def make_object_actors(spec):
    """One vtkActor per object: VTK's polydata mapper, the spec's material and colour."""
    light, actors = spec["lighting"], []
    for i, obj in enumerate(spec["objects"]):
        path = "/objects/%d" % i
        poly = _mesh_polydata(obj, path) if obj["type"] == "opaque_mesh" else _isosurface_polydata(spec, obj, path)
        mapper = vtk.vtkPolyDataMapper()
        mapper.SetInputData(poly)
        mapper.ScalarVisibilityOff()
        actor = vtk.vtkActor()
        actor.SetMapper(mapper)
        prop = actor.GetProperty()
        prop.SetColor(*obj["color"])
        if obj["type"] == "opaque_mesh":
            actor.SetUserMatrix(_user_matrix(obj["transform"]))
            if obj["normals"] == "face":  # VTK then takes each triangle's own normal
                poly.GetPointData().SetNormals(None)
                prop.SetInterpolationToFlat()
        if light["model"] == "none" or not obj["shaded"]:
            prop.LightingOff()  # VTK draws ambient + diffuse colour: c
            prop.SetAmbient(0.0)
            prop.SetDiffuse(1.0)
        else:
            m = light["material"]
            prop.LightingOn()
            prop.SetAmbient(m["ambient"] * light["ambient"][0])
            prop.SetDiffuse(m["diffuse"])
            specular = light["model"] != "lambert"
            prop.SetSpecular(m["specular"] if specular else 0.0)
            prop.SetSpecularPower(m["specular_power"] if specular else 1.0)
            prop.SetSpecularColor(1.0, 1.0, 1.0)
        actors.append(actor)
    return actors


# ----------------------------------------------------------------- scene

class Scene:
    """Everything built once; render() draws one frame, pixels() reads it back."""

    def __init__(self, spec, mapper_name, integrator):
        self.spec = spec
        self.image_data = mapper_name in IMAGE_MAPPERS
        if self.image_data:
            self.image, self.matrix = load_image(spec)
            self.mesh, self.location, self.degenerate_dropped = None, "vertex", 0
            check_depth_range(spec, image_corners(self.image, self.matrix))
        else:
            for i, grid in enumerate(spec["dataset"]["grids"]):
                if grid["interpolation"] != "linear":
                    raise Refusal("/dataset/grids/%d/interpolation" % i, "VTK's unstructured-grid mappers render "
                                  "the tet split (\"linear\"); for \"%s\" use --mapper gpu or fixed"
                                  % grid["interpolation"])
            self.mesh, self.location, self.degenerate_dropped = load_mesh(spec)
            check_depth_range(spec, numpy_support.vtk_to_numpy(self.mesh.GetPoints().GetData()).astype(np.float64))
        if mapper_name not in ("projected",) + IMAGE_MAPPERS and integrator is None:
            integrator = default_integrator(self.location)
        self.mapper_name, self.integrator = mapper_name, integrator
        self.samples = spec["image"]["samples_per_pixel"]
        self.width = spec["image"]["width"] * self.samples
        self.height = spec["image"]["height"] * self.samples

        self.volume = vtk.vtkVolume()
        if self.image_data:
            self.volume.SetMapper(make_image_mapper(mapper_name, self.image, self.matrix))
            self.volume.SetUserMatrix(self.matrix)
        else:
            self.volume.SetMapper(make_mapper(mapper_name, integrator, self.mesh))
        self.volume.SetProperty(volume_property(spec, self.image_data))
        self.renderer = vtk.vtkRenderer()
        self.renderer.SetBackground(*spec["background"]["color"])
        self.renderer.SetBackgroundAlpha(0.0)
        self.renderer.AddVolume(self.volume)
        self.actors = make_object_actors(spec)
        for actor in self.actors:
            self.renderer.AddActor(actor)
        self.renderer.SetActiveCamera(make_camera(spec, mapper_name))
        self.renderer.AutomaticLightCreationOff()
        for light in make_lights(spec):
            self.renderer.AddLight(light)
        self.renderer.SetTwoSidedLighting(spec["lighting"]["two_sided"])
        self.renderer.SetUseFXAA(False)
        if not xvfb.start():  # after loading, so a refused spec leaves no server behind
            raise RuntimeError("no X display and no Xvfb (install xvfb: scripts/setup.sh)")
        self.window = vtk.vtkRenderWindow()
        self.window.SetOffScreenRendering(1)
        self.window.SetMultiSamples(0)  # no MSAA: one sample at each pixel centre
        self.window.SetAlphaBitPlanes(1)
        self.window.AddRenderer(self.renderer)
        self.window.SetSize(self.width, self.height)
        # VTK 9.1's projected-tetrahedra mapper draws nothing in the first
        # frame of a new window (seen under Mesa llvmpipe); one warm-up frame.
        self.render()

    def render(self):
        self.window.Render()
        self.window.WaitForCompletion()

    def pixels(self):
        """H x W x 4 float32, row 0 at the top (after spec origin, mirror and supersampling)."""
        array = vtk.vtkFloatArray()
        self.window.GetRGBAPixelData(0, 0, self.width - 1, self.height - 1, 0, array)
        rgba = numpy_support.vtk_to_numpy(array).reshape(self.height, self.width, 4)[::-1]
        n = self.samples
        if n > 1:  # the N x N sub-pixel centres of each pixel, box-filtered
            rgba = rgba.reshape(self.height // n, n, self.width // n, n, 4).mean(axis=(1, 3))
        if camera_window(self.spec, self.mapper_name)[4]:
            rgba = rgba[:, ::-1]
        if self.spec["image"]["origin"] == "bottom_left":
            rgba = rgba[::-1]
        return np.ascontiguousarray(rgba, dtype=np.float32)

    def cells(self):
        """Tets drawn, or the image's cells."""
        if self.image_data:
            d = self.image.GetDimensions()
            return (d[0] - 1) * (d[1] - 1) * (d[2] - 1)
        return self.mesh.GetNumberOfCells()

    def settings(self):
        """What vkvr.renderer records: enough to rerun and to know what VTK did."""
        cam = self.renderer.GetActiveCamera()
        caps = self.window.ReportCapabilities().splitlines()
        gl = [line.split(":", 1)[1].strip() for line in caps if line.startswith("OpenGL renderer string")]
        s = {
            "method": "vtk",
            "vtk_version": vtk.vtkVersion.GetVTKVersion(),
            "mapper": self.mapper_name,
            "vtk_mapper_class": self.volume.GetMapper().GetClassName(),
            "integrator": self.integrator,
            "scalar_opacity_unit_distance": self.volume.GetProperty().GetScalarOpacityUnitDistance(),
            "field_location": self.location,
            "framebuffer": "8-bit RGBA window (read back as float)",
            "window_size": [self.width, self.height],
            "samples_per_pixel": self.samples,
            "clipping_range": list(cam.GetClippingRange()),
            "parallel_projection": bool(cam.GetParallelProjection()),
            "parallel_scale": cam.GetParallelScale(),
            "view_angle": cam.GetViewAngle(),
            "window_center": list(cam.GetWindowCenter()),
            "sample_offset_corrected_px": list(SAMPLE_OFFSET[self.mapper_name]),
            "opengl_renderer": gl[0] if gl else "unknown",
        }
        if self.actors:
            s["objects"] = ["%s: vtkPolyDataMapper, %d triangles, %s" % (
                o["type"], a.GetMapper().GetInput().GetNumberOfPolys(),
                "VTK's contour filter" if o["type"] == "isosurface" else "read by VTK")
                for o, a in zip(self.spec["objects"], self.actors)]
            s["lights"] = [l["type"] for l in self.spec["lighting"]["lights"]]
            s["two_sided_lighting"] = bool(self.renderer.GetTwoSidedLighting())
        mapper = self.volume.GetMapper()
        if self.image_data:
            s.update({"interpolation": "trilinear (vtkVolumeProperty linear)",
                      "dimensions": list(self.image.GetDimensions()), "spacing": list(self.image.GetSpacing()),
                      "sample_distance": mapper.GetSampleDistance(),
                      "auto_adjust_sample_distances": bool(mapper.GetAutoAdjustSampleDistances()),
                      "image_sample_distance": mapper.GetImageSampleDistance(),
                      "opacity": "1 - exp(-tau U), %d points per table segment" % IMAGE_OPACITY_POINTS})
        else:
            s.update({"tetrahedralization": "vkvr's rule (tools/tet_split.py)", "tets": self.mesh.GetNumberOfCells(),
                      "degenerate_tets_dropped": self.degenerate_dropped})
        if self.mapper_name == "projected":
            if hasattr(mapper, "GetUseFloatingPointFrameBuffer"):
                s["use_floating_point_frame_buffer"] = bool(mapper.GetUseFloatingPointFrameBuffer())
        return s
