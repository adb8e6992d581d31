#!/usr/bin/python3
"""The peer: what a user's Python script does to undistort a photo with OpenCV.

Usage: cv2_undistort.py CAL.yml IN OUT
imread, initUndistortRectifyMap (new camera matrix = K, as rt-warp's default; CV_16SC2 maps, the
fast fixed-point form remap prefers), remap INTER_CUBIC (border: OpenCV's default, constant 0),
imwrite with OpenCV's defaults (JPEG quality 95 4:2:0; PNG level 1, Z_RLE).
"""
import sys

import cv2

cal, src, dst = sys.argv[1:4]
fs = cv2.FileStorage(cal, cv2.FILE_STORAGE_READ)
K = fs.getNode("camera_matrix").mat()
D = fs.getNode("distortion_coefficients").mat()
fs.release()
img = cv2.imread(src, cv2.IMREAD_UNCHANGED)
h, w = img.shape[:2]
m1, m2 = cv2.initUndistortRectifyMap(K, D, None, K, (w, h), cv2.CV_16SC2)
out = cv2.remap(img, m1, m2, cv2.INTER_CUBIC)
if not cv2.imwrite(dst, out):
    sys.exit("cv2.imwrite failed: " + dst)
