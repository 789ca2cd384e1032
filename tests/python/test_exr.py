"""vkvr.read_exr / vkvr.write_exr: float32 RGBA, bit for bit, with the embedded spec."""
import numpy as np
import pytest

import vkvr
from conftest import SPX


def test_round_trip_is_bit_exact_and_keeps_the_attributes(tmp_path):
    rng = np.random.default_rng(3)
    pixels = rng.normal(size=(7, 5, 4)).astype(np.float32)
    vkvr.write_exr(tmp_path / "a.exr", pixels, {"note": "hello"}, spec=SPX)
    image = vkvr.read_exr(tmp_path / "a.exr")
    assert isinstance(image, vkvr.Image) and image.dtype == np.float32 and image.shape == (7, 5, 4)
    assert np.array_equal(image.view(np.ndarray), pixels)
    assert image.attributes["note"] == "hello"
    assert image.spec == vkvr.Spec.load(SPX)
    # An Image carries its header along when written again.
    vkvr.write_exr(tmp_path / "b.exr", image)
    assert vkvr.read_exr(tmp_path / "b.exr").attributes == image.attributes


def test_rgb_and_integer_arrays_are_scaled_as_documented(tmp_path):
    rgb8 = np.array([[[0, 51, 255]]], np.uint8)
    vkvr.write_exr(tmp_path / "u8.exr", rgb8)
    assert vkvr.read_exr(tmp_path / "u8.exr").tolist() == [[[0.0, np.float32(0.2), 1.0, 1.0]]]
    grey16 = np.array([[65535, 0]], np.uint16)
    vkvr.write_exr(tmp_path / "u16.exr", grey16)
    assert vkvr.read_exr(tmp_path / "u16.exr")[0, :, :3].tolist() == [[1, 1, 1], [0, 0, 0]]


def test_arithmetic_on_an_image_drops_its_header():
    image = vkvr.Image(np.ones((2, 2, 4)), {"vkvr.spec": "{}"})
    assert isinstance(image[:, :1], vkvr.Image) and image[:, :1].attributes == image.attributes
    assert type(image * 2) is np.ndarray
    assert image.max() == 1.0 and type(image.max()) is np.float32


def test_bad_input_names_the_file_and_what_was_expected(tmp_path):
    with pytest.raises(vkvr.InputError, match="shape"):
        vkvr.write_exr(tmp_path / "x.exr", np.zeros((4, 4, 2), np.float32))
    with pytest.raises(vkvr.InputError, match="dtype"):
        vkvr.write_exr(tmp_path / "x.exr", np.zeros((4, 4, 3), np.int32))
    vkvr.write_exr(tmp_path / "whole.exr", np.zeros((16, 16, 4), np.float32))
    data = (tmp_path / "whole.exr").read_bytes()
    (tmp_path / "cut.exr").write_bytes(data[: len(data) // 2])
    with pytest.raises(vkvr.InputError) as e:
        vkvr.read_exr(tmp_path / "cut.exr")
    assert e.value.file == str(tmp_path / "cut.exr")
    with pytest.raises(vkvr.InputError, match="absent.exr"):
        vkvr.read_exr(tmp_path / "absent.exr")
