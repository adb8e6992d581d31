#include "rt_resample/map_file.h"

#include <sys/stat.h>

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "rt_resample/warps.h"

namespace rt_resample {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw std::runtime_error(path + ": " + what);
}

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

bool ends_with(const std::string& s, const char* t) {
  const std::size_t n = std::strlen(t);
  if (s.size() < n) return false;
  for (std::size_t i = 0; i < n; ++i)
    if (std::tolower(static_cast<unsigned char>(s[s.size() - n + i])) != t[i]) return false;
  return true;
}

// A float32 plane set: channels interleaved, rows top to bottom.
struct Planes {
  long long width = 0, height = 0;
  int channels = 0;
  std::vector<float> data;
};

long long remaining_bytes(std::FILE* f, const std::string& path) {
  const long here = std::ftell(f);
  if (here < 0 || std::fseek(f, 0, SEEK_END) != 0) fail(path, "cannot seek");
  const long end = std::ftell(f);
  if (end < 0 || std::fseek(f, here, SEEK_SET) != 0) fail(path, "cannot seek");
  return (long long)end - here;
}

void check_size(const std::string& path, long long w, long long h, int channels, long long have) {
  if (w < 1 || h < 1) fail(path, "empty map (" + std::to_string(w) + "x" + std::to_string(h) + ")");
  if (w > (1LL << 20) || h > (1LL << 20) || w * h > kMaxMapPixels)
    fail(path, "a " + std::to_string(w) + "x" + std::to_string(h) + " map is larger than the " +
                   std::to_string(kMaxMapPixels) + "-pixel limit");
  const long long need = w * h * channels * 4;
  if (have < need)
    fail(path, "truncated: the header declares " + std::to_string(w) + "x" + std::to_string(h) + "x" +
                   std::to_string(channels) + " float32 (" + std::to_string(need) + " bytes), the file holds " +
                   std::to_string(have) + " after the header");
  if (have > need) fail(path, std::to_string(have - need) + " bytes after the declared data (not one map?)");
}

bool host_little_endian() {
  const std::uint16_t one = 1;
  unsigned char b;
  std::memcpy(&b, &one, 1);
  return b == 1;
}

void read_floats(std::FILE* f, const std::string& path, float* dst, std::size_t n, bool little_endian) {
  if (std::fread(dst, 4, n, f) != n) fail(path, "read error or truncated data");
  if (little_endian != host_little_endian()) {
    for (std::size_t i = 0; i < n; ++i) {
      unsigned char b[4];
      std::memcpy(b, dst + i, 4);
      std::swap(b[0], b[3]);
      std::swap(b[1], b[2]);
      std::memcpy(dst + i, b, 4);
    }
  }
}

// PFM: "PF" (3 channels) or "Pf" (1), width, height, scale (< 0: little-endian), one whitespace
// character, then the rows bottom to top.
Planes read_pfm(std::FILE* f, const std::string& path) {
  char head[3] = {};
  if (std::fread(head, 1, 2, f) != 2 || head[0] != 'P' || (head[1] != 'F' && head[1] != 'f'))
    fail(path, "not a PFM file (no 'PF' / 'Pf' header)");
  auto token = [&](const char* what) {
    std::string t;
    int c = std::fgetc(f);
    while (c != EOF && std::isspace(c)) c = std::fgetc(f);
    while (c != EOF && !std::isspace(c) && t.size() < 32) {
      t += char(c);
      c = std::fgetc(f);
    }
    if (t.empty() || c == EOF) fail(path, std::string("truncated PFM header (no ") + what + ")");
    return t;  // the single whitespace after it is consumed
  };
  auto integer = [&](const char* what) {
    const std::string t = token(what);
    char* end = nullptr;
    errno = 0;
    const long long v = std::strtoll(t.c_str(), &end, 10);
    if (*end || errno) fail(path, std::string("bad PFM ") + what + " '" + t + "'");
    return v;
  };
  Planes p;
  p.channels = head[1] == 'F' ? 3 : 1;
  p.width = integer("width");
  p.height = integer("height");
  const std::string st = token("scale");
  char* end = nullptr;
  const double scale = std::strtod(st.c_str(), &end);
  if (*end || scale == 0 || !std::isfinite(scale)) fail(path, "bad PFM scale '" + st + "'");
  check_size(path, p.width, p.height, p.channels, remaining_bytes(f, path));
  const std::size_t row = std::size_t(p.width) * p.channels;
  p.data.resize(row * std::size_t(p.height));
  for (long long y = p.height - 1; y >= 0; --y) read_floats(f, path, p.data.data() + std::size_t(y) * row, row, scale < 0);
  return p;
}

