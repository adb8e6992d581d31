"""qiwarp.remap on the real-time engine against rt_resample's double reference path (values) and
against cv2.remap (geometry: the coordinate convention), every dtype and shape."""
import json
import os
import subprocess

import numpy as np
import pytest

import cv2
import qiwarp
from qiwarp_test_data import PEAK, affine_maps, smooth, textured

DTYPES = [np.uint8, np.uint16, np.float32]
SHAPES = [(), (1,), (3,), (4,)]  # channel axis: none, HxWx1, HxWx3, HxWx4
BORDERS = ["half-symmetric", "whole-symmetric", "clamp", "constant"]


def expected(ref, dtype):
    """The reference's float64 result as the engine must deliver it: integers rounded and saturated."""
    if dtype == np.float32:
        return ref
    return np.clip(np.round(ref), 0, PEAK[dtype])


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("shape", SHAPES)
def test_every_dtype_and_shape_matches_the_reference(dtype, shape):
    h, w, oh, ow = 40, 64, 46, 58
    channels = shape[0] if shape else 1
    src = textured(h, w, channels, dtype, seed=3)
    if not shape:
        src = src[..., 0]
    mx, my = affine_maps(oh, ow, h, w)
    out = qiwarp.remap(src, mx, my)
    assert out.dtype == dtype
    assert out.shape == (oh, ow) + shape
    assert out.flags.c_contiguous
    ref = qiwarp._reference_remap(src, mx, my)
    assert ref.shape == out.shape
    err = np.abs(out.astype(np.float64) - expected(ref, dtype)).max()
    if dtype == np.float32:
        assert err <= 1e-4 * float(src.max() - src.min())
        assert out.min() < 0 and out.max() > 255  # neither clipped nor scaled
    else:
        assert err <= 1.0  # 1 LSB


@pytest.mark.parametrize("kernel", ["sacht-quadratic", "bspline3", "bspline5", "keys", "omoms3", "sacht-cubic"])
@pytest.mark.parametrize("border", BORDERS)
def test_kernels_and_borders_match_the_reference(kernel, border):
    h, w = 37, 51
    src = textured(h, w, 3, np.float32, seed=5)
    mx, my = affine_maps(41, 47, h, w, degrees=23.0, scale=0.8)
    mx[3, 5] = qiwarp.OUTSIDE  # far outside: the border rule, or the fill
    out = qiwarp.remap(src, mx, my, kernel=kernel, border=border, fill=-42.5)
    ref = qiwarp._reference_remap(src, mx, my, kernel=kernel, border=border, fill=-42.5)
    assert np.abs(out - ref).max() <= 1e-4 * float(src.max() - src.min())
    if border == "constant":
        assert np.all(out[3, 5] == -42.5)


def test_uint8_rounds_and_saturates():
    # A sharp step overshoots with an interpolating kernel: the engine must saturate, not wrap.
    src = np.zeros((32, 32), np.uint8)
    src[:, 16:] = 255
    mx, my = affine_maps(32, 32, 32, 32, degrees=0.0, scale=1.0, dx=0.5, dy=0.0)
    out = qiwarp.remap(src, mx, my, kernel="sacht-cubic")
    ref = qiwarp._reference_remap(src, mx, my, kernel="sacht-cubic")
    assert ref.max() > 255.5 and ref.min() < -0.5  # the exact result leaves the range...
    assert out.max() == 255 and out.min() == 0      # ...the output is clipped to it
    assert np.abs(out - np.clip(np.round(ref), 0, 255)).max() <= 1


def test_exact_positions_differ_from_quantized_by_little():
    # _reference_remap(quantize=False) is the exact-phase reference; the engine's 1/256-pixel phase
    # rounding costs well under 1 LSB on a smooth image.
    src = smooth(48, 64, 1, np.float32)[..., 0]
    mx, my = affine_maps(48, 64, 48, 64, degrees=5.0, scale=1.0)
    out = qiwarp.remap(src, mx, my)
    exact = qiwarp._reference_remap(src, mx, my, quantize=False)
    assert np.abs(out - exact).max() < 0.05


