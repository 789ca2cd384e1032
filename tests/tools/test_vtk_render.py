"""Tests of tools/vtk_render.py: VTK's images of volumes whose answer is known in closed form.

Run by ctest (tests/tools/CMakeLists.txt) with Debian's /usr/bin/python3.
Without python3-vtk9 or Xvfb the rendering tests are skipped, with the
reason printed; the refusal and EXR tests need neither.

The independent answers:
- a homogeneous slab seen face-on: I = c (1 - e^{-tau L}) + bg e^{-tau L};
- a homogeneous box from any view: the same with L the ray's chord through
  the box, the ray built from issue 2's camera definition (not from
  vtk_scene's VTK mapping), so the camera, window, sampling, origin and
  handedness mappings are checked too.

Tolerance (VTK writes 8-bit pixels, so exact float agreement is impossible):
  1/255    VTK's 8-bit colour before compositing (projected tetrahedra:
           vertex colours rounded to bytes; ray casters: their RGBA image
           truncated to bytes),
+ 0.5/255  the window's 8-bit framebuffer (rounded),
+ for projected tetrahedra only, the 8-bit opacity: opacity tau * U is
  stored as a byte, so tau is off by up to 0.5/255 / U and
  |dI/dtau| * dtau = L e^{-tau L} |c - bg| * 0.5 / (255 U).
"""

import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(os.path.dirname(HERE))
TOOLS = os.path.join(SOURCE, "tools")
sys.path.insert(0, TOOLS)
sys.path.insert(0, HERE)

import slab  # noqa: E402
from exr_read import read_exr  # noqa: E402
from exr_write import write_exr  # noqa: E402

try:
    import vtk  # noqa: F401
    HAVE_VTK = True
except ImportError:
    HAVE_VTK = False
HAVE_DISPLAY = bool(os.environ.get("DISPLAY")) or shutil.which("Xvfb") is not None
RENDER_SKIP = (None if HAVE_VTK and HAVE_DISPLAY else
               "VTK rendering unavailable: %s" % ("no python3-vtk9 (import vtk failed)" if not HAVE_VTK
                                                 else "no X display and no Xvfb"))
MAPPERS = ["projected", "raycast", "zsweep"]
BYTE = 1.0 / 255.0


def setUpModule():
    if RENDER_SKIP:
        sys.stderr.write("\nSKIPPED rendering tests: %s\n" % RENDER_SKIP)
    else:
        import xvfb
        xvfb.start(persistent=True)


def tearDownModule():
    if not RENDER_SKIP:
        import gc
        import xvfb
        gc.collect()  # close every VTK window before the display goes
        xvfb.stop()


def render(spec_dict, folder, mapper, integrator=None):
    """Renders in-process (one Xvfb for the whole module); returns H x W x 4."""
    import vkvr_spec
    import vtk_scene
    spec_file = os.path.join(folder, "spec.json")
    slab.write_spec(spec_file, spec_dict)
    spec = vkvr_spec.load(spec_file)
    vkvr_spec.check_vtk_representable(spec)
    scene = vtk_scene.Scene(spec, mapper, integrator)
    scene.render()
    return scene.pixels(), scene


def pt_opacity_tolerance(length, tau, tau_max, color, background):
    unit = 1.0 / tau_max
    gap = max(abs(c - b) for c, b in zip(color, background))
    return length * math.exp(-tau * length) * gap * 0.5 * BYTE / unit


# ------------------------------------------------------- the camera of issue 2

def spec_rays(spec):
    """Origins and unit directions of the pixel-centre rays (H x W x 3), from issue 2's text."""
    view, image = spec["view"], spec["image"]
    eye, look = np.array(view["eye"], float), np.array(view["look_at"], float)
    w = (eye - look) / np.linalg.norm(eye - look)
    u = np.cross(view["up"], w)
    u /= np.linalg.norm(u)
    v = np.cross(w, u)
    if view.get("handedness", "right") == "left":
        u = -u
    win = view["window"]
    W, H = image["width"], image["height"]
    n = image.get("samples_per_pixel", 1)
    off = 0.5 if image.get("sample", "center") == "center" else 0.0
    # n x n sub-pixel centres per pixel (n = 1: the pixel's sample point)
    i = (np.arange(W * n) + 0.5) / n - 0.5 + off
    j = (np.arange(H * n) + 0.5) / n - 0.5 + off
    x = win["left"] + i * (win["right"] - win["left"]) / W
    y = win["top"] - j * (win["top"] - win["bottom"]) / H
    X, Y = np.meshgrid(x, y)
    if view.get("projection", "orthographic") == "orthographic":
        origins = eye + X[..., None] * u + Y[..., None] * v
        dirs = np.broadcast_to(-w, origins.shape).copy()
    else:
        d = view.get("view_plane_distance", 1.0)
        through = eye - d * w + X[..., None] * u + Y[..., None] * v
        origins = np.broadcast_to(eye, through.shape).copy()
        dirs = through - eye
        dirs /= np.linalg.norm(dirs, axis=-1, keepdims=True)
    return origins, dirs, w


