#include "meshfix_vol_map/read_surface_mesh.h"

#include <array>
#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <map>
#include <sstream>
#include <vector>

#include "meshfix_vol/triangulate_polygon.h"
#include "text_tokens.h"

namespace meshfix_vol_map {
namespace {

using detail::TextTokens;
using detail::within_limit;

bool finish(const std::vector<double>& xyz, const std::vector<long long>& faces,
            Eigen::MatrixXd& V, Eigen::MatrixXi& F, std::string& error, const std::string& path) {
  const long long nv = static_cast<long long>(xyz.size() / 3);
  const long long nf = static_cast<long long>(faces.size() / 3);
  if (nv == 0 || nf == 0) return error = path + ": no vertices or no triangles", false;
  V.resize(nv, 3);
  for (long long i = 0; i < nv; ++i)
    for (int k = 0; k < 3; ++k) V(i, k) = xyz[3 * i + k];
  F.resize(nf, 3);
  for (long long f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      const long long v = faces[3 * f + k];
      if (v < 0 || v >= nv)
        return error = path + ": triangle " + std::to_string(f) + " refers to vertex " +
                       std::to_string(v) + " of " + std::to_string(nv),
               false;
      F(f, k) = static_cast<int>(v);
    }
  return true;
}

// The triangles of a polygonal face: meshfix-vol's rule (a fan for a convex face, ear clipping
// for a concave one), the one thing the validator takes from the tool: the input's triangles are
// part of what the input is, and the output's boundary must be exactly those.
void triangulate(const std::vector<double>& xyz, const std::vector<long long>& poly, std::vector<long long>& faces) {
  meshfix_vol::triangulate_polygon(xyz.data(), static_cast<long long>(xyz.size() / 3), poly, faces);
}

bool read_obj(const std::string& path, const std::string& text, long long lim, Eigen::MatrixXd& V,
              Eigen::MatrixXi& F, std::string& error) {
  std::vector<double> xyz;
  std::vector<long long> faces;
  std::istringstream in(text);
  std::string line;
  int ln = 0;
  while (std::getline(in, line)) {
    ++ln;
    const size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream ls(line);
    std::string key;
    if (!(ls >> key)) continue;
    if (key == "v") {
      if (!within_limit(static_cast<long long>(xyz.size() / 3) + 1, lim, "vertices or more", error))
        return error = path + ": line " + std::to_string(ln) + ": " + error, false;
      for (int k = 0; k < 3; ++k) {
        std::string t;
        char* end = nullptr;
        if (!(ls >> t)) return error = path + ": line " + std::to_string(ln) + ": short vertex", false;
        xyz.push_back(std::strtod(t.c_str(), &end));
        if (end == t.c_str() || end != t.c_str() + t.size()) return error = path + ": line " + std::to_string(ln) + ": bad number '" + t + "'", false;
      }
    } else if (key == "f") {
      std::vector<long long> poly;
      std::string corner;
      const long long nv = static_cast<long long>(xyz.size() / 3);
      while (ls >> corner) {
        char* end = nullptr;
        long long v = std::strtoll(corner.c_str(), &end, 10);
        if (end == corner.c_str() || (end != corner.c_str() + corner.size() && *end != '/') || v == 0)
          return error = path + ": line " + std::to_string(ln) + ": bad face corner '" + corner + "'", false;
        poly.push_back(v > 0 ? v - 1 : nv + v);
      }
      if (poly.size() < 3)
        return error = path + ": line " + std::to_string(ln) + ": face with fewer than 3 corners", false;
      if (!within_limit(static_cast<long long>(faces.size() / 3 + poly.size() - 2), lim,
                        "triangles or more", error))
        return error = path + ": line " + std::to_string(ln) + ": " + error, false;
      triangulate(xyz, poly, faces);
    }
  }
  return finish(xyz, faces, V, F, error, path);
}

// OFF as meshfix-vol's reader reads it (offline_mesh/meshfix_vol/src/mesh_io.cpp), so that the
// validator sees the mesh meshfix-vol meshed, not a shifted one: any header ending in "OFF"
// (COFF, NOFF, CNOFF, STOFF, ...; not the 4OFF / nOFF dimensions), a vertex's three coordinates
// on one line with whatever follows them (normal, colour, texture) skipped, a face's corner count
// and corners (which may span lines) with the rest of its last corner's line (a colour) skipped.
bool read_off(const std::string& path, const std::string& text, long long lim, Eigen::MatrixXd& V,
              Eigen::MatrixXi& F, std::string& error) {
  TextTokens tok(text, '#');
  const std::string head = tok.next();
  if (head.size() < 3 || head.compare(head.size() - 3, 3, "OFF") != 0 ||
      head.find_first_of("4n") != std::string::npos)
    return error = path + ": OFF header expected (OFF, COFF, NOFF, STOFF, ...), got '" + head + "'", false;
  long long nv = 0, nf = 0, ne = 0;
  if (!tok.next_int(nv, error, "vertex count") || !tok.next_int(nf, error, "face count") ||
      !tok.next_int(ne, error, "edge count") ||
      !within_limit(nv, lim, "vertices declared", error) ||
      !within_limit(nf, lim, "faces declared", error) || nv < 0 || nf < 0 ||
      nv > tok.remaining() / 3 || nf > tok.remaining())
    return error = path + ": " + (error.empty() ? "bad vertex or face count" : error), false;
  tok.skip_line(tok.last_line());  // as meshfix-vol: the rest of the counts' line
  std::vector<double> xyz(3 * nv);
  for (long long i = 0; i < nv; ++i) {
    const int ln = tok.line();
    for (int k = 0; k < 3; ++k) {
      if (!tok.done() && tok.line() != ln)
        return error = path + ": vertex " + std::to_string(i) + " at line " + std::to_string(ln) +
                       " has fewer than 3 coordinates",
               false;
      if (!tok.next_double(xyz[3 * i + k], error, "vertex coordinate")) return error = path + ": " + error, false;
    }
    tok.skip_line(ln);  // normal, colour, texture coordinates
  }
  std::vector<long long> faces;
  for (long long f = 0; f < nf; ++f) {
    long long k = 0;
    if (!tok.next_int(k, error, "corner count") || k < 3 || k > tok.remaining())
      return error = path + ": " + (error.empty() ? "face with fewer than 3 corners, or truncated" : error), false;
    if (!within_limit(static_cast<long long>(faces.size() / 3) + k - 2, lim, "triangles or more",
                      error))
      return error = path + ": face " + std::to_string(f) + ": " + error, false;
    std::vector<long long> poly(k);
    for (long long i = 0; i < k; ++i)
      if (!tok.next_int(poly[i], error, "face corner")) return error = path + ": " + error, false;
    tok.skip_line(tok.last_line());  // a colour after the corners
    triangulate(xyz, poly, faces);
  }
  // Anything left (a count that is too small) would have been misread.
  if (!tok.done())
    return error = path + ": unexpected '" + tok.peek() + "' at line " + std::to_string(tok.line()) +
                   " after the " + std::to_string(nf) + " faces",
           false;
  return finish(xyz, faces, V, F, error, path);
}

// Welds STL corners with bit-identical coordinates, numbering vertices by first appearance.
struct Welder {
  std::map<std::array<uint64_t, 3>, long long> index;
  std::vector<double> xyz;
  long long add(const double p[3]) {
    std::array<uint64_t, 3> key;
    for (int k = 0; k < 3; ++k) {
      const double v = p[k] == 0.0 ? 0.0 : p[k];  // +0 and -0 are one point
      std::memcpy(&key[k], &v, 8);
    }
    auto [it, fresh] = index.emplace(key, static_cast<long long>(xyz.size() / 3));
    if (fresh) xyz.insert(xyz.end(), p, p + 3);
    return it->second;
  }
};

bool read_stl(const std::string& path, const std::string& text, long long lim, Eigen::MatrixXd& V,
              Eigen::MatrixXi& F, std::string& error) {
  Welder w;
  std::vector<long long> faces;
  const bool maybe_binary = text.size() >= 84;
  uint32_t count = 0;
  if (maybe_binary) std::memcpy(&count, text.data() + 80, 4);
  if (maybe_binary && text.size() == 84 + 50ull * count) {
    if (!within_limit(count, lim, "triangles declared", error))
      return error = path + ": " + error, false;
    for (uint32_t t = 0; t < count; ++t) {
      const char* rec = text.data() + 84 + 50ull * t;
      for (int c = 0; c < 3; ++c) {
        float f[3];
        std::memcpy(f, rec + 12 + 12 * c, 12);
        const double p[3] = {f[0], f[1], f[2]};
        faces.push_back(w.add(p));
      }
    }
    return finish(w.xyz, faces, V, F, error, path);
  }
  TextTokens tok(text, 0);
  if (tok.next() != "solid") return error = path + ": neither binary nor ASCII STL", false;
  while (!tok.done()) {
    const std::string t = tok.next();
    if (t == "vertex") {
      if (!within_limit(static_cast<long long>(faces.size() / 3) + 1, lim, "triangles or more",
                        error))
        return error = path + ": " + error, false;
      double p[3];
      for (int k = 0; k < 3; ++k)
        if (!tok.next_double(p[k], error, "vertex coordinate")) return error = path + ": " + error, false;
      faces.push_back(w.add(p));
    }
  }
  if (faces.size() % 3) return error = path + ": facet without 3 vertices", false;
  return finish(w.xyz, faces, V, F, error, path);
}

// PLY: header, then ASCII or binary elements. Only "vertex" x/y/z and the face index list are
// kept; every other property is read and dropped.
bool read_ply(const std::string& path, const std::string& text, long long lim, Eigen::MatrixXd& V,
              Eigen::MatrixXi& F, std::string& error) {
  auto fail = [&](const std::string& e) { return error = path + ": " + e, false; };
  const size_t hend = text.find("end_header");
  if (text.compare(0, 3, "ply") != 0 || hend == std::string::npos) return fail("not a PLY file");
  size_t body = text.find('\n', hend);
  if (body == std::string::npos) return fail("truncated PLY header");
  ++body;
  struct Prop {
    std::string name, type, count_type;  // count_type non-empty for lists
  };
  struct Element {
    std::string name;
    long long count = 0;
    std::vector<Prop> props;
  };
  std::vector<Element> elems;
  std::string format;
  std::istringstream hs(text.substr(0, hend));
  std::string line;
  while (std::getline(hs, line)) {
    std::istringstream ls(line);
    std::string k;
    ls >> k;
    if (k == "format") ls >> format;
    else if (k == "element") {
      Element e;
      std::string count;
      ls >> e.name >> count;
      // A whole decimal integer ("1e12", "-1", "" refused), checked against the file size below.
      char* end = nullptr;
      errno = 0;
      e.count = std::strtoll(count.c_str(), &end, 10);
      if (count.empty() || count.find_first_not_of("0123456789") != std::string::npos || errno == ERANGE)
        return fail("bad element count '" + count + "' for '" + e.name + "'");
      elems.push_back(e);
    } else if (k == "property") {
      if (elems.empty()) return fail("property before element");
      Prop p;
      std::string t;
      ls >> t;
      if (t == "list") ls >> p.count_type >> p.type >> p.name;
      else {
        p.type = t;
        ls >> p.name;
      }
      elems.back().props.push_back(p);
    }
  }
  const bool ascii = format == "ascii";
  const bool big = format == "binary_big_endian";
  if (!ascii && !big && format != "binary_little_endian") return fail("unknown PLY format '" + format + "'");
  auto size_of = [](const std::string& t) -> int {
    if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
    if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
    if (t == "int" || t == "uint" || t == "float" || t == "int32" || t == "uint32" || t == "float32") return 4;
    if (t == "double" || t == "float64") return 8;
    return 0;
  };
  for (const auto& e : elems)
    for (const auto& p : e.props)
      if (!size_of(p.type) || (!p.count_type.empty() && !size_of(p.count_type)))
        return fail("unknown PLY property type in '" + p.name + "'");
  // Each declared element needs bytes: its fixed-size values (binary; a list at least its count)
  // or a character and a separator per value (ascii). Checked before any element is read.
  long double need = 0;
  for (const auto& e : elems) {
    long double per = 0;
    for (const auto& p : e.props) per += ascii ? 2 : size_of(p.count_type.empty() ? p.type : p.count_type);
    need += per * static_cast<long double>(e.count);
  }
  if (ascii && need > 0) need -= 1;
  if (need > static_cast<long double>(text.size() - body))
    return fail("the PLY header declares more data than the file holds (" + std::to_string(text.size() - body) +
                " bytes)");
  // Then the element limit (an element without properties holds no data: skipped below, whatever
  // its count).
  for (const auto& e : elems)
    if (!e.props.empty() &&
        !within_limit(e.count, lim, ("'" + e.name + "' elements declared").c_str(), error))
      return fail(error);
  size_t pos = body;
  auto bin = [&](const std::string& t, double& out) {
    const int s = size_of(t);
    if (pos + s > text.size()) return false;
    unsigned char b[8];
    std::memcpy(b, text.data() + pos, s);
    pos += s;
    if (big)
      for (int i = 0; i < s / 2; ++i) std::swap(b[i], b[s - 1 - i]);
    if (t == "char" || t == "int8") out = static_cast<int8_t>(b[0]);
    else if (t == "uchar" || t == "uint8") out = b[0];
    else if (t == "short" || t == "int16") { int16_t v; std::memcpy(&v, b, 2); out = v; }
    else if (t == "ushort" || t == "uint16") { uint16_t v; std::memcpy(&v, b, 2); out = v; }
    else if (t == "int" || t == "int32") { int32_t v; std::memcpy(&v, b, 4); out = v; }
    else if (t == "uint" || t == "uint32") { uint32_t v; std::memcpy(&v, b, 4); out = v; }
    else if (t == "float" || t == "float32") { float v; std::memcpy(&v, b, 4); out = v; }
    else { double v; std::memcpy(&v, b, 8); out = v; }
    return true;
  };
  TextTokens tok(ascii ? text.substr(body) : std::string(), 0);
  auto value = [&](const std::string& t, double& out) {
    if (!ascii) return bin(t, out);
    return tok.next_double(out, error, "PLY value");
  };
  std::vector<double> xyz;
  std::vector<long long> faces;
  for (const auto& e : elems) {
    if (e.props.empty()) continue;  // no data
    for (long long i = 0; i < e.count; ++i) {
      double p[3] = {0, 0, 0};
      int have = 0;
      for (const auto& pr : e.props) {
        if (pr.count_type.empty()) {
          double v;
          if (!value(pr.type, v)) return fail("truncated element '" + e.name + "'");
          if (e.name == "vertex") {
            if (pr.name == "x") p[0] = v, have |= 1;
            else if (pr.name == "y") p[1] = v, have |= 2;
            else if (pr.name == "z") p[2] = v, have |= 4;
          }
        } else {
          double c;
          if (!value(pr.count_type, c) || !(c >= 0 && c <= 1e6) || c != static_cast<double>(static_cast<long long>(c)))
            return fail("bad list in '" + e.name + "'");
          std::vector<long long> poly(static_cast<size_t>(c));
          for (auto& x : poly) {
            double v;
            if (!value(pr.type, v)) return fail("truncated list in '" + e.name + "'");
            if (!(v >= -1 && v <= 9.2e18) || v != static_cast<double>(static_cast<long long>(v)))
              return fail("bad index in '" + e.name + "'");
            x = static_cast<long long>(v);
          }
          if (e.name == "face" && (pr.name == "vertex_indices" || pr.name == "vertex_index")) {
            if (poly.size() < 3) return fail("face with fewer than 3 corners");
            triangulate(xyz, poly, faces);
          }
        }
      }
      if (e.name == "vertex") {
        if (have != 7) return fail("vertex without x, y and z");
        xyz.insert(xyz.end(), p, p + 3);
      }
    }
  }
  if (ascii && !tok.done())
    return fail("unexpected '" + tok.peek() + "' after the declared elements (line " + std::to_string(tok.line()) +
                " of the data)");
  return finish(xyz, faces, V, F, error, path);
}

}  // namespace

namespace {
using Reader = bool (*)(const std::string&, const std::string&, long long, Eigen::MatrixXd&,
                        Eigen::MatrixXi&, std::string&);

// The reader of `name`'s extension, or null with `error` set.
Reader reader_for(const std::string& name, std::string& error) {
  const std::string ext = detail::extension_of(name);
  if (ext == "obj") return read_obj;
  if (ext == "off") return read_off;
  if (ext == "stl") return read_stl;
  if (ext == "ply") return read_ply;
  error = name + ": unknown surface extension '." + ext + "' (use .obj, .off, .ply or .stl)";
  return nullptr;
}
}  // namespace

bool read_surface_mesh_text(const std::string& name, const std::string& text, Eigen::MatrixXd& V,
                            Eigen::MatrixXi& F, std::string& error, long long max_elements) {
  const Reader read = reader_for(name, error);
  return read && read(name, text, detail::element_limit(max_elements), V, F, error);
}

bool read_surface_mesh(const std::string& path, Eigen::MatrixXd& V, Eigen::MatrixXi& F,
                       std::string& error, long long max_elements) {
  if (!reader_for(path, error)) return false;  // before the file is opened
  std::string text;
  if (!detail::read_file(path, text)) return error = path + ": cannot open", false;
  return read_surface_mesh_text(path, text, V, F, error, max_elements);
}

}  // namespace meshfix_vol_map
