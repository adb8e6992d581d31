// Camera maps against OpenCV 4.6's initUndistortRectifyMap / fisheye::initUndistortRectifyMap
// (OpenCV is a test-only reference here), through calibration files OpenCV's own FileStorage writes.
#include <doctest/doctest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <string>

#include "rt_resample/calibration.h"
#include "rt_resample/camera_model.h"
#include "rt_resample/warps.h"

using namespace rt_resample;

namespace {

const cv::Size kSize(640, 480);

std::string temp_path(const std::string& name) {
  return "/tmp/qiwarp_cv_" + std::to_string(::getpid()) + "_" + name;
}

// Max coordinate difference between our map and OpenCV's over the pixels both map.
double max_difference(const CoordMap& ours, const cv::Mat& mx, const cv::Mat& my, int* compared) {
  double d = 0;
  *compared = 0;
  for (int y = 0; y < ours.height; ++y)
    for (int x = 0; x < ours.width; ++x) {
      const std::size_t i = std::size_t(y) * ours.width + x;
      if (ours.x[i] == kOutsideCoordinate) continue;
      const float cx = mx.at<float>(y, x), cy = my.at<float>(y, x);
      if (!std::isfinite(cx) || !std::isfinite(cy)) continue;
      d = std::fmax(d, std::fmax(std::fabs(ours.x[i] - cx), std::fabs(ours.y[i] - cy)));
      ++*compared;
    }
  return d;
}

Calibration write_and_read(const std::string& file, const cv::Mat& K, const cv::Mat& D, const cv::Mat& R,
                           const cv::Mat& P, CalibrationRequest req = {}) {
  {
    cv::FileStorage fs(file, cv::FileStorage::WRITE);
    fs << "image_width" << kSize.width << "image_height" << kSize.height;
    fs << "camera_matrix" << K << "distortion_coefficients" << D;
    if (!R.empty()) fs << "R" << R;
    if (!P.empty()) fs << "P" << P;
  }
  Calibration c = read_calibration(file, req);
  std::remove(file.c_str());
  return c;
}

cv::Mat camera_matrix() { return (cv::Mat_<double>(3, 3) << 520.5, 0, 318.2, 0, 515.25, 243.7, 0, 0, 1); }

cv::Mat small_rotation() {
  cv::Mat R;
  cv::Rodrigues(cv::Vec3d(0.02, -0.03, 0.01), R);
  return R;
}

cv::Mat new_projection() { return (cv::Mat_<double>(3, 3) << 480, 0, 325, 0, 480, 238, 0, 0, 1); }

void check_pinhole(const std::vector<double>& coeffs, const char* ext) {
  const cv::Mat K = camera_matrix(), D = cv::Mat(coeffs).reshape(1, 1).clone(), R = small_rotation(),
                P = new_projection();
  cv::Mat mx, my;
  cv::initUndistortRectifyMap(K, D, R, P, kSize, CV_32FC1, mx, my);
  const Calibration c = write_and_read(temp_path(std::string("pinhole") + ext), K, D, R, P);
  REQUIRE(c.camera.model == LensModel::kPinhole);
  REQUIRE(c.camera.distortion.size() == coeffs.size());
  const CoordMap ours = sample_map(kSize.width, kSize.height, undistort_rectify_map(c.camera));
  int n = 0;
  const double d = max_difference(ours, mx, my, &n);
  MESSAGE((std::to_string(coeffs.size()) + " coefficients (" + ext + "): max difference ") << d << " px over " << n << " pixels");
  
  CHECK(n == kSize.area());
  CHECK(d <= 1e-3);
}

}  // namespace

TEST_CASE("pinhole maps with 4, 5, 8, 12 and 14 coefficients agree with OpenCV to 1e-3 px") {
  check_pinhole({-0.28, 0.093, -0.001, 0.0015}, ".yml");
  check_pinhole({-0.28, 0.093, -0.001, 0.0015, -0.02}, ".yml");
  check_pinhole({-0.28, 0.093, -0.001, 0.0015, -0.02, 0.05, 0.01, -0.003}, ".json");
  check_pinhole({0.1, -0.05, 0.001, -0.002, 0.01, 0.2, -0.04, 0.01, 0.002, -0.001, 0.0015, 0.0005}, ".yml");
  check_pinhole({0.1, -0.05, 0.001, -0.002, 0.01, 0.2, -0.04, 0.01, 0.002, -0.001, 0.0015, 0.0005,
                 0.01, -0.015}, ".yml");
}

