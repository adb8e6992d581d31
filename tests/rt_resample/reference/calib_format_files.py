#!/usr/bin/python3
"""Writes tests/data/calib/formats/: calibration files as the tools users calibrate with write them,
and expected.txt, what those tools' own readers get back from them (the expectations of
calibration_formats_test.cpp).

Writers (all run here, nothing typed by hand):
  - cv2.FileStorage (python3-opencv 4.6): XML / YAML / JSON as OpenCV's calibration tutorial
    (samples/cpp/tutorial_code/calib3d/camera_calibration: out_camera_data.xml, its keys and its
    writeComment of the flags, fisheye_model 0 and 1), the same with FileStorage::BASE64, the
    GStreamer cameraundistort "settings" string, opencv_interactive-calibration's cameraParameters.xml
    (its keys), (FileStorage MEMORY XML: cameraMatrix, distCoeffs),
    OpenCV's stereo sample's intrinsics.yml (M1 D1 M2 D2) + extrinsics.yml (R T R1 R2 P1 P2 Q, from
    cv2.stereoRectify; no image size, as in the sample);
  - ROS camera_calibration (python3-camera-calibration 1.17): Calibrator.lrost, the ost.txt of a mono
    (MonoCalibrator.ost: [narrow_stereo]) and of a stereo calibration (StereoCalibrator.ost:
    narrow_stereo/left + narrow_stereo/right);
  - ROS camera_calibration_parsers' convert (camera-calibration-parsers-tools 1.12): the mono ost.txt
    as .ini (writeCalibrationIni: 5 decimals) and as camera_info YAML (writeCalibrationYml).
  - numpy.save: map files for rt-warp --remap; cv2.imwrite: a map PFM in cv2's BGR order.
Expectations are what cv2.FileStorage reads back (FileNode.mat(), float32 widened exactly); for
the ost.txt / .ini files float() of their text, checked here against what ROS
camera_calibration_parsers.readCalibration reads from the first camera section (to 1e-15: its
boost::spirit number parser is not always correctly rounded); for the ROS YAML what readCalibration
reads (yaml-cpp, exact).

One expected.txt line per case:
  FILE SIDE MODEL W H K <9> D <n> <n values> R <9> P <9>     (%.17g; SIDE none|left|right; P 3x3)
Regenerate (once; the outputs are committed, the tests do not need cv2 or ROS):
  scripts/install-deps.sh --with-ros   # python3-opencv, python3-camera-calibration(-parsers), camera-calibration-parsers-tools
  /usr/bin/python3 tests/rt_resample/reference/calib_format_files.py
"""
import os
import subprocess
import sys
import tempfile

import cv2
import numpy as np
from camera_calibration.calibrator import Calibrator
import camera_calibration_parsers

HERE = os.path.dirname(os.path.abspath(__file__))
CONVERT = "/usr/lib/camera_calibration_parsers/convert"  # camera-calibration-parsers-tools
OUT = os.path.join(HERE, "..", "..", "data", "calib", "formats")
W, H = 640, 480

K1 = np.array([[523.4567890123, 0, 318.7654321], [0, 521.9876543210, 241.3456789], [0, 0, 1]])
D1 = np.array([[-0.2814159265, 0.0917283645, 0.0012345678, -0.0006789012, -0.0123456789]])
K2 = np.array([[519.1234567, 0, 322.2468013], [0, 518.7654321, 238.9753186], [0, 0, 1]])
D2 = np.array([[-0.2765432109, 0.0876543210, -0.0009876543, 0.0004567890, -0.0098765432]])
KF = np.array([[285.1234567, 0, 319.4567891], [0, 284.9876543, 240.5432198], [0, 0, 1]])
DF = np.array([[-0.0123456789], [0.0456789012], [-0.0234567891], [0.0043219876]])
FLAGS_TEXT = "flags: +fix_aspectRatio +fix_principal_point +zero_tangent_dist"

cases = []


def fmt(a):
    return " ".join("%.17g" % float(v) for v in np.asarray(a, np.float64).ravel())


def expect(name, side, model, w, h, K, D, R=None, P=None):
    R = np.eye(3) if R is None else np.asarray(R)
    P = np.zeros((3, 3)) if P is None else np.asarray(P)[:, :3]
    D = np.asarray(D, np.float64).ravel()
    cases.append("%s %s %s %d %d K %s D %d %s R %s P %s" % (name, side, model, w, h, fmt(K), D.size, fmt(D), fmt(R), fmt(P)))


