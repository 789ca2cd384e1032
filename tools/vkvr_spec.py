"""The vkvr generation specification as the VTK tools read it.

The C++ parser (renderer/spec/) is the authority on the format; this module
reads the same JSON with Python's json module, fills in the documented
defaults (renderer/spec/spec.h, specs/README.md) and then decides whether VTK
can represent the image the spec defines. Anything VTK cannot draw exactly
as specified is refused with a Refusal naming the JSON path of the
parameter; the tools turn that into exit status 2. Unknown keys are refused
too: a key this module does not map is a parameter VTK would silently ignore.
"""

import copy
import json
import math
import os


class Refusal(Exception):
    """The spec asks for something VTK cannot represent (or is malformed)."""

    def __init__(self, path, message):
        super().__init__("%s: %s" % (path, message))
        self.path = path


IDENTITY = [1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0]

REQUIRED = object()  # marks keys without a default

# Every key the format defines, with its default.
DEFAULTS = {
    "spec_version": 1,
    "description": "",
    "dataset": {"grids": REQUIRED, "coordinate_system": "cartesian", "handedness": "right",
                "precision": "float64"},
    "transfer_function": {"color_model": "rgb", "points": REQUIRED},
    "background": {"type": "solid", "color": [0.0, 0.0, 0.0], "color2": [1.0, 1.0, 1.0],
                   "square_size": 16},
    "lighting": {"model": "none", "ambient": [0.0, 0.0, 0.0], "lights": [],
                 "material": {"ambient": 1.0, "diffuse": 1.0, "specular": 1.0, "specular_power": 32.0},
                 "two_sided": True, "normal": "gradient", "gradient_floor": 0.0},
    "objects": [],
    "view": {"projection": "orthographic", "eye": [0.0, 0.0, 5.0], "look_at": [0.0, 0.0, 0.0],
             "up": [0.0, 1.0, 0.0],
             "window": {"left": -1.0, "right": 1.0, "bottom": -1.0, "top": 1.0},
             "view_plane_distance": 1.0, "near": 0.01, "far": 100.0, "handedness": "right"},
    "optical_model": {"model": "absorption_emission", "glow": "williams_max"},
    "image": {"width": 512, "height": 512, "sample": "center", "origin": "top_left",
              "samples_per_pixel": 1, "format": "exr", "pixel_type": "float32"},
    "renderer": {"method": "exact", "approximations": {}},
    "limits": {"max_pixels": 1 << 26, "max_cells": 50000000},
}
GRID_DEFAULTS = {"path": REQUIRED, "solution": None, "format": None, "field": None, "location": "vertex",
                 "time_step": 0, "transform": IDENTITY, "symmetry": [], "derived": None,
                 "interpolation": "linear", "reader_options": {}, "nonfinite": "error", "shaded": True}
# An isosurface's grid of its own: a grid without symmetry or shaded.
OBJECT_GRID_DEFAULTS = {k: v for k, v in GRID_DEFAULTS.items() if k not in ("symmetry", "shaded")}
OBJECT_DEFAULTS = {
    "opaque_mesh": {"type": REQUIRED, "color": [1.0, 1.0, 1.0], "shaded": True, "path": REQUIRED,
                    "format": REQUIRED, "transform": IDENTITY, "normals": "face"},
    "isosurface": {"type": REQUIRED, "color": [1.0, 1.0, 1.0], "shaded": True, "grid": REQUIRED, "field": None,
                   "value": REQUIRED, "opacity": 1.0},
}
LIGHT_DEFAULTS = {
    "directional": {"type": REQUIRED, "direction": REQUIRED, "color": [1.0, 1.0, 1.0]},
    "point": {"type": REQUIRED, "position": REQUIRED, "color": [1.0, 1.0, 1.0]},
    "headlight": {"type": REQUIRED, "color": [1.0, 1.0, 1.0]},
}
POINT_KEYS = {"s", "color", "extinction"}
FORMAT_BY_EXTENSION = {".vtk": "vtk", ".vtu": "vtu", ".off": "off", ".inp": "ucd", ".x": "plot3d",
                       ".xyz": "plot3d", ".bin": "plot3d", ".slc": "slc"}


