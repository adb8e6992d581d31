// The committed rt_resample/generated/qi_kernels.{h,json} against a re-derivation from the stored
// optimum (pieces and taps): every downstream number - F(d), admissibility margins, prefilter
// factorization, shift gain, fixed-point tables - is recomputed and compared, and the acceptance
// checks of issue 3 are applied to the optimized kernels with the thesis's section 3.8 numbers
// as the independent expectation.
#include <doctest/doctest.h>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "qi_design/baseline_kernels.h"
#include "qi_design/fixed_point_weights.h"
#include "qi_design/kernel_record.h"
#include "qi_design/kernel_set.h"
#include "qi_design/objective.h"
#include "qi_design/spectral_factorization.h"
#include "qi_design/write_kernel_files.h"
#include "test_kernels.h"

using namespace qi_design;
namespace gen = rt_resample::generated;

namespace {

std::string read_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  REQUIRE_MESSAGE(f.good(), "cannot read " << path);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// Compares two texts token by token: numbers to a relative tolerance, everything else exactly.
// Returns an empty string when they agree, else a description of the first difference.
std::string compare_texts(const std::string& a, const std::string& b, double rel) {
  size_t i = 0, j = 0;
  auto starts_number = [](const std::string& s, size_t p) {
    return std::isdigit(static_cast<unsigned char>(s[p])) ||
           (s[p] == '-' && p + 1 < s.size() && std::isdigit(static_cast<unsigned char>(s[p + 1])));
  };
  while (i < a.size() && j < b.size()) {
    if (starts_number(a, i) && starts_number(b, j) && (i == 0 || !std::isalpha(static_cast<unsigned char>(a[i - 1])))) {
      char *ea, *eb;
      const double x = std::strtod(a.c_str() + i, &ea), y = std::strtod(b.c_str() + j, &eb);
      if (std::fabs(x - y) > rel * std::max(std::fabs(x), std::fabs(y)) + 1e-15)
        return "number " + std::string(a.c_str() + i, static_cast<const char*>(ea)) + " vs " + std::string(b.c_str() + j, static_cast<const char*>(eb)) + " at offset " +
               std::to_string(i) + ": ..." + a.substr(i > 80 ? i - 80 : 0, 80);
      i = static_cast<size_t>(ea - a.c_str());
      j = static_cast<size_t>(eb - b.c_str());
    } else {
      if (a[i] != b[j]) return "text differs at offset " + std::to_string(i) + ": ..." + a.substr(i > 60 ? i - 60 : 0, 100);
      ++i, ++j;
    }
  }
  return i == a.size() && j == b.size() ? "" : "length differs";
}

std::vector<KernelRecord> rederive_committed() {
  std::vector<KernelRecord> r;
  for (const auto& d : gen::kKernels) {
    const std::string name = d.name;
    const std::string kind = name.rfind("sacht-published", 0) == 0 ? "published"
                             : name.rfind("sacht-", 0) == 0        ? "optimized"
                                                                   : "baseline";
    r.push_back(derive_kernel_record(qi_test::from_kernel_def(d), kind));
  }
  return r;
}

const std::vector<KernelRecord>& records() {
  static const std::vector<KernelRecord> r = rederive_committed();
  return r;
}

}  // namespace

TEST_CASE("the committed header holds every kernel the issue asks for, in order") {
  std::vector<std::string> want;
  for (const auto& k : baseline_kernels()) want.push_back(k.name);
  for (const auto& k : published_kernels()) want.push_back(k.name);
  for (const char* n : {"sacht-linear", "sacht-linear-stable", "sacht-quadratic", "sacht-quadratic-stable", "sacht-cubic",
                        "sacht-cubic-stable", "sacht-quartic", "sacht-quintic"})
    want.push_back(n);
  REQUIRE(gen::kNumKernels == static_cast<int>(want.size()));
  for (int i = 0; i < gen::kNumKernels; ++i) CHECK(want[i] == gen::kKernels[i].name);
  // the baselines and published kernels are exactly what the library defines (not hand-edited)
  const auto base = baseline_kernels(), pub = published_kernels();
  for (size_t i = 0; i < base.size() + pub.size(); ++i) {
    const QuasiInterpolator& k = i < base.size() ? base[i] : pub[i - base.size()];
    const QuasiInterpolator c = qi_test::from_kernel_def(gen::kKernels[i]);
    CAPTURE(k.name);
    CHECK(c.pieces == k.pieces);
    CHECK(c.ifir == k.ifir);
    CHECK(c.fir == k.fir);
    CHECK(c.d == k.d);
  }
}