def read_back(path, key):
    fs = cv2.FileStorage(path, cv2.FILE_STORAGE_READ)
    m = fs.getNode(key).mat()
    fs.release()
    assert m is not None, (path, key)
    return m.astype(np.float64)


def tutorial(name, flags, fisheye, K, D):
    """What samples/cpp/tutorial_code/calib3d/camera_calibration's saveCameraParams writes."""
    path = os.path.join(OUT, name)
    fs = cv2.FileStorage(path, flags)
    fs.write("calibration_time", "Thu Dec 17 10:00:00 2026")
    fs.write("nr_of_frames", 25)
    fs.write("image_width", W)
    fs.write("image_height", H)
    fs.write("board_width", 9)
    fs.write("board_height", 6)
    fs.write("square_size", 50.0)
    fs.writeComment(FLAGS_TEXT)
    fs.write("flags", 14)
    fs.write("fisheye_model", 1 if fisheye else 0)
    fs.write("camera_matrix", K)
    fs.write("distortion_coefficients", D)
    fs.write("avg_reprojection_error", 0.3456789)
    fs.write("per_view_reprojection_errors", np.array([[0.31], [0.29], [0.41]], np.float32))
    fs.writeComment("a set of 6-tuples (rotation vector + translation vector) for each view")
    fs.write("extrinsic_parameters", np.arange(18, dtype=np.float64).reshape(3, 6) * 0.125)
    fs.write("image_points", (np.arange(12, dtype=np.float32).reshape(6, 1, 2) * 1.5))
    fs.release()
    expect(name, "none", "fisheye" if fisheye else "pinhole", W, H, read_back(path, "camera_matrix"),
           read_back(path, "distortion_coefficients"))


def ost_blocks(text, section):
    """The numbers of one camera section of an ost.txt, float() of the text (correctly rounded, as
    strtod; ROS's boost::spirit real_p is sometimes a last bit off, so it is a cross-check only)."""
    lines = text[text.index("[%s]" % section):].splitlines()[1:]
    blocks, key = {}, None
    for line in lines:
        t = line.strip()
        if t.startswith("["):
            break
        if t in ("camera matrix", "distortion", "rectification", "projection"):
            key = t
            blocks[key] = []
        elif t and not t.startswith("#") and key:
            blocks[key] += [float(v) for v in t.split()]
    return blocks