# --- geometry against cv2 ------------------------------------------------------------------------

def cv2_interior_error(a, b, margin):
    return np.abs(a.astype(np.float64) - b.astype(np.float64))[margin:-margin, margin:-margin].max()


@pytest.mark.parametrize("interp", [cv2.INTER_LINEAR, cv2.INTER_CUBIC])
@pytest.mark.parametrize("warp", ["translate", "rotate", "scale"])
def test_geometry_matches_cv2_remap(interp, warp):
    h, w = 120, 160
    src = smooth(h, w, 1, np.float32)[..., 0]
    if warp == "translate":
        mx, my = affine_maps(h, w, h, w, degrees=0.0, scale=1.0, dx=3.3, dy=-1.7)
    elif warp == "rotate":
        mx, my = affine_maps(h, w, h, w, degrees=17.0, scale=1.0, dx=0.0, dy=0.0)
    else:
        mx, my = affine_maps(h, w, h, w, degrees=0.0, scale=1.37, dx=0.25, dy=0.25)
    ours = qiwarp.remap(src, mx, my)
    theirs = cv2.remap(src, mx, my, interp, borderMode=cv2.BORDER_REFLECT)
    # Against the image's exact values our result is within 0.01 here; cv2's linear is within
    # 0.05 and its cubic (a = -0.75, only first-order exact) within 0.17, both with positions
    # rounded to 1/32 px. A half-pixel convention error would show as ~1.7.
    margin = 24
    assert cv2_interior_error(ours, theirs, margin) < 0.25
    # The same map shifted by half a pixel must NOT agree: the check can see a convention error.
    shifted = cv2.remap(src, mx + 0.5, my, interp, borderMode=cv2.BORDER_REFLECT)
    assert cv2_interior_error(ours, shifted, margin) > 0.5


@pytest.mark.parametrize("dtype", [np.uint8, np.uint16])
@pytest.mark.parametrize("channels", [1, 3, 4])
def test_integer_geometry_matches_cv2_within_one_lsb(dtype, channels):
    h, w = 96, 128
    src = smooth(h, w, channels, dtype)
    mx, my = affine_maps(h, w, h, w, degrees=9.0, scale=1.1, dx=0.4, dy=-0.3)
    ours = qiwarp.remap(src, mx, my, kernel="bspline3")
    theirs = cv2.remap(src, mx, my, cv2.INTER_CUBIC, borderMode=cv2.BORDER_REFLECT)
    if theirs.ndim == 2 and channels > 1:
        theirs = theirs[..., None]
    theirs = theirs.reshape(ours.shape)
    # 1 LSB of rounding, plus cv2's cubic error on this image (0.2 of an 8-bit LSB, see above).
    tol = 1.0 if dtype == np.uint8 else 1.0 + 0.3 * 257
    assert cv2_interior_error(ours, theirs, 20) <= tol


def test_undistortion_remap_matches_cv2():
    # The whole chain on a smooth image: our map and remap against cv2's map and remap.
    h, w = 240, 320
    K = np.array([[260.0, 0, 159.5], [0, 262.0, 119.5], [0, 0, 1]])
    D = np.array([-0.28, 0.09, 0.0007, -0.0005, -0.01])
    src = smooth(h, w, 1, np.float32, period=160.0)[..., 0]
    mx, my = qiwarp.undistort_rectify_map(K, D, (w, h))
    cx, cy = cv2.initUndistortRectifyMap(K, D, None, K, (w, h), cv2.CV_32FC1)
    ours = qiwarp.remap(src, mx, my, border="clamp")
    theirs = cv2.remap(src, cx, cy, cv2.INTER_CUBIC, borderMode=cv2.BORDER_REPLICATE)
    assert cv2_interior_error(ours, theirs, 30) < 0.25  # cv2's cubic error, as above
    # A map off by half a pixel would not agree.
    assert cv2_interior_error(ours, cv2.remap(src, cx, cy + 0.5, cv2.INTER_CUBIC), 30) > 0.5


# --- strides and copies ----------------------------------------------------------------------------

