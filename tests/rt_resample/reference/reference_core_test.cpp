// The double reference path against independent expectations: closed-form kernels, the thesis's
// matrix (3.29), polynomial reproduction, FIR inversion for every border mode, identity warps.
#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "rt_resample/kernels.h"
#include "rt_resample/reference.h"
#include "test_kernels.h"

using namespace rt_resample;

namespace {

const Border kPrefilterModes[] = {Border::kHalfSymmetric, Border::kWholeSymmetric, Border::kClamp};

std::vector<std::unique_ptr<testk::OwnedKernel>> test_kernels() {
  std::vector<std::unique_ptr<testk::OwnedKernel>> v;
  v.push_back(testk::cardinal_bspline(1));
  v.push_back(testk::cardinal_bspline(2));
  v.push_back(testk::cardinal_bspline(3));
  v.push_back(testk::cardinal_bspline(3, /*with_causal=*/true));
  v.push_back(testk::cardinal_bspline(5));
  v.push_back(testk::make_kernel("keys", 3, 4, testk::keys, {}, {}, 3));
  // Cubic B-spline quasi-interpolant with the FIR [-1, 8, -1] / 6 (order 4, no IFIR).
  v.push_back(testk::make_kernel("bspline3-fir", 3, 4, [](double x) { return testk::bspline(3, x); },
                                 {}, {-1.0 / 6, 8.0 / 6, -1.0 / 6}, 4));
  return v;
}

Image<double> random_image(int w, int h, int c, unsigned seed) {
  Image<double> img(w, h, c);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (double& v : img.samples()) v = u(rng);
  return img;
}

double max_abs_diff(const Image<double>& a, const Image<double>& b) {
  double d = 0;
  for (std::size_t i = 0; i < a.samples().size(); ++i) d = std::fmax(d, std::fabs(a.samples()[i] - b.samples()[i]));
  return d;
}

CoordMap identity_map(int w, int h) {
  CoordMap m{w, h, {}, {}};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      m.x.push_back(x);
      m.y.push_back(y);
    }
  return m;
}

}  // namespace

TEST_CASE("tap weights are phi at the tap offsets, pieces half-open") {
  for (auto& k : test_kernels()) {
    const KernelDef& d = k->def;
    CAPTURE(d.name);
    REQUIRE(validate_kernel(d).empty());
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> u(-20, 20);
    std::vector<double> w(d.support);
    for (int trial = 0; trial < 200; ++trial) {
      // Random positions, integers and half-integers (the piece boundaries of odd/even W).
      const double x = trial < 100 ? u(rng) : (trial - 150) * 0.5;
      const long k0 = kernel_weights(d, x, w.data());
      CHECK(k0 == static_cast<long>(std::floor(x - 0.5 * d.support)) + 1);
      double sum = 0;
      for (int t = 0; t < d.support; ++t) {
        CHECK(w[t] == doctest::Approx(kernel_value(d, x - double(k0 + t))).epsilon(1e-12));
        sum += w[t];
      }
      if (!k->ifir.empty() || k->fir.size() == 1) {
        // Without an FIR part, phi (cardinal B-splines, Keys) is a partition of unity.
        CHECK(sum == doctest::Approx(1.0).epsilon(1e-12));
      }
    }
    // Support [-W/2, W/2): zero at the right end, the first piece at the left end.
    CHECK(kernel_value(d, 0.5 * d.support) == 0.0);
    CHECK(kernel_value(d, 0.5 * d.support + 1e-9) == 0.0);
    CHECK(kernel_value(d, -0.5 * d.support) == d.pieces[0]);
  }
  // The closed forms themselves: B-spline 3 at 0 and 1, Keys at 0.5.
  auto b3 = testk::cardinal_bspline(3);
  CHECK(kernel_value(b3->def, 0.0) == doctest::Approx(2.0 / 3).epsilon(1e-14));
  CHECK(kernel_value(b3->def, 1.0) == doctest::Approx(1.0 / 6).epsilon(1e-14));
  auto keys = testk::make_kernel("keys", 3, 4, testk::keys, {}, {}, 3);
  CHECK(kernel_value(keys->def, 0.5) == doctest::Approx(0.5625).epsilon(1e-14));
}

