#include "meshfix_vol_map/tet_mesh_io.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <memory>
#include <set>
#include <vector>

#include "rt_resample/atomic_output.h"
#include "text_tokens.h"

namespace meshfix_vol_map {
namespace {

using detail::TextTokens;
using detail::within_limit;

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool fill(const std::vector<double>& xyz, const std::vector<long long>& tet, long long base,
          Eigen::MatrixXd& TV, Eigen::MatrixXi& T, std::string& error, const std::string& path) {
  const long long nv = static_cast<long long>(xyz.size() / 3);
  if (nv == 0) return error = path + ": no vertices", false;
  TV.resize(nv, 3);
  for (long long i = 0; i < nv; ++i)
    for (int k = 0; k < 3; ++k) TV(i, k) = xyz[3 * i + k];
  const long long nt = static_cast<long long>(tet.size() / 4);
  T.resize(nt, 4);
  for (long long t = 0; t < nt; ++t) {
    for (int k = 0; k < 4; ++k) {
      // base is 0 or 1, so the comparisons cannot overflow (an index of INT64_MIN did).
      const long long x = tet[4 * t + k];
      if (x < base || x - base > 2147483647LL) {
        error = path + ": tetrahedron " + std::to_string(t) + " has vertex index " + std::to_string(x) +
                (x < base ? " below the first index " + std::to_string(base) : std::string(" out of range"));
        return false;
      }
      T(t, k) = static_cast<int>(x - base);
    }
  }
  if (nt == 0) {
    error = path + ": no tetrahedra";
    return false;
  }
  return true;
}

// ---- Medit .mesh ---------------------------------------------------------------------------
bool read_medit(const std::string& path, const std::string& text, long long lim,
                Eigen::MatrixXd& TV, Eigen::MatrixXi& T, std::string& error) {
  TextTokens tok(text, '#');
  std::vector<double> xyz;
  std::vector<long long> tet;
  bool have_vertices = false, have_tets = false, ended = false;
  // Known sections and the number of values per item (Medit's reference counted in).
  const std::pair<const char*, int> kSkip[] = {
      {"edges", 3},           {"triangles", 4},        {"quadrilaterals", 5},
      {"hexahedra", 9},       {"prisms", 7},           {"corners", 1},
      {"ridges", 1},          {"requiredvertices", 1}, {"requirededges", 1},
      {"requiredtriangles", 1}, {"normals", 3},        {"normalatvertices", 2},
      {"tangents", 3},        {"tangentatvertices", 2}};
  while (!tok.done() && !ended) {
    const int ln = tok.line();
    const std::string key = lower(tok.next());
    long long v = 0;
    if (key == "meshversionformatted") {
      if (!tok.next_int(v, error, "mesh version")) return error = path + ": " + error, false;
      if (v != 1 && v != 2) {
        error = path + ": unsupported MeshVersionFormatted " + std::to_string(v);
        return false;
      }
    } else if (key == "dimension") {
      if (!tok.next_int(v, error, "dimension")) return error = path + ": " + error, false;
      if (v != 3) {
        error = path + ": Dimension " + std::to_string(v) + " (a tetrahedral mesh needs 3)";
        return false;
      }
    } else if (key == "vertices") {
      // A second section would replace the first: not a file this reader understands.
      if (have_vertices) return error = path + ": a second Vertices section at line " + std::to_string(ln), false;
      long long n = 0;
      if (!tok.next_int(n, error, "vertex count") ||
          !within_limit(n, lim, "vertices declared", error) || n < 0 || n > tok.remaining() / 4)
        return error = path + ": " + (error.empty() ? "bad vertex count" : error), false;
      xyz.resize(3 * n);
      for (long long i = 0; i < n; ++i) {
        for (int k = 0; k < 3; ++k)
          if (!tok.next_double(xyz[3 * i + k], error, "vertex coordinate"))
            return error = path + ": " + error, false;
        if (!tok.next_int(v, error, "vertex reference")) return error = path + ": " + error, false;
      }
      have_vertices = true;
    } else if (key == "tetrahedra") {
      if (have_tets) return error = path + ": a second Tetrahedra section at line " + std::to_string(ln), false;
      long long n = 0;
      if (!tok.next_int(n, error, "tetrahedron count") ||
          !within_limit(n, lim, "tetrahedra declared", error) || n < 0 || n > tok.remaining() / 5)
        return error = path + ": " + (error.empty() ? "bad tetrahedron count" : error), false;
      tet.resize(4 * n);
      for (long long i = 0; i < n; ++i) {
        for (int k = 0; k < 4; ++k)
          if (!tok.next_int(tet[4 * i + k], error, "tetrahedron vertex"))
            return error = path + ": " + error, false;
        if (!tok.next_int(v, error, "tetrahedron reference"))
          return error = path + ": " + error, false;
      }
      have_tets = true;
    } else if (key == "end") {
      ended = true;
    } else {
      int per = 0;
      for (const auto& s : kSkip)
        if (key == s.first) per = s.second;
      if (!per) {
        error = path + ": unknown section '" + key + "' at line " + std::to_string(ln);
        return false;
      }
      long long n = 0;
      if (!tok.next_int(n, error, "item count") || !within_limit(n, lim, "items declared", error) ||
          n < 0 || n > tok.remaining() / per)
        return error = path + ": " + (error.empty() ? "bad item count" : error), false;
      for (long long i = 0; i < n * per; ++i) {
        double d;
        if (!tok.next_double(d, error, "value")) return error = path + ": " + error, false;
      }
    }
  }
  if (!have_vertices || !have_tets) {
    error = path + ": Medit file without " + std::string(have_vertices ? "Tetrahedra" : "Vertices");
    return false;
  }
  return fill(xyz, tet, 1, TV, T, error, path);
}

// ---- Gmsh .msh (ASCII 2.2 and 4.1) -----------------------------------------------------------
bool read_gmsh(const std::string& path, const std::string& text, long long lim, Eigen::MatrixXd& TV,
               Eigen::MatrixXi& T, std::string& error) {
  TextTokens tok(text, 0);
  std::vector<double> xyz;
  std::vector<long long> tet;
  std::vector<long long> node_tag;
  double version = 0;
  bool have_nodes = false, have_elements = false;
  auto fail = [&](const std::string& e) {
    error = path + ": " + e;
    return false;
  };
  auto skip_to = [&](const std::string& end_tag) {
    while (!tok.done() && tok.peek() != end_tag) tok.next();
    if (tok.done()) return false;
    tok.next();
    return true;
  };
  while (!tok.done()) {
    const std::string sec = tok.next();
    if (sec == "$MeshFormat") {
      if (version != 0) return fail("a second $MeshFormat section at line " + std::to_string(tok.line()));
      long long ft = 0, ds = 0;
      if (!tok.next_double(version, error, "format version") ||
          !tok.next_int(ft, error, "file type") || !tok.next_int(ds, error, "data size"))
        return fail(error);
      if (ft != 0) return fail("binary Gmsh files are not supported (write ASCII)");
      // 4.0 lays out $Nodes and $Elements differently from 4.1: read as 4.1 it could be misread.
      if (!(version >= 2.0 && version < 3.0) && version != 4.1)
        return fail("unsupported Gmsh format version " + std::to_string(version));
      if (!skip_to("$EndMeshFormat")) return fail("missing $EndMeshFormat");
    } else if (sec == "$Nodes") {
      if (version == 0) return fail("$Nodes before $MeshFormat");
      if (have_nodes) return fail("a second $Nodes section at line " + std::to_string(tok.line()));
      if (version < 3) {
        long long n = 0, tag = 0;
        if (!tok.next_int(n, error, "node count") || !within_limit(n, lim, "nodes declared", error))
          return fail(error);
        if (n < 0 || n > tok.remaining() / 4) return fail("bad node count");
        xyz.resize(3 * n);
        node_tag.resize(n);
        for (long long i = 0; i < n; ++i) {
          if (!tok.next_int(tag, error, "node tag")) return fail(error);
          node_tag[i] = tag;
          for (int k = 0; k < 3; ++k)
            if (!tok.next_double(xyz[3 * i + k], error, "node coordinate")) return fail(error);
        }
      } else {
        long long blocks = 0, n = 0, mn = 0, mx = 0;
        if (!tok.next_int(blocks, error, "entity block count") ||
            !tok.next_int(n, error, "node count") || !tok.next_int(mn, error, "min tag") ||
            !tok.next_int(mx, error, "max tag"))
          return fail(error);
        if (!within_limit(n, lim, "nodes declared", error)) return fail(error);
        if (blocks < 0 || blocks > tok.remaining() / 4 || n < 0 || n > tok.remaining() / 4)
          return fail("bad $Nodes header (" + std::to_string(blocks) + " blocks, " + std::to_string(n) + " nodes)");
        for (long long b = 0; b < blocks; ++b) {
          long long dim = 0, ent = 0, param = 0, cnt = 0;
          if (!tok.next_int(dim, error, "entity dimension") ||
              !tok.next_int(ent, error, "entity tag") || !tok.next_int(param, error, "parametric") ||
              !tok.next_int(cnt, error, "block node count"))
            return fail(error);
          if (param) return fail("parametric nodes are not supported");
          const size_t first = node_tag.size();
          // The blocks may not hold more than the header's n (checked against the limit).
          if (cnt < 0 || cnt > tok.remaining() / 4 || cnt > n - static_cast<long long>(first))
            return fail("bad block node count " + std::to_string(cnt));
          node_tag.resize(first + cnt);
          xyz.resize(3 * (first + cnt));
          for (long long i = 0; i < cnt; ++i)
            if (!tok.next_int(node_tag[first + i], error, "node tag")) return fail(error);
          for (long long i = 0; i < cnt; ++i)
            for (int k = 0; k < 3; ++k)
              if (!tok.next_double(xyz[3 * (first + i) + k], error, "node coordinate"))
                return fail(error);
        }
        if (static_cast<long long>(node_tag.size()) != n)
          return fail("node blocks hold " + std::to_string(node_tag.size()) + " nodes, header says " +
                      std::to_string(n));
      }
      if (tok.next() != "$EndNodes") return fail("missing $EndNodes");
      have_nodes = true;
    } else if (sec == "$Elements") {
      if (!have_nodes) return fail("$Elements before $Nodes");
      if (have_elements) return fail("a second $Elements section at line " + std::to_string(tok.line()));
      std::vector<long long> nodes_per = {0, 2, 3, 4, 4, 8, 6, 5, 3, 6, 9, 10, 27, 18, 14, 1, 8, 20};
      auto nn = [&](long long type) -> long long {
        return (type >= 0 && type < static_cast<long long>(nodes_per.size())) ? nodes_per[type] : -1;
      };
      if (version < 3) {
        long long n = 0;
        if (!tok.next_int(n, error, "element count") ||
            !within_limit(n, lim, "elements declared", error))
          return fail(error);
        if (n < 0 || n > tok.remaining() / 4) return fail("bad element count " + std::to_string(n));
        for (long long e = 0; e < n; ++e) {
          long long id = 0, type = 0, ntags = 0, x = 0;
          if (!tok.next_int(id, error, "element id") || !tok.next_int(type, error, "element type") ||
              !tok.next_int(ntags, error, "tag count"))
            return fail(error);
          if (ntags < 0 || ntags > tok.remaining()) return fail("bad tag count " + std::to_string(ntags));
          for (long long k = 0; k < ntags; ++k)
            if (!tok.next_int(x, error, "element tag")) return fail(error);
          const long long k = nn(type);
          if (k <= 0) return fail("unknown element type " + std::to_string(type));
          for (long long i = 0; i < k; ++i) {
            if (!tok.next_int(x, error, "element node")) return fail(error);
            if (type == 4) tet.push_back(x);
          }
        }
      } else {
        long long blocks = 0, n = 0, mn = 0, mx = 0;
        if (!tok.next_int(blocks, error, "entity block count") ||
            !tok.next_int(n, error, "element count") || !tok.next_int(mn, error, "min tag") ||
            !tok.next_int(mx, error, "max tag"))
          return fail(error);
        if (!within_limit(n, lim, "elements declared", error)) return fail(error);
        if (blocks < 0 || blocks > tok.remaining() / 4 || n < 0 || n > tok.remaining() / 2)
          return fail("bad $Elements header (" + std::to_string(blocks) + " blocks, " + std::to_string(n) +
                      " elements)");
        long long total = 0;
        for (long long b = 0; b < blocks; ++b) {
          long long dim = 0, ent = 0, type = 0, cnt = 0, x = 0;
          if (!tok.next_int(dim, error, "entity dimension") ||
              !tok.next_int(ent, error, "entity tag") || !tok.next_int(type, error, "element type") ||
              !tok.next_int(cnt, error, "block element count"))
            return fail(error);
          const long long k = nn(type);
          if (k <= 0) return fail("unknown element type " + std::to_string(type));
          if (cnt < 0 || cnt > tok.remaining() / (1 + k) || cnt > n - total)
            return fail("bad block element count " + std::to_string(cnt));
          total += cnt;
          for (long long e = 0; e < cnt; ++e) {
            if (!tok.next_int(x, error, "element tag")) return fail(error);
            for (long long i = 0; i < k; ++i) {
              if (!tok.next_int(x, error, "element node")) return fail(error);
              if (type == 4) tet.push_back(x);
            }
          }
        }
        if (total != n)
          return fail("element blocks hold " + std::to_string(total) + " elements, header says " + std::to_string(n));
      }
      if (tok.next() != "$EndElements") return fail("missing $EndElements");
      have_elements = true;
    } else if (!sec.empty() && sec[0] == '$') {
      const std::string end = "$End" + sec.substr(1);
      if (!skip_to(end)) return fail("missing " + end);
    } else {
      return fail("unexpected '" + sec + "' at line " + std::to_string(tok.line()));
    }
  }
  if (!have_nodes || !have_elements) return fail("Gmsh file without $Nodes or $Elements");
  // Node tags -> positions in file order.
  std::vector<std::pair<long long, long long>> by_tag(node_tag.size());
  for (size_t i = 0; i < node_tag.size(); ++i) by_tag[i] = {node_tag[i], static_cast<long long>(i)};
  std::sort(by_tag.begin(), by_tag.end());
  for (size_t i = 1; i < by_tag.size(); ++i)
    if (by_tag[i].first == by_tag[i - 1].first)
      return fail("node tag " + std::to_string(by_tag[i].first) + " appears twice");
  for (long long& x : tet) {
    auto it = std::lower_bound(by_tag.begin(), by_tag.end(), std::make_pair(x, -1LL));
    if (it == by_tag.end() || it->first != x)
      return fail("tetrahedron refers to unknown node tag " + std::to_string(x));
    x = it->second;
  }
  return fill(xyz, tet, 0, TV, T, error, path);
}

// ---- legacy VTK ------------------------------------------------------------------------------
bool read_vtk(const std::string& path, const std::string& text, long long lim, Eigen::MatrixXd& TV,
              Eigen::MatrixXi& T, std::string& error) {
  auto fail = [&](const std::string& e) {
    error = path + ": " + e;
    return false;
  };
  // Line 1 "# vtk DataFile Version x.y", line 2 a free title: tokenize from line 3 on.
  size_t p1 = text.find('\n');
  if (p1 == std::string::npos || text.compare(0, 5, "# vtk") != 0)
    return fail("not a legacy VTK file (no '# vtk DataFile' header)");
  size_t p2 = text.find('\n', p1 + 1);
  if (p2 == std::string::npos) return fail("truncated VTK header");
  TextTokens tok(text.substr(p2 + 1), 0);
  if (lower(tok.next()) != "ascii") return fail("only ASCII VTK files are supported");
  if (lower(tok.next()) != "dataset" || lower(tok.next()) != "unstructured_grid")
    return fail("DATASET UNSTRUCTURED_GRID expected");
  std::vector<double> xyz;
  std::vector<long long> conn, offsets;
  std::vector<long long> types;
  bool modern = false;
  std::set<std::string> seen;
  while (!tok.done()) {
    const std::string key = lower(tok.next());
    // A repeated section would replace (or, for CELLS, mix with) the first: refused.
    if ((key == "points" || key == "cells" || key == "cell_types") && !seen.insert(key).second)
      return fail("a second " + key + " section at line " + std::to_string(tok.line() + 2));
    if (key == "points") {
      long long n = 0;
      if (!tok.next_int(n, error, "point count") || !within_limit(n, lim, "points declared", error))
        return fail(error);
      if (n < 0 || n > tok.remaining() / 3) return fail("bad point count");
      const std::string type = lower(tok.next());
      if (type != "float" && type != "double")
        return fail("POINTS data type '" + type + "' (float or double expected)");
      xyz.resize(3 * n);
      for (long long i = 0; i < 3 * n; ++i)
        if (!tok.next_double(xyz[i], error, "point coordinate")) return fail(error);
    } else if (key == "cells") {
      long long a = 0, b = 0;
      if (!tok.next_int(a, error, "cell count") || !tok.next_int(b, error, "cell list size") ||
          !within_limit(a, lim, "cells declared", error))
        return fail(error);
      // Each count alone first: a + b overflowed for counts near INT64_MAX.
      if (a < 0 || b < 0 || a > tok.remaining() || b > tok.remaining() - a)
        return fail("bad CELLS counts " + std::to_string(a) + " " + std::to_string(b));
      if (lower(tok.peek()) == "offsets") {  // VTK 5.x: OFFSETS a values, CONNECTIVITY b values
        modern = true;
        tok.next();
        const std::string otype = lower(tok.next());
        if (otype != "vtktypeint64" && otype != "vtktypeint32")
          return fail("OFFSETS data type '" + otype + "' (vtktypeint64 or vtktypeint32 expected)");
        if (a < 1) return fail("OFFSETS needs at least one value");
        offsets.resize(a);
        for (long long i = 0; i < a; ++i)
          if (!tok.next_int(offsets[i], error, "cell offset")) return fail(error);
        if (lower(tok.next()) != "connectivity") return fail("CONNECTIVITY expected after OFFSETS");
        const std::string ctype = lower(tok.next());
        if (ctype != "vtktypeint64" && ctype != "vtktypeint32")
          return fail("CONNECTIVITY data type '" + ctype + "' (vtktypeint64 or vtktypeint32 expected)");
        conn.resize(b);
        for (long long i = 0; i < b; ++i)
          if (!tok.next_int(conn[i], error, "cell connectivity")) return fail(error);
        if (offsets[0] != 0 || offsets[a - 1] != b) return fail("OFFSETS must run from 0 to the CONNECTIVITY size");
        for (long long i = 0; i < a; ++i)
          if (offsets[i] < (i ? offsets[i - 1] : 0) || offsets[i] > b)
            return fail("malformed OFFSETS at cell " + std::to_string(i));
      } else {
        conn.resize(b);
        for (long long i = 0; i < b; ++i)
          if (!tok.next_int(conn[i], error, "cell list value")) return fail(error);
        // Turn "k i0 .. ik-1" records into offsets for one code path below.
        offsets.assign(1, 0);
        std::vector<long long> flat;
        for (long long i = 0, c = 0; c < a; ++c) {
          if (i >= b) return fail("CELLS list shorter than its cell count");
          const long long k = conn[i];
          if (k < 0 || k > b - i - 1) return fail("malformed CELLS record " + std::to_string(c));
          flat.insert(flat.end(), conn.begin() + i + 1, conn.begin() + i + 1 + k);
          offsets.push_back(static_cast<long long>(flat.size()));
          i += 1 + k;
          if (c + 1 == a && i != b) return fail("CELLS list longer than its " + std::to_string(a) + " records");
        }
        conn.swap(flat);
      }
    } else if (key == "cell_types") {
      long long n = 0;
      if (!tok.next_int(n, error, "cell type count") ||
          !within_limit(n, lim, "cell types declared", error))
        return fail(error);
      if (n < 0 || n > tok.remaining()) return fail("bad CELL_TYPES count");
      types.resize(n);
      for (long long i = 0; i < n; ++i)
        if (!tok.next_int(types[i], error, "cell type")) return fail(error);
    } else if (key == "point_data" || key == "cell_data" || key == "field" || key == "metadata") {
      break;  // attributes follow; the geometry is complete
    } else {
      return fail("unexpected keyword '" + key + "' at line " + std::to_string(tok.line() + 2));
    }
  }
  const long long ncell = static_cast<long long>(offsets.empty() ? 0 : offsets.size() - 1);
  if (static_cast<long long>(types.size()) != ncell)
    return fail("CELL_TYPES count " + std::to_string(types.size()) + " differs from " +
                std::to_string(ncell) + " cells" + (modern ? "" : ""));
  std::vector<long long> tet;
  for (long long c = 0; c < ncell; ++c) {
    if (types[c] != 10) continue;
    if (offsets[c + 1] - offsets[c] != 4)
      return fail("tetrahedron cell " + std::to_string(c) + " without 4 points");
    for (long long k = offsets[c]; k < offsets[c + 1]; ++k) tet.push_back(conn[k]);
  }
  return fill(xyz, tet, 0, TV, T, error, path);
}

// ---- TetGen .node + .ele ---------------------------------------------------------------------
bool read_tetgen(const std::string& node_path, const std::string& node_text,
                 const std::string& ele_path, const std::string& ele_text, long long lim,
                 Eigen::MatrixXd& TV, Eigen::MatrixXi& T, std::string& error) {
  TextTokens nt(node_text, '#');
  long long n = 0, dim = 0, nattr = 0, nbm = 0;
  if (!nt.next_int(n, error, "node count") || !within_limit(n, lim, "nodes declared", error) ||
      !nt.next_int(dim, error, "dimension") || !nt.next_int(nattr, error, "attribute count") ||
      !nt.next_int(nbm, error, "marker count"))
    return error = node_path + ": " + error, false;
  if (dim != 3) return error = node_path + ": dimension " + std::to_string(dim) + ", 3 expected", false;
  // Every header field checked, each alone, before it is used in arithmetic: an attribute count
  // near INT64_MAX made `nattr + 1` wrap, the attribute loop read nothing and the file was VALID.
  if (nattr < 0 || nattr > nt.remaining())
    return error = node_path + ": bad attribute count " + std::to_string(nattr), false;
  if (nbm != 0 && nbm != 1)
    return error = node_path + ": boundary marker count " + std::to_string(nbm) + " (0 or 1 expected)", false;
  const long long node_values = 4 + nattr + nbm;
  if (n < 0 || n > nt.remaining() / node_values)
    return error = node_path + ": bad node count " + std::to_string(n), false;
  std::vector<double> xyz(3 * n);
  long long base = 0;
  for (long long i = 0; i < n; ++i) {
    long long id = 0;
    double d = 0;
    if (!nt.next_int(id, error, "node index")) return error = node_path + ": " + error, false;
    if (i == 0) base = id;
    if (base != 0 && base != 1)
      return error = node_path + ": first node index " + std::to_string(id) + " (0 or 1 expected)", false;
    if (id != base + i)
      return error = node_path + ": node " + std::to_string(id) + " out of sequence", false;
    for (int k = 0; k < 3; ++k)
      if (!nt.next_double(xyz[3 * i + k], error, "node coordinate"))
        return error = node_path + ": " + error, false;
    for (long long k = 0; k < nattr + nbm; ++k)
      if (!nt.next_double(d, error, "node attribute")) return error = node_path + ": " + error, false;
  }
  if (!nt.done())
    return error = node_path + ": unexpected '" + nt.peek() + "' at line " + std::to_string(nt.line()) +
                   " after the " + std::to_string(n) + " nodes",
           false;
  TextTokens et(ele_text, '#');
  long long m = 0, per = 0, eattr = 0;
  if (!et.next_int(m, error, "tetrahedron count") ||
      !within_limit(m, lim, "tetrahedra declared", error) ||
      !et.next_int(per, error, "nodes per tet") || !et.next_int(eattr, error, "attribute count"))
    return error = ele_path + ": " + error, false;
  if (per != 4 && per != 10)
    return error = ele_path + ": " + std::to_string(per) + " nodes per tetrahedron", false;
  if (eattr < 0 || eattr > et.remaining())
    return error = ele_path + ": bad attribute count " + std::to_string(eattr), false;
  if (m < 0 || m > et.remaining() / (1 + per + eattr))
    return error = ele_path + ": bad tetrahedron count " + std::to_string(m), false;
  std::vector<long long> tet(4 * m);
  long long ebase = 0;
  for (long long t = 0; t < m; ++t) {
    long long id = 0, x = 0;
    double d = 0;
    if (!et.next_int(id, error, "tetrahedron index")) return error = ele_path + ": " + error, false;
    if (t == 0) ebase = id;
    if ((ebase != 0 && ebase != 1) || id != ebase + t)
      return error = ele_path + ": tetrahedron " + std::to_string(id) + " out of sequence", false;
    for (long long k = 0; k < per; ++k) {
      if (!et.next_int(x, error, "tetrahedron node")) return error = ele_path + ": " + error, false;
      if (k < 4) tet[4 * t + k] = x;
    }
    for (long long k = 0; k < eattr; ++k)
      if (!et.next_double(d, error, "tetrahedron attribute"))
        return error = ele_path + ": " + error, false;
  }
  if (!et.done())
    return error = ele_path + ": unexpected '" + et.peek() + "' at line " + std::to_string(et.line()) +
                   " after the " + std::to_string(m) + " tetrahedra",
           false;
  return fill(xyz, tet, base, TV, T, error, ele_path);
}

// ---- writers ---------------------------------------------------------------------------------
struct FileCloser {
  void operator()(FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<FILE, FileCloser>;

void put_xyz(FILE* f, const Eigen::MatrixXd& TV, Eigen::Index i) {
  std::fprintf(f, "%.17g %.17g %.17g", TV(i, 0), TV(i, 1), TV(i, 2));
}

bool finish(File& f, const std::string& path, std::string& error) {
  const bool ok = !std::ferror(f.get());
  if (std::fclose(f.release()) != 0 || !ok) return error = path + ": write failed", false;
  return true;
}

}  // namespace

namespace {
bool unknown_extension(const std::string& path, std::string& error) {
  error = path + ": unknown tet mesh extension '." + detail::extension_of(path) +
          "' (use .mesh, .msh, .vtk or .node)";
  return false;
}
}  // namespace

bool read_tet_mesh_text(const std::string& name, const std::string& text, Eigen::MatrixXd& TV,
                        Eigen::MatrixXi& T, std::string& error, long long max_elements) {
  const std::string ext = detail::extension_of(name);
  const long long lim = detail::element_limit(max_elements);
  if (ext == "mesh") return read_medit(name, text, lim, TV, T, error);
  if (ext == "msh") return read_gmsh(name, text, lim, TV, T, error);
  if (ext == "vtk") return read_vtk(name, text, lim, TV, T, error);
  return unknown_extension(name, error);
}

bool read_tetgen_text(const std::string& node_name, const std::string& node_text,
                      const std::string& ele_name, const std::string& ele_text, Eigen::MatrixXd& TV,
                      Eigen::MatrixXi& T, std::string& error, long long max_elements) {
  return read_tetgen(node_name, node_text, ele_name, ele_text, detail::element_limit(max_elements),
                     TV, T, error);
}

bool read_tet_mesh(const std::string& path, Eigen::MatrixXd& TV, Eigen::MatrixXi& T,
                   std::string& error, long long max_elements) {
  const std::string ext = detail::extension_of(path);
  if (ext == "node" || ext == "ele") {
    const std::string stem = path.substr(0, path.find_last_of('.'));
    const std::string node_path = stem + ".node", ele_path = stem + ".ele";
    std::string node_text, ele_text;
    if (!detail::read_file(node_path, node_text)) return error = node_path + ": cannot open", false;
    if (!detail::read_file(ele_path, ele_text)) return error = ele_path + ": cannot open", false;
    return read_tetgen_text(node_path, node_text, ele_path, ele_text, TV, T, error, max_elements);
  }
  if (ext != "mesh" && ext != "msh" && ext != "vtk") return unknown_extension(path, error);
  std::string text;
  if (!detail::read_file(path, text)) return error = path + ": cannot open", false;
  return read_tet_mesh_text(path, text, TV, T, error, max_elements);
}

namespace {
// Writes the format of `path`'s extension to main_path (and, for .node, ele_path).
bool write_files(const std::string& path, const std::string& main_path, const std::string& ele_path,
                 const Eigen::MatrixXd& TV, const Eigen::MatrixXi& T, std::string& error,
                 const PointFields& fields) {
  const std::string ext = detail::extension_of(path);
  File f(std::fopen(main_path.c_str(), "wb"));
  if (!f) return error = main_path + ": cannot write", false;
  const Eigen::Index nv = TV.rows(), nt = T.rows();
  if (ext == "mesh") {
    std::fprintf(f.get(), "MeshVersionFormatted 2\nDimension 3\nVertices\n%ld\n", long(nv));
    for (Eigen::Index i = 0; i < nv; ++i) {
      put_xyz(f.get(), TV, i);
      std::fputs(" 0\n", f.get());
    }
    std::fprintf(f.get(), "Tetrahedra\n%ld\n", long(nt));
    for (Eigen::Index t = 0; t < nt; ++t)
      std::fprintf(f.get(), "%d %d %d %d 1\n", T(t, 0) + 1, T(t, 1) + 1, T(t, 2) + 1, T(t, 3) + 1);
    std::fputs("End\n", f.get());
  } else if (ext == "msh") {
    std::fputs("$MeshFormat\n4.1 0 8\n$EndMeshFormat\n", f.get());
    std::fprintf(f.get(), "$Nodes\n1 %ld 1 %ld\n3 1 0 %ld\n", long(nv), long(nv), long(nv));
    for (Eigen::Index i = 0; i < nv; ++i) std::fprintf(f.get(), "%ld\n", long(i + 1));
    for (Eigen::Index i = 0; i < nv; ++i) {
      put_xyz(f.get(), TV, i);
      std::fputc('\n', f.get());
    }
    std::fprintf(f.get(), "$EndNodes\n$Elements\n1 %ld 1 %ld\n3 1 4 %ld\n", long(nt), long(nt),
                 long(nt));
    for (Eigen::Index t = 0; t < nt; ++t)
      std::fprintf(f.get(), "%ld %d %d %d %d\n", long(t + 1), T(t, 0) + 1, T(t, 1) + 1,
                   T(t, 2) + 1, T(t, 3) + 1);
    std::fputs("$EndElements\n", f.get());
  } else if (ext == "vtk") {
    std::fprintf(f.get(),
                 "# vtk DataFile Version 3.0\nqiwarp meshfix-vol tetrahedral mesh\nASCII\n"
                 "DATASET UNSTRUCTURED_GRID\nPOINTS %ld double\n",
                 long(nv));
    for (Eigen::Index i = 0; i < nv; ++i) {
      put_xyz(f.get(), TV, i);
      std::fputc('\n', f.get());
    }
    std::fprintf(f.get(), "CELLS %ld %ld\n", long(nt), long(5 * nt));
    for (Eigen::Index t = 0; t < nt; ++t)
      std::fprintf(f.get(), "4 %d %d %d %d\n", T(t, 0), T(t, 1), T(t, 2), T(t, 3));
    std::fprintf(f.get(), "CELL_TYPES %ld\n", long(nt));
    for (Eigen::Index t = 0; t < nt; ++t) std::fputs("10\n", f.get());
    if (!fields.empty()) {
      std::fprintf(f.get(), "POINT_DATA %ld\n", long(nv));
      for (const auto& [name, values] : fields) {
        if (values.size() != nv) {
          error = path + ": field '" + name + "' has " + std::to_string(values.size()) +
                  " values for " + std::to_string(nv) + " points";
          return false;
        }
        std::fprintf(f.get(), "SCALARS %s double 1\nLOOKUP_TABLE default\n", name.c_str());
        for (Eigen::Index i = 0; i < nv; ++i) std::fprintf(f.get(), "%.17g\n", values[i]);
      }
    }
  } else {  // .node + .ele
    std::fprintf(f.get(), "%ld 3 0 0\n", long(nv));
    for (Eigen::Index i = 0; i < nv; ++i) {
      std::fprintf(f.get(), "%ld ", long(i));
      put_xyz(f.get(), TV, i);
      std::fputc('\n', f.get());
    }
    if (!finish(f, main_path, error)) return false;
    const std::string& ele = ele_path;
    f.reset(std::fopen(ele.c_str(), "wb"));
    if (!f) return error = ele + ": cannot write", false;
    std::fprintf(f.get(), "%ld 4 0\n", long(nt));
    for (Eigen::Index t = 0; t < nt; ++t)
      std::fprintf(f.get(), "%ld %d %d %d %d\n", long(t), T(t, 0), T(t, 1), T(t, 2), T(t, 3));
    return finish(f, ele, error);
  }
  return finish(f, main_path, error);
}
}  // namespace

bool write_tet_mesh(const std::string& path, const Eigen::MatrixXd& TV, const Eigen::MatrixXi& T,
                    std::string& error, const PointFields& fields) {
  const std::string ext = detail::extension_of(path);
  if (ext != "mesh" && ext != "msh" && ext != "vtk" && ext != "node") {
    error = path + ": unknown tet mesh extension '." + ext + "' (use .mesh, .msh, .vtk or .node)";
    return false;
  }
  // Through temporary files beside the targets and renames (rt_resample/atomic_output.h): a
  // failed write leaves no partial file, an interrupt (with install_interrupt_cleanup) none.
  const std::string ele = ext == "node" ? path.substr(0, path.size() - 5) + ".ele" : "";
  std::string tmp, tmp_ele;
  try {
    tmp = rt_resample::cli::make_temp_path(path);
    if (!ele.empty()) tmp_ele = rt_resample::cli::make_temp_path(ele);
  } catch (const std::exception& e) {
    if (!tmp.empty()) rt_resample::cli::remove_temp(tmp);
    return error = e.what(), false;
  }
  auto cleanup = [&] {
    rt_resample::cli::remove_temp(tmp);
    if (!tmp_ele.empty()) rt_resample::cli::remove_temp(tmp_ele);
  };
  if (!write_files(path, tmp, tmp_ele, TV, T, error, fields)) {
    cleanup();
    // Name the target, not the temporary file.
    for (const auto& [t, p] : {std::pair{tmp, path}, {tmp_ele, ele}})
      if (!t.empty())
        for (size_t at; (at = error.find(t)) != std::string::npos;) error.replace(at, t.size(), p);
    return false;
  }
  try {
    if (!tmp_ele.empty()) rt_resample::cli::commit_temp(tmp_ele, ele);
    rt_resample::cli::commit_temp(tmp, path);
  } catch (const std::exception& e) {
    cleanup();
    return error = e.what(), false;
  }
  return true;
}

}  // namespace meshfix_vol_map
