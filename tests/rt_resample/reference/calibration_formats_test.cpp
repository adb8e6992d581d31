// Calibration files as the tools users calibrate with write them (tests/data/calib/formats, written
// by cv2.FileStorage and ROS camera_calibration: calib_format_files.py), read into CameraModels and
// compared exactly with what those tools' own readers return (expected.txt); unsupported files
// named as what they are; rt-warp --remap's map files (numpy .npy, PFM, X,Y pairs).
#include <doctest/doctest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "rt_resample/calibration.h"
#include "rt_resample/map_file.h"

using namespace rt_resample;

namespace {

const std::string kFormats = std::string(QIWARP_TEST_DATA_DIR) + "/calib/formats";

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  REQUIRE_MESSAGE(in.good(), path);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct Expected {
  std::string file, side, model;
  int width = 0, height = 0;
  std::vector<double> K, D, R, P;
};

std::vector<Expected> expected_cases() {
  std::ifstream in(kFormats + "/expected.txt");
  REQUIRE(in.good());
  std::vector<Expected> out;
  std::string line;
  auto numbers = [](std::istringstream& ss, const char* tag, std::size_t n) {
    std::string t;
    ss >> t;
    REQUIRE(t == tag);
    std::vector<double> v(n);
    for (double& x : v) {
      std::string s;
      ss >> s;
      x = std::strtod(s.c_str(), nullptr);
    }
    REQUIRE(!ss.fail());
    return v;
  };
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    Expected e;
    ss >> e.file >> e.side >> e.model >> e.width >> e.height;
    e.K = numbers(ss, "K", 9);
    std::string t;
    std::size_t n = 0;
    ss >> t >> n;
    REQUIRE(t == "D");
    for (std::size_t i = 0; i < n; ++i) {
      std::string s;
      ss >> s;
      e.D.push_back(std::strtod(s.c_str(), nullptr));
    }
    e.R = numbers(ss, "R", 9);
    e.P = numbers(ss, "P", 9);
    out.push_back(e);
  }
  return out;
}

std::string path_of(const std::string& file) {
  // "a,b" (the stereo sample's two files): both in the data folder.
  const std::size_t c = file.find(',');
  if (c == std::string::npos) return kFormats + "/" + file;
  return kFormats + "/" + file.substr(0, c) + "," + kFormats + "/" + file.substr(c + 1);
}