TEST_CASE("the half-symmetric IFIR system is the thesis's matrix (3.29)") {
  // q = [r, q, p, q, r]^-1 with mirrored extension: A as printed in (3.29).
  const double r = -0.00547216, q = 0.17889730, p = 0.65314970;  // the published quadratic's e
  auto k = testk::make_kernel("e5", 2, 3, [](double x) { return testk::bspline(2, x); },
                              {r, q, p, q, r}, {}, 1);
  for (int n : {1, 2, 3, 4, 5, 7, 12, 40}) {
    CAPTURE(n);
    std::vector<std::vector<double>> a(n, std::vector<double>(n, 0.0));
    const double band[5] = {r, q, p, q, r};
    for (int i = 0; i < n; ++i)
      for (int j = -2; j <= 2; ++j)
        if (i + j >= 0 && i + j < n) a[i][i + j] = band[j + 2];
    // Folding of the mirrored extension, exactly as (3.29) prints it (valid for n >= 4).
    if (n >= 4) {
      a[0][0] += q; a[0][1] += r; a[1][0] += r;
      a[n - 1][n - 1] += q; a[n - 1][n - 2] += r; a[n - 2][n - 1] += r;
      CHECK(a[0][0] == doctest::Approx(p + q));
      CHECK(a[0][1] == doctest::Approx(q + r));
      CHECK(a[1][1] == doctest::Approx(p));
    } else {
      for (int i = 0; i < n; ++i) {
        std::fill(a[i].begin(), a[i].end(), 0.0);
        for (int j = -2; j <= 2; ++j) a[i][extend_index(i + j, n, Border::kHalfSymmetric)] += band[j + 2];
      }
    }
    std::mt19937 rng(n);
    std::uniform_real_distribution<double> u(-1, 1);
    std::vector<double> g(n);
    for (double& v : g) v = u(rng);
    const auto want = testk::solve_dense(a, g);
    reference::IfirLineSolver solver(k->def, n, Border::kHalfSymmetric);
    std::vector<double> got = g;
    solver.solve(got.data(), 1);
    for (int i = 0; i < n; ++i) CHECK(got[i] == doctest::Approx(want[i]).epsilon(1e-12));
  }
}

TEST_CASE("steady-state LU: few exact head rows, same solution as the kernel's own factor") {
  auto self = testk::cardinal_bspline(3, false);
  auto given = testk::cardinal_bspline(3, true);
  for (Border mode : kPrefilterModes) {
    const int n = 1000;
    reference::IfirLineSolver a(self->def, n, mode), b(given->def, n, mode);
    CHECK(a.exact_head_rows() < 40);
    CHECK(b.exact_head_rows() < 40);
    std::vector<double> g(n), ga, gb;
    for (int i = 0; i < n; ++i) g[i] = std::sin(0.37 * i) + 0.01 * i;
    ga = gb = g;
    a.solve(ga.data(), 1);
    b.solve(gb.data(), 1);
    for (int i = 0; i < n; ++i) REQUIRE(ga[i] == doctest::Approx(gb[i]).epsilon(1e-12));
  }
}

TEST_CASE("prefilter inverts the IFIR and applies the FIR, for every border mode and size") {
  auto kernels = test_kernels();
  kernels.push_back(testk::make_kernel("fir+ifir", 3, 4, [](double x) { return testk::bspline(3, x); },
                                       {1.0 / 6, 4.0 / 6, 1.0 / 6}, {-0.1, 0.3, 0.6, 0.3, -0.1}, 1));
  kernels.push_back(testk::make_kernel("e5", 2, 3, [](double x) { return testk::bspline(2, x); },
                                       {-0.00547216, 0.17889730, 0.65314970, 0.17889730, -0.00547216},
                                       {}, 1));
  const int sizes[][2] = {{37, 23}, {1, 9}, {2, 2}, {3, 5}, {64, 1}, {4, 17}};
  for (auto& k : kernels) {
    for (Border mode : kPrefilterModes) {
      for (auto& s : sizes) {
        CAPTURE(k->name);
        CAPTURE(border_name(mode));
        CAPTURE(s[0]);
        CAPTURE(s[1]);
        const Image<double> f = random_image(s[0], s[1], 2, 7);
        Image<double> c = f;
        reference::prefilter(c.view(), k->def, {mode, 0});
        // ifir * c == fir * f.
        Image<double> lhs = c, rhs = f;
        if (!k->ifir.empty())
          reference::convolve_separable(lhs.view(), k->ifir.data(), int(k->ifir.size()), {mode, 0});
        reference::convolve_separable(rhs.view(), k->fir.data(), int(k->fir.size()), {mode, 0});
        CHECK(max_abs_diff(lhs, rhs) < 1e-9);
      }
    }
  }
}

