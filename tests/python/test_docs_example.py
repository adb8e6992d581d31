"""docs/python.md's example runs as written (on a synthetic PGM), and the package metadata."""
import os
import re
import shutil

import numpy as np

import qiwarp
from qiwarp_test_data import smooth

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")


def test_docs_example_undistorts_a_pgm(tmp_path, monkeypatch):
    with open(os.path.join(ROOT, "docs", "python.md")) as f:
        doc = f.read()
    example = doc[doc.index("## Example"):]
    code = re.search(r"```python\n(.*?)```", example, re.S).group(1)
    os.makedirs(tmp_path / "tests" / "data" / "calib")
    shutil.copy(os.path.join(ROOT, "tests", "data", "calib", "pinhole5_512.yml"), tmp_path / "tests" / "data" / "calib")
    img = smooth(512, 512, 1, np.uint8)[..., 0]
    with open(tmp_path / "camera.pgm", "wb") as f:
        f.write(b"P5\n# a comment\n512 512\n255\n" + img.tobytes())
    monkeypatch.chdir(tmp_path)
    scope = {}
    exec(compile(code, "docs/python.md", "exec"), scope)
    assert np.array_equal(scope["img"], img)  # the example's PGM reader
    out = np.load(tmp_path / "undistorted.npy")
    assert out.shape == (512, 512) and out.dtype == np.uint8
    assert np.array_equal(scope["buf"], out)  # Resampler.process == remap
    # The principal point (255.5, 255.5) stays; away from it barrel undistortion moves content.
    assert np.abs(out[255:257, 255:257].astype(int) - img[255:257, 255:257]).max() <= 1
    assert np.abs(out.astype(int) - img).max() > 10


def test_version_is_the_projects():
    with open(os.path.join(ROOT, "CMakeLists.txt")) as f:
        version = re.search(r"project\(qiwarp VERSION ([0-9.]+)", f.read()).group(1)
    assert qiwarp.__version__ == version
    for name in qiwarp.__all__:
        assert hasattr(qiwarp, name), name
