"""python/examples/classify_blur.py runs on the installed package and says what it should."""
import os
import re
import subprocess
import sys

import matplotlib.image

from conftest import SOURCE


def test_the_example_classifies_noise_as_noise_and_blur_as_structured(tmp_path):
    script = SOURCE / "python" / "examples" / "classify_blur.py"
    r = subprocess.run([sys.executable, str(script), "--size", "64", "--out", str(tmp_path)], capture_output=True,
                       text=True, cwd=tmp_path, env={**os.environ, "MPLBACKEND": "Agg"})
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    assert re.match(r"noise: dominant noise \(noise 0\.\d\d, bias 0\.\d\d, structured 0\.\d\d\)", lines[0]), lines
    assert lines[1].startswith("blur: dominant structured"), lines
    assert lines[2] == f"wrote {tmp_path / 'classification.png'}"
    picture = matplotlib.image.imread(tmp_path / "classification.png")
    assert picture.shape[:2] == (544, 1200)
    assert picture[..., :3].std() > 0.05  # not blank
