"""vkvr: is this volume-rendered picture right?

The generation specification, the exact CPU integrator and the Vulkan
projected-tetrahedra renderer, and the harness's difference classification of
Williams & Uselton (1996) -- noise, bias and structured difference over the
non-background pixels, blobs, alignment -- from Python::

    import vkvr
    benchmark = vkvr.render("specs/spx.json", method="exact")
    test = vkvr.render("specs/spx.json", method="pt", approx={"sort": "none"})
    c = vkvr.compare(test, benchmark, spec="specs/spx.json")
    c.channels.combined.dominant, c.channels.combined.structured.M_struc
    c.SD[..., 3]          # the combined channel's structured difference
    c.report("report")    # the interactive HTML report
    assert c.check({"structured.M_struc": 50})

Every call releases the GIL while it works and may run from any thread.
"""

from __future__ import annotations

import json
import os
import pathlib
from typing import Any, Iterator, Mapping, NamedTuple, Optional, Sequence, Union

import numpy as np

from ._errors import InputError, SpecError
from . import _core
from ._core import Spec

__all__ = [
    "CHANNELS", "Check", "Comparison", "Gate", "Image", "InputError", "Result", "Spec", "SpecError",
    "compare", "read_exr", "render", "write_exr",
]
__version__ = "0.1.0"

#: The harness's channels, in the order of the last axis of Comparison.D, NF, X and SD.
CHANNELS = _core.CHANNELS

PathLike = Union[str, "os.PathLike[str]"]
SpecLike = Union[Spec, Mapping[str, Any], PathLike]


class Image(np.ndarray):
    """An H x W x 4 float32 RGBA image (row 0 the top row) with the string
    attributes of its EXR header.

    vkvr.render and vkvr.read_exr return one; vkvr.write_exr writes its
    attributes back, and vkvr.compare reads its spec for the parameter
    differences. Slices stay Images (views of the same pixels, same
    attributes); arithmetic gives a plain ndarray, since the header no longer
    describes the result.
    """

    attributes: dict

    def __new__(cls, pixels: Any, attributes: Optional[Mapping[str, str]] = None) -> "Image":
        image = np.asarray(pixels, dtype=np.float32).view(cls)
        image.attributes = dict(attributes or {})
        return image

    def __array_finalize__(self, obj: Any) -> None:
        self.attributes = dict(getattr(obj, "attributes", {}))

    def __array_wrap__(self, array: Any, context: Any = None, return_scalar: bool = False) -> Any:
        out = np.asarray(array)
        return out[()] if out.ndim == 0 else out

    @property
    def spec(self) -> Optional[Spec]:
        """The resolved spec the image was made with (its vkvr.spec attribute), or None."""
        text = self.attributes.get("vkvr.spec")
        if text is None:
            return None
        try:
            doc = json.loads(text)
        except ValueError as e:
            raise SpecError(f"vkvr.spec attribute: not JSON: {e}", "vkvr.spec", "", str(e)) from None
        return Spec.from_dict(doc, source="vkvr.spec attribute", check_files=False)

    @property
    def renderer(self) -> Optional[dict]:
        """The renderer's settings (its vkvr.renderer attribute) as a dict, or None."""
        text = self.attributes.get("vkvr.renderer")
        return None if text is None else json.loads(text)


def _spec(spec: SpecLike) -> Spec:
    if isinstance(spec, Spec):
        return spec
    if isinstance(spec, Mapping):
        return Spec.from_dict(dict(spec))
    if isinstance(spec, (str, os.PathLike)):
        return Spec.load(spec)
    raise TypeError(f"spec: expected a vkvr.Spec, a dict or a path, got {type(spec).__name__}")


def _rgba(pixels: Any, name: str) -> np.ndarray:
    """H x W (grey), H x W x 3 or H x W x 4 as contiguous float32 RGBA."""
    a = np.asarray(pixels)
    if a.dtype == np.uint8:
        a = a.astype(np.float32) / np.float32(255)
    elif a.dtype == np.uint16:
        a = a.astype(np.float32) / np.float32(65535)
    elif a.dtype in (np.float32, np.float64):
        a = a.astype(np.float32, copy=False)
    else:
        raise InputError(f"{name}: unsupported dtype {a.dtype} (expected float32, float64, uint8 or uint16)",
                         name, "dtype", "expected float32, float64, uint8 or uint16")
    if a.ndim == 2:
        a = np.repeat(a[:, :, None], 3, axis=2)
    if a.ndim != 3 or a.shape[2] not in (3, 4) or a.shape[0] < 1 or a.shape[1] < 1:
        raise InputError(f"{name}: shape {a.shape} (expected H x W, H x W x 3 or H x W x 4)",
                         name, "shape", "expected H x W, H x W x 3 or H x W x 4")
    if a.shape[2] == 3:
        a = np.concatenate([a, np.ones(a.shape[:2] + (1,), np.float32)], axis=2)
    return np.ascontiguousarray(a)


