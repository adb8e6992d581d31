// optimal_new_camera_matrix / with_alpha (the `alpha` of rt-warp, rt-camera and the GStreamer
// element): against cv2's own matrices (tests/data/calib/new_camera_matrix_cv2.txt, written once
// by cv2_new_camera_matrix.py), and properties that need no OpenCV.
#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "rt_resample/camera_model.h"
#include "rt_resample/warps.h"

using namespace rt_resample;

namespace {

// The source tree's tests/data (not from __FILE__: ccache's base_dir makes it relative to the
// build folder, and the test may run from another).
std::string data_path(const std::string& name) { return std::string(QIWARP_TEST_DATA_DIR) + "/" + name; }

struct Cv2Case {
  CameraModel camera;
  double alpha = 0;
  std::array<double, 9> P{};
  std::string line;
};

void read_matrix(std::istringstream& in, const char* tag, std::array<double, 9>* m) {
  std::string t;
  in >> t;
  REQUIRE(t == tag);
  for (double& v : *m) in >> v;
}

std::vector<Cv2Case> read_cv2_cases() {
  std::ifstream file(data_path("calib/new_camera_matrix_cv2.txt"));
  REQUIRE(file.good());
  std::vector<Cv2Case> cases;
  std::string line;
  while (std::getline(file, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream in(line);
    Cv2Case c;
    c.line = line.substr(0, line.find(" K "));
    std::string model, tag;
    int n = 0;
    in >> model >> c.camera.width >> c.camera.height >> c.alpha;
    c.camera.model = model == "fisheye" ? LensModel::kFisheye : LensModel::kPinhole;
    read_matrix(in, "K", &c.camera.K);
    in >> tag >> n;
    REQUIRE(tag == "D");
    c.camera.distortion.resize(std::size_t(n));
    for (double& d : c.camera.distortion) in >> d;
    read_matrix(in, "R", &c.camera.R);
    read_matrix(in, "P", &c.P);
    REQUIRE(!in.fail());
    cases.push_back(c);
  }
  return cases;
}

CameraModel pinhole(int w, int h, double fx, double fy, double cx, double cy, std::vector<double> d) {
  CameraModel c;
  c.K = {fx, 0, cx, 0, fy, cy, 0, 0, 1};
  c.distortion = std::move(d);
  c.width = w;
  c.height = h;
  return c;
}

// The barrel camera of tests/data/calib/pinhole5_512.yml and a pincushion one, both with the
// principal point off-centre.
CameraModel barrel() { return pinhole(512, 512, 430, 430, 255.5, 255.5, {-0.30, 0.12, 0.0005, -0.0008, -0.02}); }
CameraModel pincushion() { return pinhole(800, 600, 700, 650, 402.5, 297, {0.15, 0.02, -0.001, 0.0007, 0.001}); }
// Skew, which this project honours and OpenCV ignores (camera_model.h).
CameraModel skewed_barrel() {
  CameraModel c = barrel();
  c.K[1] = 4.0;
  return c;
}

// The normalized point that distort_point takes to pixel (u, v), by Newton's method to
// convergence (independent of the implementation's fixed 5-iteration undistortion).
Point2 undistort_exactly(const CameraModel& c, double u, double v) {
  double x = (u - c.K[2]) / c.K[0], y = (v - c.K[5]) / c.K[4];
  for (int i = 0; i < 100; ++i) {
    const Point2 p = distort_point(c, x, y);
    const double ex = p.x - u, ey = p.y - v;
    if (std::fabs(ex) < 1e-10 && std::fabs(ey) < 1e-10) return {x, y};
    const double h = 1e-7;
    const Point2 px = distort_point(c, x + h, y), py = distort_point(c, x, y + h);
    const double a = (px.x - p.x) / h, b = (py.x - p.x) / h, cc = (px.y - p.y) / h, d = (py.y - p.y) / h;
    const double det = a * d - b * cc;
    x -= (d * ex - b * ey) / det;
    y -= (-cc * ex + a * ey) / det;
  }
  FAIL("undistort_exactly did not converge at " << u << ", " << v);
  return {x, y};
}

// How far outside [0, W-1] x [0, H-1] (pixels, 0 when inside) the point is.
double outside_by(Point2 p, int w, int h) {
  const double dx = std::max({0.0, -p.x, p.x - (w - 1)});
  const double dy = std::max({0.0, -p.y, p.y - (h - 1)});
  return std::max(dx, dy);
}

// Max distance outside the source image of the output border pixels of with_alpha(camera, 0).
double alpha0_excess(const CameraModel& camera) {
  const CameraModel c = with_alpha(camera, 0);
  const PointMap map = undistort_rectify_map(c);
  const int w = camera.width, h = camera.height;
  double worst = 0;
  for (int x = 0; x < w; ++x) {
    worst = std::max(worst, outside_by(map({double(x), 0.0}), w, h));
    worst = std::max(worst, outside_by(map({double(x), double(h - 1)}), w, h));
  }
  for (int y = 0; y < h; ++y) {
    worst = std::max(worst, outside_by(map({0.0, double(y)}), w, h));
    worst = std::max(worst, outside_by(map({double(w - 1), double(y)}), w, h));
  }
  return worst;
}

// Max distance outside the output image of the source border pixels under with_alpha(camera, 1).
double alpha1_excess(const CameraModel& camera) {
  const CameraModel c = with_alpha(camera, 1);
  const auto& P = c.P;
  const int w = camera.width, h = camera.height;
  double worst = 0;
  auto check = [&](double u, double v) {
    const Point2 n = undistort_exactly(camera, u, v);
    worst = std::max(worst, outside_by({P[0] * n.x + P[1] * n.y + P[2], P[4] * n.y + P[5]}, w, h));
  };
  for (int x = 0; x < w; ++x) {
    check(x, 0);
    check(x, h - 1);
  }
  for (int y = 0; y < h; ++y) {
    check(0, y);
    check(w - 1, y);
  }
  return worst;
}

}  // namespace

TEST_CASE("optimal_new_camera_matrix equals cv2.getOptimalNewCameraMatrix / fisheye estimate (4.6)") {
  const std::vector<Cv2Case> cases = read_cv2_cases();
  REQUIRE(cases.size() == 56);  // 11 pinhole + 3 fisheye cameras, 4 alphas each
  // Tolerance: the implementation replicates OpenCV's operations, float roundings included, so
  // the difference is the order of double summations (a few ulps, ~1e-15 relative). 1e-9 leaves
  // room for another libm or FMA contraction while still catching any change of algorithm (the
  // W - 1 grid or a double-precision rectangle would differ by ~1e-3 and ~1e-8).
  double worst = 0;
  int pinholes = 0, fisheyes = 0;
  for (const Cv2Case& c : cases) {
    CAPTURE(c.line);
    const std::array<double, 9> p = optimal_new_camera_matrix(c.camera, c.alpha);
    for (int i = 0; i < 9; ++i) {
      const double scale = std::max(1.0, std::fabs(c.P[std::size_t(i)]));
      const double d = std::fabs(p[std::size_t(i)] - c.P[std::size_t(i)]) / scale;
      worst = std::max(worst, d);
      CHECK(d <= 1e-9);
    }
    (c.camera.model == LensModel::kFisheye ? fisheyes : pinholes)++;
  }
  MESSAGE("max relative difference from cv2: " << worst << " over " << pinholes << " pinhole and "
                                                 << fisheyes << " fisheye cases");
  CHECK(pinholes == 44);
  CHECK(fisheyes == 12);
}

TEST_CASE("alpha 0 keeps only valid pixels: every output border pixel maps into the source") {
  // Margin: OpenCV samples the source border on a 9 x 9 grid reaching x = W and y = H (one pixel
  // beyond the last pixel centre W - 1, H - 1), so its inner rectangle can reach 1 px past the
  // image on the right and bottom; between the 9 samples of a side the undistorted border bows
  // by a small fraction of a pixel more. 1.25 px covers both and still fails for any gross error.
  for (const CameraModel& cam : {barrel(), pincushion(), skewed_barrel()}) {
    const double e = alpha0_excess(cam);
    MESSAGE("k1 " << cam.distortion[0] << ", skew " << cam.K[1] << ": output border beyond the source by " << e << " px at most");
    CHECK(e <= 1.25);
  }
}

TEST_CASE("alpha 1 keeps every source pixel: every source border pixel lands in the output") {
  // Margin: the outer rectangle spans the 81 grid points, which reach W and H (beyond the last
  // pixel centres), but OpenCV undistorts them with 5 fixed iterations: for strong barrel
  // distortion the corners are not converged and the rectangle falls short of them (0.15 px for
  // k1 = -0.3, measured against a converged Newton solve); between samples a border may also bulge
  // a little past the sampled extremes. 0.25 px covers both.
  for (const CameraModel& cam : {barrel(), pincushion(), skewed_barrel()}) {
    const double e = alpha1_excess(cam);
    MESSAGE("k1 " << cam.distortion[0] << ", skew " << cam.K[1] << ": source border beyond the output by " << e << " px at most");
    CHECK(e <= 0.25);
  }
}

TEST_CASE("with_alpha: alpha < 0 keeps P, alpha in [0, 1] sets it, R and the rest stay") {
  CameraModel cam = barrel();
  const CameraModel same = with_alpha(cam, -1);
  CHECK(same.P == cam.P);  // all zero: K, the front ends' default
  cam.P = {400, 0, 250, 0, 401, 252, 0, 0, 1};
  CHECK(with_alpha(cam, -1).P == cam.P);
  CHECK(with_alpha(cam, -std::numeric_limits<double>::infinity()).P == cam.P);
  cam.R = {0.99980001666, -0.019998666, 0, 0.019998666, 0.99980001666, 0, 0, 0, 1};
  const CameraModel a = with_alpha(cam, 0.5);
  CHECK(a.P == optimal_new_camera_matrix(cam, 0.5));
  CHECK(a.R == cam.R);
  CHECK(a.K == cam.K);
  CHECK(a.distortion == cam.distortion);
  CHECK(a.width == cam.width);
  // Focal length decreases monotonically from alpha 0 (crop) to 1 (everything) for barrel.
  CHECK(optimal_new_camera_matrix(cam, 0)[0] > optimal_new_camera_matrix(cam, 1)[0]);
}

TEST_CASE("optimal_new_camera_matrix refuses bad alpha, an unknown size and an invalid camera") {
  const CameraModel cam = barrel();
  for (double alpha : {-0.01, 1.01, std::nan(""), std::numeric_limits<double>::infinity()}) {
    CAPTURE(alpha);
    CHECK_THROWS_AS(optimal_new_camera_matrix(cam, alpha), std::invalid_argument);
  }
  CHECK_THROWS_AS(with_alpha(cam, std::nan("")), std::invalid_argument);
  CHECK_THROWS_AS(with_alpha(cam, 2), std::invalid_argument);
  for (int which = 0; which < 2; ++which) {
    CameraModel unknown = cam;
    (which == 0 ? unknown.width : unknown.height) = 0;
    CHECK_THROWS_WITH_AS(optimal_new_camera_matrix(unknown, 0.5), doctest::Contains("size is unknown"),
                         std::invalid_argument);
    CHECK_THROWS_AS(with_alpha(unknown, 0), std::invalid_argument);
    CHECK_NOTHROW(with_alpha(unknown, -1));  // the file's P needs no size
  }
  CameraModel bad = cam;
  bad.distortion = {0.1, 0.2, 0.3};
  CHECK_THROWS_AS(optimal_new_camera_matrix(bad, 0), std::invalid_argument);
  CameraModel fisheye = cam;
  fisheye.model = LensModel::kFisheye;
  fisheye.distortion = {0.05, -0.01, 0.004, -0.0008};
  CHECK_NOTHROW(optimal_new_camera_matrix(fisheye, 0.5));
}
