#!/usr/bin/python3
"""The bench's inputs in DIR: a 12 MP photo (skimage's chelsea upscaled to 4000x3000 with
INTER_CUBIC, plus mild sensor-like noise, sigma 2, fixed seed, so that the JPEG is not
unrealistically easy to code) as photo.jpg (quality 95, 4:2:0) and photo.png (OpenCV's default
level), and cal.yml: a 4000x3000 pinhole calibration (OpenCV FileStorage) with barrel distortion,
the rt-bench undistortion map scaled up (K = [3000 0 1999.5; 0 3000 1499.5; 0 0 1],
D = [-0.28, 0.09, 0.001, -0.0005, -0.01]).

Usage: make_inputs.py DIR
"""
import os
import sys

import cv2
import numpy as np
from skimage import data

out = sys.argv[1]
os.makedirs(out, exist_ok=True)
W, H = 4000, 3000
rgb = data.chelsea()  # 451 x 300 RGB
big = cv2.resize(rgb, (W, H), interpolation=cv2.INTER_CUBIC).astype(np.float32)
rng = np.random.default_rng(13)
big += rng.normal(0.0, 2.0, big.shape).astype(np.float32)
bgr = cv2.cvtColor(np.clip(np.rint(big), 0, 255).astype(np.uint8), cv2.COLOR_RGB2BGR)
cv2.imwrite(os.path.join(out, "photo.jpg"), bgr, [cv2.IMWRITE_JPEG_QUALITY, 95])
cv2.imwrite(os.path.join(out, "photo.png"), bgr)
K = np.array([[3000.0, 0, 1999.5], [0, 3000.0, 1499.5], [0, 0, 1]])
D = np.array([[-0.28, 0.09, 0.001, -0.0005, -0.01]])
fs = cv2.FileStorage(os.path.join(out, "cal.yml"), cv2.FILE_STORAGE_WRITE)
fs.write("image_width", W)
fs.write("image_height", H)
fs.write("camera_matrix", K)
fs.write("distortion_coefficients", D)
fs.release()
print("wrote %s/photo.jpg, photo.png, cal.yml" % out)
