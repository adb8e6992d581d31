#!/usr/bin/python3
"""Prints OpenCV's new camera matrices for a fixed list of cameras and alphas: the expectations of
new_camera_matrix_test.cpp (tests/data/calib/new_camera_matrix_cv2.txt), computed by cv2 itself.

  pinhole: cv2.getOptimalNewCameraMatrix(K, D, (W, H), alpha)   (R is not an input: identity)
  fisheye: cv2.fisheye.estimateNewCameraMatrixForUndistortRectify(K, D, (W, H), R,
           balance=alpha, new_size=(W, H), fov_scale=1)

One line per case:  model W H alpha K <9> D <n> <n values> R <9> P <9>  (row-major, %.17g).
Regenerate (once, with the cv2 named in the header; the file is committed):
  /usr/bin/python3 tests/rt_resample/reference/cv2_new_camera_matrix.py > tests/data/calib/new_camera_matrix_cv2.txt
"""
import sys

import cv2
import numpy as np

ALPHAS = (0.0, 0.25, 0.5, 1.0)


def K(fx, fy, cx, cy):
    return np.array([[fx, 0, cx], [0, fy, cy], [0, 0, 1]], np.float64)


def rotation(rx, ry, rz):
    R, _ = cv2.Rodrigues(np.array([rx, ry, rz], np.float64))
    return R


EYE = np.eye(3)

# (model, W, H, K, D, R): several sizes (odd ones too), square and non-square pixels, weak and strong
# distortion, every coefficient count OpenCV has.
CAMERAS = [
    ("pinhole", 640, 480, K(520.5, 515.25, 318.2, 243.7), [], EYE),
    ("pinhole", 640, 480, K(520.5, 515.25, 318.2, 243.7), [-0.05, 0.01, 0.0003, -0.0002], EYE),
    ("pinhole", 512, 512, K(430.0, 430.0, 255.5, 255.5), [-0.30, 0.12, 0.0005, -0.0008, -0.02], EYE),
    ("pinhole", 800, 600, K(700.0, 650.0, 402.5, 297.0), [0.15, 0.02, -0.001, 0.0007, 0.001], EYE),
    ("pinhole", 641, 479, K(600.0, 450.0, 322.1, 236.4), [-0.4, 0.2, 0.0, 0.0, -0.05], EYE),
    ("pinhole", 1280, 720, K(900.0, 905.0, 641.3, 359.2),
     [-0.25, 0.08, 0.0004, 0.0002, -0.01, 0.05, 0.01, 0.002], EYE),
    ("pinhole", 1280, 720, K(880.0, 870.0, 636.0, 362.0),
     [2.1, 0.9, -0.0006, 0.0004, 0.02, 2.4, 1.5, 0.1], EYE),
    ("pinhole", 1920, 1080, K(1400.0, 1395.0, 962.0, 538.5),
     [-0.2, 0.05, 0.0002, -0.0003, -0.005, 0.02, 0.004, 0.001, 0.001, -0.0005, 0.0008, 0.0002], EYE),
    ("pinhole", 640, 480, K(520.5, 515.25, 318.2, 243.7),
     [-0.12, 0.03, 0.0005, -0.0004, 0.0, 0.0, 0.0, 0.0, 0.0005, 0.0, -0.0003, 0.0, 0.01, -0.015], EYE),
    ("pinhole", 64, 48, K(60.0, 58.0, 31.0, 24.5), [0.08, -0.02, 0.001, 0.0, 0.0], EYE),
    # 1 + k1 r^2 < 0 at the corners: OpenCV's undistortion gives up there (regression_14583 branch).
    ("pinhole", 640, 480, K(300.0, 300.0, 320.0, 240.0), [-0.6, 0.0, 0.0, 0.0], EYE),
    ("fisheye", 512, 512, K(300.0, 300.0, 255.5, 255.5), [0.05, -0.01, 0.004, -0.0008], EYE),
    ("fisheye", 1280, 800, K(600.0, 600.0, 640.5, 400.5), [-0.02, 0.005, -0.001, 0.0002],
     rotation(0.02, -0.03, 0.01)),
    ("fisheye", 641, 481, K(300.0, 310.0, 321.7, 239.2), [0.05, -0.01, 0.002, -0.0004], EYE),
]


def fmt(values):
    return " ".join("%.17g" % v for v in np.asarray(values, np.float64).ravel())


def main():
    out = sys.stdout
    out.write("# OpenCV new camera matrices (tests/rt_resample/reference/new_camera_matrix_test.cpp)\n")
    out.write("# cv2 %s, numpy %s\n" % (cv2.__version__, np.__version__))
    out.write("# regenerate: /usr/bin/python3 tests/rt_resample/reference/cv2_new_camera_matrix.py"
              " > tests/data/calib/new_camera_matrix_cv2.txt\n")
    out.write("# model W H alpha K <9> D <n> <n> R <9> P <9>\n")
    for model, w, h, k, d, r in CAMERAS:
        d = np.array(d, np.float64)
        for alpha in ALPHAS:
            if model == "pinhole":
                # cv2 4.6 asserts on an empty distortion vector: 0 coefficients are given as 4 zeros
                # (the same undistortion: every term vanishes).
                p, _ = cv2.getOptimalNewCameraMatrix(k, d if d.size else np.zeros(4), (w, h), alpha)
            else:
                p = cv2.fisheye.estimateNewCameraMatrixForUndistortRectify(
                    k, d, (w, h), r, balance=alpha, new_size=(w, h), fov_scale=1.0)
            out.write("%s %d %d %.17g K %s D %d%s R %s P %s\n" % (
                model, w, h, alpha, fmt(k), d.size, (" " + fmt(d)) if d.size else "", fmt(r), fmt(p)))


if __name__ == "__main__":
    main()
