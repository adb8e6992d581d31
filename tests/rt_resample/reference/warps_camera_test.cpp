// Warp maps, camera models and calibration parsing against closed forms and exact predicates.
#include <doctest/doctest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "rt_resample/calibration.h"
#include "rt_resample/camera_model.h"
#include "rt_resample/quality.h"
#include "rt_resample/reference.h"
#include "rt_resample/warps.h"
#include "test_kernels.h"

using namespace rt_resample;

TEST_CASE("rotation: positive degrees turn the content counter-clockwise on screen") {
  // A point right of the centre moves up (y decreases) under +90 degrees.
  const PointMap m = projective_map(rotation(90, 10, 20), 21, 41);
  const Point2 src = m({10, 19});  // the output pixel above the centre shows ...
  CHECK(src.x == doctest::Approx(11));  // ... the input pixel right of the centre
  CHECK(src.y == doctest::Approx(20));
  const Point2 c = m({10, 20});
  CHECK(c.x == doctest::Approx(10));
  CHECK(c.y == doctest::Approx(20));
}

TEST_CASE("translation, affine, homography and resize maps") {
  const PointMap t = projective_map(translation(2.5, -1), 10, 10);
  CHECK(t({4, 4}).x == doctest::Approx(1.5));  // out(x) = in(x - d)
  CHECK(t({4, 4}).y == doctest::Approx(5));
  const Projective a = affine(2, 0.5, 3, -0.25, 1.5, -2);
  const PointMap am = projective_map(a, 10, 10);
  const Point2 q = am({7, 3});
  CHECK(2 * q.x + 0.5 * q.y + 3 == doctest::Approx(7));
  CHECK(-0.25 * q.x + 1.5 * q.y - 2 == doctest::Approx(3));
  CHECK_THROWS_AS(projective_map(affine(1, 2, 0, 2, 4, 0), 10, 10), std::invalid_argument);
  CHECK_THROWS_AS(projective_map(affine(1, 0, NAN, 0, 1, 0), 10, 10), std::invalid_argument);
  // A homography whose horizon crosses the output: pixels beyond it have no preimage.
  const Projective h = homography({1, 0, 0, 0, 1, 0, 0.01, 0, 1});
  const PointMap hm = projective_map(h, 50, 50);
  const Point2 ok = hm({10, 10});
  CHECK(ok.x / (1 + 0.01 * ok.x) == doctest::Approx(10).epsilon(1e-9));  // forward of the preimage
  const Point2 beyond = hm({150, 10});  // x' = x / (1 + 0.01 x) < 100 for every x on the image side
  CHECK(beyond.x == kOutsideCoordinate);
  const PointMap r = resize_map(4, 6, 2, 3);
  CHECK(r({0, 0}).x == doctest::Approx(0.5));
  CHECK(r({1, 2}).x == doctest::Approx(2.5));
  CHECK(r({1, 2}).y == doctest::Approx(4.5));
  CHECK_THROWS_AS(resize_map(4, 4, 0, 2), std::invalid_argument);
  CHECK_THROWS_AS(sample_map(0, 5, r), std::invalid_argument);
  CHECK_THROWS_AS(sample_map(1 << 20, 1 << 20, r), std::invalid_argument);
  CHECK_THROWS_AS(sample_map(3, 3, [](Point2) { return Point2{NAN, 0}; }), std::invalid_argument);
}

TEST_CASE("a 90-degree rotation of a square image with an interpolating kernel permutes the pixels") {
  auto k = testk::cardinal_bspline(3);
  const int n = 17;
  Image<double> img(n, n, 1);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) img.view().at(x, y) = std::sin(x * 1.3) * std::cos(y * 0.7) + 0.1 * x;
  Image<double> c = img, out(n, n, 1);
  reference::prefilter(c.view(), k->def, {});
  const CoordMap m = sample_map(n, n, projective_map(rotation(90, 0.5 * (n - 1), 0.5 * (n - 1)), n, n));
  reference::resample(c.view(), m, k->def, {}, out.view());
  // Counter-clockwise on screen: the input's right column becomes the output's top row.
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) CHECK(out.view().at(x, y) == doctest::Approx(img.view().at(n - 1 - y, x)).epsilon(1e-9));
}

