"""qiwarp.Resampler: prepare once, process per frame; out= reuse; errors."""
import tracemalloc

import numpy as np
import pytest

import qiwarp
from qiwarp_test_data import affine_maps, textured


@pytest.mark.parametrize("dtype", [np.uint8, np.uint16, np.float32])
@pytest.mark.parametrize("shape", [(), (1,), (3,), (4,)])
def test_process_equals_remap_with_and_without_out(dtype, shape):
    h, w = 45, 61
    channels = shape[0] if shape else 1
    src = textured(h, w, channels, dtype, seed=11)
    if not shape:
        src = src[..., 0]
    mx, my = affine_maps(40, 52, h, w, degrees=-6.0)
    r = qiwarp.Resampler("bspline3", src.shape, dtype, mx, my, border="clamp", threads=2)
    assert r.src_shape == src.shape and r.out_shape == (40, 52) + shape and r.dtype == dtype
    a = r.process(src)
    assert a.shape == r.out_shape and a.dtype == dtype
    want = qiwarp.remap(src, mx, my, kernel="bspline3", border="clamp")
    assert np.array_equal(a, want)  # threads do not change a bit
    out = np.empty_like(a)
    for frame in range(3):
        frame_src = np.ascontiguousarray(src[::-1]) if frame == 1 else src  # a different frame
        got = r.process(frame_src, out=out)
        assert got is out  # out= is filled and returned, not replaced
        assert np.array_equal(out, r.process(frame_src))
    assert a.tobytes() == r.process(src).tobytes()


def test_process_with_out_allocates_no_output():
    # tracemalloc sees numpy's data allocations: with out= there is none of frame size.
    src = textured(300, 400, 3, np.uint8)
    mx, my = affine_maps(300, 400, 300, 400)
    r = qiwarp.Resampler("sacht-quadratic", src.shape, "uint8", mx, my)
    out = r.process(src)
    r.process(src, out=out)
    tracemalloc.start()
    try:
        tracemalloc.reset_peak()
        base = tracemalloc.get_traced_memory()[0]
        for _ in range(3):
            r.process(src, out=out)
        peak = tracemalloc.get_traced_memory()[1] - base
    finally:
        tracemalloc.stop()
    assert peak < out.nbytes // 10
    tracemalloc.start()
    try:
        tracemalloc.reset_peak()
        base = tracemalloc.get_traced_memory()[0]
        r.process(src)
        peak_new = tracemalloc.get_traced_memory()[1] - base
    finally:
        tracemalloc.stop()
    assert peak_new >= out.nbytes  # the check sees an output allocation when there is one


def test_fixed_point_uint8_within_one_lsb_of_float():
    src = textured(50, 60, 3, np.uint8)
    mx, my = affine_maps(50, 60, 50, 60)
    f = qiwarp.Resampler("sacht-quadratic", src.shape, np.uint8, mx, my, arithmetic="float").process(src)
    q = qiwarp.Resampler("sacht-quadratic", src.shape, np.uint8, mx, my, arithmetic="fixed")
    assert q.arithmetic == "fixed"
    assert np.abs(q.process(src).astype(int) - f).max() <= 1
    with pytest.raises(ValueError, match="fixed-point path is for 8-bit"):
        qiwarp.Resampler("sacht-quadratic", (50, 60), np.uint16, mx, my, arithmetic="fixed")
    with pytest.raises(ValueError, match="fixed-point path is for 8-bit"):
        qiwarp.Resampler("sacht-quadratic", (50, 60), np.float32, mx, my, arithmetic="fixed")


def test_resampler_errors():
    mx, my = affine_maps(20, 30, 25, 35)
    r = qiwarp.Resampler("bspline3", (25, 35, 3), np.float32, mx, my)
    src = textured(25, 35, 3, np.float32)
    with pytest.raises(TypeError, match="float32"):
        r.process(src.astype(np.uint8))
    with pytest.raises(ValueError, match=r"shape \(25, 34, 3\)"):
        r.process(src[:, :34])
    with pytest.raises(ValueError, match="out must have shape"):
        r.process(src, out=np.empty((20, 31, 3), np.float32))
    with pytest.raises(TypeError, match="out must be float32"):
        r.process(src, out=np.empty((20, 30, 3), np.float64))
    with pytest.raises(ValueError, match="C-contiguous"):
        r.process(src, out=np.empty((20, 60, 3), np.float32)[:, ::2])
    ro = np.empty((20, 30, 3), np.float32)
    ro.setflags(write=False)
    with pytest.raises(ValueError, match="writeable"):
        r.process(src, out=ro)
    big = np.zeros((25, 35, 3), np.float32)
    with pytest.raises(ValueError, match="overlap"):
        qiwarp.Resampler("bspline3", (25, 35, 3), np.float32, *affine_maps(25, 35, 25, 35)).process(big, out=big)
    with pytest.raises(TypeError, match="dtype"):
        qiwarp.Resampler("bspline3", (25, 35), np.float64, mx, my)
    with pytest.raises(TypeError, match="not a numpy dtype"):
        qiwarp.Resampler("bspline3", (25, 35), "no-such-type", mx, my)
    with pytest.raises(ValueError, match="1, 3 or 4 channels"):
        qiwarp.Resampler("bspline3", (25, 35, 2), np.uint8, mx, my)
    with pytest.raises(ValueError, match="threads"):
        qiwarp.Resampler("bspline3", (25, 35), np.uint8, mx, my, threads=0)
    with pytest.raises(ValueError, match="unknown arithmetic"):
        qiwarp.Resampler("bspline3", (25, 35), np.uint8, mx, my, arithmetic="double")
    with pytest.raises(ValueError, match="unknown kernel"):
        qiwarp.Resampler("cubic", (25, 35), np.uint8, mx, my)
    assert "bspline3" in repr(r) and "bspline3" in r.describe()


def test_positional_arguments_follow_the_documented_order():
    # Resampler(kernel, src_shape, dtype, map_x, map_y, border, threads, arithmetic, fill=...)
    src = textured(30, 40, 4, np.uint8)
    mx, my = affine_maps(30, 40, 30, 40, degrees=30.0, scale=0.7)
    r = qiwarp.Resampler("omoms3", src.shape, np.uint8, mx, my, "constant", 2, "float", fill=9)
    assert (r.border, r.threads, r.arithmetic, r.fill) == ("constant", 2, "float", 9.0)
    got = r.process(src)
    assert np.array_equal(got, qiwarp.remap(src, mx, my, "omoms3", "constant", 9))
    assert (got == 9).all(axis=-1).any()  # the rotation leaves corners outside: filled
