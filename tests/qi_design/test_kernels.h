// Shared helpers for the qi_design suites: kernels with dyadic (exactly representable)
// coefficients that satisfy the constraints exactly, and KernelDef -> QuasiInterpolator.
#pragma once

#include <cmath>
#include <string>

#include "generated/qi_kernels.h"
#include "qi_design/quasi_interpolator.h"

// CHECK that |a - b| <= tol, printing both values.
#define CHECK_WITHIN(a, b, tol)                                                             \
  CHECK_MESSAGE(std::fabs(static_cast<double>(a) - static_cast<double>(b)) <= (tol),         \
                (a) << " vs " << (b) << " (tolerance " << (tol) << ")")

namespace qi_test {

// Symmetric, partition of unity with constant exactly 1, IFIR taps summing exactly to 1.
inline qi_design::QuasiInterpolator dyadic_kernel(int degree) {
  qi_design::QuasiInterpolator k;
  k.degree = degree;
  k.support = degree + 1;
  k.name = "dyadic" + std::to_string(degree);
  k.pieces.resize(k.support * (degree + 1));
  if (degree == 1) {  // b (1 - |t|) + c, b = 3/4, c = 1/8
    k.pieces << 0.125, 0.75, 0.875, -0.75;
  } else if (degree == 2) {  // p0 = (1/64, 1/8, 3/8), p1 = (15/32, 3/4, -3/4), p2 = p0(1 - u)
    k.pieces << 1.0 / 64, 0.125, 0.375, 15.0 / 32, 0.75, -0.75, 1.0 / 64 + 0.125 + 0.375, -0.125 - 0.75, 0.375;
  } else {  // p0 = (0, 1/16, 1/8, -1/8), p1 = (3/8, 0, 7/16, -1/4), p2 = p1(1 - u), p3 = p0(1 - u)
    k.pieces << 0, 1.0 / 16, 0.125, -0.125,                         //
        0.375, 0, 7.0 / 16, -0.25,                                  //
        0.375 + 7.0 / 16 - 0.25, -(2 * 7.0 / 16 - 3 * 0.25), 7.0 / 16 - 3 * 0.25, 0.25,  //
        1.0 / 16 + 0.125 - 0.125, -(1.0 / 16 + 2 * 0.125 - 3 * 0.125), 0.125 - 3 * 0.125, 0.125;
  }
  k.ifir.resize(5);
  k.ifir << -1.0 / 64, 0.125, 0.78125, 0.125, -1.0 / 64;
  return k;
}

inline qi_design::QuasiInterpolator from_kernel_def(const rt_resample::KernelDef& d) {
  qi_design::QuasiInterpolator k;
  k.name = d.name;
  k.degree = d.degree;
  k.support = d.support;
  k.pieces = Eigen::Map<const Eigen::VectorXd>(d.pieces, d.support * (d.degree + 1));
  if (d.ifir_taps > 0) k.ifir = Eigen::Map<const Eigen::VectorXd>(d.ifir, d.ifir_taps);
  k.fir = Eigen::Map<const Eigen::VectorXd>(d.fir, d.fir_taps);
  k.d = d.d;
  return k;
}

inline const rt_resample::KernelDef* find_kernel(const std::string& name) {
  for (const auto& k : rt_resample::generated::kKernels)
    if (name == k.name) return &k;
  return nullptr;
}

}  // namespace qi_test
