// Line charts as inline SVG: axes with round-number ticks, one polyline per
// series, a legend. Linear or logarithmic x.
#pragma once

#include <string>
#include <vector>

namespace upright::report {

struct PlotSeries {
  std::string label, color;
  std::vector<double> x, y;
  bool dashed = false;
};

struct PlotSpec {
  std::string title, x_label, y_label;
  bool log_x = false;
  int width = 560, height = 260;
};

std::string svg_plot(const PlotSpec& plot, const std::vector<PlotSeries>& series);

// &, <, >, " escaped for HTML text and attributes.
std::string escape(const std::string& text);

}  // namespace upright::report
