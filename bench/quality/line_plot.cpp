#include "line_plot.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace quality {

namespace {

// Text as SVG character data (&, <, > escaped).
std::string xml(const std::string& text) {
  std::string o;
  for (char c : text) o += c == '&' ? "&amp;" : c == '<' ? "&lt;" : c == '>' ? "&gt;" : std::string(1, c);
  return o;
}

}  // namespace

std::string svg_line_plot(const LinePlot& plot) {
  const double W = 820, L = 60, R = 270, T = 30, B = 50;
  const double H = std::max(480.0, T + 14.0 * double(plot.series.size() + plot.notes.size()) + 80);
  // y as drawn: clamped to [y_floor, y_cap]; NaN when it is not drawn (NaN, or infinite beyond no bound).
  const auto shown = [&](double y) {
    const double v = std::fmax(std::fmin(y, plot.y_cap), plot.y_floor);
    return std::isfinite(v) && !std::isnan(y) ? v : NAN;
  };
  double lo = 1e300, hi = -1e300;
  for (const Series& s : plot.series)
    for (const auto& [x, y] : s.points)
      if (!std::isnan(shown(y))) lo = std::fmin(lo, shown(y)), hi = std::fmax(hi, shown(y));
  if (lo > hi) return "";
  double step = 2;  // 2, 5, 10, 20, 50, ... dB: at most 12 grid lines
  for (int i = 0; (hi - lo) / step > 12; ++i) step *= i % 3 == 0 ? 2.5 : 2;
  lo = std::floor(lo / step) * step;
  hi = std::ceil(hi / step) * step;
  if (hi <= lo) hi = lo + step;
  const auto xt = [&](double x) { return plot.log_x ? std::log10(x) : x; };
  const double x0 = xt(plot.x_min), x1 = xt(plot.x_max) > x0 ? xt(plot.x_max) : x0 + 1;
  auto X = [&](double x) { return L + (W - L - R) * (xt(x) - x0) / (x1 - x0); };
  auto Y = [&](double y) {
    return T + (H - T - B) * (1 - (shown(y) - lo) / (hi - lo));
  };
  std::ostringstream o;
  o << "<svg xmlns='http://www.w3.org/2000/svg' width='" << W << "' height='" << H
    << "' font-family='sans-serif' font-size='11'>\n";
  o << "<rect width='100%' height='100%' fill='white'/>\n";
  o << "<text x='" << L << "' y='18' font-size='13'>" << xml(plot.title) << "</text>\n";
  o << "<rect x='" << L << "' y='" << T << "' width='" << W - L - R << "' height='" << H - T - B
    << "' fill='none' stroke='black'/>\n";
  for (int i = 0, n = int(std::lround((hi - lo) / step)); i <= n; ++i) {
    const double p = lo + step * i;
    o << "<text x='" << L - 8 << "' y='" << Y(p) + 4 << "' text-anchor='end'>" << p << "</text><line x1='" << L
      << "' x2='" << W - R << "' y1='" << Y(p) << "' y2='" << Y(p) << "' stroke='#ddd'/>\n";
  }
  for (double x : plot.x_ticks)
    o << "<text x='" << X(x) << "' y='" << H - B + 16 << "' text-anchor='middle'>" << x << "</text><line x1='"
      << X(x) << "' x2='" << X(x) << "' y1='" << H - B << "' y2='" << H - B + 4 << "' stroke='black'/>\n";
  o << "<text x='" << (L + W - R) / 2 << "' y='" << H - 12 << "' text-anchor='middle'>" << xml(plot.x_label) << "</text>\n";
  o << "<text x='14' y='" << (T + H - B) / 2 << "' text-anchor='middle' transform='rotate(-90 14 " << (T + H - B) / 2
    << ")'>" << xml(plot.y_label) << "</text>\n";
  static const char* colors[] = {"#e41a1c", "#377eb8", "#4daf4a", "#984ea3", "#ff7f00", "#a65628",
                                 "#f781bf", "#999999", "#000000", "#66c2a5", "#fc8d62", "#8da0cb",
                                 "#e78ac3", "#a6d854", "#b3b300", "#1b9e77", "#d95f02", "#7570b3",
                                 "#e7298a", "#66a61e", "#e6ab02", "#1f78b4", "#b15928", "#6a3d9a"};
  const int ncolors = int(sizeof colors / sizeof colors[0]);
  int ci = 0;
  for (const Series& s : plot.series) {
    const char* col = colors[ci % ncolors];
    const char* dash = s.dashed ? " stroke-dasharray='6,3'" : "";
    o << "<polyline fill='none' stroke='" << col << "' stroke-width='1.5'" << dash << " points='";
    for (const auto& [x, y] : s.points)
      if (!std::isnan(shown(y))) o << X(x) << "," << Y(y) << " ";
    const double ly = T + 12 + 14 * ci;
    o << "'/>\n<line x1='" << W - R + 8 << "' x2='" << W - R + 30 << "' y1='" << ly - 4 << "' y2='" << ly - 4
      << "' stroke='" << col << "' stroke-width='1.5'" << dash << "/><text x='" << W - R + 36 << "' y='" << ly
      << "' fill='" << col << "'>" << xml(s.label) << "</text>\n";
    ++ci;
  }
  for (std::size_t i = 0; i < plot.notes.size(); ++i)
    o << "<text x='" << W - R + 8 << "' y='" << T + 26 + 14 * (ci + double(i)) << "' fill='#444'>" << xml(plot.notes[i])
      << "</text>\n";
  o << "</svg>\n";
  return o.str();
}

}  // namespace quality
