// Inline SVG line plots (report_html/svg_plot.h).
#include "report_html/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/float_format.h"
#include "report_html/html_page.h"

namespace volskin {
namespace {

constexpr double kWidth = 1000, kHeight = 320, kLeft = 70, kRight = 170, kTop = 28, kBottom = 42;

std::string num(double v, const char* format = "%.2f") {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

// A "nice" tick step for the range: 1, 2 or 5 times a power of ten, about 5 ticks.
double tick_step(double range) {
  const double raw = range / 5, p = std::pow(10, std::floor(std::log10(raw)));
  const double m = raw / p;
  return (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * p;
}

struct Axes {
  double x0, x1, y0, y1;
  double px(double x) const { return kLeft + (x1 > x0 ? (x - x0) / (x1 - x0) : 0.5) * (kWidth - kLeft - kRight); }
  double py(double y) const { return kHeight - kBottom - (y - y0) / (y1 - y0) * (kHeight - kTop - kBottom); }
};

Axes axes_of(const Plot& p) {
  double lo = 0, hi = 0;  // 0 always in range
  for (const PlotSeries& s : p.series)
    for (double v : s.values)
      if (std::isfinite(v)) lo = std::min(lo, v * p.display_scale), hi = std::max(hi, v * p.display_scale);
  if (hi - lo <= 0) hi = lo + 1;
  const double pad = 0.05 * (hi - lo);
  return {p.x.empty() ? 0 : p.x.front(), p.x.empty() ? 1 : p.x.back(), lo - pad, hi + pad};
}

std::string axes_svg(const Plot& p, const Axes& a) {
  std::string out = "<rect x=\"" + num(kLeft) + "\" y=\"" + num(kTop) + "\" width=\"" + num(kWidth - kLeft - kRight) +
                    "\" height=\"" + num(kHeight - kTop - kBottom) + "\" fill=\"#fff\" stroke=\"#999\"/>\n";
  const double ys = tick_step(a.y1 - a.y0);
  for (double y = std::ceil(a.y0 / ys) * ys; y <= a.y1; y += ys) {
    const std::string py = num(a.py(y));
    out += "<line x1=\"" + num(kLeft) + "\" x2=\"" + num(kWidth - kRight) + "\" y1=\"" + py + "\" y2=\"" + py +
           "\" stroke=\"" + (std::abs(y) < ys / 2 ? "#888" : "#eee") + "\"/><text x=\"" + num(kLeft - 6) + "\" y=\"" +
           py + "\" text-anchor=\"end\" dominant-baseline=\"middle\">" + num(std::abs(y) < ys / 2 ? 0 : y, "%g") +
           "</text>\n";
  }
  const double xs = std::max(1.0, std::round(tick_step(std::max(1.0, a.x1 - a.x0))));
  for (double x = std::ceil(a.x0 / xs) * xs; x <= a.x1; x += xs)
    out += "<text x=\"" + num(a.px(x)) + "\" y=\"" + num(kHeight - kBottom + 16) + "\" text-anchor=\"middle\">" +
           num(x, "%g") + "</text>\n";
  out += "<text x=\"" + num((kLeft + kWidth - kRight) / 2) + "\" y=\"" + num(kHeight - 6) +
         "\" text-anchor=\"middle\">frame</text>\n<text x=\"14\" y=\"" + num(kHeight / 2) +
         "\" transform=\"rotate(-90 14 " + num(kHeight / 2) + ")\" text-anchor=\"middle\">" + html_escape(p.y_label) +
         "</text>\n<text x=\"" + num(kLeft) + "\" y=\"18\" font-weight=\"600\">" + html_escape(p.title) + "</text>\n";
  return out;
}

std::string series_svg(const Plot& p, const PlotSeries& s, const Axes& a, size_t index) {
  std::string values, out;
  for (size_t i = 0; i < s.values.size(); ++i) {
    if (i) values += ' ';
    append_optional(values, s.values[i]);
  }
  out = "<g class=\"series\" data-name=\"" + html_escape(s.name) + "\" data-values=\"" + values + "\">\n";
  std::string points;
  auto flush = [&] {
    if (!points.empty())
      out += "<polyline fill=\"none\" stroke=\"" + s.colour + "\" stroke-width=\"1.8\"" +
             (s.dashed ? " stroke-dasharray=\"6 4\"" : "") + " points=\"" + points + "\"/>\n";
    points.clear();
  };
  for (size_t i = 0; i < s.values.size() && i < p.x.size(); ++i) {
    if (!std::isfinite(s.values[i])) { flush(); continue; }
    if (!points.empty()) points += ' ';
    points += num(a.px(p.x[i])) + "," + num(a.py(s.values[i] * p.display_scale));
  }
  flush();
  const double ly = kTop + 14 + 18 * double(index), lx = kWidth - kRight + 12;
  out += "<line x1=\"" + num(lx) + "\" x2=\"" + num(lx + 24) + "\" y1=\"" + num(ly) + "\" y2=\"" + num(ly) +
         "\" stroke=\"" + s.colour + "\" stroke-width=\"2\"" + (s.dashed ? " stroke-dasharray=\"6 4\"" : "") +
         "/><text x=\"" + num(lx + 30) + "\" y=\"" + num(ly) + "\" dominant-baseline=\"middle\">" + html_escape(s.name) +
         "</text>\n";
  return out + "</g>\n";
}

}  // namespace

std::string svg_plot(const Plot& p) {
  const Axes a = axes_of(p);
  std::string out = "<svg class=\"plot\" id=\"" + html_escape(p.id) + "\" viewBox=\"0 0 " + num(kWidth, "%g") + " " +
                    num(kHeight, "%g") + "\" xmlns=\"http://www.w3.org/2000/svg\" font-size=\"12\" data-scale=\"" +
                    num(p.display_scale, "%.17g") + "\" data-x0=\"" + num(a.x0, "%.17g") + "\" data-x1=\"" +
                    num(a.x1, "%.17g") + "\" data-y0=\"" + num(a.y0, "%.17g") + "\" data-y1=\"" + num(a.y1, "%.17g") +
                    "\" data-box=\"" + num(kLeft, "%g") + " " + num(kTop, "%g") + " " +
                    num(kWidth - kLeft - kRight, "%g") + " " + num(kHeight - kTop - kBottom, "%g") + "\">\n";
  out += axes_svg(p, a);
  for (size_t i = 0; i < p.series.size(); ++i) out += series_svg(p, p.series[i], a, i);
  return out + "</svg>\n";
}

}  // namespace volskin
