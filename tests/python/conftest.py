"""Shared fixtures of the Python package's tests (python/), which run on the
package as installed into the venv of ctest's python.install fixture."""
import os
import pathlib
import subprocess

import numpy as np
import pytest

import vkvr

SOURCE = pathlib.Path(os.environ["VKVR_SOURCE_DIR"])
SPX = SOURCE / "specs" / "spx.json"
SIZE = 64  # small enough for every test to render in well under a second


def run_cli(*args):
    """A CLI (VKVR_CLI or VKVR_HARNESS_CLI first) with its exit status and output."""
    return subprocess.run([str(a) for a in args], capture_output=True, text=True)


@pytest.fixture(scope="session")
def spx_exact():
    return vkvr.render(SPX, method="exact", width=SIZE, height=SIZE)


@pytest.fixture(scope="session")
def spx_pt_unsorted():
    return vkvr.render(SPX, method="pt", approx={"sort": "none"}, width=SIZE, height=SIZE)


@pytest.fixture(scope="session")
def spx_files(tmp_path_factory, spx_exact, spx_pt_unsorted):
    """The two SPX renders written as EXRs: (test, benchmark)."""
    d = tmp_path_factory.mktemp("spx")
    vkvr.write_exr(d / "pt.exr", spx_pt_unsorted)
    vkvr.write_exr(d / "exact.exr", spx_exact)
    return d / "pt.exr", d / "exact.exr"


def smooth_benchmark(w, h):
    """A volume-like picture on black: an elliptical glow with gradients (values about 0.15 to 0.8)."""
    y, x = np.mgrid[0:h, 0:w].astype(np.float64)
    u, v = (x + 0.5 - 0.5 * w) / (0.42 * w), (y + 0.5 - 0.5 * h) / (0.36 * h)
    r2 = u * u + v * v
    core = np.exp(-4 * ((u - 0.3) ** 2 + (v + 0.2) ** 2))
    img = 0.15 + 0.45 * core + 0.2 * (1 - r2) * (0.5 + 0.5 * np.sin(3 * u))
    return np.where(r2 < 1, img, 0).astype(np.float32)
