"""vkvr.render: the library's renderers by name, as `vkvr render` runs them."""
import json
import os

import numpy as np
import pytest

import vkvr
from conftest import SIZE, SPX, run_cli


def test_exact_render_equals_the_command_line_bit_for_bit(tmp_path, spx_exact):
    out = tmp_path / "cli.exr"
    r = run_cli(os.environ["VKVR_CLI"], "render", SPX, "-o", out, "--method", "exact", "--width", SIZE,
                "--height", SIZE)
    assert r.returncode == 0, r.stderr
    cli = vkvr.read_exr(out)
    assert spx_exact.shape == (SIZE, SIZE, 4) and spx_exact.dtype == np.float32
    assert np.array_equal(cli.view(np.ndarray), spx_exact.view(np.ndarray))
    assert cli.attributes == spx_exact.attributes
    assert spx_exact.spec.width == SIZE and spx_exact.renderer["method"] == "exact"


def test_methods_are_passed_through_by_name(spx_exact, spx_pt_unsorted):
    # The all-exact projected tetrahedra agree with the exact integrator to
    # float rounding (docs/pt.md); sort=none does not.
    pt = vkvr.render(SPX, method="pt", width=SIZE, height=SIZE)
    assert pt.renderer["method"] == "pt"
    assert np.max(np.abs(pt - spx_exact)) < 1e-4
    assert np.max(np.abs(spx_pt_unsorted - spx_exact)) > 1e-2
    # The override is recorded in the resolved spec the image carries.
    assert spx_pt_unsorted.spec.approximations == {"sort": "none"}
    assert spx_pt_unsorted.spec.method == "pt"
    with pytest.raises(vkvr.InputError) as e:
        vkvr.render(SPX, method="no-such-method", width=SIZE, height=SIZE)
    assert "exact" in str(e.value) and "pt" in str(e.value) and e.value.where == "method"


def test_spec_may_be_a_dict_or_a_spec_and_size_overrides_keep_the_view():
    doc = vkvr.Spec.load(SPX).to_dict()
    doc["image"].update(width=24, height=16)
    from_dict = vkvr.render(doc, method="exact")
    assert from_dict.shape == (16, 24, 4)
    from_spec = vkvr.render(vkvr.Spec.from_dict(doc), method="exact", width=24, height=16)
    assert np.array_equal(from_dict.view(np.ndarray), from_spec.view(np.ndarray))


def test_bad_settings_are_input_errors_naming_them():
    with pytest.raises(vkvr.InputError) as e:
        vkvr.render(SPX, method="pt", approx={"integration": "psi:0"}, width=8, height=8)
    assert e.value.file == "approx" and e.value.where == "integration"
    with pytest.raises(vkvr.InputError, match="no-such-key"):
        vkvr.render(SPX, method="pt", approx={"no-such-key": "1"}, width=8, height=8)
    with pytest.raises(vkvr.InputError, match="--width/--height"):
        vkvr.render(SPX, width=0, height=8)
    with pytest.raises(TypeError):
        vkvr.render(42)
