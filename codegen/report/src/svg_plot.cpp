#include "upright/svg_plot.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace upright::report {

namespace {

struct Range {
  double lo = std::numeric_limits<double>::infinity(), hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool empty() const { return !(lo <= hi); }
};

// 1, 2 or 5 times a power of ten, giving about `count` ticks over the range.
double nice_step(double span, int count) {
  const double raw = span / std::max(1, count);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (raw <= m * magnitude) return m * magnitude;
  return 10 * magnitude;
}

std::string number(double v) {
  if (v == 0) return "0";
  const double a = std::fabs(v);
  if (a >= 1e6 || a < 1e-3) return fmt::format("{:.1e}", v);
  return fmt::format("{:g}", v);
}

// Keeps a polyline to at most ~2 points per horizontal pixel: the page
// stays small for 10 s runs at 1 kHz.
std::vector<std::size_t> thinned(std::size_t n, int pixels) {
  std::vector<std::size_t> keep;
  const std::size_t stride = std::max<std::size_t>(1, n / static_cast<std::size_t>(2 * pixels));
  for (std::size_t i = 0; i < n; i += stride) keep.push_back(i);
  if (n > 0 && keep.back() != n - 1) keep.push_back(n - 1);
  return keep;
}

}  // namespace

std::string escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

namespace {

// The plot area inside the page and the data ranges it spans.
struct PlotFrame {
  static constexpr double left = 64, right = 12, top = 26, bottom = 40;
  bool log_x = false;
  double width = 0, height = 0;  // of the plot area
  Range x, y;                    // x as plotted (log10 on a log axis)

  double along_x(double value) const { return log_x ? std::log10(value) : value; }
  double px(double value) const { return left + (along_x(value) - x.lo) / (x.hi - x.lo) * width; }
  double py(double value) const { return top + (y.hi - value) / (y.hi - y.lo) * height; }
};

PlotFrame frame_of(const PlotSpec& p, const std::vector<PlotSeries>& series) {
  PlotFrame f;
  f.log_x = p.log_x;
  f.width = p.width - PlotFrame::left - PlotFrame::right;
  f.height = p.height - PlotFrame::top - PlotFrame::bottom;
  for (const PlotSeries& s : series)
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (p.log_x && !(s.x[i] > 0)) continue;
      f.x.add(f.along_x(s.x[i]));
      f.y.add(s.y[i]);
    }
  return f;
}

// Widens a range of one value to a unit one, and the y range out to whole
// steps of a nice size; returns that step.
double settle_ranges(PlotFrame& f) {
  if (f.x.hi == f.x.lo) f.x.hi = f.x.lo + 1;
  if (f.y.hi == f.y.lo) { f.y.lo -= 1; f.y.hi += 1; }
  const double ystep = nice_step(f.y.hi - f.y.lo, 5);
  f.y.lo = std::floor(f.y.lo / ystep) * ystep;
  f.y.hi = std::ceil(f.y.hi / ystep) * ystep;
  return ystep;
}

// The plot area and its horizontal grid lines with their labels.
std::string y_grid(const PlotFrame& f, double ystep) {
  const double left = PlotFrame::left, top = PlotFrame::top;
  std::string svg = fmt::format(
      "<rect x=\"{}\" y=\"{}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"#fafafa\" stroke=\"#999\"/>", left, top,
      f.width, f.height);
  for (double y = f.y.lo; y <= f.y.hi + 1e-9 * ystep; y += ystep)
    svg += fmt::format("<line x1=\"{}\" x2=\"{:.1f}\" y1=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"#ddd\"/>"
                       "<text x=\"{}\" y=\"{:.1f}\" font-size=\"10\" text-anchor=\"end\">{}</text>",
                       left, left + f.width, f.py(y), f.py(y), left - 4, f.py(y) + 3,
                       number(std::fabs(y) < 1e-12 ? 0 : y));
  return svg;
}