def views(dtype, channels):
    """Non-contiguous views of one image, each with the contiguous array it equals."""
    base = textured(50, 70, 4, dtype, seed=7)
    img = base[..., :channels] if channels > 1 else base[..., 0]
    out = {
        "every other pixel": img[::2, ::2],
        "transposed": img.transpose(1, 0, 2) if img.ndim == 3 else img.T,
        "fortran order": np.asfortranarray(img),
        "rows cropped (row stride only)": img[3:-3, 5:-5],
        "flipped rows (negative stride)": img[::-1],
    }
    if channels > 1:
        out["channel slice"] = base[..., 1:1 + channels] if channels < 4 else base[..., ::-1]
    return out


@pytest.mark.parametrize("dtype", DTYPES)
@pytest.mark.parametrize("channels", [1, 3, 4])
def test_non_contiguous_views_give_the_contiguous_result(dtype, channels):
    for name, v in views(dtype, channels).items():
        assert not (v.flags.c_contiguous and name != "rows cropped (row stride only)"), name
        mx, my = affine_maps(30, 34, v.shape[0], v.shape[1], degrees=4.0)
        got = qiwarp.remap(v, mx, my)
        want = qiwarp.remap(np.ascontiguousarray(v), mx, my)
        assert np.array_equal(got, want), name


def test_opencv_border_names_are_the_same_borders():
    src = textured(30, 40, 3, np.uint8)
    mx, my = affine_maps(30, 40, 30, 40, degrees=25.0, scale=0.8)
    for ours, cv in [("half-symmetric", "reflect"), ("whole-symmetric", "reflect101"), ("clamp", "replicate")]:
        assert np.array_equal(qiwarp.remap(src, mx, my, border=ours), qiwarp.remap(src, mx, my, border=cv))
    r = qiwarp.Resampler("bspline3", src.shape, np.uint8, mx, my, border="reflect101")
    assert r.border == "whole-symmetric"  # the canonical name


def test_hxwx1_equals_hxw():
    src = textured(33, 45, 1, np.uint8)
    mx, my = affine_maps(31, 40, 33, 45)
    a = qiwarp.remap(src, mx, my)
    b = qiwarp.remap(src[..., 0], mx, my)
    assert a.shape == (31, 40, 1) and b.shape == (31, 40)
    assert np.array_equal(a[..., 0], b)


def test_float64_maps_equal_float32_maps_when_exact():
    src = textured(30, 30, 3, np.uint16)
    mx, my = affine_maps(30, 30, 30, 30, dtype=np.float32)
    a = qiwarp.remap(src, mx, my)
    b = qiwarp.remap(src, mx.astype(np.float64), my.astype(np.float64))
    assert np.array_equal(a, b)
    # Non-contiguous maps are read through their strides.
    c = qiwarp.remap(src, np.asfortranarray(mx), my[:, :])
    assert np.array_equal(a, c)


# --- errors -----------------------------------------------------------------------------------------

