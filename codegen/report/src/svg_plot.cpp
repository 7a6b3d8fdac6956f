#include "svg_plot.hpp"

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

std::string svg_plot(const PlotSpec& p, const std::vector<PlotSeries>& series) {
  const double left = 64, right = 12, top = 26, bottom = 40;
  const double w = p.width - left - right, h = p.height - top - bottom;
  auto fx = [&](double x) { return p.log_x ? std::log10(x) : x; };
  Range xr, yr;
  for (const PlotSeries& s : series)
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (p.log_x && !(s.x[i] > 0)) continue;
      xr.add(fx(s.x[i]));
      yr.add(s.y[i]);
    }
  std::string svg = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" viewBox=\"0 0 {} {}\" role=\"img\">"
      "<rect width=\"100%\" height=\"100%\" fill=\"#fff\"/>"
      "<text x=\"{}\" y=\"16\" font-size=\"13\" font-weight=\"bold\">{}</text>",
      p.width, p.height, p.width, p.height, left, escape(p.title));
  if (xr.empty() || yr.empty()) return svg + "<text x=\"80\" y=\"120\" font-size=\"12\">no data</text></svg>";
  if (xr.hi == xr.lo) xr.hi = xr.lo + 1;
  if (yr.hi == yr.lo) { yr.lo -= 1; yr.hi += 1; }
  const double ystep = nice_step(yr.hi - yr.lo, 5);
  yr.lo = std::floor(yr.lo / ystep) * ystep;
  yr.hi = std::ceil(yr.hi / ystep) * ystep;
  auto px = [&](double x) { return left + (fx(x) - xr.lo) / (xr.hi - xr.lo) * w; };
  auto py = [&](double y) { return top + (yr.hi - y) / (yr.hi - yr.lo) * h; };

  svg += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"#fafafa\" stroke=\"#999\"/>",
                     left, top, w, h);
  for (double y = yr.lo; y <= yr.hi + 1e-9 * ystep; y += ystep)
    svg += fmt::format("<line x1=\"{}\" x2=\"{:.1f}\" y1=\"{:.1f}\" y2=\"{:.1f}\" stroke=\"#ddd\"/>"
                       "<text x=\"{}\" y=\"{:.1f}\" font-size=\"10\" text-anchor=\"end\">{}</text>",
                       left, left + w, py(y), py(y), left - 4, py(y) + 3, number(std::fabs(y) < 1e-12 ? 0 : y));
  if (p.log_x) {
    for (double d = std::floor(xr.lo); d <= std::ceil(xr.hi); d += 1) {
      if (d < xr.lo - 1e-9 || d > xr.hi + 1e-9) continue;
      const double x = left + (d - xr.lo) / (xr.hi - xr.lo) * w;
      svg += fmt::format("<line x1=\"{:.1f}\" x2=\"{:.1f}\" y1=\"{}\" y2=\"{:.1f}\" stroke=\"#ddd\"/>"
                         "<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"10\" text-anchor=\"middle\">{}</text>",
                         x, x, top, top + h, x, top + h + 13, number(std::pow(10.0, d)));
    }
  } else {
    const double xstep = nice_step(xr.hi - xr.lo, 8);
    for (double x = std::ceil(xr.lo / xstep) * xstep; x <= xr.hi + 1e-9 * xstep; x += xstep)
      svg += fmt::format("<line x1=\"{:.1f}\" x2=\"{:.1f}\" y1=\"{}\" y2=\"{:.1f}\" stroke=\"#ddd\"/>"
                         "<text x=\"{:.1f}\" y=\"{:.1f}\" font-size=\"10\" text-anchor=\"middle\">{}</text>",
                         px(x), px(x), top, top + h, px(x), top + h + 13, number(x));
  }
  svg += fmt::format("<text x=\"{:.1f}\" y=\"{}\" font-size=\"11\" text-anchor=\"middle\">{}</text>", left + w / 2,
                     p.height - 6, escape(p.x_label));
  svg += fmt::format("<text x=\"12\" y=\"{:.1f}\" font-size=\"11\" text-anchor=\"middle\" "
                     "transform=\"rotate(-90 12 {:.1f})\">{}</text>",
                     top + h / 2, top + h / 2, escape(p.y_label));
  double legend_x = left + w;
  for (auto it = series.rbegin(); it != series.rend(); ++it) {
    const PlotSeries& s = *it;
    std::string points;
    for (std::size_t i : thinned(std::min(s.x.size(), s.y.size()), static_cast<int>(w))) {
      if ((p.log_x && !(s.x[i] > 0)) || !std::isfinite(s.y[i])) continue;
      points += fmt::format("{:.1f},{:.1f} ", px(s.x[i]), py(s.y[i]));
    }
    svg += fmt::format("<polyline fill=\"none\" stroke=\"{}\" stroke-width=\"1.6\"{} points=\"{}\"/>", s.color,
                       s.dashed ? " stroke-dasharray=\"5 3\"" : "", points);
    legend_x -= 8.0 * s.label.size() + 26;
    svg += fmt::format("<line x1=\"{:.1f}\" x2=\"{:.1f}\" y1=\"12\" y2=\"12\" stroke=\"{}\" stroke-width=\"3\"/>"
                       "<text x=\"{:.1f}\" y=\"16\" font-size=\"11\">{}</text>",
                       legend_x, legend_x + 14, s.color, legend_x + 17, escape(s.label));
  }
  return svg + "</svg>";
}

}  // namespace upright::report
