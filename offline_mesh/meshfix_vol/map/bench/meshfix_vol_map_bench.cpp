// Benchmark (not a test): Ω on a ~29k-face bar whose ends interpenetrate (a ring bent 2π + 0.5),
// from two U_0: a helix of larger pitch (U_0 close to V_0, as the reverse flow leaves it) and the
// straight bar (every part turns, up to 2π + 0.5). Prints wall and CPU seconds of Ω and the
// validator's verdict as one JSON object per case.
// usage: meshfix-vol-map-bench [along across]   (default 900 4 -> 28,864 faces)
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>

#include "meshfix_vol_map/bent_bar.h"
#include "meshfix_vol_map/check_volume_mesh.h"
#include "meshfix_vol_map/map_to_input.h"
#include "meshfix_vol_map/tetrahedralize_surface.h"

using namespace meshfix_vol_map;

int main(int argc, char** argv) {
  const int along = argc > 1 ? std::atoi(argv[1]) : 900, across = argc > 2 ? std::atoi(argv[2]) : 4;
  if (along < 4 || across < 2 || across % 2) {
    std::fprintf(stderr, "usage: meshfix-vol-map-bench [along>=4 across(even)>=2]\n");
    return 2;
  }
  const double radius = 3, angle = 2 * M_PI + 0.5;
  const BarSurface bar = make_bar_surface(radius * angle, 1.0, along, across);
  const Eigen::MatrixXd V0 = bend_bar(bar.P, radius, 0.35);
  for (const char* which : {"helix", "straight"}) {
    const Eigen::MatrixXd U0 = std::string(which) == "helix" ? bend_bar(bar.P, radius, 1.6) : bar.P;
    Eigen::MatrixXd TV;
    Eigen::MatrixXi T;
    std::string error;
    const auto g0 = std::chrono::steady_clock::now();
    if (!tetrahedralize_surface(U0, bar.F, "pq1.5Y", TV, T, error)) {
      std::fprintf(stderr, "meshfix-vol-map-bench: %s\n", error.c_str());
      return 1;
    }
    const double tetgen = std::chrono::duration<double>(std::chrono::steady_clock::now() - g0).count();
    MapToInputOptions opt;
    opt.progress = [](const std::string& s) {
      if (s.find(" step ") == std::string::npos) std::fprintf(stderr, "%s\n", s.c_str());
    };
    const std::clock_t c0 = std::clock();
    const MapToInputResult r = map_to_input(TV, T, V0, bar.F, opt);
    const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    const VolumeMeshCheck c = check_volume_mesh(r.TV, r.T, V0, bar.F);
    std::printf("{\"case\": \"%s -> ring\", \"faces\": %ld, \"tetgen_seconds\": %.2f, \"tets_in\": %ld, "
                "\"omega_seconds\": %.2f, \"omega_cpu_seconds\": %.2f, \"path\": \"%s\", \"steps\": %d, "
                "\"refinements\": %d, \"tets_out\": %ld, \"valid\": %s, \"inverted\": %lld, "
                "\"min_dihedral_deg\": %.2f, \"max_boundary_deviation\": %g}\n",
                which, long(bar.F.rows()), tetgen, long(T.rows()), r.seconds, cpu, r.path.c_str(), r.steps,
                r.refinements, long(r.T.rows()), r.valid && c.valid ? "true" : "false", c.inverted(),
                c.min_dihedral_deg, c.max_boundary_deviation);
    if (!r.valid) std::fprintf(stderr, "meshfix-vol-map-bench: %s\n", r.message.c_str());
  }
  return 0;
}
