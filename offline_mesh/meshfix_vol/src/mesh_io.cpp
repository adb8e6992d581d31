#include <Eigen/Dense>
#include "meshfix_vol/mesh_io.h"
#include "meshfix_vol/triangulate_polygon.h"

#include "rt_resample/atomic_output.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

namespace meshfix_vol {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw MeshIoError(path + ": " + what);
}

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot open for reading");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A count declared by a file (or reached while reading one) above the element limit.
[[noreturn]] void too_many(const std::string& path, const std::string& what, long double n,
                           long long limit) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.0Lf", n);
  fail(path, std::string(buf) + " " + what + ", more than the limit of " + std::to_string(limit) +
                 " (--max-elements)");
}

// Whole-token decimal integer in [0, INT64_MAX] ("1e12", "-1", "12x", "" are refused).
bool parse_count(const std::string& s, long long& out) {
  if (s.empty() || s.size() > 19) return false;
  for (char c : s)
    if (c < '0' || c > '9') return false;
  char* end = nullptr;
  errno = 0;
  out = std::strtoll(s.c_str(), &end, 10);
  return errno == 0 && *end == '\0';
}

struct Builder {
  long long max_elements = kDefaultMaxElements;
  std::vector<double> xyz;
  std::vector<int> tri;
  void add_vertex(const std::string& path, const double* c) {
    if (static_cast<long long>(xyz.size() / 3) >= max_elements)
      too_many(path, "vertices or more", static_cast<long double>(max_elements) + 1, max_elements);
    xyz.insert(xyz.end(), c, c + 3);
  }
  void add_polygon(const std::string& path, const std::vector<long long>& poly) {
    if (poly.size() < 3) fail(path, "face with fewer than 3 vertices");
    if (static_cast<long long>(tri.size() / 3 + poly.size() - 2) > max_elements)
      too_many(path, "triangles or more", static_cast<long double>(tri.size() / 3 + poly.size() - 2),
               max_elements);
    const long long n = static_cast<long long>(xyz.size() / 3);
    for (long long v : poly)
      if (v < 0 || v >= n) fail(path, "face index " + std::to_string(v) + " out of range [0," +
                                          std::to_string(n) + ")");
    // Fan for convex faces, ear clipping for concave ones (triangulate_polygon.h); `corners` is
    // reused from face to face, so reading allocates nothing per face.
    corners.clear();
    triangulate_polygon(xyz.data(), n, poly, corners);
    for (long long v : corners) tri.push_back(static_cast<int>(v));
  }
  std::vector<long long> corners;  // add_polygon's scratch
  void finish(const std::string& path, Eigen::MatrixXd& V, Eigen::MatrixXi& F) const {
    if (xyz.empty()) fail(path, "no vertices");
    if (tri.empty()) fail(path, "no faces");
    V.resize(static_cast<Eigen::Index>(xyz.size() / 3), 3);
    for (Eigen::Index i = 0; i < V.rows(); ++i)
      for (int c = 0; c < 3; ++c) V(i, c) = xyz[3 * i + c];
    F.resize(static_cast<Eigen::Index>(tri.size() / 3), 3);
    for (Eigen::Index i = 0; i < F.rows(); ++i)
      for (int c = 0; c < 3; ++c) F(i, c) = tri[3 * i + c];
  }
};

bool parse_double(const std::string& s, double& out) {
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  return end != s.c_str() && end == s.c_str() + s.size();  // the whole token (a NUL inside it too)
}

void read_obj(const std::string& path, const std::string& data, Builder& b) {
  std::istringstream in(data);
  std::string line;
  long long lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    std::istringstream ls(line);
    std::string tag;
    if (!(ls >> tag)) continue;
    if (tag == "v") {
      std::string t[3];
      double c[3];
      for (int k = 0; k < 3; ++k)
        if (!(ls >> t[k]) || !parse_double(t[k], c[k]))
          fail(path, "line " + std::to_string(lineno) + ": bad vertex");
      b.add_vertex(path, c);
    } else if (tag == "f") {
      std::vector<long long> poly;
      std::string tok;
      const long long n = static_cast<long long>(b.xyz.size() / 3);
      while (ls >> tok) {
        const std::string first = tok.substr(0, tok.find('/'));
        char* end = nullptr;
        errno = 0;
        const long long idx = std::strtoll(first.c_str(), &end, 10);
        if (end == first.c_str() || end != first.c_str() + first.size() || idx == 0 || errno == ERANGE ||
            idx < -n)
          fail(path, "line " + std::to_string(lineno) + ": bad face index '" + tok + "'");
        poly.push_back(idx > 0 ? idx - 1 : n + idx);  // negative: relative to the end
      }
      b.add_polygon(path + " line " + std::to_string(lineno), poly);
    }
    // vt, vn, g, o, s, usemtl, mtllib and comments carry nothing a solid needs.
  }
}