std::string error_of_text(const std::string& text, StereoSide side = StereoSide::kNone) {
  try {
    CalibrationRequest r;
    r.side = side;
    parse_calibration(text, "t", r);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(no error)";
}

std::string error_of_file(const std::string& path, StereoSide side = StereoSide::kNone) {
  try {
    CalibrationRequest r;
    r.side = side;
    read_calibration(path, r);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(no error)";
}

std::string map_error(const std::string& arg) {
  try {
    read_map_file(arg);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(no error)";
}

bool has(const std::string& s, const char* what) { return s.find(what) != std::string::npos; }

}  // namespace

TEST_CASE("calibration formats: every file as its tool wrote it, the numbers exactly as the tool reads them") {
  const std::vector<Expected> cases = expected_cases();
  REQUIRE(cases.size() == 18);
  for (const Expected& e : cases) {
    CAPTURE(e.file);
    CAPTURE(e.side);
    CalibrationRequest req;
    req.side = e.side == "left" ? StereoSide::kLeft : e.side == "right" ? StereoSide::kRight : StereoSide::kNone;
    const Calibration c = read_calibration(path_of(e.file), req);
    CHECK(lens_model_name(c.camera.model) == e.model);
    CHECK(c.camera.width == e.width);
    CHECK(c.camera.height == e.height);
    CHECK(c.notes.empty());
    for (int i = 0; i < 9; ++i) {
      CAPTURE(i);
      CHECK(c.camera.K[i] == e.K[i]);
      CHECK(c.camera.R[i] == e.R[i]);
      CHECK(c.camera.P[i] == e.P[i]);
    }
    REQUIRE(c.camera.distortion.size() == e.D.size());
    for (std::size_t i = 0; i < e.D.size(); ++i) CHECK(c.camera.distortion[i] == e.D[i]);
  }
  // What makes the files what they are (so a regenerated set still exercises each path).
  CHECK(has(slurp(kFormats + "/out_camera_data.json"), "// flags:"));      // JSON writeComment
  CHECK(has(slurp(kFormats + "/out_camera_data.xml"), "<!-- flags:"));     // XML writeComment
  CHECK(has(slurp(kFormats + "/out_camera_data.xml"), "<image_points type_id=\"opencv-matrix\">"));
  CHECK(has(slurp(kFormats + "/base64.xml"), "type_id=\"binary\""));
  CHECK(has(slurp(kFormats + "/base64.yml"), "!!binary |"));
  CHECK(has(slurp(kFormats + "/base64.json"), "\"$base64$"));
  CHECK(has(slurp(kFormats + "/float32.xml"), "<dt>f</dt>"));
  CHECK(has(slurp(kFormats + "/ost_stereo.txt"), "[narrow_stereo/right]"));
  CHECK(has(slurp(kFormats + "/ros_convert.ini"), "# Camera intrinsics"));  // writeCalibrationIni
  CHECK(has(slurp(kFormats + "/ros_convert.yaml"), "distortion_model: plumb_bob"));
  // A UTF-8 byte order mark in front changes nothing.
  const std::string xml = slurp(kFormats + "/out_camera_data.xml");
  CHECK(parse_calibration("\xEF\xBB\xBF" + xml, "bom", {}).camera.K == read_calibration(kFormats + "/out_camera_data.xml", {}).camera.K);
  // The fisheye flag decides 4 coefficients; --model must agree with it.
  CalibrationRequest pin;
  pin.model = LensModel::kPinhole;
  CHECK(has(error_of_file(kFormats + "/out_camera_data_fisheye.xml") , "(no error)"));
  try {
    read_calibration(kFormats + "/out_camera_data_fisheye.xml", pin);
    FAIL("--model pinhole accepted for fisheye_model 1");
  } catch (const std::runtime_error& e) {
    CHECK(has(e.what(), "contradicts"));
  }
}

TEST_CASE("calibration formats: every prefix of every file is read or refused, never a crash") {
  for (const char* f : {"out_camera_data.xml", "out_camera_data.json", "out_camera_data.yml", "base64.xml",
                        "base64.yml", "base64.json", "ost_stereo.txt", "interactive_calibration.xml", "ros_convert.ini",
                        "ros_convert.yaml"}) {
    CAPTURE(f);
    const std::string text = slurp(kFormats + "/" + f);
    std::size_t refused = 0;
    for (std::size_t n = 0; n < text.size(); n += 7) {
      CAPTURE(n);
      try {
        CalibrationRequest r;
        r.side = std::string(f).find("stereo") != std::string::npos ? StereoSide::kRight : StereoSide::kNone;
        parse_calibration(text.substr(0, n), f, r);
      } catch (const std::runtime_error& e) {
        ++refused;
        CHECK(has(e.what(), f));
      }
    }
    CHECK(refused > 0);
  }
  const std::string npy = slurp(kFormats + "/map_3x4.npy");
  const std::string tmp = "/tmp/qiwarp_map_prefix_" + std::to_string(::getpid()) + ".npy";
  for (std::size_t n = 0; n < npy.size(); n += 5) {
    std::ofstream(tmp, std::ios::binary) << npy.substr(0, n);
    CHECK(has(map_error(tmp), tmp.c_str()));
  }
  std::remove(tmp.c_str());
}

TEST_CASE("calibration formats: stereo files, split or not, need a side") {
  const std::string pair = path_of("stereo_intrinsics.yml,stereo_extrinsics.yml");
  CHECK(has(error_of_file(pair), "FILE:left or FILE:right"));
  // The intrinsics alone: undistortion of one camera, no rectification.
  const std::string intr = kFormats + "/stereo_intrinsics.yml";
  CalibrationRequest right;
  right.side = StereoSide::kRight;
  const Calibration r = read_calibration(intr, right);
  CHECK(r.camera.P[0] == 0.0);
  CHECK(r.camera.R[1] == 0.0);
  // The extrinsics alone, the files swapped, or a key in both.
  CHECK(has(error_of_file(kFormats + "/stereo_extrinsics.yml", StereoSide::kLeft), "extrinsics file of OpenCV's stereo sample"));
  CHECK(has(error_of_file(kFormats + "/stereo_extrinsics.yml," + intr, StereoSide::kLeft), "intrinsics file first"));
  CHECK(has(error_of_file(intr + "," + intr, StereoSide::kLeft), "is in both"));
  CHECK(has(error_of_file(intr + "," + kFormats + "/nope.yml", StereoSide::kLeft), "cannot open"));
  // The argument syntax: the side comes after both files.
  std::string path;
  StereoSide side;
  split_calibration_argument("intrinsics.yml,extrinsics.yml:right", &path, &side);
  CHECK(path == "intrinsics.yml,extrinsics.yml");
  CHECK(side == StereoSide::kRight);
}

TEST_CASE("calibration formats: unsupported files say what they are and what is supported") {
  // XML that is not a FileStorage.
  const std::string not_fs = error_of_text("<?xml version=\"1.0\"?>\n<calibration>\n  <fx>500</fx>\n</calibration>\n");
  CHECK(has(not_fs, "root element <calibration>, not an OpenCV FileStorage"));
  CHECK(has(not_fs, "supported: OpenCV FileStorage YAML, JSON or XML"));
  // A FileStorage without a camera matrix.
  const std::string no_k = error_of_text("<?xml version=\"1.0\"?>\n<opencv_storage>\n<board_width>9</board_width>\n"
                                         "<square_size>50.</square_size></opencv_storage>\n");
  CHECK(has(no_k, "XML FileStorage: no camera matrix"));
  CHECK(has(no_k, "the file has board_width, square_size"));
  CHECK(has(error_of_text("%YAML:1.0\n---\nboard_width: 9\n"), "YAML FileStorage: no camera matrix"));
  CHECK(has(error_of_text("{\n    // only a comment\n    \"flags\": 0\n}\n"), "JSON FileStorage: no camera matrix"));
  // Truncated or malformed XML: where and what.
  const std::string xml = slurp(kFormats + "/out_camera_data.xml");
  CHECK(has(error_of_text(xml.substr(0, xml.size() / 2)), "is not closed"));
  CHECK(has(error_of_text(xml.substr(0, xml.find("</camera_matrix>")) + "</camera_matrx>"), "closes <camera_matrix>"));
  // ROS INI with a block missing or short.
  const std::string ost = slurp(kFormats + "/ost.txt");
  const std::string no_proj = error_of_text(ost.substr(0, ost.find("projection")));
  CHECK(has(no_proj, "ROS camera_calibration INI"));
  CHECK(has(no_proj, "lacks 'projection'"));
  std::string short_k = ost;
  short_k.replace(short_k.find("0.000000 0.000000 1.000000"), 26, "0.000000 0.000000");
  CHECK(has(error_of_text(short_k), "'camera matrix' in [narrow_stereo] needs 9 numbers, has 8"));
  CHECK(has(error_of_text("[image]\nwidth\n640\nheight\n480\n"), "no camera section"));
  CHECK(has(error_of_text("[image]\nwidth\n640\nbanana\n"), "neither numbers"));
  // Binary data and files of other kinds.
  CHECK(has(error_of_text(std::string("\x00\x01\x02junk", 7)), "binary data (7 bytes), not a calibration file; supported:"));
  CHECK(has(error_of_text("\x89PNG\r\n\x1a\n...."), "a PNG image"));
  CHECK(has(error_of_file(kFormats + "/map_3x4.npy"), "a numpy .npy array"));
  CHECK(has(error_of_text("\x1f\x8b\x08\x00...."), "calibrationdata.tar.gz"));
  // Base64: corrupt characters, a bad header, a block scalar that is not !!binary.
  const std::string b64 = slurp(kFormats + "/base64.yml");
  std::string bad = b64;
  bad.replace(bad.find("MWQg"), 4, "M*Qg");
  CHECK(has(error_of_text(bad), "base64 data: unexpected character '*'"));
  bad = b64;
  bad.replace(bad.find("MWQg"), 4, "MXgg");  // header "1x"
  CHECK(has(error_of_text(bad), "not an OpenCV element type list"));
  bad = b64;
  bad.replace(bad.find("!!binary |"), 10, "|");
  CHECK(has(error_of_text(bad), "block scalars"));
  // fisheye_model must be 0 or 1.
  std::string fm = xml;
  fm.replace(fm.find("<fisheye_model>0</fisheye_model>"), 32, "<fisheye_model>2</fisheye_model>");
  CHECK(has(error_of_text(fm), "fisheye_model must be 0 or 1"));
}

TEST_CASE("map files: numpy .npy, PFM x y 0, X,Y pairs; anything else refused with the reason") {
  // x = 10 + i + 0.25 j, y = 20 + 0.5 i + j for column i, row j of a 4x3 map.
  auto check_map = [](const CoordMap& m) {
    REQUIRE(m.width == 4);
    REQUIRE(m.height == 3);
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 4; ++i) {
        CAPTURE(i);
        CAPTURE(j);
        CHECK(m.x[std::size_t(j) * 4 + i] == 10 + i + 0.25 * j);
        CHECK(m.y[std::size_t(j) * 4 + i] == 20 + 0.5 * i + j);
      }
  };
  const std::string d = kFormats + "/";
  check_map(read_map_file(d + "map_3x4.npy"));
  check_map(read_map_file(d + "map_3x4_x.npy," + d + "map_3x4_y.npy"));
  check_map(read_map_file(d + "map_3x4_x.pfm," + d + "map_3x4_y.pfm"));
  check_map(read_map_file(d + "map_3x4_x.npy," + d + "map_3x4_y.pfm"));
  check_map(read_map_file(d + "map_3x4_cv2_rgb.pfm"));  // cv2.imwrite(dstack((0, y, x)))
  const std::string bgr = map_error(d + "map_3x4_cv2_bgr.pfm");
  CHECK(has(bgr, "third channel is not all zero"));
  CHECK(has(bgr, "BGR"));
  CHECK(has(map_error(d + "map_3x4_f8.npy"), "dtype '<f8' (float64)"));
  CHECK(has(map_error(d + "map_3x4_fortran.npy"), "Fortran-ordered"));
  CHECK(has(map_error(d + "map_3x4_planar.npy"), "planar (2, H, W)"));
  CHECK(has(map_error(d + "map_3x4_x.npy"), "shape (3, 4): a map is (H, W, 2)"));
  CHECK(has(map_error(d + "map_3x4_x.pfm"), "give both files as X,Y"));
  CHECK(has(map_error(d + "map_3x4.npy," + d + "map_3x4_y.npy"), "one of two map files must be (H, W)"));
  CHECK(has(map_error(d + "map_3x4_cv2_rgb.pfm," + d + "map_3x4_y.pfm"), "must have one channel"));
  CHECK(has(map_error(d + "map_huge_header.npy"), "larger than the"));
  CHECK(has(map_error(d + "ost.txt"), "unknown map file type"));
  CHECK(has(map_error(d + "nope.npy"), "cannot open"));
  // Truncated data and a header that declares more than the file holds: refused before allocating.
  const std::string npy = slurp(d + "map_3x4.npy");
  const std::string tmp = "/tmp/qiwarp_map_test_" + std::to_string(::getpid());
  auto write = [&](const std::string& name, const std::string& bytes) {
    std::ofstream(tmp + name, std::ios::binary) << bytes;
    return tmp + name;
  };
  CHECK(has(map_error(write("cut.npy", npy.substr(0, npy.size() - 4))), "truncated"));
  std::string big = npy;
  big.replace(big.find("(3, 4, 2)"), 9, "(9999, 9999, 2)");
  big.erase(big.find('\n') - 6, 6);  // the header keeps its length: 6 padding spaces fewer
  CHECK(has(map_error(write("big.npy", big)), "truncated: the header declares 9999x9999x2 float32"));
  CHECK(has(map_error(write("v9.npy", std::string("\x93NUMPY\x09\x00", 8) + npy.substr(8))), "format version 9.0"));
  CHECK(has(map_error(write("x.npy", "not numpy at all")), "not a numpy .npy file"));
  std::string x_pfm = slurp(d + "map_3x4_x.pfm");
  CHECK(has(map_error(write("xc.pfm", x_pfm.substr(0, x_pfm.size() - 1)) + "," + d + "map_3x4_y.pfm"), "truncated"));
  std::string other = x_pfm;
  other.replace(other.find("4 3"), 3, "3 4");
  CHECK(has(map_error(write("xo.pfm", other) + "," + d + "map_3x4_y.pfm"), "the x map is 3x4, the y map 4x3"));
  for (const char* n : {"cut.npy", "big.npy", "v9.npy", "x.npy", "xc.pfm", "xo.pfm"}) std::remove((tmp + n).c_str());
}
