"""vkvr.compare: the harness's classification with numpy arrays in and out,
equal to `harness compare --json`."""
import json
import os

import numpy as np
import pytest

import vkvr
from conftest import SPX, run_cli, smooth_benchmark


def harness_json(tmp_path, a, b, *extra):
    out = tmp_path / "cli.json"
    r = run_cli(os.environ["VKVR_HARNESS_CLI"], "compare", a, b, "--json", out, *extra)
    assert r.returncode in (0, 1), r.stderr
    return json.loads(out.read_text()), r.returncode


def test_metrics_equal_the_command_line_json_with_the_spec(tmp_path, spx_files):
    test, benchmark = spx_files
    c = vkvr.compare(test, benchmark, spec=SPX)
    expected, _ = harness_json(tmp_path, test, benchmark, "--spec", SPX)
    assert c.to_dict() == expected
    assert c.channels.combined.structured.alignment.label == expected["channels"]["combined"]["structured"]["alignment"]["label"]
    # Every key is an attribute too.
    assert c.nonbackground_pixels == expected["nonbackground_pixels"]
    assert c.color.delta_e.max == expected["color"]["delta_e"]["max"]
    assert c.channels["R"].noise.M_noise == expected["channels"]["R"]["noise"]["M_noise"]
    assert c.channels.G.structured.blobs[0].count == expected["channels"]["G"]["structured"]["blobs"][0]["count"]


def test_images_are_the_decomposition_of_d(spx_files, spx_exact, spx_pt_unsorted):
    c = vkvr.compare(*spx_files)
    a, b = spx_pt_unsorted.view(np.ndarray), spx_exact.view(np.ndarray)
    assert c.D.shape == c.NF.shape == c.X.shape == c.SD.shape == a.shape and c.D.dtype == np.float32
    assert np.array_equal(c.D[..., :3], a[..., :3] - b[..., :3])
    assert np.array_equal(c.X, c.D - c.NF)
    mask = c.mask
    assert mask.dtype == bool and mask.sum() == c.nonbackground_pixels
    assert np.array_equal(mask, np.any(a[..., :3] != 0, axis=2) | np.any(b[..., :3] != 0, axis=2))
    for k, name in enumerate(vkvr.CHANNELS):
        bias = np.float32(c.channels[name].bias.M_bias)
        assert np.array_equal(c.SD[..., k], np.where(mask, c.NF[..., k] - bias, 0)), name
    assert np.abs(c.SD[..., 3]).sum() == pytest.approx(c.channels.combined.structured.M_struc, rel=1e-6)


def test_arrays_in_every_documented_type_match_files(tmp_path):
    b = smooth_benchmark(48, 40)
    a = np.where(b > 0, b + np.float32(0.03125), 0).astype(np.float32)
    c = vkvr.compare(np.dstack([a] * 3), np.dstack([b] * 3))
    for name in vkvr.CHANNELS:
        assert c.channels[name].dominant == "bias"
        assert c.channels[name].bias.M_bias == pytest.approx(0.03125, abs=1e-6)
    # uint8 is read as /255 and uint16 as /65535, grey as R = G = B, float64 rounded to float32.
    b8 = np.round(b * 255).astype(np.uint8)
    a8 = np.where(b8 > 0, b8 + 8, 0).astype(np.uint8)
    scaled = vkvr.compare(np.dstack([a8 / np.float32(255)] * 3), np.dstack([b8 / np.float32(255)] * 3))
    assert vkvr.compare(a8, b8).channels == scaled.channels
    assert vkvr.compare(a8.astype(np.uint16) * 257, b8.astype(np.uint16) * 257).channels == scaled.channels
    assert vkvr.compare(a.astype(np.float64), b.astype(np.float64)).channels == c.channels


def test_gates_are_the_command_lines(tmp_path, spx_files):
    test, benchmark = spx_files
    c = vkvr.compare(test, benchmark)
    struc = c.channels.combined.structured.M_struc
    loose = c.check({"structured.M_struc": 1e9, "color.delta_e.max": 1e9})
    assert loose and loose.passed and len(loose.gates) == 5  # four channels, one top-level key
    tight = c.check({"structured.M_struc": struc / 2})
    assert not tight
    exceeded = {g.path for g in tight.gates if g.exceeded}
    assert "channels.combined.structured.M_struc" in exceeded
    _, status = harness_json(tmp_path, test, benchmark, "--max", f"structured.M_struc={struc / 2}")
    assert status == 1
    with pytest.raises(vkvr.InputError, match="no numeric key"):
        c.check({"structured.nothing": 1})


def test_input_errors_name_the_array_and_the_pixel():
    b = np.zeros((8, 8, 3), np.float32)
    a = b.copy()
    a[2, 5, 1] = np.nan
    with pytest.raises(vkvr.InputError) as e:
        vkvr.compare(a, b)
    assert e.value.file == "<array a>" and e.value.where == "pixel (5, 2) channel G"
    with pytest.raises(vkvr.InputError, match="8x8"):
        vkvr.compare(np.zeros((8, 9, 3), np.float32), b)
    with pytest.raises(vkvr.InputError, match="shape"):
        vkvr.compare(np.zeros((8, 8, 5), np.float32), b)
    with pytest.raises(vkvr.InputError, match="plus4"):
        vkvr.compare(b, b, filters="median:plus4")


def test_report_writes_the_interactive_page(tmp_path, spx_files):
    page = vkvr.compare(*spx_files, spec=SPX).report(tmp_path / "report")
    assert page == tmp_path / "report" / "index.html"
    html = page.read_text()
    assert 'id="vkvr-viewer"' in html and "mesh edges" in html
    assert json.loads((tmp_path / "report" / "result.json").read_text())["width"] == 64