def box_chords(spec, lo, hi):
    """Chord length of every (sub-)pixel ray inside the box, clipped to [near, far] depth."""
    origins, dirs, w = spec_rays(spec)
    lo, hi = np.array(lo, float), np.array(hi, float)
    with np.errstate(divide="ignore", invalid="ignore"):
        t1, t2 = (lo - origins) / dirs, (hi - origins) / dirs
    t_in = np.nanmax(np.minimum(t1, t2), axis=-1)
    t_out = np.nanmin(np.maximum(t1, t2), axis=-1)
    depth_per_t = dirs @ -w  # depth = t * dot(d, -w)
    near, far = spec["view"]["near"], spec["view"]["far"]
    t_in = np.maximum(t_in, near / depth_per_t)
    t_out = np.minimum(t_out, far / depth_per_t)
    return np.maximum(t_out - t_in, 0.0)


def homogeneous_image(spec, chords, color, tau, background):
    n = spec["image"].get("samples_per_pixel", 1)
    T = np.exp(-tau * chords)[..., None]
    rgb = np.array(color) * (1.0 - T) + np.array(background) * T
    H, W = spec["image"]["height"], spec["image"]["width"]
    return rgb.reshape(H, n, W, n, 3).mean(axis=(1, 3))


def silhouette_pixels(spec, lo, hi):
    """Pixels within one pixel of the box's silhouette (inside/outside decided differently by rasterisers)."""
    inside = box_chords(spec, lo, hi) > 0
    n = spec["image"].get("samples_per_pixel", 1)
    H, W = spec["image"]["height"], spec["image"]["width"]
    inside = inside.reshape(H, n, W, n)
    mixed = inside.any(axis=(1, 3)) & ~inside.all(axis=(1, 3))
    edge = np.zeros((H, W), bool)
    padded = np.pad(inside.any(axis=(1, 3)).astype(int), 1, mode="edge")
    for dy in (-1, 0, 1):
        for dx in (-1, 0, 1):
            edge |= padded[1 + dy:1 + dy + H, 1 + dx:1 + dx + W] != padded[1:1 + H, 1:1 + W]
    return edge | mixed


# ------------------------------------------------------------------ the tests

@unittest.skipIf(RENDER_SKIP, RENDER_SKIP)
class SlabMappingTest(unittest.TestCase):
    """The opacity-unit-distance mapping: VTK's face-on slab against the closed form."""

    # (colour, extinction of the slab's scalar, max extinction of the table, thickness, background)
    CASES = [
        ((0.9, 0.5, 0.2), 0.8, 0.8, 1.5, (0.1, 0.2, 0.3)),    # tau L = 1.2, opacity 1
        ((0.3, 0.6, 1.0), 1.25, 2.5, 0.8, (0.0, 0.0, 0.0)),   # tau L = 1, opacity 0.5
        ((1.0, 1.0, 1.0), 0.05, 0.1, 2.0, (0.2, 0.1, 0.0)),   # thin: tau L = 0.1
        ((0.2, 0.9, 0.4), 3.0, 4.0, 1.0, (1.0, 1.0, 1.0)),    # dense: tau L = 3, over white
    ]

    def test_face_on_slab_matches_closed_form(self):
        with tempfile.TemporaryDirectory() as tmp:
            mesh = os.path.join(tmp, "slab.vtk")
            for color, tau, tau_max, length, bg in self.CASES:
                slab.write_slab_vtk(mesh, 1.0, -0.5 * length, length, scalar=0.5)
                spec = slab.slab_spec(mesh, color, tau_max, bg)
                # scalar 0.5 halfway between extinction 2 tau - tau_max (s = 0) and tau_max (s = 1)
                spec["transfer_function"]["points"][0]["extinction"] = 2 * tau - tau_max
                T = math.exp(-tau * length)
                expected = np.array(color) * (1 - T) + np.array(bg) * T
                for mapper in MAPPERS:
                    with self.subTest(mapper=mapper, tau=tau, length=length):
                        image, scene = render(spec, tmp, mapper)
                        self.assertAlmostEqual(scene.volume.GetProperty().GetScalarOpacityUnitDistance(),
                                               1.0 / tau_max)
                        tol = 1.5 * BYTE
                        if mapper == "projected":
                            tol += pt_opacity_tolerance(length, tau, tau_max, color, bg)
                        err = np.abs(image[:, :, :3] - expected).max()
                        self.assertLessEqual(err, tol, "max error %.2f/255, tolerance %.2f/255"
                                             % (err * 255, tol * 255))

    def test_every_ray_integrator_on_the_slab(self):
        color, tau, length, bg = (0.9, 0.5, 0.2), 0.8, 1.5, (0.1, 0.2, 0.3)
        T = math.exp(-tau * length)
        expected = np.array(color) * (1 - T) + np.array(bg) * T
        with tempfile.TemporaryDirectory() as tmp:
            mesh = os.path.join(tmp, "slab.vtk")
            slab.write_slab_vtk(mesh, 1.0, -0.5 * length, length)
            spec = slab.slab_spec(mesh, color, tau, bg)
            for mapper in ("raycast", "zsweep"):
                for integrator in ("linear", "partial", "preintegration", "homogeneous"):
                    with self.subTest(mapper=mapper, integrator=integrator):
                        image, _ = render(spec, tmp, mapper, integrator)
                        err = np.abs(image[:, :, :3] - expected).max()
                        self.assertLessEqual(err, 1.5 * BYTE, "max error %.2f/255" % (err * 255))

    def test_cell_located_field(self):
        """Cell scalars, constant per tet: every mapper (the ray casters' default is homogeneous)."""
        color, tau, tau_max, length, bg = (0.9, 0.5, 0.2), 0.6, 0.8, 1.5, (0.1, 0.2, 0.3)
        T = math.exp(-tau * length)
        expected = np.array(color) * (1 - T) + np.array(bg) * T
        with tempfile.TemporaryDirectory() as tmp:
            mesh = os.path.join(tmp, "slab.vtk")
            slab.write_slab_vtk(mesh, 1.0, -0.5 * length, length, cell_data=True)
            spec = slab.slab_spec(mesh, color, tau_max, bg)
            spec["dataset"]["grids"][0]["location"] = "cell"
            spec["transfer_function"]["points"][0]["extinction"] = 2 * tau - tau_max
            for mapper, integrator in (("projected", None), ("raycast", None), ("raycast", "linear"),
                                       ("zsweep", None)):
                with self.subTest(mapper=mapper, integrator=integrator):
                    image, scene = render(spec, tmp, mapper, integrator)
                    tol = 1.5 * BYTE
                    if mapper == "projected":
                        tol += pt_opacity_tolerance(length, tau, tau_max, color, bg)
                    err = np.abs(image[:, :, :3] - expected).max()
                    self.assertLessEqual(err, tol, "max error %.2f/255" % (err * 255))

    def test_absorption_only_emits_nothing(self):
        tau, length, bg = 0.7, 1.5, (0.2, 0.6, 1.0)
        with tempfile.TemporaryDirectory() as tmp:
            mesh = os.path.join(tmp, "slab.vtk")
            slab.write_slab_vtk(mesh, 1.0, -0.5 * length, length)
            spec = slab.slab_spec(mesh, (0.9, 0.9, 0.9), tau, bg,
                                  optical_model={"model": "absorption_only", "glow": "williams_max"})
            expected = np.array(bg) * math.exp(-tau * length)
            for mapper in MAPPERS:
                with self.subTest(mapper=mapper):
                    image, _ = render(spec, tmp, mapper)
                    err = np.abs(image[:, :, :3] - expected).max()
                    self.assertLessEqual(err, 1.5 * BYTE, "max error %.2f/255" % (err * 255))