TEST_CASE("every KernelDef field re-derived from the stored optimum") {
  for (int i = 0; i < gen::kNumKernels; ++i) {
    const rt_resample::KernelDef& d = gen::kKernels[i];
    const KernelRecord& r = records()[i];
    CAPTURE(d.name);
    CHECK(d.order == r.order);
    CHECK(d.F == doctest::Approx(r.F).epsilon(1e-10));
    CHECK(d.admissible == r.admissibility.admissible);
    CHECK(d.shift_gain == doctest::Approx(r.shift.gain).epsilon(1e-10));
    CHECK(d.phases == kFixedPointPhases);
    CHECK(d.scale_bits == kFixedPointScaleBits);
    for (int k = 0; k < d.phases * d.support; ++k) REQUIRE(d.weights_q[k] == r.weights_q[k]);
    if (d.ifir_taps > 0) {
      REQUIRE(d.ifir_causal != nullptr);
      const int m = d.ifir_taps / 2;
      for (int k = 0; k < m; ++k) CHECK(d.ifir_causal[k] == doctest::Approx(r.ifir_factor.causal[k]).epsilon(1e-12));
      CHECK(d.ifir_gain == doctest::Approx(r.ifir_factor.gain).epsilon(1e-12));
    } else {
      CHECK(d.ifir_causal == nullptr);
      CHECK(d.ifir_gain == 1.0);
    }
  }
}

TEST_CASE("prefilter factorization: gain * A(z) A(1/z) reproduces the taps, A minimum phase") {
  for (const auto& d : gen::kKernels) {
    if (d.ifir_taps == 0) continue;
    CAPTURE(d.name);
    const int m = d.ifir_taps / 2;
    SpectralFactor f;
    f.gain = d.ifir_gain;
    f.causal = Eigen::Map<const Eigen::VectorXd>(d.ifir_causal, m);
    const Eigen::VectorXd e = spectral_product(f);
    for (int k = 0; k < d.ifir_taps; ++k) CHECK(e[k] == doctest::Approx(d.ifir[k]).epsilon(1e-13).scale(1e-13));
    // minimum phase: the causal recursion y[n] = x[n] - sum a_i y[n-i] decays
    std::vector<double> y(400, 0.0);
    for (int n = 0; n < 400; ++n) {
      double v = n == 0 ? 1 : 0;
      for (int i = 1; i <= m && n - i >= 0; ++i) v -= d.ifir_causal[i - 1] * y[n - i];
      y[n] = v;
    }
    CHECK(std::fabs(y[399]) < 1e-12);
    CHECK(d.ifir_gain > 0);
  }
}

TEST_CASE("fixed-point tables: rows sum to 1 << 14 and stay within one unit of the exact weights") {
  for (const auto& d : gen::kKernels) {
    CAPTURE(d.name);
    const QuasiInterpolator k = qi_test::from_kernel_def(d);
    const std::vector<double> w = tap_weights(k, d.phases);
    for (int p = 0; p < d.phases; ++p) {
      long sum = 0;
      for (int t = 0; t < d.support; ++t) {
        const int q = d.weights_q[p * d.support + t];
        sum += q;
        CHECK(std::fabs(q - w[p * d.support + t] * 16384.0) < 1.0);
      }
      CHECK(sum == 16384);
    }
    // tap convention: at phase 0 tap t weighs piece_{W-1-t}(0), i.e. phi at x = k0 + t offset
    const double s = 0.5;
    for (int t = 0; t < d.support; ++t) {
      const double x = s - t + 0.5 * d.support - 1;  // position relative to tap t for phase s
      CHECK(w[(d.phases / 2) * d.support + t] == doctest::Approx(evaluate_generator(k, x)).epsilon(1e-12));
    }
  }
}

