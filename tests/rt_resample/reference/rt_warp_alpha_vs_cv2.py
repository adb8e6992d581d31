#!/usr/bin/python3
"""rt-warp --alpha / --balance / --remap against cv2 (test-only reference) on a smooth image:
  pinhole --alpha A  vs  cv2.getOptimalNewCameraMatrix(K, D, size, A) + initUndistortRectifyMap + remap
  fisheye --balance B vs cv2.fisheye.estimateNewCameraMatrixForUndistortRectify + fisheye maps + remap
  --remap MAP.npy / X.npy,Y.npy (cv2's own maps, CV_32FC2 / CV_32FC1) vs cv2.remap
Different kernels (rt-warp's default vs INTER_CUBIC) on a smooth image differ by < 4e-3 of the range;
the maps alone are compared tightly: rt-warp --undistort --alpha A against rt-warp --remap with cv2's
own map (< 1e-4: float32 map rounding). A wrong new camera matrix (the file's K, without --alpha)
differs by far more, also checked.
Usage: rt_warp_alpha_vs_cv2.py RT_WARP. Exit 77 (CTest skip) without cv2.
"""
import os
import subprocess
import sys
import tempfile

try:
    import cv2
    import numpy as np
except ImportError:
    print("cv2 / numpy not installed: skipped")
    sys.exit(77)

W, H = 160, 120
TOL = 4e-3    # rt-warp vs cv2.remap, different kernels (cv2 also rounds positions to 1/32 pixel)
TIGHT = 1e-5  # rt-warp --reference: --undistort --alpha vs --remap with cv2's map: the maps alone


def smooth_image():
    y, x = np.mgrid[0:H, 0:W].astype(np.float64)
    return (0.5 + 0.2 * np.sin(x / 9.0) * np.cos(y / 11.0) + 0.1 * np.cos((x + 2 * y) / 17.0)).astype(np.float32)


def run(rt_warp, *args, status=0):
    r = subprocess.run([rt_warp, "--quiet", "--overwrite", *args], capture_output=True, text=True)  # reruns into out.pfm
    if r.returncode != status:
        sys.exit("rt-warp %s: status %d (expected %d): %s" % (" ".join(args), r.returncode, status, r.stderr))
    return r.stderr


def inside(m1, m2, margin=4):
    return (m1 >= margin) & (m1 <= W - 1 - margin) & (m2 >= margin) & (m2 <= H - 1 - margin)


def compare(name, ours, ref, mask):
    d = np.abs(ours.astype(np.float64) - ref.astype(np.float64))[mask]
    assert mask.sum() > 0.3 * W * H, (name, mask.sum())
    print("%-44s max |difference| = %.2e over %d pixels" % (name, d.max(), mask.sum()))
    return d.max()