// .npy: "\x93NUMPY", version, header length (2 bytes in 1.0, 4 in 2.0 / 3.0), then a Python dict
// literal {'descr': '<f4', 'fortran_order': False, 'shape': (H, W, 2), } padded with spaces.
Planes read_npy(std::FILE* f, const std::string& path, bool want_pair_plane) {
  unsigned char m[10];
  if (std::fread(m, 1, 8, f) != 8 || std::memcmp(m, "\x93NUMPY", 6) != 0)
    fail(path, "not a numpy .npy file (no \\x93NUMPY magic)");
  const int major = m[6];
  if (major < 1 || major > 3) fail(path, ".npy format version " + std::to_string(major) + "." + std::to_string(m[7]) + " (1.0, 2.0 and 3.0 are read)");
  std::size_t hlen = 0;
  if (major == 1) {
    if (std::fread(m, 1, 2, f) != 2) fail(path, "truncated .npy header");
    hlen = m[0] | std::size_t(m[1]) << 8;
  } else {
    if (std::fread(m, 1, 4, f) != 4) fail(path, "truncated .npy header");
    hlen = m[0] | std::size_t(m[1]) << 8 | std::size_t(m[2]) << 16 | std::size_t(m[3]) << 24;
  }
  if (hlen > 65536) fail(path, ".npy header of " + std::to_string(hlen) + " bytes (not a map)");
  std::string h(hlen, '\0');
  if (std::fread(&h[0], 1, hlen, f) != hlen) fail(path, "truncated .npy header");
  auto value_of = [&](const char* key) -> std::string {
    const std::string k = std::string("'") + key + "'";
    const std::size_t p = h.find(k);
    if (p == std::string::npos) fail(path, std::string(".npy header without '") + key + "': " + h);
    std::size_t b = h.find(':', p + k.size());
    if (b == std::string::npos) fail(path, ".npy header is malformed: " + h);
    ++b;
    while (b < h.size() && h[b] == ' ') ++b;
    std::size_t e = b;
    if (b < h.size() && h[b] == '(') {
      e = h.find(')', b);
      if (e == std::string::npos) fail(path, ".npy header is malformed: " + h);
      return h.substr(b + 1, e - b - 1);
    }
    if (b < h.size() && h[b] == '\'') {
      e = h.find('\'', b + 1);
      if (e == std::string::npos) fail(path, ".npy header is malformed: " + h);
      return h.substr(b + 1, e - b - 1);
    }
    while (e < h.size() && h[e] != ',' && h[e] != '}') ++e;
    return h.substr(b, e - b);
  };
  const std::string descr = value_of("descr");
  const std::string fortran = value_of("fortran_order");
  const std::string shape = value_of("shape");
  if (descr != "<f4") {
    std::string why = "dtype '" + descr + "'";
    if (descr == "<f8" || descr == "=f8" || descr == "|f8") why += " (float64)";
    if (descr.size() > 1 && descr[0] == '>') why += " (big-endian)";
    fail(path, why + ": maps are little-endian float32 ('<f4'); save m.astype('<f4')");
  }
  if (fortran != "False")
    fail(path, "Fortran-ordered array: save numpy.ascontiguousarray(m) (C order)");
  std::vector<long long> dims;
  std::size_t k = 0;
  while (k < shape.size()) {
    while (k < shape.size() && (shape[k] == ' ' || shape[k] == ',')) ++k;
    if (k >= shape.size()) break;
    char* end = nullptr;
    errno = 0;
    const long long v = std::strtoll(shape.c_str() + k, &end, 10);
    if (end == shape.c_str() + k || errno || v < 0) fail(path, ".npy shape (" + shape + ") is malformed");
    dims.push_back(v);
    k = std::size_t(end - shape.c_str());
  }
  Planes p;
  auto shape_text = [&] { return "(" + shape + ")"; };
  if (want_pair_plane) {
    if (dims.size() == 3 && dims[2] == 1) dims.pop_back();
    if (dims.size() != 2)
      fail(path, "shape " + shape_text() + ": one of two map files must be (H, W) float32 (x or y alone)");
    p.channels = 1;
  } else {
    if (dims.size() == 3 && dims[0] == 2 && dims[2] != 2)
      fail(path, "shape " + shape_text() + " is planar (2, H, W): save numpy.dstack((map_x, map_y)) as (H, W, 2), "
                 "or give the two planes as X.npy,Y.npy");
    if (dims.size() != 3 || dims[2] != 2)
      fail(path, "shape " + shape_text() + ": a map is (H, W, 2) float32, x then y (or two (H, W) files X,Y)");
    p.channels = 2;
  }
  p.height = dims[0];
  p.width = dims[1];
  check_size(path, p.width, p.height, p.channels, remaining_bytes(f, path));
  p.data.resize(std::size_t(p.width) * std::size_t(p.height) * std::size_t(p.channels));
  read_floats(f, path, p.data.data(), p.data.size(), true);
  return p;
}

