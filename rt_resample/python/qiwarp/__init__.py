"""qiwarp: real-time quasi-interpolating image resampling (rt_resample's engine) for numpy arrays.

Images are numpy arrays of dtype uint8, uint16 or float32 and shape (H, W) or (H, W, C) with
C = 1, 3 or 4; results have the map's (H, W), the source's dtype and the source's number of
dimensions and channels. Every call runs on the real-time engine (float32 samples too, through the
engine's float path) with the GIL released. uint8/uint16 results are rounded to nearest and
saturated; float32 results are neither rounded nor clipped.

Coordinates follow cv2.remap: pixel centres at integers 0..W-1, 0..H-1; output pixel (i, j)
reconstructs the source at (map_x[j, i], map_y[j, i]).

    import numpy as np, qiwarp
    K = np.array([[430., 0, 255.5], [0, 430., 255.5], [0, 0, 1]])
    mx, my = qiwarp.undistort_rectify_map(K, [-0.3, 0.12, 0.0005, -0.0008, -0.02], (512, 512))
    out = qiwarp.remap(img, mx, my, border="constant")

Bad input raises TypeError (wrong type or dtype) or ValueError (wrong shape or value: non-finite map,
unknown kernel or border, mismatched out=). See docs/python.md.
"""

import os as _os

from . import _qiwarp

__version__ = "@PROJECT_VERSION@"  # the project version, written in by CMake (configure_file)

__all__ = [
    "remap",
    "Resampler",
    "undistort_rectify_map",
    "optimal_new_camera_matrix",
    "read_calibration",
    "kernels",
    "OUTSIDE",
    "__version__",
]

#: Map value of pixels with no preimage (points behind the camera): finite and far outside every
#: image, so the border rule decides what they show (border="constant" fills them). cv2 writes
#: +-inf there for fisheye maps and does not detect them for pinhole ones.
OUTSIDE = -1e7

_DEFAULT_KERNEL = "sacht-quadratic"
_DEFAULT_BORDER = "half-symmetric"


def kernels():
    """The kernel names of this build (those of ``rt-warp --list-kernels``), in its order."""
    return list(_qiwarp.kernels())


def remap(src, map_x, map_y, kernel=_DEFAULT_KERNEL, border=_DEFAULT_BORDER, fill=0):
    """Resamples ``src`` at (map_x, map_y), cv2.remap's convention, on the real-time engine.

    src: uint8, uint16 or float32 array, (H, W) or (H, W, C) with C in (1, 3, 4); any strides.
    map_x, map_y: float32 or float64 arrays of the output's shape (Ho, Wo), in source pixel
    coordinates (pixel centres at integers), all finite.
    kernel: any name of kernels(). border: "half-symmetric" (default; cv2's BORDER_REFLECT),
    "whole-symmetric" (BORDER_REFLECT_101), "clamp" (BORDER_REPLICATE) or "constant" (OpenCV's
    names "reflect", "reflect101", "replicate" work too); fill: the value of output pixels
    outside the image with "constant" (in output sample units).
    Returns a new C-contiguous array (Ho, Wo) or (Ho, Wo, C) of src's dtype.

    For video (the same map for every frame) use Resampler: remap() prepares the map each call.
    """
    return _qiwarp.remap(src, map_x, map_y, str(kernel), str(border), float(fill))