def interior(mask, margin):
    """mask eroded by margin pixels (4-neighbourhood, repeated)."""
    out = mask.copy()
    for _ in range(margin):
        p = np.pad(out, 1, constant_values=False)
        out = out & p[:-2, 1:-1] & p[2:, 1:-1] & p[1:-1, :-2] & p[1:-1, 2:]
    return out


@unittest.skipIf(RENDER_SKIP, RENDER_SKIP)
class CameraMappingTest(unittest.TestCase):
    """Camera, window, sampling, origin and handedness: homogeneous boxes against per-pixel chords.

    Projected tetrahedra are rasterised by OpenGL at pixel centres, so they
    are held to the pixel: a box whose sides pass a quarter pixel outside a
    rectangle of sample points must cover exactly those pixels. VTK's ray
    casters (raycast, zsweep) blur silhouettes over about a pixel (measured:
    partial coverage at every edge pixel); for them the test asks that the
    coverage's centroid lies within 0.25 px of the spec's (this measured
    the ray caster's half-pixel offset that vtk_scene.SAMPLE_OFFSET
    corrects) and that pixels two or more pixels inside the box match the
    closed form.
    """

    COLOR, TAU, BG = (0.9, 0.6, 0.3), 0.9, (0.05, 0.1, 0.2)
    FACE_ON = [
        ("off-centre window", {"window": {"left": -0.7, "right": 1.3, "bottom": -1.2, "top": 0.8}}, {}),
        ("corner sampling", {}, {"sample": "corner"}),
        ("left-handed, bottom-left origin", {"handedness": "left",
                                             "window": {"left": -0.4, "right": 1.6, "bottom": -1.0, "top": 1.0}},
         {"origin": "bottom_left", "sample": "corner"}),
    ]

    @staticmethod
    def sample_aligned_box(spec):
        """Sides a quarter pixel outside the sample points of columns 3, W-6 and rows 2, H-5.

        A sampler off the spec's sample points by more than a quarter pixel
        in any direction covers other pixels; the rectangle is off-centre, so
        a mirror or flip shows too.
        """
        origins, _, _ = spec_rays(spec)
        W, H = spec["image"]["width"], spec["image"]["height"]
        win = spec["view"]["window"]
        q = 0.25 * (win["right"] - win["left"]) / W
        xs = sorted([origins[0, 3, 0], origins[0, W - 6, 0]])
        ys = sorted([origins[2, 0, 1], origins[H - 5, 0, 1]])
        return (xs[0] - q, ys[0] - q, -0.6), (xs[1] + q, ys[1] + q, 0.6)

    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.mesh = os.path.join(self.tmp.name, "box.vtk")

    def tearDown(self):
        self.tmp.cleanup()

    def case(self, view, image, box=None):
        """(spec, expected image as the spec orients it, coverage, lo, hi)."""
        spec = slab.slab_spec(self.mesh, self.COLOR, self.TAU, self.BG, size=16)
        spec["view"].update(view)
        spec["image"].update(image)
        lo, hi = box or self.sample_aligned_box(spec)
        slab.write_box_vtk(self.mesh, lo, hi)
        chords = box_chords(spec, lo, hi)
        expected = homogeneous_image(spec, chords, self.COLOR, self.TAU, self.BG)
        n = spec["image"].get("samples_per_pixel", 1)
        H, W = expected.shape[:2]
        covered = chords.reshape(H, n, W, n).max(axis=(1, 3)) > 0
        if spec["image"].get("origin") == "bottom_left":
            expected, covered = expected[::-1], covered[::-1]
        return spec, expected, covered

    def test_projected_tetrahedra_cover_exactly_the_spec_pixels(self):
        cases = self.FACE_ON + [("3 x 3 supersampling, box edges mid-pixel", {}, {"samples_per_pixel": 3})]
        for name, view, image in cases:
            with self.subTest(case=name):
                box = ((-0.53, -0.47, -0.6), (0.6, 0.41, 0.6)) if "samples_per_pixel" in image else None
                spec, expected, _ = self.case(view, image, box)
                got, _ = render(spec, self.tmp.name, "projected")
                err = np.abs(got[:, :, :3] - expected).max()
                self.assertLessEqual(err, 1.5 * BYTE, "max error %.2f/255" % (err * 255))

    def test_ray_casters_place_the_box_within_a_pixel(self):
        for name, view, image in self.FACE_ON:
            spec, expected, covered = self.case(view, image)
            ys, xs = np.nonzero(covered)
            for mapper in ("raycast", "zsweep"):
                with self.subTest(case=name, mapper=mapper):
                    got, _ = render(spec, self.tmp.name, mapper)
                    weight = got[:, :, 3]  # alpha: 1 - e^{-tau L} inside, 0 outside
                    gy, gx = np.nonzero(weight >= 0)
                    cy = (weight.ravel() * gy).sum() / weight.sum()
                    cx = (weight.ravel() * gx).sum() / weight.sum()
                    self.assertLess(math.hypot(cx - xs.mean(), cy - ys.mean()), 0.25,
                                    "coverage centroid (%.2f, %.2f), spec (%.2f, %.2f)"
                                    % (cx, cy, xs.mean(), ys.mean()))
                    inner = interior(covered, 2)
                    err = np.abs(got[:, :, :3] - expected).max(axis=-1)[inner].max()
                    self.assertLessEqual(err, 1.5 * BYTE, "inside: max error %.2f/255" % (err * 255))

    def test_oblique_orthographic_projected_tetrahedra(self):
        """The ray direction: exact away from the silhouette (a one-pixel band, where coverage is partial)."""
        box = ((-0.987, -0.963, -0.6), (1.013, 1.037, 0.6))
        spec, expected, _ = self.case({"eye": [3.0, 2.0, 4.0], "up": [0, 0, 1],
                                       "window": {"left": -1.2, "right": 2.4, "bottom": -1.5, "top": 2.1}},
                                      {}, box)
        keep = ~silhouette_pixels(spec, *box)
        got, _ = render(spec, self.tmp.name, "projected")
        err = np.abs(got[:, :, :3] - expected).max(axis=-1)[keep].max()
        self.assertLessEqual(err, 1.5 * BYTE, "max error %.2f/255" % (err * 255))

    def test_tilted_slab_ray_casters(self):
        """A wide thin slab seen at an angle, orthographic and perspective: every ray's chord L / cos(theta).

        The ray casters scatter by a few levels around the closed form here
        (face-on they are exact; the cause is not established), so
        the test asks for no bias (mean error within 1/255) and bounds the
        scatter by 10/255 (measured: up to 5.5/255 raycast, 7.5/255 zsweep).
        ZSweep in perspective is biased (measured mean +2.35/255 on this
        slab; cause not established), so it is reported in docs/peers.md,
        not asserted here.
        """
        box = ((-2.987, -2.963, -0.2), (3.013, 3.037, 0.2))
        views = [("orthographic", {"eye": [1.5, 1.0, 4.0],
                                   "window": {"left": -1.2, "right": 0.8, "bottom": -0.7, "top": 1.3}}),
                 ("perspective", {"projection": "perspective", "eye": [1.0, -1.5, 4.0], "view_plane_distance": 2.0,
                                  "window": {"left": -0.5, "right": 0.3, "bottom": -0.2, "top": 0.6}})]
        for name, view in views:
            spec, expected, covered = self.case(view, {}, box)
            self.assertTrue(covered.all())
            for mapper in ("raycast", "zsweep") if name == "orthographic" else ("raycast",):
                with self.subTest(projection=name, mapper=mapper):
                    got, _ = render(spec, self.tmp.name, mapper)
                    diff = (got[:, :, :3] - expected).max(axis=-1)
                    self.assertLessEqual(abs(diff.mean()), BYTE, "mean error %.2f/255" % (diff.mean() * 255))
                    self.assertLessEqual(np.abs(diff).max(), 10 * BYTE, "max error %.2f/255"
                                         % (np.abs(diff).max() * 255))


