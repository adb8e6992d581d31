#include "rt_resample/calibration.h"

#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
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

const char kSupported[] =
    "supported: OpenCV FileStorage YAML, JSON or XML (camera_matrix / cameraMatrix / K and "
    "distortion_coefficients / distCoeffs / D, or a stereo M1 D1 M2 D2 [R1 P1 R2 P2], possibly split "
    "as INTRINSICS,EXTRINSICS), ROS camera_info YAML, ROS camera_calibration INI (ost.txt)";

struct Reader {
  std::string origin;
  std::string kind;  // "XML FileStorage", ... once known

  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("calibration " + origin + ": " + (kind.empty() ? "" : kind + ": ") + what);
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

  // A matrix: {rows, cols, [dt,] data} (OpenCV / ROS), or a plain sequence (nested or flat).
  std::vector<double> matrix(const Node& n, const std::string& key, int* rows, int* cols) const {
    std::vector<double> v;
    if (n.kind == Node::kMap) {
      const Node* r = n.find("rows");
      const Node* c = n.find("cols");
      const Node* d = n.find("data");
      const Node* dt = n.find("dt");
      if (!d) fail(n, key + " has no 'data'");
      // dt: OpenCV's element type, [channels]type; 'f' values are floats (rounded as OpenCV reads them).
      int channels = 1;
      char type = 'd';
      if (dt) {
        const std::string& t = dt->scalar;
        std::size_t k = 0;
        int ch = 0;
        // Capped at 5 (any count above 4 is refused below), so a long run of digits cannot
        // overflow the int (found by fuzz_calib_json: dt "2222222222...d").
        while (k < t.size() && std::isdigit(static_cast<unsigned char>(t[k]))) ch = std::min(ch * 10 + (t[k++] - '0'), 5);
        if (dt->kind != Node::kScalar || k + 1 != t.size() || !std::strchr("ucwsifd", t[k]) || ch > 4)
          fail(*dt, key + ": dt '" + t + "' is not a single OpenCV element type (u c w s i f d)");
        channels = ch ? ch : 1;
        type = t[k];
      }
      if (d->kind == Node::kScalar && !d->scalar.empty()) {
        v.push_back(number(*d, key));  // XML: a one-element data
      } else if (d->kind == Node::kSequence) {
        for (const Node& e : d->items) v.push_back(number(e, key));
      } else if (!(d->kind == Node::kScalar && d->scalar.empty())) {
        fail(*d, key + ": 'data' must be a sequence");
      }
      if (type == 'f')
        for (double& x : v) x = double(float(x));
      *rows = r ? integer(*r, key + " rows") : 1;
      *cols = c ? integer(*c, key + " cols") : int(v.size());
      if (std::size_t(*rows) * std::size_t(*cols) * std::size_t(channels) != v.size())
        fail(n, key + " is " + std::to_string(*rows) + "x" + std::to_string(*cols) +
                    (channels > 1 ? "x" + std::to_string(channels) : std::string()) + " but has " +
                    std::to_string(v.size()) + " numbers (truncated?)");
      *cols *= channels;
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

std::string key_list(const Node& root) {
  std::string s;
  std::size_t n = 0;
  for (const auto& m : root.members) {
    if (n == 12) return s + ", ...";
    s += (n++ ? ", " : "") + m.first;
  }
  return s.empty() ? "none" : s;
}

// ---- What the text is ----

enum class Syntax { kYaml, kJson, kXml, kIni };

// The first line that is neither blank nor a # comment, trimmed.
std::string first_content_line(const std::string& text) {
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t e = text.find('\n', pos);
    if (e == std::string::npos) e = text.size();
    std::string l = text.substr(pos, e - pos);
    pos = e + 1;
    const std::size_t b = l.find_first_not_of(" \t\r");
    if (b == std::string::npos || l[b] == '#') continue;
    const std::size_t z = l.find_last_not_of(" \t\r");
    return l.substr(b, z - b + 1);
  }
  return "";
}

Syntax identify(const std::string& text, const Reader& rd) {
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) rd.fail("file is empty");
  auto starts = [&](const char* magic, std::size_t n) { return text.compare(0, n, magic, n) == 0; };
  std::string what;
  if (starts("\x89PNG", 4)) what = "a PNG image";
  else if (starts("\xff\xd8\xff", 3)) what = "a JPEG image";
  else if (starts("\x1f\x8b", 2)) what = "gzip data (camera_calibration's calibrationdata.tar.gz? its ost.yaml or ost.txt is the calibration)";
  else if (starts("\x93NUMPY", 6)) what = "a numpy .npy array";
  else if (starts("PK\x03\x04", 4)) what = "a zip archive (a numpy .npz?)";
  else if (starts("PF\n", 3) || starts("Pf\n", 3)) what = "a PFM image";
  if (what.empty()) {
    const std::size_t probe = std::min<std::size_t>(text.size(), 65536);
    for (std::size_t i = 0; i < probe; ++i) {
      const unsigned char c = static_cast<unsigned char>(text[i]);
      if (c == 0 || (c < 32 && c != '\n' && c != '\r' && c != '\t' && c != '\f')) {
        what = "binary data";
        break;
      }
    }
  }
  if (!what.empty()) rd.fail(what + " (" + std::to_string(text.size()) + " bytes), not a calibration file; " + kSupported);
  if (text[first] == '<') return Syntax::kXml;
  if (text[first] == '{') return Syntax::kJson;
  const std::string l = first_content_line(text);
  // A ROS INI section header: "[image]" or "[camera name]" (a YAML flow sequence would hold commas).
  if (l.size() > 2 && l.front() == '[' && l.back() == ']' && l.find(',') == std::string::npos) return Syntax::kIni;
  return Syntax::kYaml;
}

const char* syntax_kind(Syntax s, const std::string& text) {
  switch (s) {
    case Syntax::kXml: return "XML FileStorage";
    case Syntax::kJson: return "JSON FileStorage";
    case Syntax::kIni: return "ROS camera_calibration INI";
    case Syntax::kYaml: break;
  }
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  return text.compare(first, 5, "%YAML") == 0 ? "YAML FileStorage" : "YAML";
}

// ---- ROS camera_calibration INI (camera_calibration_parsers' writeCalibrationIni and the
// calibrator's ost.txt): [image] width W height H, optional [externals] translation 3 rotation 3,
// then a camera section [NAME]: camera matrix 9, distortion N, rectification 9, projection 12.
// camera_calibration's stereo ost.txt repeats [image] and a camera section per camera, the
// sections named .../left and .../right. Mapped onto the FileStorage keys (M1.. for stereo). ----

Node numbers_node(const std::vector<double>& v, int line) {
  Node n;
  n.kind = Node::kSequence;
  n.line = line;
  for (double x : v) {
    Node e;
    e.line = line;
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", x);
    e.scalar = buf;
    n.items.push_back(e);
  }
  return n;
}

Node parse_ini(const std::string& text, const Reader& rd) {
  struct Block {
    std::string key;
    std::vector<double> values;
    int line;
  };
  struct Section {
    std::string name;
    int line;
    std::vector<Block> blocks;
  };
  std::vector<Section> sections;
  static const char* const kKeys[] = {"width", "height", "translation", "rotation", "camera matrix",
                                      "distortion", "rectification", "projection"};
  std::size_t pos = 0;
  int number = 0;
  while (pos <= text.size()) {
    std::size_t e = text.find('\n', pos);
    if (e == std::string::npos) e = text.size();
    std::string l = text.substr(pos, e - pos);
    pos = e + 1;
    ++number;
    const std::size_t hash = l.find('#');
    if (hash != std::string::npos) l.resize(hash);
    const std::size_t b = l.find_first_not_of(" \t\r");
    if (b == std::string::npos) continue;
    l = l.substr(b, l.find_last_not_of(" \t\r") - b + 1);
    if (l.front() == '[') {
      if (l.back() != ']') rd.fail("line " + std::to_string(number) + ": section header without ']'");
      sections.push_back({l.substr(1, l.size() - 2), number, {}});
      continue;
    }
    if (sections.empty()) rd.fail("line " + std::to_string(number) + ": '" + l + "' before the first [section]");
    bool key = false;
    for (const char* k : kKeys) key = key || l == k;
    if (key) {
      sections.back().blocks.push_back({l, {}, number});
      continue;
    }
    if (sections.back().blocks.empty())
      rd.fail("line " + std::to_string(number) + ": '" + l + "' in [" + sections.back().name +
              "] is not one of width, height, camera matrix, distortion, rectification, projection");
    std::size_t k = 0;
    while (k < l.size()) {
      while (k < l.size() && (l[k] == ' ' || l[k] == '\t' || l[k] == '\r')) ++k;
      if (k >= l.size()) break;
      const char* s = l.c_str() + k;
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(s, &end);
      if (end == s || errno == ERANGE || !std::isfinite(v) || (*end && *end != ' ' && *end != '\t' && *end != '\r'))
        rd.fail("line " + std::to_string(number) + ": '" + l + "' is neither numbers of '" +
                sections.back().blocks.back().key + "' nor a known key (width, height, camera matrix, "
                "distortion, rectification, projection)");
      sections.back().blocks.back().values.push_back(v);
      k = std::size_t(end - l.c_str());
    }
  }
  if (sections.empty()) rd.fail("no [image] section");

  struct Camera {
    std::string name;
    int line;
    int width = -1, height = -1;
    std::vector<double> K, D, R, P;
  };
  std::vector<Camera> cams;
  int width = -1, height = -1;
  auto need = [&](const Block& blk, std::size_t n, const std::string& where) {
    if (blk.values.size() != n)
      rd.fail("line " + std::to_string(blk.line) + ": '" + blk.key + "' in [" + where + "] needs " +
              std::to_string(n) + " numbers, has " + std::to_string(blk.values.size()));
  };
  for (const Section& sec : sections) {
    if (sec.name == "image") {
      for (const Block& blk : sec.blocks) {
        if (blk.key != "width" && blk.key != "height")
          rd.fail("line " + std::to_string(blk.line) + ": '" + blk.key + "' does not belong in [image]");
        need(blk, 1, "image");
        const double v = blk.values[0];
        if (v != std::floor(v) || v < 1 || v > 1e6)
          rd.fail("line " + std::to_string(blk.line) + ": " + blk.key + " must be a size");
        (blk.key == "width" ? width : height) = int(v);
      }
      continue;
    }
    if (sec.name == "externals") continue;  // translation / rotation: part of the format, unused (as in ROS)
    Camera c;
    c.name = sec.name;
    c.line = sec.line;
    c.width = width;
    c.height = height;
    for (const Block& blk : sec.blocks) {
      std::vector<double>* dst = nullptr;
      if (blk.key == "camera matrix") need(blk, 9, sec.name), dst = &c.K;
      else if (blk.key == "distortion") dst = &c.D;
      else if (blk.key == "rectification") need(blk, 9, sec.name), dst = &c.R;
      else if (blk.key == "projection") need(blk, 12, sec.name), dst = &c.P;
      else rd.fail("line " + std::to_string(blk.line) + ": '" + blk.key + "' does not belong in a camera section [" + sec.name + "]");
      if (!dst->empty()) rd.fail("line " + std::to_string(blk.line) + ": '" + blk.key + "' given twice in [" + sec.name + "]");
      *dst = blk.values;
    }
    std::string missing;
    if (c.K.empty()) missing += " 'camera matrix'";
    if (c.D.empty()) missing += " 'distortion'";
    if (c.R.empty()) missing += " 'rectification'";
    if (c.P.empty()) missing += " 'projection'";
    if (!missing.empty())
      rd.fail("line " + std::to_string(c.line) + ": camera section [" + c.name + "] lacks" + missing +
              " (the format has camera matrix, distortion, rectification and projection)");
    if (width < 0 || height < 0) rd.fail("line " + std::to_string(c.line) + ": no [image] width and height before [" + c.name + "]");
    cams.push_back(c);
  }
  if (cams.empty()) rd.fail("no camera section (such as [narrow_stereo] after [image])");
  Node root;
  root.kind = Node::kMap;
  root.line = 1;
  auto add = [&](const std::string& k, Node n) { root.members.emplace_back(k, std::move(n)); };
  auto scalar = [&](int v) {
    Node n;
    n.scalar = std::to_string(v);
    n.line = 1;
    return n;
  };
  if (cams.size() == 1) {
    const Camera& c = cams[0];
    add("image_width", scalar(c.width));
    add("image_height", scalar(c.height));
    add("camera_matrix", numbers_node(c.K, c.line));
    add("distortion_coefficients", numbers_node(c.D, c.line));
    add("R", numbers_node(c.R, c.line));
    add("P", numbers_node(c.P, c.line));
    return root;
  }
  auto ends_with = [](const std::string& s, const char* t) {
    const std::size_t n = std::strlen(t);
    return s.size() >= n && s.compare(s.size() - n, n, t) == 0;
  };
  if (cams.size() != 2 || !(ends_with(cams[0].name, "left") && ends_with(cams[1].name, "right")) ||
      cams[0].width != cams[1].width || cams[0].height != cams[1].height)
    rd.fail("camera sections [" + cams[0].name + "], [" + cams[1].name + "]" + (cams.size() > 2 ? ", ..." : "") +
            ": a stereo ost.txt has two, .../left then .../right, of one image size");
  add("image_width", scalar(cams[0].width));
  add("image_height", scalar(cams[0].height));
  for (int i = 0; i < 2; ++i) {
    const std::string s = std::to_string(i + 1);
    add("M" + s, numbers_node(cams[i].K, cams[i].line));
    add("D" + s, numbers_node(cams[i].D, cams[i].line));
    add("R" + s, numbers_node(cams[i].R, cams[i].line));
    add("P" + s, numbers_node(cams[i].P, cams[i].line));
  }
  return root;
}

Node parse_tree(const std::string& file_text, Reader* rd) {
  // A UTF-8 byte order mark (editors on Windows add one) is not content.
  const bool bom = file_text.compare(0, 3, "\xEF\xBB\xBF") == 0;
  const std::string& text = bom ? file_text.substr(3) : file_text;
  const Syntax syntax = identify(text, *rd);
  rd->kind = syntax_kind(syntax, text);
  Node root;
  try {
    switch (syntax) {
      case Syntax::kXml: root = config::parse_xml(text); break;
      case Syntax::kJson: root = config::parse_json(text); break;
      case Syntax::kIni: root = parse_ini(text, *rd); break;
      case Syntax::kYaml: root = config::parse_yaml(text); break;
    }
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    if (what.find("calibration ", 0) == 0) throw;  // from parse_ini, already complete
    if (what.find("not an OpenCV FileStorage") != std::string::npos) {
      rd->kind.clear();
      rd->fail(what + "; " + kSupported);
    }
    rd->fail(what);
  }
  if (root.kind != Node::kMap) rd->fail("expected a mapping of calibration entries at the top level");
  return root;
}

Calibration interpret(const Node& root, const Reader& rd, const CalibrationRequest& request) {
  // Which keys: stereo (M1 / M2) or single camera.
  const bool stereo = root.find("M1") || root.find("M2");
  if (!stereo && root.find("R1") && root.find("P1") && root.find("T"))
    rd.fail("this is the extrinsics file of OpenCV's stereo sample (R T R1 R2 P1 P2 Q): give the "
            "intrinsics file (M1 D1 M2 D2) first, as intrinsics.yml,extrinsics.yml:left or :right");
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
  if (!k)
    rd.fail("no camera matrix ('" + kname + "'" + (stereo ? std::string() : ", 'cameraMatrix' or 'K'") +
            "); the file has " + key_list(root) + "; " + kSupported);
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
  // opencv_interactive-calibration writes the size as cameraResolution: [ W, H ] (a cv::Size).
  if (!root.find("image_width") && !root.find("image_height")) {
    if (const Node* s = first_of(root, {"cameraResolution", "image_size", "imageSize"})) {
      if (s->kind != Node::kSequence || s->items.size() != 2) rd.fail(*s, "the image size must be [width, height]");
      cam.width = rd.integer(s->items[0], "image width");
      cam.height = rd.integer(s->items[1], "image height");
    }
  }

  // The lens model: distortion_model key, fisheye_model (OpenCV's calibration sample), --model, or
  // the coefficient count.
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
  if (const Node* f = root.find("fisheye_model")) {
    const std::string& s = f->scalar;
    if (f->kind != Node::kScalar || (s != "0" && s != "1"))
      rd.fail(*f, "fisheye_model must be 0 or 1, not '" + s + "'");
    const LensModel m = s == "1" ? LensModel::kFisheye : LensModel::kPinhole;
    if (from_file && *from_file != m)
      rd.fail(*f, "fisheye_model " + s + " contradicts distortion_model");
    from_file = m;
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

std::string read_file(const std::string& path) {
  const auto fail = [&](const std::string& why) -> void { throw std::runtime_error("calibration " + path + ": " + why); };
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) fail(std::string("cannot open (") + std::strerror(errno) + ")");
  const std::unique_ptr<std::FILE, int (*)(std::FILE*)> closer(f, &std::fclose);
  const std::string too_large = "larger than " + std::to_string(kMaxCalibrationBytes >> 20) +
                                " MB: not a calibration file (they are a few KB)";
  struct stat st {};
  if (::fstat(::fileno(f), &st) == 0 && S_ISREG(st.st_mode) && st.st_size > kMaxCalibrationBytes) fail(too_large);
  // Bounded whatever the file is: a device or pipe (/dev/zero) ends the read at the cap + 1.
  std::string text;
  char buf[65536];
  for (;;) {
    const std::size_t want = std::size_t(std::min<long long>(sizeof buf, kMaxCalibrationBytes + 1 - (long long)text.size()));
    const std::size_t got = std::fread(buf, 1, want, f);
    text.append(buf, got);
    if ((long long)text.size() > kMaxCalibrationBytes) fail(too_large);
    if (got < want) break;
  }
  if (std::ferror(f)) fail(std::string("read error (") + std::strerror(errno) + ")");
  return text;
}

}  // namespace

Calibration parse_calibration(const std::string& text, const std::string& origin,
                              const CalibrationRequest& request) {
  Reader rd{origin, ""};
  const Node root = parse_tree(text, &rd);
  return interpret(root, rd, request);
}

Calibration read_calibration(const std::string& path, const CalibrationRequest& request) {
  const std::size_t comma = path.find(',');
  struct stat st {};
  if (comma == std::string::npos || ::stat(path.c_str(), &st) == 0)
    return parse_calibration(read_file(path), path, request);
  // INTRINSICS,EXTRINSICS (OpenCV's stereo sample: intrinsics.yml M1 D1 M2 D2, extrinsics.yml
  // R T R1 R2 P1 P2 Q): one calibration from the two files' entries.
  const std::string a = path.substr(0, comma), b = path.substr(comma + 1);
  if (a.empty() || b.empty() || b.find(',') != std::string::npos)
    throw std::runtime_error("calibration " + path + ": expected INTRINSICS,EXTRINSICS (two files)");
  Reader ra{a, ""}, rb{b, ""};
  const Node ta = parse_tree(read_file(a), &ra);
  const Node tb = parse_tree(read_file(b), &rb);
  Node merged = ta;
  for (const auto& m : tb.members) {
    if (ta.find(m.first))
      throw std::runtime_error("calibration " + path + ": '" + m.first + "' is in both " + a + " and " + b +
                               " (expected intrinsics M1 D1 M2 D2 and extrinsics R T R1 R2 P1 P2 Q)");
    merged.members.push_back(m);
  }
  if (!ta.find("M1") && !ta.find("M2") && !ta.find("camera_matrix") && !ta.find("cameraMatrix") && !ta.find("K"))
    throw std::runtime_error("calibration " + path + ": " + a + " has no camera matrices (M1 / M2): give "
                             "the intrinsics file first, INTRINSICS,EXTRINSICS");
  Reader rd{path, ""};
  return interpret(merged, rd, request);
}

}  // namespace rt_resample
