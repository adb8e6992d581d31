#include "rt_resample/calibration.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "config_tree.h"

namespace rt_resample {

void split_calibration_argument(const std::string& arg, std::string* path, StereoSide* side) {
  *path = arg;
  *side = StereoSide::kNone;
  const std::size_t c = arg.rfind(':');
  if (c == std::string::npos) return;
  const std::string tail = arg.substr(c + 1);
  if (tail == "left" || tail == "right") {
    *path = arg.substr(0, c);
    *side = tail == "left" ? StereoSide::kLeft : StereoSide::kRight;
  }
}

namespace {

using config::Node;

struct Reader {
  std::string origin;

  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("calibration " + origin + ": " + what);
  }
  [[noreturn]] void fail(const Node& at, const std::string& what) const {
    fail("line " + std::to_string(at.line) + ": " + what);
  }

  double number(const Node& n, const std::string& what) const {
    if (n.kind != Node::kScalar || n.scalar.empty()) fail(n, what + ": expected a number");
    const char* s = n.scalar.c_str();
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(s, &end);
    if (end == s || *end != '\0' || errno == ERANGE) fail(n, what + ": '" + n.scalar + "' is not a number");
    if (!std::isfinite(v)) fail(n, what + " is not finite");
    return v;
  }

  int integer(const Node& n, const std::string& what) const {
    const double v = number(n, what);
    if (v != std::floor(v) || v < 0 || v > 1e6) fail(n, what + " must be a size");
    return static_cast<int>(v);
  }

  // A matrix: {rows, cols, data} (OpenCV / ROS), or a plain sequence (nested or flat).
  std::vector<double> matrix(const Node& n, const std::string& key, int* rows, int* cols) const {
    std::vector<double> v;
    if (n.kind == Node::kMap) {
      const Node* r = n.find("rows");
      const Node* c = n.find("cols");
      const Node* d = n.find("data");
      if (!d) fail(n, key + " has no 'data'");
      if (d->kind != Node::kSequence) fail(*d, key + ": 'data' must be a sequence");
      for (const Node& e : d->items) v.push_back(number(e, key));
      *rows = r ? integer(*r, key + " rows") : 1;
      *cols = c ? integer(*c, key + " cols") : int(v.size());
      if (std::size_t(*rows) * std::size_t(*cols) != v.size())
        fail(n, key + " is " + std::to_string(*rows) + "x" + std::to_string(*cols) + " but has " +
                    std::to_string(v.size()) + " numbers (truncated?)");
      return v;
    }
    if (n.kind == Node::kSequence) {
      *rows = 0;
      for (const Node& e : n.items) {
        if (e.kind == Node::kSequence) {
          ++*rows;
          for (const Node& x : e.items) v.push_back(number(x, key));
        } else {
          v.push_back(number(e, key));
        }
      }
      if (*rows == 0) *rows = 1;
      *cols = int(v.size()) / *rows;
      return v;
    }
    fail(n, key + " must be a matrix");
  }

  std::array<double, 9> mat3(const Node& n, const std::string& key, bool allow_3x4 = false) const {
    int r = 0, c = 0;
    const auto v = matrix(n, key, &r, &c);
    std::array<double, 9> m{};
    if (v.size() == 9) {
      for (int i = 0; i < 9; ++i) m[i] = v[i];
    } else if (allow_3x4 && v.size() == 12) {
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) m[i * 3 + j] = v[i * 4 + j];
    } else {
      fail(n, key + " must be 3x3" + std::string(allow_3x4 ? " or 3x4" : "") + ", has " +
                  std::to_string(v.size()) + " numbers");
    }
    return m;
  }

  std::vector<double> vec(const Node& n, const std::string& key) const {
    int r = 0, c = 0;
    auto v = matrix(n, key, &r, &c);
    if (r != 1 && c != 1) fail(n, key + " must be a vector");
    return v;
  }
};

const Node* first_of(const Node& root, std::initializer_list<const char*> keys) {
  for (const char* k : keys) {
    if (const Node* n = root.find(k)) return n;
  }
  return nullptr;
}

}  // namespace