TEST_CASE("the committed JSON and header are what the writer makes of the re-derived records") {
  const std::string root = QI_DESIGN_SOURCE_ROOT;
  const std::string json = read_file(root + "/rt_resample/generated/qi_kernels.json");
  const std::string header = read_file(root + "/rt_resample/generated/qi_kernels.h");
  const std::string dj = compare_texts(kernel_json_text(records()), json, 1e-9);
  CHECK_MESSAGE(dj.empty(), dj);
  const std::string dh = compare_texts(kernel_header_text(records()), header, 1e-9);
  CHECK_MESSAGE(dh.empty(), dh);
  // the comparison can fail: perturb one number
  std::string bad = json;
  const size_t p = bad.find("\"F\": ");
  bad.insert(p + 5, "9");
  CHECK_FALSE(compare_texts(kernel_json_text(records()), bad, 1e-9).empty());
}

TEST_CASE("acceptance: sacht-linear reproduces the thesis's section 3.8 linear") {
  const auto* d = qi_test::find_kernel("sacht-linear");
  REQUIRE(d != nullptr);
  using P = PublishedLinear;
  CHECK(d->d == 0.5);
  // phi(x - 1) = b00 beta^1_nc + c00 beta^0_nc(x) + c10 beta^0_nc(x - 1): piece0 = c00 + b00 u
  CHECK_WITHIN(d->pieces[0], P::c00, 1e-3);
  CHECK_WITHIN(d->pieces[1], P::b00, 1e-3);
  CHECK_WITHIN(d->pieces[2] - d->pieces[1] * 1.0, P::c10, 1e-3);  // b00 + c10 - b00
  CHECK_WITHIN(d->ifir[2], P::e0, 1e-3);
  CHECK_WITHIN(d->ifir[3], P::e1, 1e-3);
  CHECK_WITHIN(d->ifir[4], P::e2, 1e-3);
  CHECK(d->admissible);
}

TEST_CASE("acceptance: sacht-quadratic against the thesis's section 3.8 quadratic") {
  const auto* d = qi_test::find_kernel("sacht-quadratic");
  const auto* p = qi_test::find_kernel("sacht-published-quadratic");
  REQUIRE(d != nullptr);
  REQUIRE(p != nullptr);
  CHECK(std::fabs(d->d - 0.34) <= 0.01);
  for (int i = 0; i < 9; ++i) CHECK_WITHIN(d->pieces[i], p->pieces[i], 1e-2);
  for (int i = 0; i < 5; ++i) CHECK_WITHIN(d->ifir[i], p->ifir[i], 1e-2);
  CHECK(d->admissible);
  // strictly better than (or equal within 1e-4 relative to) the published coefficients at our d
  const double F_pub = objective_F(qi_test::from_kernel_def(*p), d->d);
  CHECK(d->F <= F_pub * (1 + 1e-4));
}

TEST_CASE("acceptance: sacht-cubic against what survives of the section 3.8 cubic") {
  const auto* d = qi_test::find_kernel("sacht-cubic");
  REQUIRE(d != nullptr);
  CHECK(std::fabs(d->d - 0.35) <= 0.01);
  CHECK_WITHIN(d->ifir[2], PublishedCubic::e0, 5e-3);
  CHECK_WITHIN(d->ifir[4], PublishedCubic::e2, 2e-3);
  CHECK_WITHIN(d->ifir[3], PublishedCubic::e1, 5e-3);
  CHECK(d->admissible);
  CHECK(d->order == 1);  // thesis: "our cubic has only approximation order 1"
}

TEST_CASE("the optimized kernels beat every baseline of their degree at their own d") {
  for (const char* name : {"sacht-quadratic", "sacht-cubic"}) {
    const auto* d = qi_test::find_kernel(name);
    REQUIRE(d != nullptr);
    for (const auto& b : baseline_kernels()) {
      if (b.degree != d->degree) continue;
      CAPTURE(b.name);
      CHECK(d->F < objective_F(b, d->d));
    }
  }
}
