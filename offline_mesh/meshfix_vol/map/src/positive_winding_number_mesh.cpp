#include "meshfix_vol_map/positive_winding_number_mesh.h"

#include <Eigen/Geometry>
#include <cmath>

#include "meshfix_vol_map/tetrahedralize_surface.h"

namespace meshfix_vol_map {

Eigen::VectorXd winding_number(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                               const Eigen::MatrixXd& Q) {
  Eigen::VectorXd w = Eigen::VectorXd::Zero(Q.rows());
  for (Eigen::Index q = 0; q < Q.rows(); ++q) {
    const Eigen::Vector3d p = Q.row(q).transpose();
    double sum = 0;
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
      const Eigen::Vector3d a = V.row(F(f, 0)).transpose() - p, b = V.row(F(f, 1)).transpose() - p,
                            c = V.row(F(f, 2)).transpose() - p;
      const double la = a.norm(), lb = b.norm(), lc = c.norm();
      const double num = a.dot(b.cross(c));
      const double den = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
      sum += 2 * std::atan2(num, den);
    }
    w(q) = sum / (4 * M_PI);
  }
  return w;
}

bool positive_winding_number_mesh(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                                  Eigen::MatrixXd& TV, Eigen::MatrixXi& T,
                                  std::vector<int>& input_to_mesh, std::string& error,
                                  double spacing) {
  if (spacing <= 0) {
    double sum = 0;
    for (Eigen::Index f = 0; f < F.rows(); ++f)
      for (int k = 0; k < 3; ++k) sum += (V.row(F(f, k)) - V.row(F(f, (k + 1) % 3))).norm();
    spacing = sum / (3.0 * F.rows());
  }
  const Eigen::Vector3d lo = V.colwise().minCoeff().transpose(), hi = V.colwise().maxCoeff().transpose();
  std::vector<Eigen::Vector3d> pts;
  for (Eigen::Index i = 0; i < V.rows(); ++i) pts.push_back(V.row(i).transpose());
  const Eigen::Vector3i cells = ((hi - lo) / spacing).array().ceil().cast<int>().max(1);
  std::vector<Eigen::Vector3d> grid;
  for (int i = 0; i <= cells(0); ++i)
    for (int j = 0; j <= cells(1); ++j)
      for (int k = 0; k <= cells(2); ++k)
        grid.push_back(lo + Eigen::Vector3d(i, j, k).cwiseProduct((hi - lo).cwiseQuotient(cells.cast<double>())));
  Eigen::MatrixXd G(grid.size(), 3);
  for (size_t i = 0; i < grid.size(); ++i) G.row(i) = grid[i].transpose();
  const Eigen::VectorXd wg = winding_number(V, F, G);
  // Keep grid points inside and not too close to a surface vertex (they would make slivers).
  for (size_t i = 0; i < grid.size(); ++i) {
    if (wg(i) < 0.5) continue;
    double dmin = INFINITY;
    for (Eigen::Index v = 0; v < V.rows(); ++v) dmin = std::min(dmin, (V.row(v).transpose() - grid[i]).norm());
    if (dmin > 0.35 * spacing) pts.push_back(grid[i]);
  }
  Eigen::MatrixXd P(pts.size(), 3);
  for (size_t i = 0; i < pts.size(); ++i) P.row(i) = pts[i].transpose();
  Eigen::MatrixXd DV;
  Eigen::MatrixXi DT;
  if (!tetrahedralize_points(P, "Q", DV, DT, error)) return false;
  Eigen::MatrixXd C(DT.rows(), 3);
  for (Eigen::Index t = 0; t < DT.rows(); ++t)
    C.row(t) = (DV.row(DT(t, 0)) + DV.row(DT(t, 1)) + DV.row(DT(t, 2)) + DV.row(DT(t, 3))) / 4;
  const Eigen::VectorXd wc = winding_number(V, F, C);
  std::vector<int> keep;
  for (Eigen::Index t = 0; t < DT.rows(); ++t) {
    Eigen::Matrix3d D;
    for (int k = 0; k < 3; ++k) D.col(k) = (DV.row(DT(t, k + 1)) - DV.row(DT(t, 0))).transpose();
    if (wc(t) >= 0.5 && D.determinant() > 0) keep.push_back(static_cast<int>(t));
  }
  if (keep.empty()) return error = "no tet has positive winding number", false;
  std::vector<int> remap(DV.rows(), -1);
  int nv = 0;
  for (int t : keep)
    for (int k = 0; k < 4; ++k)
      if (remap[DT(t, k)] < 0) remap[DT(t, k)] = nv++;
  TV.resize(nv, 3);
  for (Eigen::Index i = 0; i < DV.rows(); ++i)
    if (remap[i] >= 0) TV.row(remap[i]) = DV.row(i);
  T.resize(keep.size(), 4);
  for (size_t i = 0; i < keep.size(); ++i)
    for (int k = 0; k < 4; ++k) T(i, k) = remap[DT(keep[i], k)];
  input_to_mesh.assign(V.rows(), -1);
  for (Eigen::Index i = 0; i < V.rows(); ++i) input_to_mesh[i] = remap[i];  // TetGen keeps input order
  return true;
}

}  // namespace meshfix_vol_map