Calibration parse_calibration(const std::string& text, const std::string& origin,
                              const CalibrationRequest& request) {
  Reader rd{origin};
  Node root;
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) rd.fail("file is empty");
  try {
    root = text[first] == '{' ? config::parse_json(text) : config::parse_yaml(text);
  } catch (const std::runtime_error& e) {
    rd.fail(e.what());
  }
  if (root.kind != Node::kMap) rd.fail("expected a mapping of calibration entries at the top level");

  // Which keys: stereo (M1 / M2) or single camera.
  const bool stereo = root.find("M1") || root.find("M2");
  std::string sfx;
  if (stereo) {
    if (request.side == StereoSide::kNone)
      rd.fail("this is a stereo calibration (M1 D1 / M2 D2): choose a camera with FILE:left or FILE:right");
    sfx = request.side == StereoSide::kLeft ? "1" : "2";
  } else if (request.side != StereoSide::kNone) {
    rd.fail("':left' / ':right' given, but the file has no stereo entries (M1 D1 / M2 D2)");
  }
  const std::string kname = stereo ? "M" + sfx : "camera_matrix";
  const std::string dname = stereo ? "D" + sfx : "distortion_coefficients";
  const std::string rname = stereo ? "R" + sfx : "R";
  const std::string pname = stereo ? "P" + sfx : "P";

  Calibration out;
  CameraModel& cam = out.camera;
  const Node* k = stereo ? root.find(kname) : first_of(root, {"camera_matrix", "K", "cameraMatrix"});
  if (!k) rd.fail("no camera matrix ('" + kname + "')");
  cam.K = rd.mat3(*k, kname);
  const Node* d = stereo ? root.find(dname)
                         : first_of(root, {"distortion_coefficients", "D", "dist_coeffs", "distCoeffs"});
  if (!d) rd.fail("no distortion coefficients ('" + dname + "')");
  cam.distortion = rd.vec(*d, dname);
  if (const Node* r = stereo ? root.find(rname) : first_of(root, {"R", "rectification_matrix"}))
    cam.R = rd.mat3(*r, rname);
  if (const Node* p = stereo ? root.find(pname) : first_of(root, {"P", "projection_matrix"}))
    cam.P = rd.mat3(*p, pname, /*allow_3x4=*/true);
  if (const Node* w = root.find("image_width")) cam.width = rd.integer(*w, "image_width");
  if (const Node* h = root.find("image_height")) cam.height = rd.integer(*h, "image_height");

  // The lens model: distortion_model key, --model, or the coefficient count.
  std::optional<LensModel> from_file;
  if (const Node* m = root.find("distortion_model")) {
    const std::string s = m->scalar;
    if (s == "plumb_bob" || s == "rational_polynomial" || s == "pinhole" || s == "radtan") {
      from_file = LensModel::kPinhole;
    } else if (s == "equidistant" || s == "fisheye" || s == "kannala_brandt") {
      from_file = LensModel::kFisheye;
    } else {
      rd.fail(*m, "unknown distortion_model '" + s + "' (plumb_bob, rational_polynomial, equidistant)");
    }
  }
  if (from_file && request.model && *from_file != *request.model)
    rd.fail(std::string("--model ") + lens_model_name(*request.model) + " contradicts the file's distortion_model (" +
            lens_model_name(*from_file) + ")");
  if (request.model) {
    cam.model = *request.model;
  } else if (from_file) {
    cam.model = *from_file;
  } else {
    cam.model = LensModel::kPinhole;
    if (cam.distortion.size() == 4)
      out.notes.push_back("4 distortion coefficients and no distortion_model: assumed pinhole "
                          "k1 k2 p1 p2 (say --model fisheye for the equidistant k1..k4)");
  }
  const std::string why = validate_camera(cam);
  if (!why.empty()) rd.fail(why);
  return out;
}

Calibration read_calibration(const std::string& path, const CalibrationRequest& request) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("calibration " + path + ": cannot open (" + std::strerror(errno) + ")");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw std::runtime_error("calibration " + path + ": read error");
  return parse_calibration(ss.str(), path, request);
}

}  // namespace rt_resample