TEST_CASE("camera maps: identity without distortion, closed-form fisheye, behind-camera pixels") {
  CameraModel cam;
  cam.K = {500, 0, 320, 0, 480, 240, 0, 0, 1};
  const PointMap id = undistort_rectify_map(cam);
  CHECK(id({100, 50}).x == doctest::Approx(100));
  CHECK(id({100, 50}).y == doctest::Approx(50));
  cam.model = LensModel::kFisheye;
  cam.distortion = {0, 0, 0, 0};
  const Point2 f = undistort_rectify_map(cam)({420, 240});
  const double r = 100.0 / 500;
  CHECK(f.x == doctest::Approx(320 + 500 * std::atan(r)));
  // Pinhole k1 alone: x_d = x (1 + k1 r^2).
  cam.model = LensModel::kPinhole;
  cam.distortion = {-0.2, 0, 0, 0, 0};
  const Point2 p = undistort_rectify_map(cam)({420, 240});
  CHECK(p.x == doctest::Approx(320 + 500 * r * (1 - 0.2 * r * r)));
  // A rectification rotating by 100 degrees about y puts part of the output behind the camera.
  const double a = 100 * M_PI / 180;
  cam.R = {std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a)};
  const CoordMap m = sample_map(64, 48, undistort_rectify_map(cam));
  int outside = 0;
  for (double x : m.x) outside += x == kOutsideCoordinate;
  CHECK(outside > 0);
  // Invalid models.
  CameraModel bad;
  bad.K = {0, 0, 320, 0, 480, 240, 0, 0, 1};
  CHECK(!validate_camera(bad).empty());
  bad.K = cam.K;
  bad.distortion = {0.1, 0.2, 0, 0, 0, 0};
  CHECK(validate_camera(bad).find("4, 5, 8, 12 or 14") != std::string::npos);
  bad.distortion = {};
  bad.R = {1, 0, 0, 0, 2, 0, 0, 0, 1};
  CHECK(!validate_camera(bad).empty());
  CHECK_THROWS_AS(undistort_rectify_map(bad), std::invalid_argument);
}

namespace {

const char kOpenCvYaml[] = R"(%YAML:1.0
---
calibration_time: "Sat 12 Dec 2026"
image_width: 640
image_height: 480
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 5.0e+02, 0., 3.195e+02, 0., 5.1e+02,
       2.395e+02, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -2.8e-01, 9.3e-02, -1.0e-03, 1.5e-03, 0. ]  # k1 k2 p1 p2 k3
avg_reprojection_error: 0.21
)";

const char kOpenCvJson[] = R"({
    "image_width": 640,
    "image_height": 480,
    "camera_matrix": { "type_id": "opencv-matrix", "rows": 3, "cols": 3, "dt": "d",
        "data": [ 500.0, 0.0, 319.5, 0.0, 510.0, 239.5, 0.0, 0.0, 1.0 ] },
    "distortion_coefficients": { "type_id": "opencv-matrix", "rows": 4, "cols": 1, "dt": "d",
        "data": [ 0.01, -0.002, 0.0003, -0.0001 ] }
})";

const char kRos[] = R"(image_width: 640
image_height: 480
camera_name: narrow_stereo
camera_matrix:
  rows: 3
  cols: 3
  data: [500.0, 0.0, 319.5, 0.0, 510.0, 239.5, 0.0, 0.0, 1.0]
distortion_model: equidistant
distortion_coefficients:
  rows: 1
  cols: 4
  data: [0.01, -0.002, 0.0003, -0.0001]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]
projection_matrix:
  rows: 3
  cols: 4
  data: [400.0, 0.0, 320.0, 0.0, 0.0, 400.0, 240.0, 0.0, 0.0, 0.0, 1.0, 0.0]
)";

const char kStereo[] = R"(%YAML:1.0
M1: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 500., 0., 320., 0., 500., 240., 0., 0., 1. ]
D1: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -0.1, 0.01, 0., 0., 0. ]
M2: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 510., 0., 330., 0., 510., 230., 0., 0., 1. ]
D2: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -0.12, 0.02, 0., 0., 0. ]
R1: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 1., 0., 0., 0., 1., 0., 0., 0., 1. ]
P2: !!opencv-matrix
   rows: 3
   cols: 4
   dt: d
   data: [ 450., 0., 300., -27000., 0., 450., 240., 0., 0., 0., 1., 0. ]
)";

