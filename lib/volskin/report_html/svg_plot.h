// Line plots as inline SVG: they show without JavaScript. Each series keeps
// its exact values (data-values, shortest round trip) beside the points drawn,
// so that a test can check the picture against the CSV.
#pragma once

#include <string>
#include <vector>

namespace volskin {

struct PlotSeries {
  std::string name, colour;
  bool dashed = false;
  std::vector<double> values;  // one per x; NaN: no point (the line breaks)
};

struct Plot {
  std::string id, title, y_label;
  double display_scale = 1;    // drawn values are values x this (e.g. 100 for percent)
  std::vector<double> x;       // increasing (frame indices)
  std::vector<PlotSeries> series;
};

/// The plot as an <svg> element, with axes, ticks and a legend.
std::string svg_plot(const Plot& plot);

}  // namespace volskin