def _merge(doc, defaults, path):
    """doc with defaults filled in; unknown keys and missing required keys are refused."""
    if not isinstance(doc, dict):
        raise Refusal(path or "/", "expected a JSON object")
    for key in doc:
        if key not in defaults:
            raise Refusal("%s/%s" % (path, key), "unknown key")
    out = {}
    for key, default in defaults.items():
        here = "%s/%s" % (path, key)
        if key not in doc:
            if default is REQUIRED:
                raise Refusal(here, "required key missing")
            out[key] = copy.deepcopy(default)
        elif isinstance(default, dict) and default and key not in ("approximations", "reader_options"):
            out[key] = _merge(doc[key], default, here)
        else:
            out[key] = doc[key]
    return out


def _number(value, path, positive=False, nonnegative=False):
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise Refusal(path, "expected a finite number, got %s" % json.dumps(value))
    if positive and value <= 0:
        raise Refusal(path, "expected a number > 0, got %s" % value)
    if nonnegative and value < 0:
        raise Refusal(path, "expected a number >= 0, got %s" % value)
    return float(value)


def _vec3(value, path):
    if not isinstance(value, list) or len(value) != 3:
        raise Refusal(path, "expected an array of 3 numbers")
    return [_number(v, "%s/%d" % (path, i)) for i, v in enumerate(value)]


def _choice(value, path, allowed):
    if value not in allowed:
        raise Refusal(path, "expected one of %s, got %s" % (", ".join(allowed), json.dumps(value)))
    return value


def load(spec_file):
    """The resolved spec (every default explicit, paths absolute), or Refusal."""
    try:
        with open(spec_file, encoding="utf-8") as f:
            doc = json.load(f)
    except OSError as e:
        raise Refusal("/", "cannot read spec file: %s" % e.strerror)
    except json.JSONDecodeError as e:
        raise Refusal("/", "malformed JSON at line %d column %d: %s" % (e.lineno, e.colno, e.msg))
    spec = _merge(doc, DEFAULTS, "")
    if spec["spec_version"] != 1:
        raise Refusal("/spec_version", "expected 1, got %s" % json.dumps(spec["spec_version"]))
    base = os.path.dirname(os.path.abspath(spec_file))
    _resolve_dataset(spec, base)
    _resolve_lighting(spec)
    _resolve_objects(spec, base)
    _resolve_transfer_function(spec)
    _resolve_view_and_image(spec)
    return spec


def _resolve_dataset(spec, base):
    grids = spec["dataset"]["grids"]
    if not isinstance(grids, list) or not grids:
        raise Refusal("/dataset/grids", "expected a non-empty array of grids")
    for i, grid in enumerate(grids):
        grids[i] = _resolve_grid(grid, GRID_DEFAULTS, "/dataset/grids/%d" % i, base)


def _resolve_grid(grid, defaults, path, base):
    grid = _merge(grid, defaults, path)
    for key in ("path", "solution"):
        if grid[key] is not None:
            if not isinstance(grid[key], str) or not grid[key]:
                raise Refusal("%s/%s" % (path, key), "expected a file path")
            grid[key] = os.path.normpath(os.path.join(base, grid[key]))
            if not os.path.isfile(grid[key]):
                raise Refusal("%s/%s" % (path, key), "file not found: %s" % grid[key])
    if grid["format"] is None:
        ext = os.path.splitext(grid["path"])[1].lower()
        if ext not in FORMAT_BY_EXTENSION:
            raise Refusal(path + "/format", "missing, and the extension '%s' does not imply one" % ext)
        grid["format"] = FORMAT_BY_EXTENSION[ext]
    _choice(grid["format"], path + "/format", ["vtk", "vtu", "off", "ucd", "plot3d", "slc"])
    _choice(grid["location"], path + "/location", ["vertex", "cell"])
    _choice(grid["nonfinite"], path + "/nonfinite", ["error", "zero"])
    _choice(grid["interpolation"], path + "/interpolation", ["linear", "trilinear"])
    grid["transform"] = _matrix(grid["transform"], path + "/transform")
    if not isinstance(grid.get("symmetry", []), list):
        raise Refusal(path + "/symmetry", "expected an array")
    for k, m in enumerate(grid.get("symmetry", [])):
        mp = "%s/symmetry/%d" % (path, k)
        m = _merge(m, {"mirror": REQUIRED, "offset": 0.0}, mp)
        _choice(m["mirror"], mp + "/mirror", ["x", "y", "z"])
        m["offset"] = _number(m["offset"], mp + "/offset")
        grid["symmetry"][k] = m
    if grid["field"] is None and grid["derived"] is None:
        raise Refusal(path + "/field", "required key missing")
    return grid


