#include "qi_design/quasi_interpolator.h"

#include <cmath>
#include <stdexcept>

namespace qi_design {

double evaluate_generator(const QuasiInterpolator& k, double x) {
  const double z = x + 0.5 * k.support;
  const double jf = std::floor(z);
  if (jf < 0 || jf >= k.support) return 0.0;
  const int j = static_cast<int>(jf);
  const double u = z - jf;
  double v = 0;
  for (int i = k.degree; i >= 0; --i) v = v * u + k.pieces[j * (k.degree + 1) + i];
  return v;
}

Eigen::VectorXd generator_piece(const QuasiInterpolator& k, int j) {
  return k.pieces.segment(j * (k.degree + 1), k.degree + 1);
}

namespace {
void check_symmetric_taps(const Eigen::VectorXd& t, const std::string& what,
                          const std::string& name) {
  if (t.size() % 2 != 1)
    throw std::invalid_argument(name + ": " + what + " must have an odd number of taps");
  for (int i = 0; i < t.size(); ++i) {
    if (!std::isfinite(t[i])) throw std::invalid_argument(name + ": " + what + " tap is not finite");
    if (std::abs(t[i] - t[t.size() - 1 - i]) > 1e-12 * (1 + std::abs(t[i])))
      throw std::invalid_argument(name + ": " + what + " taps are not symmetric");
  }
}
}  // namespace

void validate_quasi_interpolator(const QuasiInterpolator& k) {
  if (k.degree < 0 || k.degree > 7)
    throw std::invalid_argument(k.name + ": degree must be in 0..7");
  if (k.support < 1 || k.support > 8)
    throw std::invalid_argument(k.name + ": support must be in 1..8");
  if (k.pieces.size() != k.support * (k.degree + 1))
    throw std::invalid_argument(k.name + ": pieces must hold support * (degree + 1) numbers");
  for (int i = 0; i < k.pieces.size(); ++i)
    if (!std::isfinite(k.pieces[i])) throw std::invalid_argument(k.name + ": piece coefficient is not finite");
  if (k.ifir.size() > 0) check_symmetric_taps(k.ifir, "ifir", k.name);
  if (k.fir.size() == 0) throw std::invalid_argument(k.name + ": fir must hold at least {1}");
  check_symmetric_taps(k.fir, "fir", k.name);
}

}  // namespace qi_design
