"""vkvr.Spec: load, validate (SpecError with the JSON pointer), resolve, to and from dict."""
import json

import numpy as np
import pytest

import vkvr
from conftest import SPX


def test_load_resolves_every_default_and_round_trips_through_a_dict():
    spec = vkvr.Spec.load(SPX)
    d = spec.to_dict()
    assert d["image"] == {**d["image"], "width": 256, "height": 256, "sample": "center", "samples_per_pixel": 1}
    assert d["renderer"]["method"] == "exact"  # a default made explicit
    assert d["dataset"]["grids"][0]["path"].endswith("/data/spx/spx.vtk")  # absolute
    again = vkvr.Spec.from_dict(d)
    assert again == spec
    assert again.to_json() == spec.to_json()
    assert (spec.width, spec.height, spec.method) == (256, 256, "exact")


def test_from_dict_resolves_relative_paths_against_base_dir():
    doc = json.loads(SPX.read_text())
    spec = vkvr.Spec.from_dict(doc, base_dir=str(SPX.parent))
    assert spec == vkvr.Spec.load(SPX)
    with pytest.raises(vkvr.SpecError) as e:
        vkvr.Spec.from_dict(doc, base_dir="/nonexistent")
    assert e.value.pointer == "/dataset/grids/0/path"
    assert vkvr.Spec.from_dict(doc, base_dir="/nonexistent", check_files=False).width == 256


@pytest.mark.parametrize("change, pointer, words", [
    (lambda d: d["view"].update(up=[0, 1]), "/view/up", "array of 3 numbers"),
    (lambda d: d["view"].update(upp=[0, 1, 0]), "/view/upp", "unknown key"),
    (lambda d: d["transfer_function"]["points"][2].update(extinction=float("nan")),
     "/transfer_function/points/2/extinction", "finite"),
    (lambda d: d["image"].update(width=0), "/image/width", ">= 1"),
    (lambda d: d["image"].update(width=object()), "/image/width", "object"),
])
def test_errors_name_the_json_pointer(change, pointer, words):
    doc = json.loads(SPX.read_text())
    change(doc)
    with pytest.raises(vkvr.SpecError) as e:
        vkvr.Spec.from_dict(doc, base_dir=str(SPX.parent))
    assert e.value.pointer == pointer
    assert words in str(e.value)
    assert isinstance(e.value, vkvr.InputError) and isinstance(e.value, ValueError)


def test_numpy_numbers_are_json_numbers():
    doc = json.loads(SPX.read_text())
    doc["image"]["width"] = np.int64(32)
    doc["view"]["near"] = np.float32(7.25)
    spec = vkvr.Spec.from_dict(doc, base_dir=str(SPX.parent))
    assert spec.width == 32 and spec.to_dict()["view"]["near"] == 7.25


def test_invalid_json_file_names_line_and_column(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"spec_version": 1,\n  "view": {,}}\n')
    with pytest.raises(vkvr.SpecError) as e:
        vkvr.Spec.load(bad)
    assert e.value.file == str(bad)
    assert e.value.where.startswith("line 2, column")
    assert e.value.pointer is None