class Resampler(_qiwarp.Resampler):
    """A prepared warp for a stream of frames: the map is compiled once, process() runs per frame.

    Resampler(kernel, src_shape, dtype, map_x, map_y, border="half-symmetric", threads=1,
              arithmetic="auto", fill=0)

    kernel: a name of kernels(). src_shape: (H, W) or (H, W, C), C in (1, 3, 4). dtype: uint8,
    uint16 or float32 (anything numpy.dtype() accepts). map_x, map_y, border, fill: as for remap().
    threads: engine worker threads (the output is bit-identical for any count). arithmetic:
    "auto" (= "float"), "float", or "fixed" (8-bit only: fixed-point prefilter and gather).

    process(src, out=None) resamples one frame of exactly src_shape and dtype and returns the
    result; with ``out`` (a C-contiguous, writeable array of out_shape and dtype, not overlapping
    src) it writes there and returns ``out`` itself, with no allocation per call (a source view
    the engine cannot read in place is copied into a buffer kept from the first such call).
    Properties: src_shape, out_shape, dtype, kernel, border, fill, threads, arithmetic;
    describe() names the engine configuration.
    """

    def __init__(self, kernel, src_shape, dtype, map_x, map_y, border=_DEFAULT_BORDER, threads=1,
                 arithmetic="auto", fill=0):
        super().__init__(str(kernel), src_shape, dtype, map_x, map_y, str(border), float(fill),
                         int(threads), str(arithmetic))

    def __repr__(self):
        return (f"qiwarp.Resampler({self.kernel!r}, {self.src_shape}, {self.dtype}, "
                f"out_shape={self.out_shape}, border={self.border!r}, threads={self.threads}, "
                f"arithmetic={self.arithmetic!r})")


def undistort_rectify_map(K, D, size, R=None, P=None, model="pinhole"):
    """(map_x, map_y) float32 arrays (height, width) for remap(): undistortion / rectification.

    As cv2.initUndistortRectifyMap(K, D, R, P, size, cv2.CV_32FC1) for model="pinhole" (D with
    0, 4, 5, 8, 12 or 14 coefficients) and cv2.fisheye.initUndistortRectifyMap for
    model="fisheye" (D = k1..k4), except: P=None means P = K (OpenCV moves the principal point
    instead), K's skew is honoured, and output pixels whose ray points behind the camera map to
    OUTSIDE (-1e7). size = (width, height) as cv2. R: 3x3 rectification rotation (None:
    identity). P: 3x3 or 3x4 new camera matrix (its left 3x3 is used).
    """
    return _qiwarp.undistort_rectify_map(K, D, size, R, P, str(model))


def optimal_new_camera_matrix(K, D, size, alpha, model="pinhole"):
    """The new camera matrix (3x3 float64) trading valid pixels against field of view.

    model="pinhole": cv2.getOptimalNewCameraMatrix(K, D, size, alpha); model="fisheye":
    cv2.fisheye.estimateNewCameraMatrixForUndistortRectify(K, D, size, I, balance=alpha).
    size = (width, height), alpha in [0, 1]. Pass the result as P to undistort_rectify_map().
    """
    return _qiwarp.optimal_new_camera_matrix(K, D, size, float(alpha), str(model))


def read_calibration(path, side=None, model=None):
    """Reads an OpenCV FileStorage (YAML/JSON) or ROS camera_info calibration file.

    side: None, "left" or "right" (which camera of a stereo file: M1/D1/R1/P1 or M2/...).
    model: None, "pinhole" or "fisheye" (decides a 4-coefficient vector the file leaves open).
    Returns a dict: "K" (3x3), "D" (n,), "R" (3x3), "P" (3x3: the file's new camera matrix, K
    when it has none), all float64 arrays; "model" ("pinhole" | "fisheye"); "size" ((width,
    height) or None); "notes" (list of str, e.g. assumptions made). Raises FileNotFoundError for
    a missing file, ValueError for a malformed one.
        c = qiwarp.read_calibration("cam.yml")
        mx, my = qiwarp.undistort_rectify_map(c["K"], c["D"], c["size"], c["R"], c["P"], c["model"])
    """
    path = _os.fspath(path)
    if not _os.path.exists(path):
        raise FileNotFoundError(2, "No such file or directory", path)
    return _qiwarp.read_calibration(path, "" if side is None else str(side), "" if model is None else str(model))


def _reference_remap(src, map_x, map_y, kernel=_DEFAULT_KERNEL, border=_DEFAULT_BORDER, fill=0, quantize=True):
    """For tests: rt_resample's double-precision reference path, float64 result, unrounded.

    quantize=True evaluates at the positions the engine actually samples (its static map rounds
    phases to 1/256 pixel), so the engine must agree to float rounding; False: at the exact map.
    """
    return _qiwarp._reference_remap(src, map_x, map_y, str(kernel), str(border), float(fill), bool(quantize))
