"""qiwarp.undistort_rectify_map against cv2.initUndistortRectifyMap / cv2.fisheye's (the test-only
reference), and qiwarp.read_calibration of the bundled calibration files."""
import os

import numpy as np
import pytest

import cv2
import qiwarp
from qiwarp_test_data import camera_matrix, rotation

DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data", "calib")

PINHOLES = {
    5: [-0.28, 0.09, 0.0007, -0.0005, -0.01],
    8: [-0.25, 0.08, 0.0004, 0.0002, -0.01, 0.05, 0.01, 0.002],
    14: [-0.12, 0.03, 0.0005, -0.0004, 0.001, 0.002, 0.0005, 0.0001, 0.0005, 0.0002, -0.0003, 0.0001, 0.01, -0.015],
}


def max_map_error(ours, theirs):
    return max(np.abs(ours[0] - theirs[0]).max(), np.abs(ours[1] - theirs[1]).max())


@pytest.mark.parametrize("n", sorted(PINHOLES))
def test_pinhole_map_matches_cv2_with_p_equal_k(n):
    size = (320, 240)
    K = camera_matrix(260.0, 262.0, 161.2, 118.7)
    D = np.array(PINHOLES[n])
    ours = qiwarp.undistort_rectify_map(K, D, size)
    assert ours[0].dtype == np.float32 and ours[0].shape == (240, 320)
    theirs = cv2.initUndistortRectifyMap(K, D, None, K, size, cv2.CV_32FC1)
    assert max_map_error(ours, theirs) <= 1e-3
    # D as (1, n) or (n, 1), as cv2 accepts it.
    again = qiwarp.undistort_rectify_map(K, D.reshape(1, -1), size)
    assert np.array_equal(again[0], ours[0])


@pytest.mark.parametrize("n", sorted(PINHOLES))
def test_pinhole_map_matches_cv2_with_r_and_p(n):
    size = (321, 241)
    K = camera_matrix(260.0, 262.0, 161.2, 118.7)
    D = np.array(PINHOLES[n])
    R = rotation(0.01, -0.02, 0.015)
    P = camera_matrix(240.0, 240.0, 158.0, 122.0)
    ours = qiwarp.undistort_rectify_map(K, D, size, R=R, P=P)
    theirs = cv2.initUndistortRectifyMap(K, D, R, P, size, cv2.CV_32FC1)
    assert max_map_error(ours, theirs) <= 1e-3
    # A 3x4 projection uses its left 3x3 (stereo P1/P2 with a baseline column).
    P34 = np.hstack([P, [[-30.0], [0.0], [0.0]]])
    ours34 = qiwarp.undistort_rectify_map(K, D, size, R=R, P=P34)
    assert np.array_equal(ours34[0], ours[0]) and np.array_equal(ours34[1], ours[1])


def test_p_none_means_k_not_opencvs_default():
    size = (200, 150)
    K = camera_matrix(180.0, 180.0, 101.0, 73.0)
    D = np.array(PINHOLES[5])
    ours = qiwarp.undistort_rectify_map(K, D, size, P=None)
    theirs = cv2.initUndistortRectifyMap(K, D, None, K, size, cv2.CV_32FC1)
    assert max_map_error(ours, theirs) <= 1e-3


@pytest.mark.parametrize("with_rp", [False, True])
def test_fisheye_map_matches_cv2(with_rp):
    size = (512, 384)
    K = camera_matrix(300.0, 305.0, 255.5, 191.5)
    D = np.array([0.05, -0.01, 0.004, -0.0008])
    R = rotation(0.01, 0.02, -0.01) if with_rp else np.eye(3)
    P = camera_matrix(250.0, 250.0, 260.0, 190.0) if with_rp else K
    ours = qiwarp.undistort_rectify_map(K, D, size, R=R if with_rp else None, P=P if with_rp else None,
                                        model="fisheye")
    theirs = cv2.fisheye.initUndistortRectifyMap(K, D, R, P, size, cv2.CV_32FC1)
    assert max_map_error(ours, theirs) <= 1e-3


def test_points_behind_the_camera_map_to_outside():
    # A 100 degree rotation turns part of the output's rays behind the camera: those pixels get
    # qiwarp.OUTSIDE (finite, so remap() accepts the map; border="constant" fills them).
    size = (64, 48)
    K = camera_matrix(40.0, 40.0, 31.5, 23.5)
    D = np.zeros(5)
    R = rotation(0.0, np.radians(100.0), 0.0)
    mx, my = qiwarp.undistort_rectify_map(K, D, size, R=R)
    behind = (mx == qiwarp.OUTSIDE) & (my == qiwarp.OUTSIDE)
    assert behind.any() and not behind.all()
    assert np.isfinite(mx).all()
    out = qiwarp.remap(np.full((48, 64), 200, np.uint8), mx, my, border="constant", fill=7)
    assert np.all(out[behind] == 7)


