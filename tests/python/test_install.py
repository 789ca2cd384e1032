"""The tests import vkvr as installed (pip install ./python into ctest's venv), not the source tree."""
import importlib.metadata
import pathlib
import sys

import vkvr


def test_the_package_comes_from_the_venv_site_packages():
    location = pathlib.Path(vkvr.__file__).resolve()
    assert pathlib.Path(sys.prefix).resolve() in location.parents
    assert "site-packages" in location.parts
    assert importlib.metadata.version("vkvr") == vkvr.__version__


def test_type_stubs_and_marker_are_installed():
    package = pathlib.Path(vkvr.__file__).parent
    assert (package / "py.typed").is_file()
    stubs = (package / "_core.pyi").read_text()
    for name in ("class Spec", "def render", "def compare", "def read_exr", "def write_exr"):
        assert name in stubs


def test_public_functions_have_docstrings():
    for name in vkvr.__all__:
        obj = getattr(vkvr, name)
        if callable(obj) and not isinstance(obj, tuple):
            assert obj.__doc__ and len(obj.__doc__) > 20, name
