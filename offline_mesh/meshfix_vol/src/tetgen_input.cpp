#include "meshfix_vol/tetgen_input.h"

namespace meshfix_vol {

void tetgen_input(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, tetgenio& in) {
  in.firstnumber = 0;
  in.numberofpoints = static_cast<int>(V.rows());
  in.pointlist = new REAL[3 * V.rows()];
  for (Eigen::Index i = 0; i < V.rows(); ++i)
    for (int c = 0; c < 3; ++c) in.pointlist[3 * i + c] = V(i, c);
  if (F.rows() == 0) return;
  in.numberoffacets = static_cast<int>(F.rows());
  in.facetlist = new tetgenio::facet[F.rows()];
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    tetgenio::facet& fa = in.facetlist[f];
    tetgenio::init(&fa);
    fa.numberofpolygons = 1;
    fa.polygonlist = new tetgenio::polygon[1];
    tetgenio::init(&fa.polygonlist[0]);
    fa.polygonlist[0].numberofvertices = 3;
    fa.polygonlist[0].vertexlist = new int[3];
    for (int k = 0; k < 3; ++k) fa.polygonlist[0].vertexlist[k] = F(f, k);
  }
}

}  // namespace meshfix_vol