def main():
    rt_warp = sys.argv[1]
    img = smooth_image()
    failures = []
    # rt-warp with the real-time engine has --reference; before it, rt-warp is the reference path.
    helptext = subprocess.run([rt_warp, "--help"], capture_output=True, text=True).stdout
    ref_path = ["--reference"] if "--reference" in helptext else []
    with tempfile.TemporaryDirectory() as tmp:
        src = os.path.join(tmp, "in.pfm")
        cv2.imwrite(src, img)

        def write_calib(name, K, D, fisheye):
            p = os.path.join(tmp, name)
            fs = cv2.FileStorage(p, cv2.FILE_STORAGE_WRITE)
            fs.write("image_width", W)
            fs.write("image_height", H)
            fs.write("fisheye_model", 1 if fisheye else 0)
            fs.write("camera_matrix", K)
            fs.write("distortion_coefficients", D)
            fs.release()
            return p

        def warp(*args):
            out = os.path.join(tmp, "out.pfm")
            run(rt_warp, "--border", "clamp", *args, src, out)
            return cv2.imread(out, cv2.IMREAD_UNCHANGED)

        def cv2_remap(m1, m2):
            return cv2.remap(img, m1, m2, cv2.INTER_CUBIC, borderMode=cv2.BORDER_REPLICATE)

        def same_map(name, args, m1, m2):
            # The reference path (exact positions; the engine rounds them to 1/256 pixel).
            p = os.path.join(tmp, "cv2map.npy")
            np.save(p, np.dstack((m1, m2)).astype(np.float32))
            ours = warp(*ref_path, *args)
            if compare(name + " vs --remap cv2 map", ours, warp(*ref_path, "--remap", p), inside(m1, m2)) > TIGHT:
                failures.append(name + ": not cv2's map")

        # Pinhole, barrel distortion.
        K = np.array([[150.0, 0, 81.3], [0, 148.5, 58.9], [0, 0, 1]])
        D = np.array([[-0.32, 0.11, 0.0012, -0.0008, -0.015]])
        cal = write_calib("pin.yml", K, D, False)
        for alpha in (0.0, 0.5, 1.0):
            newK, _ = cv2.getOptimalNewCameraMatrix(K, D, (W, H), alpha)
            m1, m2 = cv2.initUndistortRectifyMap(K, D, None, newK, (W, H), cv2.CV_32FC1)
            ref = cv2_remap(m1, m2)
            ours = warp("--undistort", cal, "--alpha", str(alpha))
            if compare("pinhole --alpha %g" % alpha, ours, ref, inside(m1, m2)) > TOL:
                failures.append("pinhole alpha %g" % alpha)
            same_map("pinhole --alpha %g" % alpha, ["--undistort", cal, "--alpha", str(alpha)], m1, m2)
            if alpha == 0.0:
                plain = warp("--undistort", cal)  # new camera matrix K: a different image
                if compare("pinhole without --alpha", plain, ref, inside(m1, m2)) < 20 * TOL:
                    failures.append("without --alpha the output should differ from alpha 0")
                # --remap with cv2's own maps: one (H, W, 2) .npy, or two (H, W) .npy files.
                xy = os.path.join(tmp, "map.npy")
                np.save(xy, np.dstack((m1, m2)).astype(np.float32))
                mx, my = os.path.join(tmp, "mx.npy"), os.path.join(tmp, "my.npy")
                np.save(mx, m1)
                np.save(my, m2)
                one = warp("--remap", xy)
                if compare("--remap map.npy", one, ref, inside(m1, m2)) > TOL:
                    failures.append("--remap npy")
                two = warp("--remap", mx + "," + my)
                if not np.array_equal(one, two):
                    failures.append("--remap X,Y differs from --remap XY")
                m12, _ = cv2.initUndistortRectifyMap(K, D, None, newK, (W, H), cv2.CV_32FC2)
                np.save(xy, m12)
                if not np.array_equal(warp("--remap", xy), one):
                    failures.append("--remap of cv2's CV_32FC2 map differs")

        # Fisheye, --balance (and --alpha, the same number).
        KF = np.array([[62.0, 0, 79.6], [0, 61.7, 60.2], [0, 0, 1]])
        DF = np.array([[-0.021], [0.034], [-0.012], [0.002]])
        calf = write_calib("fish.yml", KF, DF, True)
        for balance in (0.0, 0.6):
            newK = cv2.fisheye.estimateNewCameraMatrixForUndistortRectify(KF, DF, (W, H), np.eye(3), balance=balance)
            m1, m2 = cv2.fisheye.initUndistortRectifyMap(KF, DF, np.eye(3), newK, (W, H), cv2.CV_32FC1)
            ref = cv2_remap(m1, m2)
            ours = warp("--undistort", calf, "--balance", str(balance))
            if compare("fisheye --balance %g" % balance, ours, ref, inside(m1, m2)) > TOL:
                failures.append("fisheye balance %g" % balance)
            same_map("fisheye --balance %g" % balance, ["--undistort", calf, "--balance", str(balance)], m1, m2)
            if not np.array_equal(ours, warp("--undistort", calf, "--alpha", str(balance))):
                failures.append("--alpha and --balance differ for fisheye")

        # Refusals.
        for args, status, says in (
            (["--undistort", cal, "--balance", "0.5"], 2, "use --alpha"),
            (["--undistort", cal, "--alpha", "1.5"], 2, "--alpha: wants a number in 0..1"),
            (["--alpha", "0.5"], 2, "only applies with --undistort"),
            (["--undistort", cal, "--alpha", "0", "--balance", "0"], 2, "given twice"),
        ):
            err = run(rt_warp, *args, src, os.path.join(tmp, "x.pfm"), status=status)
            if says not in err:
                failures.append("%s: %r lacks %r" % (args, err, says))
        bgr = os.path.join(tmp, "bgr.pfm")
        cv2.imwrite(bgr, np.dstack((m1, m2, np.zeros_like(m1))))
        err = run(rt_warp, "--remap", bgr, src, os.path.join(tmp, "x.pfm"), status=1)
        if "BGR" not in err:
            failures.append("cv2 BGR PFM map: %r" % err)
    if failures:
        print("FAILED:", *failures, sep="\n  ")
        return 1
    print("ok")
    return 0


if __name__ == "__main__":
    sys.exit(main())