Calibration parse(const std::string& text, StereoSide side = StereoSide::kNone,
                  std::optional<LensModel> model = std::nullopt) {
  CalibrationRequest r;
  r.side = side;
  r.model = model;
  return parse_calibration(text, "test", r);
}

std::string error_of(const std::string& text, StereoSide side = StereoSide::kNone,
                     std::optional<LensModel> model = std::nullopt) {
  try {
    parse(text, side, model);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

std::string replace(std::string s, const std::string& a, const std::string& b) {
  const std::size_t p = s.find(a);
  REQUIRE(p != std::string::npos);
  return s.replace(p, a.size(), b);
}

}  // namespace

TEST_CASE("calibration: OpenCV YAML, OpenCV JSON, ROS camera_info, stereo sides") {
  const Calibration y = parse(kOpenCvYaml);
  CHECK(y.camera.model == LensModel::kPinhole);
  CHECK(y.camera.K[2] == 319.5);
  CHECK(y.camera.K[5] == 239.5);
  REQUIRE(y.camera.distortion.size() == 5);
  CHECK(y.camera.distortion[3] == 1.5e-3);
  CHECK(y.camera.width == 640);
  CHECK(y.notes.empty());

  const Calibration j = parse(kOpenCvJson);
  CHECK(j.camera.model == LensModel::kPinhole);  // 4 coefficients, assumed pinhole, and said so
  REQUIRE(j.notes.size() == 1);
  CHECK(j.notes[0].find("assumed pinhole") != std::string::npos);
  CHECK(parse(kOpenCvJson, StereoSide::kNone, LensModel::kFisheye).camera.model == LensModel::kFisheye);
  CHECK(parse(kOpenCvJson, StereoSide::kNone, LensModel::kFisheye).notes.empty());

  const Calibration ros = parse(kRos);
  CHECK(ros.camera.model == LensModel::kFisheye);
  CHECK(ros.camera.P[0] == 400.0);
  CHECK(ros.camera.P[2] == 320.0);
  CHECK(ros.camera.P[8] == 1.0);
  CHECK(error_of(kRos, StereoSide::kNone, LensModel::kPinhole).find("contradicts") != std::string::npos);
  // ROS plumb_bob needs the pinhole counts: 4 equidistant numbers become k1 k2 p1 p2 without a note.
  const Calibration plumb = parse(replace(kRos, "equidistant", "plumb_bob"));
  CHECK(plumb.camera.model == LensModel::kPinhole);
  CHECK(plumb.notes.empty());
  const Calibration rational = parse(replace(replace(kRos, "equidistant", "rational_polynomial"),
                                             "cols: 4\n  data: [0.01, -0.002, 0.0003, -0.0001]",
                                             "cols: 8\n  data: [0.01, -0.002, 0.0003, -0.0001, 0.001, 0.1, 0.02, 0.003]"));
  CHECK(rational.camera.model == LensModel::kPinhole);
  CHECK(rational.camera.distortion.size() == 8);
  CHECK(rational.camera.distortion[7] == 0.003);

  const Calibration left = parse(kStereo, StereoSide::kLeft), right = parse(kStereo, StereoSide::kRight);
  CHECK(left.camera.K[0] == 500);
  CHECK(right.camera.K[0] == 510);
  CHECK(right.camera.distortion[0] == -0.12);
  CHECK(right.camera.P[0] == 450);  // the left 3x3 of the 3x4 P2
  CHECK(right.camera.P[2] == 300);
  CHECK(error_of(kStereo).find("FILE:left or FILE:right") != std::string::npos);
  CHECK(error_of(kOpenCvYaml, StereoSide::kLeft).find("no stereo entries") != std::string::npos);

  std::string path;
  StereoSide side;
  split_calibration_argument("dir/a:b/stereo.yml:right", &path, &side);
  CHECK(path == "dir/a:b/stereo.yml");
  CHECK(side == StereoSide::kRight);
  split_calibration_argument("c:/x.yml", &path, &side);
  CHECK(path == "c:/x.yml");
  CHECK(side == StereoSide::kNone);
}

TEST_CASE("calibration: malformed, truncated, ambiguous or singular input is refused with a reason") {
  CHECK(error_of("").find("empty") != std::string::npos);
  CHECK(error_of(replace(kOpenCvYaml, "0., 0., 1. ]", "0., 0. ]")).find("truncated") != std::string::npos);
  CHECK(error_of(replace(kOpenCvYaml, "5.0e+02", "5.0e+0x")).find("not a number") != std::string::npos);
  CHECK(error_of(replace(kOpenCvYaml, "5.0e+02", "0.")).find("singular") != std::string::npos);
  CHECK(error_of(replace(kOpenCvYaml, "5.0e+02", ".nan")).find("not a number") != std::string::npos);
  CHECK(error_of(replace(kOpenCvYaml, "camera_matrix", "camera_matrx")).find("no camera matrix") != std::string::npos);
  CHECK(error_of(replace(kOpenCvYaml, "0., 0., 1. ]", "0., 0., 1. ")).find("line") != std::string::npos);
  CHECK(error_of(replace(kOpenCvYaml, "cols: 5", "cols: 6").replace(0, 0, "")).find("truncated") != std::string::npos);
  CHECK(error_of(replace(kRos, "equidistant", "kb8")).find("unknown distortion_model") != std::string::npos);
  CHECK(error_of(replace(kRos, "cols: 4\n  data: [0.01,", "cols: 5\n  data: [0.5, 0.01,")).find("fisheye model needs 4") != std::string::npos);
  CHECK(error_of(replace(kRos, "data: [1, 0, 0, 0, 1", "data: [1, 0, 0, 0, 3")).find("not a rotation") != std::string::npos);
  CHECK(error_of(replace(kRos, "400.0, 0.0, 320.0, 0.0, 0.0, 400.0", "0.0, 0.0, 320.0, 0.0, 0.0, 0.0")).find("singular") != std::string::npos);
  CHECK(error_of(replace(kOpenCvJson, "\"dt\": \"d\",\n        \"data\": [ 0.01", "\"dt\": \"d\",\n        \"data\": [ 0.01,,")).find("line") != std::string::npos);
  CHECK(error_of("{ \"camera_matrix\": [1, 2] ").find("line") != std::string::npos);
  CHECK(error_of("just some text\n").find("key: value") != std::string::npos);
  // A channel count of many digits is refused, not accumulated into an overflowing int (found by
  // fuzz_calib_json; UBSan reports the overflow in the sanitizer stage without the cap).
  CHECK(error_of(replace(kOpenCvYaml, "dt: d", "dt: 22222222222222d")).find("not a single OpenCV element type") !=
        std::string::npos);
  CHECK(error_of(replace(kOpenCvYaml, "dt: d", "dt: 5d")).find("not a single OpenCV element type") != std::string::npos);
  CHECK_THROWS_AS(read_calibration("/nonexistent/calib.yml", {}), std::runtime_error);
}

TEST_CASE("PSNR and SSIM of the disc") {
  Image<double> a(40, 30, 2), b(40, 30, 2);
  for (std::size_t i = 0; i < a.samples().size(); ++i) {
    a.samples()[i] = double(i % 251);
    b.samples()[i] = a.samples()[i] + ((i % 2) ? 2.0 : -2.0);
  }
  CHECK(mse_disc(a.view(), b.view()) == doctest::Approx(4.0));
  CHECK(psnr_disc(a.view(), b.view()) == doctest::Approx(10 * std::log10(255.0 * 255 / 4)));
  CHECK(std::isinf(psnr_disc(a.view(), a.view())));
  CHECK(ssim_disc(a.view(), a.view()) == doctest::Approx(1.0));
  CHECK(ssim_disc(a.view(), b.view()) < 1.0);
  // Differences outside the disc (radius 0.4 * 30 = 12 about (19.5, 14.5)) do not count.
  Image<double> c = a;
  c.view().at(0, 0, 0) += 100;
  c.view().at(39, 29, 1) -= 100;
  CHECK(mse_disc(a.view(), c.view()) == 0.0);
}