// Tokenizer over a text buffer that skips '#' comments (OFF allows them anywhere).
struct Tokens {
  std::istringstream in;
  size_t size;
  explicit Tokens(const std::string& s) : in(s), size(s.size()) {}
  bool next(std::string& tok) {
    while (in >> tok) {
      if (tok[0] != '#') return true;
      std::string rest;
      std::getline(in, rest);
    }
    return false;
  }
};

void read_off(const std::string& path, const std::string& data, Builder& b) {
  Tokens t(data);
  std::string tok;
  if (!t.next(tok)) fail(path, "empty file");
  // OFF, COFF, NOFF, CNOFF, STOFF ... ; the 4OFF / nOFF dimensions are not 3D triangle meshes.
  if (tok.size() < 3 || tok.compare(tok.size() - 3, 3, "OFF") != 0 || tok.find('4') != std::string::npos ||
      tok.find('n') != std::string::npos)
    fail(path, "not an OFF file (header '" + tok + "')");
  const bool has_color = tok.find('C') != std::string::npos;
  const bool has_normal = tok.find('N') != std::string::npos;
  const bool has_tex = tok.find("ST") != std::string::npos;
  long long nv = 0, nf = 0, ne = 0;
  std::string a, c, d;
  if (!t.next(a) || !t.next(c) || !t.next(d)) fail(path, "missing counts");
  if (!parse_count(a, nv) || !parse_count(c, nf) || !parse_count(d, ne))
    fail(path, "bad counts '" + a + " " + c + " " + d + "' (three non-negative integers expected)");
  if (nv <= 0 || nf <= 0) fail(path, "no vertices or no faces");
  if (nv > b.max_elements) too_many(path, "vertices declared", static_cast<long double>(nv), b.max_elements);
  if (nf > b.max_elements) too_many(path, "faces declared", static_cast<long double>(nf), b.max_elements);
  // The shortest vertex line is "0 0 0\n" (6 bytes), the shortest face "3 0 1 2\n" (8).
  const long double need = 6.0L * nv + 8.0L * nf - 1;
  if (need > static_cast<long double>(t.size))
    fail(path, "declares " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
                   " faces, which need at least " + std::to_string(static_cast<long long>(need)) +
                   " bytes; the file has " + std::to_string(t.size));
  const int extra = (has_normal ? 3 : 0) + (has_color ? 4 : 0) + (has_tex ? 2 : 0);
  // Per-vertex colors may be 3 or 4 numbers; read the rest of the line instead of counting.
  std::string rest;
  std::getline(t.in, rest);
  for (long long i = 0; i < nv; ++i) {
    std::string line;
    do {
      if (!std::getline(t.in, line)) fail(path, "file ends inside the vertex list");
      const auto h = line.find('#');
      if (h != std::string::npos) line.resize(h);
    } while (line.find_first_not_of(" \t\r") == std::string::npos);
    std::istringstream ls(line);
    std::string s[3];
    double x[3];
    for (int k = 0; k < 3; ++k)
      if (!(ls >> s[k]) || !parse_double(s[k], x[k]))
        fail(path, "bad vertex " + std::to_string(i));
    b.add_vertex(path, x);
  }
  (void)extra;
  for (long long i = 0; i < nf; ++i) {
    std::string s;
    if (!t.next(s)) fail(path, "file ends inside the face list");
    long long k = 0;
    if (!parse_count(s, k)) fail(path, "bad face " + std::to_string(i));
    if (k < 3 || k > 1000000 || 2 * k > static_cast<long long>(t.size))
      fail(path, "bad face size in face " + std::to_string(i));
    std::vector<long long> poly(static_cast<size_t>(k));
    for (auto& v : poly) {
      if (!t.next(s)) fail(path, "file ends inside face " + std::to_string(i));
      if (!parse_count(s, v)) fail(path, "bad index in face " + std::to_string(i));
    }
    std::string line;
    std::getline(t.in, line);  // face colors, if any
    b.add_polygon(path, poly);
  }
}

// ---- PLY ----
enum class PlyType { i8, u8, i16, u16, i32, u32, f32, f64 };