def _matrix(value, path):
    if not isinstance(value, list) or len(value) != 16:
        raise Refusal(path, "expected 16 numbers (row-major 4x4)")
    return [_number(v, "%s/%d" % (path, k)) for k, v in enumerate(value)]


def _resolve_lighting(spec):
    light = spec["lighting"]
    _choice(light["model"], "/lighting/model", ["none", "lambert", "phong", "blinn_phong"])
    light["ambient"] = _vec3(light["ambient"], "/lighting/ambient")
    if not isinstance(light["lights"], list):
        raise Refusal("/lighting/lights", "expected an array")
    for i, l in enumerate(light["lights"]):
        path = "/lighting/lights/%d" % i
        if not isinstance(l, dict) or l.get("type") not in LIGHT_DEFAULTS:
            raise Refusal(path + "/type", "expected one of %s" % ", ".join(LIGHT_DEFAULTS))
        l = _merge(l, LIGHT_DEFAULTS[l["type"]], path)
        for key in ("direction", "position", "color"):
            if key in l:
                l[key] = _vec3(l[key], "%s/%s" % (path, key))
        light["lights"][i] = l
    for key, value in light["material"].items():
        light["material"][key] = _number(value, "/lighting/material/" + key, nonnegative=True)
    light["gradient_floor"] = _number(light["gradient_floor"], "/lighting/gradient_floor", nonnegative=True)


def _resolve_objects(spec, base):
    objects = spec["objects"]
    if not isinstance(objects, list):
        raise Refusal("/objects", "expected an array")
    for i, o in enumerate(objects):
        path = "/objects/%d" % i
        if not isinstance(o, dict) or o.get("type") not in OBJECT_DEFAULTS:
            raise Refusal(path + "/type", "expected one of %s" % ", ".join(OBJECT_DEFAULTS))
        o = _merge(o, OBJECT_DEFAULTS[o["type"]], path)
        o["color"] = _vec3(o["color"], path + "/color")
        if o["type"] == "opaque_mesh":
            o["path"] = os.path.normpath(os.path.join(base, o["path"]))
            if not os.path.isfile(o["path"]):
                raise Refusal(path + "/path", "file not found: %s" % o["path"])
            _choice(o["format"], path + "/format", ["off", "ply", "obj", "stl"])
            _choice(o["normals"], path + "/normals", ["face", "vertex"])
            o["transform"] = _matrix(o["transform"], path + "/transform")
        else:
            if isinstance(o["grid"], dict):
                o["grid"] = _resolve_grid(o["grid"], OBJECT_GRID_DEFAULTS, path + "/grid", base)
            elif isinstance(o["grid"], bool) or not isinstance(o["grid"], int) or \
                    not 0 <= o["grid"] < len(spec["dataset"]["grids"]):
                raise Refusal(path + "/grid", "expected a grid object or an index into /dataset/grids")
            o["value"] = _number(o["value"], path + "/value")
            o["opacity"] = _number(o["opacity"], path + "/opacity", positive=True)
        objects[i] = o


def _resolve_transfer_function(spec):
    tf = spec["transfer_function"]
    points = tf["points"]
    if not isinstance(points, list) or not points:
        raise Refusal("/transfer_function/points", "expected a non-empty array")
    for i, p in enumerate(points):
        path = "/transfer_function/points/%d" % i
        if not isinstance(p, dict):
            raise Refusal(path, "expected a JSON object")
        for key in p:
            if key not in POINT_KEYS:
                raise Refusal("%s/%s" % (path, key), "unknown key")
        for key in POINT_KEYS:
            if key not in p:
                raise Refusal("%s/%s" % (path, key), "required key missing")
        p["s"] = _number(p["s"], path + "/s")
        p["color"] = _vec3(p["color"], path + "/color")
        p["extinction"] = _number(p["extinction"], path + "/extinction", nonnegative=True)
        if i > 0 and p["s"] < points[i - 1]["s"]:
            raise Refusal(path + "/s", "table not sorted: %g after %g" % (p["s"], points[i - 1]["s"]))