TEST_CASE("fisheye maps agree with OpenCV to 1e-3 px (4 coefficients decided by --model)") {
  const cv::Mat K = camera_matrix(), R = small_rotation(), P = new_projection();
  const cv::Mat D = (cv::Mat_<double>(1, 4) << 0.05, -0.01, 0.004, -0.0008);
  cv::Mat mx, my;
  cv::fisheye::initUndistortRectifyMap(K, D, R, P, kSize, CV_32FC1, mx, my);
  CalibrationRequest req;
  req.model = LensModel::kFisheye;
  const Calibration c = write_and_read(temp_path("fisheye.yml"), K, D, R, P, req);
  REQUIRE(c.camera.model == LensModel::kFisheye);
  const CoordMap ours = sample_map(kSize.width, kSize.height, undistort_rectify_map(c.camera));
  int n = 0;
  const double d = max_difference(ours, mx, my, &n);
  MESSAGE("fisheye: max difference " << d << " px over " << n << " pixels");
  CHECK(n == kSize.area());
  CHECK(d <= 1e-3);
  // Without --model the same file is read as pinhole, and the reader says so.
  const Calibration p = write_and_read(temp_path("fisheye2.yml"), K, D, R, P);
  CHECK(p.camera.model == LensModel::kPinhole);
  CHECK(p.notes.size() == 1);
}

TEST_CASE("a stereo pair rectified by cv::stereoRectify: FILE:left and FILE:right agree with OpenCV") {
  const cv::Mat M1 = camera_matrix();
  const cv::Mat M2 = (cv::Mat_<double>(3, 3) << 525, 0, 322, 0, 523, 238, 0, 0, 1);
  const cv::Mat D1 = (cv::Mat_<double>(1, 5) << -0.25, 0.08, 0.001, -0.0005, -0.01);
  const cv::Mat D2 = (cv::Mat_<double>(1, 5) << -0.22, 0.06, -0.0008, 0.0007, 0.0);
  cv::Mat R;
  cv::Rodrigues(cv::Vec3d(0.01, 0.02, -0.005), R);
  const cv::Mat T = (cv::Mat_<double>(3, 1) << -0.12, 0.002, 0.001);
  cv::Mat R1, R2, P1, P2, Q;
  cv::stereoRectify(M1, D1, M2, D2, kSize, R, T, R1, R2, P1, P2, Q, cv::CALIB_ZERO_DISPARITY, 0);
  const std::string file = temp_path("stereo.yml");
  {
    cv::FileStorage fs(file, cv::FileStorage::WRITE);
    fs << "M1" << M1 << "D1" << D1 << "M2" << M2 << "D2" << D2 << "R" << R << "T" << T << "R1" << R1 << "R2"
       << R2 << "P1" << P1 << "P2" << P2 << "Q" << Q;
  }
  for (int side = 0; side < 2; ++side) {
    cv::Mat mx, my;
    if (side == 0) cv::initUndistortRectifyMap(M1, D1, R1, P1, kSize, CV_32FC1, mx, my);
    else cv::initUndistortRectifyMap(M2, D2, R2, P2, kSize, CV_32FC1, mx, my);
    CalibrationRequest req;
    req.side = side == 0 ? StereoSide::kLeft : StereoSide::kRight;
    const Calibration c = read_calibration(file, req);
    const CoordMap ours = sample_map(kSize.width, kSize.height, undistort_rectify_map(c.camera));
    int n = 0;
    const double d = max_difference(ours, mx, my, &n);
    MESSAGE((std::string(side ? "right" : "left") + ": max difference ") << d << " px over " << n << " pixels");
    CHECK(n == kSize.area());
    CHECK(d <= 1e-3);
  }
  std::remove(file.c_str());
}