@unittest.skipIf(RENDER_SKIP, RENDER_SKIP)
class ImageMapperTest(unittest.TestCase):
    """VTK's image-data mappers (gpu, fixed) on a homogeneous STRUCTURED_POINTS box, face-on.

    The opacity mapping (opacity 1 - e^{-tau U}, corrected by VTK to the
    sample distance d) makes each sample attenuate by e^{-tau d}:
    - fixed (vtkFixedPointVolumeRayCastMapper) gives the closed form
      I = c (1 - e^{-tau L}) + bg e^{-tau L} (measured within 0.84/255);
    - gpu (vtkGPUVolumeRayCastMapper) composites one sample fewer than the
      path holds (measured: the slab's optical depth is tau (L - d), e.g.
      0.65 alpha where 0.70 is right at tau L = 1.2 and d = L/8), so it is
      held to the closed form of L - d: that is VTK's error, recorded here
      and in docs/peers.md.
    Both with colour and opacity as vkvr's table and the tolerance of the
    unstructured mappers' slab test (1.5/255).
    Placement: gpu covers exactly the spec's pixels; fixed places its image
    on whole pixels (a window shifted by a quarter pixel moves it by one),
    measured 0.58 px above the spec's in image y at every correction tried,
    so no correction is applied and the test bounds it (x within 0.25 px,
    y within 0.75 px).
    """

    CASES = SlabMappingTest.CASES
    DIMS = (5, 5, 5)

    def render_box(self, tmp, mapper, color, tau, tau_max, length, bg):
        image = os.path.join(tmp, "box.vtk")
        slab.write_box_image_vtk(image, (-1.013, -0.963, -0.5 * length), (1.013, 1.037, 0.5 * length), self.DIMS)
        spec = slab.slab_spec(image, color, tau_max, bg)
        spec["dataset"]["grids"][0]["interpolation"] = "trilinear"
        spec["transfer_function"]["points"][0]["extinction"] = 2 * tau - tau_max
        return render(spec, tmp, mapper)

    def test_face_on_box_matches_the_closed_form(self):
        with tempfile.TemporaryDirectory() as tmp:
            for color, tau, tau_max, length, bg in self.CASES:
                for mapper in ("gpu", "fixed"):
                    with self.subTest(mapper=mapper, tau=tau, length=length):
                        got, scene = self.render_box(tmp, mapper, color, tau, tau_max, length, bg)
                        d = scene.volume.GetMapper().GetSampleDistance()
                        self.assertAlmostEqual(d, 0.5 * length / (self.DIMS[2] - 1))  # half the smallest spacing
                        path = length - d if mapper == "gpu" else length
                        T = math.exp(-tau * path)
                        expected = np.array(color) * (1 - T) + np.array(bg) * T
                        err = np.abs(got[:, :, :3] - expected).max()
                        self.assertLessEqual(err, 1.5 * BYTE, "max error %.2f/255" % (err * 255))

    def test_placement_of_a_box_between_sample_points(self):
        for name, view, image in CameraMappingTest.FACE_ON:
            with tempfile.TemporaryDirectory() as tmp:
                box = os.path.join(tmp, "box.vtk")
                spec = slab.slab_spec(box, CameraMappingTest.COLOR, CameraMappingTest.TAU, CameraMappingTest.BG)
                spec["view"].update(view)
                spec["image"].update(image)
                spec["dataset"]["grids"][0]["interpolation"] = "trilinear"
                lo, hi = CameraMappingTest.sample_aligned_box(spec)
                slab.write_box_image_vtk(box, lo, hi, (6, 6, 4))
                covered = box_chords(spec, lo, hi) > 0
                if spec["image"].get("origin") == "bottom_left":
                    covered = covered[::-1]
                ys, xs = np.nonzero(covered)
                for mapper in ("gpu", "fixed"):
                    with self.subTest(case=name, mapper=mapper):
                        got, _ = render(spec, tmp, mapper)
                        weight = got[:, :, 3]
                        if mapper == "gpu":
                            np.testing.assert_array_equal(weight > 0.01, covered)
                            continue
                        gy, gx = np.nonzero(weight >= 0)
                        cy = (weight.ravel() * gy).sum() / weight.sum()
                        cx = (weight.ravel() * gx).sum() / weight.sum()
                        self.assertLess(abs(cx - xs.mean()), 0.25, "x centroid %.2f, spec %.2f" % (cx, xs.mean()))
                        self.assertLess(abs(cy - ys.mean()), 0.75, "y centroid %.2f, spec %.2f" % (cy, ys.mean()))