def _resolve_view_and_image(spec):
    view = spec["view"]
    _choice(view["projection"], "/view/projection", ["orthographic", "perspective"])
    for key in ("eye", "look_at", "up"):
        view[key] = _vec3(view[key], "/view/" + key)
    for key in ("left", "right", "bottom", "top"):
        view["window"][key] = _number(view["window"][key], "/view/window/" + key)
    w = view["window"]
    if w["right"] <= w["left"] or w["top"] <= w["bottom"]:
        raise Refusal("/view/window", "empty window (need left < right and bottom < top)")
    view["view_plane_distance"] = _number(view["view_plane_distance"], "/view/view_plane_distance",
                                          positive=True)
    view["near"] = _number(view["near"], "/view/near", nonnegative=True)
    view["far"] = _number(view["far"], "/view/far")
    if view["far"] <= view["near"]:
        raise Refusal("/view/far", "expected far > near")
    _choice(view["handedness"], "/view/handedness", ["right", "left"])
    d = [a - b for a, b in zip(view["eye"], view["look_at"])]
    if math.sqrt(sum(x * x for x in d)) == 0:
        raise Refusal("/view/look_at", "equals the eye")
    up = view["up"]
    cross = [up[1] * d[2] - up[2] * d[1], up[2] * d[0] - up[0] * d[2], up[0] * d[1] - up[1] * d[0]]
    if math.sqrt(sum(x * x for x in cross)) <= 1e-12 * math.sqrt(sum(x * x for x in up) * sum(x * x for x in d)):
        raise Refusal("/view/up", "parallel to the view direction")

    image = spec["image"]
    for key in ("width", "height", "samples_per_pixel"):
        v = image[key]
        if isinstance(v, bool) or not isinstance(v, int) or v < 1:
            raise Refusal("/image/" + key, "expected an integer >= 1, got %s" % json.dumps(v))
    _choice(image["sample"], "/image/sample", ["center", "corner"])
    _choice(image["origin"], "/image/origin", ["top_left", "bottom_left"])
    if image["width"] * image["height"] > spec["limits"]["max_pixels"]:
        raise Refusal("/image", "%d x %d pixels exceed /limits/max_pixels" % (image["width"], image["height"]))