// Where the files come from: the file system (read_map_file) or memory (read_map_memory).
// open() gives nullptr with errno set when there is no such file.
struct Files {
  const MapFileBytes* memory = nullptr;
  bool exists(const std::string& path) const {
    if (memory) return memory->count(path) != 0;
    struct stat st {};
    return ::stat(path.c_str(), &st) == 0;
  }
  File open(const std::string& path) const {
    if (!memory) return File(std::fopen(path.c_str(), "rb"));
    const auto it = memory->find(path);
    if (it == memory->end()) {
      errno = ENOENT;
      return File();
    }
    // glibc >= 2.22 opens an empty buffer too (reads end at once).
    return File(::fmemopen(const_cast<char*>(it->second.data()), it->second.size(), "rb"));
  }
};

Planes read_planes(const Files& files, const std::string& path, bool pair_plane) {
  File f = files.open(path);
  if (!f) fail(path, std::string("cannot open (") + std::strerror(errno) + ")");
  if (ends_with(path, ".npy")) return read_npy(f.get(), path, pair_plane);
  if (ends_with(path, ".pfm")) return read_pfm(f.get(), path);
  fail(path, "unknown map file type (expected .npy or .pfm)");
}

CoordMap read_map(const Files& files, const std::string& arg) {
  CoordMap map;
  const std::size_t comma = arg.find(',');
  if (comma == std::string::npos || files.exists(arg)) {
    const Planes p = read_planes(files, arg, false);
    if (p.channels == 1)
      fail(arg, "a single-channel map holds x or y alone: give both files as X,Y");
    if (p.channels == 3) {
      // x, y, and a third channel that must be zero: anything else is probably cv2's BGR order.
      for (std::size_t i = 2; i < p.data.size(); i += 3) {
        if (p.data[i] != 0.0f)
          fail(arg, "the third channel is not all zero (pixel " + std::to_string(i / 3 % p.width) + "," +
                        std::to_string(i / 3 / p.width) + " holds " + std::to_string(p.data[i]) +
                        "): a 3-channel map PFM holds x, y, 0. cv2.imwrite stores arrays as BGR, so "
                        "cv2.imwrite(f, numpy.dstack((x, y, 0))) writes (0, y, x): write "
                        "numpy.dstack((zeros, y, x)) with cv2, or save numpy.dstack((x, y)) as .npy");
      }
    }
    map.width = int(p.width);
    map.height = int(p.height);
    const std::size_t n = std::size_t(p.width) * std::size_t(p.height);
    map.x.resize(n);
    map.y.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      map.x[i] = p.data[i * p.channels];
      map.y[i] = p.data[i * p.channels + 1];
    }
    return map;
  }
  const std::string a = arg.substr(0, comma), b = arg.substr(comma + 1);
  if (a.empty() || b.empty() || b.find(',') != std::string::npos)
    fail(arg, "expected MAP (.npy (H, W, 2) or 3-channel .pfm) or two single-channel files X,Y");
  const Planes px = read_planes(files, a, true), py = read_planes(files, b, true);
  if (px.channels != 1) fail(a, "the x map of X,Y must have one channel, this PFM has 3");
  if (py.channels != 1) fail(b, "the y map of X,Y must have one channel, this PFM has 3");
  if (px.width != py.width || px.height != py.height)
    fail(arg, "the x map is " + std::to_string(px.width) + "x" + std::to_string(px.height) + ", the y map " +
                  std::to_string(py.width) + "x" + std::to_string(py.height));
  map.width = int(px.width);
  map.height = int(px.height);
  map.x.assign(px.data.begin(), px.data.end());
  map.y.assign(py.data.begin(), py.data.end());
  return map;
}

}  // namespace

CoordMap read_map_file(const std::string& arg) { return read_map(Files{}, arg); }

CoordMap read_map_memory(const std::string& arg, const MapFileBytes& files) {
  Files f;
  f.memory = &files;
  return read_map(f, arg);
}

}  // namespace rt_resample
