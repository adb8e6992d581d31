"""Shared inputs of the qiwarp pytest files: test images and maps (no qiwarp, no cv2 here)."""
import numpy as np

PEAK = {np.uint8: 255.0, np.uint16: 65535.0, np.float32: 1000.0}


def textured(h, w, channels, dtype, seed=1):
    """Gradients, edges and noise: a demanding image for the value checks against the reference.

    float32 spans [-300, 700] with fractions, so rounding or clipping to [0, 255] would show."""
    rng = np.random.default_rng(seed)
    y, x = np.mgrid[0:h, 0:w].astype(np.float64)
    planes = []
    for c in range(channels):
        v = 0.5 + 0.25 * np.sin(0.13 * x + 0.7 * c) * np.cos(0.09 * y - 0.3 * c)
        v += np.where(((x // 7 + y // 5 + c) % 2) == 1, 0.15, -0.15)
        v += 0.1 * (rng.random((h, w)) - 0.5)
        planes.append(np.clip(v, 0, 1))
    v = np.stack(planes, axis=-1)
    if dtype == np.float32:
        return (v * 1000.0 - 300.0).astype(np.float32)
    return np.round(v * PEAK[dtype]).astype(dtype)


def smooth(h, w, channels, dtype, period=128.0):
    """A low-frequency image (periods >= `period` px): every interpolator agrees on it to well under
    1 LSB, so differences against cv2 measure geometry (where pixel centres are), not kernels."""
    y, x = np.mgrid[0:h, 0:w].astype(np.float64)
    planes = []
    for c in range(channels):
        planes.append(0.5 + 0.2 * np.sin(2 * np.pi * x / period + c) * np.cos(2 * np.pi * y / (1.3 * period) - c)
                      + 0.1 * np.sin(2 * np.pi * (x + y) / (1.7 * period)))
    v = np.stack(planes, axis=-1)
    if dtype == np.float32:
        return (v * 255.0).astype(np.float32)
    return np.round(v * PEAK[dtype]).astype(dtype)


def affine_maps(oh, ow, ih, iw, degrees=7.0, scale=1.05, dx=0.37, dy=-0.21, dtype=np.float32):
    """Rotation + scale + shift about the centres, reaching a few pixels beyond the input."""
    c = np.cos(np.radians(degrees)) / scale
    s = np.sin(np.radians(degrees)) / scale
    j, i = np.mgrid[0:oh, 0:ow].astype(np.float64)
    u, v = i - 0.5 * (ow - 1), j - 0.5 * (oh - 1)
    mx = c * u - s * v + 0.5 * (iw - 1) + dx
    my = s * u + c * v + 0.5 * (ih - 1) + dy
    return mx.astype(dtype), my.astype(dtype)


def camera_matrix(fx, fy, cx, cy):
    return np.array([[fx, 0, cx], [0, fy, cy], [0, 0, 1]], np.float64)


def rotation(rx, ry, rz):
    """A rotation matrix from small angles (radians) about x, y, z."""
    cx, sx, cy, sy, cz, sz = np.cos(rx), np.sin(rx), np.cos(ry), np.sin(ry), np.cos(rz), np.sin(rz)
    Rx = np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]])
    Ry = np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
    Rz = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]])
    return Rz @ Ry @ Rx