def test_camera_errors():
    K = camera_matrix(100.0, 100.0, 50.0, 40.0)
    with pytest.raises(ValueError, match="coefficient"):
        qiwarp.undistort_rectify_map(K, [0.1, 0.2, 0.3], (100, 80))
    with pytest.raises(ValueError, match="3x3"):
        qiwarp.undistort_rectify_map(K[:2], [0.1, 0.2, 0, 0], (100, 80))
    with pytest.raises(ValueError, match="unknown model"):
        qiwarp.undistort_rectify_map(K, [0.1, 0.2, 0, 0], (100, 80), model="orthographic")
    with pytest.raises(TypeError, match="width, height"):
        qiwarp.undistort_rectify_map(K, [0.1, 0.2, 0, 0], 100)
    with pytest.raises(TypeError, match="integers"):
        qiwarp.undistort_rectify_map(K, [0.1, 0.2, 0, 0], (100.0, 80))
    with pytest.raises(ValueError):
        qiwarp.undistort_rectify_map(K, [0.1, 0.2, 0, 0], (100, 80), R=np.zeros((3, 3)))
    bad = K.copy()
    bad[0, 0] = np.nan
    with pytest.raises(ValueError):
        qiwarp.undistort_rectify_map(bad, [0.1, 0.2, 0, 0], (100, 80))


def test_read_calibration_opencv_yaml():
    c = qiwarp.read_calibration(os.path.join(DATA, "pinhole5_512.yml"))
    assert c["model"] == "pinhole"
    assert c["size"] == (512, 512)
    np.testing.assert_array_equal(c["K"], [[430.0, 0, 255.5], [0, 430.0, 255.5], [0, 0, 1]])
    np.testing.assert_array_equal(c["D"], [-0.30, 0.12, 0.0005, -0.0008, -0.02])
    np.testing.assert_array_equal(c["R"], np.eye(3))
    np.testing.assert_array_equal(c["P"], c["K"])  # no P in the file: K
    for key in ("K", "D", "R", "P"):
        assert c[key].dtype == np.float64
    mx, my = qiwarp.undistort_rectify_map(c["K"], c["D"], c["size"], c["R"], c["P"], c["model"])
    theirs = cv2.initUndistortRectifyMap(c["K"], c["D"], None, c["K"], c["size"], cv2.CV_32FC1)
    assert max_map_error((mx, my), theirs) <= 1e-3


def test_read_calibration_ros_fisheye():
    c = qiwarp.read_calibration(os.path.join(DATA, "ros_equidistant_512.yaml"))
    assert c["model"] == "fisheye"
    assert c["size"] == (512, 512)
    np.testing.assert_array_equal(c["D"], [0.05, -0.01, 0.004, -0.0008])
    np.testing.assert_array_equal(c["P"], [[250.0, 0, 255.5], [0, 250.0, 255.5], [0, 0, 1]])
    mx, my = qiwarp.undistort_rectify_map(c["K"], c["D"], c["size"], c["R"], c["P"], c["model"])
    theirs = cv2.fisheye.initUndistortRectifyMap(c["K"], c["D"], c["R"], c["P"], c["size"], cv2.CV_32FC1)
    assert max_map_error((mx, my), theirs) <= 1e-3


def test_read_calibration_errors():
    with pytest.raises(FileNotFoundError):
        qiwarp.read_calibration(os.path.join(DATA, "no-such-file.yml"))
    with pytest.raises(ValueError, match="truncated.yml"):
        qiwarp.read_calibration(os.path.join(DATA, "truncated.yml"))
    with pytest.raises(ValueError, match="singular.yml"):
        qiwarp.read_calibration(os.path.join(DATA, "singular.yml"))
    with pytest.raises(ValueError, match="side"):
        qiwarp.read_calibration(os.path.join(DATA, "pinhole5_512.yml"), side="middle")


def calibration_files():
    return sorted(os.path.relpath(os.path.join(d, f), DATA) for d, _, files in os.walk(DATA) for f in files)


@pytest.mark.parametrize("name", calibration_files())
def test_every_bundled_calibration_loads_or_raises_valueerror(name):
    # Whatever the file (tests/data/calib/ and below), read_calibration returns a usable camera or
    # raises ValueError naming the file: never a crash, never another exception. A usable one gives
    # a finite map of its size.
    try:
        c = qiwarp.read_calibration(os.path.join(DATA, name))
    except ValueError as e:
        assert os.path.basename(name) in str(e)
        return
    assert c["K"].shape == (3, 3) and c["R"].shape == (3, 3) and c["P"].shape == (3, 3)
    assert c["model"] in ("pinhole", "fisheye")
    size = c["size"] or (64, 48)
    mx, my = qiwarp.undistort_rectify_map(c["K"], c["D"], size, c["R"], c["P"], c["model"])
    assert mx.shape == (size[1], size[0]) and np.isfinite(mx).all() and np.isfinite(my).all()
