#include "meshfix_vol_map/tetrahedralize_surface.h"

#include <tetgen.h>

#include "meshfix_vol/tetgen_input.h"

#include <vector>

namespace meshfix_vol_map {
namespace {

bool run(std::string switches, tetgenio& in, Eigen::MatrixXd& TV, Eigen::MatrixXi& T,
         std::string& error) {
  if (switches.find('Q') == std::string::npos) switches += 'Q';
  tetgenio out;
  std::vector<char> sw(switches.begin(), switches.end());
  sw.push_back('\0');
  try {
    tetrahedralize(sw.data(), &in, &out);
  } catch (int code) {
    error = "TetGen failed (code " + std::to_string(code) +
            (code == 3 ? ": self-intersecting input" : code == 1 ? ": out of memory" : "") + ")";
    return false;
  } catch (...) {
    error = "TetGen failed";
    return false;
  }
  if (out.numberoftetrahedra == 0) {
    error = "TetGen produced no tetrahedra";
    return false;
  }
  TV.resize(out.numberofpoints, 3);
  for (int i = 0; i < out.numberofpoints; ++i)
    for (int k = 0; k < 3; ++k) TV(i, k) = out.pointlist[3 * i + k];
  T.resize(out.numberoftetrahedra, 4);
  for (int t = 0; t < out.numberoftetrahedra; ++t)
    for (int k = 0; k < 4; ++k) T(t, k) = out.tetrahedronlist[out.numberofcorners * t + k];
  return true;
}

}  // namespace

bool tetrahedralize_surface(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                            const std::string& switches, Eigen::MatrixXd& TV, Eigen::MatrixXi& T,
                            std::string& error) {
  tetgenio in;
  meshfix_vol::tetgen_input(V, F, in);
  return run(switches, in, TV, T, error);
}

bool tetrahedralize_points(const Eigen::MatrixXd& P, const std::string& switches,
                           Eigen::MatrixXd& TV, Eigen::MatrixXi& T, std::string& error) {
  tetgenio in;
  meshfix_vol::tetgen_input(P, Eigen::MatrixXi(0, 3), in);
  return run(switches, in, TV, T, error);
}

}  // namespace meshfix_vol_map