// Vertical grid lines and their labels: at each decade on a log axis, at a
// nice step on a linear one.
std::string x_grid(const PlotFrame& f) {
  const double top = PlotFrame::top, bottom_edge = PlotFrame::top + f.height;
  auto tick = [&](double x, const std::string& label) {
    return fmt::format("<line x1=\"{:.1f}\" x2=\"{:.1f}\" y1=\"{}\" y2=\"{:.1f}\" stroke=\"#ddd\"/>"
                       "<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"10\" text-anchor=\"middle\">{}</text>",
                       x, x, top, bottom_edge, x, bottom_edge + 13, label);
  };
  std::string svg;
  if (f.log_x) {
    for (double d = std::floor(f.x.lo); d <= std::ceil(f.x.hi); d += 1) {
      if (d < f.x.lo - 1e-9 || d > f.x.hi + 1e-9) continue;
      svg += tick(PlotFrame::left + (d - f.x.lo) / (f.x.hi - f.x.lo) * f.width, number(std::pow(10.0, d)));
    }
  } else {
    const double xstep = nice_step(f.x.hi - f.x.lo, 8);
    for (double x = std::ceil(f.x.lo / xstep) * xstep; x <= f.x.hi + 1e-9 * xstep; x += xstep)
      svg += tick(f.px(x), number(x));
  }
  return svg;
}

std::string axis_labels(const PlotSpec& p, const PlotFrame& f) {
  const double middle_y = PlotFrame::top + f.height / 2;
  return fmt::format("<text x=\"{:.1f}\" y=\"{}\" font-size=\"11\" text-anchor=\"middle\">{}</text>",
                     PlotFrame::left + f.width / 2, p.height - 6, escape(p.x_label)) +
         fmt::format("<text x=\"12\" y=\"{:.1f}\" font-size=\"11\" text-anchor=\"middle\" "
                     "transform=\"rotate(-90 12 {:.1f})\">{}</text>",
                     middle_y, middle_y, escape(p.y_label));
}

// Each series' polyline and its legend entry, the legend filled from the
// right, last series first.
std::string series_and_legend(const PlotSpec& p, const std::vector<PlotSeries>& series, const PlotFrame& f) {
  std::string svg;
  double legend_x = PlotFrame::left + f.width;
  for (auto it = series.rbegin(); it != series.rend(); ++it) {
    const PlotSeries& s = *it;
    std::string points;
    for (std::size_t i : thinned(std::min(s.x.size(), s.y.size()), static_cast<int>(f.width))) {
      if ((p.log_x && !(s.x[i] > 0)) || !std::isfinite(s.y[i])) continue;
      points += fmt::format("{:.1f},{:.1f} ", f.px(s.x[i]), f.py(s.y[i]));
    }
    svg += fmt::format("<polyline fill=\"none\" stroke=\"{}\" stroke-width=\"1.6\"{} points=\"{}\"/>", s.color,
                       s.dashed ? " stroke-dasharray=\"5 3\"" : "", points);
    legend_x -= 8.0 * s.label.size() + 26;
    svg += fmt::format("<line x1=\"{:.1f}\" x2=\"{:.1f}\" y1=\"12\" y2=\"12\" stroke=\"{}\" stroke-width=\"3\"/>"
                       "<text x=\"{:.1f}\" y=\"16\" font-size=\"11\">{}</text>",
                       legend_x, legend_x + 14, s.color, legend_x + 17, escape(s.label));
  }
  return svg;
}

}  // namespace

std::string svg_plot(const PlotSpec& p, const std::vector<PlotSeries>& series) {
  PlotFrame frame = frame_of(p, series);
  std::string svg = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" viewBox=\"0 0 {} {}\" role=\"img\">"
      "<rect width=\"100%\" height=\"100%\" fill=\"#fff\"/>"
      "<text x=\"{}\" y=\"16\" font-size=\"13\" font-weight=\"bold\">{}</text>",
      p.width, p.height, p.width, p.height, PlotFrame::left, escape(p.title));
  if (frame.x.empty() || frame.y.empty()) return svg + "<text x=\"80\" y=\"120\" font-size=\"12\">no data</text></svg>";
  const double ystep = settle_ranges(frame);
  svg += y_grid(frame, ystep);
  svg += x_grid(frame);
  svg += axis_labels(p, frame);
  return svg + series_and_legend(p, series, frame) + "</svg>";
}

}  // namespace upright::report
