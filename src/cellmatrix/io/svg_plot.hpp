// Small, dependency-free SVG plots for the HTML reports (`cellmatrix report`): lines with an
// optional ±SD band, or points with error bars, on linear or logarithmic x, with "nice" tick
// values, axis labels and a legend. NaN points are left out (a gap in a line). The SVG is
// self-contained text (no fonts or scripts loaded), so a report opens offline.
#pragma once

#include <string>
#include <vector>

namespace cellmatrix {

struct PlotSeries {
  std::string label;
  std::vector<double> x;
  std::vector<double> y;
  std::vector<double> spread;  // ± this around y (an SD); empty: none
  bool points = false;         // markers with error bars instead of a line with a band
};

// An expected range drawn behind the data: a shaded horizontal band [low, high] from x = from_x
// to the right edge, with `label` (what it is and where it comes from) in the legend.
struct PlotBand {
  double low = 0;
  double high = 0;
  double from_x = -1e300;
  std::string label;
};

struct PlotSpec {
  std::string title;
  std::string x_label;
  std::string y_label;
  bool log_x = false;
  int width = 420;
  int height = 260;
  std::vector<PlotBand> bands = {};  // drawn first, the y axis covers them
};

// About `target` round tick values (1, 2 or 5 × 10^k steps) covering [low, high].
std::vector<double> nice_ticks(double low, double high, int target = 5);

// The plot as an <svg> element; a plot with no finite point says so in its frame.
std::string svg_plot(const PlotSpec& spec, const std::vector<PlotSeries>& series);

// Text with &, <, >, " and ' escaped for HTML and SVG.
std::string html_escape(const std::string& text);

}  // namespace cellmatrix
