// A small SVG line-plot writer for rt-quality's figures (the Fig. 3.12 curves, the compounding
// curves): one polyline per series, solid or dashed, a legend on the right, a linear y axis in dB.
#pragma once

#include <cmath>
#include <string>
#include <utility>
#include <vector>

namespace quality {

struct Series {
  std::string label;
  std::vector<std::pair<double, double>> points;  // (x, y); NaN y are skipped
  bool dashed = false;
};

struct LinePlot {
  std::string title, x_label, y_label = "PSNR (dB)";
  bool log_x = false;             // x axis log10 (every x must then be > 0)
  double x_min = 0, x_max = 1;    // the x range shown
  std::vector<double> x_ticks;    // labelled positions
  // y above y_cap is drawn at the cap (e.g. an exact identity's 300 dB), below y_floor at the floor
  // (a diverging kernel); with the default infinite bounds an infinite y is skipped like a NaN.
  double y_cap = HUGE_VAL, y_floor = -HUGE_VAL;
  std::vector<std::string> notes; // lines under the legend
  std::vector<Series> series;
};

// The SVG text ("" when no series has a finite point).
std::string svg_line_plot(const LinePlot& plot);

}  // namespace quality