def main():
    os.makedirs(OUT, exist_ok=True)
    W_ = cv2.FILE_STORAGE_WRITE
    B64 = cv2.FILE_STORAGE_WRITE | cv2.FILE_STORAGE_BASE64
    tutorial("out_camera_data.xml", W_, False, K1, D1.T)
    tutorial("out_camera_data.yml", W_, False, K1, D1.T)
    tutorial("out_camera_data.json", W_, False, K1, D1.T)
    tutorial("out_camera_data_fisheye.xml", W_, True, KF, DF)
    tutorial("out_camera_data_fisheye.json", W_, True, KF, DF)
    # Base64, D as float32 (dt f): the values are the floats.
    tutorial("base64.xml", B64, False, K1, D1.T.astype(np.float32))
    tutorial("base64.yml", B64, False, K1, D1.T.astype(np.float32))
    tutorial("base64.json", B64, False, K1, D1.T.astype(np.float32))
    tutorial("float32.xml", W_, False, K1.astype(np.float32), D1.astype(np.float32))

    # opencv_interactive-calibration's cameraParameters.xml (apps/interactive-calibration,
    # CalibDataControl::saveCurrentCameraParameters): cameraResolution is a cv::Size, [ W, H ].
    path = os.path.join(OUT, "interactive_calibration.xml")
    fs = cv2.FileStorage(path, W_)
    fs.write("calibrationDate", "Thu Dec 17 10:00:00 2026")
    fs.write("framesCount", 12)
    fs.startWriteStruct("cameraResolution", cv2.FileNode_SEQ | cv2.FileNode_FLOW)
    fs.write("", W)
    fs.write("", H)
    fs.endWriteStruct()
    fs.write("cameraMatrix", K2)
    fs.write("cameraMatrix_std_dev", np.array([[0.5], [0.5], [0.25], [0.25]]))
    fs.write("dist_coeffs", D2)
    fs.write("dist_coeffs_std_dev", np.array([[1e-3], [2e-3], [1e-4], [1e-4], [3e-3]]))
    fs.write("avg_reprojection_error", 0.25)
    fs.release()
    fs = cv2.FileStorage(path, cv2.FILE_STORAGE_READ)
    res = [int(fs.getNode("cameraResolution").at(k).real()) for k in range(2)]
    fs.release()
    expect("interactive_calibration.xml", "none", "pinhole", res[0], res[1], read_back(path, "cameraMatrix"),
           read_back(path, "dist_coeffs"))

    # GStreamer's cameraundistort settings (gst-plugins-bad ext/opencv/camerautils.cpp).
    fs = cv2.FileStorage(".xml", cv2.FILE_STORAGE_WRITE | cv2.FILE_STORAGE_MEMORY)
    fs.write("cameraMatrix", K2)
    fs.write("distCoeffs", D2)
    text = fs.releaseAndGetString()
    with open(os.path.join(OUT, "cameraundistort_settings.xml"), "w") as f:
        f.write(text)
    fs = cv2.FileStorage(text, cv2.FILE_STORAGE_READ | cv2.FILE_STORAGE_MEMORY)
    expect("cameraundistort_settings.xml", "none", "pinhole", 0, 0, fs.getNode("cameraMatrix").mat(),
           fs.getNode("distCoeffs").mat())

    # OpenCV's stereo sample (samples/cpp/stereo_calib.cpp): two files, no image size.
    R, _ = cv2.Rodrigues(np.array([0.0123, -0.0345, 0.0067]))
    T = np.array([[-0.1199], [0.0021], [0.0013]])
    R1, R2, P1, P2, Q, _, _ = cv2.stereoRectify(K1, D1, K2, D2, (W, H), R, T, flags=cv2.CALIB_ZERO_DISPARITY, alpha=1)
    ip, ep = os.path.join(OUT, "stereo_intrinsics.yml"), os.path.join(OUT, "stereo_extrinsics.yml")
    fs = cv2.FileStorage(ip, W_)
    for k, v in (("M1", K1), ("D1", D1), ("M2", K2), ("D2", D2)):
        fs.write(k, v)
    fs.release()
    fs = cv2.FileStorage(ep, W_)
    for k, v in (("R", R), ("T", T), ("R1", R1), ("R2", R2), ("P1", P1), ("P2", P2), ("Q", Q)):
        fs.write(k, v)
    fs.release()
    pair = "stereo_intrinsics.yml,stereo_extrinsics.yml"
    expect(pair, "left", "pinhole", 0, 0, read_back(ip, "M1"), read_back(ip, "D1"), read_back(ep, "R1"), read_back(ep, "P1"))
    expect(pair, "right", "pinhole", 0, 0, read_back(ip, "M2"), read_back(ip, "D2"), read_back(ep, "R2"), read_back(ep, "P2"))

    # ROS camera_calibration's ost.txt (Calibrator.lrost, as MonoCalibrator.ost / StereoCalibrator.ost).
    Pm = np.hstack([K1 * [[0.9], [0.9], [1]], np.zeros((3, 1))])
    mono = Calibrator.lrost("narrow_stereo", D1.T, K1, np.eye(3), Pm, (W, H))
    stereo = (Calibrator.lrost("narrow_stereo/left", D1.T, K1, R1, P1, (W, H)) +
              Calibrator.lrost("narrow_stereo/right", D2.T, K2, R2, P2, (W, H)))
    for name, text in (("ost.txt", mono), ("ost_stereo.txt", stereo)):
        path = os.path.join(OUT, name)
        with open(path, "w") as f:
            f.write(text)
        # readCalibration chooses its parser by the extension: .ini is the ost.txt format.
        with tempfile.TemporaryDirectory() as tmp:
            ini = os.path.join(tmp, "ost.ini")
            with open(ini, "w") as f:
                f.write(text)
            cam_name, info = camera_calibration_parsers.readCalibration(ini)
        assert info.width == W and info.height == H, (name, info.width, info.height)
        first = "narrow_stereo" if name == "ost.txt" else "narrow_stereo/left"
        assert cam_name == first, cam_name
        sides = (("none", first),) if name == "ost.txt" else (("left", first), ("right", "narrow_stereo/right"))
        for side, section in sides:
            b = ost_blocks(text, section)
            if section == first:  # what ROS reads, to its parser's (last-bit) precision
                for key, ros in (("camera matrix", info.K), ("distortion", info.D), ("rectification", info.R),
                                 ("projection", info.P)):
                    assert np.allclose(b[key], ros, rtol=1e-15, atol=1e-18), (name, key, b[key], ros)
            expect(name, side, "pinhole", W, H, np.reshape(b["camera matrix"], (3, 3)), b["distortion"],
                   np.reshape(b["rectification"], (3, 3)), np.reshape(b["projection"], (3, 4)))

    # camera_calibration_parsers' convert (camera-calibration-parsers-tools): ost.txt -> .ini
    # (writeCalibrationIni) and -> camera_info YAML (writeCalibrationYml).
    with tempfile.TemporaryDirectory() as tmp:
        src = os.path.join(tmp, "ost.ini")
        with open(src, "w") as f:
            f.write(mono)
        for name in ("ros_convert.ini", "ros_convert.yaml"):
            path = os.path.join(OUT, name)
            subprocess.run([CONVERT, src, path], check=True, capture_output=True)
            cam_name, info = camera_calibration_parsers.readCalibration(path)
            assert cam_name == "narrow_stereo" and info.width == W and info.height == H, (name, cam_name)
            if name.endswith(".ini"):
                with open(path) as f:
                    b = ost_blocks(f.read(), "narrow_stereo")
                for key, ros in (("camera matrix", info.K), ("distortion", info.D), ("rectification", info.R),
                                 ("projection", info.P)):
                    assert np.allclose(b[key], ros, rtol=1e-15, atol=1e-18), (name, key, b[key], ros)
                K, D, R, P = b["camera matrix"], b["distortion"], b["rectification"], b["projection"]
            else:  # yaml-cpp reads its numbers exactly
                K, D, R, P = info.K, info.D, info.R, info.P
            expect(name, "none", "pinhole", W, H, np.reshape(K, (3, 3)), D, np.reshape(R, (3, 3)), np.reshape(P, (3, 4)))

    with open(os.path.join(OUT, "expected.txt"), "w") as f:
        f.write("# written by tests/rt_resample/reference/calib_format_files.py (cv2 %s); see there\n" % cv2.__version__)
        f.write("\n".join(cases) + "\n")

    # --remap map files: a 3x4 map, x = 10 + i + 0.25 j, y = 20 + 0.5 i + j (i column, j row).
    j, i = np.mgrid[0:3, 0:4].astype(np.float32)
    mx, my = 10 + i + 0.25 * j, 20 + 0.5 * i + j
    np.save(os.path.join(OUT, "map_3x4.npy"), np.dstack((mx, my)).astype(np.float32))
    np.save(os.path.join(OUT, "map_3x4_x.npy"), mx)
    np.save(os.path.join(OUT, "map_3x4_y.npy"), my)
    np.save(os.path.join(OUT, "map_3x4_f8.npy"), np.dstack((mx, my)).astype(np.float64))
    np.save(os.path.join(OUT, "map_3x4_fortran.npy"), np.asfortranarray(np.dstack((mx, my))))
    np.save(os.path.join(OUT, "map_3x4_planar.npy"), np.stack((mx, my)))
    cv2.imwrite(os.path.join(OUT, "map_3x4_x.pfm"), mx)
    cv2.imwrite(os.path.join(OUT, "map_3x4_y.pfm"), my)
    # cv2's BGR order: dstack((x, y, 0)) lands in the file as (0, y, x): must be refused.
    cv2.imwrite(os.path.join(OUT, "map_3x4_cv2_bgr.pfm"), np.dstack((mx, my, np.zeros_like(mx))))
    # ... and dstack((0, y, x)) is the right way to write x, y, 0 with cv2.
    cv2.imwrite(os.path.join(OUT, "map_3x4_cv2_rgb.pfm"), np.dstack((np.zeros_like(mx), my, mx)))
    # A header declaring a 100000 x 100000 x 2 array over 96 bytes of data.
    with open(os.path.join(OUT, "map_huge_header.npy"), "wb") as f:
        np.lib.format.write_array_header_1_0(f, {"descr": "<f4", "fortran_order": False, "shape": (99999, 99999, 2)})
        f.write(np.dstack((mx, my)).astype(np.float32).tobytes())
    return 0


if __name__ == "__main__":
    sys.exit(main())
