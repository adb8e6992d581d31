#include "qi_design/certify_shift_gain.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <vector>

#include "qi_design/shift_response.h"

namespace qi_design {

const char* verdict_name(ShiftGainCertificate::Verdict v) {
  switch (v) {
    case ShiftGainCertificate::Verdict::kProved: return "proved";
    case ShiftGainCertificate::Verdict::kViolated: return "violated";
    default: return "undecided";
  }
}

ShiftGainCertificate certify_shift_gain(const QuasiInterpolator& k, double limit, long max_cells) {
  const ShiftResponse r(k);
  ShiftGainCertificate c;
  c.limit = limit;
  struct Cell {
    double u, w, ru, rw;
  };
  std::vector<Cell> stack;
  const int nu = 64, nw = 32;  // initial cells: 1/64 x 1/64
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nw; ++j) stack.push_back({(i + 0.5) / nu, 0.5 * (j + 0.5) / nw, 0.5 / nu, 0.25 / nw});
  double bound = 0;
  while (!stack.empty()) {
    const Cell cell = stack.back();
    stack.pop_back();
    if (++c.cells > max_cells) {
      c.verdict = ShiftGainCertificate::Verdict::kUndecided;
      c.upper_bound = std::max(bound, limit);
      return c;
    }
    const double h = r(cell.u, cell.w);
    if (h > c.max_seen) c.max_seen = h, c.tau_max = r.tau_of(cell.u), c.w_max = cell.w;
    if (h > limit) {
      c.verdict = ShiftGainCertificate::Verdict::kViolated;
      c.upper_bound = h;
      return c;
    }
    // Second order: |H(c + D)| <= |H(c) + grad H(c) D| + (m_uu D_u^2 + 2 m_uw |D_u D_w| + m_ww D_w^2) / 2,
    // and the modulus of the affine model is convex in D, so its max over the cell is at a corner.
    std::complex<double> hc, hu, hw;
    r.centred_with_gradient(cell.u, cell.w, &hc, &hu, &hw);
    double m_uu, m_uw, m_ww;
    r.second_derivative_bounds(cell.w, cell.rw, &m_uu, &m_uw, &m_ww);
    double corner = 0;
    for (int su = -1; su <= 1; su += 2)
      for (int sw = -1; sw <= 1; sw += 2)
        corner = std::max(corner, std::abs(hc + hu * (su * cell.ru) + hw * (sw * cell.rw)));
    const double cu = 0.5 * m_uu * cell.ru * cell.ru, cw = 0.5 * m_ww * cell.rw * cell.rw;
    const double b = corner + cu + cw + m_uw * cell.ru * cell.rw + 1e-12;
    if (b <= limit) {
      bound = std::max(bound, b);
      continue;
    }
    // Split where the remainder is larger (the affine part shrinks linearly either way).
    const double gu = std::abs(hu) * cell.ru + cu, gw = std::abs(hw) * cell.rw + cw;
    if (std::isfinite(m_ww) && gu >= gw) {  // an unbounded q^ (e^ near 0 on the band) splits w
      stack.push_back({cell.u - 0.5 * cell.ru, cell.w, 0.5 * cell.ru, cell.rw});
      stack.push_back({cell.u + 0.5 * cell.ru, cell.w, 0.5 * cell.ru, cell.rw});
    } else {
      stack.push_back({cell.u, cell.w - 0.5 * cell.rw, cell.ru, 0.5 * cell.rw});
      stack.push_back({cell.u, cell.w + 0.5 * cell.rw, cell.ru, 0.5 * cell.rw});
    }
  }
  c.verdict = ShiftGainCertificate::Verdict::kProved;
  c.upper_bound = bound;
  return c;
}

}  // namespace qi_design
