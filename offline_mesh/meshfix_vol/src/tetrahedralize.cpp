#include <Eigen/Dense>
#include "meshfix_vol/tetrahedralize.h"

#include "meshfix_vol/tetgen_input.h"

#include <sys/wait.h>
#include <tetgen.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>

#include <algorithm>
#include <array>
#include <cstdio>
#include <map>
#include <sstream>

#include "meshfix_vol/exact_predicates.h"

namespace meshfix_vol {

TetMeshCheck check_tet_mesh(const Eigen::MatrixXd& TV, const Eigen::MatrixXi& TT, const Eigen::MatrixXi& F) {
  TetMeshCheck c;
  std::map<std::array<int, 3>, int> count;
  static const int kFace[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
  for (Eigen::Index t = 0; t < TT.rows(); ++t) {
    if (orient3d(TV.row(TT(t, 0)), TV.row(TT(t, 1)), TV.row(TT(t, 2)), TV.row(TT(t, 3))) <= 0) ++c.non_positive;
    for (const auto& fc : kFace) {
      std::array<int, 3> key{TT(t, fc[0]), TT(t, fc[1]), TT(t, fc[2])};
      std::sort(key.begin(), key.end());
      ++count[key];
    }
  }
  std::map<std::array<int, 3>, bool> boundary;
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    std::array<int, 3> key{F(f, 0), F(f, 1), F(f, 2)};
    std::sort(key.begin(), key.end());
    boundary[key] = true;
    auto it = count.find(key);
    if (it == count.end() || it->second != 1) ++c.missing_boundary_faces;
  }
  for (const auto& [key, n] : count) {
    if (n > 2) ++c.overshared_faces;
    if (n == 1 && !boundary.count(key)) ++c.extra_boundary_faces;
  }
  return c;
}

namespace {

// Runs TetGen in this process. Returns 0 or TetGen's error code.
int run_tetgen(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const TetrahedralizeOptions& options,
               Eigen::MatrixXd& TV, Eigen::MatrixXi& TT) {
  tetgenio in, out;
  tetgen_input(V, F, in);
  std::ostringstream sw;
  sw << "pYQ";
  if (options.radius_edge > 0) sw << "q" << options.radius_edge;
  if (options.max_volume > 0) sw << "a" << options.max_volume;
  std::string switches = sw.str();
  try {
    tetrahedralize(&switches[0], &in, &out);
  } catch (int code) {
    return code == 0 ? 2 : code;
  }
  TV.resize(out.numberofpoints, 3);
  for (int i = 0; i < out.numberofpoints; ++i)
    for (int c = 0; c < 3; ++c) TV(i, c) = out.pointlist[3 * i + c];
  TT.resize(out.numberoftetrahedra, 4);
  const int corners = out.numberofcorners;
  for (int t = 0; t < out.numberoftetrahedra; ++t)
    for (int k = 0; k < 4; ++k) TT(t, k) = out.tetrahedronlist[corners * t + k] - out.firstnumber;
  return 0;
}

void write_all(int fd, const void* data, size_t n) {
  const char* p = static_cast<const char*>(data);
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w <= 0) _exit(3);
    p += w;
    n -= static_cast<size_t>(w);
  }
}