def test_bad_input_raises_with_a_message():
    src = textured(20, 24, 3, np.uint8)
    mx, my = affine_maps(10, 12, 20, 24)
    with pytest.raises(TypeError, match="uint8, uint16 or float32"):
        qiwarp.remap(src.astype(np.float64), mx, my)
    with pytest.raises(TypeError, match="uint8, uint16 or float32"):
        qiwarp.remap(src.astype(np.int32), mx, my)
    with pytest.raises(TypeError, match="native byte order"):
        qiwarp.remap(src.astype(">u2"), mx, my)
    with pytest.raises(TypeError, match="numpy array"):
        qiwarp.remap(src.tolist(), mx, my)
    with pytest.raises(ValueError, match="1, 3 or 4 channels"):
        qiwarp.remap(src[..., :2], mx, my)
    with pytest.raises(ValueError, match=r"\(H, W\) or \(H, W, C\)"):
        qiwarp.remap(src[None], mx, my)
    with pytest.raises(ValueError, match="same shape"):
        qiwarp.remap(src, mx, my[:-1])
    with pytest.raises(ValueError, match=r"map_x must have shape \(H, W\)"):
        qiwarp.remap(src, mx[..., None], my)
    with pytest.raises(TypeError, match="float32 or float64"):
        qiwarp.remap(src, mx.astype(np.int32), my)
    bad = mx.copy()
    bad[4, 7] = np.nan
    with pytest.raises(ValueError, match=r"map_x\[4, 7\] is not finite"):
        qiwarp.remap(src, bad, my)
    bad = my.copy()
    bad[0, 1] = np.inf
    with pytest.raises(ValueError, match=r"map_y\[0, 1\] is not finite"):
        qiwarp.remap(src, mx, bad)
    bad = mx.copy()
    bad[2, 3] = 1e9
    with pytest.raises(ValueError, match=r"out-of-range map coordinate at output pixel \(3, 2\)"):
        qiwarp.remap(src, bad, my)
    with pytest.raises(ValueError, match="unknown kernel 'lanczos9'.*sacht-quadratic"):
        qiwarp.remap(src, mx, my, kernel="lanczos9")
    with pytest.raises(ValueError, match="unknown border 'wrap'; borders: .*half-symmetric"):
        qiwarp.remap(src, mx, my, border="wrap")
    with pytest.raises(ValueError, match="fill must be finite"):
        qiwarp.remap(src, mx, my, border="constant", fill=float("nan"))
    with pytest.raises(ValueError, match="1..32767"):
        qiwarp.remap(np.zeros((0, 5), np.uint8), mx, my)


# --- kernels, GIL ------------------------------------------------------------------------------------

def test_kernels_are_the_generated_ones():
    here = os.path.dirname(os.path.abspath(__file__))
    with open(os.path.join(here, "..", "..", "rt_resample", "generated", "qi_kernels.json")) as f:
        names = [k["name"] for k in json.load(f)["kernels"]]
    assert qiwarp.kernels() == names
    assert "sacht-quadratic" in names
    rt_warp = os.environ.get("QIWARP_RT_WARP")  # set by CTest when rt-warp is built
    if rt_warp:
        text = subprocess.run([rt_warp, "--list-kernels"], check=True, capture_output=True, text=True).stdout
        listed = [line.split()[0] for line in text.splitlines()[1:] if line.strip()]
        assert qiwarp.kernels() == listed
    for name in names:  # every name is accepted
        qiwarp.remap(np.zeros((4, 4), np.uint8), *affine_maps(2, 2, 4, 4), kernel=name)


def test_the_gil_is_released_while_the_engine_runs():
    import sys
    import threading
    import time

    # A long switch interval: while the main thread holds the GIL, the counting thread gets it only
    # if the main thread lets go (the interpreter would ask for it only after 10 s, and C code
    # holding it never answers), so a count that advances during remap() shows the GIL was released. The counter sleeps(0) each step,
    # which releases the GIL, so the main thread gets it back as soon as remap() returns.
    src = textured(1200, 1600, 1, np.float32)
    mx, my = affine_maps(1200, 1600, 1200, 1600, degrees=3.0)
    count = [0]
    stop = threading.Event()
    started = threading.Event()

    def counter():
        started.set()
        while not stop.is_set():
            count[0] += 1
            time.sleep(0)

    old = sys.getswitchinterval()
    sys.setswitchinterval(10.0)
    t = threading.Thread(target=counter)
    try:
        t.start()
        started.wait()
        advanced = False
        # Whether the counter runs during one call is the scheduler's choice (a loaded machine may
        # give its core to other processes for the whole call), so the test retries: with the GIL
        # held the count can never advance during a call, however many calls run (C code holding
        # the GIL is not preempted by the switch interval), so retrying cannot make a GIL-holding
        # remap pass, and 200 calls (a 1600x1200 warp each) without one scheduling of a runnable thread on a
        # 2-core machine do not happen. The loop ends at the first call that shows the release.
        for _ in range(200):
            before = count[0]
            qiwarp.remap(src, mx, my)
            if count[0] > before:
                advanced = True
                break
    finally:
        stop.set()
        t.join()
        sys.setswitchinterval(old)
    assert advanced