def write_quad_off(path, z, tilt_degrees=0.0, half=2.0):
    """A square of half-width `half` centred on the z axis at depth z, tilted about the x axis, as OFF."""
    c, s = math.cos(math.radians(tilt_degrees)), math.sin(math.radians(tilt_degrees))
    corners = [(x, y * c, z + y * s) for x, y in ((-half, -half), (half, -half), (half, half), (-half, half))]
    with open(path, "w") as f:
        f.write("OFF\n4 1 0\n" + "".join("%.17g %.17g %.17g\n" % p for p in corners) + "4 0 1 2 3\n")


def write_linear_box_vtk(path, lo, hi):
    """The box [lo, hi] as five tets with the field s = z (linear, so exact in every tet)."""
    slab.write_box_vtk(path, lo, hi)
    with open(path) as f:
        lines = f.read().splitlines()
    at = lines.index("LOOKUP_TABLE default") + 1
    zs = [lo[2] if corner[2] == 0 else hi[2] for corner in slab._CORNERS]
    lines[at:at + 8] = ["%.17g" % z for z in zs]
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def write_linear_image_vtk(path, lo, hi, dims=(4, 4, 5)):
    """STRUCTURED_POINTS over the box [lo, hi] with the field s = z."""
    slab.write_box_image_vtk(path, lo, hi, dims)
    with open(path) as f:
        lines = f.read().splitlines()
    at = lines.index("LOOKUP_TABLE default") + 1
    dz = (hi[2] - lo[2]) / (dims[2] - 1)
    values = ["%.17g" % (lo[2] + k * dz) for k in range(dims[2]) for _ in range(dims[0] * dims[1])]
    lines[at:] = values
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