// TetGen can crash (not only throw) on inputs it cannot handle. It runs in a forked child so that
// a crash becomes an error message; the result comes back through a pipe.
int run_tetgen_isolated(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const TetrahedralizeOptions& options,
                        Eigen::MatrixXd& TV, Eigen::MatrixXi& TT) {
  int fds[2];
  if (::pipe(fds) != 0) return run_tetgen(V, F, options, TV, TT);
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    return run_tetgen(V, F, options, TV, TT);
  }
  if (pid == 0) {
    ::close(fds[0]);
    Eigen::MatrixXd cv;
    Eigen::MatrixXi ct;
    const int32_t code = run_tetgen(V, F, options, cv, ct);
    const int64_t np = code == 0 ? cv.rows() : 0, nt = code == 0 ? ct.rows() : 0;
    write_all(fds[1], &code, sizeof code);
    write_all(fds[1], &np, sizeof np);
    write_all(fds[1], &nt, sizeof nt);
    if (code == 0) {
      const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> rv = cv;
      const Eigen::Matrix<int32_t, Eigen::Dynamic, 4, Eigen::RowMajor> rt = ct.cast<int32_t>();
      write_all(fds[1], rv.data(), sizeof(double) * 3 * static_cast<size_t>(np));
      write_all(fds[1], rt.data(), sizeof(int32_t) * 4 * static_cast<size_t>(nt));
    }
    ::close(fds[1]);
    _exit(0);
  }
  ::close(fds[1]);
  std::string data;
  char buf[1 << 16];
  for (;;) {
    const ssize_t r = ::read(fds[0], buf, sizeof buf);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) break;
    data.append(buf, static_cast<size_t>(r));
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFSIGNALED(status))
    throw TetGenError("TetGen crashed (signal " + std::to_string(WTERMSIG(status)) +
                      ") on this surface (shortest edge / bounding box diagonal " +
                      std::to_string(edge_extent_ratio(V, F)) +
                      "); if the flows moved it, see the report's area statistics for distortion");
  const size_t head = sizeof(int32_t) + 2 * sizeof(int64_t);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || data.size() < head)
    throw TetGenError("TetGen's worker process failed");
  int32_t code;
  int64_t np, nt;
  std::memcpy(&code, data.data(), sizeof code);
  std::memcpy(&np, data.data() + sizeof code, sizeof np);
  std::memcpy(&nt, data.data() + sizeof code + sizeof np, sizeof nt);
  if (code != 0) return code;
  if (data.size() != head + sizeof(double) * 3 * static_cast<size_t>(np) + sizeof(int32_t) * 4 * static_cast<size_t>(nt))
    throw TetGenError("TetGen's worker process returned a truncated mesh");
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> rv(np, 3);
  Eigen::Matrix<int32_t, Eigen::Dynamic, 4, Eigen::RowMajor> rt(nt, 4);
  std::memcpy(rv.data(), data.data() + head, sizeof(double) * 3 * static_cast<size_t>(np));
  std::memcpy(rt.data(), data.data() + head + sizeof(double) * 3 * static_cast<size_t>(np), sizeof(int32_t) * 4 * static_cast<size_t>(nt));
  TV = rv;
  TT = rt.cast<int>();
  return 0;
}

}  // namespace

double edge_extent_ratio(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, double* shortest, double* diagonal) {
  if (V.rows() == 0 || F.rows() == 0) return 0;
  const double diag = (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
  double e = HUGE_VAL;
  for (Eigen::Index f = 0; f < F.rows(); ++f)
    for (int k = 0; k < 3; ++k) e = std::min(e, (V.row(F(f, k)) - V.row(F(f, (k + 1) % 3))).norm());
  if (shortest) *shortest = e;
  if (diagonal) *diagonal = diag;
  return diag > 0 ? e / diag : 0;
}

std::string edge_extent_problem(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  double e = 0, d = 0;
  const double r = edge_extent_ratio(V, F, &e, &d);
  if (!(r < kMinEdgeExtentRatio)) return "";
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "the shortest edge (%.3g) is %.3g of the bounding box diagonal (%.3g), below TetGen's relative "
                "tolerance of %.0e: TetGen cannot mesh it (it merges vertices or crashes) and rescaling does not "
                "change the ratio; remove the far-away vertices or split the mesh into parts of similar size",
                e, r, d, kMinEdgeExtentRatio);
  return buf;
}

void tetrahedralize(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const TetrahedralizeOptions& options,
                    Eigen::MatrixXd& TV, Eigen::MatrixXi& TT) {
  const std::string badly_conditioned = edge_extent_problem(V, F);
  if (!badly_conditioned.empty()) throw TetGenError("not run: " + badly_conditioned);
  const int code = run_tetgen_isolated(V, F, options, TV, TT);
  if (code != 0) {
    // TetGen's terminatetetgen codes: 1 out of memory, 2 internal error, 3 self-intersection,
    // 4 a too small feature / input precision, 5 facet intersection, 10 input error.
    const char* what = code == 3 || code == 5 ? "the surface self-intersects (or faces nearly touch)"
                       : code == 4          ? "a feature is too small for the input precision"
                       : code == 1          ? "out of memory"
                                            : "internal or input error";
    throw TetGenError("TetGen failed (code " + std::to_string(code) + "): " + what);
  }
  if (TT.rows() <= 0) throw TetGenError("TetGen produced no tetrahedra");
  if (TV.rows() < V.rows()) throw TetGenError("TetGen dropped input vertices (duplicates?)");
  if (TV.topRows(V.rows()) != V) throw TetGenError("TetGen moved or reordered input vertices");
  const TetMeshCheck c = check_tet_mesh(TV, TT, F);
  if (!c.ok()) {
    std::ostringstream s;
    s << "TetGen output violates the mesh requirements: " << c.non_positive << " non-positive tets, "
      << c.missing_boundary_faces << " input faces not on the boundary, " << c.overshared_faces
      << " over-shared faces, " << c.extra_boundary_faces << " extra boundary faces";
    throw TetGenError(s.str());
  }
}

}  // namespace meshfix_vol
