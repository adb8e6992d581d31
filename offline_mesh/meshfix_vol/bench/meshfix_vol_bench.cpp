// Benchmark (not a test): Φ and Ψ on a ~30k-face self-intersecting coiled capsule.
// usage: meshfix-vol-bench [rings segments turns [once [OUT.obj]]]   (default 320 48 1.3 -> ~31k
// faces; once: only the refactor variant; OUT.obj: write the model and exit)
#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstdlib>

#include "meshfix_vol/cmcf_flow.h"
#include "meshfix_vol/mesh_io.h"
#include "meshfix_vol/reverse_flow.h"
#include "meshfix_vol/shapes.h"

int main(int argc, char** argv) {
  using namespace meshfix_vol;
  std::setvbuf(stdout, nullptr, _IONBF, 0);
  const int rings = argc > 1 ? std::atoi(argv[1]) : 320;
  const int segments = argc > 2 ? std::atoi(argv[2]) : 48;
  const double turns = argc > 3 ? std::atof(argv[3]) : 1.3;
  Eigen::MatrixXd V;
  Eigen::MatrixXi F;
  coiled_capsule(1.0, 0.3, turns, 0.35, rings, segments, V, F);
  if (argc > 5) {  // write the model instead of timing it
    write_mesh(argv[5], V, F);
    return 0;
  }
  SelfIntersections det(F);
  const Normalization n = unit_area_normalization(V, F);
  const Eigen::MatrixXd Vn = n.apply(V);
  auto t0 = std::chrono::steady_clock::now();
  const auto pairs = det.intersecting_pairs(Vn);
  const double one = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("model: coiled capsule, %ld faces, %zu intersecting pairs (one query %.4f s)\n",
              static_cast<long>(F.rows()), pairs.size(), one);
  for (FixedSolve mode : {FixedSolve::kRefactor, FixedSolve::kSchur}) {
    std::clock_t c0 = std::clock();
    t0 = std::chrono::steady_clock::now();
    const CmcfResult flow = cmcf_flow(Vn, F, det, CmcfOptions{});
    const double phi = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double phi_cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    std::printf("phi: %zu steps, %.3f s wall, %.3f s cpu (solve %.3f s, detect %.3f s, %.0f pairs/s)\n", flow.states.size() - 1,
                phi, phi_cpu, flow.solve_seconds, flow.detect_seconds,
                flow.counted_seconds > 0 ? flow.detected_pairs / flow.counted_seconds : 0.0);
    ReverseFlowOptions ro;
    ro.fixed_solve = mode;
    double edge = 0;
    for (Eigen::Index f = 0; f < F.rows(); ++f) edge += (Vn.row(F(f, 0)) - Vn.row(F(f, 1))).norm();
    ro.margin = 0.005 * edge / F.rows();
    c0 = std::clock();
    t0 = std::chrono::steady_clock::now();
    const ReverseFlowResult rev = reverse_flow(flow.states, F, det, ro);
    const double psi = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double psi_cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    std::printf("psi (%s): %.3f s wall, %.3f s cpu (factor %.3f, solve %.3f, local %.3f, detect %.3f, register %.3f), "
                "%d contact re-solves, max %d fixed vertices, %d relaxation steps, intersection-free %s\n",
                mode == FixedSolve::kRefactor ? "refactor" : "schur", psi, psi_cpu, rev.factor_seconds, rev.solve_seconds,
                rev.local_seconds, rev.detect_seconds, rev.register_seconds, rev.contact_rounds,
                rev.max_fixed_vertices, rev.relaxation_steps, rev.intersection_free ? "yes" : "NO");
    if (argc > 4) break;
  }
  return 0;
}