def check_vtk_representable(spec):
    """Refuses what VTK's unstructured-grid volume mappers cannot draw as specified."""
    om = spec["optical_model"]
    _choice(om["model"], "/optical_model/model", ["absorption_emission", "emission_only", "absorption_only"])
    _choice(om["glow"], "/optical_model/glow", ["williams_max", "wilhelms_van_gelder"])
    if om["model"] == "emission_only":
        raise Refusal("/optical_model/model", "emission_only is not representable in VTK: its mappers "
                      "always attenuate by the scalar opacity, and emission is colour x opacity")
    if om["model"] == "absorption_emission" and om["glow"] == "wilhelms_van_gelder":
        raise Refusal("/optical_model/glow", "wilhelms_van_gelder (g = c) is not representable in VTK: "
                      "VTK's emission is colour x extinction (the williams_max convention)")

    tf = spec["transfer_function"]
    if tf["color_model"] != "rgb":
        raise Refusal("/transfer_function/color_model",
                      "only rgb is mapped (VTK's HSV/Lab interpolation differs from vkvr's table)")
    points = tf["points"]
    for i in range(1, len(points)):
        if points[i]["s"] == points[i - 1]["s"]:
            raise Refusal("/transfer_function/points/%d/s" % i,
                          "discontinuous transfer function (two entries at s = %g): VTK's piecewise "
                          "functions keep one value per s" % points[i]["s"])
    if om["model"] == "absorption_emission":
        for i, p in enumerate(points):
            for c, v in enumerate(p["color"]):
                if not 0.0 <= v <= 1.0:
                    raise Refusal("/transfer_function/points/%d/color/%d" % (i, c),
                                  "colour %g outside [0, 1]: VTK clamps colours to 8-bit [0, 1]" % v)

    bg = spec["background"]
    _choice(bg["type"], "/background/type", ["solid", "checkerboard"])
    if bg["type"] == "checkerboard":
        raise Refusal("/background/type", "checkerboard backgrounds are not representable in VTK "
                      "(its renderer background is one colour or a gradient)")
    bg["color"] = _vec3(bg["color"], "/background/color")
    for c, v in enumerate(bg["color"]):
        if not 0.0 <= v <= 1.0:
            raise Refusal("/background/color/%d" % c, "%g outside [0, 1]: VTK's framebuffer is 8-bit" % v)

    light = spec["lighting"]
    if light["model"] != "none":
        a = light["ambient"]
        if not a[0] == a[1] == a[2]:
            raise Refusal("/lighting/ambient", "only a grey ambient light is mapped (VTK's polydata shader "
                          "takes ambient = k_a x the surface colour, with no light colour)")
        for i, grid in enumerate(spec["dataset"]["grids"]):
            if grid["shaded"]:
                raise Refusal("/dataset/grids/%d/shaded" % i, "shaded volumes are not mapped (VTK's "
                              "unstructured-grid mappers do not shade; give \"shaded\": false to light the "
                              "objects only)")
    for i, o in enumerate(spec["objects"]):
        path = "/objects/%d" % i
        if o["type"] == "isosurface":
            if o["opacity"] < 1.0:
                raise Refusal(path + "/opacity", "translucent surfaces are not mapped: VTK's volume mappers "
                              "composite opaque geometry only (through the depth buffer)")
            g = o["grid"] if isinstance(o["grid"], dict) else spec["dataset"]["grids"][o["grid"]]
            if g["location"] != "vertex":
                raise Refusal(path + "/grid", "an isosurface needs vertex data")
            if g["format"] == "plot3d" or g.get("symmetry"):
                raise Refusal(path + "/grid", "isosurfaces of PLOT3D grids or mirrored grids are not mapped")

    ds = spec["dataset"]
    if ds["coordinate_system"] != "cartesian":
        raise Refusal("/dataset/coordinate_system", "only cartesian is mapped")
    if ds["handedness"] != "right":
        raise Refusal("/dataset/handedness", "only right-handed data are mapped")
    for i, grid in enumerate(ds["grids"]):
        path = "/dataset/grids/%d" % i
        if grid["time_step"] != 0:
            raise Refusal(path + "/time_step", "only time step 0 is mapped")
        if grid["format"] == "plot3d" and grid["solution"] is None:
            raise Refusal(path + "/solution", "a PLOT3D grid needs its solution (q) file for a field")
        if grid["format"] != "plot3d" and grid["derived"] is not None:
            raise Refusal(path + "/derived", "derived fields are mapped for PLOT3D grids only")
        if grid["reader_options"] and not (grid["format"] == "plot3d" and
                                           set(grid["reader_options"]) <= {"gamma", "iblank", "multigrid"}):
            raise Refusal(path + "/reader_options", "options not mapped for format %s: %s"
                          % (grid["format"], ", ".join(sorted(grid["reader_options"]))))

    image = spec["image"]
    if image["sample"] == "corner" and image["samples_per_pixel"] > 1:
        raise Refusal("/image/samples_per_pixel", "supersampling is mapped for center sampling only")
    n = image["samples_per_pixel"]
    w, h = image["width"] * n, image["height"] * n
    if max(w, h) > MAX_WINDOW:
        raise Refusal("/image", "%d x %d framebuffer (with samples_per_pixel %d) exceeds the %d pixels "
                      "per side this offscreen VTK supports" % (w, h, n, MAX_WINDOW))
    win = spec["view"]["window"]
    aspect_window = (win["right"] - win["left"]) / (win["top"] - win["bottom"])
    aspect_image = image["width"] / image["height"]
    if abs(aspect_window / aspect_image - 1.0) > 1e-9:
        raise Refusal("/view/window", "window aspect %.9g differs from the image aspect %.9g: VTK's "
                      "cameras assume square pixels" % (aspect_window, aspect_image))


MAX_WINDOW = 4096  # the Xvfb screen the tools start, and far inside GL_MAX_VIEWPORT_DIMS