PlyType ply_type(const std::string& path, const std::string& s) {
  if (s == "char" || s == "int8") return PlyType::i8;
  if (s == "uchar" || s == "uint8") return PlyType::u8;
  if (s == "short" || s == "int16") return PlyType::i16;
  if (s == "ushort" || s == "uint16") return PlyType::u16;
  if (s == "int" || s == "int32") return PlyType::i32;
  if (s == "uint" || s == "uint32") return PlyType::u32;
  if (s == "float" || s == "float32") return PlyType::f32;
  if (s == "double" || s == "float64") return PlyType::f64;
  fail(path, "unknown PLY type '" + s + "'");
}

int ply_size(PlyType t) {
  switch (t) {
    case PlyType::i8: case PlyType::u8: return 1;
    case PlyType::i16: case PlyType::u16: return 2;
    case PlyType::i32: case PlyType::u32: case PlyType::f32: return 4;
    case PlyType::f64: return 8;
  }
  return 0;
}

struct PlyProperty {
  std::string name;
  bool is_list = false;
  PlyType count_type = PlyType::u8, type = PlyType::f32;
};
struct PlyElement {
  std::string name;
  long long count = 0;
  std::vector<PlyProperty> props;
};

class PlyReader {
 public:
  PlyReader(const std::string& path, const std::string& data, size_t pos, int format)
      : path_(path), data_(data), pos_(pos), format_(format) {
    if (format_ == 0) text_.str(data_.substr(pos_));
  }
  double read(PlyType t) {
    if (format_ == 0) {
      std::string s;
      double v;
      if (!(text_ >> s) || !parse_double(s, v)) fail(path_, "bad or missing PLY value");
      return v;
    }
    const int n = ply_size(t);
    if (pos_ + n > data_.size()) fail(path_, "file ends inside the PLY data");
    unsigned char b[8];
    std::memcpy(b, data_.data() + pos_, n);
    pos_ += n;
    const bool little = format_ == 1;
    const uint16_t one = 1;
    const bool host_little = *reinterpret_cast<const unsigned char*>(&one) == 1;
    if (little != host_little) std::reverse(b, b + n);
    switch (t) {
      case PlyType::i8: { int8_t v; std::memcpy(&v, b, 1); return v; }
      case PlyType::u8: { uint8_t v; std::memcpy(&v, b, 1); return v; }
      case PlyType::i16: { int16_t v; std::memcpy(&v, b, 2); return v; }
      case PlyType::u16: { uint16_t v; std::memcpy(&v, b, 2); return v; }
      case PlyType::i32: { int32_t v; std::memcpy(&v, b, 4); return v; }
      case PlyType::u32: { uint32_t v; std::memcpy(&v, b, 4); return v; }
      case PlyType::f32: { float v; std::memcpy(&v, b, 4); return v; }
      case PlyType::f64: { double v; std::memcpy(&v, b, 8); return v; }
    }
    return 0;
  }

 private:
  const std::string& path_;
  const std::string& data_;
  size_t pos_;
  int format_;  // 0 ascii, 1 little endian, 2 big endian
  std::istringstream text_;
};

