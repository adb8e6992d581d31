// Every kernel of rt_resample/generated/qi_kernels.h through the reference path: consistent
// definition, polynomial reproduction of its stated order, FIR inversion, identity for
// interpolating kernels, and its stored steady-state factor matching the exact LU.
#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "rt_resample/kernels.h"
#include "rt_resample/reference.h"

using namespace rt_resample;

TEST_CASE("the generated header is present and every kernel validates") {
  REQUIRE(all_kernels().count > 0);
  CHECK(find_kernel("bspline1") != nullptr);
  CHECK(find_kernel("no-such-kernel") == nullptr);
  CHECK(default_kernel() != nullptr);
  for (const KernelDef& k : all_kernels()) {
    CAPTURE(k.name);
    CHECK(validate_kernel(k).empty());
    CHECK(kernel_names().find(k.name) != std::string::npos);
  }
}

TEST_CASE("generated kernels reproduce polynomials of degree < L to 1e-9") {
  for (const KernelDef& k : all_kernels()) {
    CAPTURE(k.name);
    const int w = 160;
    for (int deg = 0; deg < k.order; ++deg) {
      CAPTURE(deg);
      // 1D along x (rows identical), then the same along y: a tensor product needs nothing more.
      for (int axis = 0; axis < 2; ++axis) {
        const int iw = axis == 0 ? w : 3, ih = axis == 0 ? 3 : w;
        auto p = [&](double t) { return std::pow((t - 77.3) / 70, deg) + 0.5; };
        Image<double> img(iw, ih, 1);
        for (int y = 0; y < ih; ++y)
          for (int x = 0; x < iw; ++x) img.view().at(x, y) = p(axis == 0 ? x : y);
        reference::prefilter(img.view(), k, {});
        CoordMap map{40, 1, {}, {}};
        for (int i = 0; i < 40; ++i) {
          const double t = 55 + i * 1.25 + (i % 3) * 0.37;  // integers, halves and others
          map.x.push_back(axis == 0 ? t : 1.0);
          map.y.push_back(axis == 0 ? 1.0 : t);
        }
        Image<double> out(40, 1, 1);
        reference::resample(img.view(), map, k, {}, out.view());
        double worst = 0;
        for (int i = 0; i < 40; ++i)
          worst = std::fmax(worst, std::fabs(out.view().at(i, 0) - p(axis == 0 ? map.x[i] : map.y[i])));
        CHECK(worst < 1e-9);
      }
    }
  }
}

TEST_CASE("generated kernels: prefilter inverts the IFIR; stored steady state is the LU's limit") {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 255);
  for (const KernelDef& k : all_kernels()) {
    CAPTURE(k.name);
    if (k.ifir_taps > 0) {
      REQUIRE(k.ifir_causal != nullptr);
      reference::IfirLineSolver s(k, 2000, Border::kHalfSymmetric);
      CHECK(s.exact_head_rows() < 200);  // reached the kernel's own factor
    }
    for (Border mode : {Border::kHalfSymmetric, Border::kWholeSymmetric, Border::kClamp}) {
      Image<double> f(31, 9, 1);
      for (double& v : f.samples()) v = u(rng);
      Image<double> c = f;
      reference::prefilter(c.view(), k, {mode, 0});
      Image<double> lhs = c, rhs = f;
      if (k.ifir_taps) reference::convolve_separable(lhs.view(), k.ifir, k.ifir_taps, {mode, 0});
      reference::convolve_separable(rhs.view(), k.fir, k.fir_taps, {mode, 0});
      double worst = 0;
      for (std::size_t i = 0; i < f.samples().size(); ++i)
        worst = std::fmax(worst, std::fabs(lhs.samples()[i] - rhs.samples()[i]));
      CHECK(worst < 1e-9 * 255);
    }
  }
}

TEST_CASE("generated interpolating kernels return the input under the identity warp") {
  for (const KernelDef& k : all_kernels()) {
    // Interpolating: phi_qi(n) = delta(n), i.e. q * [phi] = delta. Check on the samples.
    Image<double> f(23, 11, 2);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(0, 255);
    for (double& v : f.samples()) v = u(rng);
    Image<double> c = f, out(23, 11, 2);
    reference::prefilter(c.view(), k, {});
    CoordMap id{23, 11, {}, {}};
    for (int y = 0; y < 11; ++y)
      for (int x = 0; x < 23; ++x) id.x.push_back(x), id.y.push_back(y);
    reference::resample(c.view(), id, k, {}, out.view());
    double worst = 0;
    for (std::size_t i = 0; i < f.samples().size(); ++i)
      worst = std::fmax(worst, std::fabs(out.samples()[i] - f.samples()[i]));
    const std::string name = k.name;
    // Cardinal B-splines / O-MOMS (IFIR = [phi]) and the classic interpolating cubics.
    const bool interpolating = name.rfind("bspline", 0) == 0 || name.rfind("omoms", 0) == 0 ||
                               name == "keys" || name == "nearest" || name == "schaum3";
    CAPTURE(name);
    CAPTURE(worst);
    if (interpolating) CHECK(worst < 1e-9 * 255);
  }
}
