#include "qi_design/kernel_plots.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>

#include "qi_design/error_kernel.h"
#include "qi_design/write_kernel_files.h"

namespace qi_design {

std::vector<double> inverse_prefilter_taps(const QuasiInterpolator& k, int kmax) {
  const ErrorKernel ek(k);
  std::vector<double> q(2 * kmax + 1, 0.0);
  const int n = 8192;  // q_k = integral_{-1/2}^{1/2} q^(w) cos(2 pi k w) dw, midpoint rule (spectrally accurate)
  for (int i = 0; i < n; ++i) {
    const double w = -0.5 + (i + 0.5) / n;
    const double qh = static_cast<double>(ek.q_hat(w));
    for (int j = -kmax; j <= kmax; ++j) q[j + kmax] += qh * std::cos(2 * M_PI * j * w) / n;
  }
  return q;
}

namespace {

struct Series {
  std::string label, color, dash;
  std::vector<std::pair<double, double>> pts;
};

// One panel of a figure: axes box at (x0, y0) of size (w, h) in SVG units.
void panel(std::ostringstream& o, double x0, double y0, double w, double h, const std::string& title,
           double xmin, double xmax, double ymin, double ymax, const std::vector<Series>& series, bool logy,
           const std::vector<std::pair<double, double>>& ideal = {}) {
  auto X = [&](double x) { return x0 + (x - xmin) / (xmax - xmin) * w; };
  auto Y = [&](double y) {
    if (logy) y = std::log10(std::max(y, std::pow(10.0, ymin)));
    y = std::clamp(y, ymin - 0.02 * (ymax - ymin), ymax + 0.02 * (ymax - ymin));
    return y0 + h - (y - ymin) / (ymax - ymin) * h;
  };
  o << "<rect x='" << x0 << "' y='" << y0 << "' width='" << w << "' height='" << h
    << "' fill='white' stroke='#444'/>\n";
  o << "<text x='" << x0 + w / 2 << "' y='" << y0 - 8 << "' text-anchor='middle' font-size='13'>" << title << "</text>\n";
  char buf[64];
  for (int i = 0; i <= 4; ++i) {
    const double xv = xmin + (xmax - xmin) * i / 4, yv = ymin + (ymax - ymin) * i / 4;
    std::snprintf(buf, sizeof buf, "%g", std::round(xv * 1000) / 1000);
    o << "<text x='" << X(xv) << "' y='" << y0 + h + 14 << "' text-anchor='middle' font-size='10'>" << buf << "</text>\n";
    if (logy) std::snprintf(buf, sizeof buf, "1e%g", std::round(yv * 10) / 10);
    else std::snprintf(buf, sizeof buf, "%g", std::round(yv * 1000) / 1000);
    o << "<text x='" << x0 - 4 << "' y='" << y0 + h - (yv - ymin) / (ymax - ymin) * h + 3
      << "' text-anchor='end' font-size='10'>" << buf << "</text>\n";
    o << "<line x1='" << x0 << "' x2='" << x0 + w << "' y1='" << y0 + h - (yv - ymin) / (ymax - ymin) * h
      << "' y2='" << y0 + h - (yv - ymin) / (ymax - ymin) * h << "' stroke='#ddd'/>\n";
  }
  if (!logy && ymin < 0 && ymax > 0)
    o << "<line x1='" << x0 << "' x2='" << x0 + w << "' y1='" << Y(0) << "' y2='" << Y(0) << "' stroke='#999'/>\n";
  auto poly = [&](const std::vector<std::pair<double, double>>& pts, const std::string& color,
                  const std::string& dash, double width) {
    o << "<polyline fill='none' stroke='" << color << "' stroke-width='" << width << "'"
      << (dash.empty() ? "" : " stroke-dasharray='" + dash + "'") << " points='";
    for (const auto& p : pts) {
      std::snprintf(buf, sizeof buf, "%.1f,%.1f ", X(p.first), Y(p.second));
      o << buf;
    }
    o << "'/>\n";
  };
  if (!ideal.empty()) poly(ideal, "#999", "2,3", 1.2);
  for (const Series& s : series) poly(s.pts, s.color, s.dash, s.label.rfind("sacht-", 0) == 0 ? 2.0 : 1.3);
}

std::string figure(const std::vector<const KernelRecord*>& ks, const std::string& title) {
  static const char* colors[] = {"#d62728", "#1f77b4", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#17becf"};
  static const char* dashes[] = {"", "6,3", "2,2", "8,3,2,3", "4,4", "1,3", "10,4"};
  const double W = 960, H = 720;
  std::ostringstream o;
  o << "<svg xmlns='http://www.w3.org/2000/svg' width='" << W << "' height='" << H << "' viewBox='0 0 " << W << " "
    << H << "' font-family='sans-serif'>\n<rect width='100%' height='100%' fill='white'/>\n";
  o << "<text x='" << W / 2 << "' y='22' text-anchor='middle' font-size='16'>" << title << "</text>\n";
  std::vector<Series> gen, imp, freq, err;
  double gmin = 0, gmax = 1, imin = 0, imax = 1;
  int support = 0;
  for (size_t i = 0; i < ks.size(); ++i) support = std::max(support, ks[i]->kernel.support);
  const double xr = 0.5 * support + 1;
  for (size_t i = 0; i < ks.size(); ++i) {
    const QuasiInterpolator& k = ks[i]->kernel;
    const ErrorKernel ek(k);
    const std::vector<double> q = inverse_prefilter_taps(k, 40);
    Series g{k.name, colors[i % 7], dashes[i % 7], {}};
    Series m = g, f = g, e = g;
    for (int s = 0; s <= 300; ++s) {
      const double x = -xr + 2 * xr * s / 300;
      g.pts.emplace_back(x, evaluate_generator(k, x));
      gmin = std::min(gmin, g.pts.back().second), gmax = std::max(gmax, g.pts.back().second);
      m.pts.emplace_back(x, quasi_interpolator_impulse(k, q, x));
      imin = std::min(imin, m.pts.back().second), imax = std::max(imax, m.pts.back().second);
      const double w = 2.0 * s / 300;
      f.pts.emplace_back(w, static_cast<double>(ek.phi_qi_hat(w)));
      const double we = 0.5 * s / 300;
      e.pts.emplace_back(we, std::log10(std::max(1e-12, static_cast<double>(ek.E(we)))));
    }
    e.pts.erase(e.pts.begin());  // E(0) = 0
    gen.push_back(g), imp.push_back(m), freq.push_back(f), err.push_back(e);
  }
  std::vector<std::pair<double, double>> ideal = {{0, 1}, {0.5, 1}, {0.5, 0}, {2, 0}};
  panel(o, 60, 60, 400, 250, "(a) generator phi(x)", -xr, xr, gmin - 0.05, gmax + 0.05, gen, false);
  panel(o, 540, 60, 400, 250, "(b) quasi-interpolator phi_qi(x) = (q * phi)(x)", -xr, xr, imin - 0.05, imax + 0.05, imp, false);
  panel(o, 60, 370, 400, 250, "(c) frequency response phi_qi^(w), ideal dotted", 0, 2, -0.2, 1.2, freq, false, ideal);
  panel(o, 540, 370, 400, 250, "(d) error kernel E(w), log10", 0, 0.5, -8, 0, err, false);
  for (size_t i = 0; i < ks.size(); ++i) {
    const double y = 660 + 16 * static_cast<double>(i % 3), x = 80 + 300 * static_cast<double>(i / 3);
    o << "<line x1='" << x << "' x2='" << x + 30 << "' y1='" << y - 4 << "' y2='" << y - 4 << "' stroke='" << colors[i % 7]
      << "' stroke-width='2'" << (std::string(dashes[i % 7]).empty() ? "" : std::string(" stroke-dasharray='") + dashes[i % 7] + "'")
      << "/>\n<text x='" << x + 36 << "' y='" << y << "' font-size='12'>" << ks[i]->kernel.name << "</text>\n";
  }
  o << "</svg>\n";
  return o.str();
}

std::string sci(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4e", v);
  return b;
}

}  // namespace

double quasi_interpolator_impulse(const QuasiInterpolator& k, const std::vector<double>& q, double x) {
  const int kmax = static_cast<int>(q.size() / 2);
  double v = 0;
  for (int j = -kmax; j <= kmax; ++j) v += q[j + kmax] * evaluate_generator(k, x - j);
  return v;
}

const std::vector<std::string>& kernel_figure_names() {
  static const std::vector<std::string> names = {"linear", "quadratic", "cubic", "quartic", "quintic"};
  return names;
}

std::vector<std::pair<std::string, std::string>> kernel_doc_files(const std::vector<KernelRecord>& records,
                                                                  const std::string& dir,
                                                                  const std::string& previous_md) {
  std::vector<std::pair<std::string, std::string>> files;
  std::map<std::string, const KernelRecord*> by_name;
  for (const KernelRecord& r : records) by_name[r.kernel.name] = &r;
  const std::map<std::string, std::vector<std::string>> figs = {
      {"linear", {"sacht-linear", "sacht-linear-stable", "sacht-published-linear", "bspline1", "bspline2"}},
      {"quadratic",
       {"sacht-quadratic", "sacht-quadratic-stable", "sacht-published-quadratic", "omoms2", "bspline2", "dodgson",
        "omoms3"}},
      {"cubic", {"sacht-cubic", "sacht-cubic-stable", "omoms3", "bspline3", "keys", "mitchell", "omoms5"}},
      {"quartic", {"sacht-quartic", "sacht-cubic", "bspline4", "omoms5"}},
      {"quintic", {"sacht-quintic", "sacht-cubic", "omoms5", "bspline5"}}};
  for (const std::string& deg : kernel_figure_names()) {
    const auto fig = figs.find(deg);
    if (fig == figs.end()) continue;
    const std::vector<std::string>& names = fig->second;
    if (!by_name.count(names.front())) continue;
    std::vector<const KernelRecord*> ks;
    for (const std::string& n : names)
      if (by_name.count(n)) ks.push_back(by_name[n]);
    files.emplace_back(dir + "/" + deg + ".svg", figure(ks, "qi-design: " + names.front() + " against baselines"));
  }
  std::ostringstream md;
  md << "# Kernels emitted by qi-design\n\n"
        "Generated by `qi-design` (target `qi-kernels`); the data are those of "
        "`rt_resample/generated/qi_kernels.json`.\n\n"
        "- `F(d)` is the thesis's objective (3.17), `F(d) = int_0^d E(w)/w^2 dw`, at the kernel's own "
        "bandwidth `d` (optimized and published kernels); `F(0.34)`, `F(0.35)` and `F(0.5)` compare all kernels "
        "at the same bandwidths.\n"
        "- `C_asymp` is (2.70), `sqrt(E^(2L)(0)/(2L)!)` in angular frequency; `L` is the approximation order.\n"
        "- `adm` is the admissibility of section 3.4 ((3.23) overshoot, (3.24) aliasing for N >= 2, stable "
        "prefilter); `gain` is the worst-case gain of one resampling step (section 3.5.1), `sup |H|` over "
        "shifts and frequencies on a 257 x 129 grid with refinement; `proof` is `certify_shift_gain`'s verdict on "
        "`gain <= 1.001` over the continuum (branch and bound with rigorous derivative bounds; the proven "
        "bound in brackets): only kernels with `proved` may be compounded without amplifying any frequency "
        "by more than 1.001 per step.\n"
        "- `C30` is the compounding model's `-10 log10 C_30` in dB (`compounding_error.h`: 30 compounded "
        "12-degree rotations plus 30 translations by random offsets, spectrum `|w|^-2.5`); higher is better, "
        "and up to a constant it follows the mean of rt-quality's rot30x12 and Fig. 3.12 PSNRs (below; "
        "docs/qi_design.md has the fit). The `-stable` kernels of degree >= 2 maximize the measured rot30x12 "
        "PSNR of training images instead (docs/qi_design.md, \"Stage 3\"), with a width-5 FIR part in front "
        "of the IFIR.\n\n"
        "| kernel | kind | N | W | L | d | F(d) | F(0.34) | F(0.35) | F(0.5) | C_asymp | C30 | adm | gain | proof |\n"
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const KernelRecord& r : records) {
    md << "| " << r.kernel.name << " | " << r.kind << " | " << r.kernel.degree << " | " << r.kernel.support << " | "
       << r.order << " | " << (r.kernel.d > 0 ? format_double(std::round(r.kernel.d * 1e5) / 1e5) : "-") << " | "
       << (r.kernel.d > 0 ? sci(r.F) : "-") << " | " << sci(r.F_at[0].second) << " | " << sci(r.F_at[1].second)
       << " | " << sci(r.F_at[2].second) << " | " << sci(r.asymptotic_constant) << " | ";
    char b[32];
    std::snprintf(b, sizeof b, "%.2f", r.compounding_db);
    md << b << " | " << (r.admissibility.admissible ? "yes" : "no") << " | ";
    std::snprintf(b, sizeof b, "%.4f", r.shift.gain);
    md << b << " | " << verdict_name(r.stable_proof.verdict);
    if (r.stable_proof.verdict == ShiftGainCertificate::Verdict::kProved) {
      std::snprintf(b, sizeof b, " (%.6f)", r.stable_proof.upper_bound);
      md << b;
    }
    md << " |\n";
  }
  md << "\nFigures (like the thesis's Figs. 3.7 and 3.8):";
  const char* sep = " ";
  for (const auto& f : files) {
    const std::string stem = f.first.substr(dir.size() + 1, f.first.size() - dir.size() - 5);
    md << sep << "[" << stem << "](" << stem << ".svg)";
    sep = ", ";
  }
  md << ".\n\n";  // the block brings its own heading
  // The block rt-quality fills: carried over verbatim from the file being replaced.
  const std::size_t b0 = previous_md.find(kQualityBlockBegin), b1 = previous_md.find(kQualityBlockEnd);
  if (b0 != std::string::npos && b1 != std::string::npos && b1 > b0)
    md << previous_md.substr(b0, b1 - b0) << kQualityBlockEnd << "\n";
  else
    md << kQualityBlockBegin << "\n(not measured yet: `build/release/bin/rt-quality --update-kernels-md "
       << "docs/kernels/kernels.md`)\n" << kQualityBlockEnd << "\n";
  files.emplace_back(dir + "/kernels.md", md.str());
  return files;
}

}  // namespace qi_design