@unittest.skipIf(RENDER_SKIP, RENDER_SKIP)
class ObjectMappingTest(unittest.TestCase):
    """Objects and lighting as VTK actors, against closed forms on the face-on slab (z in [-L/2, L/2],
    the eye on +z): an opaque surface in front of the slab is seen alone, one behind it takes the
    background's place, c (1 - T) + q T; lit by lambert, q k_d max(0, n.L)."""

    COLOR, TAU, LENGTH, Q = (0.9, 0.5, 0.2), 0.8, 1.5, (0.3, 0.7, 0.95)

    def scene(self, tmp, objects, lighting=None):
        mesh = os.path.join(tmp, "slab.vtk")
        slab.write_slab_vtk(mesh, 1.0, -0.5 * self.LENGTH, self.LENGTH)
        spec = slab.slab_spec(mesh, self.COLOR, self.TAU, (0.1, 0.2, 0.3))
        spec["objects"] = objects
        if lighting:
            spec["lighting"] = lighting
            spec["dataset"]["grids"][0]["shaded"] = False
        return spec

    def check(self, spec, tmp, expected, mappers=("projected",)):
        for mapper in mappers:
            with self.subTest(mapper=mapper, objects=[o["type"] for o in spec["objects"]]):
                image, _ = render(spec, tmp, mapper)
                tol = 1.5 * BYTE + pt_opacity_tolerance(self.LENGTH, self.TAU, self.TAU, self.COLOR, self.Q)
                err = np.abs(image[:, :, :3] - np.array(expected)).max()
                self.assertLessEqual(err, tol, "max error %.2f/255" % (err * 255))

    def test_opaque_mesh_in_front_of_and_behind_the_slab(self):
        T = math.exp(-self.TAU * self.LENGTH)
        with tempfile.TemporaryDirectory() as tmp:
            quad = os.path.join(tmp, "quad.off")
            for z, expected in ((1.0, self.Q), (-1.0, np.array(self.COLOR) * (1 - T) + np.array(self.Q) * T)):
                write_quad_off(quad, z)
                spec = self.scene(tmp, [{"type": "opaque_mesh", "path": quad, "format": "off",
                                         "color": list(self.Q)}])
                self.check(spec, tmp, expected, MAPPERS)

    def test_lambert_under_a_headlight_and_a_directional_light(self):
        kd, tilt = 0.8, 40.0
        with tempfile.TemporaryDirectory() as tmp:
            quad = os.path.join(tmp, "quad.off")
            write_quad_off(quad, 2.0, tilt)  # in front of the slab over the whole window
            objects = [{"type": "opaque_mesh", "path": quad, "format": "off", "color": list(self.Q)}]
            head = {"model": "lambert", "lights": [{"type": "headlight"}], "material": {"ambient": 0, "diffuse": kd}}
            self.check(self.scene(tmp, objects, head), tmp, np.array(self.Q) * kd * math.cos(math.radians(tilt)))
            # The light travels along -z turned by phi about x; the quad's normal (0, -sin tilt, cos tilt)
            # meets the direction towards the light (0, -sin phi, cos phi) at tilt - phi.
            phi = 25.0
            direction = [0.0, math.sin(math.radians(phi)), -math.cos(math.radians(phi))]
            lit = {"model": "lambert", "lights": [{"type": "directional", "direction": direction}],
                   "material": {"ambient": 0, "diffuse": kd}}
            self.check(self.scene(tmp, objects, lit), tmp,
                       np.array(self.Q) * kd * math.cos(math.radians(tilt - phi)))

    def test_isosurface_of_a_linear_and_a_trilinear_grid(self):
        kd = 0.9
        with tempfile.TemporaryDirectory() as tmp:
            tets, image = os.path.join(tmp, "iso.vtk"), os.path.join(tmp, "iso_image.vtk")
            write_linear_box_vtk(tets, (-2.0, -2.0, 0.8), (2.0, 2.0, 2.0))
            write_linear_image_vtk(image, (-2.0, -2.0, 0.8), (2.0, 2.0, 2.0))
            head = {"model": "lambert", "lights": [{"type": "headlight"}], "material": {"ambient": 0, "diffuse": kd}}
            for path, interpolation in ((tets, "linear"), (image, "trilinear")):
                grid = {"path": path, "format": "vtk", "field": "s", "interpolation": interpolation}
                spec = self.scene(tmp, [{"type": "isosurface", "grid": grid, "value": 1.2, "color": list(self.Q)}],
                                  head)
                self.check(spec, tmp, np.array(self.Q) * kd)