void read_ply(const std::string& path, const std::string& data, Builder& b) {
  const size_t end_header = data.find("end_header");
  if (data.compare(0, 3, "ply") != 0 || end_header == std::string::npos)
    fail(path, "not a PLY file");
  size_t body = data.find('\n', end_header);
  if (body == std::string::npos) fail(path, "PLY header not terminated");
  ++body;
  std::istringstream header(data.substr(0, end_header));
  std::string line;
  int format = -1;
  std::vector<PlyElement> elements;
  while (std::getline(header, line)) {
    std::istringstream ls(line);
    std::string w;
    if (!(ls >> w)) continue;
    if (w == "format") {
      std::string f;
      ls >> f;
      format = f == "ascii" ? 0 : f == "binary_little_endian" ? 1 : f == "binary_big_endian" ? 2 : -1;
      if (format < 0) fail(path, "unknown PLY format '" + f + "'");
    } else if (w == "element") {
      PlyElement e;
      std::string count;
      ls >> e.name >> count;
      if (!parse_count(count, e.count))
        fail(path, "bad PLY element count '" + count + "' for '" + e.name + "' (a non-negative integer expected)");
      if (e.count > b.max_elements)
        too_many(path, "'" + e.name + "' elements declared", static_cast<long double>(e.count), b.max_elements);
      elements.push_back(e);
    } else if (w == "property") {
      if (elements.empty()) fail(path, "PLY property before any element");
      PlyProperty p;
      std::string t;
      ls >> t;
      if (t == "list") {
        std::string ct, it;
        ls >> ct >> it >> p.name;
        p.is_list = true;
        p.count_type = ply_type(path, ct);
        p.type = ply_type(path, it);
      } else {
        p.type = ply_type(path, t);
        ls >> p.name;
      }
      elements.back().props.push_back(p);
    }
  }
  if (format < 0) fail(path, "PLY header has no format line");
  // Every declared element needs bytes in the body: at least its fixed-size values (binary) or
  // one character and one separator per value (ascii; a list holds at least its count). Checked
  // before anything is allocated or read, so a header declaring 10^12 elements fails at once.
  long double need = 0;
  for (const PlyElement& e : elements) {
    long double per = 0;
    for (const PlyProperty& p : e.props)
      per += format == 0 ? 2 : ply_size(p.is_list ? p.count_type : p.type);
    need += per * static_cast<long double>(e.count);
  }
  if (format == 0 && need > 0) need -= 1;  // no separator after the last value
  const long double have = static_cast<long double>(data.size() - body);
  if (need > have) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "the PLY header declares data of at least %.0Lf bytes; the file has %.0Lf",
                  need, have);
    fail(path, buf);
  }
  PlyReader r(path, data, body, format);
  // A list's length, read as a double from the file: a whole number that fits in what is left.
  auto list_length = [&](double n) {
    if (!(n >= 0 && n <= 1e6) || n != std::floor(n)) fail(path, "bad PLY list length");
    return static_cast<long long>(n);
  };
  bool have_vertices = false, have_faces = false;
  for (const PlyElement& e : elements) {
    if (e.name == "vertex") {
      int ix[3] = {-1, -1, -1};
      for (size_t k = 0; k < e.props.size(); ++k) {
        if (e.props[k].name == "x") ix[0] = static_cast<int>(k);
        if (e.props[k].name == "y") ix[1] = static_cast<int>(k);
        if (e.props[k].name == "z") ix[2] = static_cast<int>(k);
      }
      if (ix[0] < 0 || ix[1] < 0 || ix[2] < 0) fail(path, "PLY vertex element lacks x, y or z");
      b.xyz.reserve(static_cast<size_t>(3 * e.count));  // e.count <= max_elements and the file size
      for (long long i = 0; i < e.count; ++i) {
        double xyz[3] = {0, 0, 0};
        for (size_t k = 0; k < e.props.size(); ++k) {
          const PlyProperty& p = e.props[k];
          if (p.is_list) {
            const long long n = list_length(r.read(p.count_type));
            for (long long j = 0; j < n; ++j) r.read(p.type);
            continue;
          }
          const double v = r.read(p.type);
          for (int c = 0; c < 3; ++c)
            if (ix[c] == static_cast<int>(k)) xyz[c] = v;
        }
        b.add_vertex(path, xyz);
      }
      have_vertices = true;
    } else if (e.name == "face") {
      int li = -1;
      for (size_t k = 0; k < e.props.size(); ++k)
        if (e.props[k].is_list && (e.props[k].name == "vertex_indices" || e.props[k].name == "vertex_index"))
          li = static_cast<int>(k);
      if (li < 0) fail(path, "PLY face element lacks vertex_indices");
      for (long long i = 0; i < e.count; ++i) {
        std::vector<long long> poly;
        for (size_t k = 0; k < e.props.size(); ++k) {
          const PlyProperty& p = e.props[k];
          if (!p.is_list) {
            r.read(p.type);
            continue;
          }
          const long long n = list_length(r.read(p.count_type));
          for (long long j = 0; j < n; ++j) {
            const double v = r.read(p.type);
            if (static_cast<int>(k) != li) continue;
            if (!(v >= -1 && v <= 9.2e18) || v != std::floor(v)) fail(path, "bad PLY vertex index");
            poly.push_back(static_cast<long long>(v));
          }
        }
        b.add_polygon(path, poly);
      }
      have_faces = true;
    } else if (!e.props.empty()) {  // an element without properties has no data
      for (long long i = 0; i < e.count; ++i)
        for (const PlyProperty& p : e.props) {
          if (p.is_list) {
            const long long n = list_length(r.read(p.count_type));
            for (long long j = 0; j < n; ++j) r.read(p.type);
          } else {
            r.read(p.type);
          }
        }
    }
  }
  if (!have_vertices || !have_faces) fail(path, "PLY file lacks a vertex or face element");
}