TEST_CASE("polynomials of degree < L are reproduced to 1e-9 away from the borders") {
  for (auto& k : test_kernels()) {
    const KernelDef& d = k->def;
    CAPTURE(d.name);
    const int w = 120, h = 110, margin = 40;
    for (int dx = 0; dx < d.order; ++dx) {
      for (int dy = 0; dy < d.order; ++dy) {
        if (dx + dy > d.order) continue;  // keep the grid small: every axis degree is covered
        auto p = [&](double x, double y) {
          const double u = (x - 50.3) / 60, v = (y - 47.1) / 55;
          return std::pow(u, dx) * std::pow(v, dy) + 0.25;
        };
        Image<double> img(w, h, 1);
        for (int y = 0; y < h; ++y)
          for (int x = 0; x < w; ++x) img.view().at(x, y) = p(x, y);
        reference::prefilter(img.view(), d, {});
        CoordMap map{25, 1, {}, {}};
        std::mt19937 rng(dx * 7 + dy);
        std::uniform_real_distribution<double> ux(margin, w - margin), uy(margin, h - margin);
        for (int i = 0; i < map.width; ++i) {
          map.x.push_back(ux(rng));
          map.y.push_back(uy(rng));
        }
        map.x[0] = 60.0;  // an integer and a half-integer position (piece boundaries)
        map.y[0] = 55.5;
        Image<double> out(map.width, 1, 1);
        reference::resample(img.view(), map, d, {}, out.view());
        for (int i = 0; i < map.width; ++i) {
          CAPTURE(dx);
          CAPTURE(dy);
          CHECK(std::fabs(out.view().at(i, 0) - p(map.x[i], map.y[i])) < 1e-9);
        }
      }
    }
  }
}

TEST_CASE("identity warps of interpolating kernels return the input, every border mode") {
  auto kernels = test_kernels();
  for (auto& k : kernels) {
    if (k->name == "bspline3-fir") continue;  // a quasi-interpolant, not interpolating
    for (Border mode : {Border::kHalfSymmetric, Border::kWholeSymmetric, Border::kClamp, Border::kConstant}) {
      CAPTURE(k->name);
      CAPTURE(border_name(mode));
      const Image<double> f = random_image(19, 13, 3, 3);
      Image<double> c = f, out(19, 13, 3);
      reference::prefilter(c.view(), k->def, {mode, 5.0});
      reference::resample(c.view(), identity_map(19, 13), k->def, {mode, 5.0}, out.view());
      CHECK(max_abs_diff(out, f) < 1e-9);
    }
  }
}

TEST_CASE("integer translations shift the samples; constant border fills outside the image") {
  auto k = testk::cardinal_bspline(3);
  const Image<double> f = random_image(16, 12, 1, 11);
  Image<double> c = f, out(16, 12, 1);
  reference::prefilter(c.view(), k->def, {});
  CoordMap m = identity_map(16, 12);
  for (double& x : m.x) x -= 3;  // out(x) = in(x - 3)
  reference::resample(c.view(), m, k->def, {Border::kConstant, -7}, out.view());
  for (int y = 0; y < 12; ++y) {
    for (int x = 0; x < 16; ++x) {
      if (x - 3 < 0) {
        CHECK(out.view().at(x, y) == -7.0);
      } else {
        CHECK(out.view().at(x, y) == doctest::Approx(f.view().at(x - 3, y)).epsilon(1e-9));
      }
    }
  }
  // Half-symmetric extension: in(-1) = in(0), in(-2) = in(1).
  reference::resample(c.view(), m, k->def, {}, out.view());
  CHECK(out.view().at(2, 4) == doctest::Approx(f.view().at(0, 4)).epsilon(1e-9));
  CHECK(out.view().at(1, 4) == doctest::Approx(f.view().at(1, 4)).epsilon(1e-9));
}

TEST_CASE("planar and interleaved views give the same result") {
  auto k = testk::cardinal_bspline(3);
  const Image<double> f = random_image(11, 7, 3, 5);
  std::vector<double> planar(f.samples().size());
  auto pv = planar_view(planar.data(), 11, 7, 3);
  for (int c = 0; c < 3; ++c)
    for (int y = 0; y < 7; ++y)
      for (int x = 0; x < 11; ++x) pv.at(x, y, c) = f.view().at(x, y, c);
  Image<double> ci = f;
  reference::prefilter(ci.view(), k->def, {});
  reference::prefilter(pv, k->def, {});
  CoordMap m = identity_map(11, 7);
  for (std::size_t i = 0; i < m.x.size(); ++i) {
    m.x[i] = m.x[i] * 0.9 + 0.3;
    m.y[i] = m.y[i] * 1.1 - 0.2;
  }
  Image<double> oi(11, 7, 3);
  std::vector<double> op(11 * 7 * 3);
  reference::resample(ci.view(), m, k->def, {}, oi.view());
  reference::resample(pv, m, k->def, {}, planar_view(op.data(), 11, 7, 3));
  auto opv = planar_view(op.data(), 11, 7, 3);
  for (int c = 0; c < 3; ++c)
    for (int y = 0; y < 7; ++y)
      for (int x = 0; x < 11; ++x) CHECK(opv.at(x, y, c) == oi.view().at(x, y, c));
}