@unittest.skipIf(RENDER_SKIP, RENDER_SKIP)
class VtkVolumeShadingFactsTest(unittest.TestCase):
    """What VTK's image-data mappers do with a shaded volume, for docs/peers.md and specs/README.md
    (which say whether the specular term takes the sample's colour): a red, homogeneous-extinction
    volume with s = z, seen face-on under a white headlight, so n.L = 1 and R.V = 1, with one
    material term at a time. The tools do not map volume shading; this drives VTK directly."""

    def pixel(self, mapper, ambient, diffuse, specular):
        import vkvr_spec
        import vtk
        import vtk_scene
        with tempfile.TemporaryDirectory() as tmp:
            image = os.path.join(tmp, "z.vtk")
            write_linear_image_vtk(image, (-1.0, -1.0, -0.5), (1.0, 1.0, 0.5), (5, 5, 5))
            spec = slab.slab_spec(image, (1.0, 0.0, 0.0), 0.8, (0.0, 0.0, 0.0))
            spec["dataset"]["grids"][0]["interpolation"] = "trilinear"
            spec["transfer_function"]["points"][0]["s"], spec["transfer_function"]["points"][1]["s"] = -0.5, 0.5
            spec_file = os.path.join(tmp, "spec.json")
            slab.write_spec(spec_file, spec)
            scene = vtk_scene.Scene(vkvr_spec.load(spec_file), mapper, None)
            prop = scene.volume.GetProperty()
            prop.ShadeOn()
            prop.SetAmbient(ambient)
            prop.SetDiffuse(diffuse)
            prop.SetSpecular(specular)
            prop.SetSpecularPower(1.0)
            light = vtk.vtkLight()
            light.SetLightTypeToHeadlight()
            scene.renderer.AddLight(light)
            scene.render()
            return scene.pixels()[8, 8, :3]

    def test_specular_is_the_lights_colour_in_both_mappers(self):
        for mapper in ("gpu", "fixed"):
            with self.subTest(mapper=mapper):
                rgb = self.pixel(mapper, 0.0, 0.0, 1.0)
                self.assertGreater(rgb[1], 0.25, rgb)  # grey, not red: the sample colour is not applied
                self.assertLessEqual(np.ptp(rgb), BYTE, rgb)
                rgb = self.pixel(mapper, 0.0, 1.0, 0.0)
                self.assertGreater(rgb[0], 0.25, rgb)  # diffuse takes the sample colour
                self.assertLessEqual(max(rgb[1], rgb[2]), BYTE, rgb)

    def test_ambient_differs_between_the_mappers(self):
        # GPU ray caster: k_a x the sample colour; fixed point: k_a x the lights' ambient colour
        # (vtkLight's default is black), so nothing.
        gpu, fixed = self.pixel("gpu", 1.0, 0.0, 0.0), self.pixel("fixed", 1.0, 0.0, 0.0)
        self.assertGreater(gpu[0], 0.25, gpu)
        self.assertLessEqual(max(gpu[1], gpu[2]), BYTE, gpu)
        self.assertLessEqual(fixed.max(), BYTE, fixed)


class RefusalTest(unittest.TestCase):
    """Specs VTK cannot represent: exit 2 and a message naming the parameter (no display needed)."""

    def refuse(self, change, expected_path, mapper="raycast", extra_args=()):
        with tempfile.TemporaryDirectory() as tmp:
            mesh = os.path.join(tmp, "slab.vtk")
            slab.write_slab_vtk(mesh, 1.0, -0.5, 1.0)
            spec = slab.slab_spec(mesh, (0.5, 0.5, 0.5), 1.0, (0, 0, 0))
            change(spec)
            spec_file = os.path.join(tmp, "spec.json")
            slab.write_spec(spec_file, spec)
            out = os.path.join(tmp, "out.exr")
            run = subprocess.run([sys.executable, os.path.join(TOOLS, "vtk_render.py"), spec_file, "-o", out,
                                  "--mapper", mapper] + list(extra_args), capture_output=True, text=True)
            self.assertEqual(run.returncode, 2, run.stderr)
            self.assertIn(expected_path, run.stderr)
            self.assertFalse(os.path.exists(out), "nothing is written for a refused spec")

    def test_wilhelms_van_gelder_glow(self):
        self.refuse(lambda s: s["optical_model"].update(glow="wilhelms_van_gelder"), "/optical_model/glow")

    def test_emission_only(self):
        self.refuse(lambda s: s["optical_model"].update(model="emission_only"), "/optical_model/model")

    def test_discontinuous_transfer_function(self):
        def change(s):
            s["transfer_function"]["points"][1]["s"] = 0.0
        self.refuse(change, "/transfer_function/points/1/s")

    def test_checkerboard_background(self):
        self.refuse(lambda s: s.update(background={"type": "checkerboard", "color": [0, 0, 0],
                                                   "color2": [1, 1, 1], "square_size": 8}), "/background/type")

    def test_non_square_pixels(self):
        self.refuse(lambda s: s["view"]["window"].update(right=2.0), "/view/window")

    def test_colour_above_one(self):
        self.refuse(lambda s: s["transfer_function"]["points"][0].update(color=[1.5, 0, 0]),
                    "/transfer_function/points/0/color/0")

    def test_shaded_volume(self):
        self.refuse(lambda s: s.update(lighting={"model": "lambert", "lights": [{"type": "headlight"}]}),
                    "/dataset/grids/0/shaded")

    def test_coloured_ambient_light(self):
        def change(s):
            s["lighting"] = {"model": "lambert", "ambient": [0.2, 0.1, 0.1], "lights": []}
            s["dataset"]["grids"][0]["shaded"] = False
        self.refuse(change, "/lighting/ambient")

    def test_translucent_isosurface(self):
        def change(s):
            s["objects"] = [{"type": "isosurface", "grid": 0, "value": 0.5, "opacity": 0.5}]
        self.refuse(change, "/objects/0/opacity")

    def test_unknown_key(self):
        self.refuse(lambda s: s["view"].update(fov=30), "/view/fov")

    def test_near_plane_cutting_the_data(self):
        self.refuse(lambda s: s["view"].update(near=4.8), "/view/near")

    def test_far_plane_cutting_the_data(self):
        self.refuse(lambda s: s["view"].update(far=5.2), "/view/far")

    def test_integrator_for_projected(self):
        self.refuse(lambda s: None, "--integrator", mapper="projected", extra_args=["--integrator", "linear"])

    def test_image_mappers_need_trilinear_interpolation(self):
        for mapper in ("gpu", "fixed"):
            with self.subTest(mapper=mapper):
                self.refuse(lambda s: None, "/dataset/grids/0/interpolation", mapper=mapper)

    def test_unstructured_mappers_refuse_trilinear(self):
        def trilinear(s):
            s["dataset"]["grids"][0]["interpolation"] = "trilinear"
        for mapper in ("projected", "raycast", "zsweep"):
            with self.subTest(mapper=mapper):
                self.refuse(trilinear, "/dataset/grids/0/interpolation", mapper=mapper)

    def test_image_mappers_need_structured_points(self):
        def trilinear(s):  # the slab file is an UNSTRUCTURED_GRID
            s["dataset"]["grids"][0]["interpolation"] = "trilinear"
        self.refuse(trilinear, "/dataset/grids/0/path", mapper="gpu")

    def test_image_mappers_refuse_cell_data_mirrors_and_integrators(self):
        def with_(**grid):
            def change(s):
                s["dataset"]["grids"][0].update(interpolation="trilinear", **grid)
            return change
        self.refuse(with_(location="cell"), "/dataset/grids/0/location", mapper="gpu")
        self.refuse(with_(symmetry=[{"mirror": "x", "offset": 0.0}]), "/dataset/grids/0/symmetry", mapper="fixed")
        self.refuse(with_(), "--integrator", mapper="gpu", extra_args=["--integrator", "linear"])


