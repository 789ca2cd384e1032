"""A volume on black, the usual volume-rendering picture, breaks NVIDIA FLIP's
HDR mode and not vkvr's metrics.

HDR-FLIP picks its exposure range from the reference's luminance: the
longest exposure is log2(x / median luminance). With more than half the
pixels black background the median is 0, so the range runs to some 24 stops
and HDR-FLIP judges the picture at a gain of millions, where a background
residue a millionth of the signal (floating-point dust, invisible at any
display setting) saturates into maximal error. vkvr compares the
non-background pixels with their own values: the residue measures as what
it is, and a real, visible change of the volume ranks far above it.
"""
import flip_evaluator as flip
import numpy as np
import pytest

import vkvr
from conftest import smooth_benchmark


def pictures():
    grey = smooth_benchmark(96, 96)  # an elliptical volume covering about 45 % of the picture, on black
    reference = np.dstack([grey] * 3)
    volume = grey > 0
    rng = np.random.default_rng(7)
    residue = reference.copy()
    residue[~volume] = np.abs(rng.normal(0, 1e-6, size=(int((~volume).sum()), 3))).astype(np.float32)
    brighter = reference.copy()
    brighter[volume] += np.float32(0.02)
    return reference, residue, brighter, volume


def test_hdr_flip_ranks_invisible_background_residue_above_a_visible_change():
    reference, residue, brighter, volume = pictures()
    assert np.median(reference @ np.float32([0.2126, 0.7152, 0.0722])) == 0
    _, flip_residue, params = flip.evaluate(reference, residue, "HDR")
    _, flip_brighter, _ = flip.evaluate(reference, brighter, "HDR")
    assert params["stopExposure"] - params["startExposure"] > 20  # stops: the zero median's exposure range
    assert flip_residue > 5 * flip_brighter  # invisible dust judged far worse than a 0.02 brightening


def test_vkvr_measures_the_residue_as_dust_and_the_change_as_a_bias():
    reference, residue, brighter, volume = pictures()
    dust = vkvr.compare(residue, reference)
    change = vkvr.compare(brighter, reference)
    for c in (dust, change):
        assert np.isfinite([c.channels.combined.aggregate.rms, c.channels.combined.structured.M_struc]).all()
    assert dust.channels.combined.aggregate.max < 1e-5
    assert change.channels.combined.bias.M_bias == pytest.approx(0.02, abs=1e-6)
    assert change.channels.combined.dominant == "bias"
    assert change.channels.combined.aggregate.rms > 1000 * dust.channels.combined.aggregate.rms
    # Background taken as what is within a tolerance of it, the residue drops out entirely.
    assert vkvr.compare(residue, reference, background_tolerance=1e-4).nonbackground_pixels == int(volume.sum())