// ---- STL ----
// Corners are welded by their bits (+0 and -0 as one): a NaN compares equal to everything as a
// double key (no strict weak order), which welded NaN corners onto other vertices and hid them
// from the input check.
using StlKey = std::array<uint64_t, 3>;
void add_stl_triangle(const std::string& path, Builder& b, std::map<StlKey, int>& index, const double p[9]) {
  std::vector<long long> tri(3);
  for (int k = 0; k < 3; ++k) {
    StlKey key;
    for (int c = 0; c < 3; ++c) {
      const double v = p[3 * k + c] == 0.0 ? 0.0 : p[3 * k + c];
      std::memcpy(&key[c], &v, 8);
    }
    auto it = index.find(key);
    if (it == index.end()) {
      it = index.emplace(key, static_cast<int>(b.xyz.size() / 3)).first;
      b.add_vertex(path, p + 3 * k);
    }
    tri[k] = it->second;
  }
  if (static_cast<long long>(b.tri.size() / 3) >= b.max_elements)
    too_many(path, "triangles or more", static_cast<long double>(b.max_elements) + 1, b.max_elements);
  b.tri.insert(b.tri.end(), {static_cast<int>(tri[0]), static_cast<int>(tri[1]), static_cast<int>(tri[2])});
}

void read_stl(const std::string& path, const std::string& data, Builder& b) {
  std::map<StlKey, int> index;
  // Binary STL may also start with "solid"; its size is exactly 84 + 50 n.
  bool binary = true;
  uint32_t n = 0;
  if (data.size() >= 84) {
    std::memcpy(&n, data.data() + 80, 4);
    binary = data.size() == 84 + 50ull * n;
    if (binary && n > static_cast<uint64_t>(b.max_elements))
      too_many(path, "triangles declared", n, b.max_elements);
  } else {
    binary = false;
  }
  if (!binary && data.compare(0, 5, "solid") != 0) fail(path, "neither ascii nor binary STL");
  if (binary) {
    for (uint32_t t = 0; t < n; ++t) {
      const char* rec = data.data() + 84 + 50ull * t;
      double p[9];
      for (int k = 0; k < 9; ++k) {
        float f;
        std::memcpy(&f, rec + 12 + 4 * k, 4);
        p[k] = f;
      }
      add_stl_triangle(path, b, index, p);
    }
    return;
  }
  std::istringstream in(data);
  std::string w;
  std::vector<double> corners;
  while (in >> w) {
    if (w == "vertex") {
      for (int k = 0; k < 3; ++k) {
        std::string s;
        double v;
        if (!(in >> s) || !parse_double(s, v)) fail(path, "bad STL vertex");
        corners.push_back(v);
      }
    } else if (w == "endloop") {
      if (corners.size() != 9) fail(path, "STL facet without exactly 3 vertices");
      add_stl_triangle(path, b, index, corners.data());
      corners.clear();
    }
  }
}

// ---- writers ----
// Through a temporary file beside `path` and a rename: never a partial file
// (rt_resample/atomic_output.h); its failure is a MeshIoError like every mesh I/O error.
void write_text(const std::string& path, const std::string& text) {
  try {
    rt_resample::cli::write_file_atomically(path, text);
  } catch (const rt_resample::cli::OutputError& e) {
    throw MeshIoError(e.what());
  }
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

template <class T>
void put(std::string& s, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  const uint16_t one = 1;
  if (*reinterpret_cast<const unsigned char*>(&one) != 1) std::reverse(b, b + sizeof(T));
  s.append(b, sizeof(T));
}

}  // namespace