TEST_CASE("box-averaged reconstruction equals the numerical average of point samples") {
  auto k = testk::cardinal_bspline(3);
  const Image<double> f = random_image(20, 20, 1, 9);
  Image<double> c = f;
  reference::prefilter(c.view(), k->def, {});
  CoordMap one{1, 1, {8.3}, {10.7}};
  const double bx = 2.6, by = 1.7;
  Image<double> got(1, 1, 1);
  reference::resample_box(c.view(), one, bx, by, k->def, {}, got.view());
  // Midpoint rule on a fine grid over the box (phi is piecewise cubic: converges as 1/n^2).
  const int n = 400;
  CoordMap grid{n * n, 1, {}, {}};
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      grid.x.push_back(8.3 - bx / 2 + bx * (i + 0.5) / n);
      grid.y.push_back(10.7 - by / 2 + by * (j + 0.5) / n);
    }
  Image<double> pts(n * n, 1, 1);
  reference::resample(c.view(), grid, k->def, {}, pts.view());
  double mean = 0;
  for (double v : pts.samples()) mean += v;
  mean /= double(n) * n;
  CHECK(got.view().at(0, 0) == doctest::Approx(mean).epsilon(1e-5));
  // Box weights of a constant reproduce the constant.
  std::vector<double> w(box_tap_count(k->def, 3.3));
  kernel_box_weights(k->def, 4.2, 3.3, w.data());
  double sum = 0;
  for (double v : w) sum += v;
  CHECK(sum == doctest::Approx(1.0).epsilon(1e-12));
}

TEST_CASE("bad input: non-finite coordinates, wrong shapes, broken kernels") {
  auto k = testk::cardinal_bspline(3);
  Image<double> c = random_image(5, 5, 1, 1), out(2, 1, 1);
  CoordMap m{2, 1, {1.0, std::nan("")}, {1.0, 1.0}};
  CHECK_THROWS_AS(reference::resample(c.view(), m, k->def, {}, out.view()), std::invalid_argument);
  m.x[1] = INFINITY;
  CHECK_THROWS_AS(reference::resample(c.view(), m, k->def, {}, out.view()), std::invalid_argument);
  Image<double> wrong(3, 1, 1);
  m.x[1] = 2;
  CHECK_THROWS_AS(reference::resample(c.view(), m, k->def, {}, wrong.view()), std::invalid_argument);
  auto bad = testk::make_kernel("bad", 3, 4, testk::keys, {0.5, 0.0, 0.5}, {}, 1);  // e(1/2) = 0
  CHECK(!validate_kernel(bad->def).empty());
  CHECK_THROWS_AS(reference::prefilter(c.view(), bad->def, {}), std::invalid_argument);
}

TEST_CASE("antialiased downscaling removes what point sampling aliases") {
  // Vertical stripes of period 2 (the Nyquist frequency) downscaled 4x: the box-averaged
  // reconstruction is the mean everywhere; point sampling lands on one phase of the stripes.
  auto k = testk::cardinal_bspline(3);
  const int w = 64, h = 8;
  Image<double> img(w, h, 1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) img.view().at(x, y) = (x % 2) ? 200.0 : 40.0;
  Image<double> c = img;
  reference::prefilter(c.view(), k->def, {});
  CoordMap m{w / 4, h / 4, {}, {}};
  for (int j = 0; j < h / 4; ++j)
    for (int i = 0; i < w / 4; ++i) {
      m.x.push_back(4.0 * i);  // point samples land on the stripes
      m.y.push_back(4.0 * j);
    }
  Image<double> box(w / 4, h / 4, 1), point(w / 4, h / 4, 1);
  reference::resample_box(c.view(), m, 4.0, 4.0, k->def, {}, box.view());
  reference::resample(c.view(), m, k->def, {}, point.view());
  double worst_box = 0, worst_point = 0;
  // Away from the ends (the mirrored extension breaks the alternation there; the IFIR carries that
  // inwards with a decay of 0.27 per pixel).
  for (int i = 4; i < w / 4 - 4; ++i) {
    worst_box = std::fmax(worst_box, std::fabs(box.view().at(i, 1) - 120.0));
    worst_point = std::fmax(worst_point, std::fabs(point.view().at(i, 1) - 120.0));
  }
  CHECK(worst_box < 1e-4);
  CHECK(worst_point == doctest::Approx(80.0).epsilon(1e-9));  // every sample hits a 40 stripe
}