def _loaded(image: Any, name: str) -> "_core.LoadedImage":
    if isinstance(image, (str, os.PathLike)):
        return _core.load_image(os.fspath(image))
    attributes = image.attributes if isinstance(image, Image) else {}
    return _core.image_from_pixels(_rgba(image, name), f"<array {name}>", attributes)


def read_exr(path: PathLike) -> Image:
    """Reads an EXR: H x W x 4 float32 (a missing A reads as 1) with its string
    header attributes, the embedded vkvr.spec and vkvr.renderer among them.
    Raises InputError naming the file for a missing, truncated or malformed one."""
    pixels, attributes = _core.read_exr(os.fspath(path))
    return Image(pixels, attributes)


def write_exr(path: PathLike, image: Any, attributes: Optional[Mapping[str, str]] = None, *,
              spec: Optional[SpecLike] = None) -> None:
    """Writes RGBA float32 EXR atomically (a temporary name, then a rename).

    image: H x W, H x W x 3 (A = 1) or H x W x 4; float32 as is, float64
    rounded to float32, uint8 / 255, uint16 / 65535. The header carries an
    Image's attributes, then ``attributes``, then ``spec`` (resolved) as
    vkvr.spec, each overriding the one before."""
    header = dict(image.attributes) if isinstance(image, Image) else {}
    header.update(attributes or {})
    if spec is not None:
        header["vkvr.spec"] = _spec(spec).to_json()
    _core.write_exr(os.fspath(path), _rgba(image, os.fspath(path)), {str(k): str(v) for k, v in header.items()})


def render(spec: SpecLike, method: Optional[str] = None, approx: Optional[Mapping[str, Any]] = None,
           width: Optional[int] = None, height: Optional[int] = None, *, device: str = "", threads: Optional[int] = None,
           progress: bool = False) -> Image:
    """Renders a generation spec as ``vkvr render`` does.

    spec: a vkvr.Spec, a dict of the spec format or a spec file's path.
    method: a renderer by name ("exact", "pt", and any the library adds);
        None takes the spec's renderer.method.
    approx: projected-tetrahedra settings overriding the spec's
        renderer.approximations key by key, e.g. {"integration": "psi:16"}.
    width, height: override image.width / image.height (the view is kept).
    device: the Vulkan device for "pt" ("" = the first usable; see `vkvr devices`).
    threads: worker threads of "exact" (None = all cores); the image does not depend on it.
        An option the method does not take (approx or device with "exact",
        threads with "pt") raises InputError naming it, as `vkvr render` does.

    Returns the H x W x 4 float32 image; its ``spec`` is the resolved spec
    with the overrides, its ``attributes`` the header `vkvr render` writes.
    """
    settings = {str(k): (str(v).lower() if isinstance(v, bool) else str(v)) for k, v in (approx or {}).items()}
    pixels, attributes = _core.render(_spec(spec), method or "", settings, width, height, device, threads, progress)
    return Image(pixels, attributes)


class Result(Mapping):
    """A part of the comparison's JSON, read as attributes or as a mapping:
    ``c.channels.R.noise.M_noise`` is ``c.to_dict()["channels"]["R"]["noise"]["M_noise"]``."""

    def __init__(self, data: Mapping[str, Any]):
        self._data = data

    @staticmethod
    def _wrap(value: Any) -> Any:
        if isinstance(value, dict):
            return Result(value)
        if isinstance(value, list):
            return [Result._wrap(v) for v in value]
        return value

    def __getattr__(self, name: str) -> Any:
        try:
            return Result._wrap(self._data[name])
        except KeyError:
            raise AttributeError(f"no key {name!r} here (keys: {', '.join(self._data)})") from None

    def __getitem__(self, key: str) -> Any:
        return Result._wrap(self._data[key])

    def __iter__(self) -> Iterator[str]:
        return iter(self._data)

    def __len__(self) -> int:
        return len(self._data)

    def __dir__(self) -> list:
        return list(self._data)

    def __repr__(self) -> str:
        return f"Result({self._data!r})"


class Gate(NamedTuple):
    """One checked value: the full dotted path, its value, the limit, and whether it exceeds it."""
    path: str
    value: float
    limit: float
    exceeded: bool