std::string file_extension(const std::string& path) {
  const size_t slash = path.find_last_of("/\\");
  const size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string e = path.substr(dot + 1);
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

namespace {
using Reader = void (*)(const std::string&, const std::string&, Builder&);

// The reader of a format, or a MeshIoError naming the extension; `name` prefixes the message.
Reader reader_for(const std::string& name) {
  const std::string ext = file_extension(name);
  if (ext == "obj") return read_obj;
  if (ext == "off") return read_off;
  if (ext == "ply") return read_ply;
  if (ext == "stl") return read_stl;
  fail(name, "unknown mesh format '." + ext + "' (use .obj, .off, .ply or .stl)");
}
}  // namespace

void read_mesh_data(const std::string& name, const std::string& bytes, Eigen::MatrixXd& V,
                    Eigen::MatrixXi& F, long long max_elements) {
  const Reader read = reader_for(name);
  Builder b;
  b.max_elements = std::max(1LL, std::min(max_elements, kMaxElementsCap));
  read(name, bytes, b);
  b.finish(name, V, F);
}

void read_mesh(const std::string& path, Eigen::MatrixXd& V, Eigen::MatrixXi& F,
               long long max_elements) {
  reader_for(path);  // an unknown extension is reported before the file is opened
  read_mesh_data(path, read_all(path), V, F, max_elements);
}

void write_mesh(const std::string& path, const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                bool binary) {
  const std::string ext = file_extension(path);
  std::string s;
  if (ext == "obj") {
    for (Eigen::Index i = 0; i < V.rows(); ++i)
      s += "v " + num(V(i, 0)) + " " + num(V(i, 1)) + " " + num(V(i, 2)) + "\n";
    for (Eigen::Index i = 0; i < F.rows(); ++i)
      s += "f " + std::to_string(F(i, 0) + 1) + " " + std::to_string(F(i, 1) + 1) + " " +
           std::to_string(F(i, 2) + 1) + "\n";
  } else if (ext == "off") {
    s = "OFF\n" + std::to_string(V.rows()) + " " + std::to_string(F.rows()) + " 0\n";
    for (Eigen::Index i = 0; i < V.rows(); ++i)
      s += num(V(i, 0)) + " " + num(V(i, 1)) + " " + num(V(i, 2)) + "\n";
    for (Eigen::Index i = 0; i < F.rows(); ++i)
      s += "3 " + std::to_string(F(i, 0)) + " " + std::to_string(F(i, 1)) + " " +
           std::to_string(F(i, 2)) + "\n";
  } else if (ext == "ply") {
    s = std::string("ply\nformat ") + (binary ? "binary_little_endian" : "ascii") +
        " 1.0\nelement vertex " + std::to_string(V.rows()) +
        "\nproperty double x\nproperty double y\nproperty double z\nelement face " +
        std::to_string(F.rows()) + "\nproperty list uchar int vertex_indices\nend_header\n";
    for (Eigen::Index i = 0; i < V.rows(); ++i) {
      if (binary) for (int c = 0; c < 3; ++c) put<double>(s, V(i, c));
      else s += num(V(i, 0)) + " " + num(V(i, 1)) + " " + num(V(i, 2)) + "\n";
    }
    for (Eigen::Index i = 0; i < F.rows(); ++i) {
      if (binary) {
        put<uint8_t>(s, 3);
        for (int c = 0; c < 3; ++c) put<int32_t>(s, F(i, c));
      } else {
        s += "3 " + std::to_string(F(i, 0)) + " " + std::to_string(F(i, 1)) + " " +
             std::to_string(F(i, 2)) + "\n";
      }
    }
  } else if (ext == "stl") {
    auto normal = [&](Eigen::Index f) {
      const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
      const Eigen::Vector3d n = (b - a).cross(c - a);
      const double len = n.norm();
      return len > 0 ? Eigen::Vector3d(n / len) : Eigen::Vector3d::Zero();
    };
    if (binary) {
      s.assign(80, '\0');
      std::memcpy(&s[0], "meshfix-vol binary STL", 22);
      put<uint32_t>(s, static_cast<uint32_t>(F.rows()));
      for (Eigen::Index f = 0; f < F.rows(); ++f) {
        const Eigen::Vector3d n = normal(f);
        for (int c = 0; c < 3; ++c) put<float>(s, static_cast<float>(n[c]));
        for (int k = 0; k < 3; ++k)
          for (int c = 0; c < 3; ++c) put<float>(s, static_cast<float>(V(F(f, k), c)));
        put<uint16_t>(s, 0);
      }
    } else {
      s = "solid meshfix_vol\n";
      for (Eigen::Index f = 0; f < F.rows(); ++f) {
        const Eigen::Vector3d n = normal(f);
        s += " facet normal " + num(n[0]) + " " + num(n[1]) + " " + num(n[2]) + "\n  outer loop\n";
        for (int k = 0; k < 3; ++k)
          s += "   vertex " + num(V(F(f, k), 0)) + " " + num(V(F(f, k), 1)) + " " +
               num(V(F(f, k), 2)) + "\n";
        s += "  endloop\n endfacet\n";
      }
      s += "endsolid meshfix_vol\n";
    }
  } else {
    fail(path, "unknown mesh format '." + ext + "' (use .obj, .off, .ply or .stl)");
  }
  write_text(path, s);
}

}  // namespace meshfix_vol