class ExrWriterTest(unittest.TestCase):
    """tools/exr_write.py: pixels and string attributes survive a round trip, bit for bit."""

    def test_round_trip(self):
        rng = np.random.default_rng(7)
        rgba = rng.random((5, 7, 4), dtype=np.float32)
        rgba[0, 0] = [0.0, -1.5, 1e30, np.float32(1) / 3]
        attrs = {"vkvr.spec": json.dumps({"a": [1, 2]}), "vkvr.renderer": "vtk \u00e9"}
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "x.exr")
            write_exr(path, rgba, attrs)
            back, strings = read_exr(path)
            self.assertTrue(np.array_equal(back.view(np.uint32), rgba.view(np.uint32)))
            self.assertEqual(strings, attrs)

    @unittest.skipUnless(os.path.isfile(os.environ.get("VKVR_CLI", "")), "vkvr CLI not built (VKVR_CLI unset)")
    def test_vkvr_reads_it(self):
        """vkvr's OpenEXR-based reader (renderer/image/) accepts the file and its attributes."""
        rgba = np.zeros((3, 4, 4), np.float32)
        rgba[..., 0] = 0.25
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "x.exr")
            write_exr(path, rgba, {"vkvr.spec": '{"spec_version":1}', "vkvr.renderer": '{"method":"vtk"}'})
            run = subprocess.run([os.environ["VKVR_CLI"], "info", path], capture_output=True, text=True)
            self.assertEqual(run.returncode, 0, run.stderr)
            self.assertIn("4 x 3", run.stdout.replace("4x3", "4 x 3"))
            self.assertIn('"method":"vtk"', run.stdout.replace(" ", ""))


@unittest.skipIf(RENDER_SKIP, RENDER_SKIP)
class SpxSmokeTest(unittest.TestCase):
    """specs/spx.json through each mapper with the CLI: an image, its header, plausible agreement."""

    SPEC = os.path.join(SOURCE, "specs", "spx.json")

    def setUp(self):
        if not os.path.isfile(self.SPEC):
            self.skipTest("specs/spx.json not in this checkout")

    def test_each_mapper_renders_spx(self):
        images = {}
        with tempfile.TemporaryDirectory() as tmp:
            for mapper in MAPPERS:
                out = os.path.join(tmp, mapper + ".exr")
                run = subprocess.run([sys.executable, os.path.join(TOOLS, "vtk_render.py"), self.SPEC, "-o", out,
                                      "--mapper", mapper], capture_output=True, text=True)
                self.assertEqual(run.returncode, 0, run.stderr)
                rgba, attrs = read_exr(out)
                spec = json.loads(attrs["vkvr.spec"])
                settings = json.loads(attrs["vkvr.renderer"])
                self.assertEqual(spec["image"]["width"], rgba.shape[1])
                self.assertEqual(settings["mapper"], mapper)
                self.assertEqual(settings["vtk_version"], vtk.vtkVersion.GetVTKVersion())
                self.assertEqual(settings["tets"], 12936)
                images[mapper] = rgba[:, :, :3]
        lit = images["raycast"].max(axis=-1) > 0.02
        self.assertGreater(lit.mean(), 0.1, "SPX covers a good part of the picture")
        for mapper in ("projected", "zsweep"):
            diff = np.abs(images[mapper] - images["raycast"])[lit].mean()
            self.assertLess(diff, 0.05, "%s vs raycast: mean |difference| %.4f" % (mapper, diff))

    def test_vtk_time_prints_one_json_line_per_frame(self):
        run = subprocess.run([sys.executable, os.path.join(TOOLS, "vtk_time.py"), self.SPEC, "--mapper",
                              "projected", "--repeat", "3"], capture_output=True, text=True)
        self.assertEqual(run.returncode, 0, run.stderr)
        lines = [json.loads(line) for line in run.stdout.splitlines()]
        self.assertEqual([r["frame"] for r in lines], [0, 1, 2])
        self.assertTrue(all(r["seconds"] > 0 and r["tets"] == 12936 for r in lines))


if __name__ == "__main__":
    unittest.main()