class Check(NamedTuple):
    """The outcome of Comparison.check: true when every gate holds."""
    gates: list

    @property
    def passed(self) -> bool:
        return not any(g.exceeded for g in self.gates)

    def __bool__(self) -> bool:
        return self.passed


class Comparison:
    """The harness's classification of A (under test) against B (the benchmark).

    Every key of ``harness compare --json`` is an attribute (``c.width``,
    ``c.nonbackground_pixels``, ``c.channels.combined.bias.M_bias``,
    ``c.color.delta_e.max``, ...) and ``to_dict()`` is that JSON exactly.
    D, NF, X and SD are H x W x 4 float32 arrays whose last axis is
    vkvr.CHANNELS (R, G, B, combined); mask is True on non-background pixels.
    """

    def __init__(self, native: "_core.NativeComparison"):
        self._native = native
        self._json = json.loads(native.json())
        self._images: dict = {}

    def to_dict(self) -> dict:
        """The comparison as the JSON of ``harness compare --json`` (a fresh copy)."""
        return json.loads(self._native.json())

    def __getattr__(self, name: str) -> Any:
        if name.startswith("_"):
            raise AttributeError(name)
        try:
            return Result._wrap(self._json[name])
        except KeyError:
            raise AttributeError(f"Comparison has no {name!r} (keys: {', '.join(self._json)})") from None

    def __dir__(self) -> list:
        return sorted(set(super().__dir__()) | set(self._json))

    def _image(self, name: str) -> np.ndarray:
        if name not in self._images:
            image = self._native.image(name)
            image.flags.writeable = False
            self._images[name] = image
        return self._images[name]

    @property
    def D(self) -> np.ndarray:
        """diff(A, B) = A - B."""
        return self._image("D")

    @property
    def NF(self) -> np.ndarray:
        """The noise-filtered difference: the filter cascade applied to D."""
        return self._image("NF")

    @property
    def X(self) -> np.ndarray:
        """The noise image D - NF."""
        return self._image("X")

    @property
    def SD(self) -> np.ndarray:
        """The structured difference NF - M_bias on non-background pixels (0 elsewhere)."""
        return self._image("SD")

    @property
    def mask(self) -> np.ndarray:
        """H x W bool: True where the pixel is non-background (counts in the metrics)."""
        return self._native.mask()

    def report(self, directory: PathLike) -> pathlib.Path:
        """Writes the HTML report folder (as ``--report``; replaced atomically); returns its index.html."""
        self._native.report(os.fspath(directory))
        return pathlib.Path(directory) / "index.html"

    def check(self, limits: Mapping[str, float]) -> Check:
        """The ``--max KEY=VALUE`` gates: a key naming a number from the top
        (``color.delta_e.max``) is checked as is, any other under every channel
        (``structured.M_struc``); a gate holds when the value is <= its limit.
        Raises InputError for a key that names no number."""
        gates = self._native.check([(str(k), float(v)) for k, v in limits.items()])
        return Check([Gate(*g) for g in gates])

    def __repr__(self) -> str:
        c = self._json["channels"]["combined"]
        return (f"<vkvr.Comparison {self._json['image_a']} vs {self._json['image_b']}: "
                f"{self._json['nonbackground_pixels']} non-background pixels, combined dominant {c['dominant']}>")


def compare(a: Any, b: Any, spec: Optional[SpecLike] = None, *, filters: Optional[str] = None,
            thresholds: Optional[Sequence[float]] = None, min_blob_pixels: int = 5,
            background_tolerance: float = 0.0) -> Comparison:
    """Classifies diff(a, b) as ``harness compare a b`` does (docs/harness.md).

    a, b: image files (EXR, PNG, TIFF) or arrays: H x W (grey), H x W x 3 or
        H x W x 4; float32 as is, float64 rounded to float32, uint8 / 255,
        uint16 / 65535. b is the benchmark. An Image's attributes take part in
        the parameter differences (spec_diff).
    spec: the benchmark's spec (a vkvr.Spec, dict or path): its background
        defines the background pixels (default black), and its meshes and
        camera give the alignment classification.
    filters, thresholds, min_blob_pixels, background_tolerance: as the
        command's --filters, --thresholds, --min-blob-pixels, --background-tolerance.
    """
    native = _core.compare(_loaded(a, "a"), _loaded(b, "b"), None if spec is None else _spec(spec), filters,
                           None if thresholds is None else [float(t) for t in thresholds], int(min_blob_pixels),
                           float(background_tolerance))
    return Comparison(native)
