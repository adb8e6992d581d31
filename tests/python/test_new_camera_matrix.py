"""qiwarp.optimal_new_camera_matrix against cv2 live (OpenCV is the test-only reference).

pinhole: cv2.getOptimalNewCameraMatrix(K, D, size, alpha); fisheye: cv2.fisheye.
estimateNewCameraMatrixForUndistortRectify(K, D, size, I, balance=alpha, new_size=size). qiwarp
replicates OpenCV 4.6's operations (float rectangles included), so the matrices agree to rounding;
rtol 1e-9 (see tests/rt_resample/reference/new_camera_matrix_test.cpp for the reasoning).
Skips when qiwarp (PYTHONPATH=<build>/python) or cv2 cannot be imported.
"""
import numpy as np
import pytest

cv2 = pytest.importorskip("cv2")
qiwarp = pytest.importorskip("qiwarp")


def _K(fx, fy, cx, cy):
    return np.array([[fx, 0, cx], [0, fy, cy], [0, 0, 1]], np.float64)


PINHOLES = [
    ((640, 480), _K(520.5, 515.25, 318.2, 243.7), [-0.05, 0.01, 0.0003, -0.0002]),
    ((512, 512), _K(430.0, 430.0, 255.5, 255.5), [-0.30, 0.12, 0.0005, -0.0008, -0.02]),
    ((801, 601), _K(700.0, 650.0, 402.5, 297.0), [0.15, 0.02, -0.001, 0.0007, 0.001]),
    ((1280, 720), _K(900.0, 905.0, 641.3, 359.2), [-0.25, 0.08, 0.0004, 0.0002, -0.01, 0.05, 0.01, 0.002]),
    ((640, 480), _K(520.5, 515.25, 318.2, 243.7),
     [-0.12, 0.03, 0.0005, -0.0004, 0, 0, 0, 0, 0.0005, 0, -0.0003, 0, 0.01, -0.015]),
]

FISHEYES = [
    ((512, 512), _K(300.0, 300.0, 255.5, 255.5), [0.05, -0.01, 0.004, -0.0008]),
    ((641, 481), _K(300.0, 310.0, 321.7, 239.2), [0.05, -0.01, 0.002, -0.0004]),
]

ALPHAS = [0.0, 0.3, 1.0]


@pytest.mark.parametrize("alpha", ALPHAS)
@pytest.mark.parametrize("size,K,D", PINHOLES)
def test_pinhole_matches_cv2(size, K, D, alpha):
    D = np.array(D, np.float64)
    expected, _ = cv2.getOptimalNewCameraMatrix(K, D, size, alpha)
    got = qiwarp.optimal_new_camera_matrix(K, D, size, alpha, model="pinhole")
    assert got.shape == (3, 3) and got.dtype == np.float64
    np.testing.assert_allclose(got, expected, rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize("alpha", ALPHAS)
@pytest.mark.parametrize("size,K,D", FISHEYES)
def test_fisheye_matches_cv2(size, K, D, alpha):
    D = np.array(D, np.float64)
    expected = cv2.fisheye.estimateNewCameraMatrixForUndistortRectify(
        K, D, size, np.eye(3), balance=alpha, new_size=size, fov_scale=1.0)
    got = qiwarp.optimal_new_camera_matrix(K, D, size, alpha, model="fisheye")
    assert got.shape == (3, 3) and got.dtype == np.float64
    np.testing.assert_allclose(got, expected, rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize("alpha", [-0.1, 1.5, float("nan")])
def test_bad_alpha_raises(alpha):
    size, K, D = PINHOLES[0]
    with pytest.raises(ValueError):
        qiwarp.optimal_new_camera_matrix(K, np.array(D), size, alpha, model="pinhole")
