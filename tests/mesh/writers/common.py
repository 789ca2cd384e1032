"""Shared by the writer scripts of the lattice reader tests (tests/mesh/*_test.cpp
run them with the test venv's python, VKVR_TEST_PYTHON; scripts/setup.sh makes it).

Each script writes its files into OUTDIR and OUTDIR/manifest.json: per file its
path, dimensions, the samples as the writer was given them (i fastest) and the
file-space position of every sample computed from what the writer was told or,
where the writer's library computes it (nibabel's affine, VTK's GetPoint), by
that library. The C++ test reads each file with vkvr and compares.
"""
import json
import os
import sys

import numpy as np

# Every scalar type the readers take, as numpy names.
TYPES = ["int8", "uint8", "int16", "uint16", "int32", "uint32", "int64", "uint64", "float32", "float64"]


def require(module_names, script):
    """Imports the writer packages, or exits 3 with a message the test shows."""
    modules = []
    for name in module_names:
        try:
            modules.append(__import__(name))
        except ImportError as e:
            sys.stderr.write(f"{script}: cannot import {name} ({e}); the test venv lacks it: run "
                             f"'bash scripts/setup.sh' (it installs scripts/test-requirements.txt)\n")
            sys.exit(3)
    return modules


def samples(dtype, shape, seed=0, magnitude=None):
    """Deterministic samples of dtype and shape: the type's extremes (or
    +-magnitude), zero, and a spread of values (floats with fractions)."""
    n = int(np.prod(shape))
    dt = np.dtype(dtype)
    if dt.kind in "iu":
        info = np.iinfo(dt)
        lo, hi = int(info.min), int(info.max)
        if magnitude is not None:
            lo, hi = max(lo, -magnitude), min(hi, magnitude)
        values = [lo, hi, 0, 1, hi // 3]
        span = hi - lo + 1
        while len(values) < n:
            k = len(values) + seed
            values.append(lo + (k * 2654435761 + 12345) % span)
        flat = np.array(values[:n], dtype=object).astype(dt)
    else:
        fixed = [-1.5, 0.1, 3.25e-5, -0.0, 1e30, -2.5e-3]
        flat = np.array([fixed[k] if k < len(fixed) else (k + seed) * 0.37 - 4.0 for k in range(n)], dtype=dt)
    return flat.reshape(shape, order="F")


def flat_list(array):
    """The array i fastest, as Python numbers (exact in JSON)."""
    return [v.item() for v in np.asarray(array).flatten(order="F")]


def positions(origin, steps, shape):
    """origin + i * steps[0] + j * steps[1] + k * steps[2], i fastest."""
    origin = np.asarray(origin, dtype=np.float64)
    steps = np.asarray(steps, dtype=np.float64)
    out = []
    for k in range(shape[2]):
        for j in range(shape[1]):
            for i in range(shape[0]):
                out.append((origin + i * steps[0] + j * steps[1] + k * steps[2]).tolist())
    return out


def write_manifest(outdir, entries, **extra):
    with open(os.path.join(outdir, "manifest.json"), "w") as f:
        json.dump(dict(files=entries, **extra), f)
