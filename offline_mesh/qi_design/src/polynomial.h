// Small dense polynomial helpers (coefficients in increasing powers), internal to qi_design.
#pragma once

#include <vector>

namespace qi_design::poly {

using Poly = std::vector<long double>;

// Binomial coefficient C(n, k) as long double (exact for the small n used here).
long double binomial(int n, int k);
// p(u + c) expanded in powers of u.
Poly shift(const Poly& p, long double c);
Poly multiply(const Poly& a, const Poly& b);
Poly derivative(const Poly& p);
Poly add_scaled(const Poly& a, const Poly& b, long double s);  // a + s b
long double evaluate(const Poly& p, long double u);
// integral_0^1 p(u) du
long double integrate_unit(const Poly& p);

}  // namespace qi_design::poly
