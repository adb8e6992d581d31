#include "polynomial.h"

#include <algorithm>

namespace qi_design::poly {

long double binomial(int n, int k) {
  if (k < 0 || k > n) return 0;
  long double r = 1;
  for (int i = 1; i <= k; ++i) r = r * (n - k + i) / i;
  return r;
}

Poly shift(const Poly& p, long double c) {
  Poly r(p.size(), 0.0L);
  for (size_t i = 0; i < p.size(); ++i) {
    long double cp = 1;  // c^(i-l)
    for (int l = static_cast<int>(i); l >= 0; --l) {
      r[l] += p[i] * binomial(static_cast<int>(i), l) * cp;
      cp *= c;
    }
  }
  return r;
}

Poly multiply(const Poly& a, const Poly& b) {
  if (a.empty() || b.empty()) return {};
  Poly r(a.size() + b.size() - 1, 0.0L);
  for (size_t i = 0; i < a.size(); ++i)
    for (size_t j = 0; j < b.size(); ++j) r[i + j] += a[i] * b[j];
  return r;
}

Poly derivative(const Poly& p) {
  if (p.size() <= 1) return Poly(1, 0.0L);
  Poly r(p.size() - 1);
  for (size_t i = 1; i < p.size(); ++i) r[i - 1] = p[i] * static_cast<long double>(i);
  return r;
}

Poly add_scaled(const Poly& a, const Poly& b, long double s) {
  Poly r(std::max(a.size(), b.size()), 0.0L);
  for (size_t i = 0; i < a.size(); ++i) r[i] += a[i];
  for (size_t i = 0; i < b.size(); ++i) r[i] += s * b[i];
  return r;
}

long double evaluate(const Poly& p, long double u) {
  long double v = 0;
  for (size_t i = p.size(); i-- > 0;) v = v * u + p[i];
  return v;
}

long double integrate_unit(const Poly& p) {
  long double s = 0;
  for (size_t i = 0; i < p.size(); ++i) s += p[i] / static_cast<long double>(i + 1);
  return s;
}

}  // namespace qi_design::poly
